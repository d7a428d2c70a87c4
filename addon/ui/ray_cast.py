# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "Ray Casting" sidebar panel: settings, the casting buttons and the last hit."""

import bpy
from bpy.app.translations import pgettext_iface

from ..geometry import GeometryError, backend, backend_status, native_available
from ..ops.ray_cast import CG_OT_add_analytic_sphere, CG_OT_cast_ray, CG_OT_pick_ray
from ..translations import contexts
from .common import ORDER_RAY_CASTING, CGSidebarPanel, value_row, vector_row

# The panel lists this many of the last ray's hits (with All Hits).
MAX_LISTED_HITS = 12
ROOT_LABELS = {"MISS": "No real roots", "TANGENT": "Root", "SECANT": "Roots"}


def _pass_settings(operator, props) -> None:
    operator.selected_only = props.selected_only
    operator.show_results = props.show_results
    operator.miss_length = props.miss_length
    operator.all_hits = props.all_hits


def _draw_backend(layout) -> None:
    """Which ray casting backend runs (native: with the platform and the instruction
    set, "native (linux-x64, avx2)"), and a note when numpy stands in for native."""
    try:
        name = backend()
    except GeometryError as error:
        layout.label(text=error.translated(pgettext_iface), icon="ERROR", translate=False)
        return
    value_row(layout, "Backend", backend_status() if name == "native" else name)
    if name == "numpy" and not native_available():
        layout.label(text="The native library did not load; numpy runs", icon="INFO")


class VIEW3D_PT_cg_ray_casting(CGSidebarPanel, bpy.types.Panel):
    """Cast rays against analytic sphere Empties and show the last hit."""

    bl_idname = "VIEW3D_PT_cg_ray_casting"
    bl_label = "Ray Casting"
    bl_order = ORDER_RAY_CASTING

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT"

    def draw(self, context):
        layout = self.layout
        props = context.scene.cg_geometry.ray
        column = layout.column()
        column.use_property_split = True
        column.prop(props, "selected_only")
        column.prop(props, "show_results")
        column.prop(props, "miss_length")
        column.prop(props, "all_hits")
        obj = context.active_object
        source = obj.name if obj is not None else pgettext_iface("3D Cursor")
        layout.label(text=f"{source} −Z", icon="EMPTY_SINGLE_ARROW", translate=False)
        row = layout.row(align=True)
        _pass_settings(row.operator(CG_OT_cast_ray.bl_idname, icon="LIGHT_SUN"), props)
        _pass_settings(row.operator(CG_OT_pick_ray.bl_idname, icon="RESTRICT_SELECT_OFF"), props)
        layout.operator(CG_OT_add_analytic_sphere.bl_idname, icon="SPHERE")
        _draw_backend(layout)
        if props.has_result:
            self._draw_result(layout.box(), props)

    @staticmethod
    def _draw_result(box, props) -> None:
        box.label(text="Last Ray", icon="INFO")
        vector_row(box, "Origin", props.origin, text_ctxt=contexts.ADDON)
        vector_row(box, "Direction", props.direction)
        if not props.hit:
            box.label(text="Miss")
            return
        row = box.row()
        row.label(text="Hit")
        row.label(text=props.object_name, translate=False)
        row = box.row()
        row.label(text="Surface")
        row.prop(props, "surface", text="", emboss=False)
        if props.surface == "POINT":
            value_row(box, "Point Index", f"{props.point_index}")
        value_row(box, "t", f"{props.t:.6g}")
        vector_row(box, "Point", props.point)
        vector_row(box, "Normal", props.normal)
        row = box.row()
        row.label(text="Line", text_ctxt=contexts.ADDON)
        row.prop(props, "kind", text="", emboss=False)
        roots = ", ".join(f"{t:.6g}" for t in props.roots[: props.root_count])
        value_row(box, ROOT_LABELS[props.kind], roots, text_ctxt=contexts.ADDON)
        if len(props.hits):
            box.label(text="All Hits")
            for hit in props.hits[:MAX_LISTED_HITS]:
                row = box.row()
                row.label(text=f"{hit.t:.6g}", translate=False)
                row.label(text=hit.object_name, translate=False)
                row.label(text="Enters" if hit.entering else "Leaves")
            if len(props.hits) > MAX_LISTED_HITS:
                value_row(box, "More hits", f"{len(props.hits) - MAX_LISTED_HITS}")


register, unregister = bpy.utils.register_classes_factory((VIEW3D_PT_cg_ray_casting,))
