// SPDX-License-Identifier: GPL-3.0-or-later
// Reading ball proxies from the formats people have: text x y z r, CSV, PQR, PDB, sphere
// trees (.sph), SOFA sphere files, medial-axis meshes (.ma), glTF collision spheres, JSON.
//
// Every importer reports what it read and what it skipped, and fails on bad input with a
// ParseError naming the source, the line (or JSON/glTF path) and what was expected there.
// Inputs are bounded: a file larger than ImportOptions::max_bytes, a line longer than
// max_line_bytes, or a header count the file cannot hold is an error, never an allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

enum class Format : std::uint8_t {
  Auto,        // by content first, then by extension
  Xyzr,        // "x y z r [name]" per line, '#' comments (MSMS .xyzr)
  Csv,         // a header naming x, y, z and r (or radius) columns; ',', ';' or tab
  Pqr,         // ATOM/HETATM records ... x y z charge radius
  Pdb,         // fixed-column PDB; radii from the element (Bondi 1964)
  SphereTree,  // Bradshaw & O'Sullivan .sph: "levels degree", then the nodes breadth-first
  SofaSph,     // SOFA: "sph 1.0", optional "nums N", "sphe i x y z r"
  MedialAxis,  // Q-MAT .ma: "nv ne nf", "v x y z r", "e i j", "f i j k"
  Gltf,        // .gltf/.glb: nodes with sphere colliders (KHR_implicit_shapes, OMI_physics_shape)
  Json,        // {"balls": [[x, y, z, r], ...]}
};

// The format's name as used on the command line ("xyzr", "csv", "pqr", ...).
const char* format_name(Format format) noexcept;
// Parses a name from format_name (or "auto"); false when unknown.
bool parse_format_name(std::string_view name, Format& out) noexcept;

struct PdbOptions {
  bool drop_hydrogens = false;
  bool drop_waters = true;         // HOH, WAT, H2O, DOD, TIP3, SOL
  bool first_model_only = true;    // records after the first ENDMDL are ignored
  bool first_altloc_only = true;   // keep blank or the first alternate location seen per atom
};

struct SphereTreeOptions {
  int level = -1;            // tree level to read, 0 = root; -1 = the deepest
  bool inner_nodes = false;  // also read every level above `level`
};

struct MedialAxisOptions {
  // Also place balls along the medial edges and across the medial faces (the cones and
  // slabs the medial mesh stands for), linearly interpolating centre and radius, about
  // `spacing` apart. 0: vertex balls only. [Units: the file's]
  double spacing = 0;
  std::size_t max_balls = 10'000'000;  // interpolation stops with an error past this
};

struct ImportOptions {
  Format format = Format::Auto;
  PdbOptions pdb;
  SphereTreeOptions sphere_tree;
  MedialAxisOptions medial_axis;
  std::size_t max_bytes = std::size_t(1) << 31;  // 2 GiB
  std::size_t max_line_bytes = 1 << 20;          // 1 MiB
};

struct ImportReport {
  Format format = Format::Auto;  // the format that was read
  std::size_t balls = 0;
  std::size_t skipped = 0;  // records read but not turned into balls
  // Why records were skipped, with counts, e.g. {"radius 0", 15}, {"water", 58}.
  std::vector<std::pair<std::string, std::size_t>> skip_reasons;
  std::vector<std::string> notes;  // e.g. "12 atoms had no Bondi radius: 2.00 Å used"
};

// Detects the format of `bytes` (content first, then the name's extension). Returns
// Format::Auto when it cannot tell.
Format detect_format(std::string_view name, std::string_view bytes) noexcept;

// Parses `bytes` (named `name` in messages). On error `out` is empty.
[[nodiscard]] Status import_balls(std::string_view bytes, const std::string& name,
                                  const ImportOptions& options, Balls& out,
                                  ImportReport* report = nullptr) noexcept;

// Reads and parses a file (IoError when it cannot be read).
[[nodiscard]] Status import_balls_file(const std::string& path, const ImportOptions& options,
                                       Balls& out, ImportReport* report = nullptr) noexcept;

}  // namespace ballmesh::importers
