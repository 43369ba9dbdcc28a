// SPDX-License-Identifier: GPL-3.0-or-later
// The parsers behind import_balls(): each fills `out` and `report` or throws ParseFailure.
#pragma once

#include <string>
#include <string_view>

#include <ballmesh/importers/import.h>
#include <ballmesh/importers/rig.h>

namespace ballmesh::importers::detail {

struct Source {
  std::string_view bytes;
  const std::string& name;
  const ImportOptions& options;
  Rig* rig = nullptr;  // the rig is wanted (glTF, JSON and CSV fill it when the file has one)
};

void parse_xyzr(const Source& src, Balls& out, ImportReport& report);
// One .xyzr line: false for a blank or '#' line; else true, with the ball in `b` or, when the
// line is bad, what was wrong in `error` (parse_xyzr and XyzrStream share it).
bool parse_xyzr_line(std::string_view line, double b[4], std::string& error);
void parse_csv(const Source& src, Balls& out, ImportReport& report);
void parse_pqr(const Source& src, Balls& out, ImportReport& report);
void parse_pdb(const Source& src, Balls& out, ImportReport& report);
void parse_sphere_tree(const Source& src, Balls& out, ImportReport& report);
void parse_sofa_sph(const Source& src, Balls& out, ImportReport& report);
void parse_medial_axis(const Source& src, Balls& out, ImportReport& report);
void parse_gltf_spheres(const Source& src, Balls& out, ImportReport& report);
void parse_json_balls(const Source& src, Balls& out, ImportReport& report);

}  // namespace ballmesh::importers::detail
