// SPDX-License-Identifier: GPL-3.0-or-later
// Running a TBB algorithm of a library we use (CGAL's parallel insertion) on the threads the
// caller gave ballmesh, and only when the caller gave it TBB's.
#pragma once

#include <ballmesh/context.h>

namespace ballmesh::detail {

// Whether the context's parallel_for is ballmesh::tbb_parallel_for with more than one
// thread. Any other hook (a caller's own job system, or none) gets false: TBB must not start
// threads the caller did not ask for.
bool tbb_arena_available(const ContextHooks& hooks);

// For a context with tbb_arena_available: calls fn(data) inside its task arena (the
// TbbParallel's thread count), or in the arena this thread already runs in when called from
// one of its ranges. Exceptions from fn propagate.
void run_in_tbb_arena(const ContextHooks& hooks, void (*fn)(void*), void* data);

}  // namespace ballmesh::detail
