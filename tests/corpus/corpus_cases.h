// SPDX-License-Identifier: GPL-3.0-or-later
// The corpus of real and random unions every build of the mesher must get right (issue 14),
// shared by the CI corpus test and scripts/soak.sh.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/status.h>

namespace ballmesh::corpus {

// One union to mesh: a name for the table and how to make its balls (lazily: the polar
// balls of a 32k-sample surface take a moment).
struct Case {
  std::string name;
  std::function<Status(Balls&)> make;
};

// Every ball file of the shared data (every sphere-tree level, medial axes as vertex balls
// and with interpolated cones and slabs), under `data` (the ../shared/data folder).
std::vector<Case> shared_file_cases(const std::string& data);

// Polar balls of every shared surface: area samples at 2k, 8k and 32k, its vertices, and 8k
// area samples moved by Gaussian noise of 1e-3 of the diagonal (read as a point set).
std::vector<Case> polar_cases(const std::string& data);

// Random unions of `balls` balls from `seed`: radii uniform in [0.6, 1.4] ("uniform") or
// log-uniform in [0.05, 2] ("wide"), centres uniform in a cube sized for the same density
// as 20,000 balls in a 30-unit cube.
Case random_case(std::size_t balls, bool wide_radii, std::uint64_t seed);

}  // namespace ballmesh::corpus
