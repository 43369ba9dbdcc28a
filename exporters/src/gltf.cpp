// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 writer on tinygltf (JSON and GLB container) and libdraco (Draco payloads; tinygltf
// never encodes Draco). See ../shared/research/specs.md §1 for the extension rules.
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/exporters/skinned_gltf.h>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <map>
#include <set>
#include <sstream>

#include <ballmesh/mesh_topology.h>
#include <ballmesh/version.h>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "ball_collider_nodes.h"
#include "gltf_buffers.h"
#include "merged_vertices.h"
#include "mesh_parts.h"
#include "meshopt_views.h"
#include "outward_rounding.h"
#include "render_order.h"
#include "rig_nodes.h"
#include "stored_mesh_check.h"
#include "turned_triangles.h"
#include "vertex_streams.h"

namespace ballmesh::exporters {
namespace {

using detail::add_accessor;
using detail::BufferBuilder;
using detail::kArrayBuffer;
using detail::kElementArrayBuffer;

void float_bounds(const std::vector<float>& xyz, std::vector<double>& lo, std::vector<double>& hi) {
  lo.assign(3, HUGE_VAL);
  hi.assign(3, -HUGE_VAL);
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(xyz[i + k]));
      hi[k] = std::max(hi[k], double(xyz[i + k]));
    }
}

// Padded copies: every vertex element starts on a 4-byte boundary.
template <typename T, int N, int Stride>
std::vector<unsigned char> strided(const std::vector<T>& values) {
  const std::size_t n = values.size() / N;
  std::vector<unsigned char> out(n * Stride, 0);
  for (std::size_t i = 0; i < n; ++i) std::memcpy(&out[i * Stride], &values[i * N], N * sizeof(T));
  return out;
}

struct Ids {
  int position = -1, normal = -1, ball = -1, indices = -1, joints = -1, weights = -1;
  double scale = 1;                // the node's uniform scale of the stored positions
  bool float_positions = false;    // meshopt fell back to float32 positions
  std::map<int, std::string> view_filters;  // views written by a meshopt filter encoder
};

// JOINTS_0 and WEIGHTS_0 per stored vertex (a split vertex keeps its mesh vertex's weights).
struct SkinStreams {
  std::vector<std::uint16_t> joints;  // 4 per vertex
  std::vector<float> weights;         // 4 per vertex
  bool wide = false;                  // a joint past 255: unsigned short joints
  bool empty() const { return weights.empty(); }
};

SkinStreams skin_streams(const detail::VertexStreams& vs, const SkinWeights* w) {
  SkinStreams out;
  if (!w) return out;
  out.joints.resize(4 * vs.vertex_count());
  out.weights.resize(4 * vs.vertex_count());
  for (std::size_t i = 0; i < vs.vertex_count(); ++i)
    for (int k = 0; k < 4; ++k) {
      out.joints[4 * i + std::size_t(k)] = w->joints[4 * std::size_t(vs.source[i]) + std::size_t(k)];
      out.weights[4 * i + std::size_t(k)] = w->weights[4 * std::size_t(vs.source[i]) + std::size_t(k)];
    }
  for (const std::uint16_t j : out.joints) out.wide = out.wide || j > 255;
  return out;
}

// Normalized unsigned shorts whose four sum to exactly 65535, as glTF requires of normalized
// weights: the heaviest slot takes the rounding.
std::vector<std::uint16_t> quantized_weights(const std::vector<float>& w) {
  std::vector<std::uint16_t> q(w.size());
  for (std::size_t v = 0; v < w.size(); v += 4) {
    long sum = 0;
    for (int k = 0; k < 4; ++k) sum += q[v + std::size_t(k)] = std::uint16_t(std::lround(double(w[v + std::size_t(k)]) * 65535.0));
    q[v] = std::uint16_t(long(q[v]) + 65535 - sum);
  }
  return q;
}

void add_skin_plain(tinygltf::Model& model, BufferBuilder& buf, const SkinStreams& skin, bool quantized, Ids& ids) {
  const std::size_t n = skin.weights.size() / 4;
  std::vector<std::uint16_t> joints = skin.joints;
  std::vector<std::uint16_t> q;
  if (quantized) {
    q = quantized_weights(skin.weights);
    // A weight that rounds to nothing leaves its slot unused: joint 0, as glTF wants.
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q[i] == 0) joints[i] = 0;
  }
  if (skin.wide) {
    ids.joints = add_accessor(model, buf.add_view(joints.data(), joints.size() * 2, 8, kArrayBuffer),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n, false);
  } else {
    const std::vector<std::uint8_t> j8(joints.begin(), joints.end());
    ids.joints = add_accessor(model, buf.add_view(j8.data(), j8.size(), 4, kArrayBuffer),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n, false);
  }
  if (quantized) {
    ids.weights = add_accessor(model, buf.add_view(q.data(), q.size() * 2, 8, kArrayBuffer),
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n, true);
  } else {
    ids.weights = add_accessor(model, buf.add_view(skin.weights.data(), skin.weights.size() * 4, 16, kArrayBuffer),
                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n, false);
  }
}

// The _BALL attribute's storage: unsigned short when every index fits, else float (exact to
// 2^24). UNSIGNED_INT is reserved for indices in glTF.
bool balls_fit_short(const detail::VertexStreams& vs) {
  for (const std::uint32_t b : vs.balls)
    if (b > 65535) return false;
  return true;
}

// Half a float32 ulp (2^-24 relative) per axis of positions within [lo, hi].
double add_float_error(const std::vector<double>& lo, const std::vector<double>& hi) {
  double bound = 0;
  for (int k = 0; k < 3; ++k) bound = std::max(bound, std::max(std::fabs(lo[k]), std::fabs(hi[k])));
  return bound * 5.97e-8 * std::sqrt(3.0);
}

// float32 positions relative to the bounding-box centre; returns the error they add.
double add_float_positions(tinygltf::Model& model, BufferBuilder& buf, const detail::VertexStreams& vs, Ids& ids) {
  std::vector<double> lo, hi;
  float_bounds(vs.positions, lo, hi);
  ids.position = add_accessor(model, buf.add_view(vs.positions.data(), vs.positions.size() * 4, 12, kArrayBuffer),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vs.vertex_count(), false, lo, hi);
  return add_float_error(lo, hi);
}

