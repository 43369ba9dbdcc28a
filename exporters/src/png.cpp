// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/png.h>

#include <stb/stb_image_write.h>

#include <new>

#include "atomic_file.h"

namespace ballmesh::exporters {
namespace {
void append(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}
}  // namespace

Status write_png(const std::string& path, const Image& image) noexcept {
  return detail::guarded(path, [&]() -> Status {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
      return {StatusCode::InvalidArgument, path + ": the image is empty or its size is inconsistent"};
    std::string bytes;
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
      return {StatusCode::Internal, path + ": PNG encoding failed"};
    return detail::write_file_atomically(path, bytes);
  });
}

}  // namespace ballmesh::exporters
