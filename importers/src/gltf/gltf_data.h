// SPDX-License-Identifier: GPL-3.0-or-later
// What the glTF importers share: loading a model, reading accessors as numbers, node
// transforms, and the rig (nodes, skins, animations) of a model.
#pragma once

#include <tiny_gltf.h>

#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>

#include <ballmesh/importers/rig.h>

namespace ballmesh::importers::detail {

// Loads a .gltf or .glb held in `bytes` (external buffers beside `name`); ParseFailure when
// tinygltf cannot.
void load_gltf_model(std::string_view bytes, const std::string& name, tinygltf::Model& model);

// An accessor's values as doubles (normalized integers decoded as glTF says), `components`
// per element; ParseFailure names the accessor when it is out of range, sparse or outside
// its buffer.
std::vector<double> accessor_values(const tinygltf::Model& m, int index, const std::string& name);

glm::dmat4 local_matrix(const RigNode& n);
glm::dmat4 local_matrix(const tinygltf::Node& n);
glm::dmat4 to_mat4(const double* column_major16);
void from_mat4(const glm::dmat4& m, double* column_major16);

// A world matrix's three axis scales, and the radius scale of a sphere under it: their mean
// (the scale itself when the three are equal, bit for bit).
void axis_scales(const glm::dmat4& m, double s[3]);
double mean_scale(const double s[3]);

// Nodes (parents, children, transforms), the default scene's roots, skins and animations.
// A node that is its own ancestor or has two parents is a ParseFailure.
void read_rig_structure(const tinygltf::Model& model, const std::string& name, Rig& rig);

}  // namespace ballmesh::importers::detail
