// SPDX-License-Identifier: GPL-3.0-or-later
// Ball configurations the core must handle (issue 2), as flat x, y, z, r lists.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "random_blob.h"

namespace ballmesh::test {

struct Configuration {
  std::string name;
  std::vector<double> xyzr;
  // The union's topology, known by construction.
  std::uint32_t components, tunnels, voids;
};

// Circumballs of the Delaunay cells of points on an ellipsoid whose centres lie inside it:
// the seed paper's kind of input, with many spheres through each sample point.
std::vector<double> polar_balls(std::size_t samples, std::uint32_t seed);

// The same from a latitude-longitude grid of samples: symmetric, so many cells are
// cospherical and their circumballs equal up to rounding.
std::vector<double> polar_balls_of_grid(int around, int rings);

// Every named configuration of the issue with its expected topology.
std::vector<Configuration> core_configurations();

std::vector<double> scaled(std::vector<double> xyzr, double scale, double offset);

}  // namespace ballmesh::test
