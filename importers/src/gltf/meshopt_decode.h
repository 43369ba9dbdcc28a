// SPDX-License-Identifier: GPL-3.0-or-later
// EXT_meshopt_compression on the way in: tinygltf 2.7 knows nothing of it (and refuses a GLB
// whose fallback buffer has no data), so the compressed views are decoded before tinygltf
// reads the file.
#pragma once

#include <string>
#include <string_view>

namespace ballmesh::importers::detail {

// `bytes` (a .glb, or a .gltf whose external buffers lie beside `name`) with every
// EXT_meshopt_compression view decoded with meshoptimizer (filters undone) into its buffer,
// which is then embedded as a data: URI, and the extension taken out. ParseFailure names the
// view when a stream is malformed, runs outside its buffer or does not decode.
std::string decode_meshopt_views(std::string_view bytes, const std::string& name);

}  // namespace ballmesh::importers::detail
