# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Render engine demo: the "CG Analytic" engine selected, its passes on, an animation.

Three sphere Empties (one moving over the frame range, one an ellipsoid), a quadric,
a coloured point cloud, a sun and a world colour; Render Properties › Render Engine is
"CG Analytic", the view layer renders Depth, Normal, Position, Object Index and
Cryptomatte Object, and the output is a multilayer OpenEXR file per frame. The
pictures (``render_engine_passes.png``, ``render_engine_cryptomatte.png``) are the
engine's own passes of frame 1, made by the engine's job.
"""

import importlib

import bpy
import numpy as np
from common import (
    PICTURE_SIZE,
    add_camera,
    add_instructions,
    add_mesh,
    add_sun,
    make_active,
    save_blend,
    set_up_screen,
)

BLEND = "render_engine.blend"
PASSES_IMAGE = "render_engine_passes.png"
CRYPTOMATTE_IMAGE = "render_engine_cryptomatte.png"
ENGINE = "CG_ANALYTIC"
PICKED = "Moving Sphere"


def add_sphere(name, location, size, pass_index, color=None):
    obj = bpy.data.objects.new(name, None)
    obj.empty_display_type = "SPHERE"
    obj.empty_display_size = size
    obj.location = location
    obj.pass_index = pass_index
    if color is not None:
        obj.color = (*color, 1.0)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_point_cloud():
    rng = np.random.default_rng(3)
    angle = np.linspace(0.0, 2.0 * np.pi, 24, endpoint=False)
    positions = np.column_stack((1.6 * np.cos(angle), 1.6 * np.sin(angle), 0.25 * angle - 0.6))
    obj = add_mesh("Point Cloud", np.round(positions + np.array([2.2, 0.5, 0.0]), 5))
    make_active(obj)
    bpy.ops.object.convert(target="POINTCLOUD")
    obj.pass_index = 4
    radius = obj.data.attributes.new("radius", "FLOAT", "POINT")
    radius.data.foreach_set("value", np.round(0.18 + 0.1 * rng.random(24), 5).astype(np.float32))
    colors = np.column_stack(
        (np.linspace(0.9, 0.1, 24), np.full(24, 0.4), np.linspace(0.1, 0.9, 24))
    )
    paint = obj.data.attributes.new("Color", "FLOAT_COLOR", "POINT")
    paint.data.foreach_set(
        "color", np.column_stack((colors, np.ones(24))).astype(np.float32).ravel()
    )
    return obj


def set_up():
    """The scene of ``render_engine.blend``, from the empty file."""
    scene = bpy.context.scene
    moving = add_sphere(PICKED, (-3.2, 0.0, 0.3), 0.9, 1, (0.8, 0.25, 0.15))
    moving.keyframe_insert("location", frame=1)
    moving.location.z = 1.6
    moving.keyframe_insert("location", frame=24)
    ellipsoid = add_sphere("Ellipsoid", (-0.8, 0.8, -0.2), 0.8, 2, (0.2, 0.5, 0.85))
    ellipsoid.scale = (1.5, 1.0, 0.7)
    ellipsoid.rotation_euler = (0.0, 0.4, 0.3)
    bpy.ops.cg_geometry.add_quadric(shape="CYLINDER", radius=0.45, location=(0.6, 2.5, 0.0))
    quadric = bpy.context.active_object
    quadric.pass_index = 3
    add_point_cloud()
    add_camera((0.0, -12.0, 4.0), look_at=(0.0, 0.5, 0.0), lens=40.0)
    add_sun(rotation=(0.7, 0.2, 0.6), energy=3.0)
    world = bpy.data.worlds.new("World")
    scene.world = world
    world.color = (0.05, 0.06, 0.08)  # a 4.5 world without nodes shows this colour
    background = world.node_tree and world.node_tree.nodes.get("Background")
    if background is not None:
        background.inputs["Color"].default_value = (0.05, 0.06, 0.08, 1.0)
    scene.render.engine = ENGINE
    scene.render.resolution_x, scene.render.resolution_y = 960, 640
    scene.frame_start, scene.frame_end = 1, 24
    scene.cg_geometry.render.samples = 4
    layer = bpy.context.view_layer
    for name in ("use_pass_z", "use_pass_normal", "use_pass_position", "use_pass_object_index"):
        setattr(layer, name, True)
    layer.use_pass_cryptomatte_object = True
    layer.cg_geometry.use_pass_point_index = True
    compat = importlib.import_module(f"{headless_module()}.addon.scene.compat")
    compat.set_multilayer_exr(scene.render.image_settings)
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = "//render_engine_frames/frame_"
    text = add_instructions(
        "CG Geometry: the CG Analytic render engine",
        [
            "Render Properties › Render Engine is 'CG Analytic': exact ray casting of",
            "the sphere Empties, the ellipsoid, the quadric and the point cloud (meshes",
            "are not drawn). View Layer › Passes lists the passes it renders.",
            "",
            "1. Press F12: the frame, its passes in the Image Editor's pass menu.",
            "2. Ctrl+F12 renders frames 1-24 (the red sphere rises) to multilayer",
            "   OpenEXR files in render_engine_frames/ beside this file; from a shell:",
            "   blender -b render_engine.blend -E CG_ANALYTIC -a",
            "3. Switch the 3D View to Rendered shading (Z › Rendered): a quick",
            "   quarter-resolution frame, then the full one.",
            "4. The Compositor's Cryptomatte node picks objects from CryptoObject.",
        ],
    )
    set_up_screen(text, view_location=(0.0, 0.5, 0.0), view_distance=14.0, view_angles=(70, 0))


def headless_module() -> str:
    import headless

    return headless.EXTENSION_MODULE


def frame_passes() -> tuple[dict, object]:
    """The engine's passes of the current frame at the picture size, and its job."""
    frames = importlib.import_module(f"{headless_module()}.addon.scene.frames")
    render = importlib.import_module(f"{headless_module()}.addon.scene.render")
    view = importlib.import_module(f"{headless_module()}.addon.scene.view")
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = PICTURE_SIZE
    job = render.RenderJob(
        view.DepsgraphView(bpy.context.evaluated_depsgraph_get()),
        frame=frames.frame_settings(scene, None),
    )
    job.step()
    names = [entry[0] for entry in frames.registered_passes(bpy.context.view_layer)]
    passes = frames.frame_passes(job, names)
    scene.render.resolution_x, scene.render.resolution_y = 960, 640
    width, height = PICTURE_SIZE
    return {k: v.reshape(height, width, -1) for k, v in passes.items()}, job


