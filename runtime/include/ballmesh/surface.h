// SPDX-License-Identifier: GPL-3.0-or-later
// Points on a triangle mesh, and how far apart two meshes are: for turning an asset's surface
// into balls (importers/polar_balls.h) and measuring what the round trip lost.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

struct SurfaceSamples {
  std::vector<double> positions;        // x, y, z per sample
  std::vector<std::uint32_t> triangle;  // the triangle each sample lies on
};

// `count` points spread uniformly by area over the mesh's triangles (any mesh: open, a soup,
// several shells). The same mesh, count and seed give the same points on every platform.
// Degenerate triangles (zero area) receive none. InvalidArgument when the mesh has no area
// or indices out of range.
[[nodiscard]] Status sample_surface(const Mesh& mesh, std::uint32_t count, std::uint64_t seed,
                                    SurfaceSamples& out) noexcept;

struct SurfaceDistanceOptions {
  std::uint32_t samples = 20000;  // per direction
  std::uint64_t seed = 1;
};

struct SurfaceDistanceReport {
  double a_to_b_max = 0, a_to_b_mean = 0;  // from samples of A to the closest point of B
  double b_to_a_max = 0, b_to_a_mean = 0;
  double diagonal = 0;                     // of A's bounding box, to put the figures in scale
  double max() const noexcept { return a_to_b_max > b_to_a_max ? a_to_b_max : b_to_a_max; }
};

// The sampled two-sided (Hausdorff-like) distance between two triangle meshes, exact closest
// points from an AABB tree. Deterministic for a given seed, whatever the parallel_for hook.
[[nodiscard]] Status surface_distance(Context& context, const Mesh& a, const Mesh& b,
                                      const SurfaceDistanceOptions& options,
                                      SurfaceDistanceReport& report) noexcept;

}  // namespace ballmesh
