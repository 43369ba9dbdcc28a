// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/adaptive_sampling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <ballmesh/surface.h>

#include "detail/parallel.h"
#include "polar/delaunay_poles.h"
#include "surface_balls/ball_bridges.h"
#include "surface_balls/point_grid.h"
#include "surface_balls/touching_balls.h"

namespace ballmesh::importers::surface {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A sample asked for, and how much it is wanted: larger first.
struct Request {
  double priority;
  std::array<double, 3> point;
  std::uint32_t triangle;
  std::uint64_t order;  // ties: the order the requests were made in
};

using Owners = std::vector<std::vector<std::uint32_t>>;

// How far a ball may reach out of the surface: half of what the measured distance may reach.
double allowed_reach(const Target& target) { return 0.5 * (target.tolerance - target.measure_tolerance); }

// The polar balls of `samples`, and per sample the local feature size its poles estimate
// (its distance to the nearer finite pole; infinity without one).
// `owner`: per ball, the samples whose inner pole it is, lowest first (a Voronoi vertex is the
// pole of up to four samples).
Status polar_round(const SamplingInput& input, const polar::Samples& samples, Balls& balls, PolarBallReport& report,
                   std::vector<double>& lfs, Owners& owner) {
  report = {};
  report.inside = input.test;
  report.samples = samples.size();
  polar::DelaunayPoles poles;
  if (samples.size() < 4 || !polar::compute_poles(samples.points, poles))
    return {StatusCode::DegenerateInput, "the samples span no volume (" + std::to_string(samples.size()) +
                                             " distinct points, all on one plane or fewer than 4)"};
  const std::vector<bool> inner = polar::inner_pole_cells(input.test, samples, poles, input.side, report);
  report.diagonal = polar::bounding_diagonal(samples.points);
  std::vector<std::uint32_t> cell_of_ball;
  polar::collect_balls(poles, inner, input.min_radius, balls, report, &cell_of_ball);
  std::vector<std::int64_t> ball_of_cell(poles.cells.size(), -1);
  for (std::size_t b = 0; b < cell_of_ball.size(); ++b) ball_of_cell[cell_of_ball[b]] = std::int64_t(b);
  owner.assign(cell_of_ball.size(), {});
  for (std::size_t s = 0; s < samples.size(); ++s)
    for (const std::int32_t p : {poles.samples[s].plus, poles.samples[s].minus})
      if (p >= 0 && inner[std::size_t(p)] && ball_of_cell[std::size_t(p)] >= 0) {
        std::vector<std::uint32_t>& o = owner[std::size_t(ball_of_cell[std::size_t(p)])];
        if (o.empty() || o.back() != s) o.push_back(std::uint32_t(s));
      }
  if (balls.xyzr.empty())
    return {StatusCode::DegenerateInput,
            "no inner polar ball was found" + std::string(report.dropped_small ? " above the minimum radius" : "")};
  lfs.assign(samples.size(), std::numeric_limits<double>::infinity());
  for (std::size_t s = 0; s < samples.size(); ++s)
    for (const std::int32_t p : {poles.samples[s].plus, poles.samples[s].minus}) {
      if (p < 0) continue;
      const auto& c = poles.cells[std::size_t(p)].center;
      lfs[s] = std::min(lfs[s], std::sqrt(distance2(c.data(), &samples.points[3 * s])));
    }
  return Status::success();
}

// Where the surface has a sharp convex edge, a polar ball through samples on both faces
// crosses them steeply and reaches out of the solid by about the sample spacing. Such a ball
// (reaching out by more than half the allowed distance) is shrunk towards a sample whose pole
// it is, by the largest factor found (bisection, 16 steps) that brings its reach within that
// half: the shrunk ball lies inside the old one, still passes through the sample and still
// holds no sample (it misses the sample by a thousandth of its radius), and the union never
// lies farther outside the surface than the half (a ball centred inside at distance d from
// the surface reaches out by r - d at most). A ball that is the pole of several samples is
// shrunk towards each of them in turn (the copies after the first go at the end): shrunk
// towards one only, it leaves the others, and near a corner nothing else may reach them.
// Only with the mesh inside test, which puts every centre inside. Returns how many balls
// were shrunk.
std::size_t clip_to_surface(const ContextHooks& hooks, const SamplingInput& input, const Target& target,
                            const polar::Samples& samples, Owners& owner, Balls& balls) {
  if (input.test != InsideTest::Mesh || !target.closest) return 0;
  const double reach = allowed_reach(target);
  std::vector<double> centres;
  centres.reserve(3 * balls.size());
  for (std::size_t b = 0; b < balls.size(); ++b) centres.insert(centres.end(), &balls.xyzr[4 * b], &balls.xyzr[4 * b] + 3);
  const std::vector<Closest> closest = target.closest->query(hooks, centres);
  struct Shrink {
    std::uint32_t ball, sample;
  };
  std::vector<Shrink> jobs;
  std::size_t too_far = 0;
  for (std::size_t b = 0; b < balls.size(); ++b)
    if (!owner[b].empty() && balls.xyzr[4 * b + 3] > closest[b].distance + reach) {
      ++too_far;
      for (const std::uint32_t s : owner[b]) jobs.push_back({std::uint32_t(b), s});
    }
  std::vector<double> shrunk(4 * jobs.size());
  detail::parallel_for(hooks, jobs.size(), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const double* ball = &balls.xyzr[4 * std::size_t(jobs[k].ball)];
      const double* s = &samples.points[3 * std::size_t(jobs[k].sample)];
      double lo = 0, hi = 1;
      std::vector<double> c(3);
      for (int step = 0; step < 16; ++step) {
        const double t = (lo + hi) / 2;
        for (int a = 0; a < 3; ++a) c[std::size_t(a)] = s[a] + t * (ball[a] - s[a]);
        const double d = target.closest->query(ContextHooks{}, c)[0].distance;
        (t * ball[3] - d <= reach ? lo : hi) = t;
      }
      for (int a = 0; a < 3; ++a) shrunk[4 * k + std::size_t(a)] = s[a] + lo * (ball[a] - s[a]);
      // A little smaller, so that the balls shrunk towards one sample do not all pass through
      // it: three spheres through one point would be a degenerate union.
      shrunk[4 * k + 3] = lo * ball[3] * (1 - 1e-3);
    }
  });
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const bool first = k == 0 || jobs[k - 1].ball != jobs[k].ball;
    if (first) {
      std::copy(&shrunk[4 * k], &shrunk[4 * k] + 4, &balls.xyzr[4 * std::size_t(jobs[k].ball)]);
      owner[jobs[k].ball] = {jobs[k].sample};
    } else {
      balls.xyzr.insert(balls.xyzr.end(), &shrunk[4 * k], &shrunk[4 * k] + 4);
      owner.push_back({jobs[k].sample});
    }
  }
  return too_far;
}

