# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" engine's panels: Render Properties › Sampling and Performance, View
Layer › Passes, and Blender's own panels opened to the engine (see :mod:`.`)."""

import bpy

from ..translations import contexts

# Blender's panels that draw settings other engines have and this one does not use.
EXCLUDED_PANELS = {"VIEWLAYER_PT_filter", "VIEWLAYER_PT_layer_passes"}


def blender_panels():
    """Blender's panels shown for its own engines (``BLENDER_RENDER`` in their
    ``COMPAT_ENGINES``), as Blender's example render engine gathers them."""
    return [
        panel
        for panel in bpy.types.Panel.__subclasses__()
        if "BLENDER_RENDER" in getattr(panel, "COMPAT_ENGINES", ())
        and panel.__name__ not in EXCLUDED_PANELS
    ]


class CGEnginePanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    COMPAT_ENGINES = set()

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


class RENDER_PT_cg_analytic_sampling(CGEnginePanel, bpy.types.Panel):
    """Samples of the Combined pass and the world's occlusion."""

    bl_label = "Sampling"
    bl_context = "render"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        settings = context.scene.cg_geometry.render
        layout.prop(settings, "samples")
        layout.prop(settings, "use_world_occlusion")
        column = layout.column()
        column.prop(settings, "ao_samples")
        column.prop(settings, "ao_distance")


class RENDER_PT_cg_analytic_performance(CGEnginePanel, bpy.types.Panel):
    """Blender's render data kept from one frame to the next."""

    bl_label = "Performance"
    bl_context = "render"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        # Blender keeps the render's scene (its depsgraph) between the frames of an
        # animation instead of building it again for each: a frame of a thousand
        # Empties costs a tenth of a second less (docs/render-engine.md)
        layout.prop(context.scene.render, "use_persistent_data")


class VIEWLAYER_PT_cg_analytic_passes(CGEnginePanel, bpy.types.Panel):
    """The passes the engine renders for the view layer."""

    bl_label = "Passes"
    bl_context = "view_layer"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        view_layer = context.view_layer
        column = layout.column(heading="Data", heading_ctxt=contexts.ADDON)
        for name in ("use_pass_z", "use_pass_normal", "use_pass_position"):
            column.prop(view_layer, name)
        column.prop(view_layer, "use_pass_object_index")
        column = layout.column(heading="Light")
        column.prop(view_layer, "use_pass_ambient_occlusion")
        own = view_layer.cg_geometry
        column.prop(own, "use_pass_shadow")
        column = layout.column(heading="Analytic")
        column.prop(own, "use_pass_point_index")
        column.prop(own, "use_pass_surface_kind")
        column = layout.column(heading="Cryptomatte")
        column.prop(view_layer, "use_pass_cryptomatte_object", text="Object")
        row = column.row()
        row.active = view_layer.use_pass_cryptomatte_object
        row.prop(view_layer, "pass_cryptomatte_depth", text="Levels")


PANELS = (
    RENDER_PT_cg_analytic_sampling,
    RENDER_PT_cg_analytic_performance,
    VIEWLAYER_PT_cg_analytic_passes,
)


def register(engine_id: str):
    for panel in blender_panels():
        panel.COMPAT_ENGINES.add(engine_id)
    for panel in PANELS:
        panel.COMPAT_ENGINES = {engine_id}
        bpy.utils.register_class(panel)


def unregister(engine_id: str):
    for panel in reversed(PANELS):
        bpy.utils.unregister_class(panel)
    for panel in blender_panels():
        panel.COMPAT_ENGINES.discard(engine_id)
