// SPDX-License-Identifier: GPL-3.0-or-later
// A skinned glTF: the mesh of balls on a skeleton, with JOINTS_0 and WEIGHTS_0, on a node
// that uses a skin of the rig's joints; the rig's nodes, skins and animations carried through
// as the input had them (same node indices, same key times and values).
#pragma once

#include <string>

#include <ballmesh/balls.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/mesh.h>
#include <ballmesh/skinning.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

// Writes `mesh` (built from `balls` at the rig's rest pose) skinned with `weights` (from
// compute_skin_weights; joint k is rig.joints[k]). Every encoding and normal mode of
// write_gltf: the POSITION, NORMAL and index data are those write_gltf stores for the same
// mesh and options; the mesh's skin folds the stored positions' offset and quantization
// scale into its inverse bind matrices. Float weights in float and Draco files, normalized
// unsigned shorts summing to 65535 in quantized ones. keep_colliders: the balls are also
// written as KHR_implicit_shapes sphere colliders (KHR_physics_rigid_bodies) on their nodes.
[[nodiscard]] Status write_skinned_gltf(const std::string& path, const Mesh& mesh, const BallsView& balls,
                                        const SkinWeights& weights, const importers::Rig& rig,
                                        const GltfOptions& options, bool keep_colliders,
                                        GltfReport* report = nullptr) noexcept;

}  // namespace ballmesh::exporters
