// SPDX-License-Identifier: GPL-3.0-or-later
#include "grid_moves.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace ballmesh::exporters::detail {

std::uint64_t GridVertexMoves::key(const Point& g) {
  return (std::uint64_t(std::uint16_t(g[0])) << 32) | (std::uint64_t(std::uint16_t(g[1])) << 16) |
         std::uint64_t(std::uint16_t(g[2]));
}

namespace {

constexpr std::uint64_t kNoPoint = ~std::uint64_t(0);  // keys use 48 bits: never a key
constexpr std::uint32_t kNoSlot = ~std::uint32_t(0);

std::size_t hash_point(std::uint64_t key) {  // splitmix64's finaliser
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ull;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebull;
  key ^= key >> 31;
  return std::size_t(key);
}

}  // namespace

std::size_t GridVertexMoves::find_point(std::uint64_t key) const {
  const std::size_t mask = point_keys_.size() - 1;
  for (std::size_t at = hash_point(key) & mask;; at = (at + 1) & mask) {
    if (point_keys_[at] == key) return at;
    if (point_keys_[at] == kNoPoint) return SIZE_MAX;
  }
}

std::size_t GridVertexMoves::add_point(std::uint64_t key) {
  if (2 * (points_used_ + 1) > point_keys_.size()) grow_points();
  const std::size_t mask = point_keys_.size() - 1;
  for (std::size_t at = hash_point(key) & mask;; at = (at + 1) & mask) {
    if (point_keys_[at] == key) return at;
    if (point_keys_[at] == kNoPoint) {
      point_keys_[at] = key;
      point_heads_[at] = kNoSlot;
      ++points_used_;
      return at;
    }
  }
}

// Twice the size; points whose list is empty are left behind.
void GridVertexMoves::grow_points() {
  std::vector<std::uint64_t> keys(std::max<std::size_t>(64, 2 * point_keys_.size()), kNoPoint);
  std::vector<std::uint32_t> heads(keys.size(), kNoSlot);
  std::swap(keys, point_keys_);
  std::swap(heads, point_heads_);
  points_used_ = 0;
  const std::size_t mask = point_keys_.size() - 1;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == kNoPoint || heads[k] == kNoSlot) continue;
    std::size_t at = hash_point(keys[k]) & mask;
    while (point_keys_[at] != kNoPoint) at = (at + 1) & mask;
    point_keys_[at] = keys[k];
    point_heads_[at] = heads[k];
    ++points_used_;
  }
}

void GridVertexMoves::attach(std::uint32_t slot, const Point& g) {
  const std::size_t at = add_point(key(g));
  next_in_point_[slot] = point_heads_[at];
  point_heads_[at] = slot;
}

void GridVertexMoves::detach(std::uint32_t slot, const Point& g) {
  const std::size_t at = find_point(key(g));
  if (at == SIZE_MAX) return;
  for (std::uint32_t* link = &point_heads_[at]; *link != kNoSlot; link = &next_in_point_[*link])
    if (*link == slot) {
      *link = next_in_point_[slot];
      return;
    }
}

bool GridVertexMoves::empty_point(const Point& g) const {
  const std::size_t at = find_point(key(g));
  return at == SIZE_MAX || point_heads_[at] == kNoSlot;
}

GridVertexMoves::GridVertexMoves(const VertexStreams& vs) : vs_(vs) {
  const std::size_t n = vs.vertex_count(), nt = vs.indices.size() / 3;
  // Copies of one mesh vertex move together: slots by source vertex, in first-seen order.
  std::uint32_t sources = 0;
  for (const std::uint32_t s : vs.source) sources = std::max(sources, s + 1);
  std::vector<std::uint32_t> slot_of_source(sources, UINT32_MAX);
  slot_of_stream_.resize(n);
  std::uint32_t slots = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t& s = slot_of_source[vs.source[i]];
    if (s == UINT32_MAX) s = slots++;
    slot_of_stream_[i] = s;
  }
  // Flat lists by counting: copies in stream order, fans in triangle order.
  copy_start_.assign(std::size_t(slots) + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++copy_start_[slot_of_stream_[i] + 1];
  for (std::size_t s = 0; s < slots; ++s) copy_start_[s + 1] += copy_start_[s];
  copy_list_.resize(n);
  {
    std::vector<std::uint32_t> at(copy_start_.begin(), copy_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) copy_list_[at[slot_of_stream_[i]]++] = i;
  }
  fan_start_.assign(std::size_t(slots) + 1, 0);
  auto corner_slot = [&](std::size_t t, int k) { return slot_of_stream_[vs.indices[3 * t + std::size_t(k)]]; };
  // A triangle with two corners of one slot (none in a proper mesh) is listed once for it.
  auto repeated = [&](std::size_t t, int k) {
    return (k > 0 && corner_slot(t, k) == corner_slot(t, 0)) || (k > 1 && corner_slot(t, k) == corner_slot(t, 1));
  };
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (!repeated(t, k)) ++fan_start_[corner_slot(t, k) + 1];
  for (std::size_t s = 0; s < slots; ++s) fan_start_[s + 1] += fan_start_[s];
  fan_list_.resize(fan_start_.back());
  {
    std::vector<std::uint32_t> at(fan_start_.begin(), fan_start_.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        if (!repeated(t, k)) fan_list_[at[corner_slot(t, k)]++] = std::uint32_t(t);
  }
  original_normal_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const float* a = &vs.positions[3 * std::size_t(vs.indices[3 * t])];
    const float* b = &vs.positions[3 * std::size_t(vs.indices[3 * t + 1])];
    const float* c = &vs.positions[3 * std::size_t(vs.indices[3 * t + 2])];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    original_normal_[t] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  }
  next_in_point_.assign(slots, kNoSlot);
}

