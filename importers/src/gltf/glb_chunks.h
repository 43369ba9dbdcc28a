// SPDX-License-Identifier: GPL-3.0-or-later
// A .glb's JSON and BIN chunks, for the passes that rewrite a glTF's JSON before tinygltf
// reads it (Draco's indices, meshopt's views), and the GLB put back together around new JSON.
#pragma once

#include <string>
#include <string_view>

namespace ballmesh::importers::detail {

struct GltfParts {
  bool glb = false;
  std::string_view json;     // the JSON chunk, or the whole text of a .gltf
  std::string_view bin;      // the BIN chunk when the GLB has one right after its JSON
  std::size_t rest_at = 0;   // where the chunks after the JSON start (GLB)
};

// ParseFailure (naming `name`) when a GLB's JSON chunk is missing or runs past the end.
GltfParts split_gltf(std::string_view bytes, const std::string& name);

// The file with its JSON replaced by `json` (a GLB keeps its other chunks).
std::string with_json(std::string_view bytes, const GltfParts& parts, std::string json);

}  // namespace ballmesh::importers::detail