// float32 positions through meshopt's EXPONENTIAL filter: a shared exponent per vertex and
// K mantissa bits, K from 12 up until the error is within the budget and the stored mesh is
// still the mesh (merges, flat and
// turned-over triangles checked as for int16, and the collapse's triangles dropped when the
// rest keeps the topology); plain float32 when no K < 24 does. Returns the largest position
// error, measured on the decoded values.
double add_exponential_positions(tinygltf::Model& model, BufferBuilder& buf, detail::VertexStreams& vs,
                                 const MeshTopologyReport& topology, double max_error, Ids& ids) {
  const std::size_t n = vs.vertex_count();
  std::vector<std::uint32_t> indices = vs.indices;
  for (int bits = 12; bits < 24; ++bits) {
    std::vector<std::uint32_t> encoded(3 * n);
    meshopt_encodeFilterExp(encoded.data(), n, 12, bits, vs.positions.data());
    std::vector<float> decoded(3 * n);
    std::memcpy(decoded.data(), encoded.data(), decoded.size() * 4);
    meshopt_decodeFilterExp(decoded.data(), n, 12);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i)
      worst = std::max(worst, std::hypot(double(decoded[3 * i]) - vs.positions[3 * i],
                                         double(decoded[3 * i + 1]) - vs.positions[3 * i + 1],
                                         double(decoded[3 * i + 2]) - vs.positions[3 * i + 2]));
    if (worst > max_error) continue;
    const std::vector<double> stored(decoded.begin(), decoded.end());
    const detail::StoredMeshCheck check = detail::check_stored_positions(vs.positions, stored, indices);
    if (!check.ok() && !detail::drop_collapsed_triangles(vs.positions, stored, indices, topology.shells,
                                                         topology.total_genus))
      continue;
    vs.indices = indices;
    std::vector<double> lo, hi;
    float_bounds(decoded, lo, hi);
    const int view = buf.add_view(encoded.data(), encoded.size() * 4, 12, kArrayBuffer);
    ids.view_filters[view] = "EXPONENTIAL";
    ids.position = add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n, false, lo, hi);
    return worst + add_float_error(lo, hi);
  }
  return add_float_positions(model, buf, vs, ids);
}

