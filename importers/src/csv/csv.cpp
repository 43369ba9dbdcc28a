// SPDX-License-Identifier: GPL-3.0-or-later
// CSV with a header row naming the x, y, z and radius columns (r, radius, rad; any case,
// quotes allowed), other columns ignored. The delimiter is the first of ',', ';' or tab
// found in the header. Blank lines and '#' lines are skipped. An optional `joint` column gives
// each ball's joint (an index >= 0): the rig is then a flat skeleton of identity joints, one
// per index up to the largest, for engine tools that pose the joints themselves.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {
namespace {

std::string unquote_lower(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    s = s.substr(1, s.size() - 2);
  std::string out(trim(s));
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

}  // namespace

void parse_csv(const Source& src, Balls& out, ImportReport& report) {
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  std::string_view line;
  bool have_header = false;
  char delim = ',';
  std::size_t col[4] = {0, 0, 0, 0}, columns = 0;
  std::size_t joint_col = 0;
  bool have_joint = false;
  std::vector<std::uint32_t> joints;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (!have_header) {
      delim = t.find(',') != std::string_view::npos   ? ','
              : t.find(';') != std::string_view::npos ? ';'
              : t.find('\t') != std::string_view::npos ? '\t'
                                                       : ',';
      const auto names = split(t, delim);
      columns = names.size();
      bool found[4] = {false, false, false, false};
      for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string n = unquote_lower(names[i]);
        int which = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2
                    : (n == "r" || n == "radius" || n == "rad") ? 3 : -1;
        if (n == "joint") {
          if (have_joint) lines.fail("column 'joint' named twice in the header");
          have_joint = true;
          joint_col = i;
        }
        if (which < 0) continue;
        if (found[which]) lines.fail("column '" + n + "' named twice in the header");
        found[which] = true;
        col[which] = i;
      }
      for (int k = 0; k < 4; ++k)
        if (!found[k])
          lines.fail(std::string("the header has no '") + "xyzr"[k] +
                     (k == 3 ? "' (or 'radius') column" : "' column") +
                     "; expected a header naming x, y, z and r");
      have_header = true;
      continue;
    }
    const auto fields = split(t, delim);
    if (fields.size() != columns)
      lines.fail("expected " + std::to_string(columns) + " fields as in the header, found " +
                 std::to_string(fields.size()));
    double b[4];
    static const char* names[4] = {"x", "y", "z", "r"};
    for (int k = 0; k < 4; ++k)
      if (!to_double(fields[col[k]], b[k]))
        lines.fail(std::string("expected a number in column ") + names[k]);
    if (have_joint) {
      double j;
      if (!to_double(fields[joint_col], j) || !(j >= 0) || j != std::floor(j) || j > 65535)
        lines.fail("expected a joint index (an integer from 0 to 65535) in column joint");
      joints.push_back(std::uint32_t(j));
    }
    add_ball(out, b, lines);
  }
  if (have_joint && !joints.empty()) {
    Rig rig;
    const std::uint32_t count = *std::max_element(joints.begin(), joints.end()) + 1;
    rig.nodes.resize(count);
    for (std::uint32_t j = 0; j < count; ++j) {
      rig.nodes[j].name = "joint " + std::to_string(j);
      rig.roots.push_back(j);
      rig.joints.push_back(j);
    }
    rig.ball_nodes = joints;
    rig.ball_local = out.xyzr;
    out.joints = std::move(joints);
    if (src.rig) *src.rig = std::move(rig);
  }
  if (!have_header) throw ParseFailure{src.name + ": no header line (expected one naming x, y, z and r)"};
  (void)report;
}

}  // namespace ballmesh::importers::detail
