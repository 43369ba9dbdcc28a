// SPDX-License-Identifier: GPL-3.0-or-later
// Balls as text, "x y z r" per line (MSMS .xyzr), shortest round-trip decimals: what the
// xyzr importer reads back to the same doubles.
#pragma once

#include <string>

#include <ballmesh/balls.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

[[nodiscard]] Status write_xyzr(const std::string& path, const BallsView& balls) noexcept;

}  // namespace ballmesh::exporters
