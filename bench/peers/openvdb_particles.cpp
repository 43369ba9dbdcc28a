// SPDX-License-Identifier: GPL-3.0-or-later
// The voxel pipeline asset tools use today: OpenVDB's particle rasteriser and mesher.
#include <openvdb/openvdb.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <ballmesh/mesh_topology.h>

#include "peers.h"

namespace ballmesh::bench {
namespace {
// The particle list ParticlesToLevelSet reads (its documented duck-typed interface).
struct Particles {
  using PosType = openvdb::Vec3R;
  const std::vector<double>* xyzr;
  std::size_t size() const { return xyzr->size() / 4; }
  void getPos(std::size_t n, openvdb::Vec3R& p) const {
    p = openvdb::Vec3R((*xyzr)[4 * n], (*xyzr)[4 * n + 1], (*xyzr)[4 * n + 2]);
  }
  void getPosRad(std::size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
    getPos(n, p);
    r = (*xyzr)[4 * n + 3];
  }
};
}  // namespace

bool have_openvdb() { return true; }

Mesh openvdb_particles(const std::vector<double>& xyzr, double voxel, std::size_t& ignored) {
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
  // Particles are measured in voxels: keep the smallest ones instead of dropping them.
  raster.setRmin(0.0);
  raster.rasterizeSpheres(Particles{&xyzr});
  raster.finalize(true);
  ignored = raster.getMinCount() + raster.getMaxCount();

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, 0.0);
  Mesh mesh;
  mesh.positions.reserve(3 * points.size());
  for (const auto& p : points) mesh.positions.insert(mesh.positions.end(), {double(p.x()), double(p.y()), double(p.z())});
  for (const auto& t : triangles) mesh.triangles.insert(mesh.triangles.end(), {t.x(), t.y(), t.z()});
  for (const auto& q : quads) {
    mesh.triangles.insert(mesh.triangles.end(), {q.x(), q.y(), q.z()});
    mesh.triangles.insert(mesh.triangles.end(), {q.x(), q.z(), q.w()});
  }
  // Whichever way volumeToMesh winds its polygons, hand the validator an outward mesh.
  if (mesh_signed_volume(mesh) < 0)
    for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) std::swap(mesh.triangles[t + 1], mesh.triangles[t + 2]);
  return mesh;
}

}  // namespace ballmesh::bench
