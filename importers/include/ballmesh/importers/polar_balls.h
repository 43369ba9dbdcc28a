// SPDX-License-Identifier: GPL-3.0-or-later
// Balls from a surface: the union of inner polar balls of surface samples (Amenta and
// Kolluri, "The medial axis of a union of balls"; the construction behind the seed paper's
// results). For each sample, its poles are the farthest vertices of its Voronoi cell on
// either side; the inner pole's ball, centred there and passing through the sample, is the
// Delaunay circumball of the pole's cell. Their union approximates the solid the samples
// bound, and its topology, when the samples are dense enough.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

// How a pole is told to be inside.
enum class InsideTest : std::uint8_t {
  Auto,        // Mesh for a closed, consistently oriented mesh; Normals for an open but
               // consistently oriented one (its triangles' normals) or a point set with
               // normals; else PowerCrust
  Mesh,        // the pole lies inside the closed mesh (CGAL Side_of_triangle_mesh)
  Normals,     // the pole lies behind its sample's outward normal
  PowerCrust,  // Amenta, Choi and Kolluri's labelling: poles at infinity are outside, a
               // sample's two poles are on opposite sides, deeply intersecting balls alike
};

const char* inside_test_name(InsideTest test) noexcept;  // "auto", "mesh", "normals", "powercrust"
bool parse_inside_test_name(std::string_view name, InsideTest& out) noexcept;

struct PolarBallOptions {
  // For a mesh: points spread uniformly by area, from `seed` (the same on every platform).
  // 0: the mesh's vertices are the samples. A point set's points are always its samples.
  std::uint32_t samples = 4000;
  std::uint64_t seed = 1;
  InsideTest inside = InsideTest::Auto;
  // Balls with a radius below this fraction of the samples' bounding-box diagonal are dropped
  // (the many tiny balls at sharp edges and noise). [Limit: [0, 1)] [Default: 0, keep all]
  double min_radius = 0;
};

struct PolarBallReport {
  InsideTest inside = InsideTest::Auto;  // the test used
  std::size_t samples = 0;               // distinct sample points
  std::size_t duplicate_samples = 0;     // samples at the position of an earlier one
  std::size_t inner_poles = 0;           // over all samples (a pole can serve several)
  std::size_t samples_without_inner_pole = 0;
  std::size_t dropped_small = 0;         // balls under min_radius
  std::size_t balls = 0;                 // distinct balls given out
  double diagonal = 0;                   // of the samples' bounding box
  std::vector<std::string> notes;
};

// The union of inner polar balls of `surface`. Balls come out in a canonical order: the
// same surface and options give the same balls, bit for bit. InvalidArgument for bad
// options or an inside test the input cannot serve (Mesh without a closed mesh, Normals
// without normals or triangles); DegenerateInput when the samples span no volume.
[[nodiscard]] Status polar_balls(const SurfaceInput& surface, const PolarBallOptions& options, Balls& out,
                                 PolarBallReport* report = nullptr) noexcept;

}  // namespace ballmesh::importers
