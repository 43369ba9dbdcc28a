# SPDX-License-Identifier: GPL-3.0-or-later
# A character made by Blender itself, for the skinning tests: an armature of 11 bones with
# Blender's own rest rotations (bones point along their local +Y), a mesh of joined capsules
# skinned to it with automatic weights, a walk-like action, exported by Blender's own glTF
# exporter. Sphere colliders (KHR_implicit_shapes through KHR_physics_rigid_bodies) are then
# added to its joints: child nodes of each joint along the bone, as a physics asset has them.
# Usage: blender -b --factory-startup --python make_character.py -- OUT.glb
import json
import math
import struct
import sys

import bpy
from mathutils import Vector

out = sys.argv[sys.argv.index("--") + 1]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.frame_start, scene.frame_end = 1, 25
scene.render.fps = 24

# Armature: (name, parent, head, tail), in metres, Z up as Blender has it.
bones = [
    ("hips", None, (0, 0, 1.0), (0, 0, 1.15)),
    ("spine", "hips", (0, 0, 1.15), (0, 0, 1.45)),
    ("head", "spine", (0, 0, 1.45), (0, 0, 1.7)),
    ("upper_arm.L", "spine", (0.2, 0, 1.4), (0.45, 0, 1.4)),
    ("forearm.L", "upper_arm.L", (0.45, 0, 1.4), (0.7, 0, 1.4)),
    ("upper_arm.R", "spine", (-0.2, 0, 1.4), (-0.45, 0, 1.4)),
    ("forearm.R", "upper_arm.R", (-0.45, 0, 1.4), (-0.7, 0, 1.4)),
    ("thigh.L", "hips", (0.1, 0, 1.0), (0.1, 0, 0.55)),
    ("shin.L", "thigh.L", (0.1, 0, 0.55), (0.1, 0, 0.1)),
    ("thigh.R", "hips", (-0.1, 0, 1.0), (-0.1, 0, 0.55)),
    ("shin.R", "thigh.R", (-0.1, 0, 0.55), (-0.1, 0, 0.1)),
]
radius = {"hips": 0.13, "spine": 0.13, "head": 0.1}

arm_data = bpy.data.armatures.new("Armature")
rig = bpy.data.objects.new("Armature", arm_data)
scene.collection.objects.link(rig)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.mode_set(mode="EDIT")
for name, parent, head, tail in bones:
    b = arm_data.edit_bones.new(name)
    b.head, b.tail = head, tail
    if parent:
        b.parent = arm_data.edit_bones[parent]
        b.use_connect = tuple(arm_data.edit_bones[parent].tail) == tuple(head)
bpy.ops.object.mode_set(mode="OBJECT")

# The body: a capsule (cylinder with two spheres) along each bone, joined into one mesh.
parts = []
for name, parent, head, tail in bones:
    r = radius.get(name, 0.06 if "arm" in name else 0.08)
    hx, hy, hz = head
    tx, ty, tz = tail
    length = math.dist(head, tail)
    mid = ((hx + tx) / 2, (hy + ty) / 2, (hz + tz) / 2)
    bpy.ops.mesh.primitive_cylinder_add(radius=r, depth=length, location=mid, vertices=16)
    cyl = bpy.context.active_object
    direction = (tx - hx, ty - hy, tz - hz)
    cyl.rotation_mode = "QUATERNION"
    cyl.rotation_quaternion = Vector((0, 0, 1)).rotation_difference(Vector(direction))
    parts.append(cyl)
    for end in (head, tail):
        bpy.ops.mesh.primitive_uv_sphere_add(radius=r, location=end, segments=16, ring_count=8)
        parts.append(bpy.context.active_object)
bpy.ops.object.select_all(action="DESELECT")
for p in parts:
    p.select_set(True)
bpy.context.view_layer.objects.active = parts[0]
bpy.ops.object.join()
body = bpy.context.active_object
body.name = "Body"

# Skinned with Blender's automatic weights.
bpy.ops.object.select_all(action="DESELECT")
body.select_set(True)
rig.select_set(True)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.parent_set(type="ARMATURE_AUTO")

# A walk-like action: legs and arms swing, knees bend.
rig.animation_data_create()
action = bpy.data.actions.new("walk")
rig.animation_data.action = action
bpy.context.view_layer.objects.active = rig
bpy.ops.object.mode_set(mode="POSE")
for frame, phase in ((1, 0.0), (7, 0.25), (13, 0.5), (19, 0.75), (25, 1.0)):
    s = math.sin(2 * math.pi * phase)
    angles = {"thigh.L": 25 * s, "thigh.R": -25 * s, "shin.L": -30 * max(0.0, s), "shin.R": -30 * max(0.0, -s),
              "upper_arm.L": -20 * s, "upper_arm.R": 20 * s}
    for name, deg in angles.items():
        pb = rig.pose.bones[name]
        pb.rotation_mode = "XYZ"
        pb.rotation_euler = (math.radians(deg), 0, 0)
        pb.keyframe_insert("rotation_euler", frame=frame)
bpy.ops.object.mode_set(mode="OBJECT")

bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_animations=True, export_skins=True,
                          export_yup=True)

# Colliders on the joints: a sphere every half radius along each bone (joint frames have the
# bone along +Y, Blender's convention the exporter keeps).
with open(out, "rb") as f:
    glb = f.read()
json_length = struct.unpack_from("<I", glb, 12)[0]
doc = json.loads(glb[20:20 + json_length])
rest = glb[20 + json_length:]
by_name = {n.get("name"): i for i, n in enumerate(doc["nodes"])}
shapes = []
for name, parent, head, tail in bones:
    joint = by_name[name]
    r = radius.get(name, 0.06 if "arm" in name else 0.08)
    length = math.dist(head, tail)
    steps = max(1, int(length / (0.5 * r)))
    for k in range(steps + 1):
        shapes.append({"type": "sphere", "sphere": {"radius": r}})
        node = {"name": f"{name}-ball{k}", "translation": [0.0, length * k / steps, 0.0],
                "extensions": {"KHR_physics_rigid_bodies": {"collider": {"geometry": {"shape": len(shapes) - 1}}}}}
        doc["nodes"].append(node)
        doc["nodes"][joint].setdefault("children", []).append(len(doc["nodes"]) - 1)
doc.setdefault("extensions", {})["KHR_implicit_shapes"] = {"shapes": shapes}
doc.setdefault("extensionsUsed", []).extend(["KHR_implicit_shapes", "KHR_physics_rigid_bodies"])
text = json.dumps(doc).encode()
text += b" " * (-len(text) % 4)
with open(out, "wb") as f:
    f.write(b"glTF" + struct.pack("<II", 2, 12 + 8 + len(text) + len(rest)))
    f.write(struct.pack("<I", len(text)) + b"JSON" + text + rest)
print(f"make_character: wrote {out} ({len(bones)} bones, {len(shapes)} colliders)")
