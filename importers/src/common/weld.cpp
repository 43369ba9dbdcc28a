// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/weld.h"

#include <array>
#include <cstdint>
#include <map>
#include <vector>

namespace ballmesh::importers::detail {

void weld_equal_positions(Mesh& out) {
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> remap(out.vertex_count());
  std::vector<double> welded;
  for (std::size_t v = 0; v < out.vertex_count(); ++v) {
    const std::array<double, 3> key{out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2]};
    const auto [it, added] = index.emplace(key, std::uint32_t(welded.size() / 3));
    if (added) welded.insert(welded.end(), key.begin(), key.end());
    remap[v] = it->second;
  }
  for (std::uint32_t& t : out.triangles) t = remap[t];
  out.positions.swap(welded);
}

}  // namespace ballmesh::importers::detail
