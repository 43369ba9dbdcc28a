// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh's check of its own output before it returns success: a mesh that is not the
// union's boundary is an error naming the balls, never a returned mesh. Linear in the mesh.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <ballmesh/build.h>

#include "detail/geometry.h"

namespace ballmesh::detail {

// Triangles smaller than this are slivers (an engine's physics cooker rejects them, tangent
// frames divide by them): kSliverArea · s², with s the triangle's ball radius but at most a
// hundredth of the diagonal, i.e. 1e-12 of the diagonal squared on every ball that large.
inline constexpr double kSliverArea = 1e-8;
inline double sliver_area_bound(double radius, double diagonal) {
  const double s = std::min(radius, 1e-2 * diagonal);
  return kSliverArea * s * s;
}

// The check's half-edges, kept by the Context between builds: on the 1M blob they are 53 MB,
// which the allocator maps afresh (and the kernel faults in page by page) every time. Past
// kKeptBytes they are let go once the check has used them: a union with that much surface
// peaks in the steps after the check (the canonical order's new arrays), which they lifted
// by 326 MiB for the loose 1M union (14M triangles), and mapping them again is a small part
// of a build that size.
struct SelfCheckScratch {
  struct HalfEdge {
    std::uint32_t to, link;  // for triangle (a, b, c): a -> b, with c the link vertex
  };
  std::vector<HalfEdge> out;
  static constexpr std::size_t kKeptBytes = std::size_t(64) << 20;
};

struct SelfCheckInput {
  const std::vector<Vec3>* positions = nullptr;
  const std::vector<std::uint32_t>* triangles = nullptr;
  const std::vector<std::uint32_t>* triangle_ball = nullptr;
  const std::vector<Ball>* balls = nullptr;
  Topology topology;  // the dual complex's Betti numbers
  // A tiled build knows the complex's components and Euler characteristic (which add up over
  // tiles), not its voids: the mesh's inner shells must then be its voids less
  // `filled_voids`, and its genus b0 + b2 - χ.
  bool voids_from_mesh = false;
  std::int64_t euler = 0;
  std::uint32_t filled_voids = 0;
  double diagonal = 0;
  SelfCheckScratch* scratch = nullptr;  // reused when given
};

struct SelfCheckResult {
  bool ok = true;
  std::string message;  // the first failed property, naming balls; empty when ok
  std::uint32_t outer_shells = 0, inner_shells = 0, genus = 0;
};

// What the self-check knows of one shell of a closed mesh, and the verdict on them all: the
// shells facing out and in and the genus against the complex's topology. Shared by
// check_built_mesh and the streamed check of a join (tiles/seam_check.h).
struct ShellSummary {
  double volume = 0;           // signed: > 0 faces out, < 0 faces into a void
  std::int64_t twice_chi = 0;  // 2V - F (closed: E = 3F/2, so chi = V - F/2)
  std::uint32_t ball = 0;      // a ball of one of its triangles, to name it
};
// `describe(shell, triangles, lo, hi)` gives the shell's triangle count and box, asked only of
// the smallest shell when the counts disagree.
using DescribeShell = std::function<void(std::uint32_t shell, std::uint64_t& triangles, Vec3& lo, Vec3& hi)>;
bool check_shells(const std::vector<ShellSummary>& shells, const SelfCheckInput& in, SelfCheckResult& r,
                  const DescribeShell& describe);

// The messages of a failed check, the same from either check.
enum VertexFault : std::uint8_t {
  kFine = 0,
  kDuplicateEdge,  // two triangles run the same way along an edge (or overlap)
  kOpenEdge,       // an edge with no triangle running back along it
  kPinched,        // the triangles around the vertex are not one disk
};
std::string manifold_failure(VertexFault fault, std::uint32_t ball);
std::string repeated_vertex_failure(std::uint32_t ball);
std::string sliver_failure(std::uint32_t ball, const Vec3& p0, const Vec3& p1, const Vec3& p2, double bound);

// The first ball flagged in `exposed` that no triangle lies on, or kNone. build_mesh asks
// it after the patch stage: the clean-up may then collapse a patch smaller than the merge
// distance away.
std::uint32_t exposed_ball_without_triangle(const std::vector<std::uint8_t>& exposed,
                                            const std::vector<std::uint32_t>& triangle_ball);

// Checks that the mesh is closed, edge- and vertex-manifold and consistently oriented; that
// its shells facing out and in and its genus equal the complex's components, voids and
// tunnels; and that no triangle is a sliver.
// `hooks` may run the per-vertex work in parallel; the result does not depend on it.
SelfCheckResult check_built_mesh(const SelfCheckInput& in, const ContextHooks& hooks);

}  // namespace ballmesh::detail
