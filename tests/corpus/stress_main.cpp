// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh_stress: a seeded generator of small adversarial unions (lattices of equal balls,
// near-tangent pairs, copies 1e-12 apart, deep nesting, radii from 1e-6 to 1, centres on a
// plane but one, balls through cospherical points), each built in both modes and checked
// by tests/support's independent union checks (closed, manifold, oriented, the complex's
// topology, vertices on the boundary, no sliver) and, in tolerance mode, by distances
// found by brute force: every ball's exposed lattice points to the nearest triangle, every
// triangle's centre to the union (exact outside, a lower bound inside).
//
//   ballmesh_stress [--cases N] [--seed S] [--tolerance REL] [--verbose] [--dump]
//
// Prints each failure with its seed and kind (rerun it alone with --seed S --cases 1, its
// balls with --dump), then "stress: N passed, M failed, K known failures"; exits 1 on a
// failure. --known FILE lists "seed N mode" lines that fail today: reported as KNOWN, they
// do not fail the run (FIXED when one passes: take it off the list).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <ballmesh/build.h>

#include "union_checks.h"

using namespace ballmesh;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Both sides of the distance by brute force (small unions only); empty when within tau.
std::string brute_force_distances(const std::vector<double>& xyzr, const Mesh& mesh, double tau) {
  const std::size_t n = xyzr.size() / 4, nt = mesh.triangle_count();
  auto signed_distance = [&](const double p[3]) {
    double best = HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i) {
      const double* b = &xyzr[4 * i];
      best = std::min(best, std::sqrt((p[0] - b[0]) * (p[0] - b[0]) + (p[1] - b[1]) * (p[1] - b[1]) +
                                      (p[2] - b[2]) * (p[2] - b[2])) - b[3]);
    }
    return best;
  };
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    double c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = (mesh.positions[3 * f[0] + k] + mesh.positions[3 * f[1] + k] + mesh.positions[3 * f[2] + k]) / 3;
    const double d = std::fabs(signed_distance(c));
    if (d > tau) return "triangle " + std::to_string(t) + " centre " + std::to_string(d) + " from the union";
  }
  constexpr int kProbes = 32;
  for (std::size_t i = 0; i < n; ++i) {
    const double* b = &xyzr[4 * i];
    for (int k = 0; k < kProbes; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / kProbes, s = std::sqrt(1 - z * z), phi = 2.399963229728653 * k;
      const double q[3] = {b[0] + b[3] * s * std::cos(phi), b[1] + b[3] * s * std::sin(phi), b[2] + b[3] * z};
      bool covered = false;
      for (std::size_t j = 0; j < n && !covered; ++j) {
        const double* o = &xyzr[4 * j];
        covered = j != i && std::sqrt((q[0] - o[0]) * (q[0] - o[0]) + (q[1] - o[1]) * (q[1] - o[1]) +
                                      (q[2] - o[2]) * (q[2] - o[2])) < o[3] * (1 - 1e-9);
      }
      if (covered) continue;
      double best = HUGE_VAL;
      for (std::size_t t = 0; t < nt && best > tau; ++t) {
        const std::uint32_t* f = &mesh.triangles[3 * t];
        best = std::min(best, test::point_triangle_distance(q, &mesh.positions[3 * f[0]], &mesh.positions[3 * f[1]],
                                                   &mesh.positions[3 * f[2]]));
      }
      if (best > tau) return "ball " + std::to_string(i) + "'s exposed point " + std::to_string(best) + " from the mesh";
    }
  }
  return {};
}

struct Generated {
  const char* kind;
  std::vector<double> xyzr;
};

