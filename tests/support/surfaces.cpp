// SPDX-License-Identifier: GPL-3.0-or-later
#include "surfaces.h"

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh_topology.h>

namespace ballmesh::test {

constexpr double kPi = 3.14159265358979323846;

Mesh torus_mesh(int around, int across) {
  Mesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      const double u = 2 * kPi * i / around, v = 2 * kPi * j / across;
      const double ring = 1.0 + 0.4 * std::cos(v);
      m.positions.insert(m.positions.end(), {ring * std::cos(u), ring * std::sin(u), 0.4 * std::sin(v)});
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % around) * across + (j % across)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      // Counter-clockwise seen from outside: u then v is the outward orientation.
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

Mesh two_holed_torus_mesh() {
  std::vector<double> xyzr;
  const int per_ring = 160;  // 0.04 apart: the creases between balls are 5e-4 deep
  for (const double cx : {-1.1, 1.1})
    for (int k = 0; k < per_ring; ++k) {
      const double t = 2 * kPi * k / per_ring;
      xyzr.insert(xyzr.end(), {cx + std::cos(t), std::sin(t), 0.0, 0.4});
    }
  Context context;
  BuildOptions options;
  options.relative_tolerance = 2e-4;
  Mesh m;
  if (!build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), options, m).ok()) m.clear();
  return m;
}

namespace {

using Vec = std::array<double, 3>;
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec unit(const Vec& a) {
  const double l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

// A closed tube: ring i (u = 2πi/around) is `section(u, v)` for v = 2πj/across; the last ring
// joins the first shifted by `seam_shift` steps of v. Turned over when it comes out inward.
Mesh sweep(int around, int across, int seam_shift, const std::function<Vec(double, double)>& section) {
  Mesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      const Vec p = section(2 * kPi * i / around, 2 * kPi * j / across);
      m.positions.insert(m.positions.end(), p.begin(), p.end());
    }
  auto id = [&](int i, int j) {
    if (i == around) return std::uint32_t((j + seam_shift) % across);
    return std::uint32_t(i * across + j % across);
  };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  if (mesh_signed_volume(m) < 0)
    for (std::size_t t = 0; t < m.triangles.size(); t += 3) std::swap(m.triangles[t + 1], m.triangles[t + 2]);
  return m;
}

// The frame of a closed curve at u: the tangent, and a normal towards `reference` (a point
// the curve winds around, per u) made perpendicular to it.
void frame(const std::function<Vec(double)>& curve, const Vec& reference_offset, double u, Vec& n, Vec& b) {
  const double h = 1e-6;
  const Vec t = unit(sub(curve(u + h), curve(u - h)));
  Vec r = reference_offset;
  const double along = dot(r, t);
  r = {r[0] - along * t[0], r[1] - along * t[1], r[2] - along * t[2]};
  n = unit(r);
  b = cross(t, n);
}

}  // namespace

Mesh torus_knot_mesh(int p, int q, double tube, int around, int across) {
  auto curve = [=](double u) {
    const double ring = 2 + std::cos(q * u);
    return Vec{ring * std::cos(p * u), ring * std::sin(p * u), std::sin(q * u)};
  };
  return sweep(around, across, 0, [&](double u, double v) {
    const Vec c = curve(u);
    // The curve winds around the torus's core circle: the offset from it is a normal that
    // turns with the curve and closes up.
    const Vec core{2 * std::cos(p * u), 2 * std::sin(p * u), 0};
    Vec n, b;
    frame(curve, sub(c, core), u, n, b);
    return Vec{c[0] + tube * (std::cos(v) * n[0] + std::sin(v) * b[0]), c[1] + tube * (std::cos(v) * n[1] + std::sin(v) * b[1]),
               c[2] + tube * (std::cos(v) * n[2] + std::sin(v) * b[2])};
  });
}

Mesh twisted_torus_mesh(int around, int across) {
  auto curve = [](double u) { return Vec{1.6 * std::cos(u), 1.6 * std::sin(u), 0.35 * std::sin(2 * u)}; };
  // The section turns by 3π around the loop, so the last ring meets the first half a turn on.
  return sweep(around, across, across / 2, [&](double u, double v) {
    const Vec c = curve(u);
    Vec n, b;
    frame(curve, Vec{c[0], c[1], 0}, u, n, b);
    const double a = 0.45 + 0.12 * std::cos(3 * u), bb = 0.2, turn = 1.5 * u;
    const double x = a * std::cos(v), y = bb * std::sin(v);
    const double s = x * std::cos(turn) - y * std::sin(turn), w = x * std::sin(turn) + y * std::cos(turn);
    return Vec{c[0] + s * n[0] + w * b[0], c[1] + s * n[1] + w * b[1], c[2] + s * n[2] + w * b[2]};
  });
}

Mesh drilled_block_mesh() {
  constexpr int nx = 9, ny = 5, nz = 3;
  constexpr double size = 0.5;
  auto filled = [](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return false;
    return !(y == 2 && (x == 2 || x == 6));
  };
  Mesh m;
  std::map<std::array<int, 3>, std::uint32_t> index;
  auto vertex = [&](int x, int y, int z) {
    const auto [it, added] = index.emplace(std::array<int, 3>{x, y, z}, std::uint32_t(m.vertex_count()));
    if (added) m.positions.insert(m.positions.end(), {x * size, y * size, z * size});
    return it->second;
  };
  // Each face between a filled cube and an empty one, as two triangles facing the empty one.
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z) {
        if (!filled(x, y, z)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (const int side : {-1, 1}) {
            int d[3] = {0, 0, 0};
            d[axis] = side;
            if (filled(x + d[0], y + d[1], z + d[2])) continue;
            // The face's corners, counter-clockwise seen from outside.
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            int base[3] = {x, y, z};
            if (side > 0) base[axis] += 1;
            std::array<std::uint32_t, 4> q;
            for (int k = 0; k < 4; ++k) {
              int c[3] = {base[0], base[1], base[2]};
              const int e1 = (k == 1 || k == 2), e2 = (k >= 2);
              c[a1] += side > 0 ? e1 : e2;
              c[a2] += side > 0 ? e2 : e1;
              q[std::size_t(k)] = vertex(c[0], c[1], c[2]);
            }
            m.triangles.insert(m.triangles.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
          }
      }
  return m;
}

}  // namespace ballmesh::test
