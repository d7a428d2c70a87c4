# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "Barycentric" sidebar panel, its Mesh menu entries and the viewport overlay.

The overlay writes the last weights next to the corners of the stored faces and marks
their projected query points. Its draw handler is added on first use, never at
registration, and only where drawing exists (not in ``--background``); ``gpu``, ``blf``
and the drawing helpers are imported inside the draw callback. The handle lives in
``_draw_handle`` and is removed on unregister.
"""

import bpy
from bpy.app.translations import pgettext_iface

from ..translations import contexts
from .common import ORDER_BARYCENTRIC, CGSidebarPanel, format_vector, value_row, vector_row

WEIGHTS_OPERATOR = "cg_geometry.barycentric_weights"
COLORS_OPERATOR = "cg_geometry.barycentric_colors"
INTERPOLATE_OPERATOR = "cg_geometry.interpolate_at_point"

_draw_handle = None

ACTIVE_COLOR = (1.0, 0.85, 0.2, 1.0)
OTHER_COLOR = (0.85, 0.85, 0.85, 0.9)
# Labels sit this fraction of the way from each corner towards the face's centre, so the
# labels of faces sharing a corner do not overlap.
LABEL_INSET = 0.2


def _draw_overlay():
    """POST_PIXEL callback: weights at the corners, a dot at each projected point."""
    context = bpy.context
    group = getattr(context.scene, "cg_geometry", None)
    props = group.barycentric if group is not None else None
    if props is None or not (props.show_overlay and props.has_result):
        return
    import blf
    from bpy_extras.view3d_utils import location_3d_to_region_2d
    from gpu_extras.presets import draw_circle_2d
    from mathutils import Vector

    region, view = context.region, context.region_data
    font = 0
    blf.size(font, 12)
    styles = [(props.active, ACTIVE_COLOR, 6), *((face, OTHER_COLOR, 4) for face in props.faces)]
    for face, color, radius in styles:
        if not face.corners:
            continue
        centre = sum((Vector(c.position) for c in face.corners), Vector()) / len(face.corners)
        blf.color(font, *color)
        for corner in face.corners:
            at = Vector(corner.position).lerp(centre, LABEL_INSET)
            xy = location_3d_to_region_2d(region, view, at)
            if xy is not None:
                blf.position(font, xy.x, xy.y, 0)
                blf.draw(font, f"{corner.weight:.3f}")
        xy = location_3d_to_region_2d(region, view, face.projected)
        if xy is not None:
            draw_circle_2d(xy, color, radius)


def drawing_available() -> bool:
    """Whether viewports are drawn (False under ``blender --background``)."""
    return not bpy.app.background


def add_overlay() -> None:
    """Add the overlay's draw handler (once). The handler itself needs no GPU."""
    global _draw_handle
    if _draw_handle is None:
        _draw_handle = bpy.types.SpaceView3D.draw_handler_add(
            _draw_overlay, (), "WINDOW", "POST_PIXEL"
        )


def remove_overlay() -> None:
    """Remove the overlay's draw handler if there is one."""
    global _draw_handle
    if _draw_handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_draw_handle, "WINDOW")
        _draw_handle = None


def update_overlay(context) -> None:
    """Add the overlay when it is switched on and drawing is available; redraw 3D Views."""
    if context.scene.cg_geometry.barycentric.show_overlay and drawing_available():
        add_overlay()
    for area in context.screen.areas if context.screen is not None else ():
        if area.type == "VIEW_3D":
            area.tag_redraw()


def _face_label(face) -> str:
    return f"{face.object_name} · {face.face}"


