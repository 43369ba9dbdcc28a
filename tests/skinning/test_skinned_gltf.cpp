// SPDX-License-Identifier: GPL-3.0-or-later
// Skinned glTF files of the test rigs: valid for the Khronos validator in every encoding, the
// bind pose the static mesh bit for bit, the skeleton and animations carried through, and the
// skinned mesh following the animation where the skin is rigid.
#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/exporters/skinned_gltf.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/importers/skinned_mesh.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/skinning.h>
#include <ballmesh/validate.h>

#include "built_rig.h"
#include "khronos_validator.h"
#include "temp_dir.h"
#include "test_rigs.h"

using namespace ballmesh;
using test::build_rig;
using test::khronos_validator;

namespace {

tinygltf::Model load(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&m, &err, &warn, path));
  return m;
}

// The bytes an attribute's accessor covers.
std::string accessor_bytes(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  const tinygltf::BufferView& v = m.bufferViews[std::size_t(a.bufferView)];
  const auto* p = reinterpret_cast<const char*>(m.buffers[0].data.data() + v.byteOffset + a.byteOffset);
  return std::string(p, v.byteLength);
}

exporters::GltfOptions options(exporters::Encoding e, exporters::NormalMode n = exporters::NormalMode::Exact) {
  exporters::GltfOptions o;
  o.encoding = e;
  o.normals = n;
  return o;
}

}  // namespace

TEST_CASE("skinned files of every test rig pass the Khronos validator in every encoding and normal mode") {
  const std::string dir = test::TempDirs::make("skinned");
  const std::pair<const char*, test::TestRig> rigs[] = {
      {"limb", test::two_bone_limb()}, {"finger", test::three_joint_finger()}, {"humanoid", test::humanoid()}};
  for (const auto& [name, r] : rigs) {
    const test::BuiltRig b = build_rig(r);
    for (const exporters::Encoding e : {exporters::Encoding::Float, exporters::Encoding::Quantized, exporters::Encoding::Draco,
                                        exporters::Encoding::Meshopt})
      for (const exporters::NormalMode n : {exporters::NormalMode::Exact, exporters::NormalMode::Smooth, exporters::NormalMode::None}) {
        const std::string path = dir + "/" + name + "-" + std::to_string(int(e)) + std::to_string(int(n)) + ".glb";
        INFO(path);
        REQUIRE(exporters::write_skinned_gltf(path, b.mesh, b.balls.view(), b.weights, b.rig, options(e, n), true).ok());
        const auto [code, report] = khronos_validator(path);
        INFO(report);
        CHECK(code == 0);
        CHECK_THAT(report, Catch::StartsWith("errors 0 warnings 0"));
      }
  }
}

TEST_CASE("the skinned file's bind pose is the static mesh bit for bit, its rig the input's") {
  const std::string dir = test::TempDirs::make("skinned");
  const test::BuiltRig b = build_rig(test::humanoid());
  for (const exporters::Encoding e : {exporters::Encoding::Float, exporters::Encoding::Quantized}) {
    const std::string stat = dir + "/static.glb", skin = dir + "/skinned.glb";
    REQUIRE(exporters::write_gltf(stat, b.mesh, b.balls.view(), options(e)).ok());
    REQUIRE(exporters::write_skinned_gltf(skin, b.mesh, b.balls.view(), b.weights, b.rig, options(e), false).ok());
    const tinygltf::Model ms = load(stat), mk = load(skin);
    const tinygltf::Primitive &ps = ms.meshes[0].primitives[0], &pk = mk.meshes[0].primitives[0];
    CHECK(accessor_bytes(ms, ps.attributes.at("POSITION")) == accessor_bytes(mk, pk.attributes.at("POSITION")));
    CHECK(accessor_bytes(ms, ps.attributes.at("NORMAL")) == accessor_bytes(mk, pk.attributes.at("NORMAL")));
    CHECK(accessor_bytes(ms, ps.indices) == accessor_bytes(mk, pk.indices));
    // The input's nodes, in order, with their transforms, and its animation's data.
    const test::TestRig human = test::humanoid();
    REQUIRE(mk.nodes.size() >= human.joints.size());
    for (std::size_t i = 0; i < human.joints.size(); ++i) {
      CHECK(mk.nodes[i].name == human.joints[i].name);
      CHECK(mk.nodes[i].scale == std::vector<double>{1.0, 0.9999998, 0.99999994});
    }
    REQUIRE(mk.animations.size() == 1);
    CHECK(mk.animations[0].channels.size() == human.animations[0].channels.size());
    REQUIRE(mk.skins.size() == 2);  // the input's, and the mesh's
    for (std::size_t j = 0; j < 21; ++j) CHECK(mk.skins[0].joints[j] == int(j));
    CHECK(mk.skins[1].joints == mk.skins[0].joints);
  }
}