Status add_plain(tinygltf::Model& model, BufferBuilder& buf, detail::VertexStreams& vs, SkinStreams& skin,
                 const MeshTopologyReport& topology, const GltfOptions& o, double max_error, Ids& ids,
                 double& bound) {
  std::size_t n = vs.vertex_count();  // less when collapse leaves vertices unused
  if (o.encoding == Encoding::Float) {
    bound = add_float_positions(model, buf, vs, ids);
    if (!vs.normals.empty())
      ids.normal = add_accessor(model, buf.add_view(vs.normals.data(), vs.normals.size() * 4, 12, kArrayBuffer),
                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n, false);
  } else {
    // int16 times the node's uniform scale: KHR_mesh_quantization's normalized [-1, 1] of the
    // half extent, or, for meshopt, integers on a grid whose step the error bound chooses
    // (fewer distinct values compress better; the step is never finer than int16 can span).
    const double s = vs.half_extent > 0 ? vs.half_extent : 1.0;
    const double finest = s / 32767.0;
    const bool grid = o.encoding == Encoding::Meshopt;
    // The grid step whose rounding (half a step per axis) and float32 input stay within the
    // bound below.
    double quantum = grid ? std::max(finest, 2.0 * (max_error / std::sqrt(3.0) - 6e-8 * s)) : finest;
    std::vector<std::int16_t> q(vs.positions.size());
    bool float_positions = false;  // meshopt, when int16 cannot hold the mesh
    double moved = 0;  // the farthest a vertex was moved past its rounding (parted, unfolded)
    // How far a vertex may move to part it from another or to unfold a triangle: the budget
    // (meshopt's grid), or for KHR_mesh_quantization's fixed int16 step at least its cell's
    // diagonal.
    const double reach = grid ? max_error - std::sqrt(3.0) * 6e-8 * s
                              : std::max(max_error - std::sqrt(3.0) * 6e-8 * s, std::sqrt(3.0) * finest);
    detail::GridVertexMoves moves(vs);  // the mesh's structure, for every grid tried
    bool dropped = false;  // a collapse left triangles out: `moves` no longer fits the mesh
    for (;;) {
      for (std::size_t i = 0; i < q.size(); ++i)
        q[i] = std::int16_t(std::clamp(std::round(double(vs.positions[i]) / quantum), -32767.0, 32767.0));
      moves.bind(quantum, q);
      moved = detail::separate_merged_vertices(moves, quantum, reach);
      moved = std::max(moved, detail::unfold_turned_triangles(vs, moves, quantum, reach));
      // Moves stay within reach; on a grid coarser than the finest, with float32's error too,
      // that must stay within the budget.
      if (grid && quantum > finest && moved + std::sqrt(3.0) * 6e-8 * s > max_error) {
        quantum = std::max(finest, quantum * 0.9170040432046712);  // 2^(-1/8)
        continue;
      }
      // Vertices closer than the quantum become one point. The triangles that collapse makes
      // flat are dropped when the rest is still the mesh (closed, manifold, its shells and
      // genus); else, on a grid coarser than int16's finest, the step shrinks by an eighth of
      // a bit (as Draco's bits are raised, but finer: each bit costs about a bit per
      // coordinate), and at the finest the file would not be this mesh (meshopt: float32).
      const std::vector<double> stored(q.begin(), q.end());
      const detail::StoredMeshCheck check = detail::check_stored_positions(vs.positions, stored, vs.indices);
      if (check.ok()) break;
      if (detail::drop_collapsed_triangles(vs.positions, stored, vs.indices, topology.shells, topology.total_genus)) {
        dropped = true;
        if (o.optimize_order) {
          // A dropped triangle may have been a vertex's first use: first-use order again
          // (meshopt's codecs count on it; vertices left unused go).
          const detail::VertexRemap remap = detail::first_use_remap(vs.indices, vs.vertex_count());
          for (auto* stream : {&vs.positions, &vs.normals}) remap.apply(*stream, 3);
          remap.apply(vs.balls, 1);
          remap.apply(vs.source, 1);
          remap.apply(q, 3);
          remap.apply(skin.joints, 4);
          remap.apply(skin.weights, 4);
        }
        break;
      }
      if (quantum > finest) {
        quantum = std::max(finest, quantum * 0.9170040432046712);  // 2^(-1/8)
        continue;
      }
      if (grid) {
        // Not even int16's finest grid holds the mesh: float32 positions, which meshopt's
        // EXPONENTIAL filter rounds to the fewest mantissa bits that still hold it.
        float_positions = true;
        break;
      }
      return {StatusCode::Unsupported,
              "KHR_mesh_quantization's 16-bit positions (a step of " + std::to_string(finest) +
                  ") are too coarse for this mesh: " + check.describe() +
                  "; write it with Draco (its bits are raised until the mesh survives), --meshopt or as float"};
    }
    n = vs.vertex_count();
    if (!float_positions) {
      // Then outwards, within half a cell diagonal of each position (the rounding's own
      // bound). Once, on the grid chosen: the push keeps every check's verdict (it never puts
      // two vertices on one point or spoils a triangle), and the triangles are final now.
      if (dropped) {
        detail::GridVertexMoves final_grid(vs);  // fewer triangles, vertices renumbered
        final_grid.bind(quantum, q);
        detail::push_outwards(final_grid);
      } else {
        detail::push_outwards(moves);
      }
    }
    if (float_positions) {
      ids.scale = 1;
      ids.float_positions = true;
      bound = add_exponential_positions(model, buf, vs, topology, max_error, ids);
    } else {
      ids.scale = grid ? quantum : s;
      std::vector<double> qlo(3, 32767), qhi(3, -32767);
      for (std::size_t i = 0; i < q.size(); ++i) {
        qlo[i % 3] = std::min(qlo[i % 3], double(q[i]));
        qhi[i % 3] = std::max(qhi[i % 3], double(q[i]));
      }
      const auto packed = strided<std::int16_t, 3, 8>(q);
      ids.position = add_accessor(model, buf.add_view(packed.data(), packed.size(), 8, kArrayBuffer),
                                  TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC3, n, !grid, qlo, qhi);
      // Rounding moves each coordinate by at most half a step (a corner moved to unfold a
      // triangle: as far as it went); float32 adds a little on the way in.
      bound = std::max(std::sqrt(3.0) * 0.5 * quantum, moved) + std::sqrt(3.0) * 6e-8 * s;
    }
    if (!vs.normals.empty()) {
      std::vector<std::int8_t> nq(4 * n);
      if (grid) {
        // meshoptimizer's octahedral filter: 8-bit X/Y of the octahedral map, decoded to
        // normalized int8 normals by the OCTAHEDRAL filter.
        std::vector<float> n4(4 * n, 0.0f);
        for (std::size_t i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k) n4[4 * i + std::size_t(k)] = vs.normals[3 * i + std::size_t(k)];
        meshopt_encodeFilterOct(nq.data(), n, 4, 8, n4.data());
      } else {
        for (std::size_t i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k)
            nq[4 * i + std::size_t(k)] =
                std::int8_t(std::clamp(std::round(double(vs.normals[3 * i + std::size_t(k)]) * 127.0), -127.0, 127.0));
      }
      const int view = buf.add_view(nq.data(), nq.size(), 4, kArrayBuffer);
      if (grid) ids.view_filters[view] = "OCTAHEDRAL";
      ids.normal = add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC3, n, true);
    }
  }
  if (o.ball_attribute) {
    if (balls_fit_short(vs)) {
      std::vector<std::uint16_t> b(vs.balls.begin(), vs.balls.end());
      const auto packed = strided<std::uint16_t, 1, 4>(b);
      ids.ball = add_accessor(model, buf.add_view(packed.data(), packed.size(), 4, kArrayBuffer),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, n, false);
    } else {
      std::vector<float> b(vs.balls.begin(), vs.balls.end());
      ids.ball = add_accessor(model, buf.add_view(b.data(), b.size() * 4, 4, kArrayBuffer),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, n, false);
    }
  }
  if (!skin.empty()) add_skin_plain(model, buf, skin, o.encoding != Encoding::Float, ids);
  if (n <= 65535) {
    std::vector<std::uint16_t> idx(vs.indices.begin(), vs.indices.end());
    ids.indices = add_accessor(model, buf.add_view(idx.data(), idx.size() * 2, 0, kElementArrayBuffer),
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, idx.size(), false);
  } else {
    ids.indices = add_accessor(model, buf.add_view(vs.indices.data(), vs.indices.size() * 4, 0, kElementArrayBuffer),
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, vs.indices.size(), false);
  }
  return Status::success();
}

// Draco quantization bits that keep the error within `error` for an attribute of extent
// `range`: step = range / (2^bits - 1), error <= sqrt(3)/2 · step.
int bits_for(double range, double error) {
  if (!(range > 0)) return 8;
  const double steps = range * std::sqrt(3.0) / (2.0 * error);
  return std::clamp(int(std::ceil(std::log2(steps + 1.0))), 8, 30);
}

