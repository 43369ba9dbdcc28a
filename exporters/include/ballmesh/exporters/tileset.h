// SPDX-License-Identifier: GPL-3.0-or-later
// An OGC 3D Tiles 1.1 tileset of a tiled build (ballmesh/tiles.h): tileset.json, and one
// glTF binary per tile beside it in tiles/, for streaming viewers (CesiumJS,
// 3d-tiles-renderer). Each tile's content is the triangles on the balls it owns.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

struct TilesetOptions {
  // Every tile's content (`binary` is forced on, the encoding must be Float). Every tile stores
  // its positions relative to one origin (gltf.origin when shared_origin is set, else the
  // whole mesh's box centre), so a vertex on a seam has the same bits in both tiles' files.
  GltfOptions gltf;
  // The mesh's error against the union before encoding, in mesh units (the build's
  // tolerance; for paper mode the validator's measure or 1e-3 of the diagonal): each tile's
  // geometricError is this plus its encoding's bound.
  double error = 0;
};

struct TilesetReport {
  std::uint32_t tiles = 0;          // tiles with content (a tile whose balls are all hidden has none)
  std::size_t bytes = 0;            // tileset.json and every tile's file
  double geometric_error = 0;       // the tiles' (the largest)
  std::vector<std::string> files;   // written, tileset.json last
};

// Writes `path` (a .json file: the tileset) and its tiles' GLBs in a folder `tiles` beside it.
// `ball_tile` gives each ball's tile (TileJoinReport::ball_tile), `tiles` their count. glTF is
// Y-up and 3D Tiles Z-up: the bounding boxes are given in the tileset's frame, which a client
// reaches from the content's by its Y-up to Z-up turn, so the mesh shows as it was built.
// The tile files are written first and tileset.json last (each atomically), so a client
// never reads a tileset whose content is not all there.
[[nodiscard]] Status write_tileset(const std::string& path, const Mesh& mesh, const BallsView& balls,
                                   const std::vector<std::uint32_t>& ball_tile, std::uint32_t tiles,
                                   const TilesetOptions& options, TilesetReport* report = nullptr) noexcept;

}  // namespace ballmesh::exporters
