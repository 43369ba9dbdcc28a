// SPDX-License-Identifier: GPL-3.0-or-later
// Text balls, one "x y z r [name ...]" per line (the MSMS .xyzr convention); blank lines and
// lines starting with '#' are skipped.
#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

bool parse_xyzr_line(std::string_view line, double b[4], std::string& error) {
  static const char* names[4] = {"x", "y", "z", "r"};
  error.clear();
  const std::string_view t = trim(line);
  if (t.empty() || t.front() == '#') return false;
  const auto fields = split(t);
  for (int c = 0; c < 4; ++c)
    if (c >= int(fields.size()) || !to_double(fields[std::size_t(c)], b[c])) {
      error = std::string("expected a number for ") + names[c] + " (lines are 'x y z r')";
      return true;
    }
  if (const char* bad = ball_value_error(b)) error = bad;
  return true;
}

void parse_xyzr(const Source& src, Balls& out, ImportReport& report) {
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  std::string_view line;
  std::string error;
  while (lines.next(line)) {
    double b[4];
    if (!parse_xyzr_line(line, b, error)) continue;
    if (!error.empty()) lines.fail(error);
    out.xyzr.insert(out.xyzr.end(), b, b + 4);
  }
  (void)report;
}

}  // namespace ballmesh::importers::detail
