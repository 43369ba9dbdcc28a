// SPDX-License-Identifier: GPL-3.0-or-later
// polar_balls() and from_surface() for Python: balls from a mesh or an oriented point set.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/importers/surface_balls.h>

#include "ball_arrays.h"
#include "mesh_object.h"
#include "bindings.h"
#include "python_context.h"
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

namespace {

// The surface from a file (any mesh the importers read: .obj, .ply, .off, .stl, .glb, ...,
// or a point set with normals), or from arrays: positions (m, 3), triangles (k, 3) or None
// for a point set, normals (m, 3) or None.
importers::SurfaceInput surface_from_python(const py::object& path, const py::object& positions,
                                            const py::object& triangles, const py::object& normals) {
  importers::SurfaceInput surface;
  if (path.is_none() == positions.is_none())
    invalid_argument("give the surface either as a path or as positions= (with triangles= and/or normals=)");
  if (!path.is_none()) {
    if (!triangles.is_none() || !normals.is_none())
      invalid_argument("triangles and normals go with positions=, not with a path");
    const std::string file = path_text(path);
    Status status;
    {
      py::gil_scoped_release released;
      status = importers::import_surface_file(file, surface);
    }
    check(status);
    return surface;
  }
  real_matrix(positions, 3, "positions", surface.positions);
  if (!normals.is_none()) real_matrix(normals, 3, "normals", surface.normals);
  if (!triangles.is_none()) {
    std::vector<double> t;
    real_matrix(triangles, 3, "triangles", t);
    surface.triangles.reserve(t.size());
    const double count = double(surface.positions.size() / 3);
    for (double v : t) {
      if (!(v >= 0 && v < count) || v != double(std::uint32_t(v)))
        invalid_argument("triangles: expected vertex indices in 0.." + std::to_string(surface.positions.size() / 3) +
                         " (exclusive)");
      surface.triangles.push_back(std::uint32_t(v));
    }
  }
  return surface;
}

importers::InsideTest inside_test(const std::string& name) {
  importers::InsideTest out;
  if (!importers::parse_inside_test_name(name, out))
    invalid_argument("inside: expected \"auto\", \"mesh\", \"normals\" or \"powercrust\", got \"" + name + "\"");
  return out;
}

py::object polar(const py::object& path, const py::object& positions, const py::object& triangles,
                 const py::object& normals, std::uint32_t samples, std::uint64_t seed, const std::string& inside,
                 double min_radius, bool with_report) {
  importers::SurfaceInput surface = surface_from_python(path, positions, triangles, normals);
  importers::PolarBallOptions options;
  options.samples = samples;
  options.seed = seed;
  options.inside = inside_test(inside);
  options.min_radius = min_radius;
  Balls balls;
  importers::PolarBallReport report;
  Status status;
  {
    py::gil_scoped_release released;
    status = importers::polar_balls(surface, options, balls, &report);
  }
  check(status);
  py::array_t<double> out = array_from(std::move(balls.xyzr), 4);
  if (!with_report) return std::move(out);
  py::dict r;
  r["inside"] = importers::inside_test_name(report.inside);
  r["samples"] = report.samples;
  r["duplicate_samples"] = report.duplicate_samples;
  r["inner_poles"] = report.inner_poles;
  r["samples_without_inner_pole"] = report.samples_without_inner_pole;
  r["dropped_small"] = report.dropped_small;
  r["balls"] = report.balls;
  r["diagonal"] = report.diagonal;
  r["notes"] = report.notes;
  return py::make_tuple(out, r);
}

py::object from_surface(const py::object& path, const py::object& positions, const py::object& triangles,
                        const py::object& normals, double surface_tolerance, double surface_tolerance_abs,
                        bool adaptive, std::uint32_t samples, std::uint32_t max_samples, std::uint32_t check_points,
                        double simplify, std::uint32_t max_balls, std::int32_t expect_genus, std::uint64_t seed,
                        const std::string& inside, int threads, const py::object& progress, bool with_report) {
  importers::SurfaceInput surface = surface_from_python(path, positions, triangles, normals);
  importers::SurfaceBallOptions options;
  options.surface_tolerance = surface_tolerance;
  options.surface_tolerance_abs = surface_tolerance_abs;
  options.adaptive = adaptive;
  options.polar.samples = samples;
  options.polar.seed = seed;
  options.polar.inside = inside_test(inside);
  options.max_samples = max_samples;
  options.check_points = check_points;
  options.simplify = simplify;
  options.max_balls = max_balls;
  options.expect_genus = expect_genus;
  Balls balls;
  importers::SurfaceBallReport report;
  PythonCall call(threads, progress);
  call.run([&](Context& context) { return importers::surface_balls(context, surface, options, balls, &report); });
  py::array_t<double> out = array_from(std::move(balls.xyzr), 4);
  if (!with_report) return std::move(out);
  py::dict r;
  r["balls"] = report.balls;
  r["samples"] = report.samples;
  r["rounds"] = report.rounds.size();
  r["converged"] = report.converged;
  r["within_tolerance"] = report.within_tolerance;
  r["topology_matches"] = report.topology_matches;
  r["tolerance"] = report.tolerance;
  r["distance"] = report.distance();
  r["surface_to_union"] = report.surface_to_union;
  r["union_to_surface"] = report.union_to_surface;
  r["union_topology"] = topology_dict(report.union_topology);
  r["surface_topology"] = report.has_target ? py::object(topology_dict(report.surface_topology)) : py::object(py::none());
  r["polar_balls"] = report.polar_balls;
  r["differences"] = report.differences;
  r["notes"] = report.notes;
  r["seconds_total"] = report.seconds_total;
  return py::make_tuple(out, r);
}

}  // namespace

