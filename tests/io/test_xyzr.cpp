// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <string>

#include <ballmesh/importers/import.h>

using namespace ballmesh;
using importers::Format;

namespace {
Status parse_xyzr(const std::string& text, const std::string& name, Balls& out) {
  importers::ImportOptions o;
  o.format = Format::Xyzr;
  return importers::import_balls(text, name, o, out);
}
}  // namespace

TEST_CASE("xyzr reports bad lines with file and line", "[importers][xyzr][invalid]") {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case c : {Case{"", "f.xyzr: the file is empty"}, Case{"# only a comment\n", "no balls"},
                       Case{"0 0 0 1\n1 2 3\n", "f.xyzr:2: expected a number for r"},
                       Case{"0 0 x 1\n", "f.xyzr:1: expected a number for z"},
                       Case{"0 0 0 -1\n", "f.xyzr:1: expected a finite radius > 0"},
                       Case{"0 0 0 0\n", "f.xyzr:1: expected a finite radius > 0"},
                       Case{"nan 0 0 1\n", "f.xyzr:1: coordinate is not a finite"},
                       Case{"0 0 0 inf\n", "f.xyzr:1: expected a finite radius"},
                       Case{"0 0 0 1e999\n", "f.xyzr:1: expected a finite radius"},
                       Case{"0 0 0 1.5abc\n", "f.xyzr:1: expected a number for r"},
                       Case{"\n\n0 0 0 1\n0\x01 0 0 1\n", "f.xyzr:4: expected a number for x"}}) {
    Balls balls;
    const Status s = parse_xyzr(c.text, "f.xyzr", balls);
    INFO(c.text << " -> " << s.message);
    CHECK(s.code == StatusCode::ParseError);
    CHECK(s.message.find(c.expect) != std::string::npos);
    CHECK(balls.size() == 0);
  }
  Balls balls;
  const std::string binary("0 0 0 1\n\0\0\0", 11);
  CHECK(parse_xyzr(binary, "b", balls).message.find("b:2: binary data") != std::string::npos);
}

TEST_CASE("xyzr reads comments, names, signs and CRLF", "[importers][xyzr]") {
  Balls balls;
  importers::ImportReport report;
  REQUIRE(importers::import_balls_file(std::string(BALLMESH_TEST_DATA) + "/three.xyzr", {}, balls, &report).ok());
  CHECK(report.format == Format::Xyzr);
  CHECK(report.balls == 3);
  CHECK(balls.xyzr == std::vector<double>{0, 0, 0, 1, 1.5, 0, 0, 1.25, 2, 0.1, -3.5, 0.5});
  Balls crlf;
  REQUIRE(parse_xyzr("1 2 3 4\r\n5 6 7 8\r\n", "c", crlf).ok());
  CHECK(crlf.xyzr == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8});
}

TEST_CASE("import_balls_file reports a missing file", "[importers][invalid]") {
  Balls balls;
  const Status s = importers::import_balls_file("/nonexistent/balls.xyzr", {}, balls);
  CHECK(s.code == StatusCode::IoError);
  CHECK(s.message.find("/nonexistent/balls.xyzr") != std::string::npos);
}
