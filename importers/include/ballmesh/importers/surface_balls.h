// SPDX-License-Identifier: GPL-3.0-or-later
// Balls from a surface that keep the surface: inner polar balls (polar_balls.h) of samples
// added where the union departs from the surface, until the union has the surface's topology
// and lies within a distance bound of it; then, optionally, far fewer balls that keep both.
//
// Adaptive sampling (a closed, consistently oriented mesh, soups welded first, and the mesh
// inside test; with another test asked for, one round is taken and reported): the first
// round takes `polar.samples` points by area. Each round computes the inner polar balls, the
// union's Betti numbers (ballmesh::union_topology) and its mesh at a quarter of the bound, and
// measures the two-sided distance at `check_points` points by area on the surface, at the
// surface's vertices (where there are at most ten times as many) and at every vertex of the
// union's mesh (exact closest points, CGAL AABB trees). Samples are added
//   - at surface points farther from the union than the bound,
//   - at the surface points closest to union points farther from the surface than the bound,
//   - while the topology differs: at surface points whose nearest sample is farther than
//     `epsilon` times the local feature size that the sample's poles estimate (the power
//     crust's epsilon-sampling condition), and at every surface point near a component, void
//     or tunnel that the union has and the surface does not (the union's shells are matched to
//     the surface's by closest points), where local spacing is halved each round. A tunnel
//     is placed by cutting the union's shell and the surface's into cubes of 8 (then 32)
//     times the bound and comparing each cube's genus; in such a cube samples go down to a
//     spacing floor that halves when rounds stall, at the surface points nearest the union's
//     vertices there too,
//   - around a surface point that is too far from the union although it is a sample (both
//     its poles lie outside, as at a sharp tip or rim, or where the part is thinner than the
//     spacing): on its triangle, towards each corner.
// With the mesh inside test, such a point also gets a ball that is not a polar ball: the
// largest found inside the surface on a ray from the point into the solid that comes within
// half the bound of it (the shrinking ball of Ma et al. 2012 on a smooth part; in the wedge at
// a rim or corner). It is kept from round to round, and each round joined to the nearest polar
// ball, when apart from all, by a chain of inside balls along the segment between their
// centres (at an ear tip thinner than the bound the ball is a piece of its own otherwise).
// A void of the union the surface does not have (a pocket between polar balls, or one too
// small for the mesh, which build_mesh fills and reports in BuildStats::filled_void_boxes)
// gets a ball that holds it, when that ball reaches out of the surface by at most half the
// bound; it is kept from round to round too.
// With the mesh inside test, a ball that reaches out of the surface by more than half the
// bound (at sharp convex edges, where polar balls cross the surface steeply) is shrunk
// towards the sample whose pole it is until it reaches out that far, and towards each of the
// samples when it is the pole of several (one copy each); the report counts them.
// Adaptive rounds also leave out a ball that reaches out of a larger one by at most a
// sixteenth of the bound (flat faces give crowds of nearly equal balls, whose slivers the
// mesher cannot always mesh).
// And while the union has more pieces than the surface has components, a piece within twice
// the bound's size that comes within the bound of another piece is left out: tips thinner
// than the bound (a low-poly ear) leave single polar balls apart, which more samples do not
// join, and the surface there stays within about the bound of the rest (the round's
// measurement checks). This is done before the touching balls join the polar balls, so that
// none joins a stray piece, and again after, for those that could not join.
// It stops when the union's Betti numbers equal the surface's (components: outward shells,
// voids: inward shells, tunnels: total genus) and the measured distance plus the measuring
// mesh's tolerance is within the bound, or at `max_samples`, after 40 rounds or after nine in
// a row that add no sample: the report then says what still differs and where, and
// `converged` is false.
//
// Fewer balls: `simplify` S > 1 is the scale axis transform (Giesen, Miklos, Pauly and
// Wormser 2009) in the discrete form of Miklos et al. 2010: the balls grown by S, the fewest
// of them (greedy set cover, most newly covered points first) whose grown union covers every
// surface check point to within the bound, shrunk back; small features the grown balls
// swallow are gone, and the distance grows with S (measured and reported). `max_balls` N: the
// fewest balls whose union is within the bound of every check point (the same cover at S = 1);
// when that takes more than N, the smallest slack whose cover fits in N is found by bisection.
// Either way the cover's pieces that the polar balls join are joined again, each by the path
// through the fewest polar balls in their overlap graph, and balls are then added back (those
// containing the selected union's deepest dents, and around defects) until the topology is the
// surface's again. With max_balls, balls added back must touch the selection (a ball apart
// would be a new piece), the cover's share of the N is searched for (down by what the bridges
// lacked, then by bisection; six measured covers at most, the converged one nearest the
// surface kept), and balls left to spare grow the union by its neighbours that bring the most
// check points within the bound, kept when the topology holds. The result is ordered largest
// first. A topology that cannot be kept within N balls is reported, not hidden.
//
// Point sets, and meshes that are not closed: one round with the power crust's labelling (or
// the normals); the surface's topology is unknown, so the union's is reported, and
// `expect_genus` G >= 0 sets a target of one component with G tunnels and no void.
// Distances are then to the points (union to surface: to the nearest point).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/build.h>
#include <ballmesh/context.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

