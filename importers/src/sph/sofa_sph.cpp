// SPDX-License-Identifier: GPL-3.0-or-later
// SOFA collision spheres: "sph 1.0", optional "nums N", then "sphe <index> x y z r" lines;
// '#' comments (commented-out spheres are not read).
#include <string>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_sofa_sph(const Source& src, Balls& out, ImportReport& report) {
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  std::string_view line;
  bool header = false;
  std::size_t declared = 0;
  bool have_declared = false;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto f = split(t);
    if (!header) {
      if (f[0] != "sph") lines.fail("expected the header 'sph 1.0'");
      header = true;
      continue;
    }
    if (f[0] == "nums") {
      if (f.size() != 2 || !to_size(f[1], declared)) lines.fail("expected 'nums N'");
      have_declared = true;
      continue;
    }
    if (f[0] != "sphe") lines.fail("expected 'sphe index x y z r' or 'nums N'");
    if (f.size() < 6) lines.fail("expected 'sphe index x y z r'");
    double b[4];
    for (int k = 0; k < 4; ++k)
      if (!to_double(f[std::size_t(k) + 2], b[k])) lines.fail("expected numbers x y z r after the index");
    add_ball(out, b, lines);
  }
  if (!header) throw ParseFailure{src.name + ": no 'sph 1.0' header"};
  if (have_declared && declared != out.size())
    report.notes.push_back("'nums " + std::to_string(declared) + "' but " +
                           std::to_string(out.size()) + " spheres read");
}

}  // namespace ballmesh::importers::detail
