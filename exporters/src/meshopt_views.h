// SPDX-License-Identifier: GPL-3.0-or-later
// EXT_meshopt_compression: the vertex and index views of a model, encoded with
// meshoptimizer's lossless codecs, and the JSON that tinygltf 2.7 cannot write for them.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <ballmesh/status.h>

namespace ballmesh::exporters::detail {

// Encodes every vertex view (target ARRAY_BUFFER, mode ATTRIBUTES) and index view (target
// ELEMENT_ARRAY_BUFFER, mode TRIANGLES) of `model`, whose bytes are in `buffer` (buffer 0),
// and moves the rest of the views along. Afterwards buffer 0 holds the encoded streams and
// the views left plain; the encoded views live in buffer 1, the fallback buffer, which has
// `fallback_bytes` and no data. `octahedral_views` name the views whose bytes were written by
// meshopt_encodeFilterOct. Each stream is decoded again and compared before it is kept.
// tinygltf serialises neither buffer nor view extensions: each encoded view carries its
// extension object in its extras until finish_meshopt_json moves it.
[[nodiscard]] Status pack_meshopt_views(tinygltf::Model& model, std::vector<unsigned char>& buffer,
                                        const std::map<int, std::string>& filters, std::size_t& fallback_bytes);

// Moves the views' extension objects from extras to extensions and adds the fallback buffer.
void finish_meshopt_json(nlohmann::json& doc, std::size_t fallback_bytes);

// The GLB `glb` with its JSON chunk rewritten by finish_meshopt_json.
[[nodiscard]] std::string finish_meshopt_glb(const std::string& glb, std::size_t fallback_bytes);

}  // namespace ballmesh::exporters::detail
