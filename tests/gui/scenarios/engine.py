# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" render engine in the window: the engine list, the viewport's
Rendered shading, F12 of the same view, and a .blend for the command line.

The scene camera is set to the viewport's own view (the add-on's conversion of the
view's matrices), so F12 renders what the viewport shows; both are saved as the
display shows them (the viewport as a screenshot, F12's result with ``save_render``).
"""

import bpy
import scene

ENGINE = "CG_ANALYTIC"
ADDON = "bl_ext.user_default.cg_geometry"


def camera_like_the_view(ui) -> None:
    """Make the scene camera see what the viewport sees, at the region's size."""
    import importlib

    import numpy as np

    camera_module = importlib.import_module(f"{ADDON}.addon.geometry.camera")
    region = ui.viewport
    view = region.data
    params = camera_module.camera_from_projection(
        np.linalg.inv(np.array(view.view_matrix)),
        np.array(view.window_matrix),
        (region.width, region.height),
    )
    camera = bpy.context.scene.camera
    camera.matrix_world = params.matrix.T.tolist()
    data = camera.data
    data.type = "ORTHO" if params.orthographic else "PERSP"
    data.lens, data.ortho_scale = params.lens, params.ortho_scale
    data.sensor_width, data.sensor_fit = params.sensor_width, "HORIZONTAL"
    data.shift_x, data.shift_y = params.shift
    data.clip_start, data.clip_end = params.clip
    render = bpy.context.scene.render
    render.resolution_x, render.resolution_y = region.width, region.height
    render.resolution_percentage = 100


def save_pixels(path, name: str) -> str:
    """The PNG at ``path`` as ``name``.npy: ``(H, W, 3)`` bytes as stored, rows from the
    top (read with Blender, as Non-Color: no conversion)."""
    import numpy as np

    image = bpy.data.images.load(str(path))
    image.colorspace_settings.name = "Non-Color"
    width, height = image.size
    pixels = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    values = np.round(pixels.reshape(height, width, 4)[::-1, :, :3] * 255).astype(np.uint8)
    np.save(path.with_name(f"{name}.npy"), values)
    return f"{name}.npy"


def image_editors_showing(name: str) -> int:
    return sum(
        1
        for window in bpy.context.window_manager.windows
        for area in window.screen.areas
        if area.type == "IMAGE_EDITOR"
        and area.spaces.active.image is not None
        and area.spaces.active.image.name == name
    )


def run(ui):
    scene.build(ui)
    context_scene = bpy.context.scene
    ui.results["engines"] = sorted(
        getattr(cls, "bl_idname", "") for cls in bpy.types.RenderEngine.__subclasses__()
    )
    context_scene.render.engine = ENGINE
    ui.results["engine_set"] = context_scene.render.engine
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.rotation_euler = (0.6, 0.2, 0.4)
    context_scene.collection.objects.link(sun)
    context_scene.world = None
    context_scene.cg_geometry.render.samples = 1
    context_scene.view_settings.view_transform = "Standard"
    space = ui.area.spaces.active
    space.shading.type = "RENDERED"
    space.overlay.show_overlays = False  # the picture alone: no grid, text or gizmos
    space.show_gizmo = False
    space.show_region_header = space.show_region_tool_header = False
    space.show_region_toolbar = False
    yield 0.5
    camera_like_the_view(ui)  # the region without its header is taller
    ui.redraw()
    yield 10.0  # the quarter frame, then the full one, a step per redraw
    region = ui.viewport
    left, top = ui.to_screen(region, 0, region.height)
    shot = ui.shot("viewport_rendered", crop=(left, top, region.width, region.height))
    ui.results["viewport_shot"] = save_pixels(ui.out_dir / shot, "viewport_rendered")
    # the pointer over the 3D View: the key goes to the window under it (no window
    # manager: the X focus is PointerRoot)
    yield from ui.move(ui.to_screen(region, region.width / 2, region.height / 2))
    windows_before = len(bpy.context.window_manager.windows)
    yield from ui.press_key_code("FK12", pause=0.2)  # F12
    windows = bpy.context.window_manager.windows
    yield from ui.until(lambda: len(windows) > windows_before, timeout=20)
    ui.results["f12_key_opened_a_window"] = len(windows) > windows_before
    result = bpy.data.images.get("Render Result")
    yield from ui.until(
        lambda: not bpy.app.is_job_running("RENDER") and result is not None and result.has_data,
        timeout=60,
    )
    yield 1.0
    ui.results["windows_opened"] = len(bpy.context.window_manager.windows) - windows_before
    ui.results["result_shown"] = image_editors_showing("Render Result")
    if result is None or not result.has_data:
        return
    path = ui.out_dir / "f12.png"
    context_scene.render.image_settings.file_format = "PNG"
    context_scene.render.image_settings.color_mode = "RGB"
    result.save_render(str(path))
    ui.results["f12"] = save_pixels(path, "f12")
    context_scene.frame_start, context_scene.frame_end = 1, 3
    context_scene.render.resolution_x, context_scene.render.resolution_y = 160, 120
    bpy.ops.wm.save_as_mainfile(filepath=str(ui.out_dir / "engine.blend"))
    ui.results["blend"] = "engine.blend"
