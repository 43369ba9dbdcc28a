// SPDX-License-Identifier: GPL-3.0-or-later
// The .xyzr format read a piece at a time (ballmesh/importers/ball_stream.h). The rules are
// parse_xyzr's (xyzr.cpp) and the line splitting Lines' (common/text.cpp): \n, \r\n or \r
// ends a line, a NUL byte is binary data, a line may not exceed max_line_bytes.
#include <ballmesh/importers/ball_stream.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <new>
#include <string_view>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers {

XyzrStream::XyzrStream(const std::string& path, const ImportOptions& options) noexcept
    : max_line_(options.max_line_bytes) {
  try {
    path_ = path;
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) status_ = {StatusCode::IoError, path + ": cannot open for reading"};
    else {
      std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
      if (std::fseek(file_, 0, SEEK_END) == 0) size_ = std::ftell(file_);
      std::rewind(file_);
    }
  } catch (...) {
    status_ = Status::failure(StatusCode::OutOfMemory, "out of memory");
  }
}

XyzrStream::~XyzrStream() {
  if (file_) std::fclose(file_);
}

// The next line without its end, false at the end of the file (or on a failure, set).
bool XyzrStream::next_line(std::string& line) {
  line.clear();
  int c = getc_unlocked(file_);
  if (c == EOF) {
    if (std::ferror(file_)) status_ = {StatusCode::IoError, path_ + ": read error"};
    return false;
  }
  ++line_number_;
  auto fail = [&](const std::string& what) {
    status_ = {StatusCode::ParseError, path_ + ":" + std::to_string(line_number_) + ": " + what};
    return false;
  };
  for (; c != EOF && c != '\n' && c != '\r'; c = getc_unlocked(file_)) {
    if (line.size() == max_line_) return fail("line longer than " + std::to_string(max_line_) + " bytes");
    line.push_back(char(c));
  }
  if (c == '\r') {
    const int after = getc_unlocked(file_);
    if (after != '\n' && after != EOF) ungetc(after, file_);
  }
  if (c == EOF && std::ferror(file_)) {
    status_ = {StatusCode::IoError, path_ + ": read error"};
    return false;
  }
  if (line.find('\0') != std::string::npos) return fail("binary data (a NUL byte); expected text");
  return true;
}

std::size_t XyzrStream::read(double* xyzr, std::size_t max) noexcept {
  if (!status_.ok() || !file_) return 0;
  try {
    std::size_t got = 0;
    std::string error;
    while (got < max && next_line(line_)) {
      if (!detail::parse_xyzr_line(line_, xyzr + 4 * got, error)) continue;
      if (!error.empty()) {
        status_ = {StatusCode::ParseError, path_ + ":" + std::to_string(line_number_) + ": " + error};
        return 0;
      }
      ++got;
    }
    if (!status_.ok()) return 0;
    balls_ += got;
    if (got == 0 && balls_ == 0)
      status_ = {StatusCode::ParseError, path_ + (line_number_ == 0 ? ": the file is empty" : ": no balls in the file")};
    return got;
  } catch (const std::bad_alloc&) {
    status_ = Status::failure(StatusCode::OutOfMemory, path_, ": out of memory");
  } catch (...) {
    status_ = Status::failure(StatusCode::Internal, path_, ": unexpected error while parsing");
  }
  return 0;
}

double XyzrStream::fraction_read() const noexcept {
  if (!file_ || size_ <= 0) return 0;
  const long at = std::ftell(file_);
  return at <= 0 ? 0.0 : std::min(1.0, double(at) / double(size_));
}

bool reads_as_xyzr(const std::string& path, const ImportOptions& options) noexcept {
  try {
    if (options.format != Format::Auto) return options.format == Format::Xyzr;
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::string head(std::size_t(1) << 16, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    return detect_format(path, head) == Format::Xyzr;
  } catch (...) {
    return false;
  }
}

}  // namespace ballmesh::importers
