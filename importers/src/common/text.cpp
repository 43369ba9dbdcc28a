// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/text.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace ballmesh::importers::detail {

bool Lines::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  ++number_;
  if (end - pos_ > max_line_) fail("line longer than " + std::to_string(max_line_) + " bytes");
  line = text_.substr(pos_, end - pos_);
  if (line.find('\0') != std::string_view::npos) fail("binary data (a NUL byte); expected text");
  if (end < text_.size() && text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n')
    ++end;
  pos_ = end + 1;
  return true;
}

void Lines::fail(const std::string& what) const {
  throw ParseFailure{name_ + ":" + std::to_string(number_) + ": " + what};
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

std::vector<std::string_view> split(std::string_view line, char delimiter) {
  std::vector<std::string_view> out;
  if (delimiter != ' ') {
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == delimiter) {
        out.push_back(trim(line.substr(start, i - start)));
        start = i + 1;
      }
    return out;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool to_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  if (r.ptr != s.data() + s.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    out = (s.front() == '-') ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  return r.ec == std::errc();
}

bool to_size(std::string_view s, std::size_t& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string lower_extension(std::string_view path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return "";
  std::string ext(path.substr(dot + 1));
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void Skips::add(const std::string& reason, std::size_t n) {
  for (auto& c : counts_)
    if (c.first == reason) {
      c.second += n;
      return;
    }
  counts_.emplace_back(reason, n);
}

void Skips::write(ImportReport& report) const {
  report.skip_reasons = counts_;
  report.skipped = 0;
  for (const auto& c : counts_) report.skipped += c.second;
}

const char* ball_value_error(const double b[4]) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(b[k])) return "coordinate is not a finite number";
  if (!std::isfinite(b[3]) || !(b[3] > 0)) return "expected a finite radius > 0";
  return nullptr;
}

void add_ball(Balls& out, const double b[4], const Lines& lines) {
  if (const char* error = ball_value_error(b)) lines.fail(error);
  out.xyzr.insert(out.xyzr.end(), b, b + 4);
}

}  // namespace ballmesh::importers::detail