Generated generate(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  // push_back, not insert of a list: GCC 12 warns falsely (-Wstringop-overflow) on the insert
  // once inlined here.
  auto ball = [](std::vector<double>& v, double x, double y, double z, double r) {
    v.push_back(x);
    v.push_back(y);
    v.push_back(z);
    v.push_back(r);
  };
  Generated g{"", {}};
  switch (seed % 7) {
    case 0: {  // a lattice of equal balls, spacing around the contact distance
      g.kind = "lattice";
      const int k = 2 + int(u(rng) * 2);
      const double r = 1.0, s = 2.0 * r * (0.8 + 0.25 * u(rng));
      for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
          for (int z = 0; z < k; ++z) ball(g.xyzr, x * s, y * s, z * s, r);
      break;
    }
    case 1: {  // near-tangent pairs and triples
      g.kind = "near-tangent";
      const double r1 = 0.5 + u(rng), r2 = 0.5 + u(rng);
      const double gap = (u(rng) < 0.5 ? -1 : 1) * std::pow(10.0, -12 + 9 * u(rng));
      ball(g.xyzr, 0, 0, 0, r1);
      ball(g.xyzr, r1 + r2 + gap, 0, 0, r2);
      if (u(rng) < 0.5) ball(g.xyzr, 0.5 * (r1 + r2), r1 + gap * 0.5, 0, 0.5 * r2);
      break;
    }
    case 2: {  // copies 1e-12 apart, and exact copies
      g.kind = "copies";
      const int n = 2 + int(u(rng) * 4);
      for (int i = 0; i < n; ++i) {
        const double x = u(rng) * 2, y = u(rng) * 2, z = u(rng) * 2, r = 0.8 + 0.4 * u(rng);
        ball(g.xyzr, x, y, z, r);
        ball(g.xyzr, x + 1e-12 * u(rng), y, z - 1e-12 * u(rng), r * (1 + 1e-12 * u(rng)));
        if (u(rng) < 0.3) ball(g.xyzr, x, y, z, r);
      }
      break;
    }
    case 3: {  // deep nesting: each ball mostly inside the previous one, poking out
      g.kind = "nesting";
      double x = 0, r = 1;
      const int depth = 3 + int(u(rng) * 6);
      ball(g.xyzr, 0, 0, 0, 1);
      for (int i = 0; i < depth; ++i) {
        const double rr = r * (0.3 + 0.6 * u(rng));
        x += (r - rr) * (0.9 + 0.2 * u(rng));  // internally near-tangent, in or out
        r = rr;
        ball(g.xyzr, x, 0.01 * u(rng), 0, r);
      }
      break;
    }
    case 4: {  // radii from 1e-6 to 1
      g.kind = "radii 1e-6..1";
      const int n = 3 + int(u(rng) * 8);
      for (int i = 0; i < n; ++i) {
        const double r = std::pow(10.0, -6 * u(rng));
        ball(g.xyzr, u(rng) * 1.5, u(rng) * 1.5, u(rng) * 1.5, r);
      }
      break;
    }
    case 5: {  // all centres on a plane but one
      g.kind = "plane but one";
      const int n = 3 + int(u(rng) * 8);
      for (int i = 0; i < n; ++i) ball(g.xyzr, u(rng) * 3, u(rng) * 3, 0, 0.6 + 0.6 * u(rng));
      ball(g.xyzr, 1.5, 1.5, (u(rng) - 0.5) * 2, 0.5 + u(rng));
      break;
    }
    default: {  // equal balls centred on cospherical points: many spheres through a point
      g.kind = "cospherical";
      const int n = 4 + int(u(rng) * 8);
      const double R = 1.0, r = 0.4 + 0.8 * u(rng);
      for (int i = 0; i < n; ++i) {
        const double z = 2 * u(rng) - 1, phi = 2 * kPi * u(rng), s = std::sqrt(1 - z * z);
        ball(g.xyzr, R * s * std::cos(phi), R * s * std::sin(phi), R * z, r);
      }
      // A ball at the centre that nearly reaches the others' inner sides.
      if (u(rng) < 0.5 && r < R) ball(g.xyzr, 0, 0, 0, R - r + 1e-3 * u(rng));
      break;
    }
  }
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t first = 1, cases = 10000;
  double tolerance = 1e-2;  // relative: small unions, coarse enough for 10,000 cases a minute
  bool verbose = false, dump = false;  // --dump: print each case's balls as xyzr
  std::set<std::string> known;         // "seed N mode" of the cases that fail today
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--cases" && a + 1 < argc) cases = std::stoull(argv[++a]);
    else if (arg == "--seed" && a + 1 < argc) first = std::stoull(argv[++a]);
    else if (arg == "--tolerance" && a + 1 < argc) tolerance = std::stod(argv[++a]);
    else if (arg == "--verbose") verbose = true;
    else if (arg == "--dump") dump = true;
    else if (arg == "--known" && a + 1 < argc) {
      std::ifstream in(argv[++a]);
      if (!in) {
        std::fprintf(stderr, "ballmesh_stress: cannot read the known failures\n");
        return 2;
      }
      for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') known.insert(line.substr(0, line.find(" #")));
    }
    else {
      std::fprintf(stderr, "ballmesh_stress: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  Context context;
  std::uint64_t passed = 0, failed = 0, known_failed = 0;
  for (std::uint64_t seed = first; seed < first + cases; ++seed) {
    const Generated g = generate(seed);
    if (dump)
      for (std::size_t i = 0; i < g.xyzr.size(); i += 4)
        std::printf("%.17g %.17g %.17g %.17g\n", g.xyzr[i], g.xyzr[i + 1], g.xyzr[i + 2], g.xyzr[i + 3]);    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      BuildOptions o;
      o.mode = mode;
      o.relative_tolerance = tolerance;
      Mesh mesh;
      BuildStats stats;
      const Status s = build_mesh(context, BallsView::from_doubles(g.xyzr.data(), g.xyzr.size() / 4), o, mesh, &stats);
      std::string why;
      const std::string code = status_code_name(s.code);
      if (!s.ok()) why = "build: " + (s.message.rfind(code, 0) == 0 ? s.message : code + ": " + s.message);
      else {
        why = test::check_union_mesh(g.xyzr, mesh, stats, 0.0, false);
        // Within the tolerance both ways; the far side of a filled void or a merged cluster
        // is within the merge scale, well inside it.
        if (why.empty() && mode == MeshMode::Tolerance) why = brute_force_distances(g.xyzr, mesh, stats.tolerance_used);
      }
      const char* m = mode == MeshMode::Paper ? "paper" : "tolerance";
      const bool is_known = known.count("seed " + std::to_string(seed) + " " + m) != 0;
      if (why.empty()) {
        ++passed;
        if (verbose || is_known)
          std::printf("%s seed %llu %s %s\n", is_known ? "FIXED" : "ok   ", (unsigned long long)seed, g.kind, m);
      } else {
        (is_known ? known_failed : failed) += 1;
        std::printf("%s  seed %llu %s %s (%zu balls): %s\n", is_known ? "KNOWN" : "FAIL", (unsigned long long)seed,
                    g.kind, m, g.xyzr.size() / 4, why.c_str());
      }
    }
  }
  std::printf("stress: %llu passed, %llu failed, %llu known failures\n", (unsigned long long)passed,
              (unsigned long long)failed, (unsigned long long)known_failed);
  return failed ? 1 : 0;
}
