// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace ballmesh {
// The library's version, "MAJOR.MINOR.PATCH".
const char* version_string() noexcept;
}  // namespace ballmesh
