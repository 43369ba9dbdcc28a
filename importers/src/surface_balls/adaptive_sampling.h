// SPDX-License-Identifier: GPL-3.0-or-later
// The rounds of surface_balls(): polar balls of the samples, measured against the surface,
// and samples added where the union departs from it (surface_balls.h says where and when).
#pragma once

#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/importers/surface_balls.h>
#include <ballmesh/status.h>

#include "polar/polar_stages.h"
#include "surface_balls/union_measure.h"

namespace ballmesh::importers::surface {

struct SamplingInput {
  const Mesh* mesh = nullptr;            // the surface's triangles (null: a point set)
  const polar::MeshSide* side = nullptr; // for InsideTest::Mesh
  InsideTest test = InsideTest::Mesh;
  double min_radius = 0;                 // absolute
  bool adaptive = false;                 // false: one round
};

struct SamplingResult {
  polar::Samples samples;
  Balls balls;
  PolarBallReport polar;
  UnionMeasure measure;  // of `balls`
  std::vector<SurfaceBallRound> rounds;
  bool converged = false;
  std::size_t clipped = 0;   // balls of the last round shrunk to the surface
  std::size_t pruned = 0;    // near-duplicate balls left out of the last round
  std::size_t stray = 0;     // balls of small stray pieces left out of the last round
  std::size_t left_out = 0;  // balls of the last round build_mesh could not mesh (union_measure.h)
  double seconds_sampling = 0, seconds_measure = 0;
};

// From `first` (distinct samples) on. `target` may get more check points.
[[nodiscard]] Status sample_adaptively(Context& context, const SamplingInput& input, polar::Samples first,
                                       Target& target, const SurfaceBallOptions& options, SamplingResult& out);

}  // namespace ballmesh::importers::surface
