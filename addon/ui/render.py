"""The "Analytic Render" sidebar panel (the pass, the Render button, the last render) and
its entry in the Render menu."""

import bpy

from ..ops.render import CG_OT_render_spheres
from .common import CGSidebarPanel


def _value_row(layout, name: str, value: str) -> None:
    """A row with a translatable ``name`` and an untranslated ``value``."""
    row = layout.row()
    row.label(text=name)
    row.label(text=value, translate=False)


class VIEW3D_PT_cg_render(CGSidebarPanel, bpy.types.Panel):
    """Render the analytic surfaces from the scene camera, one exact ray per pixel."""

    bl_idname = "VIEW3D_PT_cg_render"
    bl_label = "Analytic Render"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.cg_geometry.render
        column = layout.column()
        column.use_property_split = True
        column.prop(props, "render_pass")
        camera = context.scene.camera
        if camera is None:
            layout.label(text="The scene has no camera", icon="ERROR")
        else:
            render = context.scene.render
            size = (
                f"{render.resolution_x * render.resolution_percentage // 100} × "
                f"{render.resolution_y * render.resolution_percentage // 100}"
            )
            layout.label(text=f"{camera.name}, {size}", icon="CAMERA_DATA", translate=False)
        operator = layout.operator(CG_OT_render_spheres.bl_idname, icon="RENDER_STILL")
        operator.render_pass = props.render_pass
        if props.has_result:
            box = layout.box()
            box.label(text=props.image_name, icon="IMAGE_DATA", translate=False)
            _value_row(box, "Size", f"{props.width} × {props.height}")
            _value_row(box, "Pixels Hit", f"{props.hit_pixels}")
            _value_row(box, "Surfaces", f"{props.surface_count}")
            _value_row(box, "Time", f"{props.seconds:.3f} s")


def draw_render_menu(self, context):
    self.layout.separator()
    self.layout.operator(CG_OT_render_spheres.bl_idname, icon="RENDER_STILL")


def register():
    bpy.utils.register_class(VIEW3D_PT_cg_render)
    bpy.types.TOPBAR_MT_render.append(draw_render_menu)


def unregister():
    bpy.types.TOPBAR_MT_render.remove(draw_render_menu)
    bpy.utils.unregister_class(VIEW3D_PT_cg_render)
