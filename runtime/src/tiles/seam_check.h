// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh's check of its own output (mesh_self_check.h) for a joined mesh that is never
// held whole: fed one tile's owned triangles at a time, it checks there what lies within the
// tile and keeps what crosses a seam, which finish() checks once every tile is in.
//
// Why that covers the whole mesh. A vertex the tile does not flag as shared lies only on
// owned balls and only on owned triangles (run_tile), so every triangle around it, and every
// half-edge into or out of it, is in this tile: its fan (no edge twice the same way, every
// edge once back, the link one cycle) is checked here in full. A shared vertex's fan may
// span tiles: its half-edges are kept, under the vertex its copies weld to (the same weld as
// join_tile_outputs), and checked in finish(). An edge from a shared vertex to one that is
// not needs no look-up there: the triangle holding it holds the other, whose own fan check
// found the edge back. Shells are components of the tiles' parts (each tile's components)
// joined at welded vertices; a shell's volume about one of its vertices is the sum of its
// parts' volumes, each moved from its own origin (the volume of triangles about o' is that
// about o less (o' - o) . N / 6, N their summed corner cross products: exact in o, so a tiny
// shell in one part keeps the sign the whole-mesh check gives it).
//
// Two shared vertices of one tile with the same key would weld in the join but are two here;
// the fans around them would then fail the check here though the joined mesh might pass. That
// refuses, never accepts, and has not been seen (the joined mesh is the untiled one, whose
// vertices are distinct).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "detail/mesh_self_check.h"
#include "tiles/tile_run.h"

namespace ballmesh::detail {

class SeamCheck {
 public:
  explicit SeamCheck(double diagonal) : diagonal_(diagonal) {}

  // Tile k's owned triangles in `t` (canonical order; k one more than the tile before), with
  // the tile's balls (ids ascending, their rings and working-frame balls). False, with the
  // check's message in `why`, on a fault within the tile; `damaged` says when the fault is
  // one no tile writes (a triangle on a ball the tile does not own, a vertex no triangle uses).
  bool add_tile(std::uint32_t k, const TileOutput& t, const std::vector<std::uint32_t>& ids,
                const std::vector<std::uint8_t>& ring, const std::vector<Ball>& balls, std::string& why,
                bool& damaged);

  // Every tile in: the seams, the shells and their topology against `in`'s (its topology,
  // euler and filled voids as for a tiled build; its mesh pointers unused).
  SelfCheckResult finish(const SelfCheckInput& in);

  // After finish(): the welded vertex that vertex `local` of tile k, flagged shared there,
  // is one copy of, numbered 0, 1, ... over the whole mesh's welded vertices.
  std::uint32_t welded_vertex(std::uint32_t k, std::uint32_t local) const;
  std::uint64_t welded_vertices() const { return welded_count_; }
  // The tiles' vertices, welded copies counted once each: the joined mesh's vertex count.
  std::uint64_t vertex_count() const { return first_.back() - shared_copies_ + welded_count_; }

 private:
  struct SeamVertex {
    WeldKey key;
    std::uint32_t raw;   // first_[tile] + the tile's local index
    std::uint32_t part;  // the tile component it lies in
  };
  struct SeamHalfEdge {
    std::uint32_t from, to, link, ball;  // raw; for triangle (a, b, c): a -> b, link c
  };
  struct Part {
    Vec3 origin{0.0};          // a vertex of it
    double volume = 0;         // about origin
    Vec3 corners{0.0};         // sum of a x b + b x c + c x a, corners about origin
    std::int64_t twice_chi = 0;  // 2 per vertex not on a seam, less 1 per triangle
    std::uint64_t triangles = 0;
    Vec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
    std::uint32_t ball = 0;  // of its first triangle
  };
  std::size_t seam_slot(std::uint32_t raw) const;  // its place in seam_raw_, or seam_raw_.size()
  std::uint32_t weld(std::uint32_t raw) const;       // a seam vertex's raw to its weld's first raw

  double diagonal_;
  std::vector<std::uint64_t> first_{0};  // per tile: its first raw vertex
  std::vector<SeamVertex> seam_;
  std::vector<SeamHalfEdge> seam_edges_;
  std::vector<Part> parts_;
  // After finish(): per seam vertex (by raw, ascending) its weld's first raw and number.
  std::vector<std::uint32_t> seam_raw_, seam_weld_, seam_number_;
  std::uint64_t shared_copies_ = 0, welded_count_ = 0;
};

}  // namespace ballmesh::detail
