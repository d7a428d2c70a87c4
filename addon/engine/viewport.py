# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Drawing the viewport's frame (:class:`..scene.viewport.ViewportRender`) with ``gpu``.

The frame's linear RGBA goes into a float texture drawn over the whole region between
the engine's ``bind_display_space_shader`` and ``unbind_display_space_shader``, so the
scene's colour management (view transform, look, exposure) applies as in Cycles'
viewport. The ``gpu`` module exists only with a window: it is imported here, when
Blender draws, never at registration.
"""


def draw_frame(engine, context, image) -> None:
    """Draw ``image`` ``(h, w, 4)`` float32 over the region of ``context``."""
    import gpu
    from gpu_extras.presets import draw_texture_2d

    height, width = image.shape[:2]
    buffer = gpu.types.Buffer("FLOAT", width * height * 4, image.ravel())
    texture = gpu.types.GPUTexture((width, height), format="RGBA16F", data=buffer)
    region = context.region
    gpu.state.blend_set("ALPHA_PREMULT")
    engine.bind_display_space_shader(context.scene)
    draw_texture_2d(texture, (0, 0), region.width, region.height)
    engine.unbind_display_space_shader()
    gpu.state.blend_set("NONE")
