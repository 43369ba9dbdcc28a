// SPDX-License-Identifier: GPL-3.0-or-later
// The topology checker the other tests rely on must itself catch defects.
#include <catch2/catch.hpp>

#include <ballmesh/mesh_topology.h>

using namespace ballmesh;

namespace {
Mesh tetrahedron() {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}
}  // namespace

TEST_CASE("analyze_mesh_topology accepts a closed outward tetrahedron", "[runtime][topology]") {
  const Mesh m = tetrahedron();
  const auto r = analyze_mesh_topology(m);
  CHECK(r.closed_manifold());
  CHECK(r.shells == 1);
  CHECK(r.euler_characteristic == 2);
  CHECK(r.total_genus == 0);
  CHECK(mesh_signed_volume(m) == Approx(1.0 / 6.0));
}

TEST_CASE("analyze_mesh_topology finds a hole", "[runtime][topology]") {
  Mesh m = tetrahedron();
  m.triangles.resize(9);
  const auto r = analyze_mesh_topology(m);
  CHECK_FALSE(r.closed_manifold());
  CHECK(r.boundary_edges == 3);
}

TEST_CASE("analyze_mesh_topology finds a flipped triangle", "[runtime][topology]") {
  Mesh m = tetrahedron();
  std::swap(m.triangles[0], m.triangles[1]);
  const auto r = analyze_mesh_topology(m);
  CHECK_FALSE(r.closed_manifold());
  CHECK(r.misoriented_edges == 3);
}

TEST_CASE("analyze_mesh_topology finds a pinched vertex", "[runtime][topology]") {
  // Two tetrahedra sharing one vertex.
  Mesh m = tetrahedron();
  m.positions.insert(m.positions.end(), {-1, 0, 0, 0, -1, 0, 0, 0, -1});
  m.triangles.insert(m.triangles.end(), {0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5});
  const auto r = analyze_mesh_topology(m);
  CHECK(r.nonmanifold_vertices == 1);
  CHECK_FALSE(r.closed_manifold());
  CHECK(r.shells == 2);
}

TEST_CASE("analyze_mesh_topology counts the genus of a torus", "[runtime][topology]") {
  // A 4 x 4 quad torus.
  Mesh m;
  const int n = 4;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * 3.14159265358979 * i / n, v = 2 * 3.14159265358979 * j / n;
      m.positions.insert(m.positions.end(), {(3 + std::cos(v)) * std::cos(u), (3 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  auto id = [&](int i, int j) { return std::uint32_t(((i + n) % n) * n + (j + n) % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const auto r = analyze_mesh_topology(m);
  CHECK(r.closed_manifold());
  CHECK(r.total_genus == 1);
}