Status add_draco(tinygltf::Model& model, BufferBuilder& buf, const detail::VertexStreams& vs, const SkinStreams& skin,
                 const GltfOptions& o, double max_error, std::size_t vertex_bytes, tinygltf::Primitive& prim,
                 Ids& ids, double& bound, std::size_t& points, RenderOrderReport& order) {
  const std::size_t nt = vs.indices.size() / 3;
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(int(nt));
  const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int nrm = vs.normals.empty() ? -1
                                     : builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  const bool short_balls = balls_fit_short(vs);
  const int bal = !o.ball_attribute ? -1
                  : builder.AddAttribute(draco::GeometryAttribute::GENERIC, 1,
                                         short_balls ? draco::DT_UINT16 : draco::DT_FLOAT32);
  std::vector<std::uint16_t> ball16(vs.balls.begin(), vs.balls.end());
  std::vector<float> ballf(vs.balls.begin(), vs.balls.end());
  // Skinning as generic attributes, stored losslessly (Draco quantizes only what it is told).
  const int jnt = skin.empty() ? -1
                  : builder.AddAttribute(draco::GeometryAttribute::GENERIC, 4, skin.wide ? draco::DT_UINT16 : draco::DT_UINT8);
  const int wgt = skin.empty() ? -1 : builder.AddAttribute(draco::GeometryAttribute::GENERIC, 4, draco::DT_FLOAT32);
  const std::vector<std::uint8_t> joints8(skin.joints.begin(), skin.joints.end());
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &vs.indices[3 * t];
    const draco::FaceIndex face{std::uint32_t(t)};
    builder.SetAttributeValuesForFace(pos, face, &vs.positions[3 * f[0]], &vs.positions[3 * f[1]],
                                      &vs.positions[3 * f[2]]);
    if (nrm >= 0)
      builder.SetAttributeValuesForFace(nrm, face, &vs.normals[3 * f[0]], &vs.normals[3 * f[1]],
                                        &vs.normals[3 * f[2]]);
    if (jnt >= 0) {
      if (skin.wide)
        builder.SetAttributeValuesForFace(jnt, face, &skin.joints[4 * f[0]], &skin.joints[4 * f[1]], &skin.joints[4 * f[2]]);
      else
        builder.SetAttributeValuesForFace(jnt, face, &joints8[4 * f[0]], &joints8[4 * f[1]], &joints8[4 * f[2]]);
      builder.SetAttributeValuesForFace(wgt, face, &skin.weights[4 * f[0]], &skin.weights[4 * f[1]], &skin.weights[4 * f[2]]);
    }
    if (bal >= 0) {
      if (short_balls)
        builder.SetAttributeValuesForFace(bal, face, &ball16[f[0]], &ball16[f[1]], &ball16[f[2]]);
      else
        builder.SetAttributeValuesForFace(bal, face, &ballf[f[0]], &ballf[f[1]], &ballf[f[2]]);
    }
  }
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  if (!mesh) return {StatusCode::Internal, "draco could not build the mesh"};

  double range = 0;
  {
    std::vector<double> lo, hi;
    float_bounds(vs.positions, lo, hi);
    for (int k = 0; k < 3; ++k) range = std::max(range, hi[k] - lo[k]);
  }
  // Bits from the error bound, or as asked; then more, one at a time, until the decoded mesh
  // is still the mesh (no two of its vertices on one quantized point, no flat triangle).
  const bool fixed_bits = o.draco_position_bits > 0;
  int bits = fixed_bits ? o.draco_position_bits : bits_for(range, max_error);
  draco::EncoderBuffer encoded;
  std::unique_ptr<draco::Mesh> decoded;
  for (;; ++bits) {
    draco::Encoder encoder;
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
    if (nrm >= 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, o.draco_normal_bits);
    encoder.SetSpeedOptions(o.draco_speed, o.draco_speed);
    encoded.Clear();
    const draco::Status es = encoder.EncodeMeshToBuffer(*mesh, &encoded);
    if (!es.ok()) return {StatusCode::Internal, std::string("draco encoding failed: ") + es.error_msg()};
    // Accessors describe the decoded mesh (Draco may reorder and merge points): decode ours.
    draco::DecoderBuffer in;
    in.Init(encoded.data(), encoded.size());
    draco::Decoder decoder;
    auto decoded_or = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded_or.ok()) return {StatusCode::Internal, "draco could not decode its own stream"};
    decoded = std::move(decoded_or).value();
    const draco::PointAttribute* dp = decoded->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    std::vector<double> xyz(3 * std::size_t(decoded->num_points()));
    for (draco::PointIndex p(0); p < decoded->num_points(); ++p) {
      float v[3];
      dp->GetMappedValue(p, v);
      for (int k = 0; k < 3; ++k) xyz[3 * p.value() + k] = v[k];
    }
    std::vector<std::uint32_t> faces(3 * std::size_t(decoded->num_faces()));
    for (draco::FaceIndex f(0); f < decoded->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) faces[3 * f.value() + k] = decoded->face(f)[k].value();
    const double bits_bound = std::sqrt(3.0) * 0.5 * range / (std::pow(2.0, bits) - 1.0);
    const detail::StoredMeshCheck check =
        detail::check_decoded_mesh(vs.positions, xyz, faces, bits_bound * (1 + 1e-6) + 1e-7 * range);
    if (check.ok()) break;
    if (fixed_bits || bits >= 30)
      return {StatusCode::Unsupported,
              "Draco at " + std::to_string(bits) + " position bits is no longer this mesh (" + check.describe() +
                  ")" + (fixed_bits ? ": give more bits or leave them to the exporter" : "")};
  }
  bound = std::sqrt(3.0) * 0.5 * range / (std::pow(2.0, bits) - 1.0);
  points = decoded->num_points();
  {
    std::vector<std::uint32_t> faces(3 * std::size_t(decoded->num_faces()));
    for (draco::FaceIndex f(0); f < decoded->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) faces[3 * f.value() + k] = decoded->face(f)[k].value();
    order.after = detail::render_order_stats(faces, points, vertex_bytes);
  }
  const draco::PointAttribute* dpos = decoded->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  std::vector<double> lo(3, HUGE_VAL), hi(3, -HUGE_VAL);
  for (draco::PointIndex p(0); p < decoded->num_points(); ++p) {
    float v[3];
    dpos->GetMappedValue(p, v);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(v[k]));
      hi[k] = std::max(hi[k], double(v[k]));
    }
  }
  const int view = buf.add_view(encoded.data(), encoded.size(), 0, 0);
  ids.position = add_accessor(model, -1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, points, false, lo, hi);
  if (nrm >= 0) ids.normal = add_accessor(model, -1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, points, false);
  if (bal >= 0)
    ids.ball = add_accessor(model, -1,
                            short_balls ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_FLOAT,
                            TINYGLTF_TYPE_SCALAR, points, false);
  if (jnt >= 0) {
    ids.joints = add_accessor(model, -1, skin.wide ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                              TINYGLTF_TYPE_VEC4, points, false);
    ids.weights = add_accessor(model, -1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, points, false);
  }
  ids.indices = add_accessor(model, -1,
                             points <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                             TINYGLTF_TYPE_SCALAR, 3 * std::size_t(decoded->num_faces()), false);

  // The extension maps glTF semantics to the Draco attributes' unique ids.
  tinygltf::Value::Object attributes;
  attributes["POSITION"] = tinygltf::Value(int(mesh->attribute(pos)->unique_id()));
  if (nrm >= 0) attributes["NORMAL"] = tinygltf::Value(int(mesh->attribute(nrm)->unique_id()));
  if (bal >= 0) attributes["_BALL"] = tinygltf::Value(int(mesh->attribute(bal)->unique_id()));
  if (jnt >= 0) {
    attributes["JOINTS_0"] = tinygltf::Value(int(mesh->attribute(jnt)->unique_id()));
    attributes["WEIGHTS_0"] = tinygltf::Value(int(mesh->attribute(wgt)->unique_id()));
  }
  tinygltf::Value::Object ext;
  ext["bufferView"] = tinygltf::Value(view);
  ext["attributes"] = tinygltf::Value(attributes);
  prim.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(ext);
  return Status::success();
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
std::string dir_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}
std::string stem(const std::string& name) {
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

// What a skinned file adds to the mesh.
struct Skinning {
  const SkinWeights* weights = nullptr;
  const importers::Rig* rig = nullptr;
  bool keep_colliders = false;
};

// What one level of detail (one mesh) put into the model.
struct LevelOut {
  double origin[3] = {0, 0, 0};
  double scale = 1;  // the node's uniform scale
  double bound = 0;  // position error the encoding adds
  std::size_t stored_vertices = 0, triangles = 0, collapsed = 0;
  RenderOrderReport order;
  bool float_positions = false;
  int first_view = 0, end_view = 0;  // its buffer views
};

void use_extension(tinygltf::Model& model, const std::string& name, bool required) {
  auto add = [&](std::vector<std::string>& list) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  add(model.extensionsUsed);
  if (required) add(model.extensionsRequired);
}

// The streams, order and encoding of one mesh, as mesh `model.meshes.size()`.
Status add_level(tinygltf::Model& model, BufferBuilder& buf, const Mesh& mesh, const BallsView& balls,
                 const GltfOptions& o, const Skinning* skinning, const std::string& mesh_name,
                 std::map<int, std::string>& view_filters, LevelOut& out) {
  detail::VertexStreams vs;
  if (Status st = detail::build_vertex_streams(mesh, balls, o.normals, vs, o.shared_origin ? o.origin : nullptr);
      !st.ok())
    return st;
  for (const std::uint32_t b : vs.balls)
    if (o.ball_attribute && b >= (1u << 24))
      return {StatusCode::Unsupported, "_BALL stores ball indices below 16,777,216 only"};
  const double max_error = o.max_position_error > 0 ? o.max_position_error : 1e-4 * vs.diagonal;
  if (skinning && skinning->weights->vertex_count() != mesh.vertex_count())
    return {StatusCode::InvalidArgument, "the skin weights are for " + std::to_string(skinning->weights->vertex_count()) +
                                             " vertices, the mesh has " + std::to_string(mesh.vertex_count())};
  if (skinning)
    for (const std::uint16_t j : skinning->weights->joints)
      if (j >= skinning->rig->joints.size())
        return {StatusCode::InvalidArgument, "a skin weight names joint " + std::to_string(j) + " of a rig with " +
                                                 std::to_string(skinning->rig->joints.size())};
  // One stored vertex's bytes, for the fetch figure: positions and normals as stored.
  const bool small = o.encoding != Encoding::Float;
  const std::size_t vertex_bytes = (small ? 8 : 12) + (vs.normals.empty() ? 0 : small ? 4 : 12);
  if (o.optimize_order && o.encoding != Encoding::Draco) {
    detail::optimize_render_order(vs, vertex_bytes, o.encoding == Encoding::Meshopt, out.order);
  } else {
    out.order.before = out.order.after = detail::render_order_stats(vs.indices, vs.vertex_count(), vertex_bytes);
  }
  // After the order: the skin streams follow the stored vertices.
  SkinStreams skin = skin_streams(vs, skinning ? skinning->weights : nullptr);

  out.first_view = int(model.bufferViews.size());
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  Ids ids;
  out.stored_vertices = vs.vertex_count();
  const std::size_t mesh_triangles = vs.indices.size() / 3;
  if (o.encoding == Encoding::Draco) {
    if (Status st = add_draco(model, buf, vs, skin, o, max_error, vertex_bytes, prim, ids, out.bound, out.stored_vertices,
                              out.order);
        !st.ok())
      return st;
    use_extension(model, "KHR_draco_mesh_compression", true);
  } else {
    // The mesh's shells and genus, which a quantized file must keep.
    const MeshTopologyReport topology = small ? analyze_mesh_topology(mesh) : MeshTopologyReport{};
    if (Status st = add_plain(model, buf, vs, skin, topology, o, max_error, ids, out.bound); !st.ok()) return st;
    out.stored_vertices = vs.vertex_count();
    if (small) use_extension(model, "KHR_mesh_quantization", true);
    if (o.encoding == Encoding::Meshopt) use_extension(model, "EXT_meshopt_compression", true);
  }
  out.end_view = int(model.bufferViews.size());
  view_filters.insert(ids.view_filters.begin(), ids.view_filters.end());
  prim.attributes["POSITION"] = ids.position;
  if (ids.normal >= 0) prim.attributes["NORMAL"] = ids.normal;
  if (ids.ball >= 0) prim.attributes["_BALL"] = ids.ball;
  if (ids.joints >= 0) {
    prim.attributes["JOINTS_0"] = ids.joints;
    prim.attributes["WEIGHTS_0"] = ids.weights;
  }
  prim.indices = ids.indices;
  tinygltf::Mesh gmesh;
  gmesh.name = mesh_name;
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);
  // Stored positions are (world - origin) / scale: float relative to the box centre,
  // normalized int16 of the half extent, integers on meshopt's grid.
  const bool scaled = o.encoding == Encoding::Quantized || o.encoding == Encoding::Meshopt;
  out.scale = scaled ? ids.scale : 1.0;
  for (int k = 0; k < 3; ++k) out.origin[k] = vs.origin[k];
  out.triangles = vs.indices.size() / 3;
  out.collapsed = mesh_triangles - out.triangles;
  out.float_positions = ids.float_positions;
  return Status::success();
}

