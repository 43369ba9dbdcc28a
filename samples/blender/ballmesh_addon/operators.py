# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on's operators: import ball proxies, remesh at the current frame, validate, and
export the union as glTF with the exporter's options."""

import os
import time

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import module_loader, scene_objects

BALL_FILES = "*.xyzr;*.csv;*.pqr;*.pdb;*.sph;*.ma;*.json;*.gltf;*.glb"
MODES = [("TOLERANCE", "Tolerance", "Within the tolerance of the union both ways"),
         ("PAPER", "Paper", "The seed paper's coarse surface: boundary vertices only")]

# The last build of each balls object (the library's own mesh, in doubles), for validation
# and export of exactly what is shown; keyed by the object's pointer, gone with the session.
_last_builds = {}


def failures():
    """What an operator reports instead of raising: a module that does not load, and the
    library's errors."""
    bm = module_loader.load()
    return (RuntimeError, bm.Error) if bm is not None else (RuntimeError,)


def balls_object_of(obj):
    """The balls object of the active object: itself, or the one whose union it is."""
    if scene_objects.is_balls_object(obj):
        return obj
    if obj is not None:
        for candidate in bpy.data.objects:
            if scene_objects.is_balls_object(candidate) and candidate.ballmesh.mesh_object == obj:
                return candidate
    return None


def typed_value(value):
    """The decimal a float property was given as: Blender keeps it as a 32-bit float (1e-3
    becomes 0.0010000000475), which would move the tolerance and every vertex off the
    command line's; its 7 significant digits are the value typed."""
    return float("%.7g" % value)


def build_options(settings):
    if settings.mode == "PAPER":
        return {"mode": "paper"}
    return {"relative_tolerance": typed_value(settings.relative_tolerance)}


def remesh(obj, scene):
    """Builds the union of obj's balls where they are at the scene's current frame and shows it."""
    bm = module_loader.require()
    settings = obj.ballmesh
    balls = scene_objects.balls_now(obj)
    start = time.perf_counter()
    mesh = bm.build_mesh(balls, **build_options(settings))
    seconds = time.perf_counter() - start
    scene_objects.show_union(obj, mesh, balls, settings.exact_normals)
    _last_builds[obj.as_pointer()] = (mesh, balls, scene.frame_current)
    topology = mesh.stats["topology"]
    settings.vertices, settings.triangles = mesh.vertex_count, mesh.triangle_count
    settings.topology = "%d components, %d tunnels, %d voids" % (topology["components"], topology["tunnels"], topology["voids"])
    settings.tolerance_used = mesh.stats["tolerance_used"]
    settings.build_seconds = seconds
    settings.built_frame = scene.frame_current
    settings.validation = ""
    return mesh


def last_build(obj, scene):
    """The mesh shown for obj, built again if this session has not built it at this frame."""
    kept = _last_builds.get(obj.as_pointer())
    if kept is None or kept[2] != scene.frame_current or obj.ballmesh.mesh_object is None:
        remesh(obj, scene)
        kept = _last_builds[obj.as_pointer()]
    return kept[0], kept[1]


def validate(obj, scene):
    bm = module_loader.require()
    mesh, balls = last_build(obj, scene)
    # The build's tolerance, as `ballmesh convert --validate` (paper mode: the validator's
    # default, 1e-3 of the diagonal).
    report = bm.validate(balls, mesh, max_error=mesh.stats["tolerance_used"])
    settings = obj.ballmesh
    settings.validation_passed = report["passed"]
    settings.validation = ("%s: deviation %.4g of threshold %.4g, union->mesh %.4g, %d shells, genus %d"
                           % ("passed" if report["passed"] else "FAILED", report["deviation_max"],
                              report["threshold"], report["union_to_mesh_max"], report["mesh_shells"],
                              report["mesh_genus"]))
    if not report["passed"]:
        settings.validation += " (" + report["failures"] + ")"
    return report


class BALLMESH_OT_import_proxies(bpy.types.Operator, ImportHelper):
    """Import ball proxies (sphere trees, medial axes, molecules, glTF colliders) and mesh their union"""
    bl_idname = "import_scene.ballmesh_proxies"
    bl_label = "Import Ball Proxies"
    bl_options = {"REGISTER", "UNDO", "PRESET"}

    filter_glob: StringProperty(default=BALL_FILES, options={"HIDDEN"})
    make_mesh: BoolProperty(name="Union Mesh", default=True, description="Also mesh the union of the balls")
    mode: EnumProperty(name="Mode", items=MODES, default="TOLERANCE")
    relative_tolerance: FloatProperty(name="Tolerance", default=1e-3, min=1e-7, max=0.5, precision=6,
                                      description="As a fraction of the union's bounding-box diagonal")
    exact_normals: BoolProperty(name="Exact Normals", default=True,
                                description="The spheres' normals as custom split normals (sharp creases)")
    display: EnumProperty(name="Balls", items=[("INSTANCES", "Icospheres", "An icosphere per ball"),
                                                ("POINTS", "Point Cloud", "A point per ball with its radius")],
                          default="INSTANCES")

    def execute(self, context):
        try:
            bm = module_loader.require()
        except RuntimeError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        name = os.path.splitext(os.path.basename(self.filepath))[0]
        try:
            balls, report = bm.import_balls(self.filepath, report=True)
            rig = None
            if report["format"] in ("gltf", "json", "csv"):  # the formats that carry rigs
                try:
                    balls, rig = bm.import_rig(self.filepath)
                except bm.InvalidArgumentError:
                    rig = None  # static balls
        except bm.Error as error:
            self.report({"ERROR"}, "ballmesh: %s" % error)
            return {"CANCELLED"}
        collection = bpy.data.collections.new(name)
        context.scene.collection.children.link(collection)
        obj = scene_objects.make_balls_object(name, balls, collection, self.display, source=self.filepath)
        settings = obj.ballmesh
        settings.mode, settings.relative_tolerance = self.mode, self.relative_tolerance
        settings.exact_normals = self.exact_normals
        if rig is not None:
            scene_objects.make_armature(name, rig, obj, collection)
        if self.make_mesh:
            try:
                remesh(obj, context.scene)
            except bm.Error as error:
                self.report({"ERROR"}, "ballmesh: the balls were imported, the mesh failed: %s" % error)
                return {"FINISHED"}
        for selected in context.selected_objects:
            selected.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        self.report({"INFO"}, "ballmesh: %d balls from %s (%s)%s" % (
            len(balls), os.path.basename(self.filepath), report["format"],
            ", %d triangles" % settings.triangles if self.make_mesh else ""))
        return {"FINISHED"}


