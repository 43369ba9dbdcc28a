# SPDX-License-Identifier: GPL-3.0-or-later
"""The objects the add-on makes: the balls (one object: a vertex per ball with its radius,
drawn as instanced icospheres or as a point cloud), the union's mesh (with the exact sphere
normals as custom split normals) and, for balls on a skeleton, the armature they move with.

The balls themselves are kept exactly, as doubles in glTF's frame, in the balls object's
"ballmesh_balls" property: Blender stores vertices as floats, and a mesh of the rest pose
must be the one `ballmesh convert` makes. (Blender keeps a list of floats in a property as
32-bit floats, so they are kept as the base64 of their float64 bytes.)"""

import base64

import bpy
import numpy as np
from mathutils import Matrix

from . import frames

BALLS_KEY = "ballmesh_balls"          # the balls at rest, x, y, z, r in glTF's frame (float64, base64)
JOINTS_KEY = "ballmesh_ball_joints"   # per ball, its joint's index in the armature's bones
SOURCE_KEY = "ballmesh_source"        # the file the balls came from


def _new_mesh(name, positions, triangles=None):
    mesh = bpy.data.meshes.new(name)
    fill_mesh(mesh, positions, triangles)
    return mesh


def fill_mesh(mesh, positions, triangles=None):
    """Replaces the mesh's geometry by vertices (m, 3) and triangles (k, 3), one polygon each."""
    mesh.clear_geometry()
    positions = np.asarray(positions, dtype=np.float32).reshape(-1, 3)
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", positions.ravel())
    if triangles is not None and len(triangles):
        triangles = np.asarray(triangles, dtype=np.int32).reshape(-1, 3)
        mesh.loops.add(3 * len(triangles))
        mesh.loops.foreach_set("vertex_index", triangles.ravel())
        mesh.polygons.add(len(triangles))
        mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(triangles), 3, dtype=np.int32))
        mesh.polygons.foreach_set("loop_total", np.full(len(triangles), 3, dtype=np.int32))
    mesh.update(calc_edges=True)


def _balls_node_group(display):
    """Geometry nodes drawing each vertex as a ball of its "radius": icospheres or points."""
    name = "ballmesh balls (%s)" % display
    group = bpy.data.node_groups.get(name)
    if group is not None:
        return group
    group = bpy.data.node_groups.new(name, "GeometryNodeTree")
    group.inputs.new("NodeSocketGeometry", "Geometry")
    group.outputs.new("NodeSocketGeometry", "Geometry")
    nodes, links = group.nodes, group.links
    given = nodes.new("NodeGroupInput")
    out = nodes.new("NodeGroupOutput")
    radius = nodes.new("GeometryNodeInputNamedAttribute")
    radius.data_type = "FLOAT"
    radius.inputs["Name"].default_value = "radius"
    # The node has an "Attribute" output per data type; only the chosen type's is in use.
    radius_value = next(o for o in radius.outputs if o.name == "Attribute" and o.type == "VALUE")
    if display == "POINTS":
        points = nodes.new("GeometryNodeMeshToPoints")
        links.new(given.outputs["Geometry"], points.inputs["Mesh"])
        links.new(radius_value, points.inputs["Radius"])
        links.new(points.outputs["Points"], out.inputs["Geometry"])
        return group
    # On the vertices themselves: the radius is read where the attribute is the mesh's.
    sphere = nodes.new("GeometryNodeMeshIcoSphere")
    sphere.inputs["Radius"].default_value = 1.0
    sphere.inputs["Subdivisions"].default_value = 2
    instances = nodes.new("GeometryNodeInstanceOnPoints")
    links.new(given.outputs["Geometry"], instances.inputs["Points"])
    links.new(sphere.outputs["Mesh"], instances.inputs["Instance"])
    links.new(radius_value, instances.inputs["Scale"])
    links.new(instances.outputs["Instances"], out.inputs["Geometry"])
    return group


