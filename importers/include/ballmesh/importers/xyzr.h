// SPDX-License-Identifier: GPL-3.0-or-later
// Text balls, one per line: "x y z r" (the MSMS .xyzr convention). Anything after the
// fourth number (an atom name, say) is ignored; blank lines and lines starting with '#'
// are skipped.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <ballmesh/balls.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

struct ImportReport {
  std::size_t balls = 0;          // balls read
  std::size_t skipped_lines = 0;  // blank and comment lines
};

// Parses `text`; `source_name` is used in messages ("<name>:<line>: ..."). On error `out` is
// left empty and the status (ParseError) names the line and what was expected there.
[[nodiscard]] Status parse_xyzr(std::string_view text, const std::string& source_name,
                                Balls& out, ImportReport* report = nullptr) noexcept;

// Reads and parses a file (IoError when it cannot be read).
[[nodiscard]] Status read_xyzr_file(const std::string& path, Balls& out,
                                    ImportReport* report = nullptr) noexcept;

}  // namespace ballmesh::importers
