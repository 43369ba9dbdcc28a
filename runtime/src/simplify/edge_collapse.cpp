// SPDX-License-Identifier: GPL-3.0-or-later
// Half-edge collapses checked against the union (ballmesh/simplify.h says what is kept).
#include <ballmesh/mesh_topology.h>
#include <ballmesh/simplify.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <new>
#include <queue>
#include <string>
#include <vector>

#include "detail/ball_grid.h"
#include "detail/contact_rule.h"
#include "detail/geometry.h"
#include "detail/progress.h"
#include "detail/self_intersections.h"
#include "detail/working_frame.h"
#include "simplify/boundary_distance.h"
#include "simplify/triangle_grid.h"
#include "simplify/union_samples.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::BallGrid;
using detail::kNone;
using detail::Vec3;

// A new triangle may turn at most this far from the one it replaces (cos 78 degrees).
constexpr double kMinTurnCosine = 0.2;
// Triangle quality 4·sqrt(3)·area / (sum of squared edges): 1 equilateral, 0 flat. A new
// triangle must reach this, or the worst of the triangles it replaces when those are worse.
constexpr double kMinQuality = 0.15;

// The samples' default spacing is max_error over this.
constexpr double kDefaultSpacing = 4;
// A grid of triangles with edges at most h leaves no point of them farther than h / sqrt(3)
// from its corners (the circumradius, for acute ones; half the longest edge otherwise): the
// samples' distance to the mesh is kept this much of the spacing inside the bound.
constexpr double kCoverRadius = 0.6;
// The cut-through guard's grid cells: this many times the bound, or twice the input's mean
// edge when that is longer (a fine bound would put a triangle in thousands of cells).
constexpr double kCellsPerBound = 4;
// Samples drawn at most (about 128 MB with their attachments), and the area each takes in
// a lattice of spacing 1 (an equilateral triangle's, sqrt(3) / 4).
constexpr double kMaxSamples = 4e6;
constexpr double kLatticeArea = 0.4330127018922193;

struct Quadric {
  double a[10] = {};  // xx xy xz xw yy yz yw zz zw ww of the summed plane products
  void add_plane(const Vec3& n, double d, double w) {
    const double p[4] = {n.x, n.y, n.z, d};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) a[k++] += w * p[i] * p[j];
  }
  void add(const Quadric& q) {
    for (int k = 0; k < 10; ++k) a[k] += q.a[k];
  }
  double at(const Vec3& v) const {
    const double p[4] = {v.x, v.y, v.z, 1.0};
    double s = 0;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) s += (i == j ? 1.0 : 2.0) * a[k++] * p[i] * p[j];
    return s;
  }
};

double quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double e = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
  return e > 0 ? 4 * std::sqrt(3.0) * detail::triangle_area(a, b, c) / e : 0;
}

struct Candidate {
  double cost;
  std::uint32_t from, to, from_stamp, to_stamp;
  // Cheapest first; ties by vertex indices, so the order does not depend on the heap.
  bool operator<(const Candidate& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (from != o.from) return from > o.from;
    return to > o.to;
  }
};

// The input, read once and shared by every round.
struct Input {
  std::vector<Ball> balls;
  Vec3 origin{0.0};
  std::vector<Vec3> P;
  std::vector<std::uint32_t> triangles, triangle_ball, vertex_balls;  // vertex_balls: 3 per vertex
  detail::UnionSamples samples;
};

double mean_edge(const Input& in) {
  double sum = 0;
  for (std::size_t i = 0; i < in.triangles.size(); ++i)
    sum += glm::length(in.P[in.triangles[i]] - in.P[in.triangles[i % 3 == 2 ? i - 2 : i + 1]]);
  return in.triangles.empty() ? 0 : sum / double(in.triangles.size());
}

