// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_object.h"

#include <cmath>
#include <string>

#include <pybind11/numpy.h>

#include "ball_arrays.h"
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

py::dict topology_dict(const Topology& t) {
  py::dict d;
  d["components"] = t.components;
  d["tunnels"] = t.tunnels;
  d["voids"] = t.voids;
  return d;
}

py::dict stats_dict(const BuildStats& s) {
  py::dict d;
  d["balls"] = s.balls;
  d["hidden_balls"] = s.hidden_balls;
  d["exposed_balls"] = s.exposed_balls;
  d["patches"] = s.patches;
  d["loops"] = s.loops;
  d["boundary_vertices"] = s.boundary_vertices;
  d["arcs"] = s.arcs;
  d["merged_vertices"] = s.merged_vertices;
  d["resampled_balls"] = s.resampled_balls;
  d["filled_voids"] = s.filled_voids;
  std::vector<double> boxes = s.filled_void_boxes;
  d["filled_void_boxes"] = array_from(std::move(boxes), 6);
  d["topology"] = topology_dict(s.topology);
  d["tolerance_used"] = s.tolerance_used;
  d["diagonal"] = s.diagonal;
  d["seconds_complex"] = s.seconds_complex;
  d["seconds_triangulation"] = s.seconds_triangulation;
  d["seconds_patches"] = s.seconds_patches;
  d["seconds_check"] = s.seconds_check;
  d["seconds_total"] = s.seconds_total;
  d["tiles"] = s.tiles;
  d["tile_reruns"] = s.tile_reruns;
  return d;
}

namespace {

void fill_from_arrays(MeshObject& out, const py::object& vertices, const py::object& triangles) {
  real_matrix(vertices, 3, "vertices", out.mesh.positions);
  py::array t = py::array::ensure(triangles);
  if (!t || (t.dtype().kind() != 'i' && t.dtype().kind() != 'u') || t.ndim() != 2 || t.shape(1) != 3)
    invalid_argument("triangles: expected an integer array of shape (k, 3)");
  auto indices = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(t);
  if (!indices) throw py::error_already_set();
  const std::size_t vertex_count = out.mesh.positions.size() / 3;
  out.mesh.triangles.resize(std::size_t(indices.size()));
  for (py::ssize_t i = 0; i < indices.size(); ++i) {
    const std::int64_t v = indices.data()[i];
    if (v < 0 || std::uint64_t(v) >= vertex_count)
      invalid_argument("triangles: triangle " + std::to_string(i / 3) + " has vertex index " + std::to_string(v) +
                       ", outside 0.." + std::to_string(vertex_count) + " (exclusive)");
    out.mesh.triangles[std::size_t(i)] = std::uint32_t(v);
  }
  for (double x : out.mesh.positions)
    if (!std::isfinite(x)) invalid_argument("vertices: not every coordinate is finite");
}

}  // namespace

const MeshObject& mesh_from_python(const py::object& value, const py::object& triangles, MeshObject& scratch) {
  if (py::isinstance<MeshObject>(value)) {
    if (!triangles.is_none()) invalid_argument("give a ballmesh.Mesh alone, or vertices and triangles");
    return value.cast<const MeshObject&>();
  }
  if (triangles.is_none()) invalid_argument("a mesh: expected a ballmesh.Mesh, or vertices (m, 3) and triangles (k, 3)");
  fill_from_arrays(scratch, value, triangles);
  return scratch;
}

void register_mesh(py::module_& m) {
  py::class_<MeshObject>(m, "Mesh", R"(A triangle mesh: what build_mesh returns, or one made from arrays.

Mesh(vertices, triangles) copies vertices (m, 3) and triangles (k, 3) (integer indices into
the vertices) for validate() and write_gltf(). A built mesh's arrays are read-only views of
the library's own memory, valid as long as the Mesh (or a view of it) lives.)")
      .def(py::init([](const py::object& vertices, const py::object& triangles) {
             auto out = std::make_unique<MeshObject>();
             fill_from_arrays(*out, vertices, triangles);
             return out;
           }),
           py::arg("vertices"), py::arg("triangles"))
      .def_property_readonly(
          "vertices", [](py::object self) {
            const Mesh& mesh = self.cast<const MeshObject&>().mesh;
            return view_of(mesh.positions.data(), mesh.vertex_count(), 3, self);
          },
          "float64 (m, 3): vertex positions, in the balls' units and frame")
      .def_property_readonly(
          "triangles", [](py::object self) {
            const Mesh& mesh = self.cast<const MeshObject&>().mesh;
            return view_of(mesh.triangles.data(), mesh.triangle_count(), 3, self);
          },
          "uint32 (k, 3): vertex indices, counter-clockwise seen from outside")
      .def_property_readonly(
          "vertex_balls", [](py::object self) {
            const Mesh& mesh = self.cast<const MeshObject&>().mesh;
            return view_of(mesh.vertex_balls.data(), mesh.vertex_balls.size() / 3, 3, self);
          },
          "uint32 (m, 3): per vertex the ball it lies on, and the other balls of its arc or boundary "
          "vertex (0xFFFFFFFF when absent); empty for a mesh made from arrays")
      .def_property_readonly(
          "triangle_ball", [](py::object self) {
            const Mesh& mesh = self.cast<const MeshObject&>().mesh;
            return view_of(mesh.triangle_ball.data(), mesh.triangle_ball.size(), 1, self);
          },
          "uint32 (k,): per triangle the ball whose sphere it approximates; empty for a mesh made from arrays")
      .def_property_readonly(
          "stats", [](const MeshObject& self) -> py::object {
            if (!self.built) return py::none();
            return stats_dict(self.stats);
          },
          "dict: build_mesh's statistics (BuildStats, field by field); None for a mesh made from arrays")
      .def_property_readonly("vertex_count", [](const MeshObject& self) { return self.mesh.vertex_count(); })
      .def_property_readonly("triangle_count", [](const MeshObject& self) { return self.mesh.triangle_count(); })
      .def("__repr__", [](const MeshObject& self) {
        return "<ballmesh.Mesh: " + std::to_string(self.mesh.vertex_count()) + " vertices, " +
               std::to_string(self.mesh.triangle_count()) + " triangles>";
      });
}

}  // namespace ballmesh::python
