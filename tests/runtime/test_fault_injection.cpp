// SPDX-License-Identifier: GPL-3.0-or-later
// "No exception crosses the API", by fault injection: this test binary replaces the global
// operator new with one that throws std::bad_alloc at the Nth allocation after it is armed.
// Each public call runs once to count its allocations, then again with the failure placed
// at spread points of that count. A noexcept API that let the exception out would end the
// process (std::terminate); each call must instead return OutOfMemory (or succeed, when
// the failure was on a path it recovers from, with a result that checks out).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <thread>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/remesh.h>
#include <ballmesh/simplify.h>
#include <ballmesh/validate.h>

#include "configurations.h"
#include "random_blob.h"
#include "temp_dir.h"

namespace {
// Allocations left before the one that fails; negative: disarmed (or already failed).
std::atomic<long> g_countdown{-1};

void* allocate(std::size_t n) {
  if (g_countdown.load(std::memory_order_relaxed) >= 0 && g_countdown.fetch_sub(1) == 0) throw std::bad_alloc();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* allocate_aligned(std::size_t n, std::align_val_t a) {
  if (g_countdown.load(std::memory_order_relaxed) >= 0 && g_countdown.fetch_sub(1) == 0) throw std::bad_alloc();
  const std::size_t align = std::max(sizeof(void*), std::size_t(a));
  void* p = nullptr;
  if (posix_memalign(&p, align, n ? n : 1) == 0) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace ballmesh;

namespace {

// Runs `call` on a thread of its own with allocations counted from `countdown`, and returns
// its status; `consumed` gets how many allocations it made. (A fresh thread each time: CGAL
// keeps per-thread state that an interrupted insertion leaves behind, tested below.)
template <typename Call>
Status on_new_thread(Call call, long countdown, long* consumed = nullptr) {
  Status s;
  std::thread worker([&] {
    g_countdown = countdown;
    s = call();
    const long left = g_countdown.exchange(-1);
    if (consumed) *consumed = countdown - left;
  });
  worker.join();
  return s;
}

// Runs `call` unarmed to count its allocations, then with the failure at `points` places
// spread over them, each checked by `check(status)`.
template <typename Call, typename Check>
long inject(const char* what, Call call, Check check, int points = 150) {
  // Once first: what a process allocates only once (locales, lazily built tables) is not
  // part of the count.
  REQUIRE(on_new_thread(call, -1).ok());
  long total = 0;
  REQUIRE(on_new_thread(call, LONG_MAX / 2, &total).ok());
  REQUIRE(total > 0);
  for (int k = 0; k < points; ++k) {
    const long at = (total * k) / points + (k % 7);  // spread, not only round positions
    if (at >= total) continue;
    long consumed = 0;
    const Status s = on_new_thread(call, at, &consumed);
    INFO(what << ": allocation " << at << " of " << total << " failed -> " << s.message);
    CHECK(consumed == at + 1);  // the failure happened, in this call
    check(s);
  }
  return total;
}

std::vector<double> sample_balls() {
  for (const test::Configuration& c : test::core_configurations())
    if (c.name == "hollow shell of balls") return c.xyzr;
  return {};
}

}  // namespace

TEST_CASE("build_mesh returns OutOfMemory, never throws, when any allocation fails", "[runtime][faults]") {
  const std::vector<double> xyzr = sample_balls();
  REQUIRE(!xyzr.empty());
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    BuildOptions options;
    options.mode = mode;
    Mesh mesh;
    inject("build_mesh", [&] {
      Context context;
      return build_mesh(context, balls, options, mesh);
    }, [&](const Status& s) {
      if (s.ok()) CHECK(analyze_mesh_topology(mesh).closed_manifold());
      else CHECK((s.code == StatusCode::OutOfMemory && mesh.triangle_count() == 0));
    });
    Topology topology;
    inject("union_topology", [&] {
      Context context;
      return union_topology(context, balls, topology);
    }, [&](const Status& s) { CHECK((s.ok() || s.code == StatusCode::OutOfMemory)); });
  }
}

TEST_CASE("Remesher::update returns OutOfMemory, never throws, when any allocation fails", "[runtime][faults][remesh]") {
  // Two frames on one Remesher: the first builds its triangulation, the second moves it (a
  // blob jittered by 0.02% of a radius: cells repaired at the new places). An allocation that
  // fails in either gives OutOfMemory and an empty mesh; the call stops at the first failure
  // (a failure inside CGAL's insertion leaves the thread refusing triangulations).
  std::vector<double> first = test::random_blob(1000, 8), second = first;
  for (std::size_t i = 0; i < second.size(); i += 4) second[i] += 1e-4 * second[i + 3] * std::sin(double(i));
  Mesh mesh;
  RemeshStats reused;
  auto two_frames = [&] {
    Context context;
    Remesher remesher(context);
    const Status s = remesher.update(BallsView::from_doubles(first.data(), 1000), {}, mesh);
    if (!s.ok()) return s;
    return remesher.update(BallsView::from_doubles(second.data(), 1000), {}, mesh, nullptr, &reused);
  };
  inject("Remesher::update", two_frames, [&](const Status& s) {
    if (s.ok()) CHECK(analyze_mesh_topology(mesh).closed_manifold());
    else CHECK((s.code == StatusCode::OutOfMemory && mesh.triangle_count() == 0));
  });
  // Unarmed, the second frame keeps the triangulation: the failures above hit that path.
  REQUIRE(on_new_thread(two_frames, -1).ok());
  CHECK(reused.triangulation_reused);
  CHECK(reused.repaired_region_cells > 0);
}

TEST_CASE("Remesher::update returns OutOfMemory with groups moved and built when any allocation fails",
          "[runtime][faults][remesh]") {
  // Two blobs far apart, two groups: in the second frame one has moved rigidly (its mesh is
  // moved) and one ball of the other has moved on its own (that group is built).
  std::vector<double> first = test::random_blob(300, 8), other = test::random_blob(300, 9);
  for (std::size_t i = 0; i < other.size(); i += 4) other[i] += 100.0;
  first.insert(first.end(), other.begin(), other.end());
  std::vector<double> second = first;
  for (std::size_t i = 0; i < 4 * 300; i += 4) second[i + 1] += 0.5;
  second[4 * 450] += 0.01;
  Mesh mesh;
  RemeshStats reused;
  auto two_frames = [&] {
    Context context;
    Remesher remesher(context);
    const Status s = remesher.update(BallsView::from_doubles(first.data(), 600), {}, mesh);
    if (!s.ok()) return s;
    return remesher.update(BallsView::from_doubles(second.data(), 600), {}, mesh, nullptr, &reused);
  };
  inject("Remesher::update with groups", two_frames, [&](const Status& s) {
    if (s.ok()) CHECK(analyze_mesh_topology(mesh).closed_manifold());
    else CHECK((s.code == StatusCode::OutOfMemory && mesh.triangle_count() == 0));
  });
  REQUIRE(on_new_thread(two_frames, -1).ok());
  CHECK(reused.moved_groups == 1);
  CHECK(reused.built_groups == 1);
}

// The patch stage works in buffers its context keeps (issue 18: scratch reused from patch to
// patch and from build to build): a build again on the same context allocates only what it
// cannot keep. Most of that is CGAL's: each patch's constrained triangulation allocates its
// vertex and face blocks and frees them with itself (CGAL 5.5's TDS_2 takes no allocator).
// Before the reuse the same builds made 109 (tolerance) and 85 (paper) allocations per patch
// (a deque for every chord's constraint and every nesting pass, every buffer made afresh);
// now about 24. The bound is 30 per patch. (A tiled build's tiles share scratch the same
// way, from a pool the build empties before its join; their halos are tessellated in two
// tiles, so their count per owned patch is higher and not bounded here.)
TEST_CASE("a build again on its context allocates at most 30 times per patch", "[runtime][scratch]") {
  const std::vector<double> xyzr = test::loose_blob(3000, 3);
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    INFO("mode " << int(mode));
    BuildOptions options;
    options.mode = mode;
    Context context;
    Mesh mesh;
    BuildStats stats;
    long first = 0, again = 0;
    REQUIRE(on_new_thread([&] { return build_mesh(context, balls, options, mesh, &stats); }, LONG_MAX / 2, &first).ok());
    REQUIRE(on_new_thread([&] { return build_mesh(context, balls, options, mesh, &stats); }, LONG_MAX / 2, &again).ok());
    REQUIRE(stats.patches > 1000);
    INFO("allocations: first build " << first << ", again " << again << ", patches " << stats.patches);
    CHECK(again <= 30L * long(stats.patches));
  }
}

TEST_CASE("validate_mesh, the importers and the glTF writer return OutOfMemory when any allocation fails", "[runtime][faults]") {
  const std::vector<double> xyzr = sample_balls();
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Mesh mesh;
  {
    Context context;
    REQUIRE(build_mesh(context, balls, {}, mesh).ok());
  }
  ValidationOptions vo;
  vo.rays = vo.parity_lines = vo.inside_points = vo.surface_samples = 500;
  ValidationReport report;
  inject("validate_mesh", [&] {
    Context context;
    return validate_mesh(context, balls, mesh, vo, report);
  }, [&](const Status& s) { CHECK((s.ok() || s.code == StatusCode::OutOfMemory)); }, 80);

  std::string text;
  for (std::size_t i = 0; i < xyzr.size(); i += 4)
    text += std::to_string(xyzr[i]) + " " + std::to_string(xyzr[i + 1]) + " " + std::to_string(xyzr[i + 2]) + " " +
            std::to_string(xyzr[i + 3]) + "\n";
  Balls read;
  inject("import_balls", [&] { return importers::import_balls(text, "balls.xyzr", {}, read); },
         [&](const Status& s) { CHECK((s.ok() || s.code == StatusCode::OutOfMemory)); });

  const std::string dir = test::TempDirs::make("faults");
  REQUIRE(!dir.empty());
  const std::string path = dir + "/mesh.glb";
  exporters::GltfOptions go;
  go.binary = true;
  for (const exporters::Encoding e : {exporters::Encoding::Float, exporters::Encoding::Draco, exporters::Encoding::Meshopt}) {
    go.encoding = e;
    inject("write_gltf", [&] { return exporters::write_gltf(path, mesh, balls, go); },
           [&](const Status& s) { CHECK((s.ok() || s.code == StatusCode::OutOfMemory)); }, 80);
  }
  // The file written last must still be a whole GLB that reads back.
  Mesh back;
  CHECK(importers::import_mesh_file(path, back).ok());
  inject("import_mesh_file", [&] { return importers::import_mesh_file(path, back); },
         [&](const Status& s) { CHECK((s.ok() || s.code == StatusCode::OutOfMemory)); });
}

TEST_CASE("simplify_within_union returns OutOfMemory and an empty mesh when any allocation fails", "[runtime][faults]") {
  const std::vector<double> xyzr = sample_balls();
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Mesh mesh;
  BuildStats stats;
  {
    Context context;
    BuildOptions coarse;  // a small mesh: every failure point runs a whole simplification
    coarse.relative_tolerance = 2e-2;
    REQUIRE(build_mesh(context, balls, coarse, mesh, &stats).ok());
  }
  SimplifyOptions so;
  so.max_error = 2 * stats.tolerance_used;
  Mesh out;
  inject("simplify_within_union", [&] {
    Context context;
    return simplify_within_union(context, balls, mesh, so, out);
  }, [&](const Status& s) {
    if (s.ok()) CHECK(analyze_mesh_topology(out).closed_manifold());
    else CHECK((s.code == StatusCode::OutOfMemory && out.triangle_count() == 0));
  }, 80);
}

TEST_CASE("after an out-of-memory inside CGAL's triangulation a thread's later builds fail loudly, others build", "[runtime][faults]") {
  // CGAL 5.5 leaves a per-thread insertion table filled when an insertion throws; a later
  // insertion on that thread failed a CGAL assertion ("unexpected error") or could link cells
  // wrongly. The library refuses such a thread's triangulations with a message saying why.
  // Every allocation of union_topology (the triangulation without the patches) fails once,
  // each on a thread of its own that then asks again.
  const std::vector<double> xyzr = sample_balls();
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Topology topology;
  auto topo = [&] {
    Context context;
    return union_topology(context, balls, topology);
  };
  REQUIRE(on_new_thread(topo, -1).ok());
  long total = 0;
  REQUIRE(on_new_thread(topo, LONG_MAX / 2, &total).ok());
  int refused = 0;
  for (long at = 0; at < total; ++at) {
    Status first, second;
    Mesh mesh;
    std::thread worker([&] {
      g_countdown = at;
      first = topo();
      g_countdown = -1;
      Context context;
      second = build_mesh(context, balls, {}, mesh);
    });
    worker.join();
    INFO("allocation " << at << " failed -> " << first.message << "; then -> " << second.message);
    // (A failure in a per-thread lazy initialisation that recovers leaves the call whole.)
    CHECK((first.ok() || first.code == StatusCode::OutOfMemory));
    if (second.ok()) {
      CHECK(analyze_mesh_topology(mesh).closed_manifold());
    } else {
      CHECK(second.code == StatusCode::Internal);
      CHECK(second.message.find("another thread") != std::string::npos);
      ++refused;
    }
  }
  CHECK(refused > 0);  // some failures did land inside an insertion
  Mesh fresh;
  CHECK(on_new_thread([&] {
    Context context;
    return build_mesh(context, balls, {}, fresh);
  }, -1).ok());
}