class Collapser {
 public:
  Collapser(const Input& in, const BallGrid& grid, const std::vector<char>& locked, double bound, double sample_bound)
      : in_(in), grid_(grid), locked_(locked), bound_(bound), sample_bound_(sample_bound),
        triangles_(in.P, std::max(kCellsPerBound * bound, 2 * mean_edge(in))) {
    const std::size_t nv = in.P.size(), nt = in.triangles.size() / 3;
    T_.resize(nt);
    ball_ = in.triangle_ball;
    dead_.assign(nt, 0);
    vtris_.assign(nv, {});
    removed_.assign(nv, 0);
    into_.assign(nv, kNone);
    stamp_.assign(nv, 0);
    Q_.assign(nv, Quadric{});
    for (std::size_t t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) T_[t][std::size_t(k)] = in.triangles[3 * t + std::size_t(k)];
      const Vec3 &a = in.P[T_[t][0]], &b = in.P[T_[t][1]], &c = in.P[T_[t][2]];
      Vec3 n = glm::cross(b - a, c - a);
      const double len = glm::length(n);
      if (len > 0) {
        n /= len;
        Quadric q;
        q.add_plane(n, -glm::dot(n, a), 0.5 * len);
        for (const std::uint32_t v : T_[t]) Q_[v].add(q);
      }
      for (const std::uint32_t v : T_[t]) vtris_[v].push_back(std::uint32_t(t));
      triangles_.insert(std::uint32_t(t), T_[t]);
    }
    in_star_.assign(nt, 0);
    changed_.assign(nv, 0);
    front_distance_.assign(nt, 0.0);
    attached_.assign(nt, {});
    for (std::size_t s = 0; s < in.samples.points.size(); ++s) attached_[in.samples.triangle[s]].push_back(std::uint32_t(s));
    live_triangles_ = nt;
  }

  // False when cancelled.
  bool run(std::size_t min_triangles, detail::Progress& progress) {
    for (std::uint32_t v = 0; v < in_.P.size(); ++v) push_edges(v);
    const std::size_t nt = T_.size();
    while (!heap_.empty() && live_triangles_ > min_triangles + 1) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (removed_[c.from] || removed_[c.to] || stamp_[c.from] != c.from_stamp || stamp_[c.to] != c.to_stamp) continue;
      if (try_collapse(c.from, c.to) && !progress.report("simplification", nt - live_triangles_, nt)) return false;
    }
    return true;
  }

  // The surviving mesh, vertices in input order; `representative[v]` the output vertex input
  // vertex v ended in (its own, or the one it collapsed into).
  void output(Mesh& out, std::vector<std::uint32_t>& representative) const {
    const std::size_t nv = in_.P.size();
    std::vector<std::uint32_t> index(nv, kNone);
    for (std::size_t t = 0; t < T_.size(); ++t)
      if (!dead_[t])
        for (const std::uint32_t v : T_[t]) index[v] = 0;
    out.clear();
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (index[v] == kNone) continue;
      index[v] = std::uint32_t(out.vertex_count());
      const Vec3 p = in_.P[v] + in_.origin;
      out.positions.insert(out.positions.end(), {p.x, p.y, p.z});
      out.vertex_balls.insert(out.vertex_balls.end(), &in_.vertex_balls[3 * v], &in_.vertex_balls[3 * v] + 3);
    }
    for (std::size_t t = 0; t < T_.size(); ++t) {
      if (dead_[t]) continue;
      for (const std::uint32_t v : T_[t]) out.triangles.push_back(index[v]);
      out.triangle_ball.push_back(ball_[t]);
    }
    representative.assign(nv, kNone);
    for (std::uint32_t v = 0; v < nv; ++v) {
      std::uint32_t r = v;
      while (into_[r] != kNone) r = into_[r];
      representative[v] = index[r];
    }
  }

  std::size_t collapses() const { return collapses_; }
  double mesh_to_union_bound() const { return mesh_worst_; }
  double union_to_mesh_max() const {
    double m = 0;
    for (std::size_t t = 0; t < T_.size(); ++t)
      if (!dead_[t])
        for (const std::uint32_t s : attached_[t]) m = std::max(m, distance_to(s, T_[t]));
    return m;
  }

 private:
  const Input& in_;
  const BallGrid& grid_;
  const std::vector<char>& locked_;
  const double bound_, sample_bound_;
  std::vector<std::array<std::uint32_t, 3>> T_;
  std::vector<std::uint32_t> ball_;
  std::vector<char> dead_, removed_;
  std::vector<std::vector<std::uint32_t>> vtris_, attached_;
  std::vector<std::uint32_t> into_, stamp_;
  std::vector<Quadric> Q_;
  std::priority_queue<Candidate> heap_;
  detail::TriangleGrid triangles_;
  std::vector<char> in_star_, changed_;
  std::size_t live_triangles_ = 0, collapses_ = 0;
  double mesh_worst_ = 0;

  // Scratch of one attempt, applied when it succeeds.
  std::vector<std::uint32_t> kept_, kept_ball_, sample_to_;
  std::vector<double> sample_distance_;
  std::vector<double> front_distance_;  // per triangle, the distance of its first sample
  std::vector<std::uint32_t> nu_, nv_;

  double distance_to(std::uint32_t s, const std::array<std::uint32_t, 3>& f) const {
    const Vec3& p = in_.samples.points[s];
    return glm::length(p - detail::closest_on_triangle(p, in_.P[f[0]], in_.P[f[1]], in_.P[f[2]]));
  }

  void neighbours(std::uint32_t v, std::vector<std::uint32_t>& out) const {
    out.clear();
    for (const std::uint32_t t : vtris_[v])
      for (const std::uint32_t w : T_[t])
        if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  std::size_t degree(std::uint32_t v) {
    std::vector<std::uint32_t> n;
    neighbours(v, n);
    return n.size();
  }

  // Candidates out of v, and into v from the neighbours `also` does not mark (those that
  // push their own): each directed edge once.
  void push_edges(std::uint32_t v, const std::vector<char>* also = nullptr) {
    if (removed_[v]) return;
    std::vector<std::uint32_t> n;
    neighbours(v, n);
    for (const std::uint32_t w : n) {
      push(v, w);
      if (also && !(*also)[w]) push(w, v);
    }
  }

  void push(std::uint32_t from, std::uint32_t to) {
    if (locked_[from] || locked_[to]) return;
    Quadric q = Q_[from];
    q.add(Q_[to]);
    heap_.push({std::max(0.0, q.at(in_.P[to])), from, to, stamp_[from], stamp_[to]});
  }

  bool on_ball(std::uint32_t v, std::uint32_t ball) const {
    for (int k = 0; k < 3; ++k)
      if (in_.vertex_balls[3 * v + std::size_t(k)] == ball) return true;
    return false;
  }

  // The ball for triangle f: one most of its corners lie on, `old` when it ties.
  std::uint32_t ball_for(const std::array<std::uint32_t, 3>& f, std::uint32_t old) const {
    std::uint32_t best = old;
    int best_score = 0;
    for (const std::uint32_t v : f)
      if (on_ball(v, old)) ++best_score;
    for (const std::uint32_t v : f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t b = in_.vertex_balls[3 * v + std::size_t(k)];
        if (b == kNone || b == old) continue;
        int score = 0;
        for (const std::uint32_t w : f)
          if (on_ball(w, b)) ++score;
        if (score > best_score || (score == best_score && best != old && b < best)) {
          best = b;
          best_score = score;
        }
      }
    return best;
  }

  bool faces_out(std::uint32_t v, const Vec3& n) const {
    bool any = false;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t b = in_.vertex_balls[3 * v + std::size_t(k)];
      if (b >= in_.balls.size()) continue;
      any = true;
      if (glm::dot(n, in_.P[v] - in_.balls[b].c) > 0) return true;
    }
    return !any;
  }

  bool try_collapse(std::uint32_t u, std::uint32_t v) {
    // Topology: the link condition and no vertex left with fewer than three neighbours.
    neighbours(u, nu_);
    neighbours(v, nv_);
    std::uint32_t common = 0, wing[2] = {kNone, kNone};
    for (const std::uint32_t w : nu_)
      if (std::binary_search(nv_.begin(), nv_.end(), w)) {
        if (common < 2) wing[common] = w;
        ++common;
      }
    if (common != 2) return false;
    if (nu_.size() + nv_.size() < 4 + 3) return false;  // v would keep fewer than three
    if (degree(wing[0]) <= 3 || degree(wing[1]) <= 3) return false;

    // Shape: the triangles that keep u get v instead.
    kept_.clear();
    kept_ball_.clear();
    double worst_old = 1;
    for (const std::uint32_t t : vtris_[u]) {
      const auto& f = T_[t];
      worst_old = std::min(worst_old, quality(in_.P[f[0]], in_.P[f[1]], in_.P[f[2]]));
    }
    const double min_quality = std::min(kMinQuality, worst_old);
    int dying = 0;
    for (const std::uint32_t t : vtris_[u]) {
      auto f = T_[t];
      if (f[0] == v || f[1] == v || f[2] == v) {
        ++dying;
        continue;
      }
      const Vec3 n_old = glm::cross(in_.P[f[1]] - in_.P[f[0]], in_.P[f[2]] - in_.P[f[0]]);
      for (auto& w : f)
        if (w == u) w = v;
      const Vec3 &a = in_.P[f[0]], &b = in_.P[f[1]], &c = in_.P[f[2]];
      Vec3 n = glm::cross(b - a, c - a);
      const double len = glm::length(n), len_old = glm::length(n_old);
      if (!(len > 0) || !(len_old > 0)) return false;
      n /= len;
      if (glm::dot(n, n_old / len_old) < kMinTurnCosine) return false;
      if (quality(a, b, c) < min_quality) return false;
      for (const std::uint32_t w : f)
        if (!faces_out(w, n)) return false;
      kept_.push_back(t);
      kept_ball_.push_back(ball_for(f, ball_[t]));
    }
    if (dying != 2) return false;

    // The union's samples near u's triangles stay near the mesh: each goes to the nearest of
    // the new triangles and those v keeps.
    auto moved = [&](std::uint32_t t) {
      auto f = T_[t];
      for (auto& w : f)
        if (w == u) w = v;
      return f;
    };
    std::vector<std::uint32_t> targets = kept_;
    for (const std::uint32_t t : vtris_[v]) {
      const auto& f = T_[t];
      if (f[0] != u && f[1] != u && f[2] != u) targets.push_back(t);
    }
    sample_to_.clear();
    sample_distance_.clear();
    for (const std::uint32_t t : vtris_[u]) {
      const auto& f = T_[t];
      const bool survives = f[0] != v && f[1] != v && f[2] != v;
      const auto moved_t = moved(t);
      for (const std::uint32_t s : attached_[t]) {
        // Most samples stay near the triangle they were on, once it has v for u.
        if (survives) {
          const double d = distance_to(s, moved_t);
          if (d <= sample_bound_) {
            sample_to_.push_back(t);
            sample_distance_.push_back(d);
            continue;
          }
        }
        double best = HUGE_VAL;
        std::uint32_t to = kNone;
        for (const std::uint32_t g : targets) {
          const double d = distance_to(s, moved(g));
          if (d < best) {
            best = d;
            to = g;
          }
        }
        if (!(best <= sample_bound_)) return false;
        sample_to_.push_back(to);
        sample_distance_.push_back(best);
      }
    }

    // Every point of every new triangle within the bound of the union's boundary.
    double worst = mesh_worst_;
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      const auto f = moved(kept_[i]);
      const Vec3 &a = in_.P[f[0]], &b = in_.P[f[1]], &c = in_.P[f[2]];
      const Vec3 n = glm::normalize(glm::cross(b - a, c - a));
      if (!detail::triangle_within(grid_, a, b, c, n, bound_, worst)) return false;
    }
    // No new triangle cuts through one farther away.
    for (const std::uint32_t t : vtris_[u]) in_star_[t] = 1;
    bool cut = false;
    for (std::size_t i = 0; i < kept_.size() && !cut; ++i) cut = triangles_.cuts(moved(kept_[i]), in_star_);
    for (const std::uint32_t t : vtris_[u]) in_star_[t] = 0;
    if (cut) return false;
    mesh_worst_ = worst;

    // Apply.
    {
      std::size_t i = 0;
      struct Move {
        std::uint32_t to, sample;
        double distance;
      };
      std::vector<Move> moves;
      for (const std::uint32_t t : vtris_[u])
        for (const std::uint32_t s : attached_[t]) {
          moves.push_back({sample_to_[i], s, sample_distance_[i]});
          ++i;
        }
      for (const std::uint32_t t : vtris_[u]) attached_[t].clear();
      // Each triangle's farthest sample first: the next collapse that fails on it fails at once.
      for (const Move& m : moves) {
        auto& list = attached_[m.to];
        if (list.empty() || m.distance <= front_distance_[m.to]) {
          if (list.empty()) front_distance_[m.to] = m.distance;
          list.push_back(m.sample);
        } else {
          list.push_back(list.front());
          list.front() = m.sample;
          front_distance_[m.to] = m.distance;
        }
      }
    }
    const std::vector<std::uint32_t> star = vtris_[u];
    for (const std::uint32_t t : star) {
      auto& f = T_[t];
      if (f[0] == v || f[1] == v || f[2] == v) {
        dead_[t] = 1;
        --live_triangles_;
        triangles_.remove(t);
        for (const std::uint32_t w : f) {
          if (w == u) continue;
          auto& list = vtris_[w];
          list.erase(std::remove(list.begin(), list.end(), t), list.end());
        }
        continue;
      }
      for (auto& w : f)
        if (w == u) w = v;
      vtris_[v].push_back(t);
      triangles_.insert(t, f);
    }
    for (std::size_t i = 0; i < kept_.size(); ++i) ball_[kept_[i]] = kept_ball_[i];
    std::sort(vtris_[v].begin(), vtris_[v].end());
    vtris_[u].clear();
    removed_[u] = 1;
    into_[u] = v;
    Q_[v].add(Q_[u]);
    ++collapses_;
    // Every vertex whose triangles changed gets a new stamp and its edges again.
    std::vector<std::uint32_t> changed = nu_;
    for (const std::uint32_t w : changed) {
      ++stamp_[w];
      changed_[w] = 1;
    }
    for (const std::uint32_t w : changed) push_edges(w, &changed_);
    for (const std::uint32_t w : changed) changed_[w] = 0;
    return true;
  }
};

