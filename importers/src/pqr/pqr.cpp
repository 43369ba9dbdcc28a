// SPDX-License-Identifier: GPL-3.0-or-later
// PQR (APBS): whitespace-separated "ATOM|HETATM serial name resName [chain] resSeq x y z
// charge radius"; the last five fields are read, so a missing chain or a wide column does
// not matter. Atoms with radius 0 (PDB2PQR gives some hydrogens none) are skipped and
// counted; other records are ignored.
#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers::detail {

void parse_pqr(const Source& src, Balls& out, ImportReport& report) {
  Lines lines(src.bytes, src.name, src.options.max_line_bytes);
  Skips skips;
  std::string_view line;
  while (lines.next(line)) {
    auto f = split(line);
    if (f.empty()) continue;
    // Serial numbers of 100,000 and more run into the record name ("HETATM10662").
    for (const std::string_view record : {std::string_view("HETATM"), std::string_view("ATOM")}) {
      std::size_t serial;
      if (f[0].size() > record.size() && f[0].substr(0, record.size()) == record &&
          to_size(f[0].substr(record.size()), serial)) {
        f.insert(f.begin() + 1, f[0].substr(record.size()));
        f[0] = f[0].substr(0, record.size());
      }
    }
    if (f[0] != "ATOM" && f[0] != "HETATM") continue;
    if (f.size() < 10)
      lines.fail("expected 'ATOM serial name resName [chain] resSeq x y z charge radius'");
    const std::size_t n = f.size();
    double b[4], charge;
    if (!to_double(f[n - 5], b[0]) || !to_double(f[n - 4], b[1]) || !to_double(f[n - 3], b[2]))
      lines.fail("expected numbers x y z before charge and radius");
    if (!to_double(f[n - 2], charge)) lines.fail("expected a number for the charge");
    if (!to_double(f[n - 1], b[3])) lines.fail("expected a number for the radius");
    if (b[3] == 0) {
      skips.add("radius 0");
      continue;
    }
    add_ball(out, b, lines);
  }
  skips.write(report);
}

}  // namespace ballmesh::importers::detail
