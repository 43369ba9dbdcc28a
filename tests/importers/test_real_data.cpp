// SPDX-License-Identifier: GPL-3.0-or-later
// Every ball file in ../shared/data imports with the ball count its README states, and
// meshes into a closed manifold with the dual complex's topology.
#include <catch2/catch.hpp>

#include <string>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/mesh_topology.h>

using namespace ballmesh;

namespace {
struct Expect {
  const char* file;
  std::size_t balls;
};
const Expect kFiles[] = {
    {"sph/bunny-1500.sph", 422}, {"sph/bunny-5000.sph", 494}, {"sph/cow-1500.sph", 493},
    {"sph/cow-5000.sph", 507}, {"sph/cup.sph", 485}, {"sph/dragon-1500.sph", 485},
    {"sph/dragon-5000.sph", 500}, {"sph/lamp600.sph", 506}, {"sph/lego.sph", 483},
    {"sph/shammy.sph", 505}, {"sph/snakie.sph", 461}, {"sph/teapot.sph", 497},
    {"sph/sofa-dragon-1500-medial.sph", 478}, {"sph/sofa-dragon_clean-medial.sph", 461},
    {"sph/sofa-floor-medial.sph", 511},
    {"sofa-sph/floor.sph", 2520}, {"sofa-sph/buffoon.sph", 60}, {"sofa-sph/dragon.sph", 59},
    {"sofa-sph/liver.sph", 34}, {"sofa-sph/smCube27b.sph", 27}, {"sofa-sph/LogoColli.sph", 5},
    {"ma/camilaceles-hand-qmat-1000.ma", 1000}, {"ma/camilaceles-hand-qmat-500.ma", 500},
    {"ma/camilaceles-hand-qmat-200.ma", 200}, {"ma/camilaceles-voxelized1-qmat-500.ma", 500},
    {"ma/camilaceles-two_voxel_sizes-qmat-500.ma", 500}, {"ma/chuyiyao-dolphin250.ma", 250},
    {"ma/chuyiyao-test.ma", 15}, {"ma/chuyiyao-test3.ma", 7}, {"ma/songshibo-bug.ma", 39},
    {"ma/songshibo-slab.ma", 3},
    {"molecules/apbs-ubq.pqr", 1231}, {"molecules/apbs-1UBQ.pdb", 602},
    {"molecules/apbs-fkbp-1d7h-dmso-complex.pqr", 1658}, {"molecules/apbs-1a63.pqr", 2065},
    {"molecules/pdb2pqr-1AFS.pdb", 5300}, {"molecules/pdb2pqr-1AFS_whitespace_AMBER.pqr", 10318},
    {"molecules/apbs-actin-dimer-complex.pqr", 11754}, {"molecules/apbs-achbp.pqr", 16090},
};
// Meshes `balls` in both modes: closed, no degenerate triangle, shells and genus equal to the
// union's Betti numbers. Returns the union's topology.
Topology check_meshes_in_both_modes(const Balls& balls) {
  Topology topology;
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    Context context;
    BuildOptions o;
    o.mode = mode;
    Mesh mesh;
    BuildStats stats;
    const Status b = build_mesh(context, balls.view(), o, mesh, &stats);
    INFO((mode == MeshMode::Paper ? "paper: " : "tolerance: ") << b.message);
    REQUIRE(b.ok());
    const MeshTopologyReport topo = analyze_mesh_topology(mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.degenerate_triangles == 0);
    // Voids too small to mesh without slivers are filled (and counted); the corpus test
    // (tests/corpus) validates every one of these meshes against its union.
    CHECK(topo.shells == stats.topology.components + stats.topology.voids - stats.filled_voids);
    CHECK(topo.total_genus == stats.topology.tunnels);
    topology = stats.topology;
  }
  return topology;
}
}  // namespace

TEST_CASE("every ball file in the shared data imports with its stated count and meshes closed", "[importers][data]") {
  for (const Expect& e : kFiles) {
    const std::string path = std::string(BALLMESH_SHARED_DATA) + "/" + e.file;
    Balls balls;
    importers::ImportReport report;
    const Status s = importers::import_balls_file(path, {}, balls, &report);
    INFO(e.file << ": " << s.message);
    REQUIRE(s.ok());
    CHECK(balls.size() == e.balls);
    check_meshes_in_both_modes(balls);
  }
}

TEST_CASE("medial axes with interpolated cones and slabs mesh closed", "[importers][data][ma]") {
  for (const char* file : {"ma/chuyiyao-dolphin250.ma", "ma/songshibo-slab.ma", "ma/camilaceles-hand-qmat-200.ma"}) {
    const std::string path = std::string(BALLMESH_SHARED_DATA) + "/" + file;
    Balls vertices, filled;
    REQUIRE(importers::import_balls_file(path, {}, vertices).ok());
    importers::ImportOptions o;
    // Spacing: a quarter of the smallest vertex radius.
    double rmin = 1e300;
    for (std::size_t i = 0; i < vertices.size(); ++i) rmin = std::min(rmin, vertices.xyzr[4 * i + 3]);
    o.medial_axis.spacing = 0.25 * rmin;
    importers::ImportReport report;
    const Status s = importers::import_balls_file(path, o, filled, &report);
    INFO(file << ": " << s.message);
    REQUIRE(s.ok());
    CHECK(filled.size() > vertices.size());
    Context context;
    Mesh mesh;
    BuildStats stats;
    REQUIRE(build_mesh(context, filled.view(), {}, mesh, &stats).ok());
    const MeshTopologyReport topo = analyze_mesh_topology(mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.shells == stats.topology.components + stats.topology.voids - stats.filled_voids);
    CHECK(topo.total_genus == stats.topology.tunnels);
  }
}

TEST_CASE("the polar balls of every surface in the shared data mesh closed, from area and from vertex samples", "[importers][data][polar]") {
  struct Surface {
    const char* file;
    bool closed;  // the bunny is an open scan: its triangles' normals say where inside is
  };
  const Surface surfaces[] = {{"meshes/spot.obj", true},         {"meshes/fandisk.obj", true},
                              {"meshes/rocker-arm.obj", true},   {"meshes/stanford-bunny.obj", false},
                              {"ma/camilaceles-hand.off", true}, {"ma/chuyiyao-dolphin.off", true}};
  for (const Surface& surface : surfaces) {
    const std::string path = std::string(BALLMESH_SHARED_DATA) + "/" + surface.file;
    importers::SurfaceInput input;
    REQUIRE(importers::import_surface_file(path, input).ok());
    // Vertex samples are the degenerate case: cospherical quads, mirror-symmetric meshes.
    for (const std::uint32_t samples : {4000u, 0u}) {
      importers::PolarBallOptions po;
      po.samples = samples;
      Balls balls;
      importers::PolarBallReport report;
      const Status p = importers::polar_balls(input, po, balls, &report);
      INFO(surface.file << ", " << samples << " samples: " << p.message);
      REQUIRE(p.ok());
      CHECK(report.inside == (surface.closed ? importers::InsideTest::Mesh : importers::InsideTest::Normals));
      const Topology t = check_meshes_in_both_modes(balls);
      CHECK(t.components == 1);
    }
  }
}