class BALLMESH_OT_remesh(bpy.types.Operator):
    """Mesh the union of the balls where they are at the current frame (posed with their rig)"""
    bl_idname = "object.ballmesh_remesh"
    bl_label = "Remesh at Current Frame"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return balls_object_of(context.active_object) is not None

    def execute(self, context):
        obj = balls_object_of(context.active_object)
        try:
            mesh = remesh(obj, context.scene)
        except failures() as error:
            self.report({"ERROR"}, "ballmesh: %s" % error)
            return {"CANCELLED"}
        self.report({"INFO"}, "ballmesh: %d triangles in %.3f s" % (mesh.triangle_count, obj.ballmesh.build_seconds))
        return {"FINISHED"}


class BALLMESH_OT_validate(bpy.types.Operator):
    """Check the union mesh against the balls with Embree ray queries"""
    bl_idname = "object.ballmesh_validate"
    bl_label = "Validate"

    @classmethod
    def poll(cls, context):
        return balls_object_of(context.active_object) is not None

    def execute(self, context):
        obj = balls_object_of(context.active_object)
        try:
            validate(obj, context.scene)
        except failures() as error:
            self.report({"ERROR"}, "ballmesh: %s" % error)
            return {"CANCELLED"}
        self.report({"INFO"} if obj.ballmesh.validation_passed else {"WARNING"}, "ballmesh: " + obj.ballmesh.validation)
        return {"FINISHED"}


class BALLMESH_OT_export_gltf(bpy.types.Operator, ExportHelper):
    """Export the union of the active balls at the current frame as glTF (the ballmesh exporter)"""
    bl_idname = "export_scene.ballmesh_gltf"
    bl_label = "Export ballmesh glTF"

    filename_ext = ".glb"
    filter_glob: StringProperty(default="*.glb;*.gltf", options={"HIDDEN"})
    normals: EnumProperty(name="Normals", default="exact", items=[
        ("exact", "Exact", "The spheres' normals (sharp creases)"), ("smooth", "Smooth", "Averaged normals"),
        ("none", "None", "No normals")])
    encoding: EnumProperty(name="Encoding", default="float", items=[
        ("float", "Float", "float32 positions"), ("quantized", "Quantized", "KHR_mesh_quantization"),
        ("draco", "Draco", "KHR_draco_mesh_compression"), ("meshopt", "Meshopt", "EXT_meshopt_compression")])
    colliders: EnumProperty(name="Colliders", default="none", items=[
        ("none", "None", "No collision geometry"), ("balls", "Balls", "KHR_implicit_shapes spheres"),
        ("mesh", "Mesh", "The mesh itself")])
    ball_attribute: BoolProperty(name="Ball Attribute", default=False, description="A per-vertex _BALL attribute")
    optimize_order: BoolProperty(name="Optimize Order", default=True,
                                 description="Vertex-cache and vertex-fetch order (off: the build's order)")
    max_position_error: FloatProperty(name="Max Position Error", default=0.0, min=0.0, precision=6,
                                      description="The most the encoding may move a vertex, in scene units "
                                                  "(0: a tenth of the tolerance; paper mode: 1e-4 of the diagonal)")
    draco_position_bits: IntProperty(name="Draco Position Bits", default=0, min=0, max=30,
                                     description="Draco's position quantization (0: from the position error)")
    draco_speed: IntProperty(name="Draco Speed", default=5, min=0, max=10,
                             description="Draco's encoder speed, 0 smallest .. 10 fastest")
    validate_first: BoolProperty(name="Validate", default=False,
                                 description="Validate the mesh and record the measured error in the file")

    @classmethod
    def poll(cls, context):
        return balls_object_of(context.active_object) is not None

    def execute(self, context):
        obj = balls_object_of(context.active_object)
        try:
            bm = module_loader.require()
            mesh, balls = last_build(obj, context.scene)
            measured = validate(obj, context.scene)["deviation_max"] if self.validate_first else None
            written = bm.write_gltf(self.filepath, mesh, balls, normals=self.normals, encoding=self.encoding,
                                    colliders=self.colliders, ball_attribute=self.ball_attribute,
                                    optimize_order=self.optimize_order,
                                    max_position_error=typed_value(self.max_position_error),
                                    draco_position_bits=self.draco_position_bits, draco_speed=self.draco_speed,
                                    measured_error=measured)
        except failures() as error:
            self.report({"ERROR"}, "ballmesh: %s" % error)
            return {"CANCELLED"}
        self.report({"INFO"}, "ballmesh: wrote %s (%d bytes, %d triangles)" % (
            os.path.basename(self.filepath), written["bytes"], written["triangles"]))
        return {"FINISHED"}


CLASSES = (BALLMESH_OT_import_proxies, BALLMESH_OT_remesh, BALLMESH_OT_validate, BALLMESH_OT_export_gltf)