TEST_CASE("a skinned file read back and posed at rest is the mesh, in every encoding") {
  const std::string dir = test::TempDirs::make("skinned");
  const test::BuiltRig b = build_rig(test::three_joint_finger());
  for (const exporters::Encoding e : {exporters::Encoding::Float, exporters::Encoding::Quantized, exporters::Encoding::Draco,
                                        exporters::Encoding::Meshopt}) {
    const std::string path = dir + "/f.glb";
    exporters::GltfReport report;
    REQUIRE(exporters::write_skinned_gltf(path, b.mesh, b.balls.view(), b.weights, b.rig, options(e), false, &report).ok());
    importers::SkinnedMesh sm;
    REQUIRE(importers::import_skinned_mesh_file(path, sm).ok());
    std::vector<double> rest;
    REQUIRE(importers::pose_nodes(sm.rig, -1, 0, rest).ok());
    Mesh posed;
    REQUIRE(importers::skinned_mesh_at(sm, rest, posed).ok());
    CHECK(posed.vertex_count() == b.mesh.vertex_count());
    CHECK(posed.triangle_count() == b.mesh.triangle_count());
    // Each read-back vertex is a mesh vertex within the encoding's bound (and float32's
    // rounding of the inverse bind matrices).
    double worst = 0;
    for (std::size_t v = 0; v < posed.vertex_count(); ++v) {
      double best = HUGE_VAL;
      for (std::size_t u = 0; u < b.mesh.vertex_count(); ++u) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += std::pow(posed.positions[3 * v + k] - b.mesh.positions[3 * u + k], 2);
        best = std::min(best, d);
      }
      worst = std::max(worst, std::sqrt(best));
    }
    INFO("encoding " << int(e) << ", bound " << report.position_error_bound);
    CHECK(worst <= report.position_error_bound + 1e-6 * b.stats.diagonal);
    CHECK(analyze_mesh_topology(posed).closed_manifold());
  }
}

TEST_CASE("the skinned limb follows the bend: far from the elbow within the tolerance at every frame") {
  const std::string dir = test::TempDirs::make("skinned");
  const test::TestRig limb = test::two_bone_limb(90);
  const test::BuiltRig b = build_rig(limb);
  const std::string path = dir + "/limb.glb";
  REQUIRE(exporters::write_skinned_gltf(path, b.mesh, b.balls.view(), b.weights, b.rig,
                                        options(exporters::Encoding::Float), false).ok());
  importers::SkinnedMesh sm;
  REQUIRE(importers::import_skinned_mesh_file(path, sm).ok());
  std::vector<double> rest;
  REQUIRE(importers::pose_nodes(sm.rig, -1, 0, rest).ok());
  Mesh at_rest;
  REQUIRE(importers::skinned_mesh_at(sm, rest, at_rest).ok());
  const double tau = b.stats.tolerance_used;
  Context c;
  std::size_t far_triangles = 0;
  for (const double t : importers::animation_check_times(b.rig.animations[0], 3)) {
    std::vector<double> world;
    REQUIRE(importers::pose_nodes(b.rig, 0, t, world).ok());
    Balls posed;
    REQUIRE(importers::pose_balls(b.rig, world, posed).ok());
    std::vector<double> skinned_world;
    REQUIRE(importers::pose_nodes(sm.rig, 0, t, skinned_world).ok());
    Mesh mesh;
    REQUIRE(importers::skinned_mesh_at(sm, skinned_world, mesh).ok());
    ValidationOptions vo;
    vo.per_triangle = true;
    vo.max_error = tau;
    ValidationReport r;
    REQUIRE(validate_mesh(c, posed.view(), mesh, vo, r).ok());
    // Far from the elbow (x = 1 at rest) by three radii and the blend zone, the skin is
    // rigid: every triangle there lies within the tolerance of the posed union.
    for (std::size_t tri = 0; tri < mesh.triangle_count(); ++tri) {
      bool far = true;
      for (int k = 0; k < 3; ++k) {
        const double* p = &at_rest.positions[3 * mesh.triangles[3 * tri + std::size_t(k)]];
        far = far && std::hypot(p[0] - 1.0, p[1], p[2]) > 3 * 0.15 + 0.5 * 0.15;
      }
      if (!far) continue;
      ++far_triangles;
      INFO("t = " << t << ", triangle " << tri);
      REQUIRE(r.triangle_deviation[tri] <= tau);
    }
    if (t == 0) CHECK(r.passed);
  }
  CHECK(far_triangles > 0);
}

