// SPDX-License-Identifier: GPL-3.0-or-later
// Linear blend skinning as glTF 2.0 defines it. On its own (no geometry types): the importers'
// sanitized build compiles it beside them to pose skinned files.
#include <ballmesh/skinning.h>

#include <algorithm>
#include <string>

namespace ballmesh {

Status skin_positions(const std::vector<double>& positions, const SkinWeights& weights, const double* matrices,
                      std::size_t matrix_count, std::vector<double>& out) noexcept {
  try {
    const std::size_t nv = positions.size() / 3;
    if (weights.weights.size() != 4 * nv || weights.joints.size() != 4 * nv)
      return {StatusCode::InvalidArgument, "skin_positions needs four joints and weights per vertex"};
    for (const std::uint16_t j : weights.joints)
      if (j >= matrix_count)
        return {StatusCode::InvalidArgument, "joint " + std::to_string(j) + " has no matrix (" +
                                                 std::to_string(matrix_count) + " given)"};
    out.assign(3 * nv, 0.0);
    for (std::size_t v = 0; v < nv; ++v) {
      const double* p = &positions[3 * v];
      double q[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const double w = weights.weights[4 * v + std::size_t(k)];
        if (w == 0) continue;
        const double* m = matrices + 16 * std::size_t(weights.joints[4 * v + std::size_t(k)]);
        for (int r = 0; r < 3; ++r) q[r] += w * (m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
      }
      std::copy(q, q + 3, &out[3 * v]);
    }
    return Status::success();
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while skinning");
  }
}

}  // namespace ballmesh