// A ball that reaches out of a larger one by at most `slack` (|c_i - c_j| + r_j - r_i <=
// slack) adds at most a sliver that thin to the union, and polar balls tangent to the two
// faces of a flat-sided solid come in crowds of nearly equal ones whose slivers defeat the
// mesher. Such balls are left out (the union shrinks by at most `slack`, and is measured
// after). The larger ball is kept; among equals the lower index. Returns how many went.
std::size_t prune_near_duplicates(Balls& balls, Owners& owner, double slack, double cell) {
  const std::size_t n = balls.size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t b = 0; b < n; ++b) order[b] = std::uint32_t(b);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return balls.xyzr[4 * std::size_t(a) + 3] > balls.xyzr[4 * std::size_t(b) + 3];
  });
  const BallGrid grid(balls.xyzr, cell);
  std::vector<bool> kept(n, false);
  std::size_t dropped = 0;
  for (const std::uint32_t j : order) {
    const double* bj = &balls.xyzr[4 * std::size_t(j)];
    bool covered = false;
    grid.around(bj, [&](std::uint32_t i) {
      if (covered || !kept[i]) return;
      const double* bi = &balls.xyzr[4 * std::size_t(i)];
      covered = std::sqrt(distance2(bi, bj)) + bj[3] - bi[3] <= slack;
    });
    kept[j] = !covered;
    dropped += covered;
  }
  if (!dropped) return 0;
  Balls out;
  Owners out_owner;
  for (std::size_t b = 0; b < n; ++b)
    if (kept[b]) {
      out.xyzr.insert(out.xyzr.end(), &balls.xyzr[4 * b], &balls.xyzr[4 * b] + 4);
      out_owner.push_back(std::move(owner[b]));
    }
  balls = std::move(out);
  owner = std::move(out_owner);
  return dropped;
}

