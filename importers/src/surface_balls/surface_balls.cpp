// SPDX-License-Identifier: GPL-3.0-or-later
// surface_balls(): the surface prepared as a target, the adaptive rounds, fewer balls, the
// report.
#include <ballmesh/importers/surface_balls.h>

#include <chrono>
#include <cmath>
#include <new>
#include <optional>

#include <ballmesh/mesh_topology.h>
#include <ballmesh/surface.h>

#include "common/weld.h"
#include "polar/polar_stages.h"
#include "surface_balls/adaptive_sampling.h"
#include "surface_balls/ball_cover.h"

namespace ballmesh::importers {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Status check_options(const SurfaceBallOptions& o) {
  if (!(o.surface_tolerance > 0 && o.surface_tolerance < 1))
    return {StatusCode::InvalidArgument, "surface_tolerance must be a fraction of the diagonal in (0, 1)"};
  if (!(o.surface_tolerance_abs >= 0) || !std::isfinite(o.surface_tolerance_abs))
    return {StatusCode::InvalidArgument, "surface_tolerance_abs must be 0 or a positive distance"};
  if (!(o.epsilon > 0 && o.epsilon <= 2)) return {StatusCode::InvalidArgument, "epsilon must be in (0, 2]"};
  if (!(o.simplify == 0 || (o.simplify >= 1 && o.simplify <= 4)))
    return {StatusCode::InvalidArgument, "simplify must be 0 (off) or a scale factor in [1, 4]"};
  if (o.check_points < 100) return {StatusCode::InvalidArgument, "check_points must be at least 100"};
  if (o.max_samples < 4) return {StatusCode::InvalidArgument, "max_samples must be at least 4"};
  if (o.expect_genus < -1) return {StatusCode::InvalidArgument, "expect_genus must be -1 (none) or a genus >= 0"};
  if (!(o.polar.min_radius >= 0 && o.polar.min_radius < 1))
    return {StatusCode::InvalidArgument, "min_radius must be a fraction of the diagonal in [0, 1)"};
  return Status::success();
}

void differences_of(const surface::Target& target, const surface::UnionMeasure& m, std::vector<std::string>& out) {
  out.clear();
  if (target.has_topology && !m.topology_matches)
    out.push_back("topology: the union has " + surface::topology_text(m.topology) + ", the surface " +
                  surface::topology_text(target.topology));
  for (const surface::Defect& d : m.defects) out.push_back(d.what);
  const double want = target.tolerance - target.measure_tolerance;
  if (m.surface_to_union > want)
    out.push_back("distance: a surface point " + std::to_string(m.surface_to_union) + " from the union at " +
                  surface::point_text(m.worst_surface_point));
  if (m.union_to_surface > want)
    out.push_back("distance: a union point " + std::to_string(m.union_to_surface) + " from the surface at " +
                  surface::point_text(m.worst_union_point));
}

// The surface made ready: welded when welding closes a soup; its check points, shells and
// topology (the target); the report's fields that depend on the surface alone.
struct Prepared {
  Mesh mesh;
  bool closed = false, oriented = true;
  SurfaceInput welded_surface;
  const SurfaceInput* input = nullptr;  // the surface, or welded_surface
  surface::Target target;               // points into `mesh`: a Prepared stays where it was made
};

Status prepare(const SurfaceInput& surface, const SurfaceBallOptions& options, SurfaceBallReport& report, Prepared& p) {
  if (Status st = polar::check_surface(surface); !st.ok()) return st;
  if (surface.positions.empty()) return {StatusCode::InvalidArgument, "the surface has no points"};
  Mesh& mesh = p.mesh;
  bool& closed = p.closed;
  bool& oriented = p.oriented;
  surface::Target& target = p.target;
  // The surface as a mesh; a soup that welding closes is welded.
  if (!surface.triangles.empty()) {
    mesh.positions = surface.positions;
    mesh.triangles = surface.triangles;
    MeshTopologyReport topo = analyze_mesh_topology(mesh);
    if (!topo.closed_manifold()) {
      Mesh w = mesh;
      detail::weld_equal_positions(w);
      const MeshTopologyReport wt = analyze_mesh_topology(w);
      if (wt.closed_manifold()) {
        report.welded = true;
        report.notes.push_back("the mesh was a triangle soup: " + std::to_string(mesh.vertex_count() - w.vertex_count()) +
                               " repeated positions were welded");
        mesh = std::move(w);
        topo = wt;
      }
    }
    closed = topo.closed_manifold();
    oriented = topo.misoriented_edges == 0;
    if (!closed) report.notes.push_back(polar::open_mesh_note(topo) + ": its topology is unknown");
  }
  p.input = &surface;
  if (report.welded) {
    p.welded_surface.positions = mesh.positions;
    p.welded_surface.triangles = mesh.triangles;
    p.input = &p.welded_surface;
  }

  // The target: the mesh's shells and check points, or the points themselves.
  target.diagonal = polar::bounding_diagonal(p.input->positions);
  if (!(target.diagonal > 0)) return {StatusCode::DegenerateInput, "the surface's points are all at one position"};
  target.tolerance = options.surface_tolerance_abs > 0 ? options.surface_tolerance_abs : options.surface_tolerance * target.diagonal;
  target.measure_tolerance = target.tolerance / 4;
  if (!mesh.triangles.empty()) {
    target.mesh = &mesh;
    target.closest = std::make_unique<surface::ClosestPoints>(mesh);
    SurfaceSamples check;
    if (Status st = sample_surface(mesh, options.check_points, options.polar.seed + 1, check); !st.ok()) return st;
    target.check = std::move(check.positions);
    target.check_triangle = std::move(check.triangle);
    surface::add_vertex_check_points(target, 10 * std::size_t(options.check_points));  // as in the rounds' redraws
    if (closed) {
      target.shells = surface::find_shells(mesh);
      target.topology = surface::solid_topology(*target.shells);
      target.has_topology = true;
      report.target_from_mesh = true;
    }
  } else {
    target.check = p.input->positions;
    target.point_grid = std::make_unique<surface::PointGrid>(target.check, target.diagonal / std::sqrt(double(target.check.size() / 3)));
  }
  if (!target.has_topology && options.expect_genus >= 0) {
    target.topology = {1, std::uint32_t(options.expect_genus), 0};
    target.has_topology = true;
  }
  report.has_target = target.has_topology;
  report.surface_topology = target.topology;
  report.diagonal = target.diagonal;
  report.tolerance = target.tolerance;
  report.measure_tolerance = target.measure_tolerance;
  return Status::success();
}

// Fewer balls when asked for, then the report's fields of the balls given out. `polar_measure`
// is the measure of `polar_balls`; `polar_converged` says whether they keep the surface.
Status finish(Context& context, const surface::Target& target, const SurfaceBallOptions& options, Balls polar_balls,
              const surface::UnionMeasure& polar_measure, bool polar_converged, Balls& out, SurfaceBallReport& report) {
  report.polar_balls = polar_balls.size();
  report.polar_topology = polar_measure.topology;
  report.polar_distance = polar_measure.distance();
  const surface::UnionMeasure* final_measure = &polar_measure;
  surface::CoverResult cover;
  bool converged = polar_converged;
  if (options.simplify > 1 || options.max_balls > 0) {
    const auto t = Clock::now();
    surface::CoverRequest request;
    request.scale = options.simplify > 1 ? options.simplify : 1;
    request.max_balls = options.max_balls;
    request.keep_distance = options.simplify <= 1;
    if (Status st = surface::cover_with_fewer_balls(context, target, polar_balls, request, cover); !st.ok()) return st;
    report.seconds_simplify = since(t);
    report.uncovered_points = cover.uncovered;
    report.cover_slack = cover.slack;
    report.bridging_balls = cover.bridging;
    report.added_back_balls = cover.added_back;
    report.cover_balls = cover.cover;
    for (std::string& note : cover.notes) report.notes.push_back(std::move(note));
    out = std::move(cover.balls);
    final_measure = &cover.measure;
    // Simplifying trades distance for balls (the report says how much); the topology must hold.
    const bool topology_ok = cover.measure.topology_matches || !target.has_topology;
    // With max_balls too few for the bound, the distance reached is the answer (reported).
    const bool bound_out_of_reach = options.max_balls > 0 && (cover.slack > target.tolerance - target.measure_tolerance ||
                                                              out.size() >= options.max_balls);
    converged = topology_ok && (options.simplify > 1 || bound_out_of_reach || cover.measure.within);
  } else {
    out = std::move(polar_balls);
  }
  const surface::UnionMeasure& m = *final_measure;
  report.balls = out.size();
  report.union_topology = m.topology;
  report.surface_to_union = m.surface_to_union;
  report.union_to_surface = m.union_to_surface;
  report.check_points = target.check.size() / 3 - target.check_vertices;
  report.check_vertices = target.check_vertices;
  report.topology_matches = target.has_topology && m.topology_matches;
  report.within_tolerance = m.within;
  report.converged = converged;
  differences_of(target, m, report.differences);
  return Status::success();
}

// Runs `stages`, turning what they throw into a status; `out` is empty on every failure.
template <typename Stages>
Status guarded(Balls& out, Stages&& stages) noexcept {
  out = {};
  try {
    Status st = stages();
    if (!st.ok()) out = {};
    return st;
  } catch (const polar::StageFailure& f) {
    out = {};
    return Status::failure(f.status.code, f.status.message);
  } catch (const std::bad_alloc&) {
    out = {};
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    out = {};
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  }
}

}  // namespace

