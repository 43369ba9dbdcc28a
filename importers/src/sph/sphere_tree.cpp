// SPDX-License-Identifier: GPL-3.0-or-later
// Sphere trees of Bradshaw and O'Sullivan's toolkit (.sph): a first line "levels degree",
// then every node of the complete degree-ary tree breadth-first (1, d, d², ... lines per
// level), each "x y z r [more numbers]"; r <= 0 marks an unused node. Anything after the
// nodes (the toolkit's "Options :" report) is ignored.
#include <string>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_sphere_tree(const Source& src, Balls& out, ImportReport& report) {
  const SphereTreeOptions& o = src.options.sphere_tree;
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  Skips skips;
  std::string_view line;
  while (lines.next(line) && is_blank(line)) {
  }
  const auto head = split(line);
  std::size_t levels = 0, degree = 0;
  if (head.size() < 2 || !to_size(head[0], levels) || !to_size(head[1], degree) || levels == 0 ||
      degree == 0)
    lines.fail("expected 'levels degree' (two positive integers)");
  // The tree must fit in the file: every node is a line of at least 8 bytes.
  const std::size_t max_nodes = src.bytes.size() / 8 + 1;
  std::size_t total = 0, per_level = 1;
  std::vector<std::size_t> level_start;
  for (std::size_t l = 0; l < levels; ++l) {
    level_start.push_back(total);
    total += per_level;
    if (total > max_nodes || (l + 1 < levels && per_level > max_nodes / degree))
      lines.fail("a tree of " + std::to_string(levels) + " levels of degree " +
                 std::to_string(degree) + " has more nodes than the file can hold");
    per_level *= degree;
  }
  level_start.push_back(total);
  if (o.level >= int(levels))
    lines.fail("level " + std::to_string(o.level) + " requested; the tree has levels 0 to " +
               std::to_string(levels - 1));
  const std::size_t want = o.level < 0 ? levels - 1 : std::size_t(o.level);
  const std::size_t first = o.inner_nodes ? 0 : level_start[want], last = level_start[want + 1];
  for (std::size_t node = 0; node < last; ++node) {
    if (!lines.next(line))
      lines.fail("the file ends after " + std::to_string(node) + " of " + std::to_string(total) +
                 " nodes");
    if (node < first) continue;
    const auto f = split(line);
    double b[4];
    for (int k = 0; k < 4; ++k)
      if (k >= int(f.size()) || !to_double(f[std::size_t(k)], b[k]))
        lines.fail("expected a node 'x y z r [occupancy ...]'");
    if (!(b[3] > 0)) {
      skips.add("unused node (r <= 0)");
      continue;
    }
    add_ball(out, b, lines);
  }
  skips.write(report);
}

}  // namespace ballmesh::importers::detail
