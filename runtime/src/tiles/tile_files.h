// SPDX-License-Identifier: GPL-3.0-or-later
// The files of an out-of-core tiled build (ballmesh/tiles.h): tiles.bin (the plan), input.bin
// (the balls as given) and tile-K.bin (one tile's output). Little-endian, fixed-width, each
// with a magic and a version; a reader that meets anything else says which file, at which
// byte, and what it expected.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ballmesh/build.h>

#include "tiles/tile_run.h"

namespace ballmesh::detail {

// What every tile and the join must agree on: the meshing options and the working frame.
struct PlanHeader {
  std::uint32_t tiles = 0;
  std::uint64_t balls = 0;
  MeshMode mode = MeshMode::Tolerance;
  std::uint64_t max_triangles = 0;
  double tolerance = 0;  // absolute, working frame (= input units)
  MergeScale merge;
  double diagonal = 0;
  Vec3 origin{0.0};
  // A hash of the header and index: a tile-K.bin carries its plan's, so that an output of
  // another plan in the same folder is refused.
  std::uint64_t key = 0;
};

struct PlanTile {
  std::uint64_t offset = 0;  // of the tile's first record in tiles.bin
  std::uint32_t count = 0;   // its balls and halo
  std::uint32_t owned = 0;
};

std::string plan_path(const std::string& directory);
std::string input_path(const std::string& directory);
std::string tile_output_path(const std::string& directory, std::uint32_t tile);

// Writes tiles.bin: the header, then for tile k its balls (ids ascending, rings, working-frame
// balls), each tile's from gather(k, ids, ring). Fills header.key.
Status write_plan(const std::string& directory, PlanHeader& header, const std::vector<Ball>& balls,
                  void (*gather)(void* user, std::uint32_t tile, std::vector<std::uint32_t>& ids,
                                 std::vector<std::uint8_t>& ring),
                  void* user, std::vector<PlanTile>& index);
Status write_input(const std::string& directory, const BallsView& balls);

// input.bin written as the balls arrive (plan_tiles_streaming): the same bytes as
// write_input. finish() fills in the count and flushes, after which the balls can be read
// back from path() (x, y, z, r doubles after header_bytes()); commit() renames the file into
// place, and a writer destroyed before it leaves no file.
class InputWriter {
 public:
  explicit InputWriter(const std::string& directory);
  ~InputWriter();
  InputWriter(const InputWriter&) = delete;
  InputWriter& operator=(const InputWriter&) = delete;
  void add(const double* xyzr, std::size_t balls);
  Status finish();
  const std::string& path() const;
  static std::uint64_t header_bytes();
  Status commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One tile's records as tiles.bin stores them, alone in a file of their own (balls[x] is
// ball ids[x]), and tiles.bin made from such files, one per tile in order: the index's counts
// and owned counts come filled, its offsets and header.key are filled here. The bytes are
// write_plan's for the same tiles.
Status write_plan_part(const std::string& path, const std::vector<std::uint32_t>& ids,
                       const std::vector<std::uint8_t>& ring, const std::vector<Ball>& balls);
Status write_plan_from_parts(const std::string& directory, PlanHeader& header, std::vector<PlanTile>& index,
                             const std::vector<std::string>& parts);

Status read_plan(const std::string& directory, PlanHeader& header, std::vector<PlanTile>& index);
// Tile k's balls: ids ascending, their rings and working-frame balls.
Status read_plan_tile(const std::string& directory, const PlanHeader& header, const PlanTile& tile,
                      std::vector<std::uint32_t>& ids, std::vector<std::uint8_t>& ring, std::vector<Ball>& balls);
Status read_input(const std::string& directory, std::uint64_t balls, std::vector<double>& xyzr);

Status write_tile_output(const std::string& directory, const PlanHeader& header, std::uint32_t tile,
                         const TileOutput& out);

// Where a tile-K.bin keeps its mesh arrays: the byte offsets of their first elements.
struct TileMeshArrays {
  std::uint64_t positions = 0, vertex_balls = 0, triangles = 0, triangle_ball = 0;
  std::uint64_t vertex_count = 0, triangle_count = 0;
};
// `found` false (and success) when the file does not exist. With `arrays`, where the mesh
// arrays are is noted there; with `skip_mesh` as well, they are not read (positions, vertex
// balls, shared flags, triangles, their balls and the complex's edges stay empty, and are
// not checked).
Status read_tile_output(const std::string& directory, const PlanHeader& header, std::uint32_t tile, TileOutput& out,
                        bool& found, TileMeshArrays* arrays = nullptr, bool skip_mesh = false);

// Reads one array of a file front to back through a small buffer, opening the file afresh for
// each refill: a join reads every tile of a large plan side by side this way without holding
// a file descriptor per tile.
class ArrayCursor {
 public:
  ArrayCursor() = default;
  ArrayCursor(std::string path, std::uint64_t offset, std::uint64_t count, std::size_t element_size,
              std::size_t buffer_elements);
  // The next element's bytes, or null at the end or on a read error (then !ok()).
  const unsigned char* next();
  std::uint64_t position() const { return read_ + at_; }  // elements consumed
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  bool refill();
  std::string path_;
  std::uint64_t offset_ = 0, count_ = 0, read_ = 0;  // read_: elements before the buffer
  std::size_t size_ = 0, capacity_ = 0, at_ = 0, filled_ = 0;
  std::vector<unsigned char> buffer_;
  std::string error_;
};

}  // namespace ballmesh::detail
