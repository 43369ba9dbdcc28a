// SPDX-License-Identifier: GPL-3.0-or-later
// A test rig read as ballmesh reads it and meshed at its rest pose, with its skin weights.
#pragma once

#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/skinning.h>

#include "test_rigs.h"

namespace ballmesh::test {

struct BuiltRig {
  Balls balls;
  importers::Rig rig;
  Mesh mesh;
  BuildStats stats;
  SkinWeights weights;
};

inline BuiltRig build_rig(const TestRig& r, const SkinWeightOptions& o = {}) {
  BuiltRig b;
  REQUIRE(importers::import_rigged_balls(rig_glb(r), "rig.glb", {}, b.balls, b.rig).ok());
  Context c;
  REQUIRE(build_mesh(c, b.balls.view(), BuildOptions{}, b.mesh, &b.stats).ok());
  REQUIRE(compute_skin_weights(c, b.balls.view(), b.mesh, o, b.weights).ok());
  return b;
}

}  // namespace ballmesh::test