class VIEW3D_PT_cg_barycentric(CGSidebarPanel, bpy.types.Panel):
    """Barycentric weights of a point on the selected faces."""

    bl_idname = "VIEW3D_PT_cg_barycentric"
    bl_label = "Barycentric"
    bl_order = ORDER_BARYCENTRIC

    @classmethod
    def poll(cls, context):
        return context.mode in {"OBJECT", "EDIT_MESH"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.cg_geometry.barycentric
        if context.mode != "EDIT_MESH":
            layout.label(text="Enter Edit Mode and select faces", icon="INFO")
        column = layout.column()
        column.use_property_split = True
        column.prop(props, "source")
        if props.source == "POINT":
            column.prop(props, "point")
        operator = layout.operator(WEIGHTS_OPERATOR, icon="PIVOT_CURSOR")
        operator.source, operator.point = props.source, props.point
        layout.prop(props, "show_overlay")
        if props.has_result:
            self._draw_result(layout, props)
        self._draw_colors(layout.box(), props)
        self._draw_interpolate(layout.box(), context, props)

    @staticmethod
    def _draw_result(layout, props) -> None:
        box = layout.box()
        vector_row(box, "Query Point", props.query_point)
        value_row(box, "Faces", str(props.face_count))
        value_row(box, "Contain Point", str(props.inside_count))
        if props.degenerate_count:
            value_row(box, "Zero Area, Skipped", str(props.degenerate_count), icon="ERROR")
        face = props.active
        title = "Active Face" if props.active_is_mesh_active else "Nearest Face"
        box.label(text=title, icon="FACESEL")
        box.label(text=_face_label(face), translate=False)
        grid = box.grid_flow(columns=2, even_columns=True)
        for corner in face.corners:
            grid.label(text=f"v{corner.vertex}", translate=False)
            grid.label(text=f"{corner.weight:.6f}", translate=False)
        if face.corner_count > len(face.corners):
            value_row(box, "More Corners", str(face.corner_count - len(face.corners)))
        value_row(
            box,
            "Inside" if face.inside else "Outside",
            f"d = {face.distance:.6g}",
            text_ctxt=contexts.ADDON,
        )
        if props.faces:
            box.label(text="Other Selected Faces")
            table = box.column(align=True)
            for other in props.faces:
                weights = " ".join(f"{c.weight:.3f}" for c in other.corners)
                more = " …" if other.corner_count > len(other.corners) else ""
                mark = pgettext_iface("Inside" if other.inside else "Outside", contexts.ADDON)
                table.label(
                    text=f"{other.object_name}:{other.face}  {weights}{more}  {mark}  "
                    f"d={other.distance:.3g}",
                    translate=False,
                )
            hidden = props.face_count - 1 - len(props.faces)
            if hidden > 0:
                value_row(box, "More Faces", str(hidden))

    @staticmethod
    def _draw_colors(box, props) -> None:
        column = box.column()
        column.use_property_split = True
        column.prop(props, "color_type")
        column.prop(props, "show_colors")
        operator = box.operator(COLORS_OPERATOR, icon="COLOR")
        operator.data_type, operator.show_in_viewport = props.color_type, props.show_colors

    @staticmethod
    def _draw_interpolate(box, context, props) -> None:
        obj = context.active_object
        if obj is not None and obj.type == "MESH":
            box.prop_search(props, "attribute", obj.data, "attributes")
        else:
            box.prop(props, "attribute")
        operator = box.operator(INTERPOLATE_OPERATOR, icon="UV")
        operator.attribute = props.attribute
        operator.source, operator.point = props.source, props.point
        if props.has_value:
            size = props.value_size
            box.label(
                text=f"{props.value_attribute} ({props.value_domain.lower()}, "
                f"{props.value_object}:{props.value_face})",
                translate=False,
            )
            box.label(text=format_vector(props.value[:size]), translate=False)
            if not props.value_inside and props.value_domain != "FACE":
                box.label(text="Outside the face: extrapolated", icon="ERROR")


class CG_MT_barycentric(bpy.types.Menu):
    """Barycentric weights of a point on the selected faces."""

    bl_idname = "CG_MT_barycentric"
    bl_label = "Barycentric"

    def draw(self, context):
        layout = self.layout
        layout.operator(WEIGHTS_OPERATOR)
        layout.operator(COLORS_OPERATOR)
        layout.operator(INTERPOLATE_OPERATOR)


def draw_edit_mesh_menu(self, context):
    self.layout.separator()
    self.layout.menu(CG_MT_barycentric.bl_idname)


CLASSES = (VIEW3D_PT_cg_barycentric, CG_MT_barycentric)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.VIEW3D_MT_edit_mesh.append(draw_edit_mesh_menu)


def unregister():
    remove_overlay()
    bpy.types.VIEW3D_MT_edit_mesh.remove(draw_edit_mesh_menu)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
