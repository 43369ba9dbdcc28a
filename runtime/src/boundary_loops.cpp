// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/boundary_loops.h"

#include <algorithm>
#include <string>
#include <utility>

namespace ballmesh::detail {

Status link_ball_loops(const DualComplex& complex, const ArcPoints& points, BallLoops& ball,
                       LinkScratch& scratch) {
  std::size_t loop_count = 0;  // ball.loops' vectors are reused: relinking allocates little
  // On ball j an arc runs end -> start.
  auto reversed = [&](std::uint32_t a) { return complex.arcs[a].j == ball.ball; };
  auto from_of = [&](std::uint32_t a) {
    return reversed(a) ? complex.arcs[a].end : complex.arcs[a].start;
  };
  auto to_of = [&](std::uint32_t a) {
    return reversed(a) ? complex.arcs[a].start : complex.arcs[a].end;
  };
  auto append = [&](std::uint32_t a, std::vector<std::uint32_t>& loop) {
    const ArcPoints::Run pts = points[a];
    if (complex.arcs[a].start < 0) {  // full circle: every point
      if (!reversed(a)) loop.insert(loop.end(), pts.begin(), pts.end());
      else loop.insert(loop.end(), pts.rbegin(), pts.rend());
      return;
    }
    // All but the last point; the next arc starts there.
    if (!reversed(a)) loop.insert(loop.end(), pts.begin(), pts.end() - 1);
    else loop.insert(loop.end(), pts.rbegin(), pts.rend() - 1);
  };

  const std::size_t m = ball.arcs.size();
  auto& outgoing = scratch.outgoing;  // (from vertex, arc slot)
  outgoing.clear();
  for (std::uint32_t k = 0; k < m; ++k)
    if (from_of(ball.arcs[k]) >= 0) outgoing.emplace_back(from_of(ball.arcs[k]), k);
  std::sort(outgoing.begin(), outgoing.end());
  for (std::size_t k = 1; k < outgoing.size(); ++k)
    if (outgoing[k].first == outgoing[k - 1].first)
      return {StatusCode::Internal,
              "two arcs of ball " + std::to_string(ball.ball) + " leave one boundary vertex"};
  std::vector<std::uint8_t>& used = scratch.used;
  used.assign(m, 0);
  std::vector<std::uint32_t>& loop = scratch.loop;
  for (std::size_t k = 0; k < m; ++k) {
    if (used[k]) continue;
    loop.clear();
    std::size_t cur = k;
    if (from_of(ball.arcs[k]) < 0) {
      used[k] = 1;
      append(ball.arcs[k], loop);
    } else {
      const std::int32_t first = from_of(ball.arcs[k]);
      for (std::size_t guard = 0;; ++guard) {
        if (used[cur] || guard > m)
          return {StatusCode::Internal,
                  "the arcs of ball " + std::to_string(ball.ball) + " do not close into loops"};
        used[cur] = 1;
        append(ball.arcs[cur], loop);
        const std::int32_t to = to_of(ball.arcs[cur]);
        if (to == first) break;
        const auto it = std::lower_bound(outgoing.begin(), outgoing.end(),
                                         std::make_pair(to, std::uint32_t(0)));
        if (it == outgoing.end() || it->first != to)
          return {StatusCode::Internal,
                  "the arcs of ball " + std::to_string(ball.ball) + " do not close into loops"};
        cur = it->second;
      }
    }
    // Copied at its final size: one allocation per loop, none when relinking into a loop
    // vector that is big enough already.
    if (loop_count < ball.loops.size()) ball.loops[loop_count].assign(loop.begin(), loop.end());
    else ball.loops.emplace_back(loop.begin(), loop.end());
    ++loop_count;
  }
  ball.loops.resize(loop_count);
  return Status::success();
}

void group_arcs_by_ball(const DualComplex& complex, BallArcs& out) {
  // A counting sort keeps the arcs of one ball ascending.
  std::uint32_t balls = 0;
  for (const CircleArc& a : complex.arcs) balls = std::max({balls, a.i + 1, a.j + 1});
  std::vector<std::uint32_t> start(std::size_t(balls) + 1, 0);
  for (const CircleArc& a : complex.arcs) {
    ++start[a.i + 1];
    ++start[a.j + 1];
  }
  for (std::uint32_t b = 0; b < balls; ++b) start[b + 1] += start[b];
  out.arcs.assign(start[balls], 0);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t a = 0; a < complex.arcs.size(); ++a) {
      out.arcs[fill[complex.arcs[a].i]++] = a;
      out.arcs[fill[complex.arcs[a].j]++] = a;
    }
  }
  out.balls.clear();
  out.start.clear();
  for (std::uint32_t b = 0; b < balls; ++b) {
    if (start[b] == start[b + 1]) continue;
    out.balls.push_back(b);
    out.start.push_back(start[b]);
  }
  out.start.push_back(start[balls]);
}

}  // namespace ballmesh::detail
