// SPDX-License-Identifier: GPL-3.0-or-later
// Skin weights from the balls a vertex lies on and the balls within the blend zone around it
// (ballmesh/skinning.h gives the rule).
#include <ballmesh/skinning.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <string>

#include "detail/ball_grid.h"
#include "detail/parallel.h"

namespace ballmesh {
namespace {

constexpr std::uint32_t kNoJoint = 0xFFFFFFFFu;

struct Influence {
  std::uint32_t joint;
  double weight;
};

double falloff(BlendRule rule, double s) {
  if (s <= 0) return 0;
  if (s >= 1) return 1;
  return rule == BlendRule::Linear ? s : s * s * (3 - 2 * s);
}

// Keeps the joint's largest count.
void add(std::vector<Influence>& list, std::uint32_t joint, double w) {
  for (Influence& in : list)
    if (in.joint == joint) {
      in.weight = std::max(in.weight, w);
      return;
    }
  list.push_back({joint, w});
}

}  // namespace

Status compute_skin_weights(Context& context, const BallsView& balls, const Mesh& mesh,
                            const SkinWeightOptions& options, SkinWeights& out,
                            SkinWeightStats* stats) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  out.joints.clear();
  out.weights.clear();
  try {
    if (Status st = validate_balls(balls); !st.ok()) return st;
    if (!balls.joints) return {StatusCode::InvalidArgument, "skin weights need the joint of each ball (BallsView::joints)"};
    if (options.rule != BlendRule::Rigid && !(options.width > 0 && options.width <= 4))
      return {StatusCode::InvalidArgument, "the blend width must be > 0 and <= 4 (a fraction of each ball's radius)"};
    const std::size_t nv = mesh.vertex_count();
    if (mesh.vertex_balls.size() != 3 * nv)
      return {StatusCode::InvalidArgument, "skin weights need the mesh's vertex balls (a mesh from build_mesh)"};
    std::vector<detail::Ball> ball(balls.count);
    std::vector<std::uint32_t> joint(balls.count);
    std::vector<std::uint8_t> seen;
    for (std::size_t i = 0; i < balls.count; ++i) {
      double b[4];
      read_ball(balls, i, b);
      ball[i] = {detail::Vec3(b[0], b[1], b[2]), b[3]};
      joint[i] = read_joint(balls, i);
      if (joint[i] > 65535)
        return {StatusCode::InvalidArgument, "ball " + std::to_string(i) + " has joint " + std::to_string(joint[i]) +
                                                 " (joints must be below 65536)"};
      if (joint[i] >= seen.size()) seen.resize(joint[i] + 1, 0);
      seen[joint[i]] = 1;
    }
    for (const std::uint32_t b : mesh.vertex_balls)
      if (b != Mesh::no_ball && b >= balls.count)
        return {StatusCode::InvalidArgument, "a vertex lies on ball " + std::to_string(b) + ", which is not among the " +
                                                 std::to_string(balls.count) + " balls given"};
    const bool blend = options.rule != BlendRule::Rigid;
    const detail::BallGrid grid(ball);
    // Joints blend only with joints whose balls meet theirs: two thighs side by side, or a
    // finger beside the next, are close but not joined, and moving apart they must not drag
    // each other's surface along.
    std::vector<std::uint64_t> contacts;
    if (blend) {
      for (std::size_t i = 0; i < ball.size(); ++i)
        grid.for_within(ball[i].c, ball[i].r, [&](std::uint32_t b) {
          if (joint[b] == joint[i] || glm::length(ball[b].c - ball[i].c) >= ball[b].r + ball[i].r) return;
          contacts.push_back(std::uint64_t(joint[i]) << 32 | joint[b]);
        });
      std::sort(contacts.begin(), contacts.end());
      contacts.erase(std::unique(contacts.begin(), contacts.end()), contacts.end());
    }
    auto in_contact = [&](std::uint32_t a, std::uint32_t b) {
      return std::binary_search(contacts.begin(), contacts.end(), std::uint64_t(a) << 32 | b);
    };
    // Per ball i, the balls whose zone reaches some point of its sphere and whose joint may
    // blend with i's: |c_i - c_b| < r_i + (1 + width) r_b. A vertex on ball i looks at those
    // only: a ball far from every other joint's balls has none, and its vertices cost nothing.
    std::vector<std::uint32_t> reach_start(ball.size() + 1, 0), reach;
    if (blend) {
      double rmax = 0;
      for (const detail::Ball& b : ball) rmax = std::max(rmax, b.r);
      for (std::size_t i = 0; i < ball.size(); ++i) {
        grid.for_within(ball[i].c, ball[i].r + options.width * rmax, [&](std::uint32_t b) {
          if (joint[b] == joint[i] || !in_contact(joint[i], joint[b])) return;
          if (glm::length(ball[b].c - ball[i].c) < ball[i].r + (1 + options.width) * ball[b].r) reach.push_back(b);
        });
        reach_start[i + 1] = std::uint32_t(reach.size());
      }
    }
    out.joints.assign(4 * nv, 0);
    out.weights.assign(4 * nv, 0.0f);
    std::vector<std::uint8_t> truncated(nv, 0);
    detail::parallel_for(context.hooks(), nv, 512, [&](std::size_t begin, std::size_t end) {
      std::vector<Influence> list;
      for (std::size_t v = begin; v < end; ++v) {
        list.clear();
        const detail::Vec3 p(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
        const std::uint32_t* own = &mesh.vertex_balls[3 * v];
        for (int k = 0; k < 3; ++k)
          if (own[k] != Mesh::no_ball) add(list, joint[own[k]], 1.0);
        std::uint32_t own_joint[3];
        for (int k = 0; k < 3; ++k) own_joint[k] = own[k] != Mesh::no_ball ? joint[own[k]] : kNoJoint;
        for (int k = 0; k < 3; ++k) {
          if (own[k] == Mesh::no_ball) continue;
          for (std::uint32_t x = reach_start[own[k]]; x < reach_start[own[k] + 1]; ++x) {
            const std::uint32_t b = reach[x];
            // The vertex's own joints count fully already.
            const std::uint32_t j = joint[b];
            if (j == own_joint[0] || j == own_joint[1] || j == own_joint[2]) continue;
            const double d = std::max(0.0, glm::length(p - ball[b].c) - ball[b].r);
            const double w = falloff(options.rule, 1.0 - d / (options.width * ball[b].r));
            if (w > 0) add(list, j, w);
          }
        }
        // Heaviest first, ties by joint: the same order however the grid listed the balls.
        std::sort(list.begin(), list.end(), [](const Influence& a, const Influence& b) {
          return a.weight != b.weight ? a.weight > b.weight : a.joint < b.joint;
        });
        if (list.size() > 4) {
          truncated[v] = 1;
          list.resize(4);
        }
        double sum = 0;
        for (const Influence& in : list) sum += in.weight;
        float rest = 1.0f;
        for (std::size_t k = list.size(); k-- > 1;) {
          const float w = float(list[k].weight / sum);
          out.weights[4 * v + k] = w;
          rest -= w;
        }
        // The heaviest takes what the others leave, so the float sum is 1 to rounding.
        if (!list.empty()) out.weights[4 * v] = rest;
        for (std::size_t k = 0; k < list.size(); ++k) out.joints[4 * v + k] = std::uint16_t(list[k].joint);
        // That can leave it an ulp below the next (equal weights): put the slots in order again.
        for (std::size_t k = 1; k < list.size(); ++k)
          for (std::size_t l = k; l > 0 && out.weights[4 * v + l] > out.weights[4 * v + l - 1]; --l) {
            std::swap(out.weights[4 * v + l], out.weights[4 * v + l - 1]);
            std::swap(out.joints[4 * v + l], out.joints[4 * v + l - 1]);
          }
      }
    });
    if (stats) {
      *stats = SkinWeightStats{};
      stats->joints = std::uint32_t(std::count(seen.begin(), seen.end(), std::uint8_t(1)));
      for (std::size_t v = 0; v < nv; ++v) {
        stats->blended_vertices += out.weights[4 * v + 1] > 0;
        stats->truncated_vertices += truncated[v];
      }
      stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    out.joints.clear();
    out.weights.clear();
    return Status::failure(StatusCode::OutOfMemory, "out of memory while computing skin weights");
  } catch (...) {
    out.joints.clear();
    out.weights.clear();
    return Status::failure(StatusCode::Internal, "unexpected error while computing skin weights");
  }
}

}  // namespace ballmesh
