// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/boundary_loops.h"

#include <algorithm>
#include <string>

namespace ballmesh::detail {

Status build_boundary_loops(const DualComplex& complex, const ArcPoints& points,
                            std::vector<BallLoops>& out) {
  out.clear();
  struct Use {
    std::uint32_t ball, arc;
    bool reversed;  // on ball j the arc runs end -> start
  };
  std::vector<Use> uses;
  uses.reserve(2 * complex.arcs.size());
  for (std::uint32_t a = 0; a < complex.arcs.size(); ++a) {
    uses.push_back({complex.arcs[a].i, a, false});
    uses.push_back({complex.arcs[a].j, a, true});
  }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
    return x.ball != y.ball ? x.ball < y.ball : x.arc != y.arc ? x.arc < y.arc : x.reversed < y.reversed;
  });

  auto from_of = [&](const Use& u) {
    const CircleArc& arc = complex.arcs[u.arc];
    return u.reversed ? arc.end : arc.start;
  };
  auto to_of = [&](const Use& u) {
    const CircleArc& arc = complex.arcs[u.arc];
    return u.reversed ? arc.start : arc.end;
  };
  auto append = [&](const Use& u, std::vector<std::uint32_t>& loop) {
    const auto& pts = points[u.arc];
    const CircleArc& arc = complex.arcs[u.arc];
    if (arc.start < 0) {  // full circle: every point
      if (!u.reversed) loop.insert(loop.end(), pts.begin(), pts.end());
      else loop.insert(loop.end(), pts.rbegin(), pts.rend());
      return;
    }
    // All but the last point; the next arc starts there.
    if (!u.reversed) loop.insert(loop.end(), pts.begin(), pts.end() - 1);
    else loop.insert(loop.end(), pts.rbegin(), pts.rend() - 1);
  };

  std::vector<std::pair<std::int32_t, std::uint32_t>> outgoing;  // (from vertex, use index)
  std::vector<std::uint8_t> used;
  for (std::size_t lo = 0; lo < uses.size();) {
    std::size_t hi = lo;
    while (hi < uses.size() && uses[hi].ball == uses[lo].ball) ++hi;
    BallLoops ball;
    ball.ball = uses[lo].ball;
    outgoing.clear();
    for (std::size_t k = lo; k < hi; ++k) {
      ball.arcs.push_back(uses[k].arc);
      if (from_of(uses[k]) >= 0) outgoing.emplace_back(from_of(uses[k]), std::uint32_t(k));
    }
    std::sort(outgoing.begin(), outgoing.end());
    for (std::size_t k = 1; k < outgoing.size(); ++k)
      if (outgoing[k].first == outgoing[k - 1].first)
        return {StatusCode::Internal,
                "two arcs of ball " + std::to_string(ball.ball) + " leave one boundary vertex"};
    used.assign(hi - lo, 0);
    for (std::size_t k = lo; k < hi; ++k) {
      if (used[k - lo]) continue;
      std::vector<std::uint32_t> loop;
      std::size_t cur = k;
      if (from_of(uses[k]) < 0) {
        used[k - lo] = 1;
        append(uses[k], loop);
      } else {
        const std::int32_t first = from_of(uses[k]);
        for (std::size_t guard = 0;; ++guard) {
          if (used[cur - lo] || guard > hi - lo)
            return {StatusCode::Internal,
                    "the arcs of ball " + std::to_string(ball.ball) + " do not close into loops"};
          used[cur - lo] = 1;
          append(uses[cur], loop);
          const std::int32_t to = to_of(uses[cur]);
          if (to == first) break;
          const auto it = std::lower_bound(outgoing.begin(), outgoing.end(),
                                           std::make_pair(to, std::uint32_t(0)));
          if (it == outgoing.end() || it->first != to)
            return {StatusCode::Internal,
                    "the arcs of ball " + std::to_string(ball.ball) + " do not close into loops"};
          cur = it->second;
        }
      }
      ball.loops.push_back(std::move(loop));
    }
    out.push_back(std::move(ball));
    lo = hi;
  }
  return Status::success();
}

}  // namespace ballmesh::detail
