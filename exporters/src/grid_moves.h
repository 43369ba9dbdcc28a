// SPDX-License-Identifier: GPL-3.0-or-later
// Moving mesh vertices between points of the integer grid positions are rounded to, each with
// all its copies (a mesh vertex split for its normals), only where every triangle around it
// stays a proper one: not flat, not turned over against the original, and no other vertex
// already on the target point. The exporter's passes after rounding (parting merged vertices,
// unfolding turned-over triangles, pushing vertices outwards) are built on it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vertex_streams.h"

namespace ballmesh::exporters::detail {

class GridVertexMoves {
 public:
  using Point = std::array<std::int64_t, 3>;
  struct Range {  // a run of indices in one of the flat lists below
    const std::uint32_t *first, *last;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
    std::size_t size() const { return std::size_t(last - first); }
    std::uint32_t operator[](std::size_t k) const { return first[k]; }
  };

  // The mesh's structure (which stream vertices are copies of one mesh vertex, the triangles
  // around each, the original triangles' normals), built once for every grid tried; `vs`
  // outlives this object and its triangles do not change while it is used.
  explicit GridVertexMoves(const VertexStreams& vs);
  // Works on `q` (3 grid coordinates per stream vertex, step `quantum`, relative to
  // vs.origin) from now on: moves write into it. `q` outlives the binding.
  void bind(double quantum, std::vector<std::int16_t>& q);

  std::size_t triangle_count() const { return original_normal_.size(); }
  // Mesh vertices (slots), each with its stream copies; `slot(i)` is stream vertex i's.
  std::size_t slot_count() const { return copy_start_.size() - 1; }
  std::uint32_t slot(std::uint32_t i) const { return slot_of_stream_[i]; }
  Range copies(std::uint32_t slot) const { return range(copy_start_, copy_list_, slot); }
  // The original triangle's area vector (twice its area, along its normal).
  const std::array<double, 3>& original_normal(std::uint32_t t) const { return original_normal_[t]; }
  Point stored(std::uint32_t i) const { return Point{(*q_)[3 * i], (*q_)[3 * i + 1], (*q_)[3 * i + 2]}; }
  // Exact on the grid: the cross product of integer edges.
  Point stored_normal(std::uint32_t t) const;
  bool flat(std::uint32_t t) const { return stored_normal(t) == Point{0, 0, 0}; }
  // Not flat, and facing the way the original triangle faces.
  bool good(std::uint32_t t) const;
  // Whether some other mesh vertex is stored at stream vertex i's point.
  bool shared(std::uint32_t i) const;
  // The slots stored at g, in slot order.
  std::vector<std::uint32_t> slots_at(const Point& g) const;
  // The triangles around stream vertex i and its copies.
  Range fan(std::uint32_t i) const { return range(fan_start_, fan_list_, slot_of_stream_[i]); }
  // i's position in grid units.
  std::array<double, 3> position(std::uint32_t i) const;
  // Moves i and its copies to g when g is within the int16 range, no other mesh vertex is
  // there and every triangle of the fan is then good (`improve`: no good triangle of the fan
  // goes bad and more are good than before, a step in untangling a cluster of vertices
  // that rounded to one point); else leaves everything as it was.
  bool try_move(std::uint32_t i, const Point& g, bool improve = false);
  // Moves every slot of `slots` to its point of `targets` at once when the targets are
  // distinct, within range, held by no other slot, and every triangle around the group is
  // then good; else leaves everything as it was.
  bool try_move_group(const std::vector<std::uint32_t>& slots, const std::vector<Point>& targets);

 private:
  static std::uint64_t key(const Point& g);
  static Range range(const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& list, std::uint32_t k) {
    return Range{list.data() + start[k], list.data() + start[k + 1]};
  }
  void place(std::uint32_t slot, const Point& g);
  const VertexStreams& vs_;
  double quantum_ = 1;
  std::vector<std::int16_t>* q_ = nullptr;
  std::vector<std::uint32_t> slot_of_stream_;          // per stream vertex
  std::vector<std::uint32_t> copy_start_, copy_list_;  // per slot: its stream vertices
  std::vector<std::uint32_t> fan_start_, fan_list_;    // per slot: its triangles
  std::vector<std::array<double, 3>> original_normal_;  // per triangle
  // Grid point -> the slots stored there: an open-addressed table of points, each with the
  // head of a list threaded through next_in_point_ (a point rarely holds more than one).
  std::vector<std::uint64_t> point_keys_;
  std::vector<std::uint32_t> point_heads_;
  std::vector<std::uint32_t> next_in_point_;  // per slot
  std::size_t points_used_ = 0;
  std::size_t find_point(std::uint64_t key) const;  // its table index, or SIZE_MAX
  std::size_t add_point(std::uint64_t key);         // its table index, added when new
  void grow_points();
  void attach(std::uint32_t slot, const Point& g);
  void detach(std::uint32_t slot, const Point& g);
  bool empty_point(const Point& g) const;
};

}  // namespace ballmesh::exporters::detail
