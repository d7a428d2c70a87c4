# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Shared pieces of the demo scenes: camera, light, the screen layout, save and render.

Every demo file opens the same way: the 3D View with its sidebar open (the user picks
the "CG Geometry" tab: the active tab of a region is read-only from Python) and, on its
left, a Text Editor showing the text block "README" that says what to click.
"""

import pathlib
import zlib

import bpy
import numpy as np

SIDEBAR_TAB = "CG Geometry"
PICTURE_SIZE = (480, 320)
PICTURE_BACKGROUND = (0.93, 0.93, 0.93)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# The chunks that hold text or a time stamp, left out of the pictures.
PNG_METADATA_CHUNKS = {b"tEXt", b"zTXt", b"iTXt", b"tIME"}
# Share of the window's 3D View given to the README text on the left.
README_WIDTH = 0.3


def add_camera(location, look_at=(0.0, 0.0, 0.0), lens=50.0, ortho_scale=None):
    """A scene camera at ``location`` aimed at ``look_at``; it becomes the scene camera.

    With ``ortho_scale`` the camera is orthographic with that view width.
    """
    from mathutils import Vector

    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.data.lens = lens
    if ortho_scale is not None:
        camera.data.type = "ORTHO"
        camera.data.ortho_scale = ortho_scale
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


def add_mesh(name: str, vertices, faces=(), edges=(), collection=None):
    """A mesh object from plain vertex/face/edge lists, linked to ``collection``."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(np.asarray(vertices, dtype=np.float64).tolist(), list(edges), list(faces))
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    (collection or bpy.context.scene.collection).objects.link(obj)
    return obj


def add_point_cloud(name: str, positions, radii):
    """A PointCloud object with points at ``positions`` ``(P, 3)`` and a float ``radius``
    attribute ``radii`` ``(P,)``, made the active object: a mesh of the points, converted
    (Blender 5.0's Python API cannot add points to a PointCloud directly)."""
    obj = add_mesh(name, positions)
    make_active(obj)
    bpy.ops.object.convert(target="POINTCLOUD")
    obj.data.name = name
    radius = obj.data.attributes.get("radius") or obj.data.attributes.new(
        "radius", "FLOAT", "POINT"
    )
    radius.data.foreach_set("value", np.asarray(radii, dtype=np.float32))
    return obj


def add_grid(name: str, size: float, count: int, collection=None):
    """A flat square grid of ``count`` × ``count`` vertices, ``size`` wide, centred on the
    origin in the XY plane, with quad faces (the sensor grids the attributes colour)."""
    steps = np.linspace(-size / 2, size / 2, count)
    x, y = np.meshgrid(steps, steps)
    vertices = np.column_stack((x.ravel(), y.ravel(), np.zeros(x.size)))
    faces = [
        (r * count + c, r * count + c + 1, (r + 1) * count + c + 1, (r + 1) * count + c)
        for r in range(count - 1)
        for c in range(count - 1)
    ]
    return add_mesh(name, vertices, faces=faces, collection=collection)


def make_active(obj, *others):
    """Select ``obj`` (and ``others``) only, and make ``obj`` the active object."""
    view_layer = bpy.context.view_layer
    view_layer.update()  # objects linked since the last update join view_layer.objects
    for other in view_layer.objects:
        other.select_set(other == obj or other in others)
    view_layer.objects.active = obj


def add_ray_emitter(location, look_at, name="Ray Emitter"):
    """A small cone whose tip points along its local −Z axis (the axis Cast Ray casts
    along from the active object), aimed from ``location`` at ``look_at``."""
    import bmesh
    from mathutils import Matrix, Vector

    bm = bmesh.new()
    tip_down = Matrix.Translation((0.0, 0.0, 0.15)) @ Matrix.Rotation(np.pi, 4, "X")
    bmesh.ops.create_cone(
        bm, cap_ends=True, segments=16, radius1=0.15, radius2=0.0, depth=0.4, matrix=tip_down
    )
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    emitter = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(emitter)
    emitter.location = location
    direction = Vector(look_at) - Vector(location)
    emitter.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    return emitter


