# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Drawing the viewport's frame (:class:`..scene.viewport.ViewportRender`) with ``gpu``.

The frame's linear RGBA goes into a float texture drawn over the whole region between
the engine's ``bind_display_space_shader`` and ``unbind_display_space_shader``, so the
scene's colour management (view transform, look, exposure) applies as in Cycles'
viewport. The texture is made once per frame and kept on the engine for the redraws
that show the same frame (the interface redraws the region for many reasons): a frame's
image is never written after it is finished, as every frame writes arrays of its own.
The ``gpu`` module exists only with a window: it is imported here, when Blender draws,
never at registration.
"""


def frame_texture(engine, image):
    """The texture of ``image`` ``(h, w, 4)`` float32, made when ``image`` is not the one
    ``engine`` last drew (the image is kept with it, so its identity is not reused)."""
    import gpu

    shown = getattr(engine, "shown_texture", None)
    if shown is None or shown[0] is not image:
        height, width = image.shape[:2]
        buffer = gpu.types.Buffer("FLOAT", width * height * 4, image.ravel())
        texture = gpu.types.GPUTexture((width, height), format="RGBA16F", data=buffer)
        engine.shown_texture = shown = (image, texture)
    return shown[1]


def draw_frame(engine, context, image) -> None:
    """Draw ``image`` ``(h, w, 4)`` float32 over the region of ``context``."""
    import gpu
    from gpu_extras.presets import draw_texture_2d

    texture = frame_texture(engine, image)
    region = context.region
    gpu.state.blend_set("ALPHA_PREMULT")
    engine.bind_display_space_shader(context.scene)
    draw_texture_2d(texture, (0, 0), region.width, region.height)
    engine.unbind_display_space_shader()
    gpu.state.blend_set("NONE")
