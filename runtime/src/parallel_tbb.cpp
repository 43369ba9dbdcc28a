// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/parallel.h>

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "detail/tbb_arena.h"

namespace ballmesh {
namespace {
// Set while this thread runs one of our ranges: a call from there is nested and must stay
// in the arena it runs in.
thread_local int nesting = 0;
}  // namespace

void tbb_parallel_for(void* user, std::size_t count, std::size_t grain, ParallelTaskFn task,
                      void* task_data) noexcept {
  const std::size_t g = std::max<std::size_t>(1, grain);
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, g),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        ++nesting;
                        task(task_data, r.begin(), r.end());
                        --nesting;
                      });
  };
  const int threads = user ? static_cast<const TbbParallel*>(user)->threads : 0;
  try {
    if (threads <= 0 || nesting > 0) {
      run();
    } else {
      tbb::task_arena arena(threads);
      arena.execute(run);
    }
  } catch (...) {
    // Only starting TBB's workers can throw (the tasks never do), before any range ran, and
    // the library's tasks only write their own outputs: doing it all on this thread is safe.
    task(task_data, 0, count);
  }
}

namespace detail {

namespace {
int tbb_threads(const ContextHooks& hooks) {
  return hooks.parallel_user ? static_cast<const TbbParallel*>(hooks.parallel_user)->threads : 0;
}
}  // namespace

bool tbb_arena_available(const ContextHooks& hooks) {
  return hooks.parallel_for == tbb_parallel_for && tbb_threads(hooks) != 1;
}

void run_in_tbb_arena(const ContextHooks& hooks, void (*fn)(void*), void* data) {
  const int threads = tbb_threads(hooks);
  if (threads <= 0 || nesting > 0) {
    fn(data);
  } else {
    tbb::task_arena arena(threads);
    arena.execute([&] { fn(data); });
  }
}

}  // namespace detail
}  // namespace ballmesh