// Leaves out the small stray pieces of the union (ball_bridges.h) when it has more pieces than
// the surface has components: pieces within twice the bound's size that come within the bound
// of another piece. The round's measurement then checks that the surface stays within the bound.
std::size_t leave_out_stray_pieces(const Target& target, Balls& balls, Owners& owner) {
  const double want = target.tolerance - target.measure_tolerance;
  const std::vector<bool> stray = stray_pieces(balls.xyzr, target.topology.components, 2 * target.tolerance, want);
  const std::size_t dropped = std::size_t(std::count(stray.begin(), stray.end(), true));
  if (dropped == 0) return 0;
  Balls kept;
  Owners kept_owner;
  for (std::size_t b = 0; b < balls.size(); ++b)
    if (!stray[b]) {
      kept.xyzr.insert(kept.xyzr.end(), &balls.xyzr[4 * b], &balls.xyzr[4 * b] + 4);
      kept_owner.push_back(std::move(owner[b]));
    }
  balls = std::move(kept);
  owner = std::move(kept_owner);
  return dropped;
}

// Appends the balls touching the surface (TouchingBalls::near, kept from round to round) to
// this round's `balls`, each joined to the nearest of them when it overlaps none
// (TouchingBalls::join): the polar balls change from round to round, and so do the joins.
// Returns how many balls it added.
std::size_t join_touching(const TouchingBalls& toucher, const std::vector<double>& touching, Balls& balls) {
  const std::size_t n = balls.size();
  for (std::size_t t = 0; t < touching.size(); t += 4) {
    const std::array<double, 4> ball{touching[t], touching[t + 1], touching[t + 2], touching[t + 3]};
    std::size_t nearest = n;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b) {
      const double g = std::sqrt(distance2(&balls.xyzr[4 * b], ball.data())) - balls.xyzr[4 * b + 3] - ball[3];
      if (g < gap) gap = g, nearest = b;
    }
    if (nearest < n && gap >= 0) {
      const std::array<double, 4> to{balls.xyzr[4 * nearest], balls.xyzr[4 * nearest + 1], balls.xyzr[4 * nearest + 2],
                                     balls.xyzr[4 * nearest + 3]};
      toucher.join(ball, to.data(), balls.xyzr);  // when it cannot, the stray rule decides
    }
    balls.xyzr.insert(balls.xyzr.end(), ball.begin(), ball.end());
  }
  return balls.size() - n;
}

// A ball over each void of the union the surface does not have (Defect::fill_radius at the
// centre of its box), when it reaches out of the surface by at most what clip_to_surface
// allows: holding every vertex of the void's shell, it holds the void (a ball is convex), and
// it meets the balls around the void, so it neither splits the void nor floats in it. Such
// voids are pockets between polar balls, or voids too small for the mesh (build_mesh filled
// them) where several polar balls nearly pass through one sample; more samples seldom close
// either. Appends the balls to `filling`; returns how many.
std::size_t fill_voids(const Target& target, const polar::MeshSide& side, const UnionMeasure& m,
                       std::vector<double>& filling) {
  const double reach = allowed_reach(target);
  std::size_t filled = 0;
  for (const Defect& d : m.defects) {
    if (!d.extra_void) continue;
    const std::vector<double> c = {(d.lo[0] + d.hi[0]) / 2, (d.lo[1] + d.hi[1]) / 2, (d.lo[2] + d.hi[2]) / 2};
    const double r = d.fill_radius, dc = target.closest->query(ContextHooks{}, c)[0].distance;
    // How far the ball reaches out of the surface, at most.
    if ((side.inside({c[0], c[1], c[2]}) ? r - dc : r + dc) > reach) continue;
    filling.insert(filling.end(), {c[0], c[1], c[2], r});
    ++filled;
  }
  return filled;
}

