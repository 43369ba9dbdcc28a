# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh for Blender: import ball proxies, mesh their union exactly, pose them on their
rig and remesh, validate, and export glTF, with the ballmesh library itself (lib/ballmesh,
the Python module compiled for Blender's Python)."""

bl_info = {
    "name": "ballmesh",
    "author": "the ballmesh developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > Ball Proxies; File > Export > ballmesh glTF; View3D > Sidebar > ballmesh",
    "description": "The boundary of a union of balls as a closed triangle mesh: import, remesh, validate, glTF",
    "category": "Import-Export",
}

import bpy  # noqa: E402
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty  # noqa: E402

from . import module_loader, operators, panel  # noqa: E402


class BallmeshSettings(bpy.types.PropertyGroup):
    """Per balls object: how to mesh it, and what the last build and validation found."""
    mode: EnumProperty(name="Mode", items=operators.MODES, default="TOLERANCE")
    relative_tolerance: FloatProperty(name="Tolerance", default=1e-3, min=1e-7, max=0.5, precision=6,
                                      description="As a fraction of the union's bounding-box diagonal")
    exact_normals: BoolProperty(name="Exact Normals", default=True,
                                description="The spheres' normals as custom split normals")
    mesh_object: PointerProperty(name="Union", type=bpy.types.Object)
    vertices: IntProperty()
    triangles: IntProperty()
    topology: StringProperty()
    tolerance_used: FloatProperty()
    build_seconds: FloatProperty()
    built_frame: IntProperty()
    validation: StringProperty()
    validation_passed: BoolProperty()


def menu_import(self, context):
    self.layout.operator(operators.BALLMESH_OT_import_proxies.bl_idname,
                         text="Ball Proxies (.xyzr .sph .ma .pdb .pqr .csv .json .glb)")


def menu_export(self, context):
    self.layout.operator(operators.BALLMESH_OT_export_gltf.bl_idname, text="ballmesh glTF (.glb .gltf)")


CLASSES = (BallmeshSettings,) + operators.CLASSES + panel.CLASSES


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.ballmesh = PointerProperty(type=BallmeshSettings)
    bpy.types.TOPBAR_MT_file_import.append(menu_import)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)
    if module_loader.problem():  # say it at once, not only when an operator runs
        print("ballmesh add-on: " + module_loader.problem())


def unregister():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)
    del bpy.types.Object.ballmesh
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