// The screen-coverage hint of MSFT_lod for levels whose errors are `errors` (finest first),
// for an object of bounding-sphere diameter `size`: level i+1 takes over when level i's error
// would no longer show, i.e. once level i+1's error covers at most kLodPixels of a
// kLodScreen-pixel screen: coverage c = size / screen extent, the error spans
// errors[i+1] / size · c · kLodScreen pixels. Below the last value the object covers under
// kLodPixels and nothing is drawn.
constexpr double kLodScreen = 1080, kLodPixels = 1;

std::vector<double> lod_screen_coverage(const std::vector<double>& errors, double size) {
  std::vector<double> c;
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double e = std::max(errors[i + 1], 1e-300);
    c.push_back(std::min(1.0, kLodPixels * size / (e * kLodScreen)));
  }
  c.push_back(kLodPixels / kLodScreen);
  // Non-increasing, as the hint is read.
  for (std::size_t i = 1; i < c.size(); ++i) c[i] = std::min(c[i], c[i - 1]);
  return c;
}

// `level_list`: `level_count` levels, finest first (taken as a pointer so that the callers
// allocate nothing outside the try below). With `part_names`, the levels are instead parts of
// one mesh, each drawn on a node of its own under one root node.
Status write_impl(const std::string& path, const GltfLevel* level_list, std::size_t level_count, const GltfOptions& o,
                  const Skinning* skinning, GltfReport* report, std::vector<GltfReport>* level_reports,
                  std::vector<double>* coverage_out, const std::vector<std::string>* part_names = nullptr) noexcept {
  try {
    const std::vector<GltfLevel> levels(level_list, level_list + level_count);
    if (levels.empty() || !levels[0].mesh) return {StatusCode::InvalidArgument, path + ": no mesh to write"};
    const Mesh& mesh = *levels[0].mesh;
    const BallsView& balls = levels[0].balls;
    if (o.draco_position_bits < 0 || o.draco_position_bits > 30 || o.draco_normal_bits < 1 ||
        o.draco_normal_bits > 30 || o.draco_speed < 0 || o.draco_speed > 10)
      return {StatusCode::InvalidArgument,
              "draco options out of range (bits 1..30, speed 0..10)"};
    if (!(o.max_position_error >= 0) || !std::isfinite(o.max_position_error))
      return {StatusCode::InvalidArgument, "max_position_error must be a finite value >= 0"};
    if (o.shared_origin && o.encoding != Encoding::Float)
      return {StatusCode::Unsupported, path + ": a shared origin is for float positions (the other encodings place a "
                                              "grid on each mesh's own box)"};
    if (o.shared_origin && !(std::isfinite(o.origin[0]) && std::isfinite(o.origin[1]) && std::isfinite(o.origin[2])))
      return {StatusCode::InvalidArgument, path + ": the shared origin must be finite"};
    if (o.colliders == Colliders::Balls && balls.count == 0)
      return {StatusCode::InvalidArgument, path + ": ball colliders need the balls"};
    if (o.colliders == Colliders::Balls)
      if (Status st = validate_balls(balls); !st.ok()) return {st.code, path + ": " + st.message};
    if (skinning && levels.size() > 1)
      return {StatusCode::Unsupported, path + ": levels of detail are written for static meshes only"};
    for (const GltfLevel& l : levels)
      if (!l.mesh) return {StatusCode::InvalidArgument, path + ": a level without a mesh"};

    tinygltf::Model model;
    BufferBuilder buf(model);
    std::map<int, std::string> view_filters;
    std::vector<LevelOut> outs(levels.size());
    for (std::size_t i = 0; i < levels.size(); ++i) {
      GltfOptions lo = o;
      if (levels[i].max_position_error > 0) lo.max_position_error = levels[i].max_position_error;
      const std::string name = part_names ? "union of balls, " + (*part_names)[i]
                               : i == 0  ? std::string("union of balls")
                                         : "union of balls, LOD " + std::to_string(i);
      if (Status st = add_level(model, buf, *levels[i].mesh, levels[i].balls, lo, skinning, name, view_filters, outs[i]);
          !st.ok())
        return part_names         ? Status{st.code, (*part_names)[i] + ": " + st.message}
               : levels.size() > 1 ? Status{st.code, "LOD " + std::to_string(i) + ": " + st.message}
                                   : st;
    }
    // Parts: the figures of the whole are the sums, the bound the largest, the order figures
    // the biggest part's.
    LevelOut whole = outs[0];
    if (part_names) {
      std::size_t biggest = 0;
      for (std::size_t i = 1; i < outs.size(); ++i) {
        whole.stored_vertices += outs[i].stored_vertices;
        whole.triangles += outs[i].triangles;
        whole.collapsed += outs[i].collapsed;
        whole.bound = std::max(whole.bound, outs[i].bound);
        whole.float_positions = whole.float_positions || outs[i].float_positions;
        if (outs[i].triangles > outs[biggest].triangles) biggest = i;
      }
      whole.order = outs[biggest].order;
    }
    const LevelOut& top = whole;
    const double bound = top.bound;
    std::vector<double> coverage;
    // The scene: node 0 (the mesh, or the parts' root) and the ball colliders.
    auto add_scene = [&]() {
      tinygltf::Scene scene;
      scene.name = "ballmesh";
      scene.nodes.push_back(0);
      if (o.colliders == Colliders::Balls) scene.nodes.push_back(detail::add_ball_collider_nodes(model, balls, "colliders"));
      model.scenes.push_back(scene);
      model.defaultScene = 0;
    };
    auto mesh_collider = [&](tinygltf::Node& node, int index) {
      tinygltf::Value::Object geometry, collider, body;
      geometry["node"] = tinygltf::Value(index);
      collider["geometry"] = tinygltf::Value(geometry);
      body["collider"] = tinygltf::Value(collider);
      node.extensions["KHR_physics_rigid_bodies"] = tinygltf::Value(body);
      use_extension(model, "KHR_physics_rigid_bodies", false);
    };
    if (skinning) {
      // A skinned mesh's node transform is ignored: the skin's inverse bind matrices place it.
      detail::add_rig(model, buf, *skinning->rig, top.origin, top.scale, skinning->keep_colliders);
    } else if (part_names) {
      tinygltf::Node root;
      root.name = "ballmesh";
      model.nodes.push_back(root);
      for (std::size_t i = 0; i < levels.size(); ++i) {
        tinygltf::Node node;
        node.name = (*part_names)[i];
        node.mesh = int(i);
        node.translation = {outs[i].origin[0], outs[i].origin[1], outs[i].origin[2]};
        const int index = int(model.nodes.size());
        if (o.colliders == Colliders::Mesh) mesh_collider(node, index);
        model.nodes.push_back(node);
        model.nodes[0].children.push_back(index);
      }
      add_scene();
    } else {
      for (std::size_t i = 0; i < levels.size(); ++i) {
        tinygltf::Node node;  // named: a default node would serialise as null
        node.name = i == 0 ? "ballmesh" : "ballmesh LOD " + std::to_string(i);
        node.mesh = int(i);
        node.translation = {outs[i].origin[0], outs[i].origin[1], outs[i].origin[2]};
        if (outs[i].scale != 1.0) node.scale = {outs[i].scale, outs[i].scale, outs[i].scale};
        if (levels.size() > 1) {
          tinygltf::Value::Object extras;
          extras["error"] = tinygltf::Value(levels[i].error + outs[i].bound);
          extras["position_error_bound"] = tinygltf::Value(outs[i].bound);
          node.extras = tinygltf::Value(extras);
        }
        model.nodes.push_back(node);
      }
      tinygltf::Node& node = model.nodes[0];
      if (o.colliders == Colliders::Mesh) mesh_collider(node, 0);
      if (levels.size() > 1) {
        // MSFT_lod on the finest level's node; the coarser nodes are in no scene.
        tinygltf::Value::Array ids;
        for (std::size_t i = 1; i < levels.size(); ++i) ids.push_back(tinygltf::Value(int(i)));
        tinygltf::Value::Object lod;
        lod["ids"] = tinygltf::Value(ids);
        node.extensions["MSFT_lod"] = tinygltf::Value(lod);
        use_extension(model, "MSFT_lod", false);
        std::vector<double> errors;
        for (std::size_t i = 0; i < levels.size(); ++i) errors.push_back(levels[i].error + outs[i].bound);
        double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], mesh.positions[3 * v + std::size_t(k)]);
            hi[k] = std::max(hi[k], mesh.positions[3 * v + std::size_t(k)]);
          }
        coverage = lod_screen_coverage(errors, std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
        tinygltf::Value::Object extras = node.extras.IsObject() ? node.extras.Get<tinygltf::Value::Object>()
                                                                 : tinygltf::Value::Object{};
        tinygltf::Value::Array cov;
        for (const double c : coverage) cov.push_back(tinygltf::Value(c));
        extras["MSFT_screencoverage"] = tinygltf::Value(cov);
        node.extras = tinygltf::Value(extras);
      }
      add_scene();
    }

    tinygltf::Buffer buffer;
    buffer.data = buf.take();
    std::size_t fallback_bytes = 0;
    if (o.encoding == Encoding::Meshopt)
      if (Status st = detail::pack_meshopt_views(model, buffer.data, view_filters, fallback_bytes); !st.ok())
        return st;
    model.buffers.push_back(std::move(buffer));

    model.asset.version = "2.0";
    model.asset.generator = std::string("ballmesh ") + version_string();
    tinygltf::Value::Object extras;
    const char* encodings[] = {"float", "quantized", "draco", "meshopt"};
    const char* normals[] = {"exact", "smooth", "none"};
    extras["encoding"] = tinygltf::Value(std::string(encodings[int(o.encoding)]));
    extras["normals"] = tinygltf::Value(std::string(normals[int(o.normals)]));
    extras["position_error_bound"] = tinygltf::Value(bound);
    if (o.ball_count) extras["balls"] = tinygltf::Value(int(std::min<std::size_t>(o.ball_count, 2147483647)));
    if (!o.mode.empty()) extras["mode"] = tinygltf::Value(o.mode);
    if (o.tolerance > 0) extras["tolerance"] = tinygltf::Value(o.tolerance);
    if (o.measured_error >= 0) extras["measured_error"] = tinygltf::Value(o.measured_error);
    model.asset.extras = tinygltf::Value(extras);

    tinygltf::TinyGLTF writer;
    std::size_t total = 0;
    if (o.binary) {
      std::ostringstream glb;
      if (!writer.WriteGltfSceneToStream(&model, glb, false, true))
        return {StatusCode::Internal, path + ": tinygltf could not serialise the model"};
      const std::string bytes =
          o.encoding == Encoding::Meshopt ? detail::finish_meshopt_glb(glb.str(), fallback_bytes) : glb.str();
      if (Status st = detail::write_file_atomically(path, bytes); !st.ok()) return st;
      total = bytes.size();
    } else {
      // tinygltf writes the .gltf and its .bin into a private folder beside the target;
      // they are then renamed into place, the .bin first.
      const std::string dir = dir_name(path), name = base_name(path);
      const std::string bin_name = stem(name) + ".bin";
      std::string tmpl = dir + "/." + name + ".tmp-XXXXXX";
      if (!mkdtemp(tmpl.data()))
        return {StatusCode::IoError, path + ": cannot create a file there (" + std::strerror(errno) + ")"};
      const std::string tmp_gltf = tmpl + "/" + name, tmp_bin = tmpl + "/" + bin_name;
      auto clean = [&]() {
        std::remove(tmp_gltf.c_str());
        std::remove(tmp_bin.c_str());
        ::rmdir(tmpl.c_str());
      };
      model.buffers[0].uri = bin_name;
      const std::size_t bin_size = model.buffers[0].data.size();
      if (!writer.WriteGltfSceneToFile(&model, tmp_gltf, false, false, true, false)) {
        clean();
        return {StatusCode::IoError, path + ": cannot write the .gltf and .bin"};
      }
      // tinygltf reports success for files its streams failed to finish (a full disk): read
      // both back, the .bin must be whole and the .gltf must parse.
      struct stat st {}, bst {};
      bool whole = ::stat(tmp_gltf.c_str(), &st) == 0 && ::stat(tmp_bin.c_str(), &bst) == 0 &&
                   std::size_t(bst.st_size) == bin_size;
      if (whole) {
        std::ifstream in(tmp_gltf, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        whole = nlohmann::json::accept(text.str());
        if (whole && o.encoding == Encoding::Meshopt) {
          // The extension objects tinygltf cannot write, put in by hand and checked again.
          nlohmann::json doc = nlohmann::json::parse(text.str());
          detail::finish_meshopt_json(doc, fallback_bytes);
          const std::string finished = doc.dump(2);
          whole = detail::write_file_atomically(tmp_gltf, finished).ok() && ::stat(tmp_gltf.c_str(), &st) == 0 &&
                  std::size_t(st.st_size) == finished.size();
        }
      }
      if (!whole) {
        clean();
        return {StatusCode::IoError, path + ": the .gltf and .bin could not be written whole"};
      }
      total = std::size_t(st.st_size) + bin_size;
      if (std::rename(tmp_bin.c_str(), (dir + "/" + bin_name).c_str()) != 0 ||
          std::rename(tmp_gltf.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        clean();
        return {StatusCode::IoError, path + ": cannot move the files into place (" + reason + ")"};
      }
      ::rmdir(tmpl.c_str());
    }
    auto fill = [&](const LevelOut& l, GltfReport& r) {
      r.vertices = l.stored_vertices;
      r.triangles = l.triangles;
      r.collapsed_triangles = l.collapsed;
      r.position_error_bound = l.bound;
      r.order = l.order;
      r.float_positions = l.float_positions;
    };
    if (report) {
      fill(top, *report);
      report->bytes = total;
      report->uncompressed_bytes = fallback_bytes;
    }
    if (level_reports) {
      // Each level's bytes: its views as stored (meshopt: the encoded streams).
      level_reports->assign(levels.size(), GltfReport{});
      for (std::size_t i = 0; i < levels.size(); ++i) {
        GltfReport& r = (*level_reports)[i];
        fill(outs[i], r);
        for (int v = outs[i].first_view; v < outs[i].end_view; ++v) {
          const tinygltf::BufferView& view = model.bufferViews[std::size_t(v)];
          const bool encoded = view.extras.Has("EXT_meshopt_compression");
          r.bytes += encoded ? std::size_t(view.extras.Get("EXT_meshopt_compression").Get("byteLength").GetNumberAsInt())
                             : view.byteLength;
          if (encoded) r.uncompressed_bytes += view.byteLength;
        }
      }
    }
    if (coverage_out) *coverage_out = coverage;
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::Internal, path, ": ", e.what());
  } catch (...) {
    return Status::failure(StatusCode::Internal, path, ": unexpected error");
  }
}

}  // namespace

