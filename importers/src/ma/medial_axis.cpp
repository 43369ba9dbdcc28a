// SPDX-License-Identifier: GPL-3.0-or-later
// Q-MAT medial meshes (.ma; Li et al., ACM TOG 35(1), 2015): "nv ne nf", then "v x y z r",
// "e i j" and "f i j k" records (0-based; '#' comments). The vertex balls by default; with a
// spacing, also balls interpolated along the edges (medial cones) and across the faces
// (medial slabs), centre and radius linear, so the union approximates the shape the medial
// mesh stands for (the model of Sphere-Meshes, Thiery et al. 2013).
#include <algorithm>
#include <cmath>
#include <array>
#include <string>
#include <vector>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_medial_axis(const Source& src, Balls& out, ImportReport& report) {
  const MedialAxisOptions& o = src.options.medial_axis;
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing))
    throw ParseFailure{src.name + ": the interpolation spacing must be a finite value >= 0"};
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  std::string_view line;
  std::size_t nv = 0, ne = 0, nf = 0;
  bool header = false;
  std::vector<std::array<std::size_t, 3>> faces;
  std::vector<std::array<std::size_t, 2>> edges;
  std::size_t v_seen = 0;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto f = split(t);
    if (!header) {
      if (f.size() != 3 || !to_size(f[0], nv) || !to_size(f[1], ne) || !to_size(f[2], nf))
        lines.fail("expected the header 'nv ne nf' (three counts)");
      // Each record is a line of at least 6 bytes.
      if (nv + ne + nf > src.bytes.size() / 6 + 1 || nv > src.bytes.size() || ne > src.bytes.size() ||
          nf > src.bytes.size())
        lines.fail("the header counts more records than the file can hold");
      header = true;
      continue;
    }
    if (f[0] == "v") {
      if (f.size() < 5) lines.fail("expected 'v x y z r'");
      if (v_seen == nv) lines.fail("more 'v' records than the header's " + std::to_string(nv));
      double b[4];
      for (int k = 0; k < 4; ++k)
        if (!to_double(f[std::size_t(k) + 1], b[k])) lines.fail("expected 'v x y z r'");
      add_ball(out, b, lines);
      ++v_seen;
    } else if (f[0] == "e" || f[0] == "f") {
      const std::size_t n = f[0] == "e" ? 2 : 3;
      if (f.size() < n + 1) lines.fail(n == 2 ? "expected 'e i j'" : "expected 'f i j k'");
      std::array<std::size_t, 3> idx{0, 0, 0};
      for (std::size_t k = 0; k < n; ++k)
        if (!to_size(f[k + 1], idx[k]) || idx[k] >= nv)
          lines.fail("expected vertex indices below " + std::to_string(nv));
      if (n == 2) {
        if (edges.size() == ne) lines.fail("more 'e' records than the header's " + std::to_string(ne));
        edges.push_back({idx[0], idx[1]});
      } else {
        if (faces.size() == nf) lines.fail("more 'f' records than the header's " + std::to_string(nf));
        faces.push_back(idx);
      }
    } else {
      lines.fail("expected a 'v', 'e' or 'f' record");
    }
  }
  if (!header) throw ParseFailure{src.name + ": no 'nv ne nf' header"};
  if (v_seen != nv)
    throw ParseFailure{src.name + ": the header declares " + std::to_string(nv) +
                       " vertices but the file has " + std::to_string(v_seen)};
  if (edges.size() != ne || faces.size() != nf)
    report.notes.push_back("the header declares " + std::to_string(ne) + " edges and " +
                           std::to_string(nf) + " faces; the file has " +
                           std::to_string(edges.size()) + " and " + std::to_string(faces.size()));
  if (o.spacing == 0) return;

  // Interpolated balls. A face's edges are covered by the edge sampling when they are listed
  // as edges; a face alone (a slab with no explicit edges) samples its boundary too.
  const std::vector<double> v = out.xyzr;
  auto ball = [&](std::size_t i) { return &v[4 * i]; };
  std::size_t added = 0;
  auto emit = [&](const double* a, const double* b, const double* c, double u, double w) {
    double x[4];
    for (int k = 0; k < 4; ++k) x[k] = (1 - u - w) * a[k] + u * b[k] + w * c[k];
    if (!(x[3] > 0)) return;
    if (out.size() >= o.max_balls)
      throw ParseFailure{src.name + ": interpolation at spacing " + std::to_string(o.spacing) +
                         " would exceed " + std::to_string(o.max_balls) + " balls"};
    out.xyzr.insert(out.xyzr.end(), x, x + 4);
    ++added;
  };
  auto dist = [](const double* a, const double* b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  };
  auto steps_for = [&](double length) {
    const double s = std::ceil(length / o.spacing);
    if (s > double(o.max_balls))
      throw ParseFailure{src.name + ": interpolation at spacing " + std::to_string(o.spacing) +
                         " would exceed " + std::to_string(o.max_balls) + " balls"};
    return std::size_t(s);
  };
  auto sample_edge = [&](std::size_t i, std::size_t j) {
    const std::size_t m = steps_for(dist(ball(i), ball(j)));
    for (std::size_t s = 1; s < m; ++s) emit(ball(i), ball(j), ball(j), double(s) / double(m), 0);
  };
  for (const auto& e : edges) sample_edge(e[0], e[1]);
  for (const auto& f : faces) {
    const double* a = ball(f[0]);
    const double* b = ball(f[1]);
    const double* c = ball(f[2]);
    const std::size_t m = steps_for(std::max({dist(a, b), dist(b, c), dist(c, a)}));
    // A face's grid has about m²/2 points; refuse before looping over them.
    if (double(m) * double(m) / 2 > double(o.max_balls))
      throw ParseFailure{src.name + ": interpolation at spacing " + std::to_string(o.spacing) +
                         " would exceed " + std::to_string(o.max_balls) + " balls"};
    for (std::size_t s = 1; s < m; ++s)
      for (std::size_t t = 1; s + t < m; ++t) emit(a, b, c, double(s) / double(m), double(t) / double(m));
    if (edges.empty()) {
      sample_edge(f[0], f[1]);
      sample_edge(f[1], f[2]);
      sample_edge(f[2], f[0]);
    }
  }
  report.notes.push_back(std::to_string(added) + " balls interpolated along " +
                         std::to_string(edges.size()) + " edges and " + std::to_string(faces.size()) +
                         " faces at spacing " + std::to_string(o.spacing));
}

}  // namespace ballmesh::importers::detail
