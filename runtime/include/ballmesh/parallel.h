// SPDX-License-Identifier: GPL-3.0-or-later
// A ContextHooks::parallel_for on oneTBB, for callers without a job system of their own.
//
//   ballmesh::TbbParallel threads{2};          // 0: as many as TBB's default arena has
//   ballmesh::ContextHooks hooks;
//   hooks.parallel_for = ballmesh::tbb_parallel_for;
//   hooks.parallel_user = &threads;            // or nullptr for the default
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

}  // namespace ballmesh
