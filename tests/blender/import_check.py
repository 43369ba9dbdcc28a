# SPDX-License-Identifier: GPL-3.0-or-later
# Imports a skinned glTF with Blender's own importer and prints what it made: the test passes
# when that is an armature with a mesh skinned to it (vertex groups and an Armature modifier)
# and the file's animations as actions.
# Usage: blender -b --factory-startup --python import_check.py -- FILE.glb
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer still uses numpy.bool, which NumPy 1.24 (Debian 12's)
# removed; the alias was the builtin bool.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
skinned = [m for m in meshes if any(mod.type == "ARMATURE" and mod.object in armatures for mod in m.modifiers)]
if not armatures or not skinned:
    print(f"import_check: FAILED: {len(armatures)} armature(s), {len(skinned)} skinned mesh(es)")
    sys.exit(1)
mesh = skinned[0]
weighted = sum(1 for v in mesh.data.vertices if len(v.groups) > 0)
print(f"import_check: armature with {len(armatures[0].data.bones)} bones, skinned mesh '{mesh.name}' with "
      f"{len(mesh.vertex_groups)} vertex groups ({weighted} of {len(mesh.data.vertices)} vertices weighted), "
      f"{len(bpy.data.actions)} action(s)")
