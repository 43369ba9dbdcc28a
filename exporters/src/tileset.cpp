// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/tileset.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <new>
#include <string>
#include <system_error>

#include <ballmesh/exporters/file.h>

#include "mesh_parts.h"

namespace ballmesh::exporters {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A glTF box (Y up) as a 3D Tiles bounding volume box (Z up): the client turns content by
// (x, y, z) -> (x, -z, y), so the centre and half-axes turn the same way.
std::string box_json(const double lo[3], const double hi[3]) {
  const double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double h[3] = {0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
  const double box[12] = {c[0], -c[2], c[1], h[0], 0, 0, 0, h[2], 0, 0, 0, h[1]};
  std::string s = "{\"box\": [";
  for (int k = 0; k < 12; ++k) s += (k ? ", " : "") + number(box[k]);
  return s + "]}";
}

}  // namespace

Status write_tileset(const std::string& path, const Mesh& mesh, const BallsView& balls,
                     const std::vector<std::uint32_t>& ball_tile, std::uint32_t tiles, const TilesetOptions& options,
                     TilesetReport* report_out) noexcept {
  try {
    if (options.gltf.encoding != Encoding::Float)
      return {StatusCode::Unsupported,
              "a tileset's tiles are written with float positions: each tile's quantization grid would be its own, "
              "and the seams between tiles would open"};
    if (ball_tile.size() != balls.count) return {StatusCode::InvalidArgument, "ball_tile must give every ball's tile"};
    for (const std::uint32_t b : mesh.triangle_ball)
      if (b >= ball_tile.size() || ball_tile[b] >= tiles)
        return {StatusCode::InvalidArgument, "a triangle's ball has no tile below the tile count"};
    const std::filesystem::path json_path(path);
    const std::filesystem::path folder = json_path.parent_path() / "tiles";
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) return {StatusCode::IoError, folder.string() + ": cannot create the folder: " + ec.message()};

    TilesetReport report;
    double all_lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, all_hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    std::string children;
    std::vector<std::uint32_t> index, triangle_tile(mesh.triangle_count());
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) triangle_tile[t] = ball_tile[mesh.triangle_ball[t]];
    // Every tile's float positions relative to one point, the whole mesh's box centre: a
    // vertex on a seam then has the same bits in the two tiles' files.
    GltfOptions g = options.gltf;
    g.binary = true;
    if (!g.shared_origin) {
      g.shared_origin = true;
      detail::box_centre(mesh, g.origin);
    }
    Mesh part;
    for (std::uint32_t k = 0; k < tiles; ++k) {
      detail::part_mesh(mesh, triangle_tile, k, index, part);
      if (part.triangle_count() == 0) continue;
      double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
      for (std::size_t v = 0; v < part.vertex_count(); ++v)
        for (int c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], part.positions[3 * v + c]);
          hi[c] = std::max(hi[c], part.positions[3 * v + c]);
        }
      for (int c = 0; c < 3; ++c) {
        all_lo[c] = std::min(all_lo[c], lo[c]);
        all_hi[c] = std::max(all_hi[c], hi[c]);
      }
      const std::string name = "tile-" + std::to_string(k) + ".glb";
      const std::string file = (folder / name).string();
      GltfReport gr;
      if (Status st = write_gltf(file, part, balls, g, &gr); !st.ok()) return st;
      report.bytes += gr.bytes;
      report.files.push_back(file);
      const double error = options.error + gr.position_error_bound;
      report.geometric_error = std::max(report.geometric_error, error);
      children += std::string(children.empty() ? "" : ",\n") + "      {\"boundingVolume\": " + box_json(lo, hi) +
                  ", \"geometricError\": " + number(error) + ", \"content\": {\"uri\": \"tiles/" + name + "\"}}";
      ++report.tiles;
    }
    if (report.tiles == 0) return {StatusCode::InvalidArgument, "the mesh has no triangles to tile"};
    // The root has no content of its own: drawn alone it would show nothing, an error of the
    // whole extent, so a client refines into the tiles as soon as the object is on screen.
    const double extent =
        std::hypot(all_hi[0] - all_lo[0], all_hi[1] - all_lo[1], all_hi[2] - all_lo[2]);
    std::string json = "{\n  \"asset\": {\"version\": \"1.1\", \"generator\": \"ballmesh\"},\n";
    json += "  \"geometricError\": " + number(extent) + ",\n";
    json += "  \"root\": {\n    \"boundingVolume\": " + box_json(all_lo, all_hi) + ",\n";
    json += "    \"geometricError\": " + number(extent) + ",\n    \"refine\": \"ADD\",\n";
    json += "    \"children\": [\n" + children + "\n    ]\n  },\n";
    json += "  \"extras\": {\"ballmesh\": {\"tiles\": " + std::to_string(tiles) +
            ", \"balls\": " + std::to_string(balls.count) + ", \"error\": " + number(options.error) + "}}\n}\n";
    if (Status st = write_file(path, json); !st.ok()) return st;
    report.bytes += json.size();
    report.files.push_back(path);
    if (report_out) *report_out = std::move(report);
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  }
}

}  // namespace ballmesh::exporters
