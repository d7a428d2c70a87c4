"""Shared pieces of the demo scenes: camera, light, instructions text, save and render."""

import pathlib

import bpy


def add_camera(location, look_at=(0.0, 0.0, 0.0), lens=50.0):
    """A scene camera at ``location`` aimed at ``look_at``; it becomes the scene camera."""
    from mathutils import Vector

    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.data.lens = lens
    bpy.context.scene.collection.objects.link(camera)
    camera.location = location
    direction = Vector(look_at) - Vector(location)
    camera.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.camera = camera
    return camera


def add_sun(rotation=(0.6, 0.2, 0.8), energy=3.0):
    """A sun light, so Workbench studio lighting and Cycles both have light."""
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = energy
    sun.rotation_euler = rotation
    bpy.context.scene.collection.objects.link(sun)
    return sun


def add_instructions(title: str, lines: list[str]):
    """A text block "README" that opens with the file: what the demo shows, what to click."""
    text = bpy.data.texts.new("README")
    text.write(f"{title}\n{'=' * len(title)}\n\n" + "\n".join(lines) + "\n")
    return text


def render_workbench(path: pathlib.Path, resolution=(480, 320), color_type="MATERIAL"):
    """Render the scene camera with Workbench to a PNG at ``path``."""
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = color_type
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    return path


def save_blend(path: pathlib.Path):
    """Save the current file to ``path`` (relative paths, no backup file)."""
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False, copy=False)
    return path