struct SurfaceBallOptions {
  // The first round's sampling, the inside test and the minimum radius. With `adaptive`
  // false, the one and only round (polar_balls() exactly).
  PolarBallOptions polar = first_round();
  bool adaptive = true;
  // The bound on the two-sided distance between the union and the surface: absolute when
  // `surface_tolerance_abs` > 0, else this fraction of the surface's bounding-box diagonal.
  // [Limit: (0, 1)] [Default: 5e-3]
  double surface_tolerance = 5e-3;
  double surface_tolerance_abs = 0;
  // Adaptive sampling stops unconverged past this many samples. [Default: 200,000]
  std::uint32_t max_samples = 200'000;
  // Surface points the distance and the sampling condition are checked at (doubled when a
  // round finds nothing to add, up to 8 times as many). [Default: 20,000]
  std::uint32_t check_points = 20'000;
  // The epsilon of the sampling condition while the topology differs; halved when a round
  // finds nothing to add. [Limit: (0, 2]] [Default: 0.5]
  double epsilon = 0.5;
  // Scale axis factor: 0 or 1: off. [Limit: 0 or [1, 4]]
  double simplify = 0;
  // At most this many balls; 0: no limit.
  std::uint32_t max_balls = 0;
  // For point sets and open meshes: the genus the union should have (one component, no void);
  // -1: no target.
  std::int32_t expect_genus = -1;

  static PolarBallOptions first_round() noexcept {
    PolarBallOptions p;
    p.samples = 1000;
    return p;
  }
};

struct SurfaceBallRound {
  std::size_t samples = 0, balls = 0;
  Topology topology;
  double distance = 0;  // the two-sided distance measured this round (without the mesh's tolerance)
  std::size_t pruned = 0;   // balls within a sixteenth of the bound of a larger one, left out
  std::size_t clipped = 0;  // balls shrunk to reach out of the surface by at most half the bound
  std::size_t stray = 0;    // balls of small stray pieces left out (see above)
  std::size_t touching = 0;    // balls touching the surface where no polar ball reaches, with their joins
  std::size_t void_fills = 0;  // balls over voids the surface does not have
  std::size_t added = 0;  // samples added after it
  double seconds = 0;
};

