// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/ball_cover.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>

#include "detail/parallel.h"
#include "surface_balls/ball_bridges.h"
#include "surface_balls/point_grid.h"

namespace ballmesh::importers::surface {
namespace {

// The greedy cover: the ball covering the most points not yet covered first (then the
// larger, then the lower index); gains are recounted lazily, which gives the same choice as
// recounting all of them every time.
struct Greedy {
  const std::vector<double>& xyzr;
  const std::vector<double>& points;
  const PointGrid& grid;
  double scale, slack;

  double reach(std::size_t b) const { return scale * xyzr[4 * b + 3] + slack; }

  std::vector<std::uint32_t> run(const ContextHooks& hooks, std::size_t& uncovered) const {
    const std::size_t nb = xyzr.size() / 4, np = points.size() / 3;
    std::vector<std::uint32_t> gain(nb, 0);
    detail::parallel_for(hooks, nb, 64, [&](std::size_t begin, std::size_t end) {
      for (std::size_t b = begin; b < end; ++b) {
        std::uint32_t g = 0;
        grid.within(&xyzr[4 * b], reach(b), [&](std::uint32_t) { ++g; });
        gain[b] = g;
      }
    });
    using Entry = std::tuple<std::uint32_t, double, std::int64_t>;  // gain, radius, -index
    std::priority_queue<Entry> heap;
    for (std::size_t b = 0; b < nb; ++b)
      if (gain[b] > 0) heap.emplace(gain[b], xyzr[4 * b + 3], -std::int64_t(b));
    std::vector<bool> covered(np, false);
    std::vector<std::uint32_t> chosen;
    while (!heap.empty()) {
      const auto [old_gain, radius, neg] = heap.top();
      heap.pop();
      const std::size_t b = std::size_t(-neg);
      std::uint32_t g = 0;
      grid.within(&xyzr[4 * b], reach(b), [&](std::uint32_t i) { g += !covered[i]; });
      if (g == 0) continue;
      if (!heap.empty() && Entry(g, radius, neg) < heap.top()) {
        heap.emplace(g, radius, neg);
        continue;
      }
      chosen.push_back(std::uint32_t(b));
      grid.within(&xyzr[4 * b], reach(b), [&](std::uint32_t i) { covered[i] = true; });
    }
    uncovered = std::size_t(std::count(covered.begin(), covered.end(), false));
    return chosen;
  }
};

Balls balls_of(const Balls& all, const std::vector<std::uint32_t>& chosen) {
  Balls out;
  for (const std::uint32_t b : chosen) out.xyzr.insert(out.xyzr.end(), &all.xyzr[4 * std::size_t(b)], &all.xyzr[4 * std::size_t(b)] + 4);
  return out;
}

// Largest first; the lower index first among equals.
std::vector<std::uint32_t> largest_first(const Balls& all, std::vector<std::uint32_t> chosen) {
  std::stable_sort(chosen.begin(), chosen.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double ra = all.xyzr[4 * std::size_t(a) + 3], rb = all.xyzr[4 * std::size_t(b) + 3];
    return ra > rb || (ra == rb && a < b);
  });
  return chosen;
}

// `chosen` and `selected` made to hold exactly the balls of `current` (a subset of `all`).
void rebuild_selection(const Balls& all, const Balls& current, std::vector<std::uint32_t>& chosen, std::vector<bool>& selected) {
  std::vector<std::uint32_t> kept;
  std::size_t k = 0;
  for (const std::uint32_t b : largest_first(all, chosen)) {
    if (k < current.size() && std::equal(&all.xyzr[4 * std::size_t(b)], &all.xyzr[4 * std::size_t(b)] + 4, &current.xyzr[4 * k])) {
      kept.push_back(b);
      ++k;
    } else {
      selected[b] = true;  // left out for good: never added back
    }
  }
  chosen = std::move(kept);
}

}  // namespace

