// SPDX-License-Identifier: GPL-3.0-or-later
// The API's promises: determinism, reusable contexts, strided float input, progress and
// cancellation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>
#include <ballmesh/validate.h>

#include "configurations.h"
#include "detail/dual_complex.h"

using namespace ballmesh;

namespace {
bool same(const Mesh& a, const Mesh& b) {
  return a.positions == b.positions && a.triangles == b.triangles &&
         a.vertex_balls == b.vertex_balls && a.triangle_ball == b.triangle_ball;
}
}  // namespace

TEST_CASE("the same input gives byte-identical meshes", "[runtime][build][determinism]") {
  const auto blob = test::random_blob(2000, 3);
  const auto polar = test::polar_balls(300, 5);
  for (const auto* xyzr : {&blob, &polar}) {
    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      BuildOptions o;
      o.mode = mode;
      Context shared;
      Mesh first, again, fresh;
      const BallsView view = BallsView::from_doubles(xyzr->data(), xyzr->size() / 4);
      REQUIRE(build_mesh(shared, view, o, first).ok());
      REQUIRE(build_mesh(shared, view, o, again).ok());  // context reused
      Context other;
      REQUIRE(build_mesh(other, view, o, fresh).ok());
      CHECK(same(first, again));
      CHECK(same(first, fresh));
    }
  }
}

namespace {
// A parallel_for that runs the ranges on new threads, last range first: the most unlike
// the sequential order, to catch results that depend on it.
void reversed_threads(void* user, std::size_t count, std::size_t grain, ParallelTaskFn task, void* data) {
  const std::size_t parts = *static_cast<std::size_t*>(user);
  const std::size_t step = std::max(grain, (count + parts - 1) / parts);
  std::vector<std::thread> threads;
  for (std::size_t begin = (count - 1) / step * step;; begin -= step) {
    threads.emplace_back(task, data, begin, std::min(count, begin + step));
    if (begin == 0) break;
  }
  for (std::thread& t : threads) t.join();
}
}  // namespace

TEST_CASE("the mesh does not depend on the thread count", "[runtime][build][determinism][threads]") {
  const auto blob = test::random_blob(3000, 11);
  const auto polar = test::polar_balls(300, 5);
  for (const auto* xyzr : {&blob, &polar}) {
    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      BuildOptions o;
      o.mode = mode;
      const BallsView view = BallsView::from_doubles(xyzr->data(), xyzr->size() / 4);
      Context serial;
      Mesh reference;
      REQUIRE(build_mesh(serial, view, o, reference).ok());
      for (const int threads : {1, 2, 4}) {
        TbbParallel tbb{threads};
        ContextHooks hooks;
        hooks.parallel_for = tbb_parallel_for;
        hooks.parallel_user = &tbb;
        Context context(hooks);
        Mesh mesh;
        REQUIRE(build_mesh(context, view, o, mesh).ok());
        CHECK(same(mesh, reference));
      }
      std::size_t parts = 7;
      ContextHooks hooks;
      hooks.parallel_for = reversed_threads;
      hooks.parallel_user = &parts;
      Context context(hooks);
      Mesh mesh;
      REQUIRE(build_mesh(context, view, o, mesh).ok());
      CHECK(same(mesh, reference));
    }
  }
}

namespace {
// Equal balls on a cubic lattice: every cube's eight centres are cospherical, so the regular
// triangulation is decided by CGAL's symbolic perturbation throughout.
std::vector<double> lattice(int side, double radius) {
  std::vector<double> xyzr;
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < side; ++z) xyzr.insert(xyzr.end(), {double(x), double(y), double(z), radius});
  return xyzr;
}

struct ParallelInsertionLog {
  int lines = 0;
};
void count_parallel_insertion(void* user, LogLevel level, const char* message) {
  if (level == LogLevel::Debug && std::string(message).find("parallel insertion") != std::string::npos)
    ++static_cast<ParallelInsertionLog*>(user)->lines;
}
}  // namespace