void GridVertexMoves::bind(double quantum, std::vector<std::int16_t>& q) {
  quantum_ = quantum;
  q_ = &q;
  // Room for every slot's point and as many moves at a load of at most a half.
  std::size_t size = 64;
  while (size < 4 * slot_count()) size *= 2;
  point_keys_.assign(size, kNoPoint);
  point_heads_.assign(size, kNoSlot);
  points_used_ = 0;
  // Slots attach in reverse so that each point's list runs in slot order.
  for (std::uint32_t s = std::uint32_t(slot_count()); s-- > 0;) attach(s, stored(copies(s)[0]));
}

GridVertexMoves::Point GridVertexMoves::stored_normal(std::uint32_t t) const {
  const Point a = stored(vs_.indices[3 * t]), b = stored(vs_.indices[3 * t + 1]), c = stored(vs_.indices[3 * t + 2]);
  const Point u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return Point{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}

bool GridVertexMoves::good(std::uint32_t t) const {
  const Point s = stored_normal(t);
  if (s == Point{0, 0, 0}) return false;
  const auto& o = original_normal_[t];
  return double(s[0]) * o[0] + double(s[1]) * o[1] + double(s[2]) * o[2] > 0;
}

bool GridVertexMoves::shared(std::uint32_t i) const {
  const std::size_t at = find_point(key(stored(i)));
  if (at == SIZE_MAX) return false;
  for (std::uint32_t s = point_heads_[at]; s != kNoSlot; s = next_in_point_[s])
    if (s != slot_of_stream_[i]) return true;
  return false;
}

std::vector<std::uint32_t> GridVertexMoves::slots_at(const Point& g) const {
  std::vector<std::uint32_t> out;
  const std::size_t at = find_point(key(g));
  if (at != SIZE_MAX)
    for (std::uint32_t s = point_heads_[at]; s != kNoSlot; s = next_in_point_[s]) out.push_back(s);
  std::sort(out.begin(), out.end());
  return out;
}

std::array<double, 3> GridVertexMoves::position(std::uint32_t i) const {
  return {double(vs_.positions[3 * std::size_t(i)]) / quantum_, double(vs_.positions[3 * std::size_t(i) + 1]) / quantum_,
          double(vs_.positions[3 * std::size_t(i) + 2]) / quantum_};
}

void GridVertexMoves::place(std::uint32_t slot, const Point& g) {
  for (const std::uint32_t c : copies(slot))
    for (int a = 0; a < 3; ++a) (*q_)[3 * std::size_t(c) + std::size_t(a)] = std::int16_t(g[std::size_t(a)]);
}

bool GridVertexMoves::try_move(std::uint32_t i, const Point& g, bool improve) {
  const Point was = stored(i);
  if (g == was) return false;
  if (std::abs(g[0]) > 32767 || std::abs(g[1]) > 32767 || std::abs(g[2]) > 32767) return false;
  const std::uint32_t slot = slot_of_stream_[i];
  if (!empty_point(g)) return false;
  const Range f = fan(i);
  // At most 64 triangles' verdicts before the move, as bits (a fan is rarely over 12).
  std::uint64_t before = 0;
  if (improve) {
    if (f.size() > 64) return false;
    for (std::size_t k = 0; k < f.size(); ++k) before |= std::uint64_t(good(f[k])) << k;
  }
  place(slot, g);
  bool accept = true;
  if (improve) {
    std::size_t gained = 0;
    for (std::size_t k = 0; k < f.size() && accept; ++k) {
      const bool now = good(f[k]), then = (before >> k) & 1;
      accept = now || !then;
      gained += now && !then;
    }
    accept = accept && gained > 0;
  } else {
    accept = std::all_of(f.begin(), f.end(), [&](std::uint32_t t) { return good(t); });
  }
  if (!accept) {
    place(slot, was);
    return false;
  }
  detach(slot, was);
  attach(slot, g);
  return true;
}

bool GridVertexMoves::try_move_group(const std::vector<std::uint32_t>& slots, const std::vector<Point>& targets) {
  for (std::size_t a = 0; a < slots.size(); ++a) {
    const Point& g = targets[a];
    if (std::abs(g[0]) > 32767 || std::abs(g[1]) > 32767 || std::abs(g[2]) > 32767) return false;
    for (std::size_t b = 0; b < a; ++b)
      if (targets[b] == g) return false;
    for (const std::uint32_t s : slots_at(g))
      if (std::find(slots.begin(), slots.end(), s) == slots.end()) return false;
  }
  std::vector<Point> was;
  for (const std::uint32_t s : slots) was.push_back(stored(copies(s)[0]));
  for (std::size_t a = 0; a < slots.size(); ++a) place(slots[a], targets[a]);
  for (const std::uint32_t s : slots)
    for (const std::uint32_t t : range(fan_start_, fan_list_, s))
      if (!good(t)) {
        for (std::size_t a = 0; a < slots.size(); ++a) place(slots[a], was[a]);
        return false;
      }
  for (std::size_t a = 0; a < slots.size(); ++a) detach(slots[a], was[a]);
  for (std::size_t a = 0; a < slots.size(); ++a) attach(slots[a], targets[a]);
  return true;
}

}  // namespace ballmesh::exporters::detail
