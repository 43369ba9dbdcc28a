// SPDX-License-Identifier: GPL-3.0-or-later
// Writing any bytes the way every exporter does: a temporary file beside the target, then a
// rename, so readers see the old file or the whole new one.
#pragma once

#include <string>
#include <string_view>

#include <ballmesh/status.h>

namespace ballmesh::exporters {

[[nodiscard]] Status write_file(const std::string& path, std::string_view bytes) noexcept;

}  // namespace ballmesh::exporters
