// SPDX-License-Identifier: GPL-3.0-or-later
// The compiled part of the `ballmesh` Python package (python/ballmesh/__init__.py imports it).
#include <pybind11/pybind11.h>

#include <ballmesh/version.h>

#include "bindings.h"
#include "mesh_object.h"
#include "status_error.h"

namespace py = pybind11;

PYBIND11_MODULE(_ballmesh, m) {
  m.doc() = "ballmesh: the boundary of a union of balls as a closed triangle mesh (the compiled module)";
  m.attr("__version__") = ballmesh::version_string();
  ballmesh::python::register_status_errors(m);
  ballmesh::python::register_mesh(m);
  ballmesh::python::register_build(m);
  ballmesh::python::register_validate(m);
  ballmesh::python::register_io(m);
  ballmesh::python::register_surface(m);
  ballmesh::python::register_rig(m);
}
