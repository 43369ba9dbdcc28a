// SPDX-License-Identifier: GPL-3.0-or-later
// PNG output of a rendered Image (stb_image_write), written atomically.
#pragma once

#include <string>

#include <ballmesh/render.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

[[nodiscard]] Status write_png(const std::string& path, const Image& image) noexcept;

}  // namespace ballmesh::exporters
