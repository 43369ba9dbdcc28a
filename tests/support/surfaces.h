// SPDX-License-Identifier: GPL-3.0-or-later
// Closed test surfaces of known genus as triangle meshes: a torus (parametric), a two-holed
// torus (the boundary of two overlapping rings of balls, meshed by build_mesh), and the
// shapes polar balls found hard: a torus-knot tube, a twisted and bent torus with an uneven
// cross-section, a block with two drilled holes.
#pragma once

#include <ballmesh/mesh.h>

namespace ballmesh::test {

// Tube radius 0.4 around a circle of radius 1 in the xy plane, `around` x `across` quads
// split in two: genus 1, outward.
Mesh torus_mesh(int around = 160, int across = 64);

// Two rings of balls of radius 0.4 on circles of radius 1 centred 2.2 apart along x, the
// tubes overlapping where the circles come close: genus 2.
Mesh two_holed_torus_mesh();

// A tube of radius `tube` around the (p, q) torus knot on a torus of radii 2 and 1 (it
// winds p times around the z axis and q times through the hole): genus 1, outward, no
// self-intersection for tube <= 0.4 at (3, 2).
Mesh torus_knot_mesh(int p = 3, int q = 2, double tube = 0.3, int around = 360, int across = 32);

// A torus bent up and down (z = 0.35 sin 2u) around a circle of radius 1.6, its elliptic
// cross-section (semi-axes 0.45 + 0.12 cos 3u and 0.2) turning one and a half times around
// the loop: genus 1, outward.
Mesh twisted_torus_mesh(int around = 240, int across = 48);

// A 4.5 x 2.5 x 1.5 block of 0.5 cubes with two square holes 0.5 wide drilled through it
// along z, 2 apart: genus 2, sharp edges, flat faces split at every cube.
Mesh drilled_block_mesh();

}  // namespace ballmesh::test
