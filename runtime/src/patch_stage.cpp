// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/patch_stage.h"

#include "detail/canonical_order.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "detail/arc_sampling.h"
#include "detail/boundary_loops.h"
#include "detail/parallel.h"
#include "detail/patch_tessellation.h"

namespace ballmesh::detail {
namespace {

// Rounds of finer arc sampling before a patch is given up on. Rounds touch only the arcs
// whose chords crossed and the patches on both sides of them, so they are cheap; but finer
// arcs can make a neighbour's chords cross in turn, and on the coarse chords of paper mode
// over interpolated medial axes such chains ran longer than 64 rounds (chuyiyao-test3
// failed at 64 and built at 200). The work is bounded as well: all rounds together redo at most
// kResamplingBudget times as many patches as the union has, plus a few thousand.
constexpr int kMaxResampling = 256;
constexpr std::size_t kResamplingBudget = 2, kResamplingSlack = 4096;
// An arc of 65,536 segments has chords within about 1e-9 of its radius of the circle, the
// contact rule's scale: arcs still crossing there will not come apart by sampling, and
// giving up then bounds the time an unresolvable input takes.
constexpr std::uint32_t kMaxArcSegments = 1u << 16;

// The pole for ball i's projection: towards the neighbour whose cap on S_i is largest
// (that cap's centre is covered by the neighbour, and deepest inside it).
//
// A pair that nearly touches, each the other's largest cap, would be meshed as mirror images:
// both projections centred on the one tiny contact circle, the same arc points, the same
// refinement, so each ring of points round the circle on S_i lands next to the same ring on
// S_j, where the two sheets are closer than 1e-9 of their radii (stress seeds 764, 2759,
// 7904, 9157: vertices 4e-10 to 6e-9 apart; no Draco bit count keeps them apart). The ball
// of the higher index tilts its pole by a twentieth of the cap's angle (still inside the
// cap, still covered): its stereographic image of the contact circle is then off-centre,
// its arc points lie differently spaced on it, and its rings no longer mirror the other's.
// Only a little: tilted by half the angle, the plane's origin (the far side of the ball) fell
// outside the polygon of a coarse arc's few points, and the far side was left out (soak
// seed 7039, ball 16210).
constexpr double kNearTangentCapSine = 1e-2, kNearTangentTilt = 0.05;  // of the cap's angle
Vec3 choose_pole(const std::vector<Ball>& balls, const DualComplex& complex, const BallLoops& bl) {
  const Ball& bi = balls[bl.ball];
  double best_cos = 2.0;
  std::uint32_t best_neighbour = 0;
  Vec3 pole(0, 0, 1);
  for (const std::uint32_t a : bl.arcs) {
    const CircleArc& arc = complex.arcs[a];
    const std::uint32_t j = arc.i == bl.ball ? arc.j : arc.i;
    const Ball& bj = balls[j];
    const Vec3 d = bj.c - bi.c;
    const double len = glm::length(d);
    const double cos_cap = (bi.r * bi.r + len * len - bj.r * bj.r) / (2.0 * bi.r * len);
    if (cos_cap < best_cos) {
      best_cos = cos_cap;
      best_neighbour = j;
      pole = d / len;
    }
  }
  const double sin_cap = best_cos < 1.0 ? std::sqrt(1.0 - best_cos * best_cos) : 0.0;
  if (best_cos > 0 && sin_cap > 0 && sin_cap < kNearTangentCapSine && best_neighbour < bl.ball) {
    // A direction across the axis: from the coordinate axis least along it.
    const Vec3 a = std::fabs(pole.x) <= std::fabs(pole.y) && std::fabs(pole.x) <= std::fabs(pole.z) ? Vec3(1, 0, 0)
                   : std::fabs(pole.y) <= std::fabs(pole.z)                                           ? Vec3(0, 1, 0)
                                                                                                      : Vec3(0, 0, 1);
    const Vec3 across = glm::normalize(glm::cross(pole, a));
    const double tilt = kNearTangentTilt * std::asin(sin_cap);
    pole = glm::normalize(std::cos(tilt) * pole + std::sin(tilt) * across);
  }
  return pole;
}

// Arc a's run of points: its start vertex, its segments' interior points, its end vertex
// (a full circle: its segments' points alone). The interior points are new positions.
std::uint32_t run_length(const CircleArc& arc, std::uint32_t segments) { return segments + (arc.start >= 0 ? 1 : 0); }
std::uint32_t new_point_count(const CircleArc& arc, std::uint32_t segments) { return segments - (arc.start >= 0 ? 1 : 0); }

// Writes arc a's run to `run`, its new points to positions[first_new, ...).
void write_arc_run(const CircleArc& arc, const ArcGeometry& g, std::uint32_t segments, std::uint32_t first_new,
                   std::uint32_t* run, Vec3* positions) {
  std::uint32_t at = first_new;
  if (arc.start >= 0) *run++ = std::uint32_t(arc.start);
  for (std::uint32_t k = arc.start >= 0 ? 1 : 0; k < segments; ++k) {
    *run++ = at;
    positions[at++] = arc_point(g, double(k) / double(segments));
  }
  if (arc.start >= 0) *run = std::uint32_t(arc.end);
}

// Places the points of arc a again, appending its new points to `positions`.
void place_arc_points(const DualComplex& complex, const ArcGeometry& g, std::uint32_t segments,
                      std::size_t a, std::vector<Vec3>& positions, ArcPoints& points) {
  const CircleArc& arc = complex.arcs[a];
  const std::uint32_t first_new = std::uint32_t(positions.size());
  positions.resize(positions.size() + new_point_count(arc, segments));
  write_arc_run(arc, g, segments, first_new, points.place_run(a, run_length(arc, segments)), positions.data());
}

// Which balls' loops pass through each boundary point, as a compressed table. A ball's
// loops are made of its arcs' points (link_ball_loops), so these are the balls of the arcs
// through the point.
void index_boundary_balls(const BallArcs& ball_arcs, const ArcPoints& arc_points, std::size_t points,
                          BoundaryBalls& table) {
  std::vector<std::uint32_t>& offsets = table.offsets;
  offsets.assign(points + 1, 0);
  for (std::size_t k = 0; k < ball_arcs.size(); ++k)
    for (const std::uint32_t* a = ball_arcs.arcs_begin(k); a != ball_arcs.arcs_end(k); ++a)
      for (const std::uint32_t v : arc_points[*a]) ++offsets[v + 1];
  for (std::size_t v = 0; v < points; ++v) offsets[v + 1] += offsets[v];
  table.balls.assign(offsets[points], 0);
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t k = 0; k < ball_arcs.size(); ++k)
    for (const std::uint32_t* a = ball_arcs.arcs_begin(k); a != ball_arcs.arcs_end(k); ++a)
      for (const std::uint32_t v : arc_points[*a]) table.balls[fill[v]++] = ball_arcs.balls[k];
  // Sort each point's balls and drop repeats (a boundary vertex ends two arcs of a ball, and
  // a loop may pass a merged point twice), compacting the table as we go.
  std::uint32_t w = 0;
  for (std::size_t v = 0; v < points; ++v) {
    auto first = table.balls.begin() + offsets[v], last = table.balls.begin() + offsets[v + 1];
    std::sort(first, last);
    last = std::unique(first, last);
    offsets[v] = w;
    for (auto it = first; it != last; ++it) table.balls[w++] = *it;
  }
  offsets[points] = w;
  table.balls.resize(w);
  // Each vertex came in twice a ball (it ends two of the ball's arcs): the array was filled
  // at 1.7 times its size, and those pages stay with it unless it is made anew (46 MB for
  // the loose 1M union, all through the patch stage).
  table.balls.shrink_to_fit();
}

// Extends the table to the new points [first, end) of arc `arc`: they lie on its two balls.
// The points between (patch interiors) lie on no loop.
void extend_boundary_balls(BoundaryBalls& table, std::size_t first, std::size_t end,
                           const CircleArc& arc) {
  while (table.size() < first) table.offsets.push_back(table.offsets.back());
  const std::uint32_t lo = std::min(arc.i, arc.j), hi = std::max(arc.i, arc.j);
  for (std::size_t p = first; p < end; ++p) {
    table.balls.push_back(lo);
    table.balls.push_back(hi);
    table.offsets.push_back(std::uint32_t(table.balls.size()));
  }
}

// Entry k of s.ball_arcs: its loops chained, then its patch tessellated.
void run_patch_job(const Context::Scratch& s, std::uint32_t k, MeshMode mode, double tolerance,
                   std::uint64_t max_points, std::vector<Ball>& neighbours, PatchJob& job) {
  const DualComplex& complex = s.complex;
  job.points.clear();
  job.triangles.clear();
  BallLoops& bl = job.loops;
  bl.ball = s.ball_arcs.balls[k];
  bl.arcs.assign(s.ball_arcs.arcs_begin(k), s.ball_arcs.arcs_end(k));
  job.link_status = link_ball_loops(complex, s.arc_points, bl, job.link);
  if (!job.link_status.ok()) return;
  PatchRequest request;
  request.ball = s.balls[bl.ball];
  request.ball_id = bl.ball;
  request.boundary_balls = &s.boundary_balls;
  neighbours.clear();
  for (const std::uint32_t a : bl.arcs) {
    const CircleArc& arc = complex.arcs[a];
    neighbours.push_back(s.balls[arc.i == bl.ball ? arc.j : arc.i]);
  }
  request.neighbours = &neighbours;
  request.loops = &bl.loops;
  request.pole = choose_pole(s.balls, complex, bl);
  request.mode = mode;
  request.tolerance = tolerance;
  request.max_points = max_points;
  job.status = tessellate_patch(request, s.positions, job.scratch, job.points, job.triangles, job.result);
}

// The arcs to sample finer for a patch that failed: those holding a crossing chord, else
// all of the ball's.
void add_arcs_to_refine(const Context::Scratch& s, const BallLoops& bl, const PatchResult& result,
                        std::vector<std::uint32_t>& refine) {
  const std::size_t before = refine.size();
  for (const auto& chord : result.bad_chords)
    for (const std::uint32_t a : bl.arcs) {
      const ArcPoints::Run pts = s.arc_points[a];
      bool found = false;
      for (std::size_t p = 0; p + 1 < pts.size() && !found; ++p)
        found = (pts[p] == chord.first && pts[p + 1] == chord.second) ||
                (pts[p] == chord.second && pts[p + 1] == chord.first);
      // A full circle closes on itself.
      if (!found && s.complex.arcs[a].start < 0 && pts.size() > 1)
        found = (pts.back() == chord.first && pts.front() == chord.second) ||
                (pts.back() == chord.second && pts.front() == chord.first);
      if (found) refine.push_back(a);
    }
  if (refine.size() == before) refine.insert(refine.end(), bl.arcs.begin(), bl.arcs.end());
}

// A tile's imposed requests (TileRole::imposed) in its own indices, sorted by round and ball.
std::vector<TileRole::Refine> imposed_requests(const DualComplex& complex, const TileRole& tile) {
  const std::vector<std::uint32_t>& ids = *tile.ids;
  auto local = [&](std::uint32_t global) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), global);
    return it != ids.end() && *it == global ? std::uint32_t(it - ids.begin()) : kNone;
  };
  // Every arc's key (as in TileRole::Request, from element 2), for lookup.
  std::vector<std::pair<std::array<std::uint32_t, 6>, std::uint32_t>> keys;
  keys.reserve(complex.arcs.size());
  for (std::uint32_t a = 0; a < complex.arcs.size(); ++a) {
    const CircleArc& arc = complex.arcs[a];
    std::array<std::uint32_t, 6> key{ids[arc.i], ids[arc.j], kNone, kNone, kNone, kNone};
    if (arc.start >= 0) {
      const BoundaryVertex& v = complex.vertices[std::size_t(arc.start)];
      key = {ids[arc.i], ids[arc.j], ids[v.ball[0]], ids[v.ball[1]], ids[v.ball[2]], v.side};
    }
    keys.emplace_back(key, a);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<TileRole::Refine> out;
  for (const TileRole::Request& q : tile.imposed) {
    const std::uint32_t ball = local(q[0]);
    if (ball == kNone) continue;
    const std::array<std::uint32_t, 6> key{q[2], q[3], q[4], q[5], q[6], q[7]};
    const auto it = std::lower_bound(keys.begin(), keys.end(), std::make_pair(key, 0u));
    if (it == keys.end() || it->first != key) continue;
    out.push_back({q[1], ball, it->second});
  }
  std::sort(out.begin(), out.end(), [](const TileRole::Refine& x, const TileRole::Refine& y) {
    return std::tie(x.round, x.ball, x.arc) < std::tie(y.round, y.ball, y.arc);
  });
  return out;
}

}  // namespace

