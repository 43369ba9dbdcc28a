// SPDX-License-Identifier: GPL-3.0-or-later
// Reading a skinned glTF back (plain, KHR_mesh_quantization or Draco): the mesh as stored,
// its JOINTS_0 and WEIGHTS_0, its skin and the file's rig, to pose it as a glTF client does.
#pragma once

#include <string>
#include <vector>

#include <ballmesh/importers/rig.h>
#include <ballmesh/mesh.h>
#include <ballmesh/skinning.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

struct SkinnedMesh {
  // The first skinned mesh node's primitives: positions as stored (dequantized as glTF says,
  // before the skin), welded where they are equal; triangles as stored.
  Mesh mesh;
  SkinWeights weights;   // per vertex of `mesh`; a welded vertex keeps its first copy's
  std::int32_t node = -1;  // the mesh's node
  std::int32_t skin = -1;  // its skin, in rig.skins
  Rig rig;               // the file's nodes, skins (inverse bind matrices) and animations
};

[[nodiscard]] Status import_skinned_mesh_file(const std::string& path, SkinnedMesh& out) noexcept;
[[nodiscard]] Status import_skinned_mesh(std::string_view bytes, const std::string& name, SkinnedMesh& out) noexcept;

// The skin's joint matrices in a pose (world matrices per node, pose_nodes): per joint k,
// world(joint k) · inverseBindMatrix k, 16 per joint, column-major (glTF §3.7.3.3).
[[nodiscard]] Status skin_joint_matrices(const SkinnedMesh& mesh, const std::vector<double>& world,
                                         std::vector<double>& out) noexcept;

// The mesh skinned in a pose: positions moved by linear blend skinning, the rest kept.
[[nodiscard]] Status skinned_mesh_at(const SkinnedMesh& mesh, const std::vector<double>& world, Mesh& out) noexcept;

}  // namespace ballmesh::importers
