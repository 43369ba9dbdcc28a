// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh's --meshopt files against gltfpack (meshoptimizer's optimiser, npm) on the same
// meshes, in one run, each measured by ballmesh's validator against the union.
//
//   bench_gltfpack GLTFPACK [--data DIR] [--blobs N,N,...] [--json FILE]
//
// Per input (the bundled sample, random blobs, default 10000,100000, and three shared files
// under DIR, default ../shared/data), the mesh at the default tolerance is written as
//   float        ballmesh's float GLB (the input of gltfpack), in render order
//   gltfpack-cc  `GLTFPACK -i float.glb -o out.glb -cc` (14-bit positions, 8-bit normals,
//                EXT_meshopt_compression)
//   meshopt      ballmesh's --meshopt at its default error budget (a tenth of the tolerance)
//   meshopt@gp   ballmesh's --meshopt with --max-position-error set to gltfpack's own bound
//                (√3/2 of its grid step, from its node scale), so the two are at equal
//                position error; then (meshopt@gp-Kq) K quarter bits finer, until ballmesh's
//                measured two-sided error is no larger than gltfpack's, or, where it is
//                already, (meshopt@gp+Kq) K quarter bits coarser while it stays so
//   meshopt=err  the smallest of the meshopt files whose two-sided error is no larger than
//                gltfpack's and which the validator passes: the comparison
// and each file is read back through ballmesh's importer (which decodes meshopt) and checked
// by validate_mesh at its default settings: bytes, triangles, closed manifold, the two-sided
// distance (mesh to union, union to mesh), and whether the validator passes it. ACMR and ATVR
// (FIFO cache of 16) of the stored order, from the exporter's report, before and after.
// Then levels of detail at 4e-3 and 1.6e-2 of the diagonal on the sample, the bunny and the
// hand: the mesh at the tolerance, the simplified level --lod writes (with the time it took
// from the build at half the tolerance), and gltfpack's simplifier on the finest mesh at
// the tolerance, halved until its measured two-sided error is no larger than the simplified
// level's.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/simplify.h>
#include <ballmesh/validate.h>

#include <nlohmann/json.hpp>

#include "random_blob.h"