def add_instructions(title: str, lines: list[str]):
    """A text block "README" that opens with the file: what the demo shows, what to click."""
    text = bpy.data.texts.new("README")
    opening = [
        f"Open the sidebar's '{SIDEBAR_TAB}' tab: the sidebar (N) is open on the right",
        "of the 3D View; click its tab labelled 'CG Geometry'.",
        "",
    ]
    text.write(f"{title}\n{'=' * len(title)}\n\n" + "\n".join(opening + lines) + "\n")
    text.current_line_index = 0
    return text


def _view3d_area(screen):
    return next(area for area in screen.areas if area.type == "VIEW_3D")


def set_up_screen(text, view_location=(0.0, 0.0, 0.0), view_distance=12.0, view_angles=None):
    """The layout the demo opens with: sidebar open, README on the left, a framed view.

    ``view_angles`` (pitch about X, then turn about Z, in degrees) orients the 3D View;
    by default it keeps Blender's. The sidebar's tab cannot be chosen from Python
    (``Region.active_panel_category`` is read-only), so the README says which to click.
    """
    from mathutils import Euler

    window = bpy.context.window_manager.windows[0]
    area = _view3d_area(window.screen)
    space = area.spaces.active
    space.show_region_ui = True
    region_3d = space.region_3d
    region_3d.view_location = view_location
    region_3d.view_distance = view_distance
    if view_angles is not None:
        pitch, turn = np.radians(view_angles)
        region_3d.view_rotation = Euler((pitch, 0.0, turn), "XYZ").to_quaternion()
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
        bpy.ops.screen.area_split(direction="VERTICAL", factor=README_WIDTH)
    # The split's new area is the last one; it lies on the left of the 3D View.
    editor = window.screen.areas[-1]
    editor.type = "TEXT_EDITOR"
    editor.spaces.active.text = text
    editor.spaces.active.show_word_wrap = True


def render_workbench(path: pathlib.Path, color_type="MATERIAL", light="STUDIO"):
    """Render the scene camera with Workbench to a compressed 8-bit PNG at ``path``."""
    scene = bpy.context.scene
    if scene.world is None:
        scene.world = bpy.data.worlds.new("Picture Background")
    scene.world.color = PICTURE_BACKGROUND
    scene.view_settings.view_transform = "Standard"  # the colors as given
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = light
    scene.display.shading.color_type = color_type
    scene.render.resolution_x, scene.render.resolution_y = PICTURE_SIZE
    scene.render.resolution_percentage = 100
    scene.render.dither_intensity = 0.0  # dithering noise would not compress
    render_still(path)
    return path


def render_still(path: pathlib.Path):
    """Render the scene camera with the scene's engine to a compressed 8-bit RGB PNG at
    ``path``, without metadata (:func:`strip_png_metadata`)."""
    scene = bpy.context.scene
    settings = scene.render.image_settings
    settings.file_format = "PNG"
    settings.color_mode = "RGB"
    settings.color_depth = "8"
    settings.compression = 100
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    strip_png_metadata(path)


def png_chunks(data: bytes):
    """The ``(type, payload)`` chunks of the PNG file ``data``, in order."""
    if data[:8] != PNG_SIGNATURE:
        raise ValueError("not a PNG file")
    offset = len(PNG_SIGNATURE)
    while offset < len(data):
        length = int.from_bytes(data[offset : offset + 4], "big")
        yield data[offset + 4 : offset + 8], data[offset + 8 : offset + 8 + length]
        offset += 12 + length  # length, type, payload, CRC