def make_balls_object(name, balls_gltf, collection, display="INSTANCES", source=""):
    """The balls object: a vertex per ball in Blender's frame, "radius" per vertex, drawn by
    geometry nodes; the exact balls in its BALLS_KEY property."""
    in_blender = frames.balls_to_blender(balls_gltf)
    mesh = _new_mesh(name + " balls", in_blender[:, :3])
    radius = mesh.attributes.new("radius", "FLOAT", "POINT")
    radius.data.foreach_set("value", in_blender[:, 3].astype(np.float32))
    obj = bpy.data.objects.new(name + " balls", mesh)
    obj[BALLS_KEY] = base64.b64encode(np.ascontiguousarray(balls_gltf, dtype="<f8").tobytes()).decode("ascii")
    obj[SOURCE_KEY] = source
    modifier = obj.modifiers.new("ballmesh balls", "NODES")
    modifier.node_group = _balls_node_group(display)
    collection.objects.link(obj)
    return obj


def stored_balls(obj):
    """The balls object's balls at rest, float64 (n, 4) in glTF's frame."""
    return np.frombuffer(base64.b64decode(obj[BALLS_KEY]), dtype="<f8").astype(np.float64).reshape(-1, 4)


def is_balls_object(obj):
    return obj is not None and obj.type == "MESH" and BALLS_KEY in obj


def make_armature(name, rig, balls_obj, collection):
    """An armature with a bone per joint at its rest matrix, and the balls hung on it: a
    vertex group per bone (weight 1 for the balls on that joint) and an Armature modifier, so
    posing the bones moves the balls rigidly with them."""
    data = bpy.data.armatures.new(name + " rig")
    arm = bpy.data.objects.new(name + " rig", data)
    collection.objects.link(arm)
    view_layer = bpy.context.view_layer
    previous = view_layer.objects.active
    view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    rest = [frames.matrix_to_blender(m) for m in rig["rest"]]
    parents = [int(p) for p in rig["parents"]]
    heads = [m[:3, 3] for m in rest]
    balls_bl = frames.balls_to_blender(stored_balls(balls_obj))
    size = float(np.ptp(balls_bl[:, :3], axis=0).max()) if len(balls_bl) else 1.0
    bones = []
    for k, joint in enumerate(rig["joints"]):
        bone = data.edit_bones.new(joint or "joint %d" % k)
        children = [c for c, p in enumerate(parents) if p == k]
        lengths = [np.linalg.norm(heads[c] - heads[k]) for c in children]
        length = max([x for x in lengths if x > 1e-6] or [0.05 * size])
        bone.head = (0.0, 0.0, 0.0)
        bone.tail = (0.0, length, 0.0)
        turn = rest[k].copy()
        for axis in range(3):  # a bone's matrix has no scale: the balls keep their radii
            turn[:3, axis] /= np.linalg.norm(turn[:3, axis])
        bone.matrix = Matrix(turn.tolist())
        bones.append(bone)
    for k, bone in enumerate(bones):
        if parents[k] >= 0:
            bone.parent = bones[parents[k]]
    names = [b.name for b in bones]
    bpy.ops.object.mode_set(mode="OBJECT")
    view_layer.objects.active = previous
    joints = np.asarray(rig["ball_joints"], dtype=np.int64)
    balls_obj[JOINTS_KEY] = joints.tolist()
    for k, bone_name in enumerate(names):
        group = balls_obj.vertex_groups.new(name=bone_name)
        members = np.nonzero(joints == k)[0].tolist()
        if members:
            group.add(members, 1.0, "REPLACE")
    # The armature first, then the geometry nodes that draw the moved points as balls.
    drawing = [(m.name, m.node_group) for m in balls_obj.modifiers if m.type == "NODES"]
    for m in [m for m in balls_obj.modifiers if m.type == "NODES"]:
        balls_obj.modifiers.remove(m)
    modifier = balls_obj.modifiers.new("ballmesh rig", "ARMATURE")
    modifier.object = arm
    for name_, group in drawing:
        balls_obj.modifiers.new(name_, "NODES").node_group = group
    return arm


