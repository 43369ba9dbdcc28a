// SPDX-License-Identifier: GPL-3.0-or-later
// Van der Waals radii by element, in ångström.
#pragma once

#include <string_view>

namespace ballmesh::importers::detail {

// Bondi (1964), J. Phys. Chem. 68, 441: H 1.20, C 1.70, N 1.55, O 1.52, ... (as tabulated in
// ASE's ase/data/vdw.py). Returns 0 for elements Bondi gives no radius (most metals).
double bondi_radius(std::string_view element);

// Used for elements without a Bondi radius; reported by the importer.
inline constexpr double kFallbackRadius = 2.0;

}  // namespace ballmesh::importers::detail
