// SPDX-License-Identifier: GPL-3.0-or-later
// Preview renderer on Embree: orthographic rays, one per pixel, against the balls
// (SPHERE_POINT) and the mesh (triangles); deviation from the union measured exactly per
// pixel through the ball grid; the colour bar's labels drawn with stb_easy_font.
#include <ballmesh/render.h>

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <string>

#include "detail/ball_grid.h"
#include "detail/geometry.h"
#include "detail/working_frame.h"
#include "embree/scenes.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::Vec3;

using detail::embree::Hit;

Hit trace(RTCScene scene, const Vec3& o, const Vec3& d) { return detail::embree::first_hit(scene, o, d); }

// A perceptually ordered map from dark blue through green to yellow (viridis-like).
Vec3 colour_map(double x) {
  x = std::clamp(x, 0.0, 1.0);
  const Vec3 stops[5] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  const double s = x * 4;
  const int i = std::min(3, int(s));
  return glm::mix(stops[i], stops[i + 1], s - i);
}

void put(Image& img, int x, int y, const Vec3& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = &img.rgb[3 * (std::size_t(y) * std::size_t(img.width) + std::size_t(x))];
  for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::clamp(c[k], 0.0, 1.0) * 255.0 + 0.5);
}

void text(Image& img, int x, int y, const std::string& s, const Vec3& c) {
  static char buffer[60000];
  std::string copy = s;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
  const float* v = reinterpret_cast<const float*>(buffer);  // 4 vertices of x, y, z, rgba
  for (int q = 0; q < quads; ++q) {
    const float* quad = v + q * 16;
    const int x0 = int(quad[0]), y0 = int(quad[1]), x1 = int(quad[8]), y1 = int(quad[9]);
    for (int yy = std::min(y0, y1); yy < std::max(y0, y1); ++yy)
      for (int xx = std::min(x0, x1); xx < std::max(x0, x1); ++xx) put(img, x + xx, y + yy, c);
  }
}

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Status render_preview(Context& context, const BallsView& view, const Mesh* mesh,
                      const RenderOptions& o, Image& out) noexcept {
  (void)context;
  try {
    out = Image{};
    if (Status s = validate_balls(view); !s.ok()) return s;
    if (o.panel_width < 16 || o.panel_height < 16 || o.panel_width > 4096 || o.panel_height > 4096)
      return {StatusCode::InvalidArgument, "panel size must be 16 to 4096 pixels"};
    if (mesh)
      for (const std::uint32_t v : mesh->triangles)
        if (v >= mesh->vertex_count()) return {StatusCode::InvalidArgument, "a triangle index is out of range"};
    std::vector<Ball> balls;
    const detail::WorkingFrame frame = detail::read_working_frame(view, balls);
    // Frame the balls themselves: the farthest sphere point from the centre.
    double radius = 0;
    for (const Ball& b : balls) radius = std::max(radius, glm::length(b.c) + b.r);

    std::vector<Vec3> P;
    std::vector<std::uint32_t> no_triangles;
    if (mesh) {
      P.resize(mesh->vertex_count());
      for (std::size_t v = 0; v < P.size(); ++v)
        P[v] = Vec3(mesh->positions[3 * v], mesh->positions[3 * v + 1], mesh->positions[3 * v + 2]) - frame.origin;
    }
    detail::embree::Scenes sc;
    if (Status st = detail::embree::build_scenes(balls, P, mesh ? mesh->triangles : no_triangles, sc); !st.ok()) return st;

    // Orthographic camera framing the bounding sphere.
    Vec3 w = glm::normalize(Vec3(o.view[0], o.view[1], o.view[2]));
    const Vec3 up0 = std::fabs(w.y) < 0.99 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    const Vec3 u = glm::normalize(glm::cross(up0, w)), v = glm::cross(w, u);
    const double aspect = double(o.panel_width) / o.panel_height;
    const double half_h = 1.08 * radius * std::max(1.0, 1.0 / aspect), half_w = half_h * aspect;
    const Vec3 light = glm::normalize(w + 0.6 * v + 0.3 * u);
    const int panels = mesh ? 3 : 1;
    const int bar = mesh ? 70 : 0;
    out.width = panels * o.panel_width + bar;
    out.height = o.panel_height;
    out.rgb.assign(std::size_t(out.width) * std::size_t(out.height) * 3, 255);

    const detail::BallGrid grid(balls);
    std::vector<double> deviation;
    if (mesh) deviation.assign(std::size_t(o.panel_width) * std::size_t(o.panel_height), -1);
    double dev_max = 0;
    auto shade = [&](const Vec3& base, const Vec3& n, const Vec3& d) {
      const Vec3 nn = glm::dot(n, d) > 0 ? -n : n;
      return base * (0.25 + 0.75 * std::max(0.0, glm::dot(nn, light)));
    };
    for (int y = 0; y < o.panel_height; ++y)
      for (int x = 0; x < o.panel_width; ++x) {
        const double sx = ((x + 0.5) / o.panel_width * 2 - 1) * half_w;
        const double sy = (1 - (y + 0.5) / o.panel_height * 2) * half_h;
        const Vec3 origin = 3 * radius * w + sx * u + sy * v, d = -w;
        const Hit hb = trace(sc.spheres, origin, d);
        if (hb.hit) {
          // Embree's geometric normal of a sphere point is the sphere's normal.
          put(out, x, y, shade(Vec3(0.85, 0.55, 0.35), hb.normal, d));
        }
        if (!mesh) continue;
        const Hit hm = trace(sc.mesh, origin, d);
        if (!hm.hit) continue;
        put(out, o.panel_width + x, y, shade(Vec3(0.75, 0.78, 0.82), hm.normal, d));
        const Vec3 p = origin + hm.t * d;
        const double sd = grid.signed_distance(p);
        const std::uint32_t ball = mesh->triangle_ball.size() == mesh->triangle_count() ? mesh->triangle_ball[hm.prim] : detail::kNone;
        const double dist = sd >= 0 ? sd : grid.inside_distance_bound(p, hm.normal, ball);
        deviation[std::size_t(y) * std::size_t(o.panel_width) + std::size_t(x)] = dist;
        dev_max = std::max(dev_max, dist);
      }
    if (mesh) {
      const double scale = o.deviation_scale > 0 ? o.deviation_scale : (dev_max > 0 ? dev_max : 1);
      for (int y = 0; y < o.panel_height; ++y)
        for (int x = 0; x < o.panel_width; ++x) {
          const double dist = deviation[std::size_t(y) * std::size_t(o.panel_width) + std::size_t(x)];
          if (dist < 0) continue;
          // Keep the mesh panel's shading as brightness.
          const std::uint8_t* s = &out.rgb[3 * (std::size_t(y) * std::size_t(out.width) + std::size_t(o.panel_width + x))];
          const double light_level = std::max(0.35, s[2] / 255.0 / 0.82);
          put(out, 2 * o.panel_width + x, y, colour_map(dist / scale) * light_level);
        }
      // Colour bar with its range, in the input's units.
      const int x0 = 3 * o.panel_width + 12, top = 30, bottom = o.panel_height - 30;
      for (int y = top; y <= bottom; ++y)
        for (int x = x0; x < x0 + 16; ++x) put(out, x, y, colour_map(double(bottom - y) / (bottom - top)));
      text(out, x0 - 4, top - 14, label(scale), Vec3(0.1));
      text(out, x0 + 2, bottom + 6, "0", Vec3(0.1));
      text(out, 2 * o.panel_width + 8, 8, "deviation from the union (input units)", Vec3(0.1));
      text(out, o.panel_width + 8, 8, "mesh", Vec3(0.1));
    }
    text(out, 8, 8, "balls", Vec3(0.1));
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (...) {
    return Status::failure(StatusCode::Internal, "unexpected error while rendering");
  }
}

}  // namespace ballmesh
