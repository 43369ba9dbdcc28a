// SPDX-License-Identifier: GPL-3.0-or-later
// tinygltf's implementation with its Draco decoder enabled, for the tests only: Debian's
// libtinygltf is built without Draco and rejects a Draco primitive (its indices accessor has
// no bufferView, as the extension requires). This executable's definitions take precedence
// over the shared library's.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_ENABLE_DRACO
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