Status surface_balls(Context& context, const SurfaceInput& surface, const SurfaceBallOptions& options, Balls& out,
                     SurfaceBallReport* report_out) noexcept {
  return guarded(out, [&]() -> Status {
    SurfaceBallReport report;
    const auto t_start = Clock::now();
    if (Status st = check_options(options); !st.ok()) return st;
    Prepared prepared;
    if (Status st = prepare(surface, options, report, prepared); !st.ok()) return st;
    const Mesh& mesh = prepared.mesh;
    const SurfaceInput* input = prepared.input;
    surface::Target& target = prepared.target;  // the rounds may draw more check points

    // The first samples and the inside test, as polar_balls() takes them.
    polar::Samples first = polar::samples_of(*input, mesh, options.polar);
    const std::size_t duplicates = polar::remove_duplicates(first);
    const InsideTest test = polar::choose_test(!mesh.triangles.empty(), first, options.polar.inside, prepared.closed, prepared.oriented);
    std::optional<polar::MeshSide> side;
    if (test == InsideTest::Mesh) side.emplace(mesh);
    surface::SamplingInput sampling;
    sampling.mesh = mesh.triangles.empty() ? nullptr : &mesh;
    sampling.side = side ? &*side : nullptr;
    sampling.test = test;
    sampling.min_radius = options.polar.min_radius * polar::bounding_diagonal(first.points);
    // Adaptive rounds trust the inside test to put every centre inside: only the mesh's.
    sampling.adaptive = options.adaptive && sampling.mesh != nullptr && test == InsideTest::Mesh;
    if (options.adaptive && sampling.mesh && test != InsideTest::Mesh)
      report.notes.push_back(std::string("one round only: adaptive sampling needs the mesh inside test, and this one is ") +
                             inside_test_name(test));
    surface::SamplingResult sampled;
    if (Status st = surface::sample_adaptively(context, sampling, std::move(first), target, options, sampled); !st.ok()) return st;
    report.adaptive = sampling.adaptive;
    report.polar = sampled.polar;
    report.polar.duplicate_samples = duplicates;
    report.rounds = sampled.rounds;
    report.samples = sampled.samples.size();
    report.clipped_balls = sampled.clipped;
    report.pruned_balls = sampled.pruned;
    report.stray_balls = sampled.stray;
    if (!sampled.rounds.empty()) {
      report.touching_balls = sampled.rounds.back().touching;
      report.void_balls = sampled.rounds.back().void_fills;
    }
    for (const std::string& why : sampled.measure.left_out) report.notes.push_back("a polar ball was left out: " + why);
    report.seconds_sampling = sampled.seconds_sampling;
    report.seconds_measure = sampled.seconds_measure;

    if (Status st = finish(context, target, options, std::move(sampled.balls), sampled.measure, sampled.converged, out, report);
        !st.ok())
      return st;
    if (!sampled.converged && sampling.adaptive)
      report.notes.push_back("adaptive sampling stopped at " + std::to_string(report.samples) + " samples without converging");
    report.seconds_total = since(t_start);
    if (report_out) *report_out = std::move(report);
    return Status::success();
  });
}

