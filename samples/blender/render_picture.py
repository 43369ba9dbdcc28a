# SPDX-License-Identifier: GPL-3.0-or-later
# The README's Blender picture, rendered by Blender itself (Cycles on the CPU, headless): the
# add-on imports a sphere tree (its balls on the left, the union's mesh beside them) and a
# character with colliders on its joints, posed and remeshed.
# Usage: blender -b --factory-startup --python render_picture.py -- ADDON_ZIP SPHERE_TREE CHARACTER OUT.png
import math
import sys

import bpy
from mathutils import Euler, Matrix, Vector

zip_path, tree, character, out = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
bpy.ops.preferences.addon_enable(module="ballmesh_addon")
from ballmesh_addon import scene_objects  # noqa: E402

scene = bpy.context.scene


def material(name, rgb, roughness=0.45):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    shader = m.node_tree.nodes["Principled BSDF"]
    shader.inputs["Base Color"].default_value = (*rgb, 1.0)
    shader.inputs["Roughness"].default_value = roughness
    return m


def imported(path):
    before = set(bpy.data.objects)
    bpy.ops.import_scene.ballmesh_proxies(filepath=path)
    balls = next(o for o in set(bpy.data.objects) - before if scene_objects.is_balls_object(o))
    return balls, balls.ballmesh.mesh_object


def place(obj, offset, scale):
    obj.matrix_world = Matrix.Translation(offset) @ Matrix.Scale(scale, 4)


balls_colour, mesh_colour, rig_colour = material("balls", (0.85, 0.45, 0.2)), material("union", (0.3, 0.55, 0.85)), \
    material("character", (0.45, 0.75, 0.4))
# The sphere tree: its balls, and its union's mesh beside them (both scaled up to the character's size).
tree_balls, tree_union = imported(tree)
tree_balls.data.materials.append(balls_colour)
tree_union.data.materials.append(mesh_colour)
for node in tree_balls.modifiers[-1].node_group.nodes:  # the instanced icospheres take the material
    if node.bl_idname == "GeometryNodeMeshIcoSphere":
        setter = tree_balls.modifiers[-1].node_group.nodes.new("GeometryNodeSetMaterial")
        setter.inputs["Material"].default_value = balls_colour
        links = tree_balls.modifiers[-1].node_group.links
        links.new(node.outputs["Mesh"], setter.inputs["Geometry"])
        instance = next(n for n in tree_balls.modifiers[-1].node_group.nodes if n.bl_idname == "GeometryNodeInstanceOnPoints")
        links.new(setter.outputs["Geometry"], instance.inputs["Instance"])
        break
place(tree_balls, Vector((-1.75, 0, 0.35)), 7.0)
place(tree_union, Vector((-0.55, 0, 0.35)), 7.0)
# The character, posed (an arm lowered, a knee raised) and remeshed: each bone turned about
# an axis of the scene through its head.
char_balls, char_union = imported(character)
arm = scene_objects.rig_of(char_balls)


def turn(bone, axis, degrees):
    pose = arm.pose.bones[bone]
    head = pose.head.copy()
    pose.matrix = Matrix.Translation(head) @ Matrix.Rotation(math.radians(degrees), 4, axis) @ \
        Matrix.Translation(-head) @ pose.matrix
    bpy.context.view_layer.update()


turn("upper_arm.L", "Y", 65)
turn("forearm.L", "Y", 20)
turn("thigh.R", "X", -45)
turn("shin.R", "X", 75)
bpy.context.view_layer.objects.active = char_balls
bpy.ops.object.ballmesh_remesh()
char_union = char_balls.ballmesh.mesh_object
char_union.data.materials.append(rig_colour)
char_balls.hide_render = True
arm.hide_render = True
char_offset = Vector((0.75, 0.3, 0))
char_union.matrix_world = Matrix.Translation(char_offset)

# Floor, light, camera.
bpy.ops.mesh.primitive_plane_add(size=30, location=(0, 0, 0))
bpy.context.active_object.data.materials.append(material("floor", (0.9, 0.9, 0.88), 0.8))
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
sun.data.energy = 3.0
sun.rotation_euler = Euler((math.radians(40), math.radians(15), math.radians(30)))
scene.collection.objects.link(sun)
world = bpy.data.worlds.new("sky")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.75, 0.8, 0.9, 1.0)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
scene.world = world
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
camera.data.lens = 38
camera.location = (-0.25, -6.2, 1.55)
camera.rotation_euler = Euler((math.radians(83), 0, 0))
scene.collection.objects.link(camera)
scene.camera = camera

scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 24
scene.cycles.max_bounces = 3
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 800, 350
scene.render.image_settings.file_format = "PNG"
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print("render_picture: wrote %s" % out)
