// SPDX-License-Identifier: GPL-3.0-or-later
// render_preview(): an Embree ray-traced picture of the balls, the mesh, and the mesh
// coloured by its deviation from the union (with a colour bar), side by side.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel
};

struct RenderOptions {
  int panel_width = 480, panel_height = 400;  // [Limit: 16 .. 4096]
  // Viewing direction, from the object's centre towards the camera (normalised inside).
  double view[3] = {0.8, 0.5, 0.9};
  // Deviation that maps to the top of the colour bar, in input units; 0: the largest
  // deviation seen.
  double deviation_scale = 0;
};

// Renders one panel (balls only) when `mesh` is null, else three: balls, mesh, deviation.
// The camera frames the balls' bounding sphere; orthographic; Lambert shading.
[[nodiscard]] Status render_preview(Context& context, const BallsView& balls, const Mesh* mesh,
                                    const RenderOptions& options, Image& out) noexcept;

}  // namespace ballmesh