namespace {

using namespace ballmesh;

struct Row {
  std::string input, method;
  std::size_t bytes = 0, triangles = 0;
  bool manifold = false, passed = false;
  double mesh_to_union = 0, union_to_mesh = 0, position_bound = 0;
};

std::size_t file_size(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? std::size_t(st.st_size) : 0;
}

// gltfpack's position bound: its node scale is the grid step (integer positions).
double gltfpack_bound(const std::string& glb) {
  std::ifstream in(glb, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(b.substr(20, n));
  double step = 0;
  for (const auto& node : doc["nodes"])
    if (node.contains("scale")) step = std::max(step, node["scale"][0].get<double>());
  return std::sqrt(3.0) / 2 * step;
}

Row measure(const std::string& input, const std::string& method, const std::string& file, const BallsView& balls,
            double tolerance, double position_bound) {
  Row r{input, method};
  r.position_bound = position_bound;
  r.bytes = file_size(file);
  Mesh m;
  if (Status s = importers::import_mesh_file(file, m); !s.ok()) {
    std::printf("  %s: cannot read back: %s\n", method.c_str(), s.message.c_str());
    return r;
  }
  r.triangles = m.triangle_count();
  Context context;
  ValidationOptions o;
  o.max_error = tolerance + position_bound;  // as `ballmesh validate` reads a ballmesh file
  ValidationReport v;
  if (Status s = validate_mesh(context, balls, m, o, v); !s.ok()) return r;
  r.manifold = v.closed_manifold;
  r.passed = v.passed;
  r.mesh_to_union = v.mesh_to_union_max;
  r.union_to_mesh = v.union_to_mesh_max;
  return r;
}

void run(const std::string& name, const std::vector<double>& xyzr, const std::string& gltfpack,
         const std::string& dir, std::vector<Row>& rows) {
  Context context;
  Mesh mesh;
  BuildStats stats;
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  if (Status s = build_mesh(context, balls, {}, mesh, &stats); !s.ok()) {
    std::printf("%s: build failed: %s\n", name.c_str(), s.message.c_str());
    return;
  }
  const double tol = stats.tolerance_used;
  std::printf("\n%s: %zu balls, %zu triangles, tolerance %.4g\n", name.c_str(), xyzr.size() / 4, mesh.triangle_count(), tol);
  auto write = [&](const std::string& file, exporters::Encoding e, double max_error, exporters::GltfReport& rep) {
    exporters::GltfOptions o;
    o.encoding = e;
    o.max_position_error = max_error;
    o.tolerance = tol;
    const Status s = exporters::write_gltf(file, mesh, balls, o, &rep);
    if (!s.ok()) std::printf("  %s: %s\n", file.c_str(), s.message.c_str());
    return s.ok();
  };
  exporters::GltfReport fr, mr;
  const std::string flt = dir + "/float.glb", gp = dir + "/gltfpack.glb", mo = dir + "/meshopt.glb";
  if (!write(flt, exporters::Encoding::Float, 0.1 * tol, fr)) return;
  const std::string cmd = gltfpack + " -i " + flt + " -o " + gp + " -cc > /dev/null 2>&1";
  std::remove(gp.c_str());
  const bool have_gp = std::system(cmd.c_str()) == 0 && file_size(gp) > 0;
  if (!have_gp) std::printf("  gltfpack failed: %s\n", cmd.c_str());
  const std::size_t first = rows.size();
  rows.push_back(measure(name, "float", flt, balls, tol, fr.position_error_bound));
  if (write(mo, exporters::Encoding::Meshopt, 0.1 * tol, mr)) {
    std::printf("  order: ACMR %.3f -> %.3f, ATVR %.3f -> %.3f (cache order, float); ACMR %.3f, ATVR %.3f (strip order, "
                "meshopt)\n",
                fr.order.before.acmr, fr.order.after.acmr, fr.order.before.atvr, fr.order.after.atvr,
                mr.order.after.acmr, mr.order.after.atvr);
    rows.push_back(measure(name, "meshopt", mo, balls, tol, mr.position_error_bound));
  }
  if (have_gp) {
    rows.push_back(measure(name, "gltfpack-cc", gp, balls, tol, gltfpack_bound(gp)));
    const Row theirs = rows.back();
    const double their_error = std::max(theirs.mesh_to_union, theirs.union_to_mesh);
    // ballmesh at gltfpack's position bound; then at budgets a quarter bit smaller each until
    // its measured two-sided error is no larger than gltfpack's, or, where it already is, a
    // quarter bit larger each while it stays so (at most 8 steps either way). The smallest
    // file at no larger an error, the default's included, is the comparison.
    const double quarter_bit = 1.189207115002721;  // 2^(1/4)
    bool have_best = false;
    std::size_t best_index = 0;
    auto consider = [&](std::size_t index) {
      const Row& r = rows[index];
      if (std::max(r.mesh_to_union, r.union_to_mesh) <= their_error && r.passed &&
          (!have_best || r.bytes < rows[best_index].bytes)) {
        have_best = true;
        best_index = index;
      }
    };
    for (std::size_t i = first; i < rows.size(); ++i)
      if (rows[i].method == "meshopt") consider(i);  // the default budget's file
    auto try_budget = [&](double budget, const std::string& label) {
      exporters::GltfReport gr;
      const std::string file = dir + "/meshopt-budget.glb";
      if (!write(file, exporters::Encoding::Meshopt, budget, gr)) return false;
      Row r = measure(name, label, file, balls, tol, gr.position_error_bound);
      std::remove(file.c_str());
      // The same file as the step before (float positions where int16 cannot hold the mesh):
      // a further step says nothing new.
      if (rows.back().bytes == r.bytes && rows.back().position_bound == r.position_bound) return false;
      rows.push_back(r);
      consider(rows.size() - 1);
      return std::max(r.mesh_to_union, r.union_to_mesh) <= their_error;
    };
    const bool at_gp = try_budget(theirs.position_bound, "meshopt@gp");
    double budget = theirs.position_bound;
    for (int step = 1; step <= 8; ++step) {
      budget = at_gp ? budget * quarter_bit : budget / quarter_bit;
      const std::string label = "meshopt@gp" + std::string(at_gp ? "+" : "-") + std::to_string(step) + "q";
      // Coarser: stop once too coarse. Finer: stop once fine enough, or when the file did not
      // change (float positions, nothing finer to try).
      if (try_budget(budget, label) != at_gp || rows.back().method != label) break;
    }
    if (have_best) {
      Row r = rows[best_index];
      r.method = "meshopt=err (" + r.method + ")";
      rows.push_back(r);
    }
  }
  for (std::size_t i = first; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf("  %-15s %10zu B %8zu tri  %-12s two-sided %.5g (mesh->union %.5g, union->mesh %.5g)  position "
                "bound %.3g  %s\n",
                r.method.c_str(), r.bytes, r.triangles, r.manifold ? "manifold" : "NOT manifold",
                std::max(r.mesh_to_union, r.union_to_mesh), r.mesh_to_union, r.union_to_mesh, r.position_bound,
                r.passed ? "passed" : "FAILED");
  }
}

// Levels of detail: ballmesh's level at a coarser tolerance (the mesh of the union at it, and
// the mesh at half of it simplified against the union, as --lod writes) against gltfpack's
// simplifier on the finest mesh (`-si 0.01 -se E -noq`: as few triangles
// as it can within E of the mesh's extent, E = the level's tolerance over that extent).
void lod_compare(const std::string& name, const std::vector<double>& xyzr, const std::string& gltfpack,
                 const std::string& dir, std::vector<Row>& rows) {
  Context context;
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Mesh finest;
  BuildStats fs;
  if (!build_mesh(context, balls, {}, finest, &fs).ok()) return;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t v = 0; v < finest.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], finest.positions[3 * v + std::size_t(k)]);
      hi[k] = std::max(hi[k], finest.positions[3 * v + std::size_t(k)]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const std::string flt = dir + "/lod-float.glb", gp = dir + "/lod-gltfpack.glb", level = dir + "/lod-level.glb";
  exporters::GltfOptions o;
  if (!exporters::write_gltf(flt, finest, balls, o).ok()) return;
  std::printf("\n%s: LOD levels against gltfpack -si (finest: %zu triangles)\n", name.c_str(), finest.triangle_count());
  for (const double rel : {4e-3, 1.6e-2}) {
    const std::string label = "lod " + std::string(rel == 4e-3 ? "4e-3" : "1.6e-2");
    // The mesh at the level's tolerance (--lod-no-simplify), then what --lod writes: the mesh
    // at half of it simplified against the union down to it.
    BuildOptions b;
    b.relative_tolerance = rel;
    Mesh mesh;
    BuildStats stats;
    if (!build_mesh(context, balls, b, mesh, &stats).ok()) continue;
    if (!exporters::write_gltf(level, mesh, balls, o).ok()) continue;
    const Row plain = measure(name, label + " ballmesh at tolerance", level, balls, stats.tolerance_used, 0);
    rows.push_back(plain);
    std::printf("  %-30s %8zu tri  %-12s two-sided %.5g  %s\n", plain.method.c_str(), plain.triangles,
                plain.manifold ? "manifold" : "NOT manifold", std::max(plain.mesh_to_union, plain.union_to_mesh),
                plain.passed ? "passed" : "FAILED");
    b.relative_tolerance = rel / 2;
    Mesh finer, simplified;
    BuildStats finer_stats;
    SimplifyOptions so;
    so.max_error = stats.tolerance_used;
    const auto t0 = std::chrono::steady_clock::now();
    if (!build_mesh(context, balls, b, finer, &finer_stats).ok() ||
        !simplify_within_union(context, balls, finer, so, simplified).ok() ||
        !exporters::write_gltf(level, simplified, balls, o).ok())
      continue;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Row ours = measure(name, label + " ballmesh simplified", level, balls, stats.tolerance_used, 0);
    rows.push_back(ours);
    const double our_error = std::max(ours.mesh_to_union, ours.union_to_mesh);
    std::printf("  %-30s %8zu tri  %-12s two-sided %.5g  %s  (from %zu, %.2f s)\n", ours.method.c_str(), ours.triangles,
                ours.manifold ? "manifold" : "NOT manifold", our_error, ours.passed ? "passed" : "FAILED",
                finer.triangle_count(), seconds);
    // gltfpack at E, then at E/2, E/4, ... until its measured error is no larger than ours
    // (at most 8 halvings).
    double target = stats.tolerance_used / extent;
    for (int step = 0; step < 9; ++step, target *= 0.5) {
      char e[64];
      std::snprintf(e, sizeof e, "%.6g", target);
      const std::string cmd = gltfpack + " -i " + flt + " -o " + gp + " -si 0.01 -se " + e + " -noq > /dev/null 2>&1";
      std::remove(gp.c_str());
      if (std::system(cmd.c_str()) != 0 || file_size(gp) == 0) break;
      Row theirs = measure(name, label + " gltfpack -se " + e, gp, balls, stats.tolerance_used, 0);
      rows.push_back(theirs);
      const double their_error = std::max(theirs.mesh_to_union, theirs.union_to_mesh);
      std::printf("  %-30s %8zu tri  %-12s two-sided %.5g  %s\n", theirs.method.c_str(), theirs.triangles,
                  theirs.manifold ? "manifold" : "NOT manifold", their_error, theirs.passed ? "passed" : "FAILED");
      if (their_error <= our_error) break;
    }
  }
  for (const std::string& f : {flt, gp, level}) std::remove(f.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_gltfpack GLTFPACK [--data DIR] [--blobs N,N,...] [--json FILE]\n");
    return 1;
  }
  const std::string gltfpack = argv[1];
  std::string data = std::string(BALLMESH_SOURCE_DIR) + "/../shared/data", json_out;
  std::vector<std::size_t> blobs = {10000, 100000};
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--data") data = v;
    else if (a == "--json") json_out = v;
    else if (a == "--blobs") {
      blobs.clear();
      std::stringstream ss(v);
      for (std::string t; std::getline(ss, t, ',');) blobs.push_back(std::stoul(t));
    }
  }
  char tmpl[] = "/tmp/ballmesh-gltfpack-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  std::vector<Row> rows;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"ubiquitin (sample)", std::string(BALLMESH_SOURCE_DIR) + "/samples/data/ubiquitin.xyzr"},
      {"molecules/apbs-1a63.pqr", data + "/molecules/apbs-1a63.pqr"},
      {"sph/bunny-1500.sph", data + "/sph/bunny-1500.sph"},
      {"ma/camilaceles-hand-qmat-1000.ma", data + "/ma/camilaceles-hand-qmat-1000.ma"}};
  for (std::size_t i = 0; i < files.size(); ++i) {
    Balls b;
    if (!importers::import_balls_file(files[i].second, {}, b).ok()) {
      std::printf("%s: cannot read\n", files[i].second.c_str());
      continue;
    }
    run(files[i].first, b.xyzr, gltfpack, dir, rows);
    if (i != 1) lod_compare(files[i].first, b.xyzr, gltfpack, dir, rows);
    if (i == 0)
      for (const std::size_t n : blobs) run("blob " + std::to_string(n), test::random_blob(n, n), gltfpack, dir, rows);
  }
  for (const char* f : {"/float.glb", "/gltfpack.glb", "/meshopt.glb"}) std::remove((dir + f).c_str());
  rmdir(dir.c_str());
  if (!json_out.empty()) {
    nlohmann::json j = nlohmann::json::array();
    for (const Row& r : rows)
      j.push_back({{"input", r.input}, {"method", r.method}, {"bytes", r.bytes}, {"triangles", r.triangles},
                   {"closed_manifold", r.manifold}, {"validator_passed", r.passed}, {"mesh_to_union", r.mesh_to_union},
                   {"union_to_mesh", r.union_to_mesh}, {"position_bound", r.position_bound}});
    std::ofstream(json_out) << j.dump(1) << "\n";
  }
  return 0;
}
