// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 output: GLB or .gltf + .bin; plain float, KHR_mesh_quantization,
// KHR_draco_mesh_compression or EXT_meshopt_compression. One mesh, one TRIANGLES primitive,
// one node; triangles and vertices in vertex-cache and vertex-fetch order unless asked not to.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

enum class NormalMode : std::uint8_t {
  // Each patch's vertices carry their sphere's exact normal (p - c) / r: vertices are split
  // along arcs, so the creases between balls stay sharp. The default.
  Exact,
  // One vertex per position with the area-weighted mean of the incident spheres' normals:
  // fewest vertices, creases shaded soft.
  Smooth,
  // Positions only (collision meshes).
  None,
};

enum class Encoding : std::uint8_t {
  Float,      // float32 positions (relative to the node's translation), float32 normals
  // KHR_mesh_quantization: int16 positions dequantized by the node, int8 normals. On the grid
  // (here and for Meshopt) vertices that round to one point are parted, turned-over corners
  // moved, and vertices pushed outwards within the rounding's own bound (the mesh's sags are
  // inside the spheres); the README's "Rounding to a grid" says how.
  Quantized,
  Draco,      // KHR_draco_mesh_compression, encoded with libdraco
  // EXT_meshopt_compression (meshoptimizer's lossless vertex and index codecs) over
  // KHR_mesh_quantization: int16 positions on the coarsest grid within max_position_error
  // that still holds the mesh (node scale = the grid step; steps of an eighth of a bit, the
  // triangles a collapse makes flat dropped as for Quantized), octahedral int8 normals (the
  // OCTAHEDRAL filter); float32 positions where not even int16's finest grid holds it. The
  // fallback buffer holds no data, so the extension is required.
  Meshopt,
};

// Collision geometry in the file (KHR_physics_rigid_bodies; static colliders: no motion).
enum class Colliders : std::uint8_t {
  None,
  // Every ball as a KHR_implicit_shapes sphere on a node at its centre, the nodes under a
  // root node "colliders" beside the mesh's: the compound collider a physics engine takes.
  Balls,
  // The mesh itself: its node's collider geometry is that node (the specification allows
  // the self-reference), a triangle mesh collider.
  Mesh,
};

// How well a triangle order uses a GPU's caches, in meshoptimizer's models.
struct RenderOrderStats {
  double acmr = 0;       // vertices transformed per triangle, FIFO cache of 16 (0.5 best, 3 worst)
  double atvr = 0;       // vertices transformed per vertex, same cache (1 best)
  double overfetch = 0;  // vertex bytes fetched per byte stored (1 best)
  double overdraw = 0;   // pixels shaded per pixel covered, software raster (1 best; 0: not measured,
                         // as for Draco and the build order kept)
};

struct RenderOrderReport {
  bool optimized = false;       // the order was optimized (off with optimize_order = false)
  bool overdraw_order = false;  // the overdraw pass was kept (it drew fewer pixels)
  bool strip_order = false;     // meshopt: the strip-like cache order, which compresses best
  RenderOrderStats before;      // the build's order
  RenderOrderStats after;       // the order stored (equal to before when not optimized)
};

struct GltfOptions {
  bool binary = true;  // true: one .glb; false: .gltf with a .bin of the same name beside it
  NormalMode normals = NormalMode::Exact;
  Encoding encoding = Encoding::Float;
  bool ball_attribute = false;  // per-vertex _BALL: index of the ball the vertex lies on
  // Triangles in vertex-cache order (meshopt_optimizeVertexCache, then meshopt_optimizeOverdraw
  // where it draws fewer pixels; for Encoding::Meshopt meshopt_optimizeVertexCacheStrip, whose
  // order its codecs store in fewer bytes) and vertices in first-use order
  // (meshopt_optimizeVertexFetch). false keeps the build's order. Draco stores its own order,
  // so it ignores this.
  bool optimize_order = true;
  // Colliders::Balls needs the balls (`balls` given to write_gltf); a skinned file takes
  // Balls as its colliders on the joints and refuses Mesh.
  Colliders colliders = Colliders::None;
  // Largest position error the encoding may add, in mesh units. Draco and meshopt choose
  // their quantization from it; on Quantized's fixed step it bounds how far a vertex moves to
  // part it from another or unfold a triangle (at least a cell diagonal, at most four steps;
  // position_error_bound reports what was used). 0 means 1e-4 of the mesh's bounding-box
  // diagonal.
  double max_position_error = 0;
  int draco_position_bits = 0;  // [Limit: 0 = from max_position_error, else 1..30]
  int draco_normal_bits = 10;   // [Limit: 1..30]
  int draco_speed = 5;          // encoder speed [Limit: 0 = smallest .. 10 = fastest]
  // Float positions are stored relative to the mesh's bounding-box centre, the node's
  // translation. Files holding parts of one mesh can share one point instead: a vertex on a
  // seam is then stored with the same bits in each, and the seam closes exactly. Float
  // encoding only (the other encodings place a grid on each mesh's own box).
  bool shared_origin = false;
  double origin[3] = {0, 0, 0};

