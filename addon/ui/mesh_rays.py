# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "Rays from Mesh" sidebar panel: settings, the button and the last cast."""

import bpy

from ..ops.mesh_rays import CG_OT_cast_rays_from_mesh
from .common import ORDER_MESH_RAYS, CGSidebarPanel, result_box, value_row


class VIEW3D_PT_cg_mesh_rays(CGSidebarPanel, bpy.types.Panel):
    """Cast rays from the active mesh's vertices or faces into hit attributes."""

    bl_idname = "VIEW3D_PT_cg_mesh_rays"
    bl_label = "Rays from Mesh"
    bl_order = ORDER_MESH_RAYS
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        return context.mode in {"OBJECT", "EDIT_MESH"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.cg_geometry.mesh_rays
        column = layout.column()
        column.use_property_split = True
        column.prop(props, "domain")
        column.prop(props, "along")
        if props.along == "FIXED":
            column.prop(props, "direction")
        column.prop(props, "selected_only")
        operator = layout.operator(CG_OT_cast_rays_from_mesh.bl_idname, icon="LIGHT_SUN")
        operator.domain = props.domain
        operator.along = props.along
        operator.direction = props.direction
        operator.selected_only = props.selected_only
        if props.has_result:
            box = result_box(layout, "Last Cast", props)
            value_row(box, "Rays", f"{props.rays}")
            value_row(box, "Hits", f"{props.hits}")
            value_row(box, "Time", f"{props.seconds:.3g} s")


register, unregister = bpy.utils.register_classes_factory((VIEW3D_PT_cg_mesh_rays,))
