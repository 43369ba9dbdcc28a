# SPDX-License-Identifier: GPL-3.0-or-later
# The add-on with a module compiled for another Python (test_addon.sh renames it so): it must
# enable, say why it cannot mesh, and refuse the import with that reason rather than fail.
# Usage: blender -b --factory-startup --python check_mismatch.py -- BALL_FILE
import sys

import bpy

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.preferences.addon_enable(module="ballmesh_addon")
from ballmesh_addon import module_loader  # noqa: E402

problem = module_loader.problem()
print("check_mismatch: problem: %s" % problem)
try:
    result = bpy.ops.import_scene.ballmesh_proxies(filepath=path)
except RuntimeError as error:  # the operator's ERROR report
    result = "refused: %s" % str(error).strip().splitlines()[-1]
print("check_mismatch: import %s" % result)
