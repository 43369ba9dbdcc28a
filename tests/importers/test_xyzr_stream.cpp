// SPDX-License-Identifier: GPL-3.0-or-later
// importers::XyzrStream reads what import_balls_file reads from an .xyzr file, piece by piece:
// the same balls, or the same error message, on awkward files.
#include <catch2/catch.hpp>

#include <ballmesh/importers/ball_stream.h>
#include <ballmesh/importers/import.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace ballmesh;

namespace {

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = (std::filesystem::temp_directory_path() / ("ballmesh-xyzr-stream-" + name)).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Every ball the stream gives, in pieces of `piece`, and its final status.
Status stream_all(const std::string& path, std::size_t piece, std::vector<double>& xyzr,
                  const importers::ImportOptions& options = {}) {
  importers::XyzrStream stream(path, options);
  xyzr.clear();
  std::vector<double> buffer(4 * piece);
  for (std::size_t got; (got = stream.read(buffer.data(), piece)) > 0;)
    xyzr.insert(xyzr.end(), buffer.begin(), buffer.begin() + std::ptrdiff_t(4 * got));
  if (!stream.status().ok()) xyzr.clear();
  return stream.status();
}

}  // namespace

TEST_CASE("an xyzr stream reads the balls and errors the whole-file importer reads") {
  const std::vector<std::pair<const char*, std::string>> files = {
      {"plain", "0 0 0 1\n1 0 0 1\n"},
      {"no final newline", "0 0 0 1\n1 2 3 0.5"},
      {"crlf", "0 0 0 1\r\n1 2 3 0.5\r\n"},
      {"cr only", "0 0 0 1\r1 2 3 0.5\r"},
      {"comments blanks names tabs", "# header\n\n  0\t0 0 1 CA ALA\n#x\n   \n1e0 -2.5e-1 +.5 2 tail\n"},
      {"bad radius", "0 0 0 1\n0 0 0 -1\n"},
      {"zero radius", "0 0 0 1\n0 0 0 0\n"},
      {"not a number", "0 0 0 1\n0 0 x 1\n"},
      {"too few fields", "0 0 0 1\n0 0 0\n"},
      {"overflow", "0 0 1e999 1\n"},
      {"nan", "nan 0 0 1\n"},
      {"nul byte", std::string("0 0 0 1\n0 0", 11) + std::string(1, '\0') + " 0 1\n"},
      {"long line", "0 0 0 1\n" + std::string(300, ' ') + "0 0 0 1\n"},
      {"only comments", "# nothing\n\n"},
      {"empty", ""},
  };
  importers::ImportOptions options;
  options.format = importers::Format::Xyzr;
  options.max_line_bytes = 256;
  for (const auto& [name, bytes] : files) {
    INFO(name);
    const std::string path = write_file("case.xyzr", bytes);
    Balls whole;
    const Status w = importers::import_balls_file(path, options, whole);
    for (const std::size_t piece : {std::size_t(1), std::size_t(2), std::size_t(1000)}) {
      std::vector<double> streamed;
      const Status s = stream_all(path, piece, streamed, options);
      CHECK(s.ok() == w.ok());
      CHECK(s.message == w.message);
      CHECK(streamed == whole.xyzr);
    }
    std::filesystem::remove(path);
  }
}

TEST_CASE("an xyzr stream says how far through its file it is and names a missing file") {
  std::string bytes;
  for (int k = 0; k < 1000; ++k) bytes += std::to_string(k) + " 0 0 1\n";
  const std::string path = write_file("far.xyzr", bytes);
  importers::XyzrStream stream(path);
  CHECK(stream.fraction_read() == 0.0);
  std::vector<double> buffer(4 * 100);
  double last = 0;
  while (stream.read(buffer.data(), 100) > 0) {
    CHECK(stream.fraction_read() > last);
    last = stream.fraction_read();
  }
  CHECK(stream.status().ok());
  CHECK(stream.balls() == 1000);
  CHECK(last == 1.0);
  std::filesystem::remove(path);

  importers::XyzrStream missing("/nonexistent/balls.xyzr");
  CHECK(missing.status().code == StatusCode::IoError);
  CHECK(missing.status().message == "/nonexistent/balls.xyzr: cannot open for reading");
  CHECK(importers::reads_as_xyzr(write_file("detect.xyzr", "0 0 0 1\n"), {}));
  CHECK(!importers::reads_as_xyzr(write_file("detect.csv", "x,y,z,r\n0,0,0,1\n"), {}));
}
