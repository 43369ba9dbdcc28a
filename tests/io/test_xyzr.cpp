// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <string>

#include <ballmesh/importers/xyzr.h>

using namespace ballmesh;
using importers::parse_xyzr;

TEST_CASE("parse_xyzr reports bad lines with file and line", "[importers][xyzr][invalid]") {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case c : {Case{"", "no balls"}, Case{"# only a comment\n", "no balls"},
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

TEST_CASE("read_xyzr_file reads comments, names and signs", "[importers][xyzr]") {
  Balls balls;
  importers::ImportReport report;
  REQUIRE(importers::read_xyzr_file(std::string(BALLMESH_TEST_DATA) + "/three.xyzr", balls, &report).ok());
  CHECK(report.balls == 3);
  CHECK(report.skipped_lines == 2);
  CHECK(balls.xyzr == std::vector<double>{0, 0, 0, 1, 1.5, 0, 0, 1.25, 2, 0.1, -3.5, 0.5});
}

TEST_CASE("read_xyzr_file reports a missing file", "[importers][xyzr][invalid]") {
  Balls balls;
  const Status s = importers::read_xyzr_file("/nonexistent/balls.xyzr", balls);
  CHECK(s.code == StatusCode::IoError);
  CHECK(s.message.find("/nonexistent/balls.xyzr") != std::string::npos);
}
