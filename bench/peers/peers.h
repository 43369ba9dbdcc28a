// SPDX-License-Identifier: GPL-3.0-or-later
// The peers ballmesh is measured against, built only for bench_peers. Each takes balls as
// packed x y z r doubles and throws on failure (bench_peers runs each in its own process).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <ballmesh/mesh.h>

namespace ballmesh::bench {

// The floor: CGAL's Regular_triangulation_3 of the weighted centres, nothing else. With
// `parallel`, CGAL's TBB insertion (Parallel_tag, a lock grid over the bounding box).
// Returns the number of cells, so the work cannot be optimised away.
std::size_t regular_triangulation(const std::vector<double>& xyzr, bool parallel);

// CGAL's union-of-balls mesher (Skin_surface_3: make_union_of_balls_mesh_3) with
// `subdivisions` rounds of subdivision onto the surface.
Mesh cgal_union_of_balls(const std::vector<double>& xyzr, int subdivisions);

// Whether bench_peers was built with OpenVDB.
bool have_openvdb();

// OpenVDB: ParticlesToLevelSet into a narrow-band level set of `voxel` size (no particle
// ignored: Rmin 0), then volumeToMesh at isovalue 0, adaptivity 0, quads split in two.
// `ignored` receives the particles OpenVDB still skipped.
Mesh openvdb_particles(const std::vector<double>& xyzr, double voxel, std::size_t& ignored);

}  // namespace ballmesh::bench