TEST_CASE("the smooth blend keeps the limb at 90 degrees free of self-intersections, which rigid weights are not") {
  const test::TestRig limb = test::two_bone_limb(90);
  auto at_90 = [&](BlendRule rule) {
    SkinWeightOptions o;
    o.rule = rule;
    const test::BuiltRig b = build_rig(limb, o);
    std::vector<double> rest, bent, joints;
    REQUIRE(importers::pose_nodes(b.rig, -1, 0, rest).ok());
    REQUIRE(importers::pose_nodes(b.rig, 0, 1.0, bent).ok());
    REQUIRE(importers::joint_matrices(b.rig, rest, bent, joints).ok());
    Mesh m = b.mesh;
    REQUIRE(skin_positions(b.mesh.positions, b.weights, joints.data(), joints.size() / 16, m.positions).ok());
    std::uint64_t pairs = 0;
    REQUIRE(count_self_intersections(m, pairs).ok());
    return pairs;
  };
  CHECK(at_90(BlendRule::Smooth) == 0);
  CHECK(at_90(BlendRule::Rigid) > 0);
}

TEST_CASE("keeping the colliders writes the balls back on their joints: the file imports to the same balls") {
  const std::string dir = test::TempDirs::make("skinned");
  for (const test::TestRig& r : {test::two_bone_limb(), test::humanoid()}) {
    const test::BuiltRig b = build_rig(r);
    const std::string path = dir + "/rig.glb";
    REQUIRE(exporters::write_skinned_gltf(path, b.mesh, b.balls.view(), b.weights, b.rig,
                                          options(exporters::Encoding::Quantized), true).ok());
    Balls back;
    importers::Rig rig;
    REQUIRE(importers::import_rigged_balls_file(path, {}, back, rig).ok());
    REQUIRE(back.size() == b.balls.size());
    for (std::size_t i = 0; i < back.xyzr.size(); ++i) CHECK(back.xyzr[i] == Approx(b.balls.xyzr[i]).margin(1e-12));
    for (std::size_t i = 0; i < back.size(); ++i) CHECK(rig.joints[back.joints[i]] == b.rig.joints[b.balls.joints[i]]);
    CHECK(rig.animations.size() == b.rig.animations.size());
    // Colliders::Balls asks for the same; a skinned mesh as its own collider is refused.
    exporters::GltfOptions o = options(exporters::Encoding::Meshopt);
    o.colliders = exporters::Colliders::Balls;
    REQUIRE(exporters::write_skinned_gltf(path, b.mesh, b.balls.view(), b.weights, b.rig, o, false).ok());
    Balls again;
    importers::Rig rig2;
    REQUIRE(importers::import_rigged_balls_file(path, {}, again, rig2).ok());
    CHECK(again.size() == b.balls.size());
    o.colliders = exporters::Colliders::Mesh;
    CHECK(exporters::write_skinned_gltf(dir + "/no.glb", b.mesh, b.balls.view(), b.weights, b.rig, o, false).code ==
          StatusCode::Unsupported);
  }
}

TEST_CASE("at the bind pose the skinned file's deviation is the static file's") {
  const std::string dir = test::TempDirs::make("skinned");
  const test::BuiltRig b = build_rig(test::humanoid());
  for (const exporters::Encoding e : {exporters::Encoding::Float, exporters::Encoding::Quantized, exporters::Encoding::Draco,
                                        exporters::Encoding::Meshopt}) {
    const std::string stat = dir + "/static.glb", skin = dir + "/skinned.glb";
    exporters::GltfReport written;
    REQUIRE(exporters::write_gltf(stat, b.mesh, b.balls.view(), options(e), &written).ok());
    REQUIRE(exporters::write_skinned_gltf(skin, b.mesh, b.balls.view(), b.weights, b.rig, options(e), false).ok());
    Mesh ms, mk;
    REQUIRE(importers::import_mesh_file(stat, ms).ok());
    REQUIRE(importers::import_mesh_file(skin, mk).ok());  // a skinned file reads at its rest pose
    Context c;
    ValidationOptions vo;
    // The tolerance and what the encoding may add, as `ballmesh validate` reads them from the file.
    vo.max_error = b.stats.tolerance_used + written.position_error_bound;
    ValidationReport rs, rk;
    REQUIRE(validate_mesh(c, b.balls.view(), ms, vo, rs).ok());
    REQUIRE(validate_mesh(c, b.balls.view(), mk, vo, rk).ok());
    INFO("encoding " << int(e) << ": static " << rs.deviation_max << ", skinned " << rk.deviation_max);
    CHECK(rs.passed);
    CHECK(rk.passed);
    // The skin's float inverse bind matrices move a vertex by float rounding at most.
    CHECK(std::fabs(rk.deviation_max - rs.deviation_max) <= 1e-6 * b.stats.diagonal);
    CHECK(std::fabs(rk.union_to_mesh_max - rs.union_to_mesh_max) <= 1e-6 * b.stats.diagonal);
  }
}