// Grows the check points to `count` (a new draw: the old ones are replaced).
Status redraw_check_points(const Mesh& mesh, std::uint32_t count, std::uint64_t seed, std::size_t vertices_at_most,
                           Target& target) {
  SurfaceSamples drawn;
  if (Status st = sample_surface(mesh, count, seed, drawn); !st.ok()) return st;
  target.check = std::move(drawn.positions);
  target.check_triangle = std::move(drawn.triangle);
  add_vertex_check_points(target, vertices_at_most);
  return Status::success();
}

}  // namespace

Status sample_adaptively(Context& context, const SamplingInput& input, polar::Samples samples, Target& target,
                         const SurfaceBallOptions& options, SamplingResult& out) {
  out = {};
  const double tol = target.tolerance;
  const double want = tol - target.measure_tolerance;  // what the measured distance must stay within
  double epsilon = options.epsilon;
  double spacing_floor = tol / 4;  // no two samples added closer than this
  int stalls = 0;
  std::uint32_t check_count = std::uint32_t(target.check.size() / 3);
  constexpr int kMaxRounds = 40;
  const ContextHooks& hooks = context.hooks();
  // Balls touching the surface where no polar ball reaches (TouchingBalls::near), and the
  // surface points they were made for; balls over voids the surface does not have
  // (fill_voids). Both are kept from round to round.
  std::vector<double> touching, touched, filling;
  std::optional<TouchingBalls> toucher;
  if (input.test == InsideTest::Mesh && input.side && target.closest && target.mesh)
    toucher.emplace(*target.mesh, *target.closest, *input.side, target.diagonal);
  for (int round = 0;; ++round) {
    if (hooks.progress && !hooks.progress(hooks.progress_user, "surface sampling", double(round) / kMaxRounds))
      return {StatusCode::Cancelled, "cancelled"};
    const auto t0 = Clock::now();
    std::vector<double> lfs;
    Owners owner;
    if (Status st = polar_round(input, samples, out.balls, out.polar, lfs, owner); !st.ok()) return st;
    const std::size_t pruned = input.adaptive ? prune_near_duplicates(out.balls, owner, target.measure_tolerance / 4,
                                                                      target.diagonal / 64) : 0;
    const std::size_t clipped = input.adaptive ? clip_to_surface(hooks, input, target, samples, owner, out.balls) : 0;
    // Stray pieces of the polar balls go before the balls touching the surface join the rest
    // (a stray ball must not be what one joins to), and after, for those that could not join.
    const bool strays = input.adaptive && target.has_topology;
    std::size_t stray = strays ? leave_out_stray_pieces(target, out.balls, owner) : 0;
    const std::size_t touching_balls = toucher ? join_touching(*toucher, touching, out.balls) : 0;
    out.balls.xyzr.insert(out.balls.xyzr.end(), filling.begin(), filling.end());
    owner.resize(out.balls.size());
    if (strays && touching_balls) stray += leave_out_stray_pieces(target, out.balls, owner);
    out.seconds_sampling += since(t0);
    const auto t1 = Clock::now();
    if (Status st = measure_union(context, target, out.balls, out.measure); !st.ok())
      return {st.code, "the union of " + std::to_string(out.balls.size()) + " polar balls (" +
                           std::to_string(samples.size()) + " samples): " + st.message};
    const UnionMeasure& m = out.measure;
    out.left_out = m.left_out.size();
    SurfaceBallRound record;
    record.samples = samples.size();
    record.balls = out.balls.size();
    record.topology = m.topology;
    record.distance = m.distance();
    record.clipped = clipped;
    record.pruned = pruned;
    record.stray = stray;
    record.touching = touching_balls;
    record.void_fills = filling.size() / 4;
    out.clipped = clipped;
    out.pruned = pruned;
    out.stray = stray;
    out.converged = m.within && (m.topology_matches || !target.has_topology);
    if (out.converged || !input.adaptive || samples.size() >= options.max_samples || round + 1 >= kMaxRounds || !input.mesh) {
      record.seconds = since(t0);
      out.seconds_measure += since(t1);
      out.rounds.push_back(record);
      break;
    }

    const std::size_t filled = toucher ? fill_voids(target, *input.side, m, filling) : 0;

    // What to add. The samples' grid answers "how far is the nearest sample".
    const std::size_t n = samples.size();
    const double cell = std::max(target.diagonal / std::sqrt(double(n)), 1e-9 * target.diagonal);
    const PointGrid sample_grid(samples.points, cell);
    std::vector<Request> requests;
    std::uint64_t order = 0;
    const std::size_t nc = target.check.size() / 3;
    auto check_point = [&](std::size_t i) { return std::array<double, 3>{target.check[3 * i], target.check[3 * i + 1], target.check[3 * i + 2]}; };
    for (std::size_t i = 0; i < nc; ++i)
      if (m.check_distance[i] > want) requests.push_back({m.check_distance[i], check_point(i), target.check_triangle[i], order++});
    for (std::size_t v = 0; v < m.vertex_closest.size(); ++v)
      if (m.vertex_closest[v].distance > want)
        requests.push_back({m.vertex_closest[v].distance, m.vertex_closest[v].point, m.vertex_closest[v].triangle, order++});
    if (target.has_topology && !m.topology_matches) {
      // The sampling condition, and more samples near each defect. Priorities stay
      // below every distance request's (those exceed `want` > 0).
      std::vector<double> spacing(n);
      for (std::size_t s = 0; s < n; ++s) spacing[s] = std::sqrt(sample_grid.nearest(&samples.points[3 * s], std::int64_t(s)).second);
      for (std::size_t i = 0; i < nc; ++i) {
        const auto [s, d2] = sample_grid.nearest(&target.check[3 * i]);
        const double h = std::sqrt(d2);
        const double f = lfs[std::size_t(s)];
        bool near_defect = false, near_local = false;
        for (const Defect& d : m.defects) {
          const double margin = std::max(tol, 0.25 * std::sqrt(distance2(d.lo.data(), d.hi.data())));
          bool inside = true;
          for (int a = 0; a < 3; ++a)
            inside = inside && target.check[3 * i + std::size_t(a)] >= d.lo[std::size_t(a)] - margin &&
                     target.check[3 * i + std::size_t(a)] <= d.hi[std::size_t(a)] + margin;
          near_defect = near_defect || inside;
          near_local = near_local || (inside && d.local);
        }
        // Around a defect found in a box of its own, down to the spacing floor (which halves
        // when rounds stall); around a whole shell, twice the density.
        if (near_defect && h > (near_local ? spacing_floor : 0.5 * spacing[std::size_t(s)]))
          requests.push_back({-1.0 / (1 + h), check_point(i), target.check_triangle[i], order++});
        else if (h > epsilon * f) requests.push_back({-2.0 / (1 + h / f), check_point(i), target.check_triangle[i], order++});
      }
      // The check points in a defect's box soon are samples themselves; the surface points
      // nearest the union's vertices there go on where they run out.
      for (const Defect& d : m.defects) {
        if (!d.local || !target.closest) continue;
        for (const Closest& c : target.closest->query(hooks, d.vertices)) {
          const double h = std::sqrt(sample_grid.nearest(c.point.data()).second);
          if (h > spacing_floor) requests.push_back({-1.0 / (1 + h), c.point, c.triangle, order++});
        }
      }
    }
    std::stable_sort(requests.begin(), requests.end(), [](const Request& a, const Request& b) {
      return a.priority > b.priority || (a.priority == b.priority && a.order < b.order);
    });

    // Accepted: none closer than the floor to a sample or to another accepted one.
    const std::size_t cap = std::min<std::size_t>(std::max<std::size_t>(n, 1000), options.max_samples - n);
    const CellKeys keys({0, 0, 0}, spacing_floor);
    std::map<std::uint64_t, std::vector<std::array<double, 3>>> accepted;
    const double floor2 = spacing_floor * spacing_floor;
    std::size_t added = 0, touched_now = 0;
    // A surface point too far from the union that is a sample already (or nearly) is a sample
    // whose poles both lie outside, as near a sharp tip or edge, or at a part thinner than the
    // spacing: a ball touching the surface there goes in (TouchingBalls), and samples around
    // it, on its triangle towards each corner, four floors away, change its Voronoi cell (the
    // floor halves when rounds stall, so they close in).
    constexpr double kRing = -3;  // below every other priority
    for (std::size_t q = 0; q < requests.size(); ++q) {
      if (added >= cap) break;
      const Request r = requests[q];
      if (sample_grid.nearest(r.point.data()).second < floor2) {
        // A ball inside that comes within half the bound of it, once per point (within the
        // floor), joined to the union each round.
        if (r.priority > 0 && toucher) {
          bool near = false;
          for (std::size_t k = 0; k < touched.size() && !near; k += 3) near = distance2(&touched[k], r.point.data()) < floor2;
          std::array<double, 4> ball;
          if (!near && toucher->near(r.point, r.triangle, want / 2, ball)) {
            touching.insert(touching.end(), ball.begin(), ball.end());
            touched.insert(touched.end(), r.point.begin(), r.point.end());
            ++touched_now;
          }
        }
        if (r.priority > 0) {
          const std::uint32_t* corner = &input.mesh->triangles[3 * std::size_t(r.triangle)];
          for (int k = 0; k < 3; ++k) {
            const double* v = &input.mesh->positions[3 * std::size_t(corner[k])];
            const double d = std::sqrt(distance2(v, r.point.data()));
            if (!(d > 0)) continue;
            const double t = std::min(1.0, 4 * spacing_floor / d);
            requests.push_back({kRing, {r.point[0] + t * (v[0] - r.point[0]), r.point[1] + t * (v[1] - r.point[1]),
                                        r.point[2] + t * (v[2] - r.point[2])}, r.triangle, order++});
          }
        }
        continue;
      }
      const std::int64_t cx = keys.coord(r.point[0], 0), cy = keys.coord(r.point[1], 1), cz = keys.coord(r.point[2], 2);
      bool close = false;
      for (std::int64_t x = cx - 1; x <= cx + 1 && !close; ++x)
        for (std::int64_t y = cy - 1; y <= cy + 1 && !close; ++y)
          for (std::int64_t z = cz - 1; z <= cz + 1 && !close; ++z) {
            const auto it = accepted.find(CellKeys::key(x, y, z));
            if (it == accepted.end()) continue;
            for (const auto& q : it->second) close = close || distance2(q.data(), r.point.data()) < floor2;
          }
      if (close) continue;
      accepted[CellKeys::key(cx, cy, cz)].push_back(r.point);
      samples.points.insert(samples.points.end(), r.point.begin(), r.point.end());
      if (!samples.normals.empty()) {
        const auto normal = polar::face_normal(input.mesh->positions, &input.mesh->triangles[3 * std::size_t(r.triangle)]);
        samples.normals.insert(samples.normals.end(), normal.begin(), normal.end());
      }
      ++added;
    }
    record.added = added;
    if (added + touched_now + filled == 0) {
      // Nothing left to add at this resolution: look finer.
      ++stalls;
      epsilon /= 2;
      spacing_floor /= 2;
      if (stalls >= 2 && check_count < 8 * options.check_points) {
        check_count *= 2;
        if (Status st = redraw_check_points(*input.mesh, check_count, options.polar.seed + 7919 * std::uint64_t(stalls),
                                                10 * std::size_t(options.check_points), target);
            !st.ok())
          return st;
      }
    } else {
      stalls = 0;
    }
    polar::remove_duplicates(samples);
    record.seconds = since(t0);
    out.seconds_measure += since(t1);
    out.rounds.push_back(record);
    if (stalls > 8) break;
  }
  out.samples = std::move(samples);
  return Status::success();
}

}  // namespace ballmesh::importers::surface