TEST_CASE("CGAL's parallel insertion gives the sequential insertion's mesh", "[runtime][build][determinism][threads]") {
  // Lowered for the test from its default (only large inputs gain from it).
  struct Restore {
    std::size_t previous = detail::set_parallel_insertion_min(0);
    ~Restore() { detail::set_parallel_insertion_min(previous); }
  } restore;
  const auto blob = test::random_blob(20000, 19);
  const auto loose = test::loose_blob(20000, 23);
  const auto cubic = lattice(14, 0.75);
  const auto grid = test::polar_balls_of_grid(48, 24);
  for (const auto* xyzr : {&blob, &loose, &cubic, &grid}) {
    const BallsView view = BallsView::from_doubles(xyzr->data(), xyzr->size() / 4);
    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      BuildOptions o;
      o.mode = mode;
      Context serial;
      Mesh reference;
      REQUIRE(build_mesh(serial, view, o, reference).ok());
      for (const int threads : {2, 0}) {
        TbbParallel tbb{threads};
        ParallelInsertionLog log;
        ContextHooks hooks;
        use_tbb(hooks, tbb);
        hooks.log = count_parallel_insertion;
        hooks.log_user = &log;
        Context context(hooks);
        Mesh mesh;
        REQUIRE(build_mesh(context, view, o, mesh).ok());
        CHECK(log.lines == 1);
        CHECK(same(mesh, reference));
      }
    }
  }
}

namespace {
struct ThreadCheck {
  std::thread::id caller = std::this_thread::get_id();
  int calls = 0, foreign = 0;
};
bool on_progress_thread(void* user, const char*, double) {
  auto* check = static_cast<ThreadCheck*>(user);
  ++check->calls;
  if (std::this_thread::get_id() != check->caller) ++check->foreign;
  return true;
}
}  // namespace

TEST_CASE("progress is reported from the calling thread only when threads run", "[runtime][build][threads][progress]") {
  const auto xyzr = test::random_blob(20000, 2);
  ThreadCheck check;
  TbbParallel tbb{2};
  ContextHooks hooks;
  hooks.progress = on_progress_thread;
  hooks.progress_user = &check;
  hooks.parallel_for = tbb_parallel_for;
  hooks.parallel_user = &tbb;
  Context context(hooks);
  Mesh mesh;
  const BallsView view = BallsView::from_doubles(xyzr.data(), 20000);
  REQUIRE(build_mesh(context, view, {}, mesh).ok());
  // The validator reports from inside its parallel sampling blocks: those reports made on
  // TBB's workers must not reach the callback.
  ValidationReport report;
  REQUIRE(validate_mesh(context, view, mesh, {}, report).ok());
  CHECK(check.calls > 10);
  CHECK(check.foreign == 0);
}

TEST_CASE("strided float input gives the same mesh as packed doubles", "[runtime][build][input]") {
  // Balls stored as {x, y, z, r, id} floats: stride 20 bytes.
  const std::vector<double> packed = {0, 0, 0, 1, 1.25, 0.5, 0, 0.75, 0.5, 1, 0.25, 0.5};
  std::vector<float> strided;
  for (std::size_t i = 0; i < packed.size(); i += 4)
    strided.insert(strided.end(), {float(packed[i]), float(packed[i + 1]), float(packed[i + 2]),
                                   float(packed[i + 3]), 42.0f});
  Context context;
  Mesh a, b;
  REQUIRE(build_mesh(context, BallsView::from_doubles(packed.data(), 3), {}, a).ok());
  REQUIRE(build_mesh(context, BallsView::from_floats(strided.data(), 3, 5 * sizeof(float)), {}, b).ok());
  CHECK(same(a, b));  // every value is exact in float
}

