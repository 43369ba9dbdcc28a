// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/importers/xyzr.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <new>
#include <sstream>

namespace ballmesh::importers {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Reads one number at `pos`, skipping leading blanks. Accepts an optional '+'.
bool next_number(std::string_view line, std::size_t& pos, double& value) {
  while (pos < line.size() && is_space(line[pos])) ++pos;
  if (pos >= line.size()) return false;
  std::size_t start = pos;
  if (line[start] == '+') ++start;
  const auto res = std::from_chars(line.data() + start, line.data() + line.size(), value);
  if (res.ec != std::errc() && res.ec != std::errc::result_out_of_range) return false;
  const std::size_t end = std::size_t(res.ptr - line.data());
  if (end < line.size() && !is_space(line[end])) return false;  // "1.5abc"
  if (res.ec == std::errc::result_out_of_range) value = HUGE_VAL;  // reported as not finite
  pos = end;
  return true;
}

}  // namespace

Status parse_xyzr(std::string_view text, const std::string& name, Balls& out,
                  ImportReport* report) noexcept {
  try {
    out.xyzr.clear();
    ImportReport local;
    std::size_t line_no = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      const std::string_view line = text.substr(pos, eol - pos);
      pos = eol + 1;
      ++line_no;
      const std::string where = name + ":" + std::to_string(line_no) + ": ";
      if (line.find('\0') != std::string_view::npos) {
        out.xyzr.clear();
        return {StatusCode::ParseError, where + "binary data (a NUL byte); expected text lines 'x y z r'"};
      }
      std::size_t k = 0;
      while (k < line.size() && is_space(line[k])) ++k;
      if (k == line.size() || line[k] == '#') {
        ++local.skipped_lines;
        continue;
      }
      double v[4];
      std::size_t at = 0;
      for (int c = 0; c < 4; ++c) {
        if (!next_number(line, at, v[c])) {
          out.xyzr.clear();
          static const char* names[4] = {"x", "y", "z", "r"};
          return {StatusCode::ParseError,
                  where + "expected a number for " + names[c] + " (lines are 'x y z r')"};
        }
      }
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(v[c])) {
          out.xyzr.clear();
          return {StatusCode::ParseError, where + "coordinate is not a finite number"};
        }
      if (!std::isfinite(v[3]) || !(v[3] > 0)) {
        out.xyzr.clear();
        return {StatusCode::ParseError, where + "expected a finite radius > 0"};
      }
      out.xyzr.insert(out.xyzr.end(), v, v + 4);
    }
    if (out.xyzr.empty()) return {StatusCode::ParseError, name + ": no balls in the file"};
    local.balls = out.size();
    if (report) *report = local;
    return Status::success();
  } catch (const std::bad_alloc&) {
    out.xyzr.clear();
    return {StatusCode::OutOfMemory, name + ": out of memory"};
  } catch (...) {
    out.xyzr.clear();
    return {StatusCode::Internal, name + ": unexpected error while parsing"};
  }
}

Status read_xyzr_file(const std::string& path, Balls& out, ImportReport* report) noexcept {
  try {
    out.xyzr.clear();
    std::ifstream in(path, std::ios::binary);
    if (!in) return {StatusCode::IoError, path + ": cannot open for reading"};
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) return {StatusCode::IoError, path + ": read error"};
    return parse_xyzr(buffer.str(), path, out, report);
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, path + ": out of memory"};
  } catch (...) {
    return {StatusCode::IoError, path + ": cannot read"};
  }
}

}  // namespace ballmesh::importers
