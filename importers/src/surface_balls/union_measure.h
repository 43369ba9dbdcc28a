// SPDX-License-Identifier: GPL-3.0-or-later
// How far a union of balls is from the surface it was made from, and where its topology
// differs: the measurement every round of surface_balls() decides by.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/build.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

#include "surface_balls/closest_points.h"
#include "surface_balls/point_grid.h"
#include "surface_balls/shells.h"

namespace ballmesh::importers::surface {

// The surface a union is measured against: a closed mesh (with its shells and check points
// spread on it by area), or a point set (its points are the check points).
struct Target {
  const Mesh* mesh = nullptr;               // null for a point set
  std::unique_ptr<ClosestPoints> closest;   // on `mesh`
  std::optional<Shells> shells;             // when the mesh is closed and oriented
  std::vector<double> check;                // check points, 3 doubles each
  std::vector<std::uint32_t> check_triangle;  // the mesh triangle each lies on (a mesh only)
  std::size_t check_vertices = 0;           // the mesh's vertices, at the end of `check`
  std::unique_ptr<PointGrid> point_grid;    // over `check`, for a point set
  bool has_topology = false;
  Topology topology;
  double diagonal = 0;
  double tolerance = 0;          // the bound, absolute
  double measure_tolerance = 0;  // the union meshes' build tolerance
};

// A union shell the surface does not have (or a surface shell the union lacks), and where.
struct Defect {
  std::string what;
  std::array<double, 3> lo{}, hi{};  // its box
  std::vector<double> vertices;      // union mesh vertices on it (3 doubles each)
  bool local = false;                // a box around the defect alone, not a whole shell's
  bool extra_void = false;           // a void of the union the surface does not have
  double fill_radius = 0;            // extra_void: a ball this large at the box's centre holds it
};

struct UnionMeasure {
  Topology topology;
  Mesh mesh;                            // the union's, at the measure tolerance
  std::vector<double> check_distance;   // per check point, to the union's mesh
  std::vector<Closest> vertex_closest;  // per union mesh vertex, on the surface
  double surface_to_union = 0, union_to_surface = 0;
  std::array<double, 3> worst_surface_point{}, worst_union_point{};
  bool topology_matches = false;  // false without a target
  bool within = false;            // max distance + measure tolerance <= tolerance
  std::vector<Defect> defects;
  std::vector<double> filled_void_boxes;  // build_mesh's (BuildStats), 6 doubles each
  std::vector<std::string> left_out;    // build_mesh's message for each ball taken out
  double distance() const noexcept { return surface_to_union > union_to_surface ? surface_to_union : union_to_surface; }
};

// Meshes `balls` at target.measure_tolerance and measures it. A ball build_mesh names as one
// it cannot mesh (an Internal or MeshCheckFailed status) is taken out of `balls` and the
// rest built again, up to 16 times (each recorded in out.left_out); other errors are returned.
[[nodiscard]] Status measure_union(Context& context, const Target& target, Balls& balls, UnionMeasure& out);

// Appends the mesh's vertices to the check points (target.check_vertices), when there are at
// most `at_most` of them: a sharp corner is a vertex, a narrow place that points by area
// seldom hit, and where the union falls farthest behind the surface.
void add_vertex_check_points(Target& target, std::size_t at_most);

// "b0 components, b1 tunnels, b2 voids".
std::string topology_text(const Topology& t);
std::string point_text(const std::array<double, 3>& p);

}  // namespace ballmesh::importers::surface
