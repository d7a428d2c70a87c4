# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "Closest Points" sidebar panel: the domain, the button and the last query."""

import bpy

from ..ops.closest_points import CG_OT_closest_points_from_mesh
from ..translations import contexts
from .common import ORDER_CLOSEST_POINTS, CGSidebarPanel, result_box, value_row


class VIEW3D_PT_cg_closest_points(CGSidebarPanel, bpy.types.Panel):
    """Signed distances from the selected meshes and point clouds to the analytic surfaces."""

    bl_idname = "VIEW3D_PT_cg_closest_points"
    bl_label = "Closest Points"
    bl_order = ORDER_CLOSEST_POINTS
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT"

    def draw(self, context):
        layout = self.layout
        props = context.scene.cg_geometry.closest_points
        column = layout.column()
        column.use_property_split = True
        column.prop(props, "domain")
        operator = layout.operator(CG_OT_closest_points_from_mesh.bl_idname, icon="DRIVER_DISTANCE")
        operator.domain = props.domain
        if props.has_result:
            box = result_box(layout, "Last Query", props)
            value_row(box, "Objects", f"{props.object_count}")
            value_row(box, "Elements", f"{props.elements}", text_ctxt=contexts.ADDON)
            value_row(box, "Inside", f"{props.inside}", text_ctxt=contexts.ADDON)
            value_row(box, "Smallest Distance", f"{props.nearest:.4g}")
            value_row(box, "Largest Distance", f"{props.farthest:.4g}")
            value_row(box, "Time", f"{props.seconds:.3g} s")


register, unregister = bpy.utils.register_classes_factory((VIEW3D_PT_cg_closest_points,))
