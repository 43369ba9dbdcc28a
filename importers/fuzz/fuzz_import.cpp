// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer entry point for one importer (BALLMESH_FUZZ_FORMAT, a Format enumerator name).
// Built by importers/fuzz/CMakeLists.txt with clang; see the README for longer runs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <ballmesh/importers/import.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ballmesh::importers;
  ImportOptions o;
  o.format = Format::BALLMESH_FUZZ_FORMAT;
  o.max_bytes = 1 << 20;
  o.max_line_bytes = 1 << 16;
  // Exercise the medial-axis interpolation too, within a small budget.
  o.medial_axis.spacing = size % 2 ? 0.25 : 0.0;
  o.medial_axis.max_balls = 20000;
  ballmesh::Balls balls;
  ImportReport report;
  const std::string name = "fuzz";
  (void)import_balls(std::string_view(reinterpret_cast<const char*>(data), size), name, o, balls, &report);
  return 0;
}
