// SPDX-License-Identifier: GPL-3.0-or-later
// The union of inner polar balls of a surface: samples, poles, the inside test, the balls
// (the stages are in polar_stages.cpp).
#include <ballmesh/importers/polar_balls.h>

#include <new>
#include <optional>

#include <ballmesh/mesh_topology.h>

#include "polar/delaunay_poles.h"
#include "polar/polar_stages.h"

namespace ballmesh::importers {

const char* inside_test_name(InsideTest test) noexcept {
  switch (test) {
    case InsideTest::Auto: return "auto";
    case InsideTest::Mesh: return "mesh";
    case InsideTest::Normals: return "normals";
    case InsideTest::PowerCrust: return "powercrust";
  }
  return "auto";
}

bool parse_inside_test_name(std::string_view name, InsideTest& out) noexcept {
  for (const InsideTest t : {InsideTest::Auto, InsideTest::Mesh, InsideTest::Normals, InsideTest::PowerCrust})
    if (name == inside_test_name(t)) {
      out = t;
      return true;
    }
  return false;
}

Status polar_balls(const SurfaceInput& surface, const PolarBallOptions& options, Balls& out,
                   PolarBallReport* report_out) noexcept {
  out.xyzr.clear();
  PolarBallReport report;
  try {
    if (!(options.min_radius >= 0 && options.min_radius < 1))
      return {StatusCode::InvalidArgument, "min_radius must be a fraction of the diagonal in [0, 1)"};
    if (Status st = polar::check_surface(surface); !st.ok()) return st;

    Mesh mesh;  // the surface as a mesh, when it has triangles
    bool closed = false, oriented = true;
    if (!surface.triangles.empty()) {
      mesh.positions = surface.positions;
      mesh.triangles = surface.triangles;
      const MeshTopologyReport topo = analyze_mesh_topology(mesh);
      closed = topo.closed_manifold();
      oriented = topo.misoriented_edges == 0;
      if (!closed) report.notes.push_back(polar::open_mesh_note(topo));
    }
    polar::Samples samples = polar::samples_of(surface, mesh, options);
    report.duplicate_samples = polar::remove_duplicates(samples);
    report.inside = polar::choose_test(!surface.triangles.empty(), samples, options.inside, closed, oriented);
    const std::size_t n = samples.size();
    report.samples = n;

    polar::DelaunayPoles poles;
    if (n < 4 || !polar::compute_poles(samples.points, poles))
      return {StatusCode::DegenerateInput, "the samples span no volume (" + std::to_string(n) +
                                               " distinct points, all on one plane or fewer than 4)"};
    std::optional<polar::MeshSide> side;
    if (report.inside == InsideTest::Mesh) side.emplace(mesh);
    const std::vector<bool> inner = polar::inner_pole_cells(report.inside, samples, poles, side ? &*side : nullptr, report);
    report.diagonal = polar::bounding_diagonal(samples.points);
    polar::collect_balls(poles, inner, options.min_radius * report.diagonal, out, report);
    if (out.xyzr.empty())
      return {StatusCode::DegenerateInput, "no inner polar ball was found" +
                                               std::string(report.dropped_small ? " above the minimum radius" : "")};
    if (report.samples_without_inner_pole)
      report.notes.push_back(std::to_string(report.samples_without_inner_pole) + " samples had no pole inside");
    if (report_out) *report_out = std::move(report);
    return Status::success();
  } catch (const polar::StageFailure& f) {
    out.xyzr.clear();
    return Status::failure(f.status.code, f.status.message);
  } catch (const std::bad_alloc&) {
    out.xyzr.clear();
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    out.xyzr.clear();
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  }
}

}  // namespace ballmesh::importers
