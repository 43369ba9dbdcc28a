// SPDX-License-Identifier: GPL-3.0-or-later
// Closed test surfaces of known genus as triangle meshes: a torus (parametric) and a
// two-holed torus (the boundary of two overlapping rings of balls, meshed by build_mesh).
#pragma once

#include <ballmesh/mesh.h>

namespace ballmesh::test {

// Tube radius 0.4 around a circle of radius 1 in the xy plane, `around` x `across` quads
// split in two: genus 1, outward.
Mesh torus_mesh(int around = 160, int across = 64);

// Two rings of balls of radius 0.4 on circles of radius 1 centred 2.2 apart along x, the
// tubes overlapping where the circles come close: genus 2.
Mesh two_holed_torus_mesh();

}  // namespace ballmesh::test
