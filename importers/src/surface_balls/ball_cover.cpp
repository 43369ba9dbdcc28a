// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/ball_cover.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <tuple>

#include "detail/parallel.h"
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
                              CoverResult& out) {
  out = {};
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

  // With max_balls the cover is fitted into a budget and the balls added back fill the rest;
  // when the topology still fails at max_balls, the cover gets a smaller budget (4/5 of the
  // last) and the rest is tried again, up to 3 times.
  std::size_t budget = request.max_balls;
  for (int attempt = 0;; ++attempt) {
    out.notes.clear();
    out.added_back = 0;
    Greedy greedy{all.xyzr, cover_points, grid, request.scale, want};
    std::vector<std::uint32_t> chosen = greedy.run(context.hooks(), out.uncovered);
    out.slack = want;
    if (request.max_balls > 0 && chosen.size() > budget) {
      // The smallest slack (to a factor of about 1.05) whose cover fits in the budget.
      double lo = want, hi = want;
      std::vector<std::uint32_t> fitting;
      std::size_t fitting_uncovered = 0;
      while (true) {
        hi *= 2;
        greedy.slack = hi;
        std::size_t u = 0;
        std::vector<std::uint32_t> c = greedy.run(context.hooks(), u);
        if (c.size() <= budget || hi > 2 * target.diagonal) {
          fitting = std::move(c);
          fitting_uncovered = u;
          break;
        }
        lo = hi;
      }
      for (int step = 0; step < 10 && hi / lo > 1.05; ++step) {
        const double mid = std::sqrt(lo * hi);
        greedy.slack = mid;
        std::size_t u = 0;
        std::vector<std::uint32_t> c = greedy.run(context.hooks(), u);
        if (c.size() <= budget) {
          hi = mid;
          fitting = std::move(c);
          fitting_uncovered = u;
        } else {
          lo = mid;
        }
      }
      if (fitting.size() > budget) fitting.resize(budget);
      chosen = std::move(fitting);
      out.uncovered = fitting_uncovered;
      out.slack = hi;
      out.notes.push_back("the bound needs more than " + std::to_string(request.max_balls) +
                          " balls: the cover was made with a slack of " + std::to_string(hi) + " instead of " +
                          std::to_string(want));
    }

    // Balls added back: those holding the selected union's deepest points where the topology
    // or (keep_distance) the bound fails. Depth threshold: the cover's slack, halved while the
    // topology still differs and nothing deeper is left.
    const BallGrid ball_grid(all.xyzr, cell);
    std::vector<bool> selected(nb, false);
    for (const std::uint32_t b : chosen) selected[b] = true;
    double threshold = out.slack;
    const bool distance_counts = request.keep_distance && out.slack <= want;
    for (int iteration = 0;; ++iteration) {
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
      std::size_t added = 0;
      for (const Candidate& c : candidates) {
        if (selected[c.ball]) continue;
        if (request.max_balls > 0 && chosen.size() >= request.max_balls) break;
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
    const bool topology_ok = out.measure.topology_matches || !target.has_topology;
    if (out.converged || topology_ok || request.max_balls == 0 || attempt >= 2) break;
    budget = std::max<std::size_t>(1, budget * 4 / 5);
  }
  return Status::success();
}

}  // namespace ballmesh::importers::surface