namespace {
struct ProgressLog {
  std::vector<std::string> stages;
  int calls_before_cancel = -1;
};
bool on_progress(void* user, const char* stage, double fraction) {
  auto* log = static_cast<ProgressLog*>(user);
  if (log->stages.empty() || log->stages.back() != stage) log->stages.push_back(stage);
  if (fraction < 0 || fraction > 1) return false;
  if (log->calls_before_cancel == 0) return false;
  if (log->calls_before_cancel > 0) --log->calls_before_cancel;
  return true;
}
}  // namespace

TEST_CASE("progress reports every stage in order", "[runtime][build][progress]") {
  const auto xyzr = test::random_blob(500, 1);
  ProgressLog log;
  ContextHooks hooks;
  hooks.progress = on_progress;
  hooks.progress_user = &log;
  Context context(hooks);
  Mesh mesh;
  REQUIRE(build_mesh(context, BallsView::from_doubles(xyzr.data(), 500), {}, mesh).ok());
  CHECK(log.stages == std::vector<std::string>{"triangulation", "classification", "patches", "cleanup"});
}

TEST_CASE("a progress callback returning false cancels the build", "[runtime][build][progress]") {
  const auto xyzr = test::random_blob(500, 1);
  for (int after : {0, 3, 10}) {
    ProgressLog log;
    log.calls_before_cancel = after;
    ContextHooks hooks;
    hooks.progress = on_progress;
    hooks.progress_user = &log;
    Context context(hooks);
    Mesh mesh;
    const Status s = build_mesh(context, BallsView::from_doubles(xyzr.data(), 500), {}, mesh);
    CHECK(s.code == StatusCode::Cancelled);
    CHECK(mesh.triangle_count() == 0);
  }
}

TEST_CASE("per-vertex and per-triangle balls name balls the points lie on", "[runtime][build][attributes]") {
  const std::vector<double> xyzr = {0, 0, 0, 1, 1.2, 0, 0, 1, 0.6, 1.0, 0, 1};
  Context context;
  Mesh mesh;
  REQUIRE(build_mesh(context, BallsView::from_doubles(xyzr.data(), 3), {}, mesh).ok());
  REQUIRE(mesh.vertex_balls.size() == 3 * mesh.vertex_count());
  REQUIRE(mesh.triangle_ball.size() == mesh.triangle_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t b = mesh.vertex_balls[3 * v + k];
      if (k == 0) REQUIRE(b != Mesh::no_ball);
      if (b == Mesh::no_ball) continue;
      const double dx = mesh.positions[3 * v] - xyzr[4 * b], dy = mesh.positions[3 * v + 1] - xyzr[4 * b + 1],
                   dz = mesh.positions[3 * v + 2] - xyzr[4 * b + 2];
      CHECK(std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - xyzr[4 * b + 3]) < 1e-8);
    }
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t b = mesh.triangle_ball[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[3 * t + k];
      const double dx = mesh.positions[3 * v] - xyzr[4 * b], dy = mesh.positions[3 * v + 1] - xyzr[4 * b + 1],
                   dz = mesh.positions[3 * v + 2] - xyzr[4 * b + 2];
      CHECK(std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - xyzr[4 * b + 3]) < 1e-8);
    }
  }
}

TEST_CASE("contexts building concurrently give the same meshes as one at a time", "[runtime][build][threads]") {
  std::vector<std::vector<double>> inputs;
  for (std::uint32_t k = 0; k < 4; ++k) inputs.push_back(test::random_blob(1500, 100 + k));
  std::vector<Mesh> serial(inputs.size()), parallel(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    Context c;
    REQUIRE(build_mesh(c, BallsView::from_doubles(inputs[k].data(), 1500), {}, serial[k]).ok());
  }
  std::vector<std::thread> threads;
  std::vector<int> ok(inputs.size(), 0);
  for (std::size_t k = 0; k < inputs.size(); ++k)
    threads.emplace_back([&, k] {
      Context c;
      ok[k] = build_mesh(c, BallsView::from_doubles(inputs[k].data(), 1500), {}, parallel[k]).ok();
    });
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    CHECK(ok[k] == 1);
    CHECK(same(serial[k], parallel[k]));
  }
}
