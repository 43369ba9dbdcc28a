// SPDX-License-Identifier: GPL-3.0-or-later
// What every text importer needs: lines with numbers, bounded; numbers without locale;
// errors that name the source and the line; skip counts.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <ballmesh/importers/import.h>

namespace ballmesh::importers::detail {

// Thrown inside a parser, turned into a ParseError status at the boundary.
struct ParseFailure {
  std::string message;
};

class Lines {
 public:
  Lines(std::string_view text, const std::string& name, std::size_t max_line_bytes)
      : text_(text), name_(name), max_line_(max_line_bytes) {}

  // The next line without its end (\n, \r\n or \r), false at the end.
  bool next(std::string_view& line);
  std::size_t number() const { return number_; }  // 1-based, of the last line returned
  const std::string& name() const { return name_; }
  // "name:line: what" as a ParseFailure.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string_view text_;
  const std::string& name_;
  std::size_t max_line_;
  std::size_t pos_ = 0, number_ = 0;
};

// Splits on blanks (space, tab, \v, \f) or on `delimiter` when it is not ' '.
std::vector<std::string_view> split(std::string_view line, char delimiter = ' ');
std::string_view trim(std::string_view s);
bool is_blank(std::string_view s);

// A number in C syntax ("1", "-2.5e3", "+.5"); false for anything else, including trailing
// characters. Overflow gives ±inf (callers reject non-finite values).
bool to_double(std::string_view s, double& out);
bool to_size(std::string_view s, std::size_t& out);

// The file name's extension in lower case, without the dot ("" when none).
std::string lower_extension(std::string_view path);

// Counts skipped records by reason; fills the report in first-seen order.
class Skips {
 public:
  void add(const std::string& reason, std::size_t n = 1);
  void write(ImportReport& report) const;

 private:
  std::vector<std::pair<std::string, std::size_t>> counts_;
};

// Appends a ball, rejecting non-finite values and radii <= 0 as `lines.fail` would.
void add_ball(Balls& out, const double xyzr[4], const Lines& lines);
// What add_ball refuses in a ball (a coordinate or radius not finite, a radius <= 0), or null.
const char* ball_value_error(const double xyzr[4]);

}  // namespace ballmesh::importers::detail