def strip_png_metadata(path: pathlib.Path):
    """Drop the PNG's text and time chunks: Blender writes the date, the render time, the
    .blend file's absolute path and the engine's statistics into them, so the same pixels
    would make a different file on every run and in every checkout."""
    data = path.read_bytes()
    kept = [
        len(payload).to_bytes(4, "big")
        + kind
        + payload
        + zlib.crc32(kind + payload).to_bytes(4, "big")
        for kind, payload in png_chunks(data)
        if kind not in PNG_METADATA_CHUNKS
    ]
    path.write_bytes(PNG_SIGNATURE + b"".join(kept))


def render_analytic(path: pathlib.Path, render_pass="LAMBERT", supersample=2, **options):
    """Render the analytic surfaces from the scene camera (the extension's
    ``render_surfaces``, exact rays, with its ``options``) to an 8-bit RGB PNG on the
    picture background.

    Rendered at ``supersample`` times the picture size and averaged down, so the edges
    are antialiased like the Workbench pictures.
    """
    import importlib

    import headless

    api = importlib.import_module(f"{headless.EXTENSION_MODULE}.addon.api")
    settings = bpy.context.scene.render
    width, height = PICTURE_SIZE
    settings.resolution_x, settings.resolution_y = width * supersample, height * supersample
    settings.resolution_percentage = 100
    pixels = api.render_surfaces(bpy.context, render_pass, **options).image.astype(np.float64)
    alpha = pixels[..., 3:]
    rgb = pixels[..., :3] * alpha + np.asarray(PICTURE_BACKGROUND) * (1.0 - alpha)
    rgb = rgb.reshape(height, supersample, width, supersample, 3).mean(axis=(1, 3))
    image = bpy.data.images.new(path.stem, width, height, alpha=False, float_buffer=False)
    image.colorspace_settings.name = "Non-Color"  # the pass's values as they are
    rgba = np.concatenate((rgb, np.ones((height, width, 1))), axis=2)
    image.pixels.foreach_set(rgba.astype(np.float32).ravel())
    image.filepath_raw = str(path)
    image.file_format = "PNG"
    image.save()
    bpy.data.images.remove(image)
    return path


def new_node_material(name: str) -> "bpy.types.Material":
    """A new material with its shader node tree. Blender 5.0 and later give every
    material one (and deprecate ``use_nodes``); 4.5 makes it when ``use_nodes`` is set."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    return material


def tube_curve(name: str, polylines, radius: float, color, collection=None):
    """A curve object of poly splines with a round bevel: edges and paths that render.

    ``polylines`` is a list of ``(K, 3)`` point arrays; ``color`` its Workbench color.
    """
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "3D"
    curve.bevel_depth = radius
    curve.bevel_resolution = 2
    for points in polylines:
        points = np.asarray(points, dtype=np.float64)
        spline = curve.splines.new("POLY")
        spline.points.add(len(points) - 1)
        coordinates = np.column_stack((points, np.ones(len(points))))
        spline.points.foreach_set("co", coordinates.ravel())
    obj = bpy.data.objects.new(name, curve)
    obj.color = color
    (collection or bpy.context.scene.collection).objects.link(obj)
    return obj


def dots(name: str, points, radius: float, color, collection=None):
    """Small spheres at ``points``: a vertex-instancing parent with one ico sphere."""
    parent = add_mesh(name, points, collection=collection)
    parent.instance_type = "VERTS"
    parent.color = color
    sphere = bpy.data.meshes.new(f"{name} Dot")
    import bmesh

    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=2, radius=radius)
    bm.to_mesh(sphere)
    bm.free()
    dot = bpy.data.objects.new(f"{name} Dot", sphere)
    dot.color = color
    (collection or bpy.context.scene.collection).objects.link(dot)
    dot.parent = parent
    return parent


def save_blend(path: pathlib.Path):
    """Save the current file to ``path``, compressed (relative paths, no backup file)."""
    bpy.context.preferences.filepaths.save_version = 0  # no "name.blend1" backups
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False, copy=False, compress=True)
    return path
