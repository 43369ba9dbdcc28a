// SPDX-License-Identifier: GPL-3.0-or-later
// detail::parallel_sort: std::sort's order for unique keys, on any threads.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <ballmesh/parallel.h>

#include "detail/parallel_sort.h"

using namespace ballmesh;

namespace {
// A parallel_for that runs the ranges of `parts` pieces in reverse order on this thread: a
// sort that depended on the order its runs finish in would differ.
void reversed(void* user, std::size_t count, std::size_t, ParallelTaskFn task, void* data) {
  const std::size_t parts = *static_cast<std::size_t*>(user);
  for (std::size_t p = parts; p-- > 0;) task(data, count * p / parts, count * (p + 1) / parts);
}
}  // namespace

TEST_CASE("parallel_sort gives std::sort's order for unique keys on any threads", "[runtime][threads]") {
  std::mt19937_64 rng(5);
  for (const std::size_t n : {std::size_t(0), std::size_t(1000), std::size_t(200000), std::size_t(1234567)}) {
    std::vector<std::uint64_t> keys(n);
    for (std::size_t k = 0; k < n; ++k) keys[k] = (rng() & ~std::uint64_t(0xFFFFF)) | k;  // unique
    std::vector<std::uint64_t> expected = keys;
    std::sort(expected.begin(), expected.end());
    const auto less = [](std::uint64_t a, std::uint64_t b) { return a < b; };

    TbbParallel tbb{2};
    ContextHooks threads;
    use_tbb(threads, tbb);
    std::size_t parts = 3;
    ContextHooks backwards;
    backwards.parallel_for = reversed;
    backwards.parallel_user = &parts;
    ContextHooks none;
    for (const ContextHooks* hooks : {&threads, &backwards, &none}) {
      std::vector<std::uint64_t> sorted = keys;
      detail::parallel_sort(*hooks, sorted, less);
      const bool same_order = sorted == expected;  // not the vectors: Catch would print them
      CHECK(same_order);
    }
  }
}
