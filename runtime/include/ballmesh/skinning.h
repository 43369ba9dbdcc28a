// SPDX-License-Identifier: GPL-3.0-or-later
// Skin weights for the mesh of balls on a skeleton, and linear blend skinning as glTF 2.0
// defines it (§3.7.3.3): a vertex at v moves to sum_k w_k · M_{j_k} · v.
//
// A vertex of build_mesh lies on one ball inside a patch, on two along an arc, on three at a
// boundary vertex. Its joints are those balls' joints, and, so that a bent joint neither
// tears nor folds abruptly, the joints of other balls within a blend zone of it:
//   ball b (joint j) counts with f(1 - d_b / (width · r_b)), d_b = |p - c_b| - r_b >= 0,
// its distance from the vertex (0 for the balls the vertex lies on), when b's joint is one of
// the vertex's or in contact with one of them (a ball of each overlaps: two thighs side by
// side are near but not joined, and must not drag each other along). A joint takes the largest
// count of its balls; the four largest are kept and normalised to sum 1. Each count is a
// continuous function of the vertex position, so the weights vary smoothly over a patch and
// agree across arcs (up to the contact rule where the vertex's joints change, and the cut to
// four). The zone of ball b reaches width · r_b out from its sphere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

enum class BlendRule : std::uint8_t {
  // Only the balls the vertex lies on, equally: each patch moves rigidly with its joint and
  // arcs between joints take the mean (width is ignored).
  Rigid,
  // f(s) = s: weights fall linearly across the zone.
  Linear,
  // f(s) = s²(3 - 2s) (smoothstep): no kink where the zone begins and ends. The default.
  Smooth,
};

struct SkinWeightOptions {
  BlendRule rule = BlendRule::Smooth;
  // The zone's reach as a fraction of each ball's radius. [Limit: > 0 and <= 4]
  // [Default: 1, chosen on the two-bone limb bent to 90 degrees (README, "Skinned proxies"):
  // the narrowest smooth zone whose skinned mesh does not cut through itself there]
  double width = 1.0;
};

// Four influences per vertex: joints[4 v + k] with weights[4 v + k], heaviest first; unused
// slots hold joint 0 and weight 0; the weights of a vertex sum to 1 (within float rounding).
struct SkinWeights {
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::size_t vertex_count() const noexcept { return weights.size() / 4; }
};

struct SkinWeightStats {
  std::uint32_t joints = 0;                // distinct joints of the balls
  std::uint32_t blended_vertices = 0;      // vertices with more than one influence
  std::uint32_t truncated_vertices = 0;    // vertices that had more than four joints in reach
  double seconds = 0.0;
};

// Weights for `mesh` (as build_mesh made it from `balls`: its vertex_balls are used) from the
// joint of each ball (balls.joints, required; joints below 65536). Deterministic, and the
// same with or without the context's parallel_for.
[[nodiscard]] Status compute_skin_weights(Context& context, const BallsView& balls, const Mesh& mesh,
                                          const SkinWeightOptions& options, SkinWeights& out,
                                          SkinWeightStats* stats = nullptr) noexcept;

// Linear blend skinning: out (3 per vertex) = sum_k weights[4v+k] · matrices[joints[4v+k]] ·
// positions[v], the matrices column-major, 16 per joint, `matrix_count` of them. Fails with
// InvalidArgument on a joint index past matrix_count.
[[nodiscard]] Status skin_positions(const std::vector<double>& positions, const SkinWeights& weights,
                                    const double* matrices, std::size_t matrix_count,
                                    std::vector<double>& out) noexcept;

}  // namespace ballmesh
