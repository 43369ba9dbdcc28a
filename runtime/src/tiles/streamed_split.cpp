// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiles/streamed_split.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

namespace ballmesh::detail {
namespace {

// (coordinate, id) as one unsigned 96-bit number in the same order: the double's bits made
// monotonic (its sign bit flipped, or all bits when negative), the id below them. -0 counts
// as +0, as the comparison of doubles has them equal.
__extension__ typedef unsigned __int128 Key;  // GCC's and Clang's
constexpr int kKeyBits = 96;
constexpr int kDigitBits = 12;
constexpr std::size_t kBuckets = std::size_t(1) << kDigitBits;

Key make_key(double x, std::uint32_t id) {
  if (x == 0) x = 0.0;
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  u = (u >> 63) ? ~u : (u | (std::uint64_t(1) << 63));
  return (Key(u) << 32) | id;
}

double key_coordinate(Key k) {
  std::uint64_t u = std::uint64_t(k >> 32);
  u = (u >> 63) ? (u & ~(std::uint64_t(1) << 63)) : ~u;
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

template <class F>
Status run_pass(const BallPass& pass, F& f) {
  return pass.run(
      pass.user, [](void* user, std::uint32_t id, const Vec3& c) { (*static_cast<F*>(user))(id, c); }, &f);
}

// The selection of one part's cut ball: the keys with `prefix` in their top `digits` digits
// hold it, `want` of them below it.
struct Selection {
  Key prefix = 0;
  int digits = 0;
  std::uint64_t want = 0;
  bool collect = false, done = false;
  std::vector<Key> keys;
  Key cut = 0;
};

}  // namespace

Status split_streaming(const BallPass& pass, std::uint64_t balls, std::uint32_t tiles, std::uint64_t memory_bytes,
                       SplitTree& out) {
  using Node = SplitTree::Node;
  out = SplitTree{};
  Node root;
  root.tiles = std::max<std::uint32_t>(tiles, 1);
  root.count = balls;
  out.nodes.push_back(root);
  auto splits = [](const Node& n) { return n.tiles > 1 && n.count > 1; };
  std::vector<std::uint32_t> frontier;
  if (splits(out.nodes[0])) frontier.push_back(0);

  for (std::uint32_t depth = 0; !frontier.empty(); ++depth) {
    const std::size_t parts = frontier.size();
    std::vector<std::int32_t> slot(out.nodes.size(), -1);
    for (std::size_t s = 0; s < parts; ++s) slot[frontier[s]] = std::int32_t(s);

    // Each part's box of centres, and the axis it is cut across: its longest side.
    std::vector<Vec3> lo(parts, Vec3(HUGE_VAL)), hi(parts, Vec3(-HUGE_VAL));
    auto boxes = [&](std::uint32_t id, const Vec3& c) {
      const std::int32_t s = slot[out.descend(c, id, depth)];
      if (s < 0) return;
      lo[std::size_t(s)] = glm::min(lo[std::size_t(s)], c);
      hi[std::size_t(s)] = glm::max(hi[std::size_t(s)], c);
    };
    if (Status st = run_pass(pass, boxes); !st.ok()) return st;
    std::vector<Selection> select(parts);
    std::vector<int> axis(parts);
    for (std::size_t s = 0; s < parts; ++s) {
      const Node& n = out.nodes[frontier[s]];
      const Vec3 size = hi[s] - lo[s];
      axis[s] = size.x >= size.y && size.x >= size.z ? 0 : size.y >= size.z ? 1 : 2;
      const std::uint32_t left_tiles = n.tiles / 2;
      select[s].want = n.count * left_tiles / n.tiles;  // below 2^63: balls < 2^32, tiles / 2 < 2^31
    }

    // Radix selection of the parts' cut balls, a digit a pass, until a part's candidates are
    // few enough to hold (a part already that small is held at once: deep in the tree, all
    // are). The parts go in batches whose histograms (32 KiB a part) and held candidates
    // (16 bytes each) fit in `memory_bytes`, one batch after another: with many small tiles
    // a level then takes more passes, not more memory.
    const std::uint64_t limit = std::max<std::uint64_t>(4096, memory_bytes / sizeof(Key) / parts);
    for (std::size_t s = 0; s < parts; ++s) select[s].collect = out.nodes[frontier[s]].count <= limit;
    auto cost = [&](std::size_t s) {
      return select[s].collect ? out.nodes[frontier[s]].count * sizeof(Key)
                               : std::max<std::uint64_t>(kBuckets * sizeof(std::uint64_t), limit * sizeof(Key));
    };
    std::vector<std::uint32_t> row(parts, 0);
    std::vector<std::uint64_t> histogram;
    for (std::size_t first = 0; first < parts;) {
      std::size_t last = first;
      for (std::uint64_t used = 0; last < parts && (last == first || used + cost(last) <= memory_bytes); ++last)
        used += cost(last);
      for (;;) {
        bool pending = false;
        std::size_t rows = 0;
        for (std::size_t s = first; s < last; ++s) {
          pending = pending || !select[s].done;
          if (!select[s].done && !select[s].collect) row[s] = std::uint32_t(rows++);
        }
        if (!pending) break;
        histogram.assign(rows * kBuckets, 0);
        auto count = [&](std::uint32_t id, const Vec3& c) {
          const std::int32_t s = slot[out.descend(c, id, depth)];
          if (s < std::int32_t(first) || s >= std::int32_t(last)) return;
          Selection& x = select[std::size_t(s)];
          if (x.done) return;
          const Key key = make_key(c[axis[std::size_t(s)]], id);
          if ((key >> (kKeyBits - kDigitBits * x.digits)) != x.prefix) return;
          if (x.collect) {
            x.keys.push_back(key);
          } else {
            const std::size_t digit = std::size_t(key >> (kKeyBits - kDigitBits * (x.digits + 1))) & (kBuckets - 1);
            ++histogram[std::size_t(row[std::size_t(s)]) * kBuckets + digit];
          }
        };
        if (Status st = run_pass(pass, count); !st.ok()) return st;
        for (std::size_t s = first; s < last; ++s) {
          Selection& x = select[s];
          if (x.done) continue;
          if (x.collect) {
            if (x.want >= x.keys.size()) return {StatusCode::Internal, "the streamed split lost a part's cut ball"};
            std::nth_element(x.keys.begin(), x.keys.begin() + std::ptrdiff_t(x.want), x.keys.end());
            x.cut = x.keys[std::size_t(x.want)];
            std::vector<Key>().swap(x.keys);
            x.done = true;
            continue;
          }
          const std::uint64_t* h = &histogram[std::size_t(row[s]) * kBuckets];
          std::size_t b = 0;
          while (b < kBuckets && h[b] <= x.want) x.want -= h[b++];
          if (b == kBuckets) return {StatusCode::Internal, "the streamed split counted fewer balls than a part holds"};
          x.prefix = (x.prefix << kDigitBits) | Key(b);
          ++x.digits;
          if (x.digits * kDigitBits == kKeyBits) {  // the whole key: one ball
            x.cut = x.prefix;
            x.done = true;
          } else if (h[b] <= limit) {
            x.collect = true;
          }
        }
      }
      first = last;
    }

    // The cuts, and the parts below them.
    std::vector<std::uint32_t> next;
    for (std::size_t s = 0; s < parts; ++s) {
      const std::uint32_t at = frontier[s];
      Node left, right;
      {
        const Node& n = out.nodes[at];
        left.tile = n.tile;
        left.tiles = n.tiles / 2;
        right.tile = n.tile + left.tiles;
        right.tiles = n.tiles - left.tiles;
        const std::uint64_t rank = n.count * left.tiles / n.tiles;
        left.count = rank;
        right.count = n.count - rank;
      }
      const std::uint32_t li = std::uint32_t(out.nodes.size());
      out.nodes.push_back(left);
      out.nodes.push_back(right);
      Node& n = out.nodes[at];
      n.axis = axis[s];
      n.cut = key_coordinate(select[s].cut);
      n.cut_id = std::uint32_t(select[s].cut & 0xFFFFFFFFu);
      n.left = li;
      n.right = li + 1;
      for (const std::uint32_t c : {li, li + 1})
        if (splits(out.nodes[c])) next.push_back(c);
    }
    frontier.swap(next);
  }

  out.tile_leaf.assign(root.tiles, ~0u);
  for (std::uint32_t k = 0; k < out.nodes.size(); ++k)
    if (out.nodes[k].axis < 0) out.tile_leaf[out.nodes[k].tile] = k;
  for (const std::uint32_t leaf : out.tile_leaf)
    if (leaf == ~0u) return {StatusCode::Internal, "the streamed split left a tile without balls"};
  return Status::success();
}

}  // namespace ballmesh::detail
