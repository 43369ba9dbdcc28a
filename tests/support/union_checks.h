// SPDX-License-Identifier: GPL-3.0-or-later
// Independent checks of a mesh against the exact union of its balls, for the tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh.h>

namespace ballmesh::test {

struct Sphere {
  double x, y, z, r;
};

std::vector<Sphere> spheres_of(const std::vector<double>& xyzr);

double bounding_diagonal(const std::vector<Sphere>& balls);

// Signed distance to the union's boundary, exact outside (min_i |p - c_i| - r_i); inside it
// is minus the depth in the deepest ball, a lower bound on the distance.
double union_signed_distance(const std::vector<Sphere>& balls, const double p[3]);

// An upper bound on the distance from p (inside or on the union) to its boundary: how far
// the ray from p in direction d stays inside the union.
double union_exit_distance(const std::vector<Sphere>& balls, const double p[3], const double d[3]);

// Distance from p to the triangle (a, b, c).
double point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3]);

// Largest |union_signed_distance| over the mesh's vertices.
double max_vertex_offset(const std::vector<Sphere>& balls, const Mesh& mesh);

// Smallest triangle area and smallest distance between two distinct vertices.
double min_triangle_area(const Mesh& mesh);
double min_vertex_distance(const Mesh& mesh);

// Largest distance from points sampled on the mesh's triangles to the union boundary:
// outside exactly, inside bounded by the exit distance along the triangle's ball normal.
double sampled_mesh_to_union(const std::vector<Sphere>& balls, const Mesh& mesh,
                             std::size_t samples, std::uint32_t seed);

// Largest distance from points sampled on exposed sphere parts (inside no other ball) to
// the mesh; infinite when it was asked for samples and found no exposed point.
double sampled_union_to_mesh(const std::vector<Sphere>& balls, const Mesh& mesh,
                             std::size_t samples, std::uint32_t seed);

// True when two non-adjacent triangles intersect (CGAL Polygon_mesh_processing).
bool self_intersects(const Mesh& mesh);

// Everything the core tests assert about a mesh of these balls, as readable failures: an
// empty string when all hold. `tolerance` 0 skips the two-sided distance checks.
std::string check_union_mesh(const std::vector<double>& xyzr, const Mesh& mesh,
                             const BuildStats& stats, double tolerance,
                             bool check_self_intersection, std::size_t samples = 4000);

}  // namespace ballmesh::test