Status cover_with_fewer_balls(Context& context, const Target& target, const Balls& all, const CoverRequest& request,
                              CoverResult& result) {
  result = {};
  const std::size_t nb = all.size();
  const double want = target.tolerance - target.measure_tolerance;
  std::vector<double> reaches(nb);
  for (std::size_t b = 0; b < nb; ++b) reaches[b] = request.scale * all.xyzr[4 * b + 3] + want;
  std::vector<double> sorted = reaches;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(nb / 2), sorted.end());
  const double cell = std::max(sorted[nb / 2], target.diagonal / 256);
  // The cover is solved on at most 2000 of the check points (every k-th): the bisection of
  // max_balls runs it a dozen times, and the measurement after it uses them all.
  const std::size_t nc = target.check.size() / 3, stride = (nc + 1999) / 2000;
  std::vector<double> cover_points;
  for (std::size_t i = 0; i < nc; i += stride) cover_points.insert(cover_points.end(), &target.check[3 * i], &target.check[3 * i] + 3);
  const PointGrid grid(cover_points, cell);

  // Few balls chosen from many fall into pieces where the many hold together (a leg, a
  // handle, a thin wall): bridges of the whole set's balls join them (ball_bridges.h).
  const OverlapGraph graph(all.xyzr);

  // Greedy covers by slack, kept: the budgets tried below share them.
  struct GreedyRun {
    std::vector<std::uint32_t> chosen;
    std::size_t uncovered = 0;
  };
  std::map<double, GreedyRun> runs;
  auto cover_at = [&](double slack) -> const GreedyRun& {
    if (const auto it = runs.find(slack); it != runs.end()) return it->second;
    GreedyRun run;
    run.chosen = Greedy{all.xyzr, cover_points, grid, request.scale, slack}.run(context.hooks(), run.uncovered);
    return runs.emplace(slack, std::move(run)).first->second;
  };
  const BallGrid ball_grid(all.xyzr, cell);

  // Balls to spare (max_balls not reached and the bound not met, as when the topology left
  // room for few cover balls): the union grows where it is, by the neighbour (in the overlap
  // graph) holding the most check points left farther than the bound from it, until max_balls
  // (lazy greedy, as the cover). Kept when the topology still holds.
  auto grow_into_spare_balls = [&](std::vector<std::uint32_t>& chosen, std::vector<bool>& selected, CoverResult& out) -> Status {
    std::vector<bool> covered(cover_points.size() / 3, false), in(nb, false);
    auto reach = [&](std::uint32_t b) { return all.xyzr[4 * std::size_t(b) + 3] + want; };
    for (const std::uint32_t b : chosen) {
      in[b] = true;
      grid.within(&all.xyzr[4 * std::size_t(b)], reach(b), [&](std::uint32_t i) { covered[i] = true; });
    }
    auto gain_of = [&](std::uint32_t c) {
      std::uint32_t g = 0;
      grid.within(&all.xyzr[4 * std::size_t(c)], reach(c), [&](std::uint32_t i) { g += !covered[i]; });
      return g;
    };
    using Entry = std::tuple<std::uint32_t, double, std::int64_t>;  // gain, radius, -index
    std::priority_queue<Entry> heap;
    std::vector<bool> queued(nb, false);
    auto enqueue_neighbours = [&](std::uint32_t b) {
      for (std::uint32_t e = graph.offsets[b]; e < graph.offsets[b + 1]; ++e) {
        const std::uint32_t c = graph.neighbours[e];
        if (selected[c] || in[c] || queued[c]) continue;
        queued[c] = true;
        if (const std::uint32_t g = gain_of(c); g > 0) heap.emplace(g, all.xyzr[4 * std::size_t(c) + 3], -std::int64_t(c));
      }
    };
    std::vector<std::uint32_t> grown = chosen;
    for (const std::uint32_t b : chosen) enqueue_neighbours(b);
    while (grown.size() < request.max_balls && !heap.empty()) {
      const auto [old_gain, radius, neg] = heap.top();
      heap.pop();
      const std::uint32_t c = std::uint32_t(-neg);
      const std::uint32_t g = gain_of(c);
      if (g == 0) continue;
      if (!heap.empty() && Entry(g, radius, neg) < heap.top()) {
        heap.emplace(g, radius, neg);
        continue;
      }
      in[c] = true;
      grown.push_back(c);
      grid.within(&all.xyzr[4 * std::size_t(c)], reach(c), [&](std::uint32_t i) { covered[i] = true; });
      enqueue_neighbours(c);
    }
    if (grown.size() == chosen.size()) return Status::success();
    Balls current = balls_of(all, largest_first(all, grown));
    const std::size_t before = current.size();
    UnionMeasure m;
    if (Status st = measure_union(context, target, current, m); !st.ok())
      return {st.code, "the union of " + std::to_string(grown.size()) + " grown balls: " + st.message};
    if (current.size() != before || !(m.topology_matches || !target.has_topology)) {
      out.notes.push_back("the " + std::to_string(request.max_balls - chosen.size()) +
                          " balls to spare were left unused: growing into them changed the topology");
      return Status::success();
    }
    out.added_back += grown.size() - chosen.size();
    for (std::size_t k = chosen.size(); k < grown.size(); ++k) selected[grown[k]] = true;
    chosen = std::move(grown);
    out.balls = std::move(current);
    out.measure = std::move(m);
    return Status::success();
  };

  // One cover fitted into `budget` balls, then the bridges and the balls added back. With
  // max_balls, when the bridges do not fit, `lacking` says by how many, and nothing is
  // measured, unless `limited_bridges` (then they stop at max_balls).
  auto attempt_at = [&](std::size_t budget, bool limited_bridges, CoverResult& out, std::size_t& lacking) -> Status {
    out = {};
    lacking = 0;
    const GreedyRun& base = cover_at(want);
    std::vector<std::uint32_t> chosen = base.chosen;
    out.uncovered = base.uncovered;
    out.slack = want;
    if (request.max_balls > 0 && chosen.size() > budget) {
      // The smallest slack (to a factor of about 1.05) whose cover fits in the budget, starting
      // from what earlier covers (other budgets) found: the largest slack known to need more
      // balls, the smallest above it known to fit.
      double lo = want, hi = 0;
      for (const auto& [slack, run] : runs)
        if (run.chosen.size() > budget) lo = std::max(lo, slack);
      for (const auto& [slack, run] : runs)
        if (slack > lo && run.chosen.size() <= budget) {
          hi = slack;
          break;
        }
      if (hi == 0) {
        for (hi = lo;;) {
          hi *= 2;
          if (cover_at(hi).chosen.size() <= budget || hi > 2 * target.diagonal) break;
          lo = hi;
        }
      }
      for (int step = 0; step < 10 && hi / lo > 1.05; ++step) {
        const double mid = std::sqrt(lo * hi);
        if (cover_at(mid).chosen.size() <= budget) hi = mid;
        else lo = mid;
      }
      const GreedyRun& fitting = cover_at(hi);
      chosen = fitting.chosen;
      if (chosen.size() > budget) chosen.resize(budget);
      out.uncovered = fitting.uncovered;
      out.slack = hi;
      out.notes.push_back("the bound needs more than " + std::to_string(request.max_balls) +
                          " balls: the cover was made with a slack of " + std::to_string(hi) + " instead of " +
                          std::to_string(want));
    }

    // Balls added back: those holding the selected union's deepest points where the topology
    // or (keep_distance) the bound fails. Depth threshold: the cover's slack, halved while the
    // topology still differs and nothing deeper is left.
    std::vector<bool> selected(nb, false);  // chosen, or never to be added
    for (const std::uint32_t b : chosen) selected[b] = true;
    const std::size_t cover_size = chosen.size();
    out.cover = cover_size;
    if (target.has_topology) {
      out.bridging = bridge_pieces(graph, limited_bridges ? request.max_balls : 0, selected, chosen);
      if (request.max_balls > 0 && chosen.size() > request.max_balls) {
        lacking = chosen.size() - request.max_balls;
        return Status::success();  // not measured: the bridges do not fit
      }
    }
    double threshold = out.slack;
    const bool distance_counts = request.keep_distance && out.slack <= want;
    for (int iteration = 0;; ++iteration) {
      if (iteration > 0 && target.has_topology) out.bridging += bridge_pieces(graph, request.max_balls, selected, chosen);
      Balls current = balls_of(all, largest_first(all, chosen));
      const std::size_t before = current.size();
      if (Status st = measure_union(context, target, current, out.measure); !st.ok())
        return {st.code, "the union of " + std::to_string(chosen.size()) + " selected balls: " + st.message};
      if (current.size() != before) {
        // Balls left out of the union: the selection is what was measured.
        for (const std::string& why : out.measure.left_out) out.notes.push_back("a ball was left out: " + why);
        rebuild_selection(all, current, chosen, selected);
      }
      const UnionMeasure& m = out.measure;
      const bool topology_ok = m.topology_matches || !target.has_topology;
      out.converged = topology_ok && (!distance_counts || m.within);
      out.balls = std::move(current);
      if (out.converged || iteration >= 60) break;
      if (request.max_balls > 0 && chosen.size() >= request.max_balls) {
        out.notes.push_back("the topology or the bound still fails at " + std::to_string(request.max_balls) + " balls");
        break;
      }
      struct Candidate {
        double depth;
        std::uint32_t ball;
      };
      std::vector<Candidate> candidates;
      auto allowed = [&](std::uint32_t b) { return !selected[b]; };
      auto deepest_at = [&](const double* p, double min_depth) {
        const auto [b, depth] = ball_grid.deepest(p, allowed);
        if (b >= 0 && depth > min_depth) candidates.push_back({depth, std::uint32_t(b)});
      };
      // The unselected ball nearest to holding x (the smallest |x - c| - r), and that gap.
      auto nearest_to_holding = [&](const double* x) {
        std::int64_t best = -1;
        double best_gap = HUGE_VAL;
        for (std::size_t c = 0; c < nb; ++c) {
          if (selected[c]) continue;
          const double gap = std::sqrt(distance2(x, &all.xyzr[4 * c])) - all.xyzr[4 * c + 3];
          if (gap < best_gap) {
            best_gap = gap;
            best = std::int64_t(c);
          }
        }
        return std::pair<std::int64_t, double>{best, best_gap};
      };
      // Check points by distance to the union, farthest first (the lower index among equals).
      std::vector<std::uint32_t> far(m.check_distance.size());
      std::iota(far.begin(), far.end(), 0u);
      const std::size_t top = std::min<std::size_t>(256, far.size());
      std::partial_sort(far.begin(), far.begin() + std::ptrdiff_t(top), far.end(), [&](std::uint32_t a, std::uint32_t b) {
        return m.check_distance[a] > m.check_distance[b] || (m.check_distance[a] == m.check_distance[b] && a < b);
      });
      if (distance_counts && !m.within) {
        // The 256 farthest check points beyond the bound: the ball holding each deepest, or
        // outside every remaining ball the one nearest to holding it.
        for (std::size_t k = 0; k < top && m.check_distance[far[k]] > want; ++k) {
          const double* x = &target.check[3 * std::size_t(far[k])];
          const auto [b, depth] = ball_grid.deepest(x, allowed);
          if (b >= 0) {
            candidates.push_back({depth, std::uint32_t(b)});
            continue;
          }
          const auto [near, gap] = nearest_to_holding(x);
          if (near >= 0) candidates.push_back({-gap, std::uint32_t(near)});
        }
        for (std::size_t v = 0; v < m.vertex_closest.size(); ++v)
          if (m.vertex_closest[v].distance > want) deepest_at(&m.mesh.positions[3 * v], 0);
      }
      if (!topology_ok) {
        // Where the union broke apart (a ring cut, a limb cut off), the surface lies far from
        // it: the balls nearest to holding the 32 farthest check points go first.
        for (std::size_t k = 0; k < std::min<std::size_t>(32, top) && m.check_distance[far[k]] > 0; ++k) {
          const auto [near, gap] = nearest_to_holding(&target.check[3 * std::size_t(far[k])]);
          if (near >= 0) candidates.push_back({target.diagonal + m.check_distance[far[k]], std::uint32_t(near)});
        }
        if (!m.defects.empty()) {
          for (const Defect& d : m.defects)
            for (std::size_t k = 0; k + 2 < d.vertices.size(); k += 3) deepest_at(&d.vertices[k], threshold);
        } else {
          for (std::size_t v = 0; v < m.mesh.vertex_count(); ++v) deepest_at(&m.mesh.positions[3 * v], threshold);
        }
      }
      std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        return a.depth > b.depth || (a.depth == b.depth && a.ball < b.ball);
      });
      // Within max_balls, a ball added back must touch the selection: one apart from it is a new
      // piece, whose bridge the limit may not leave room for (the dragon at 500 balls: joined
      // by the bridges, then nine pieces after the balls added back).
      const bool connected_only = request.max_balls > 0 && target.has_topology;
      std::vector<bool> in_chosen;
      if (connected_only) {
        in_chosen.assign(nb, false);
        for (const std::uint32_t b : chosen) in_chosen[b] = true;
      }
      auto touches_selection = [&](std::uint32_t b) {
        for (std::uint32_t e = graph.offsets[b]; e < graph.offsets[b + 1]; ++e)
          if (in_chosen[graph.neighbours[e]]) return true;
        return false;
      };
      std::size_t added = 0;
      for (const Candidate& c : candidates) {
        if (selected[c.ball]) continue;
        if (request.max_balls > 0 && chosen.size() >= request.max_balls) break;
        if (connected_only) {
          if (!touches_selection(c.ball)) continue;
          in_chosen[c.ball] = true;
        }
        selected[c.ball] = true;
        chosen.push_back(c.ball);
        ++added;
      }
      out.added_back += added;
      if (added == 0) {
        if (threshold == 0) {
          out.notes.push_back("no ball left to add back where the union still differs");
          break;
        }
        threshold = threshold > 1e-9 * target.diagonal ? threshold / 2 : 0;
      }
    }
    if (out.converged && request.max_balls > 0 && chosen.size() < request.max_balls && !out.measure.within)
      return grow_into_spare_balls(chosen, selected, out);
    return Status::success();
  };

  if (request.max_balls == 0) {
    std::size_t lacking = 0;
    return attempt_at(0, false, result, lacking);
  }
  // With max_balls, the cover's share of the budget is searched for: first down (by what the
  // bridges lacked, or to 4/5 when the topology still failed) until a cover converges, then by
  // bisection between the largest budget known to converge and the smallest known not to,
  // keeping the converged result nearest the surface. At most six measured covers (covers whose
  // bridges do not fit are not measured, and count up to sixteen in all), and one more with the
  // bridges cut at max_balls when none converged.
  constexpr int attempts = 6, covers = 16;
  std::size_t budget = request.max_balls, good = 0, bad = 0;  // 0: none known
  bool have = false, have_fallback = false;
  CoverResult fallback;
  for (int attempt = 0, cover_count = 0; attempt < attempts && cover_count < covers; ++cover_count) {
    CoverResult r;
    std::size_t lacking = 0;
    if (Status st = attempt_at(budget, false, r, lacking); !st.ok()) return st;
    const bool measured = lacking == 0;
    attempt += measured;
    const std::size_t cover = r.cover;
    const bool topology_ok = measured && (r.measure.topology_matches || !target.has_topology);
    if (topology_ok && r.converged) {
      if (!have || r.measure.distance() < result.measure.distance()) result = std::move(r);
      have = true;
      good = std::max(good, budget);
    } else {
      if (topology_ok && !have) {  // the bound fails but nothing better is known
        result = std::move(r);
        have = true;
        break;
      }
      if (measured && !have_fallback) {
        fallback = std::move(r);
        have_fallback = true;
      }
      bad = bad == 0 ? budget : std::min(bad, budget);
    }
    std::size_t next;
    if (good == 0) {
      const std::size_t size = std::min(budget, cover > 0 ? cover : budget);
      next = lacking > 0 ? (size > lacking + 1 ? size - lacking : 1) : std::max<std::size_t>(1, size * 4 / 5);
      if (next >= budget) next = budget - 1;
      if (next == 0) break;
    } else {
      if (bad == 0 || bad <= good + std::max<std::size_t>(1, bad / 20)) break;  // close enough
      next = good + (bad - good) / 2;
    }
    budget = next;
  }
  if (have) return Status::success();
  if (have_fallback) {
    result = std::move(fallback);
    return Status::success();
  }
  std::size_t lacking = 0;
  return attempt_at(budget, true, result, lacking);
}

}  // namespace ballmesh::importers::surface