struct SurfaceBallReport {
  PolarBallReport polar;               // the last round's polar balls
  std::vector<SurfaceBallRound> rounds;
  bool adaptive = false;               // the rounds added samples (a mesh, options.adaptive)
  std::size_t samples = 0;             // used in the last round
  std::size_t polar_balls = 0;         // before simplification
  std::size_t clipped_balls = 0;       // of those, shrunk to the surface (sharp edges)
  std::size_t pruned_balls = 0;        // polar balls left out as near duplicates of larger ones
  std::size_t stray_balls = 0;         // polar balls of small stray pieces left out
  std::size_t touching_balls = 0;      // of the last round: balls touching the surface (see above)
  std::size_t void_balls = 0;          // of the last round: balls over voids (see above)
  std::size_t balls = 0;               // given out
  bool has_target = false;             // the surface's topology is known (or expected)
  bool target_from_mesh = false;       // known from a closed mesh (else from expect_genus)
  Topology surface_topology;           // the target, when has_target
  Topology polar_topology;             // of the union before simplification
  Topology union_topology;             // of the union given out
  bool welded = false;                 // the mesh was a soup: equal positions were welded
  double diagonal = 0;                 // of the surface's bounding box
  double tolerance = 0;                // the distance bound, absolute
  double measure_tolerance = 0;        // the measuring mesh's tolerance (distances are within it)
  // Measured two-sided distance, surface to union and union to surface (the balls given out).
  double surface_to_union = 0, union_to_surface = 0;
  double polar_distance = 0;           // the same, max of both, before simplification
  std::size_t check_points = 0;        // surface points by area the distances were measured at
  std::size_t check_vertices = 0;      // and the surface's vertices (all, when at most ten times check_points)
  std::size_t uncovered_points = 0;    // check points no grown ball covers (simplify)
  double cover_slack = 0;              // max_balls: the slack the cover was found with
  std::size_t cover_balls = 0;         // fewer balls: the cover's, before the repairs below
  std::size_t bridging_balls = 0;      // added to join pieces the polar balls join
  std::size_t added_back_balls = 0;    // added where the topology (or the bound) still failed, or to spare
  bool topology_matches = false;       // union_topology equals surface_topology (false without a target)
  bool within_tolerance = false;       // max distance + measure_tolerance <= tolerance
  // The topology holds (with a target) and the bound does, except where fewer balls were asked
  // for: with simplify the distance is only reported, and so it is with max_balls when the
  // limit binds (the cover needed a larger slack, or the balls added back reached the limit).
  bool converged = false;
  std::vector<std::string> differences;  // what still differs, and where
  std::vector<std::string> notes;
  double seconds_sampling = 0;  // samples, poles and balls over all rounds
  double seconds_measure = 0;   // union meshes and distances over all rounds
  double seconds_simplify = 0;
  double seconds_total = 0;
  double distance() const noexcept { return surface_to_union > union_to_surface ? surface_to_union : union_to_surface; }
};

// The balls of `surface` as described above, in a canonical order (polar: by Delaunay cell;
// simplified: largest first): the same surface and options give the same balls, bit for bit,
// whatever context.hooks().parallel_for. Unconverged is not an error: check report.converged
// (the balls are then the last round's). InvalidArgument for bad options; the errors of
// polar_balls() otherwise; Cancelled when the progress callback says so.
[[nodiscard]] Status surface_balls(Context& context, const SurfaceInput& surface, const SurfaceBallOptions& options,
                                   Balls& out, SurfaceBallReport* report = nullptr) noexcept;

// The fewer-balls stage alone (options.simplify > 1 or options.max_balls > 0), on
// `polar_balls`: the balls surface_balls() gave for this surface without simplify and
// max_balls, so that several ball counts of one surface (levels of a proxy) share one set of
// adaptive rounds. Given those balls and the same other options, the balls are those
// surface_balls() gives with simplify or max_balls, bit for bit, when its rounds kept their
// check points (its report.check_points == options.check_points: rounds that stall draw more,
// and the fewer-balls stage then measures on those; here it measures on options.check_points
// drawn as the first round draws them). The report has no rounds and no samples; polar_balls,
// polar_topology and polar_distance describe the given balls (measured again). InvalidArgument
// for bad options or balls; otherwise as surface_balls().
[[nodiscard]] Status fewer_surface_balls(Context& context, const SurfaceInput& surface, const Balls& polar_balls,
                                         const SurfaceBallOptions& options, Balls& out,
                                         SurfaceBallReport* report = nullptr) noexcept;

}  // namespace ballmesh::importers