def to_display(linear: np.ndarray) -> np.ndarray:
    """Linear RGB to sRGB-encoded values (the sRGB transfer function)."""
    linear = np.clip(linear, 0.0, 1.0)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


def quarter(rgb: np.ndarray) -> np.ndarray:
    """Half the size per side (mean of 2 × 2 pixels)."""
    height, width = rgb.shape[:2]
    return rgb.reshape(height // 2, 2, width // 2, 2, 3).mean(axis=(1, 3))


def save_png(path, rgb: np.ndarray) -> None:
    height, width = rgb.shape[:2]
    image = bpy.data.images.new(path.stem, width, height, alpha=False, float_buffer=False)
    image.colorspace_settings.name = "Non-Color"  # the values as they are
    rgba = np.concatenate((rgb, np.ones((height, width, 1))), axis=2)
    image.pixels.foreach_set(rgba.astype(np.float32).ravel())
    image.filepath_raw = str(path)
    image.file_format = "PNG"
    image.save()
    bpy.data.images.remove(image)


def passes_picture(path, passes: dict) -> None:
    """Combined, Depth, Normal and Object Index side by side (2 × 2, each half size)."""
    hit = passes["IndexOB"][..., 0] > 0
    depth = passes["Depth"][..., 0]
    near, far = depth[hit].min(), depth[hit].max()
    depth_grey = np.where(hit, 1.0 - 0.85 * (depth - near) / (far - near), 0.0)
    index = passes["IndexOB"][..., 0]
    palette = np.array(
        [[0, 0, 0], [0.9, 0.3, 0.2], [0.2, 0.5, 0.9], [0.9, 0.8, 0.2], [0.3, 0.8, 0.4]]
    )
    tiles = [
        to_display(passes["Combined"][..., :3]),
        np.repeat(depth_grey[..., None], 3, axis=2),
        np.where(hit[..., None], 0.5 * (passes["Normal"] + 1.0), 0.0),
        palette[np.clip(index.astype(int), 0, len(palette) - 1)],
    ]
    small = [quarter(tile) for tile in tiles]
    save_png(path, np.vstack([np.hstack(small[2:]), np.hstack(small[:2])]))


def cryptomatte_picture(path, passes: dict, job) -> None:
    """The matte of one object picked from the CryptoObject passes by its manifest id
    (what the Compositor's Cryptomatte node computes), over the Combined pass."""
    cryptomatte = importlib.import_module(f"{headless_module()}.addon.geometry.cryptomatte")
    wanted = cryptomatte.hash_to_float(cryptomatte.name_hash(PICKED))
    matte = np.zeros(passes["Combined"].shape[:2])
    for name, pixels in passes.items():
        if name.startswith("CryptoObject"):
            for rank in (0, 2):
                matte += np.where(pixels[..., rank] == wanted, pixels[..., rank + 1], 0.0)
    shown = to_display(passes["Combined"][..., :3]) * 0.35
    shown = shown * (1.0 - matte[..., None]) + matte[..., None] * np.array([1.0, 0.85, 0.3])
    save_png(path, shown)


def build(blend_dir, image_dir):
    set_up()
    blend = save_blend(blend_dir / BLEND)
    passes, job = frame_passes()
    passes_picture(image_dir / PASSES_IMAGE, passes)
    cryptomatte_picture(image_dir / CRYPTOMATTE_IMAGE, passes, job)
    return [blend, image_dir / PASSES_IMAGE, image_dir / CRYPTOMATTE_IMAGE]
