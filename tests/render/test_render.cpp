// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/png.h>
#include <ballmesh/render.h>

#include "temp_dir.h"

using namespace ballmesh;

namespace {
const std::uint8_t* pixel(const Image& im, int x, int y) { return &im.rgb[3 * (std::size_t(y) * std::size_t(im.width) + std::size_t(x))]; }
bool white(const std::uint8_t* p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }
}  // namespace

TEST_CASE("render_preview draws the balls, the mesh and its deviation side by side", "[render]") {
  const std::vector<double> ball = {5, -2, 1, 2};
  const BallsView view = BallsView::from_doubles(ball.data(), 1);
  Context context;
  Mesh mesh;
  BuildStats stats;
  REQUIRE(build_mesh(context, view, {}, mesh, &stats).ok());
  RenderOptions o;
  o.panel_width = 120;
  o.panel_height = 100;
  Image im;
  REQUIRE(render_preview(context, view, &mesh, o, im).ok());
  CHECK(im.width == 3 * 120 + 70);
  CHECK(im.height == 100);
  // The ball fills each panel's centre and leaves its corners empty.
  for (int panel = 0; panel < 3; ++panel) {
    CHECK_FALSE(white(pixel(im, panel * 120 + 60, 50)));
    CHECK(white(pixel(im, panel * 120 + 2, 98)));
  }
  // Balls only: one panel.
  Image one;
  REQUIRE(render_preview(context, view, nullptr, o, one).ok());
  CHECK(one.width == 120);
  o.panel_width = 4;
  CHECK(render_preview(context, view, &mesh, o, im).code == StatusCode::InvalidArgument);
}

TEST_CASE("write_png writes a PNG of the image's size", "[render][png]") {
  Image im;
  im.width = 7;
  im.height = 5;
  im.rgb.assign(7 * 5 * 3, 128);
  const std::string path = test::TempDirs::make("png") + "/a.png";
  REQUIRE(exporters::write_png(path, im).ok());
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string b = s.str();
  REQUIRE(b.size() > 24);
  CHECK(b.substr(1, 3) == "PNG");
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(b[at])) << 24) | (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint32_t(std::uint8_t(b[at + 3]));
  };
  CHECK(be32(16) == 7);
  CHECK(be32(20) == 5);
  im.rgb.pop_back();
  CHECK(exporters::write_png(path, im).code == StatusCode::InvalidArgument);
}
