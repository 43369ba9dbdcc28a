// SPDX-License-Identifier: GPL-3.0-or-later
// The Remesher's kept regular triangulation (runtime/src/remesh/), checked cell for cell: after
// every update it is CGAL-valid and has exactly the cells of a fresh insertion of the same
// points (the mesh tests alone would not see a wrong cell outside the dual complex).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "random_blob.h"
#include "remesh/kept_triangulation_cgal.h"

using namespace ballmesh;
using namespace ballmesh::detail;
using namespace ballmesh::detail::cgal;

namespace {

using Cell = std::array<std::uint32_t, 4>;

// Every cell as its vertices' numbers, ascending (the infinite vertex as the largest).
std::vector<Cell> cells_of(const SequentialRt& rt) {
  std::vector<Cell> cells;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    Cell cell;
    for (int k = 0; k < 4; ++k) cell[std::size_t(k)] = rt.is_infinite(c->vertex(k)) ? 0xFFFFFFFFu : c->vertex(k)->info();
    std::sort(cell.begin(), cell.end());
    cells.push_back(cell);
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

// Updates `kept` to the balls of one frame (x y z r) the way compute_dual_complex does (no
// copies among them), and checks it against a fresh triangulation of the same points and
// phantoms. Returns what the update did.
TriangulationReuse update_and_compare(KeptTriangulation& kept, const std::vector<double>& xyzr,
                                      bool seed_failing_cells_only = false) {
  const std::size_t n = xyzr.size() / 4;
  std::vector<WPoint> points(n);
  std::vector<std::uint8_t> skip(n, 0);
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c(xyzr[4 * i], xyzr[4 * i + 1], xyzr[4 * i + 2]);
    const double r = xyzr[4 * i + 3];
    points[i] = WPoint(Point(c.x, c.y, c.z), r * r);
    lo = glm::min(lo, c - r);
    hi = glm::max(hi, c + r);
    rmax = std::max(rmax, r);
  }
  FrameBalls frame;
  frame.points = &points;
  frame.skip = &skip;
  frame.lo = lo;
  frame.hi = hi;
  frame.mid = 0.5 * (lo + hi);
  frame.extent = std::max(glm::length(hi - lo), rmax);
  frame.seed_failing_cells_only = seed_failing_cells_only;
  const double s = 10.0 * frame.extent;
  const Vec3 corner[4] = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  for (int k = 0; k < 4; ++k) {
    const Vec3 p = frame.mid + s * corner[k];
    frame.fresh_phantoms[k] = WPoint(Point(p.x, p.y, p.z), 0.0);
  }
  update_kept_triangulation(kept, frame);
  REQUIRE(kept.valid);
  REQUIRE(kept.rt.is_valid());
  // The fresh one with the phantoms the kept one has (placed at its first frame).
  std::vector<std::pair<WPoint, std::uint32_t>> all;
  for (std::uint32_t i = 0; i < n; ++i) all.emplace_back(points[i], i);
  for (std::uint32_t k = 0; k < 4; ++k) all.emplace_back(kept.phantoms[k], kPhantom + k);
  SequentialRt fresh;
  fresh.insert(all.begin(), all.end());
  CHECK(cells_of(kept.rt) == cells_of(fresh));
  return last_reuse(kept);
}

std::vector<double> jittered(std::vector<double> balls, double step, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t i = 0; i < balls.size(); i += 4) {
    const double d[3] = {normal(rng), normal(rng), normal(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) balls[i + k] += step * balls[i + 3] * d[k] / len;
    balls[i + 3] *= 1.0 + 0.1 * step * normal(rng);
  }
  return balls;
}

}  // namespace

TEST_CASE("The kept triangulation has a fresh insertion's cells after every repair", "[remesh][triangulation]") {
  // Which way each run repairs (all are checked cell for cell): at the new places (small
  // steps of a 2,000-ball blob), afresh (big steps: more than 1/32 of the balls in failing
  // cells), and at the old places (a 150-ball blob, whose region around the failing cells
  // would be more than a quarter of its cells).
  enum class Way { NewPlaces, Afresh, OldPlaces };
  struct Case {
    std::size_t balls;
    double step;
    Way way;
  };
  for (const Case run : {Case{2000, 1e-4, Way::NewPlaces}, Case{2000, 3e-4, Way::NewPlaces},
                         Case{2000, 4e-3, Way::Afresh}, Case{150, 1e-3, Way::OldPlaces}}) {
    INFO(run.balls << " balls, steps of " << run.step << " radii");
    KeptTriangulationPtr kept = make_kept_triangulation();
    std::mt19937_64 rng(std::uint64_t(run.step * 1e6) + run.balls);
    std::vector<double> balls = test::random_blob(run.balls, 77);
    for (int f = 0; f < 6; ++f) {
      INFO("frame " << f);
      const TriangulationReuse r = update_and_compare(*kept, balls);
      if (f > 0) {
        CHECK(r.reused == (run.way != Way::Afresh));
        if (run.way == Way::NewPlaces) CHECK(r.repaired_region_cells > 0);
        if (run.way == Way::OldPlaces) CHECK(r.repair_rounds > 0);
      }
      balls = jittered(balls, run.step, rng);
    }
  }
}

TEST_CASE("The kept triangulation has a fresh insertion's cells as parts turn against each other", "[remesh][triangulation]") {
  // Two blobs side by side, overlapping at their faces, the second turning about a joint
  // there (test_remesh's two bones).
  const std::vector<double> a = test::random_blob(1500, 11), b = test::random_blob(1500, 12);
  double extent = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) extent = std::max(extent, std::fabs(a[i]) + a[i + 3]);
  KeptTriangulationPtr kept = make_kept_triangulation();
  std::uint32_t repaired = 0;
  for (int f = 0; f < 8; ++f) {
    std::vector<double> balls = a;
    const double angle = 0.02 * f, c = std::cos(angle), s = std::sin(angle), jx = 0.95 * extent;
    for (std::size_t i = 0; i < b.size(); i += 4) {
      const double x = b[i] + 1.9 * extent, y = b[i + 1];
      balls.insert(balls.end(), {jx + c * (x - jx) - s * y, s * (x - jx) + c * y, b[i + 2], b[i + 3]});
    }
    const TriangulationReuse r = update_and_compare(*kept, balls);
    repaired += r.repaired_region_cells > 0;
  }
  CHECK(repaired >= 6);
}

TEST_CASE("The kept triangulation's fill grows from the failing cells alone to the same cells", "[remesh][triangulation]") {
  // Seeded with the failing cells only, the fill's region must grow (past every facet of a
  // ball taken out, and any the fill lacks or is not regular across) before it fits; the
  // result is still a fresh insertion's cells, on small and on bigger steps.
  for (const double step : {2e-4, 4e-4}) {
    INFO("steps of " << step << " radii");
    KeptTriangulationPtr kept = make_kept_triangulation();
    std::mt19937_64 rng(std::uint64_t(step * 1e7));
    std::vector<double> balls = test::random_blob(2000, 78);
    int repaired = 0;
    for (int f = 0; f < 6; ++f) {
      INFO("frame " << f);
      const TriangulationReuse r = update_and_compare(*kept, balls, true);
      if (f > 0) CHECK(r.reused);
      repaired += r.repaired_region_cells > 0;  // a frame may have no failing cell at all
      balls = jittered(balls, step, rng);
    }
    CHECK(repaired >= 3);
  }
}
