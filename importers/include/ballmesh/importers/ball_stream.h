// SPDX-License-Identifier: GPL-3.0-or-later
// Balls of a file read a piece at a time, for inputs larger than memory (a tile plan of
// 10^8 balls and more: ballmesh/tiles.h, plan_tiles_streaming). Only the .xyzr text format
// streams: every other format is read whole by import_balls_file.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

#include <ballmesh/importers/import.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

// An .xyzr file ("x y z r [name ...]" per line; blank lines and '#' lines skipped) read front
// to back: the balls, rules and messages ("file:line: what") of import_balls_file with
// Format::Xyzr, without its max_bytes limit (max_line_bytes still holds).
class XyzrStream {
 public:
  XyzrStream(const std::string& path, const ImportOptions& options = {}) noexcept;
  ~XyzrStream();
  XyzrStream(const XyzrStream&) = delete;
  XyzrStream& operator=(const XyzrStream&) = delete;

  // Up to `max` balls (x, y, z, r) into `xyzr`: how many, 0 at the end of the file or on an
  // error (status() then says which). The end of a file without a ball is an error too.
  std::size_t read(double* xyzr, std::size_t max) noexcept;
  const Status& status() const { return status_; }
  std::size_t balls() const { return balls_; }
  // How far through the file the balls read so far reach, 0 to 1.
  double fraction_read() const noexcept;

 private:
  bool next_line(std::string& line);
  std::string path_;
  std::size_t max_line_;
  std::FILE* file_ = nullptr;
  std::size_t line_number_ = 0, balls_ = 0;
  long size_ = 0;
  std::string line_;
  Status status_ = Status::success();
};

// Whether `path` is read as .xyzr by import_balls_file with `options`: the format given, or
// else detected from its first 64 KiB and its name.
bool reads_as_xyzr(const std::string& path, const ImportOptions& options) noexcept;

}  // namespace ballmesh::importers
