#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Install, build, and run the whole test suite through ctest.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# The Blender round trip test needs Blender (the build does not).
bash "$here/scripts/install-blender.sh"
bash "$here/scripts/build.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)" --timeout 900
# The importers again under ASan + UBSan (clang-14), with a short run of each fuzzer.
bash "$here/scripts/test-importers-sanitized.sh"