void register_surface(py::module_& m) {
  m.def("polar_balls", &polar, py::arg("path") = py::none(), py::kw_only(), py::arg("positions") = py::none(),
        py::arg("triangles") = py::none(), py::arg("normals") = py::none(), py::arg("samples") = 4000u,
        py::arg("seed") = std::uint64_t(1), py::arg("inside") = "auto", py::arg("min_radius") = 0.0,
        py::arg("report") = false,
        R"(The polar balls of a surface (C++ ballmesh::importers::polar_balls): one round, no check.

The surface: a mesh or point file path (.obj, .ply, .off, .stl, .glb/.gltf), or positions=
(m, 3) with triangles= (k, 3) for a mesh or normals= (m, 3) for an oriented point set.
samples: surface points sampled by area (4000). seed: their draw. inside: "auto", "mesh",
"normals" or "powercrust" (how inner poles are told). min_radius: smaller balls dropped.
Returns float64 (n, 4); with report=True, (balls, report dict).)");
  m.def("from_surface", &from_surface, py::arg("path") = py::none(), py::kw_only(), py::arg("positions") = py::none(),
        py::arg("triangles") = py::none(), py::arg("normals") = py::none(), py::arg("surface_tolerance") = 5e-3,
        py::arg("surface_tolerance_abs") = 0.0, py::arg("adaptive") = true, py::arg("samples") = 1000u,
        py::arg("max_samples") = 200'000u, py::arg("check_points") = 20'000u, py::arg("simplify") = 0.0,
        py::arg("max_balls") = 0u, py::arg("expect_genus") = -1, py::arg("seed") = std::uint64_t(1),
        py::arg("inside") = "auto", py::arg("threads") = 0, py::arg("progress") = py::none(),
        py::arg("report") = false,
        R"(Balls whose union follows a surface within a bound (C++ ballmesh::importers::surface_balls,
`ballmesh convert --from-surface`): rounds of polar balls, each measured against the surface.

The surface as for polar_balls. surface_tolerance: the two-sided distance bound as a fraction
of the surface's bounding-box diagonal (5e-3); surface_tolerance_abs: absolute instead (> 0
overrides). adaptive: add samples where the bound fails. samples: the first round's (1000);
max_samples: the most. check_points: surface points the distance is measured at.
simplify (> 1: about that many times fewer balls) and max_balls (> 0: at most that many)
trade balls for distance within the bound. expect_genus: a point set's genus, when known.
threads, progress: as for build_mesh.
Returns float64 (n, 4); with report=True, (balls, report) where report says whether it
"converged", the "distance" reached against "tolerance", the topologies and "differences".
Not converging is not an error: read the report.)");
}

}  // namespace ballmesh::python
