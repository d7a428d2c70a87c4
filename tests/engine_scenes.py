# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Scenes and file reading for the "CG Analytic" render engine's tests.

Multilayer OpenEXR files are read back with the ``openexr`` wheel (not with Blender),
so what is checked is what another program finds in the file. Blender 4.5 writes
one part with every pass; 5.x writes a part per pass.
"""

import importlib
import math

import bpy
import numpy as np
import OpenEXR

from helpers import ADDON_MODULE

ENGINE = "CG_ANALYTIC"
DATA_PASSES = ("use_pass_z", "use_pass_normal", "use_pass_position", "use_pass_object_index")


def addon_module(name: str):
    return importlib.import_module(f"{ADDON_MODULE}.addon.{name}")


def add_sphere(name, location=(0.0, 0.0, 0.0), size=1.0, pass_index=0):
    obj = bpy.data.objects.new(name, None)
    obj.empty_display_type = "SPHERE"
    obj.empty_display_size = size
    obj.location = location
    obj.pass_index = pass_index
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_camera(location=(0.0, -10.0, 0.0), rotation=(math.pi / 2, 0.0, 0.0), size=(64, 48)):
    """A camera looking along +Y from ``location`` (the default), made the scene camera."""
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.location = location
    camera.rotation_euler = rotation
    scene = bpy.context.scene
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    return camera


def grey_world(color=(0.1, 0.2, 0.3)):
    """A world of one colour: its Background node's (5.x worlds always have nodes), else
    its viewport colour."""
    world = bpy.data.worlds.new("World")
    bpy.context.scene.world = world
    world.color = color
    background = world.node_tree and world.node_tree.nodes.get("Background")
    if background is not None:
        background.inputs["Color"].default_value = (*color, 1.0)
        background.inputs["Strength"].default_value = 1.0


def add_point_cloud(name, centres, radii, pass_index=0):
    """A PointCloud object with ``centres`` ``(P, 3)`` and a ``radius`` attribute."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(c) for c in centres], [], [])
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.update()  # the new object joins view_layer.objects
    for other in bpy.context.view_layer.objects:
        other.select_set(other is obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.convert(target="POINTCLOUD")
    obj = bpy.context.view_layer.objects.active
    radius = obj.data.attributes.get("radius") or obj.data.attributes.new(
        "radius", "FLOAT", "POINT"
    )
    radius.data.foreach_set("value", np.asarray(radii, dtype=np.float32))
    obj.pass_index = pass_index
    return obj


def mixed_scene(orthographic: bool = False):
    """Spheres, an ellipsoid (a non-uniformly scaled sphere Empty), a quadric and a point
    cloud in front of a camera, each with its own pass index."""
    camera = add_camera()
    if orthographic:
        camera.data.type = "ORTHO"
        camera.data.ortho_scale = 7.0
    add_sphere("Sphere", (-1.6, 0.0, 0.6), 0.8, pass_index=3)
    ellipsoid = add_sphere("Ellipsoid", (1.4, 1.0, 0.4), 0.6, pass_index=5)
    ellipsoid.scale = (1.6, 1.0, 0.7)
    ellipsoid.rotation_euler = (0.3, 0.2, 0.5)
    add_point_cloud(
        "Cloud",
        [(-0.5, -1.0, -1.2), (0.4, -0.5, -1.0), (1.5, 0.0, -1.4), (0.0, 2.0, 0.4)],
        [0.35, 0.45, 0.5, 0.7],
        pass_index=7,
    )
    bpy.ops.cg_geometry.add_quadric()
    quadric = bpy.context.view_layer.objects.active
    quadric.location = (0.0, 4.0, 1.8)
    quadric.pass_index = 9
    return camera


def enable_passes(view_layer=None, *names, cryptomatte=False):
    view_layer = view_layer or bpy.context.view_layer
    for name in names or DATA_PASSES:
        setattr(view_layer, name, True)
    own = view_layer.cg_geometry
    own.use_pass_point_index = own.use_pass_surface_kind = own.use_pass_shadow = True
    view_layer.use_pass_cryptomatte_object = cryptomatte


def render_exr(path, animation=False, engine=ENGINE):
    """Render with ``engine`` to multilayer OpenEXR (float32) at ``path``; with
    ``animation`` the frame range, ``path`` the output prefix."""
    scene = bpy.context.scene
    scene.render.engine = engine
    addon_module("scene.compat").set_multilayer_exr(scene.render.image_settings)
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = str(path)
    if animation:
        bpy.ops.render.render(animation=True)
    else:
        bpy.ops.render.render(write_still=True)


def read_exr(path) -> dict:
    """The passes of a multilayer OpenEXR file: ``"Pass"`` → ``(H, W, C)`` float32, rows
    from the bottom as Blender stores pixels (the layer name is dropped; 5.x's
    "Object Index" and "Ambient Occlusion" are read as 4.5's "IndexOB" and "AO")."""
    passes = {}
    with OpenEXR.File(str(path), separate_channels=True) as exr:
        for part in exr.parts:  # 4.5 writes one part; 5.x a part per pass
            for key, channel in part.channels.items():
                _layer, pass_name, component = key.split(".")
                pixels = np.array(channel.pixels)[::-1]
                passes.setdefault(pass_name, {})[component] = pixels
    order = "RGBAXYZVUW"
    names = {addon_module("scene.compat").pass_name(n): n for n in ("IndexOB", "AO")}
    return {
        names.get(name, name): np.stack(
            [parts[c] for c in sorted(parts, key=lambda c: order.find(c[-1]))], axis=-1
        ).astype(np.float32)
        for name, parts in passes.items()
    }


def exr_header(path) -> dict:
    """The header fields of every part of an OpenEXR file, joined."""
    header = {}
    with OpenEXR.File(str(path)) as exr:
        for part in exr.parts:
            header.update(part.header)
    return header
