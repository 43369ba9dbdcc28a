// SPDX-License-Identifier: GPL-3.0-or-later
#include "surfaces.h"

#include <cmath>
#include <vector>

#include <ballmesh/build.h>

namespace ballmesh::test {

constexpr double kPi = 3.14159265358979323846;

Mesh torus_mesh(int around, int across) {
  Mesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      const double u = 2 * kPi * i / around, v = 2 * kPi * j / across;
      const double ring = 1.0 + 0.4 * std::cos(v);
      m.positions.insert(m.positions.end(), {ring * std::cos(u), ring * std::sin(u), 0.4 * std::sin(v)});
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % around) * across + (j % across)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      // Counter-clockwise seen from outside: u then v is the outward orientation.
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

Mesh two_holed_torus_mesh() {
  std::vector<double> xyzr;
  const int per_ring = 160;  // 0.04 apart: the creases between balls are 5e-4 deep
  for (const double cx : {-1.1, 1.1})
    for (int k = 0; k < per_ring; ++k) {
      const double t = 2 * kPi * k / per_ring;
      xyzr.insert(xyzr.end(), {cx + std::cos(t), std::sin(t), 0.0, 0.4});
    }
  Context context;
  BuildOptions options;
  options.relative_tolerance = 2e-4;
  Mesh m;
  if (!build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), options, m).ok()) m.clear();
  return m;
}

}  // namespace ballmesh::test