Status write_gltf(const std::string& path, const Mesh& mesh, const BallsView& balls, const GltfOptions& options,
                  GltfReport* report) noexcept {
  const GltfLevel level{&mesh, balls, 0, 0};
  return write_impl(path, &level, 1, options, nullptr, report, nullptr, nullptr);
}

Status write_gltf_parts(const std::string& path, const Mesh& mesh, const BallsView& balls,
                        const std::vector<std::uint32_t>& triangle_part, const std::vector<std::string>& part_names,
                        const GltfOptions& options, GltfReport* report) noexcept {
  try {
    if (options.encoding != Encoding::Float)
      return {StatusCode::Unsupported, path + ": parts are written with float positions: a quantization grid per part "
                                              "would open the seams between them"};
    if (triangle_part.size() != mesh.triangle_count())
      return {StatusCode::InvalidArgument, path + ": triangle_part must give every triangle's part"};
    for (const std::uint32_t p : triangle_part)
      if (p >= part_names.size())
        return {StatusCode::InvalidArgument, path + ": a triangle's part " + std::to_string(p) + " is not below the " +
                                                 std::to_string(part_names.size()) + " parts named"};
    GltfOptions o = options;
    if (!o.shared_origin) {
      detail::box_centre(mesh, o.origin);
      o.shared_origin = true;
    }
    std::vector<Mesh> parts(part_names.size());
    std::vector<GltfLevel> levels;
    std::vector<std::string> names;
    std::vector<std::uint32_t> index;
    for (std::uint32_t k = 0; k < part_names.size(); ++k) {
      detail::part_mesh(mesh, triangle_part, k, index, parts[k]);
      if (parts[k].triangle_count() == 0) continue;
      levels.push_back({&parts[k], balls, 0, 0});
      names.push_back(part_names[k]);
    }
    if (levels.empty()) return {StatusCode::InvalidArgument, path + ": no mesh to write"};
    return write_impl(path, levels.data(), levels.size(), o, nullptr, report, nullptr, nullptr, &names);
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  }
}

