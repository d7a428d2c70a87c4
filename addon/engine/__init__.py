# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" render engine: a thin shell over :mod:`..scene.frames`.

Blender calls :meth:`CGAnalyticRenderEngine.render` for F12, Render Animation and the
command line (``blender -b file.blend -E CG_ANALYTIC -f 1``); the job is
:func:`..scene.frames.render_frame`. In the viewport's Rendered mode it calls
``view_update`` (the scene changed) and ``view_draw`` (each redraw):
:class:`..scene.viewport.ViewportRender` casts a step per redraw and
:func:`.viewport.draw_frame` draws the last finished frame. :meth:`update_render_passes` tells the Compositor
and the multilayer OpenEXR output which passes the view layer renders. Blender's own
panels (output, format, dimensions, view layer passes, film) are shown for the engine
by adding its id to their ``COMPAT_ENGINES``, as Blender's example engine does, and
taken away again on unregister.
"""

import bpy

from ..scene.frames import registered_passes, render_frame
from ..scene.viewport import ViewportRender
from . import ui
from .viewport import draw_frame

ENGINE_ID = "CG_ANALYTIC"


class CGAnalyticRenderEngine(bpy.types.RenderEngine):
    """Exact ray casting of the analytic surfaces: sphere Empties, ellipsoids, quadrics,
    point clouds."""

    bl_idname = ENGINE_ID
    bl_label = "CG Analytic"
    bl_use_preview = False
    bl_use_postprocess = True

    def render(self, depsgraph):
        render_frame(self, depsgraph)

    def view_update(self, context, depsgraph):
        self._viewport().scene_changed()

    def view_draw(self, context, depsgraph):
        viewport = self._viewport()
        viewport.follow(context.region, context.region_data, depsgraph)
        viewport.advance()
        if viewport.image is not None:
            draw_frame(self, context, viewport.image)
        if not viewport.finished:
            self.tag_redraw()

    def _viewport(self) -> ViewportRender:
        if getattr(self, "viewport_render", None) is None:
            self.viewport_render = ViewportRender()
        return self.viewport_render

    def update_render_passes(self, scene=None, renderlayer=None):
        for name, channels, channel_ids, kind in registered_passes(renderlayer):
            self.register_pass(scene, renderlayer, name, channels, channel_ids, kind)


def register():
    bpy.utils.register_class(CGAnalyticRenderEngine)
    ui.register(ENGINE_ID)


def unregister():
    ui.unregister(ENGINE_ID)
    bpy.utils.unregister_class(CGAnalyticRenderEngine)