  // What asset.extras records about the build (left out when unset).
  std::size_t ball_count = 0;
  std::string mode;            // "tolerance" or "paper"
  double tolerance = 0;        // absolute tolerance of the build, in mesh units
  double measured_error = -1;  // validator's measured deviation (negative: not measured)
};

// What a write produced.
struct GltfReport {
  std::size_t vertices = 0, triangles = 0;  // as stored (after splitting or Draco dedup)
  // Triangles left out because the int16 quantum put two of their corners on one point (the
  // rest checked to be the same closed manifold, shells and genus).
  std::size_t collapsed_triangles = 0;
  std::size_t bytes = 0;                    // total file bytes (.glb, or .gltf + .bin)
  double position_error_bound = 0;          // worst position error the encoding adds
  RenderOrderReport order;                  // the stored order's cache figures
  std::size_t uncompressed_bytes = 0;       // meshopt: the fallback buffer's size (decoded views)
  bool float_positions = false;             // meshopt: int16 could not hold the mesh, float32 stored
};

// Writes `mesh` to `path`. Exact and smooth normals need the balls the mesh was built from
// (`balls`, the same view given to build_mesh); with NormalMode::None it may be empty.
// Output is deterministic and atomic: files are written beside the target under temporary
// names and renamed; on failure no file at `path` is touched.
[[nodiscard]] Status write_gltf(const std::string& path, const Mesh& mesh,
                                const BallsView& balls, const GltfOptions& options,
                                GltfReport* report = nullptr) noexcept;

// Writes `mesh` in parts, each part a mesh on a node of its own named `part_names[k]`, the
// nodes children of one root node in the scene: triangle t goes to part triangle_part[t]
// (below part_names.size()), and a part without triangles is left out. Each part stores its
// own vertices, float32 relative to one origin every part shares (the whole mesh's
// bounding-box centre, or options.origin), so a vertex on a seam has the same bits in each
// part it is in and the seams close exactly. Float encoding only: a quantization grid per
// part would open them. Colliders::Mesh makes each part node a collider. The report sums the
// parts (vertices, triangles, bytes), its bound is the largest part's and its order figures
// are those of the part with the most triangles.
[[nodiscard]] Status write_gltf_parts(const std::string& path, const Mesh& mesh, const BallsView& balls,
                                      const std::vector<std::uint32_t>& triangle_part,
                                      const std::vector<std::string>& part_names, const GltfOptions& options,
                                      GltfReport* report = nullptr) noexcept;

// One level of detail: its mesh, the balls it was built from (for normals, as write_gltf's),
// and its error against the union before encoding (the tolerance it was built at, what
// growing the balls added, or the validator's measure for a paper-mode level), which the
// screen-coverage hint is derived from.
struct GltfLevel {
  const Mesh* mesh = nullptr;
  BallsView balls;
  double error = 0;
  double max_position_error = 0;  // this level's encoding budget; 0: the options'
};

struct GltfLodReport {
  std::vector<GltfReport> levels;     // per level: its vertices, triangles, bound; bytes of its views
  std::vector<double> screen_coverage;  // the MSFT_screencoverage hint written, one per level
  std::size_t bytes = 0;               // the file
};

// Writes the levels (finest first, at least one) to one file: each level's mesh on a node of
// its own, the finest's node in the scene with MSFT_lod naming the others (not in the scene:
// a client without MSFT_lod draws the finest) and, in its extras, MSFT_screencoverage: level
// i + 1 takes over when level i + 1's error (its `error` plus the encoding's bound) spans at
// most one pixel of a 1080-pixel screen, the object's extent being its bounding-box diagonal;
// below 1/1080 nothing is drawn. Each node's extras give its level's error. Static meshes only.
[[nodiscard]] Status write_gltf_lods(const std::string& path, const std::vector<GltfLevel>& levels,
                                     const GltfOptions& options, GltfLodReport* report = nullptr) noexcept;

}  // namespace ballmesh::exporters