Status mesh_patches(Context::Scratch& s, const BuildOptions& options, double tolerance,
                    Progress& progress, PatchStageStats& stats, TileRole* tile) {
  stats = PatchStageStats{};
  const DualComplex& complex = s.complex;
  const std::size_t arcs = complex.arcs.size();
  // Each arc's geometry is computed again where its points are placed rather than kept: 112
  // bytes an arc were 635 MB of the loose 1M union's peak (5.7M arcs).
  // The boundary vertices' points: the complex's, then the same ones as the first positions.
  const std::vector<Vec3>* vertex_points = &complex.vertex_points;
  auto geometry = [&](std::size_t a) { return arc_geometry(s.balls, *vertex_points, complex.arcs[a]); };
  std::vector<std::uint32_t> segments(arcs);
  parallel_for(progress.hooks(), arcs, 16384, [&](std::size_t begin, std::size_t end) {
    for (std::size_t a = begin; a < end; ++a) segments[a] = arc_segments(geometry(a), options.mode, tolerance);
  });
  const std::uint64_t max_points = options.max_triangles / 2 + 16;
  auto too_many = []() {
    return Status{StatusCode::InvalidArgument,
                  "the tolerance asks for more triangles than max_triangles allows"};
  };

  s.positions.clear();
  s.triangles.clear();
  s.triangle_ball.clear();
  // The arcs' points, placed side by side where placing them one arc after another in order
  // would put them: arc a's new positions from new_first[a], its run of points (with its end
  // vertices) laid out by ArcPoints::lay_out.
  std::uint64_t arc_point_count = 0;
  std::vector<std::uint32_t> run_lengths(arcs), new_first(arcs);
  std::size_t new_total = complex.vertices.size();
  for (std::size_t a = 0; a < arcs; ++a) {
    arc_point_count += segments[a];
    if (arc_point_count > max_points) return too_many();
    run_lengths[a] = run_length(complex.arcs[a], segments[a]);
    new_first[a] = std::uint32_t(new_total);
    new_total += new_point_count(complex.arcs[a], segments[a]);
    if (new_total >= kNewPointBase) return too_many();
  }
  const std::size_t runs = std::size_t(arc_point_count) + arcs;  // with each arc's end
  if (runs > ArcPoints::kMaxEntries) return too_many();
  s.arc_points.lay_out(run_lengths, runs);
  std::vector<std::uint32_t>().swap(run_lengths);
  s.positions.resize(new_total);
  std::copy(complex.vertex_points.begin(), complex.vertex_points.end(), s.positions.begin());
  vertex_points = &s.positions;
  std::vector<Vec3>().swap(s.complex.vertex_points);
  parallel_for(progress.hooks(), arcs, 16384, [&](std::size_t begin, std::size_t end) {
    for (std::size_t a = begin; a < end; ++a)
      write_arc_run(complex.arcs[a], geometry(a), segments[a], new_first[a], s.arc_points.slot(a), s.positions.data());
  });
  std::vector<std::uint32_t>().swap(new_first);
  // From here an arc's segments are read off its run of points (23 MB less for the loose 1M
  // union's 5.7M arcs).
  std::vector<std::uint32_t>().swap(segments);
  auto segments_of = [&](std::size_t a) {
    return std::uint32_t(s.arc_points[a].size()) - (complex.arcs[a].start >= 0 ? 1u : 0u);
  };
  const std::size_t arc_positions = s.positions.size();

  // Balls (entries of s.ball_arcs) still to tessellate; all of them at first.
  group_arcs_by_ball(complex, s.ball_arcs);
  const BallArcs& ball_arcs = s.ball_arcs;
  index_boundary_balls(ball_arcs, s.arc_points, s.positions.size(), s.boundary_balls);
  auto meshed = [&](std::uint32_t ball) {
    return !tile || (*tile->ring)[ball] != tile->edge_ring;
  };
  // A rerun tile's imposed requests, by (round, ball), in this tile's arcs. A request on an
  // arc this tile does not have (between ring 2 and ring 3, cut differently for want of
  // ring 4) cannot reach an owned ball and is dropped.
  std::vector<TileRole::Refine> imposed;
  std::uint32_t last_imposed_round = 0;
  if (tile && tile->impose) imposed = imposed_requests(complex, *tile);
  for (const TileRole::Refine& r : imposed) last_imposed_round = std::max(last_imposed_round, r.round);
  auto is_imposed = [&](std::uint32_t ball) {
    return tile && tile->impose && (*tile->ring)[ball] != 0 && (*tile->ring)[ball] != tile->edge_ring;
  };
  auto imposed_at = [&](std::uint32_t round, std::uint32_t ball) {
    return std::equal_range(imposed.begin(), imposed.end(), TileRole::Refine{round, ball, 0},
                            [](const TileRole::Refine& x, const TileRole::Refine& y) {
                              return std::tie(x.round, x.ball) < std::tie(y.round, y.ball);
                            });
  };
  auto has_imposed = [&](std::uint32_t round, std::uint32_t ball) {
    const auto [lo, hi] = imposed_at(round, ball);
    return lo != hi;
  };
  std::vector<std::uint32_t> pending;
  for (std::uint32_t k = 0; k < ball_arcs.size(); ++k)
    if (meshed(ball_arcs.balls[k])) pending.push_back(k);
  std::vector<std::uint8_t> redo;
  std::vector<std::uint32_t> failed;
  std::vector<std::uint32_t> refine;  // arcs to sample finer after this round
  std::vector<std::uint32_t> components(s.balls.size(), 0);
  std::vector<std::uint32_t> loop_counts(ball_arcs.size(), 0);  // of each entry's patch kept
  // Patches are tessellated a block at a time, concurrently through the context's
  // parallel_for, each into its own job; the jobs are then appended in order, so the output
  // is the same whatever the thread count.
  constexpr std::size_t kBlock = 1024, kGrain = 8;
  // Kept in the context: the next build (or tile) reuses the jobs' buffers.
  std::vector<PatchJob>& jobs = s.patch_jobs;
  if (jobs.size() < std::min(kBlock, pending.size())) jobs.resize(std::min(kBlock, pending.size()));
  std::size_t redone = 0;  // patches tessellated again, over all rounds
  bool resampled = false;
  // Once a sixteenth of the first round's patches is in, the mesh's arrays get room for all
  // of them at the rate so far, with a quarter to spare. Grown by doubling instead, the last
  // copy of the triangles (134 MB for the loose 1M union) came late in the round, where the
  // stage peaks. Room reserved and not used is never touched: it costs address space, not
  // memory. The output is the same either way.
  bool reserved = false;
  auto reserve_at_rate = [&](std::size_t done) {
    reserved = true;
    const double scale = 1.25 * double(pending.size()) / double(done);
    const double triangles = std::min(scale * double(s.triangle_ball.size()), double(options.max_triangles) + 1.0);
    const double points = double(arc_positions) + scale * double(s.positions.size() - arc_positions);
    if (triangles > double(s.triangle_ball.capacity())) {
      s.triangle_ball.reserve(std::size_t(triangles));
      s.triangles.reserve(3 * std::size_t(triangles));
    }
    if (points > double(s.positions.capacity()))
      s.positions.reserve(std::size_t(std::min(points, double(kNewPointBase))));
  };
  for (int round = 0;; ++round) {
    failed.clear();
    refine.clear();
    for (std::size_t first = 0; first < pending.size(); first += kBlock) {
      if (!progress.report("patches", first, pending.size()))
        return {StatusCode::Cancelled, "cancelled"};
      const std::size_t count = std::min(kBlock, pending.size() - first);
      parallel_for(progress.hooks(), count, kGrain, [&](std::size_t begin, std::size_t end) {
        std::vector<Ball> neighbours;
        for (std::size_t x = begin; x < end; ++x)
          run_patch_job(s, pending[first + x], options.mode, tolerance, max_points, neighbours, jobs[x]);
      });
      for (std::size_t x = 0; x < count; ++x) {
        if (!progress.report("patches", first + x, pending.size()))
          return {StatusCode::Cancelled, "cancelled"};
        const std::uint32_t k = pending[first + x];
        PatchJob& job = jobs[x];
        if (!job.link_status.ok()) return job.link_status;
        const BallLoops& bl = job.loops;
        if (is_imposed(bl.ball)) {
          // Its owner's requests, not its own; without any, its triangles if it has them.
          const auto [lo, hi] = imposed_at(std::uint32_t(round), bl.ball);
          if (lo != hi) {
            failed.push_back(k);
            for (auto r = lo; r != hi; ++r) {
              refine.push_back(r->arc);
              tile->refines.push_back(*r);
            }
            continue;
          }
          if (!job.status.ok() || job.result.needs_finer_arcs) continue;
        }
        if (!job.status.ok()) {
          job.status.message += " (ball " + std::to_string(bl.ball) + ")";
          return job.status;
        }
        if (job.result.needs_finer_arcs) {
          failed.push_back(k);
          const std::size_t before = refine.size();
          add_arcs_to_refine(s, bl, job.result, refine);
          if (tile)
            for (std::size_t x = before; x < refine.size(); ++x)
              tile->refines.push_back({std::uint32_t(round), bl.ball, refine[x]});
          continue;
        }
        if (s.positions.size() + job.points.size() >= kNewPointBase) return too_many();
        const std::uint32_t base = std::uint32_t(s.positions.size());
        s.positions.insert(s.positions.end(), job.points.begin(), job.points.end());
        for (const std::uint32_t v : job.triangles)
          s.triangles.push_back(v >= kNewPointBase ? base + (v - kNewPointBase) : v);
        s.triangle_ball.resize(s.triangles.size() / 3, bl.ball);
        components[bl.ball] = job.result.components;
        loop_counts[k] = std::uint32_t(bl.loops.size());
        if (s.triangles.size() / 3 > options.max_triangles) return too_many();
      }
      if (round == 0 && !reserved && 16 * (first + count) >= pending.size()) reserve_at_rate(first + count);
    }
    if (failed.empty() && (imposed.empty() || std::uint32_t(round) >= last_imposed_round)) break;
    if (failed.empty()) {
      // Nothing failed here, but a halo ball's owner saw a request in a later round.
      pending.clear();
      for (std::uint32_t k = 0; k < ball_arcs.size(); ++k)
        if (has_imposed(std::uint32_t(round + 1), ball_arcs.balls[k]) && meshed(ball_arcs.balls[k])) pending.push_back(k);
      continue;
    }
    if (round == kMaxResampling)
      return {StatusCode::Internal, "the arcs of ball " + std::to_string(ball_arcs.balls[failed[0]]) +
                                        " still cross after resampling"};
    for (const std::uint32_t k : failed) stats.resampled_balls += !tile || (*tile->ring)[ball_arcs.balls[k]] == 0;
    resampled = true;

    // Sample the offending arcs finer. The balls on both sides of those arcs must be
    // tessellated again: drop their triangles and queue them.
    redo.assign(s.balls.size(), 0);
    std::sort(refine.begin(), refine.end());
    refine.erase(std::unique(refine.begin(), refine.end()), refine.end());
    for (const std::uint32_t a : refine) {
      if (segments_of(a) >= kMaxArcSegments)
        return {StatusCode::Internal, "arcs of balls " + std::to_string(complex.arcs[a].i) + " and " +
                                          std::to_string(complex.arcs[a].j) +
                                          " still cross another arc at the finest sampling"};
      const std::uint32_t finer = std::max<std::uint32_t>(2, 2 * segments_of(a));
      arc_point_count += finer;
      if (arc_point_count > max_points) return too_many();
      if (!s.arc_points.has_room(run_length(complex.arcs[a], finer))) return too_many();
      const std::size_t before = s.positions.size();
      place_arc_points(complex, geometry(a), finer, a, s.positions, s.arc_points);
      // The new points lie on the loops of the arc's two balls only.
      extend_boundary_balls(s.boundary_balls, before, s.positions.size(), complex.arcs[a]);
      redo[complex.arcs[a].i] = redo[complex.arcs[a].j] = 1;
    }
    for (const std::uint32_t k : failed) redo[ball_arcs.balls[k]] = 1;
    std::size_t w = 0;
    for (std::size_t t = 0; t < s.triangle_ball.size(); ++t) {
      if (redo[s.triangle_ball[t]]) continue;
      for (int c = 0; c < 3; ++c) s.triangles[3 * w + c] = s.triangles[3 * t + c];
      s.triangle_ball[w++] = s.triangle_ball[t];
    }
    s.triangles.resize(3 * w);
    s.triangle_ball.resize(w);
    pending.clear();
    for (std::uint32_t k = 0; k < ball_arcs.size(); ++k) {
      const std::uint32_t b = ball_arcs.balls[k];
      if ((redo[b] || has_imposed(std::uint32_t(round + 1), b)) && meshed(b)) pending.push_back(k);
    }
    redone += pending.size();
    if (redone > kResamplingBudget * ball_arcs.size() + kResamplingSlack)
      return {StatusCode::Internal, "the arcs of ball " + std::to_string(ball_arcs.balls[failed[0]]) +
                                        " still cross after resampling (its budget of " +
                                        std::to_string(kResamplingBudget * ball_arcs.size() + kResamplingSlack) +
                                        " patches redone is spent)"};
  }
  for (std::size_t k = 0; k < ball_arcs.size(); ++k) {
    const std::uint32_t b = ball_arcs.balls[k];
    if (tile && (*tile->ring)[b] != 0) continue;  // a tile counts its owned balls
    stats.patches += components[b];
    stats.loops += loop_counts[k];
    if (components[b] > 0) ++stats.exposed_balls;
  }
  // What only the patches read goes before the grouping below, which would otherwise peak
  // on top of it (the loose 1M union's stage peaked there): every build makes them afresh.
  s.ball_arcs = BallArcs{};
  s.boundary_balls = BoundaryBalls{};
  // Grouped whenever a patch was redone (a tile's halo ball too), so that the clean-up meets
  // a tile's triangles in the untiled build's order.
  if (resampled) group_triangles_by_ball(s.triangles, s.triangle_ball);
  return Status::success();
}

}  // namespace ballmesh::detail