Status simplify(Context& context, const BallsView& view, const Mesh& mesh, const SimplifyOptions& o, Mesh& out,
                SimplifyReport& r) {
  out.clear();
  r = SimplifyReport{};
  if (Status s = validate_balls(view); !s.ok()) return s;
  if (!(o.max_error > 0) || !std::isfinite(o.max_error))
    return {StatusCode::InvalidArgument, "max_error must be a finite value > 0"};
  double spacing = o.sample_spacing > 0 ? o.sample_spacing : o.max_error / kDefaultSpacing;
  if (!(spacing < o.max_error) || !std::isfinite(spacing))
    return {StatusCode::InvalidArgument, "sample_spacing must be below max_error"};
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  r.triangles_in = nt;
  const MeshTopologyReport topology = analyze_mesh_topology(mesh);
  if (topology.triangle_shell.size() != nt) throw std::bad_alloc();  // it ran out of memory
  if (nt == 0 || !topology.closed_manifold() || topology.unused_vertices > 0)
    return {StatusCode::InvalidArgument, "simplification needs a closed, oriented manifold mesh with every vertex used"};

  Input in;
  const detail::WorkingFrame frame = detail::read_working_frame(view, in.balls);
  detail::snap_near_duplicates(in.balls);
  in.origin = frame.origin;
  const BallGrid grid(in.balls);
  in.P.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    in.P[v] = Vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) - in.origin;
  in.triangles = mesh.triangles;
  // Balls each vertex and triangle lie on: given by build_mesh, else the nearest spheres.
  const double near = 1e-7 * frame.diagonal;
  if (mesh.vertex_balls.size() == 3 * nv) {
    in.vertex_balls = mesh.vertex_balls;
  } else {
    in.vertex_balls.assign(3 * nv, kNone);
    for (std::size_t v = 0; v < nv; ++v) {
      int k = 0;
      grid.for_within(in.P[v], near, [&](std::uint32_t i) {
        if (k < 3 && std::fabs(glm::length(in.P[v] - in.balls[i].c) - in.balls[i].r) <= near)
          in.vertex_balls[3 * v + std::size_t(k++)] = i;
      });
    }
  }
  for (std::uint32_t& b : in.vertex_balls)
    if (b >= in.balls.size()) b = kNone;
  in.triangle_ball.assign(nt, kNone);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    if (mesh.triangle_ball.size() == nt && mesh.triangle_ball[t] < in.balls.size()) {
      in.triangle_ball[t] = mesh.triangle_ball[t];
      continue;
    }
    double best = HUGE_VAL;
    grid.for_within((in.P[f[0]] + in.P[f[1]] + in.P[f[2]]) / 3.0, 0, [&](std::uint32_t i) {
      double worst = 0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(glm::length(in.P[f[k]] - in.balls[i].c) - in.balls[i].r));
      if (worst < best) {
        best = worst;
        in.triangle_ball[t] = i;
      }
    });
  }
  // At most about kMaxSamples samples (a fine bound on a large surface would ask for
  // billions): the spacing grows, and the samples' share of the bound with it.
  double area = 0;
  for (std::size_t t = 0; t < nt; ++t)
    area += detail::triangle_area(in.P[in.triangles[3 * t]], in.P[in.triangles[3 * t + 1]], in.P[in.triangles[3 * t + 2]]);
  spacing = std::max(spacing, std::sqrt(area / (kLatticeArea * kMaxSamples)));
  if (!(kCoverRadius * spacing < o.max_error)) {
    // Nothing could be kept within the bound: the mesh as it is.
    out = mesh;
    r.triangles_out = nt;
    return Status::success();
  }
  in.samples = detail::sample_union_near_mesh(context.hooks(), grid, in.P, in.triangles, in.triangle_ball, spacing);
  r.union_samples = in.samples.points.size();

  detail::Progress progress(context.hooks());
  std::vector<char> locked(nv, 0);
  const std::uint32_t rounds = std::max<std::uint32_t>(1, o.max_rounds);
  for (std::uint32_t round = 0; round < rounds; ++round) {
    Collapser c(in, grid, locked, o.max_error, o.max_error - kCoverRadius * spacing);
    if (!c.run(o.min_triangles, progress)) {
      out.clear();
      return {StatusCode::Cancelled, "simplification cancelled"};
    }
    std::vector<std::uint32_t> representative;
    c.output(out, representative);
    r.rounds = round + 1;
    r.collapses = c.collapses();
    r.triangles_out = out.triangle_count();
    r.mesh_to_union_bound = c.mesh_to_union_bound();
    r.union_to_mesh_max = c.union_to_mesh_max();
    r.locked_vertices = std::size_t(std::count(locked.begin(), locked.end(), 1));
    const MeshTopologyReport after = analyze_mesh_topology(out);
    if (after.triangle_shell.size() != out.triangle_count()) throw std::bad_alloc();
    if (!after.closed_manifold() || after.shells != topology.shells || after.total_genus != topology.total_genus) {
      out.clear();
      return {StatusCode::Internal, "simplification changed the mesh's topology (a bug: collapses keep the link condition)"};
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    if (Status s = detail::self_intersecting_pairs(out, pairs); !s.ok()) {
      out.clear();
      return s;
    }
    if (pairs.empty()) return Status::success();
    // Lock every input vertex that ended in a corner of a cutting triangle, and those corners.
    std::vector<char> corner(out.vertex_count(), 0);
    for (const auto& [a, b] : pairs)
      for (const std::uint32_t t : {a, b})
        for (int k = 0; k < 3; ++k) corner[out.triangles[3 * std::size_t(t) + std::size_t(k)]] = 1;
    for (std::size_t v = 0; v < nv; ++v)
      if (representative[v] != kNone && corner[representative[v]]) locked[v] = 1;
  }
  out.clear();
  return {StatusCode::MeshCheckFailed, "the simplified mesh still cut through itself after " + std::to_string(rounds) +
                                       " rounds of locking"};
}

}  // namespace

Status simplify_within_union(Context& context, const BallsView& balls, const Mesh& mesh, const SimplifyOptions& options,
                             Mesh& out, SimplifyReport* report) noexcept {
  SimplifyReport local;
  try {
    return simplify(context, balls, mesh, options, out, report ? *report : local);
  } catch (const std::bad_alloc&) {
    out.clear();
    return Status::failure(StatusCode::OutOfMemory, "out of memory while simplifying");
  } catch (const std::exception& e) {
    out.clear();
    return Status::failure(StatusCode::Internal, "simplification: ", e.what());
  }
}

}  // namespace ballmesh
