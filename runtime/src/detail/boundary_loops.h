// SPDX-License-Identifier: GPL-3.0-or-later
// Chaining arcs into the boundary loops of each ball's exposed region (DESIGN.md §4):
// at a boundary vertex (i, j, k) the loop on ball i switches from circle (i, j) to (i, k).
#pragma once

#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/status.h>

#include "detail/dual_complex.h"

namespace ballmesh::detail {

// The points of each arc, in the arc's own direction (patch i's). For an arc between two
// boundary vertices: start, interior points..., end. For a full circle: its points only.
// Every arc's points are in one array (a vector per arc cost about 40 bytes and an allocation
// an arc, 5.6M of them for the loose 1M union): an arc placed again is appended at the end,
// its old run left unused, so resampling a few arcs moves no other. The array holds at most
// kMaxEntries (runs start at 32-bit offsets: 8-byte ones were 23 MB more of the loose 1M
// union's patch stage); the caller checks has_room first.
class ArcPoints {
 public:
  static constexpr std::size_t kMaxEntries = 0xffffffffu;
  bool has_room(std::size_t more) const { return more <= kMaxEntries - points_.size(); }

  // One arc's points; valid until the next place_run.
  struct Run {
    const std::uint32_t *first, *last;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
    std::reverse_iterator<const std::uint32_t*> rbegin() const { return std::reverse_iterator<const std::uint32_t*>(last); }
    std::reverse_iterator<const std::uint32_t*> rend() const { return std::reverse_iterator<const std::uint32_t*>(first); }
    std::size_t size() const { return std::size_t(last - first); }
    std::uint32_t operator[](std::size_t k) const { return first[k]; }
    std::uint32_t front() const { return *first; }
    std::uint32_t back() const { return last[-1]; }
  };

  Run operator[](std::size_t a) const {
    const std::uint32_t* p = points_.data() + first_[a];
    return {p, p + count_[a]};
  }
  // Arc a placed again: a run of `length` points appended at the end (its old run left
  // unused), to be written through the pointer returned.
  std::uint32_t* place_run(std::size_t a, std::uint32_t length) {
    first_[a] = std::uint32_t(points_.size());
    count_[a] = length;
    points_.resize(points_.size() + length);
    return points_.data() + first_[a];
  }
  // Every arc at once, arc a with counts[a] points, laid out as place_run one arc after
  // another in order would; room for `reserve` points in all. The points are then written
  // through slot(a), by any thread for its own arcs.
  void lay_out(const std::vector<std::uint32_t>& counts, std::size_t reserve) {
    points_.clear();
    points_.reserve(reserve);
    first_.resize(counts.size());
    count_ = counts;
    std::size_t at = 0;
    for (std::size_t a = 0; a < counts.size(); ++a) {
      first_[a] = std::uint32_t(at);
      at += counts[a];
    }
    points_.resize(at);
  }
  std::uint32_t* slot(std::size_t a) { return points_.data() + first_[a]; }

 private:
  std::vector<std::uint32_t> points_;
  std::vector<std::uint32_t> first_;
  std::vector<std::uint32_t> count_;
};

struct BallLoops {
  std::uint32_t ball = kNone;
  std::vector<std::vector<std::uint32_t>> loops;  // vertex ids, exposed region on the left
  std::vector<std::uint32_t> arcs;                // arcs on this ball (indices into complex.arcs)
};

// Every ball with an arc, ascending, and its arcs, ascending: entry k is ball balls[k], with
// arcs[start[k] .. start[k + 1]). The loops are chained from it a ball at a time where they
// are used (link_ball_loops), not kept for every ball at once: as a vector per ball and per
// loop they were 261 MiB of the loose 1M union's patch-stage peak; this is 53 MB.
struct BallArcs {
  std::vector<std::uint32_t> balls, start, arcs;
  std::size_t size() const { return balls.size(); }
  const std::uint32_t* arcs_begin(std::size_t k) const { return arcs.data() + start[k]; }
  const std::uint32_t* arcs_end(std::size_t k) const { return arcs.data() + start[k + 1]; }
};

// Each arc once on each of its balls, grouped by ball.
void group_arcs_by_ball(const DualComplex& complex, BallArcs& out);

// Buffers link_ball_loops works in, reused from one ball to the next.
struct LinkScratch {
  std::vector<std::pair<std::int32_t, std::uint32_t>> outgoing;
  std::vector<std::uint8_t> used;
  std::vector<std::uint32_t> loop;
};

// Chains the loops of one ball from its arcs (`ball.ball`, `ball.arcs`), reusing the
// vectors of `ball.loops`. Fails with Internal when the arcs do not close up into loops (a
// boundary vertex reached by other than one incoming and one outgoing arc).
Status link_ball_loops(const DualComplex& complex, const ArcPoints& points, BallLoops& ball,
                       LinkScratch& scratch);

}  // namespace ballmesh::detail
