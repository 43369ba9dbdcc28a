// SPDX-License-Identifier: GPL-3.0-or-later
// Sorting a large array on the context's parallel_for: runs sorted side by side, then merged
// pairwise, a level at a time. For a strict total order (no two elements equal) the result
// is std::sort's, whatever the threads; the library's keys are unique.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "detail/parallel.h"

namespace ballmesh::detail {

template <class T, class Less>
void parallel_sort(const ContextHooks& hooks, std::vector<T>& v, Less less) {
  // Below about 64k elements a run is too short to pay for its task; at most 8 runs (the
  // merges' last level is one sequential pass over the whole array).
  constexpr std::size_t kMinRun = std::size_t(1) << 16, kMaxRuns = 8;
  const std::size_t n = v.size();
  std::size_t runs = 1;
  while (runs < kMaxRuns && n / (2 * runs) >= kMinRun) runs *= 2;
  if (runs == 1 || !hooks.parallel_for) {
    std::sort(v.begin(), v.end(), less);
    return;
  }
  std::vector<std::size_t> bound(runs + 1);
  for (std::size_t r = 0; r <= runs; ++r) bound[r] = n * r / runs;
  parallel_for(hooks, runs, 1, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) std::sort(v.begin() + bound[r], v.begin() + bound[r + 1], less);
  });
  std::vector<T> buffer(n);
  T* from = v.data();
  T* to = buffer.data();
  for (std::size_t width = 1; width < runs; width *= 2) {
    const std::size_t pairs = runs / (2 * width);
    parallel_for(hooks, pairs, 1, [&](std::size_t q0, std::size_t q1) {
      for (std::size_t q = q0; q < q1; ++q) {
        const std::size_t a = bound[2 * q * width], m = bound[(2 * q + 1) * width], b = bound[(2 * q + 2) * width];
        std::merge(from + a, from + m, from + m, from + b, to + a, less);
      }
    });
    std::swap(from, to);
  }
  if (from != v.data()) v.swap(buffer);
}

}  // namespace ballmesh::detail