Status fewer_surface_balls(Context& context, const SurfaceInput& surface, const Balls& polar_balls,
                           const SurfaceBallOptions& options, Balls& out, SurfaceBallReport* report_out) noexcept {
  return guarded(out, [&]() -> Status {
    SurfaceBallReport report;
    const auto t_start = Clock::now();
    if (Status st = check_options(options); !st.ok()) return st;
    if (!(options.simplify > 1 || options.max_balls > 0))
      return {StatusCode::InvalidArgument, "fewer_surface_balls needs simplify > 1 or max_balls > 0"};
    if (polar_balls.size() == 0) return {StatusCode::InvalidArgument, "no polar balls were given"};
    for (std::size_t b = 0; b < polar_balls.size(); ++b) {
      const double* x = &polar_balls.xyzr[4 * b];
      if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) && x[3] > 0 && std::isfinite(x[3])))
        return {StatusCode::InvalidArgument, "polar ball " + std::to_string(b) + " is not a finite ball of positive radius"};
    }
    Prepared prepared;
    if (Status st = prepare(surface, options, report, prepared); !st.ok()) return st;
    // The given balls measured as the adaptive rounds measure theirs: the cover starts from
    // the balls the mesher keeps.
    const auto t_measure = Clock::now();
    Balls measured = polar_balls;
    surface::UnionMeasure m;
    if (Status st = surface::measure_union(context, prepared.target, measured, m); !st.ok())
      return {st.code, "the union of the given balls: " + st.message};
    report.seconds_measure = since(t_measure);
    for (const std::string& why : m.left_out) report.notes.push_back("a given ball was left out: " + why);
    const bool keeps = (m.topology_matches || !prepared.target.has_topology) && m.within;
    if (!keeps) report.notes.push_back("the given balls do not keep the surface themselves");
    if (Status st = finish(context, prepared.target, options, std::move(measured), m, keeps, out, report); !st.ok()) return st;
    report.seconds_total = since(t_start);
    if (report_out) *report_out = std::move(report);
    return Status::success();
  });
}

}  // namespace ballmesh::importers
