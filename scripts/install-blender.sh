#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs Debian's Blender (3.4, with its glTF importer and exporter), idempotently: only the
# skinning tests need it (a character made, weighted and exported by Blender itself, and our
# skinned files imported back). scripts/test.sh calls this; the build does not.
set -euo pipefail
if command -v blender >/dev/null 2>&1 && dpkg-query -W -f='${Status}' python3-numpy 2>/dev/null | grep -q "install ok installed"; then
  echo "install-blender: $(blender --version 2>/dev/null | head -1) present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-blender: blender is missing; run this script as root" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# The glTF add-on imports numpy, which Debian has Blender only recommend.
apt-get install -y -qq --no-install-recommends blender python3-numpy
