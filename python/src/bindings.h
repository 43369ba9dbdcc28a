// SPDX-License-Identifier: GPL-3.0-or-later
// The parts of the Python module, each registering its functions (module.cpp calls them).
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include <ballmesh/build.h>

namespace ballmesh::python {

void register_build(pybind11::module_& module);
void register_validate(pybind11::module_& module);
void register_io(pybind11::module_& module);
void register_surface(pybind11::module_& module);
void register_rig(pybind11::module_& module);

// "tolerance" or "paper"; InvalidArgumentError otherwise.
MeshMode mesh_mode(const std::string& name);

}  // namespace ballmesh::python