Status write_gltf_lods(const std::string& path, const std::vector<GltfLevel>& levels, const GltfOptions& options,
                       GltfLodReport* report) noexcept {
  try {
    std::vector<GltfReport> per_level;
    std::vector<double> coverage;
    GltfReport whole;
    const Status st = write_impl(path, levels.data(), levels.size(), options, nullptr, &whole, &per_level, &coverage);
    if (st.ok() && report) {
      report->levels = std::move(per_level);
      report->screen_coverage = std::move(coverage);
      report->bytes = whole.bytes;
    }
    return st;
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  }
}

Status write_skinned_gltf(const std::string& path, const Mesh& mesh, const BallsView& balls, const SkinWeights& weights,
                          const importers::Rig& rig, const GltfOptions& options, bool keep_colliders,
                          GltfReport* report) noexcept {
  try {
    if (rig.empty()) return {StatusCode::InvalidArgument, path + ": a skinned glTF needs a rig with joints"};
    if (options.colliders == Colliders::Mesh)
      return {StatusCode::Unsupported, path + ": a skinned mesh is not written as its own collider (a deforming triangle "
                                              "collider); the balls on their joints are (Colliders::Balls)"};
    keep_colliders = keep_colliders || options.colliders == Colliders::Balls;
    if (keep_colliders && rig.ball_nodes.size() != balls.count)
      return {StatusCode::InvalidArgument, path + ": --keep-colliders needs the rig's balls, the ones meshed"};
    GltfOptions o = options;
    o.colliders = Colliders::None;  // the rig's nodes carry them
    const Skinning skinning{&weights, &rig, keep_colliders};
    const GltfLevel level{&mesh, balls, 0, 0};
    return write_impl(path, &level, 1, o, &skinning, report, nullptr, nullptr);
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  }
}

}  // namespace ballmesh::exporters
