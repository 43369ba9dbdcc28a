// SPDX-License-Identifier: GPL-3.0-or-later
// import_rig() for Python: balls on a skeleton (glTF colliders on joints, JSON and CSV rigs)
// with the skeleton at rest, for tools that pose it themselves (the Blender add-on).
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ballmesh/importers/rig.h>

#include "ball_arrays.h"
#include "bindings.h"
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

namespace {

py::tuple import_rig(const py::object& path, int animation, double time) {
  const std::string file = path_text(path);
  Balls balls;
  importers::Rig rig;
  std::vector<double> world, at;
  Status status;
  {
    py::gil_scoped_release released;
    status = importers::import_rigged_balls_file(file, {}, balls, rig);
    if (status.ok() && rig.empty())
      status = Status::failure(StatusCode::InvalidArgument, file, ": these balls are on no skeleton (use import_balls)");
    if (status.ok() && (animation < -1 || animation >= int(rig.animations.size())))
      status = Status::failure(StatusCode::InvalidArgument, "animation: expected -1 (rest) or 0..",
                               std::to_string(int(rig.animations.size()) - 1));
    if (status.ok()) status = importers::pose_nodes(rig, -1, 0.0, world);
    Balls posed;
    if (status.ok() && animation >= 0) {
      status = importers::pose_nodes(rig, animation, time, at);
      if (status.ok()) status = importers::pose_balls(rig, at, posed);
      if (status.ok()) balls.xyzr = std::move(posed.xyzr);
    }
  }
  check(status);
  // Per joint: its name, the joint it hangs from (the nearest joint among its ancestors, -1
  // for none), and its world matrix at rest (row-major 4 x 4, glTF's frame: Y up).
  std::vector<int> joint_of(rig.nodes.size(), -1);
  for (std::size_t k = 0; k < rig.joints.size(); ++k) joint_of[rig.joints[k]] = int(k);
  py::list names;
  std::vector<std::int32_t> parents;
  std::vector<double> rest, posed;
  for (std::size_t k = 0; k < rig.joints.size(); ++k) {
    const std::uint32_t node = rig.joints[k];
    names.append(rig.nodes[node].name);
    int parent = rig.nodes[node].parent;
    while (parent >= 0 && joint_of[std::size_t(parent)] < 0) parent = rig.nodes[std::size_t(parent)].parent;
    parents.push_back(parent >= 0 ? joint_of[std::size_t(parent)] : -1);
    const double* m = &world[16 * std::size_t(node)];
    const double* p = animation >= 0 ? &at[16 * std::size_t(node)] : m;
    for (int row = 0; row < 4; ++row)
      for (int column = 0; column < 4; ++column) {
        rest.push_back(m[4 * column + row]);
        posed.push_back(p[4 * column + row]);
      }
  }
  py::dict r;
  r["joints"] = names;
  r["parents"] = array_from(std::move(parents), 1);
  py::array_t<double> matrices = array_from(std::move(rest), 16);
  r["rest"] = matrices.reshape({py::ssize_t(rig.joints.size()), py::ssize_t(4), py::ssize_t(4)});
  py::array_t<double> posed_matrices = array_from(std::move(posed), 16);
  r["posed"] = posed_matrices.reshape({py::ssize_t(rig.joints.size()), py::ssize_t(4), py::ssize_t(4)});
  r["ball_joints"] = array_from(std::move(balls.joints), 1);
  py::list animations;
  for (const auto& a : rig.animations) animations.append(py::make_tuple(a.name, a.start, a.end));
  r["animations"] = animations;
  return py::make_tuple(array_from(std::move(balls.xyzr), 4), r);
}

}  // namespace

void register_rig(py::module_& m) {
  m.def("import_rig", &import_rig, py::arg("path"), py::kw_only(), py::arg("animation") = -1, py::arg("time") = 0.0,
        R"(Reads balls on a skeleton (C++ ballmesh::importers::import_rigged_balls_file): sphere colliders
on a glTF's joints, or a JSON or CSV rig.

Returns (balls, rig): balls float64 (n, 4) in the file's frame (glTF: Y up) at the rest pose,
or posed by `animation` (its index in rig["animations"]; -1 = rest) at `time` seconds; rig is
a dict of "joints" (names), "parents" (int32 (j,): the joint each hangs from, -1 for a root),
"rest" (float64 (j, 4, 4): each joint's world matrix at rest, row-major), "posed" (the same
in the pose the balls are given in), "ball_joints"
(uint32 (n,): the joint each ball moves with) and "animations" [(name, start, end)]. A ball
moves with its joint as rest(j) -> posed(j): posed(j) @ inverse(rest(j)) @ (x, y, z, 1), its
radius scaled by that matrix's mean axis scale. InvalidArgumentError for balls on no skeleton.)");
}

}  // namespace ballmesh::python
