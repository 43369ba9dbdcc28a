// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh.Mesh: a mesh the library built (with its BuildStats) or one given from Python,
// whose arrays Python sees as read-only NumPy views of the library's own (no copy).
#pragma once

#include <pybind11/pybind11.h>

#include <ballmesh/build.h>
#include <ballmesh/mesh.h>

namespace ballmesh::python {

struct MeshObject {
  Mesh mesh;
  BuildStats stats;
  bool built = false;  // by build_mesh: stats are its own
};

// The statistics of a build as a dict (every BuildStats field, by its C++ name).
pybind11::dict stats_dict(const BuildStats& stats);

// Betti numbers as {"components", "tunnels", "voids"}.
pybind11::dict topology_dict(const Topology& topology);

// A MeshObject from `value`: a ballmesh.Mesh as it is, or vertices (m, 3) and triangles
// (k, 3) copied into a new one. Raises InvalidArgumentError for anything else.
const MeshObject& mesh_from_python(const pybind11::object& value, const pybind11::object& triangles,
                                   MeshObject& scratch);

void register_mesh(pybind11::module_& module);

}  // namespace ballmesh::python
