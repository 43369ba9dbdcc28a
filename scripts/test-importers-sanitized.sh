#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The importers under ASan + UBSan and their libFuzzer targets, built with clang-14 in
# build-sanitize/. FUZZ_SECONDS (default 5) sets each fuzzer's run; for a long run:
#   FUZZ_SECONDS=600 bash scripts/test-importers-sanitized.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/install-deps.sh"
cmake -S "$here/importers/fuzz" -B "$here/build-sanitize" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DBALLMESH_FUZZ_SECONDS="${FUZZ_SECONDS:-5}" >/dev/null
cmake --build "$here/build-sanitize" -j "$(nproc)"
cd "$here/build-sanitize"
ctest --output-on-failure -j "$(nproc)" --timeout "$(( ${FUZZ_SECONDS:-5} * 4 + 120 ))"
