// SPDX-License-Identifier: GPL-3.0-or-later
#include "configurations.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <random>

namespace ballmesh::test {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> polar_balls(std::size_t samples, std::uint32_t seed) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Dt = CGAL::Delaunay_triangulation_3<K>;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  const double a = 1.5, b = 1.0, c = 0.8;
  std::vector<K::Point_3> pts;
  for (std::size_t i = 0; i < samples; ++i) {
    double x = g(rng), y = g(rng), z = g(rng);
    const double l = std::sqrt(x * x + y * y + z * z);
    pts.emplace_back(a * x / l, b * y / l, c * z / l);
  }
  Dt dt(pts.begin(), pts.end());
  std::vector<double> out;
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    const K::Point_3 o = dt.dual(cell);
    const double e = (o.x() / a) * (o.x() / a) + (o.y() / b) * (o.y() / b) + (o.z() / c) * (o.z() / c);
    if (e >= 1.0) continue;
    const double r = std::sqrt(CGAL::squared_distance(o, cell->vertex(0)->point()));
    out.insert(out.end(), {o.x(), o.y(), o.z(), r});
  }
  return out;
}

std::vector<double> polar_balls_of_grid(int around, int rings) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Dt = CGAL::Delaunay_triangulation_3<K>;
  const double a = 1.5, b = 1.0, c = 0.8;
  std::vector<K::Point_3> pts{{0, 0, c}, {0, 0, -c}};
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double v = kPi * (j + 1) / (rings + 1), u = 2 * kPi * i / around;
      pts.emplace_back(a * std::sin(v) * std::cos(u), b * std::sin(v) * std::sin(u), c * std::cos(v));
    }
  Dt dt(pts.begin(), pts.end());
  std::vector<double> out;
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    // Corners in storage order, as a naive importer would: cospherical cells then give
    // circumballs that differ in the last bits.
    const K::Point_3 o = CGAL::circumcenter(cell->vertex(0)->point(), cell->vertex(1)->point(),
                                            cell->vertex(2)->point(), cell->vertex(3)->point());
    if (!std::isfinite(o.x()) || !std::isfinite(o.y()) || !std::isfinite(o.z())) continue;
    const double e = (o.x() / a) * (o.x() / a) + (o.y() / b) * (o.y() / b) + (o.z() / c) * (o.z() / c);
    if (e >= 1.0) continue;
    const double r = std::sqrt(CGAL::squared_distance(o, cell->vertex(0)->point()));
    out.insert(out.end(), {o.x(), o.y(), o.z(), r});
  }
  return out;
}

std::vector<Configuration> core_configurations() {
  std::vector<Configuration> c;
  c.push_back({"single ball", {0, 0, 0, 1}, 1, 0, 0});
  c.push_back({"two disjoint balls", {0, 0, 0, 1, 3, 0, 0, 1}, 2, 0, 0});
  c.push_back({"two overlapping balls", {0, 0, 0, 1, 1.2, 0.3, -0.2, 0.8}, 1, 0, 0});
  // Tangent balls touch in one point: by the contact rule they stay apart.
  c.push_back({"two tangent balls", {0, 0, 0, 1, 2, 0, 0, 1}, 2, 0, 0});
  c.push_back({"ball inside another", {0, 0, 0, 1, 0.2, 0.1, 0, 0.5}, 1, 0, 0});
  c.push_back({"duplicate balls", {0, 0, 0, 1, 0, 0, 0, 1, 1.5, 0, 0, 1, 1.5, 0, 0, 1}, 1, 0, 0});
  {
    Configuration chain{"chain of collinear balls", {}, 1, 0, 0};
    for (int i = 0; i < 8; ++i) chain.xyzr.insert(chain.xyzr.end(), {1.4 * i, 0, 0, 1.0 + 0.1 * (i % 3)});
    c.push_back(chain);
  }
  {
    Configuration plane{"coplanar centres", {}, 1, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) plane.xyzr.insert(plane.xyzr.end(), {1.5 * i, 1.5 * j, 0, 1.1});
    c.push_back(plane);
  }
  {
    Configuration ring{"ring of balls", {}, 1, 1, 0};
    for (int i = 0; i < 16; ++i) {
      const double t = 2 * kPi * i / 16;
      ring.xyzr.insert(ring.xyzr.end(), {5 * std::cos(t), 5 * std::sin(t), 0.2 * std::sin(3 * t), 1.4});
    }
    c.push_back(ring);
  }
  {
    // Balls centred on a sphere of radius 5 (a Fibonacci lattice), overlapping their
    // neighbours: a hollow shell around one void.
    Configuration shell{"hollow shell of balls", {}, 1, 0, 1};
    const int n = 200;
    for (int i = 0; i < n; ++i) {
      const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(1 - z * z);
      const double t = kPi * (3 - std::sqrt(5.0)) * i;
      shell.xyzr.insert(shell.xyzr.end(), {5 * r * std::cos(t), 5 * r * std::sin(t), 5 * z, 1.3});
    }
    c.push_back(shell);
  }
  // The middle ball of three in a row is exposed as a band between two circles.
  c.push_back({"band between two loops", {-1.6, 0, 0, 1, 0, 0, 0, 1, 1.6, 0, 0, 1}, 1, 0, 0});
  {
    // A ring of balls covers the equator of a central ball: it keeps two separate caps.
    Configuration caps{"two separate caps", {0, 0, 0, 1}, 1, 0, 0};
    for (int i = 0; i < 12; ++i) {
      const double t = 2 * kPi * i / 12;
      caps.xyzr.insert(caps.xyzr.end(), {1.1 * std::cos(t), 1.1 * std::sin(t), 0, 0.62});
    }
    c.push_back(caps);
  }
  c.push_back({"many spheres through one point", polar_balls(300, 5), 1, 0, 0});
  c.push_back({"polar balls of a symmetric grid of samples", polar_balls_of_grid(24, 11), 1, 0, 0});
  {
    // Each ball of a ring twice, the copy one rounding step off in centre and radius.
    Configuration twins{"balls equal up to rounding", {}, 1, 1, 0};
    for (int i = 0; i < 16; ++i) {
      const double t = 2 * kPi * i / 16, x = 5 * std::cos(t), y = 5 * std::sin(t), r = 1.4;
      twins.xyzr.insert(twins.xyzr.end(), {x, y, 0, r, std::nextafter(x, 10.0), y, std::nextafter(0.0, 1.0), std::nextafter(r, 0.0)});
    }
    c.push_back(twins);
  }
  {
    // Copies 1e-11 of the radius off: double precision cannot place the circles between
    // them (the mesh came out 0.19 off before such balls were merged).
    Configuration twins{"balls 1e-11 of their radius apart", {}, 1, 1, 0};
    for (int i = 0; i < 16; ++i) {
      const double t = 2 * kPi * i / 16, x = 5 * std::cos(t), y = 5 * std::sin(t), r = 1.4, e = 1e-11;
      twins.xyzr.insert(twins.xyzr.end(), {x, y, 0, r, x + e * r, y, 0.5 * e * r, r * (1 - 0.3 * e)});
    }
    c.push_back(twins);
  }
  return c;
}

std::vector<double> scaled(std::vector<double> xyzr, double scale, double offset) {
  for (std::size_t i = 0; i < xyzr.size(); ++i)
    xyzr[i] = (i % 4 == 3) ? xyzr[i] * scale : xyzr[i] * scale + offset;
  return xyzr;
}

}  // namespace ballmesh::test
