// SPDX-License-Identifier: GPL-3.0-or-later
// validate() for Python: validate_mesh's report as a dict.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <ballmesh/validate.h>

#include "ball_arrays.h"
#include "bindings.h"
#include "mesh_object.h"
#include "python_context.h"

namespace py = pybind11;

namespace ballmesh::python {

namespace {

py::dict validate(const py::object& balls, const py::object& mesh, const py::object& triangles,
                  const py::object& centers, const py::object& radii, double max_error, std::uint32_t rays,
                  std::uint32_t parity_lines, std::uint32_t inside_points, std::uint32_t surface_samples,
                  std::uint32_t probes_per_ball, std::uint32_t volume_samples, std::uint64_t seed,
                  bool per_triangle, int threads, const py::object& progress) {
  const BallArrays given = balls_from_python(balls, centers, radii);
  MeshObject scratch;
  const MeshObject& checked = mesh_from_python(mesh, triangles, scratch);
  ValidationOptions options;
  options.max_error = max_error;
  options.rays = rays;
  options.parity_lines = parity_lines;
  options.inside_points = inside_points;
  options.surface_samples = surface_samples;
  options.probes_per_ball = probes_per_ball;
  options.volume_samples = volume_samples;
  options.seed = seed;
  options.per_triangle = per_triangle;
  ValidationReport report;
  PythonCall call(threads, progress);
  call.run([&](Context& context) { return validate_mesh(context, given.view, checked.mesh, options, report); });
  // The library's own JSON of the report: every field, with the names the CLI's --json uses.
  py::dict out = py::module_::import("json").attr("loads")(validation_report_json(report));
  if (per_triangle) out["triangle_deviation"] = array_from(std::move(report.triangle_deviation), 1);
  return out;
}

}  // namespace

void register_validate(py::module_& m) {
  m.def("validate", &validate, py::arg("balls"), py::arg("mesh"), py::arg("triangles") = py::none(), py::kw_only(),
        py::arg("centers") = py::none(), py::arg("radii") = py::none(), py::arg("max_error") = 0.0,
        py::arg("rays") = 20000u, py::arg("parity_lines") = 2000u, py::arg("inside_points") = 20000u,
        py::arg("surface_samples") = 20000u, py::arg("probes_per_ball") = 32u, py::arg("volume_samples") = 200000u,
        py::arg("seed") = std::uint64_t(1), py::arg("per_triangle") = false, py::arg("threads") = 0,
        py::arg("progress") = py::none(),
        R"(Checks a mesh against the union of balls with Embree ray queries (C++ ballmesh::validate_mesh).

validate(balls, mesh) with a ballmesh.Mesh, or validate(balls, vertices, triangles) with
arrays (m, 3) and (k, 3). balls=None with centers= and radii= works as for build_mesh.
max_error: the deviation above which the mesh fails, in the balls' units (0 = 1e-3 of the
    balls' bounding-box diagonal).
rays, parity_lines, inside_points, surface_samples, probes_per_ball, volume_samples, seed:
    the sampling (defaults as the C++ ValidationOptions); the same inputs give the same report.
per_triangle: also return "triangle_deviation", float32 (k,): each triangle centroid's
    distance to the union's boundary.

Returns the report as a dict ("passed", "failures", deviations, topology, volumes: the
keys of `ballmesh validate --json`). A mesh that fails is not an error: read "passed".)");
}

}  // namespace ballmesh::python