def rig_of(obj):
    for modifier in obj.modifiers:
        if modifier.type == "ARMATURE" and modifier.object is not None and JOINTS_KEY in obj:
            return modifier.object
    return None


def _mean_scale(m):
    return float(np.mean(np.linalg.norm(m[:3, :3], axis=0)))


def balls_now(obj):
    """The balls where the scene has them now, float64 (n, 4) in glTF's frame: at rest and
    with the object unmoved, exactly the stored balls; otherwise moved by the object's
    transform and, on a rig, by each ball's bone as posed at the current frame (as the
    Armature modifier moves its vertex), the radius scaled by the mean axis scale."""
    balls = stored_balls(obj)
    world = np.array(obj.matrix_world, dtype=np.float64)
    arm = rig_of(obj)
    if arm is not None and all(np.array_equal(np.array(pose.matrix_basis), np.eye(4)) for pose in arm.pose.bones) \
            and np.array_equal(np.array(arm.matrix_world), np.eye(4)):
        arm = None  # at rest: the stored balls themselves, not their float round trip through the bones
    if arm is None and np.array_equal(world, np.eye(4)):
        return balls
    in_blender = frames.balls_to_blender(balls)
    centres = np.column_stack([in_blender[:, :3], np.ones(len(in_blender))])
    radii = in_blender[:, 3].copy()
    if arm is None:
        moved = centres @ world.T
        radii *= _mean_scale(world)
    else:
        joints = np.asarray(obj[JOINTS_KEY].to_list(), dtype=np.int64)
        arm_world = np.array(arm.matrix_world, dtype=np.float64)
        # The Armature modifier: object -> armature space, pose_bone.matrix @ inverse(rest), back.
        to_arm = np.linalg.inv(arm_world) @ world
        moved = np.empty_like(centres)
        names = [group.name for group in obj.vertex_groups]
        for k, name in enumerate(names):
            members = joints == k
            if not members.any():
                continue
            pose = arm.pose.bones[name]
            deform = np.array(pose.matrix, dtype=np.float64) @ np.linalg.inv(np.array(pose.bone.matrix_local, dtype=np.float64))
            m = arm_world @ deform @ to_arm
            moved[members] = centres[members] @ m.T
            radii[members] *= _mean_scale(m)
    return frames.balls_to_gltf(np.column_stack([moved[:, :3], radii]))


def exact_loop_normals(mesh, balls_gltf):
    """Per triangle corner, in Blender's frame: the outward normal of the sphere the triangle
    lies on at that corner (the glTF exporter's "exact" normals)."""
    triangles = mesh.triangles.astype(np.int64)
    corners = mesh.vertices[triangles.ravel()]
    ball = np.repeat(mesh.triangle_ball.astype(np.int64), 3)
    normals = (corners - balls_gltf[ball, :3]) / balls_gltf[ball, 3:4]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return frames.points_to_blender(normals)


def show_union(obj, mesh, balls_gltf, exact_normals=True):
    """Puts the built mesh (glTF's frame) into the balls object's union object, made if missing."""
    union = obj.ballmesh.mesh_object
    name = obj.name[:-len(" balls")] if obj.name.endswith(" balls") else obj.name
    if union is None or union.type != "MESH":
        data = bpy.data.meshes.new(name + " union")
        union = bpy.data.objects.new(name + " union", data)
        for collection in obj.users_collection:
            collection.objects.link(union)
        obj.ballmesh.mesh_object = union
    data = union.data
    fill_mesh(data, frames.points_to_blender(mesh.vertices), mesh.triangles)
    if exact_normals and mesh.triangle_count:
        data.use_auto_smooth = True
        data.polygons.foreach_set("use_smooth", np.ones(mesh.triangle_count, dtype=bool))
        data.normals_split_custom_set(exact_loop_normals(mesh, balls_gltf).tolist())
    else:
        data.use_auto_smooth = False
        data.polygons.foreach_set("use_smooth", np.zeros(mesh.triangle_count, dtype=bool))
    union.matrix_world = Matrix.Identity(4)
    return union
