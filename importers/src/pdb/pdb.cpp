// SPDX-License-Identifier: GPL-3.0-or-later
// PDB ATOM/HETATM records in fixed columns (x 31-38, y 39-46, z 47-54, altLoc 17,
// resName 18-20, element 77-78, else from the atom name in 13-14). Radii by element
// (Bondi 1964, fallback 2.0 Å, reported). Options drop hydrogens and waters, keep the first
// model and the first alternate location.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "common/parsers.h"
#include "common/text.h"
#include "pdb/bondi_radii.h"

namespace ballmesh::importers::detail {
namespace {

std::string_view columns(std::string_view line, std::size_t first, std::size_t last) {
  // 1-based inclusive columns, clipped to the line.
  if (line.size() < first) return {};
  return trim(line.substr(first - 1, std::min(last, line.size()) - first + 1));
}

std::string element_of(std::string_view line, bool hetatm) {
  std::string e(columns(line, 77, 78));
  if (!e.empty() && !std::isdigit(static_cast<unsigned char>(e[0]))) return e;
  // From the atom name: column 13 blank or a digit means a one-letter element in 14.
  if (line.size() < 14) return "";
  const char c13 = line[12], c14 = line[13];
  if (c13 == ' ' || std::isdigit(static_cast<unsigned char>(c13)))
    return std::isalpha(static_cast<unsigned char>(c14)) ? std::string(1, c14) : std::string();
  // A letter in 13: a two-letter element (FE, ZN) unless it is a 4-character hydrogen name.
  if (!std::isalpha(static_cast<unsigned char>(c13))) return "";
  if (!hetatm && (c13 == 'H' || c13 == 'D')) return std::string(1, c13);
  return std::isalpha(static_cast<unsigned char>(c14)) ? std::string{c13, c14} : std::string(1, c13);
}

bool is_water(std::string_view res) {
  return res == "HOH" || res == "WAT" || res == "H2O" || res == "DOD" || res == "TIP" ||
         res == "TIP3" || res == "SOL";
}

}  // namespace

void parse_pdb(const Source& src, Balls& out, ImportReport& report) {
  const PdbOptions& o = src.options.pdb;
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  Skips skips;
  std::string_view line;
  bool after_first_model = false;
  char kept_altloc = 0;
  std::size_t fallback = 0;
  std::string fallback_elements;
  std::vector<std::string> fallback_seen;
  while (lines.next(line)) {
    if (line.rfind("ENDMDL", 0) == 0) {
      if (o.first_model_only) after_first_model = true;
      continue;
    }
    const bool atom = line.rfind("ATOM", 0) == 0;
    const bool hetatm = line.rfind("HETATM", 0) == 0;
    if (!atom && !hetatm) continue;
    if (after_first_model) {
      skips.add("later model");
      continue;
    }
    if (line.size() < 54) lines.fail("ATOM/HETATM record shorter than 54 columns (x, y, z end at 54)");
    double b[4];
    if (!to_double(columns(line, 31, 38), b[0]) || !to_double(columns(line, 39, 46), b[1]) ||
        !to_double(columns(line, 47, 54), b[2]))
      lines.fail("expected coordinates in columns 31-38, 39-46 and 47-54");
    const char altloc = line[16];
    if (o.first_altloc_only && altloc != ' ') {
      if (!kept_altloc) kept_altloc = altloc;
      if (altloc != kept_altloc) {
        skips.add("alternate location");
        continue;
      }
    }
    if (o.drop_waters && is_water(columns(line, 18, 20))) {
      skips.add("water");
      continue;
    }
    const std::string element = element_of(line, hetatm);
    if (element.empty()) lines.fail("no element in columns 77-78 nor in the atom name (13-14)");
    if (o.drop_hydrogens && (element == "H" || element == "D")) {
      skips.add("hydrogen");
      continue;
    }
    b[3] = bondi_radius(element);
    if (b[3] == 0) {
      b[3] = kFallbackRadius;
      ++fallback;
      if (std::find(fallback_seen.begin(), fallback_seen.end(), element) == fallback_seen.end()) {
        fallback_seen.push_back(element);
        fallback_elements += (fallback_elements.empty() ? "" : ", ") + element;
      }
    }
    add_ball(out, b, lines);
  }
  skips.write(report);
  if (fallback)
    report.notes.push_back(std::to_string(fallback) + " atoms of elements without a Bondi radius (" +
                           fallback_elements + ") were given 2.0 Å");
}

}  // namespace ballmesh::importers::detail
