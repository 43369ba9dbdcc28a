// SPDX-License-Identifier: GPL-3.0-or-later
// Text balls, one "x y z r [name ...]" per line (the MSMS .xyzr convention); blank lines and
// lines starting with '#' are skipped.
#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_xyzr(const Source& src, Balls& out, ImportReport& report) {
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  std::string_view line;
  static const char* names[4] = {"x", "y", "z", "r"};
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto fields = split(t);
    double b[4];
    for (int c = 0; c < 4; ++c)
      if (c >= int(fields.size()) || !to_double(fields[std::size_t(c)], b[c]))
        lines.fail(std::string("expected a number for ") + names[c] + " (lines are 'x y z r')");
    add_ball(out, b, lines);
  }
  (void)report;
}

}  // namespace ballmesh::importers::detail
