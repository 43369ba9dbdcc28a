// SPDX-License-Identifier: GPL-3.0-or-later
// validate_mesh(): checks any triangle mesh against the union of balls it should bound, with
// Embree ray queries (DESIGN.md §7).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/build.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

struct ValidationOptions {
  std::uint32_t rays = 20000;            // rays from around the bounding sphere towards the object
  std::uint32_t parity_lines = 2000;     // random lines through the object, all crossings counted
  std::uint32_t inside_points = 20000;   // random points in the box: mesh parity vs point-in-union
  std::uint32_t surface_samples = 20000; // per direction of the two-sided distance
  // Union -> mesh, ball by ball: every ball gets this many probe points spread evenly over
  // its sphere (a lattice turned by a rotation drawn from the seed), and `surface_samples`
  // more points are shared out among the balls by the exposed area the probes found; every
  // boundary point where three spheres meet is checked too. So no exposed ball is left to
  // chance, however many balls there are. 0 turns the per-ball stage off. [Default: 32]
  std::uint32_t probes_per_ball = 32;
  std::uint32_t volume_samples = 200000; // Monte Carlo points for the union's volume
  std::uint64_t seed = 1;                // every sample follows from it: same input, same report
  // Deviation above which the mesh fails, in input units; 0: 1e-3 of the bounding-box
  // diagonal. [Limit: >= 0]
  double max_error = 0;
  // Also give every triangle's deviation (ValidationReport::triangle_deviation), e.g. to
  // colour the mesh by it.
  bool per_triangle = false;
};

struct ValidationReport {
  double diagonal = 0;   // of the balls' bounding box
  double threshold = 0;  // the max_error applied

  // Ray agreement: first hits on mesh and union from outside.
  std::uint64_t rays = 0, rays_hit_both = 0, rays_missed_both = 0;
  // Rays that hit one surface but not the other farther than the threshold from it: holes,
  // missing or extra shells. (Grazing rays within the threshold are counted apart.)
  std::uint64_t rays_mesh_only = 0, rays_union_only = 0, rays_grazing = 0;
  std::vector<std::array<double, 3>> one_sided_points;  // where (up to 32)
  // Deviation of the mesh's first hit from the union's boundary, over rays that hit both.
  double deviation_max = 0, deviation_mean = 0, deviation_rms = 0, deviation_p99 = 0;

  // Watertightness.
  std::uint64_t parity_lines = 0, parity_odd = 0;          // lines crossing the mesh an odd number of times
  std::uint64_t inside_points = 0, inside_disagree = 0;    // mesh parity differs from point-in-union

  // Two-sided distance from samples: mesh points to the union's boundary, and exposed
  // sphere points (inside no other ball) to the mesh.
  double mesh_to_union_max = 0, union_to_mesh_max = 0;
  // The mesh's vertices against the union's boundary: the largest |signed distance| of one
  // (outside: its distance; inside: its depth in the deepest ball). build_mesh puts every
  // vertex within 1e-9 of the diagonal; a mesh stored in floats is 1e-7 off. Reported only:
  // the pass/fail verdict is the threshold's.
  double vertex_offset_max = 0;
  // The ball whose exposed point is farthest from the mesh (UINT32_MAX when none was), and
  // how many balls and boundary points the per-ball stage looked at.
  std::uint32_t union_to_mesh_worst_ball = 0xFFFFFFFFu;
  std::uint64_t exposed_balls_probed = 0, boundary_points_checked = 0;

  // Volume and area: the mesh's exact, the union's by Monte Carlo with standard errors.
  double mesh_volume = 0, mesh_area = 0;
  double union_volume = 0, union_volume_stderr = 0, union_area = 0, union_area_stderr = 0;

  // Topology: the mesh's, and the union's (its dual complex's Betti numbers).
  bool closed_manifold = false;
  std::uint32_t mesh_shells = 0, mesh_genus = 0;
  Topology union_topology;
  // Voids so small that build_mesh may fill them (pieces of the union's boundary less than
  // twice 1e-1 of their largest radius, and than the threshold, across: the width under which
  // it fills a void its chords turn over): the mesh may have up to this many fewer shells.
  std::uint32_t fillable_voids = 0;

  bool passed = false;
  std::string failures;  // why not, one clause per failed check; empty when passed

  // With ValidationOptions::per_triangle: per triangle, the distance from its centroid to the
  // union's boundary (exact outside, an upper bound inside, as for the mesh samples above).
  std::vector<float> triangle_deviation;
};

// Validates `mesh` (any closed or open triangle mesh) against the union of `balls`.
// Thread safety: one Context per thread.
[[nodiscard]] Status validate_mesh(Context& context, const BallsView& balls, const Mesh& mesh,
                                   const ValidationOptions& options,
                                   ValidationReport& report) noexcept;

// The report as a JSON object (stable key order, for tools).
std::string validation_report_json(const ValidationReport& report);

}  // namespace ballmesh
