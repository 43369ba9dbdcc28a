// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh() and union_topology() for Python.
#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <ballmesh/build.h>

#include "ball_arrays.h"
#include "bindings.h"
#include "mesh_object.h"
#include "python_context.h"
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

MeshMode mesh_mode(const std::string& name) {
  if (name == "tolerance") return MeshMode::Tolerance;
  if (name == "paper") return MeshMode::Paper;
  invalid_argument("mode: expected \"tolerance\" or \"paper\", got \"" + name + "\"");
}

namespace {

std::unique_ptr<MeshObject> build(const py::object& balls, const py::object& centers, const py::object& radii,
                                  double tolerance, double relative_tolerance, const std::string& mode,
                                  std::uint64_t max_triangles, std::uint32_t tiles, int threads,
                                  const py::object& progress) {
  BuildOptions options;
  options.mode = mesh_mode(mode);
  options.tolerance = tolerance;
  options.relative_tolerance = relative_tolerance;
  options.max_triangles = max_triangles;
  options.tiles = tiles;
  const BallArrays given = balls_from_python(balls, centers, radii);
  auto out = std::make_unique<MeshObject>();
  PythonCall call(threads, progress);
  call.run([&](Context& context) { return build_mesh(context, given.view, options, out->mesh, &out->stats); });
  out->built = true;
  return out;
}

py::dict topology(const py::object& balls, const py::object& centers, const py::object& radii, int threads) {
  const BallArrays given = balls_from_python(balls, centers, radii);
  Topology t;
  std::uint32_t hidden = 0;
  PythonCall call(threads, py::none());
  call.run([&](Context& context) { return union_topology(context, given.view, t, &hidden); });
  py::dict d = topology_dict(t);
  d["hidden_balls"] = hidden;
  return d;
}

// How balls given from Python are read: in place or copied, as what scalar, at what stride.
py::dict ball_layout(const py::object& balls) {
  const BallArrays given = balls_from_python(balls, py::none(), py::none());
  py::dict d;
  d["copied"] = given.copied;
  d["scalar"] = given.view.scalar == BallsView::Scalar::Float32 ? "float32" : "float64";
  d["stride_bytes"] = given.copied ? 4 * sizeof(double) : given.view.stride_bytes;
  return d;
}

}  // namespace

void register_build(py::module_& m) {
  m.def("build_mesh", &build, py::arg("balls") = py::none(), py::kw_only(), py::arg("centers") = py::none(),
        py::arg("radii") = py::none(), py::arg("tolerance") = 0.0, py::arg("relative_tolerance") = 1e-3,
        py::arg("mode") = "tolerance", py::arg("max_triangles") = std::uint64_t(50'000'000),
        py::arg("tiles") = 0u, py::arg("threads") = 0, py::arg("progress") = py::none(),
        R"(The boundary of the union of balls as a closed triangle mesh (C++ ballmesh::build_mesh).

balls: (n, 4) array of x, y, z, r (float64 or float32 rows are read in place, other real
    dtypes are copied); or centers (n, 3) and radii (n,) instead.
tolerance: absolute, in the balls' units (>= 0; 0 = use relative_tolerance). Tolerances
    below 1e-7 of the diagonal are raised to it.
relative_tolerance: fraction of the union's bounding-box diagonal, used when tolerance is 0
    (> 0, default 1e-3).
mode: "tolerance" (the mesh lies within the tolerance of the union both ways) or "paper"
    (the seed paper's coarse surface; the tolerance is not used).
max_triangles: a build that would emit more fails with InvalidArgumentError (default 50 million).
tiles: split the build into this many tiles (0 = untiled); the mesh is the same bit for bit.
threads: 0 = all cores, 1 = the calling thread, n = at most n threads.
progress: None, or a callable (stage: str, fraction: float) -> bool | None; False cancels
    (CancelledError). Ctrl-C cancels too and raises KeyboardInterrupt.

Returns a ballmesh.Mesh with .stats. The GIL is released while it builds. The same balls
and options give the same mesh, bit for bit, whatever the thread count. Raises
InvalidArgumentError (bad balls: the message names the first), DegenerateInputError,
MeshCheckFailedError (no correct mesh could be made: never a wrong one), OutOfMemoryError.)");
  m.def("_ball_layout", &ball_layout, py::arg("balls"),
        "For tests: whether build_mesh would read these (n, 4) balls in place or copy them.");
  m.def("union_topology", &topology, py::arg("balls") = py::none(), py::kw_only(), py::arg("centers") = py::none(),
        py::arg("radii") = py::none(), py::arg("threads") = 0,
        R"(The union's Betti numbers without building a mesh: a dict of components (b0), tunnels (b1),
voids (b2) and hidden_balls (balls that add nothing to the union). Balls as for build_mesh.)");
}

}  // namespace ballmesh::python
