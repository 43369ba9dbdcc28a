// SPDX-License-Identifier: GPL-3.0-or-later
// A ContextHooks::parallel_for on oneTBB, for callers without a job system of their own.
//
//   ballmesh::TbbParallel threads{2};          // 0: as many as TBB's default arena has
//   ballmesh::ContextHooks hooks;
//   ballmesh::use_tbb(hooks, threads);         // `threads` must outlive the context
//   ballmesh::Context context(hooks);
#pragma once

#include <cstddef>

#include <ballmesh/context.h>

namespace ballmesh {

struct TbbParallel {
  int threads = 0;  // most threads to use; 0: TBB's default (the machine's cores)
};

// `user` is a TbbParallel* or nullptr. Runs in a task arena of that many threads (the
// calling thread among them) with TBB's work stealing; nested calls share the arena.
// Thread safety: may be called from any number of threads at once (contexts building
// concurrently share TBB's workers).
void tbb_parallel_for(void* user, std::size_t count, std::size_t grain, ParallelTaskFn task,
                      void* task_data) noexcept;

// Points hooks.parallel_for at tbb_parallel_for with `parallel` as its user data, or, when
// parallel.threads is 1, leaves the hooks without one (the library then starts no threads).
inline void use_tbb(ContextHooks& hooks, TbbParallel& parallel) noexcept {
  if (parallel.threads == 1) return;
  hooks.parallel_for = tbb_parallel_for;
  hooks.parallel_user = &parallel;
}

}  // namespace ballmesh
