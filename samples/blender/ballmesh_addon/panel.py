# SPDX-License-Identifier: GPL-3.0-or-later
"""The sidebar panel (View3D > Sidebar > ballmesh): mode and tolerance of the active balls,
remesh, validation figures, export."""

import textwrap

import bpy

from . import module_loader, operators


class BALLMESH_PT_panel(bpy.types.Panel):
    bl_label = "ballmesh"
    bl_idname = "BALLMESH_PT_panel"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "ballmesh"

    def draw(self, context):
        layout = self.layout
        problem = module_loader.problem()
        if problem:
            box = layout.box()
            box.label(text="The ballmesh module does not load:", icon="ERROR")
            for line in textwrap.wrap(problem, 48):
                box.label(text=line)
            return
        layout.operator("import_scene.ballmesh_proxies", text="Import Ball Proxies", icon="IMPORT")
        obj = operators.balls_object_of(context.active_object)
        if obj is None:
            layout.label(text="Select a balls object (or its union)")
            return
        settings = obj.ballmesh
        layout.label(text="%s: %d balls" % (obj.name, len(obj.data.vertices)))
        layout.prop(settings, "mode", expand=True)
        row = layout.row()
        row.enabled = settings.mode == "TOLERANCE"
        row.prop(settings, "relative_tolerance")
        layout.prop(settings, "exact_normals")
        layout.operator("object.ballmesh_remesh", icon="MESH_ICOSPHERE")
        if settings.triangles:
            box = layout.box()
            box.label(text="frame %d: %d vertices, %d triangles" % (settings.built_frame, settings.vertices, settings.triangles))
            box.label(text=settings.topology)
            if settings.tolerance_used > 0:
                box.label(text="tolerance %.4g, built in %.3f s" % (settings.tolerance_used, settings.build_seconds))
            else:
                box.label(text="paper mode, built in %.3f s" % settings.build_seconds)
        layout.operator("object.ballmesh_validate", icon="CHECKMARK")
        if settings.validation:
            box = layout.box()
            icon = "CHECKMARK" if settings.validation_passed else "ERROR"
            for k, line in enumerate(textwrap.wrap(settings.validation, 48)):
                box.label(text=line, icon=icon if k == 0 else "NONE")
        layout.operator("export_scene.ballmesh_gltf", text="Export glTF", icon="EXPORT")


CLASSES = (BALLMESH_PT_panel,)
