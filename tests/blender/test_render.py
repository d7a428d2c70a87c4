# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""cg_geometry.render_surfaces, the operator and the script function: pixels of known layouts.

Pixel positions are checked against Blender's own projection,
``bpy_extras.object_utils.world_to_camera_view`` (the camera's view frame, with its
sensor fit, shift and the render aspect), and depths against the layout's geometry.
"""

import math
import struct
import zlib

import bpy
import numpy as np
import pytest
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector
from scene_state import snapshot

from helpers import ADDON_MODULE, view3d_override_args

IMAGE = "CG Geometry Render"


def render_module(name: str = "api"):
    """The script API (``addon.api``), or the scene module with the job (``scene.render``)."""
    import importlib

    return importlib.import_module(f"{ADDON_MODULE}.addon.{name}")


def add_sphere(name, location=(0.0, 0.0, 0.0), size=1.0):
    obj = bpy.data.objects.new(name, None)
    obj.empty_display_type = "SPHERE"
    obj.empty_display_size = size
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_camera(location=(0.0, -10.0, 0.0), rotation=(math.pi / 2, 0.0, 0.0), size=(101, 101)):
    """A camera looking along +Y from ``location`` (the default), made the scene camera."""
    data = bpy.data.cameras.new("Camera")
    camera = bpy.data.objects.new("Camera", data)
    camera.location = location
    camera.rotation_euler = rotation
    scene = bpy.context.scene
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    bpy.context.view_layer.update()
    return camera


def render(render_pass="LAMBERT", filepath=None):
    return render_module().render_surfaces(bpy.context, render_pass, filepath)


def pixel_of(point, camera) -> tuple[float, float]:
    """Blender's projection of ``point``: (column, row) in pixels, rows from the bottom."""
    scene = bpy.context.scene
    view = world_to_camera_view(scene, camera, Vector(point))
    width = scene.render.resolution_x * scene.render.resolution_percentage // 100
    height = scene.render.resolution_y * scene.render.resolution_percentage // 100
    return view.x * width, view.y * height


# --- a known layout ---------------------------------------------------------------------


def test_centre_pixel_depth_is_distance_minus_radius():
    add_sphere("Ball", size=1.5)
    add_camera()
    result = render("DEPTH")
    assert result.depth.shape == (101, 101)
    assert result.depth[50, 50] == pytest.approx(10.0 - 1.5, abs=1e-6)
    assert result.objects == ("Ball",)
    assert result.object_index[50, 50] == 0


def test_pixels_outside_every_silhouette_are_background():
    add_sphere("Ball")
    add_camera()
    result = render("LAMBERT")
    for row, column in ((0, 0), (100, 100), (0, 100), (50, 0)):
        assert math.isinf(result.depth[row, column])
        assert result.object_index[row, column] == -1
        np.testing.assert_array_equal(result.image[row, column], 0.0)
    assert result.image[50, 50, 3] == 1.0
    assert 0 < result.hit_pixels < 101 * 101


def test_lambert_is_brightest_where_the_normal_faces_the_camera():
    add_sphere("Ball", size=2.0)
    add_camera()
    result = render("LAMBERT")
    shade = result.image[..., 0]
    assert np.unravel_index(np.argmax(shade), shade.shape) == (50, 50)
    assert shade[50, 50] == pytest.approx(1.0, abs=1e-6)
    # Towards the silhouette the surface turns away: shading falls off along a row.
    row = shade[50, 50:]
    hit = np.isfinite(result.depth[50, 50:])
    assert np.all(np.diff(row[hit]) <= 1e-7)


def test_the_sphere_appears_where_blender_projects_it():
    add_sphere("Ball", location=(1.5, 0.0, -0.75), size=0.5)
    camera = add_camera(size=(160, 90))
    result = render("INDEX")
    column, row = pixel_of((1.5, 0.0, -0.75), camera)
    rows, columns = np.nonzero(result.object_index == 0)
    assert columns.mean() + 0.5 == pytest.approx(column, abs=0.6)
    assert rows.mean() + 0.5 == pytest.approx(row, abs=0.6)


@pytest.mark.parametrize("fit", ["AUTO", "HORIZONTAL", "VERTICAL"])
def test_shift_and_sensor_fit_follow_blender(fit):
    add_sphere("Ball", location=(0.5, 0.0, 0.5), size=0.4)
    camera = add_camera(size=(120, 200))
    camera.data.sensor_fit = fit
    camera.data.shift_x, camera.data.shift_y = 0.2, -0.1
    bpy.context.view_layer.update()
    result = render("DEPTH")
    column, row = pixel_of((0.5, 0.0, 0.5), camera)
    rows, columns = np.nonzero(np.isfinite(result.depth))
    assert columns.size > 20
    assert columns.mean() + 0.5 == pytest.approx(column, abs=0.6)
    assert rows.mean() + 0.5 == pytest.approx(row, abs=0.6)


def test_orthographic_camera_depth_and_silhouette():
    add_sphere("Ball", size=1.0)
    camera = add_camera(size=(101, 101))
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 4.0
    bpy.context.view_layer.update()
    result = render("DEPTH")
    assert result.depth[50, 50] == pytest.approx(9.0, abs=1e-6)
    # A disc of radius 1 in a 4-unit wide frame: 1/4 of 101 pixels, π r² pixels in all.
    radius_pixels = 101 / 4.0
    assert result.hit_pixels == pytest.approx(math.pi * radius_pixels**2, rel=0.03)
    assert np.isfinite(result.depth[50, 50 + 24]) and np.isinf(result.depth[50, 50 + 26])


def test_resolution_percentage_and_the_image_written():
    add_sphere("Ball")
    add_camera(size=(200, 100))
    bpy.context.scene.render.resolution_percentage = 50
    result = render("NORMAL")
    assert (result.width, result.height) == (100, 50)
    image = bpy.data.images[IMAGE]
    assert tuple(image.size) == (100, 50)
    pixels = np.empty(100 * 50 * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    np.testing.assert_allclose(pixels.reshape(50, 100, 4), result.image, atol=0.5 / 255 + 1e-6)
    assert image.packed_file is not None
    # The normal facing the camera (-Y) is (0.5, 0, 0.5) as colour.
    np.testing.assert_allclose(result.image[25, 50, :3], [0.5, 0.0, 0.5], atol=0.02)


def test_render_saves_a_png(tmp_path):
    add_sphere("Ball")
    add_camera(size=(32, 24))
    path = tmp_path / "render.png"
    render("LAMBERT", str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    loaded = bpy.data.images.load(str(path))
    assert tuple(loaded.size) == (32, 24)


@pytest.mark.parametrize("filepath", ["render.png", "//render.png"])
def test_render_saves_a_relative_path_in_the_working_directory(tmp_path, monkeypatch, filepath):
    # Blender's Image.save refuses a relative path; "//" of an unsaved file is relative too.
    monkeypatch.chdir(tmp_path)
    add_sphere("Ball")
    add_camera(size=(32, 24))
    render("LAMBERT", filepath)
    assert (tmp_path / "render.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_nearest_of_overlapping_surfaces_and_ellipsoids():
    near = add_sphere("Near", location=(0.0, -1.0, 0.0), size=1.0)
    add_sphere("Far", location=(0.0, 2.0, 0.0), size=3.0)
    squashed = add_sphere("Squashed", location=(3.0, 0.0, 0.0), size=1.0)
    squashed.scale = (0.5, 1.0, 2.0)
    add_camera(size=(81, 81))
    result = render("INDEX")
    names = list(result.objects)
    assert result.object_index[40, 40] == names.index(near.name)
    assert result.depth[40, 40] == pytest.approx(8.0, abs=1e-6)
    assert names.index("Squashed") in set(result.object_index.ravel())


# --- the operator ---------------------------------------------------------------------------


def test_operator_writes_the_image_and_the_panel_result():
    add_sphere("Ball")
    add_camera(size=(40, 30))
    assert bpy.ops.cg_geometry.render_surfaces(render_pass="DEPTH") == {"FINISHED"}
    props = bpy.context.scene.cg_geometry.render
    assert props.has_result and (props.width, props.height) == (40, 30)
    assert props.hit_pixels > 0 and props.surface_count == 1
    assert tuple(bpy.data.images[IMAGE].size) == (40, 30)
    assert hasattr(bpy.types, "VIEW3D_PT_cg_render")


def test_operator_uses_the_panel_pass_when_not_given():
    add_sphere("Ball")
    add_camera(size=(20, 20))
    bpy.context.scene.cg_geometry.render.render_pass = "NORMAL"
    bpy.ops.cg_geometry.render_surfaces()
    pixels = np.empty(20 * 20 * 4, dtype=np.float32)
    bpy.data.images[IMAGE].pixels.foreach_get(pixels)
    centre = pixels.reshape(20, 20, 4)[10, 10]
    np.testing.assert_allclose(centre[:3], [0.5, 0.0, 0.5], atol=0.1)


def test_no_camera_is_a_clear_error_and_nothing_changes():
    add_sphere("Ball")
    before = snapshot()
    with pytest.raises(RuntimeError, match="The scene has no camera"):
        bpy.ops.cg_geometry.render_surfaces()
    assert snapshot() == before
    assert IMAGE not in bpy.data.images


def test_no_surfaces_is_a_clear_error():
    add_camera()
    with pytest.raises(RuntimeError, match="No visible sphere Empty or quadric"):
        bpy.ops.cg_geometry.render_surfaces()
    assert IMAGE not in bpy.data.images


def test_panoramic_camera_is_refused():
    add_sphere("Ball")
    camera = add_camera()
    camera.data.type = "PANO"
    with pytest.raises(RuntimeError, match="panoramic"):
        bpy.ops.cg_geometry.render_surfaces()


def test_an_unfinished_job_writes_nothing():
    """What Esc leaves: the modal render's steps never touch Blender data."""
    add_sphere("Ball")
    add_camera(size=(64, 64))
    job = render_module("scene.render").RenderJob(bpy.context, "DEPTH", rays_per_step=1000)
    before = snapshot()
    job.step()
    job.step()
    assert not job.finished and job.steps == 5
    assert snapshot() == before
    assert IMAGE not in bpy.data.images
    while not job.finished:
        job.step()
    stepped = job.result()
    whole = render("DEPTH")
    np.testing.assert_array_equal(stepped.depth, whole.depth)


def test_undo_removes_the_new_image():
    add_sphere("Ball")
    add_camera(size=(16, 16))
    bpy.ops.ed.undo_push(message="scene")
    bpy.ops.ed.undo_push(message="before")
    bpy.ops.cg_geometry.render_surfaces()
    bpy.ops.ed.undo_push(message="render")
    assert IMAGE in bpy.data.images
    bpy.ops.ed.undo()
    assert IMAGE not in bpy.data.images


def test_invoked_render_steps_through_the_modal_timer_to_the_same_image():
    """From the user interface the render runs in steps on a timer (here two)."""
    add_sphere("Ball", size=2.0)
    add_camera(size=(800, 600))
    module = render_module("scene.render")
    assert 1.5 * module.RAYS_PER_STEP < 800 * 600
    with bpy.context.temp_override(**view3d_override_args()):
        assert bpy.ops.cg_geometry.render_surfaces("INVOKE_DEFAULT", render_pass="DEPTH") == {
            "FINISHED"
        }
    pixels = np.empty(800 * 600 * 4, dtype=np.float32)
    bpy.data.images[IMAGE].pixels.foreach_get(pixels)
    expected = render("DEPTH").image
    np.testing.assert_allclose(pixels.reshape(600, 800, 4), expected, atol=0.5 / 255 + 1e-6)
    assert bpy.context.scene.cg_geometry.render.hit_pixels == int(np.sum(expected[..., 3]))


def _decoded(image) -> np.ndarray:
    values = np.empty(len(image.pixels), dtype=np.float32)
    image.pixels.foreach_get(values)
    return values


@pytest.mark.parametrize("bands", [1, 2, 5, 37])
def test_the_packed_png_holds_the_8_bit_values_blender_packs_itself(bands):
    png = render_module("scene.png")
    rng = np.random.default_rng(6)
    pixels = rng.uniform(-0.2, 1.2, (37, 53, 4)).astype(np.float32)
    pixels[:5] = 0.0
    images = []
    for own in (True, False):
        image = bpy.data.images.new(f"png {own} {bands}", 53, 37, alpha=True)
        image.colorspace_settings.name = "Non-Color"
        image.pixels.foreach_set(pixels.ravel())
        if own:
            data = png.png_bytes(pixels, bands=bands)
            assert data[:8] == png.SIGNATURE
            image.pack(data=data, data_len=len(data))
            image.source = "FILE"
        else:
            image.pack()  # Blender's own PNG
        image.reload()  # read back from the packed file
        images.append(_decoded(image))
    assert np.array_equal(images[0], images[1])
    expected = np.floor(np.clip(pixels, 0.0, 1.0) * 255.0 + 0.5) / 255.0
    np.testing.assert_allclose(images[0], expected.ravel(), atol=1e-7)
    with pytest.raises(ValueError, match="must be"):
        png.png_bytes(pixels[..., :3])


def test_adler32_of_joined_bands_is_combined_from_theirs():
    png = render_module("scene.png")
    rng = np.random.default_rng(9)
    for length in (0, 1, 5, 5552, 70_000):
        data = rng.integers(0, 256, length, dtype=np.uint8).tobytes()
        for cut in sorted({0, length // 3, length}):
            first, second = data[:cut], data[cut:]
            combined = png.adler32_combine(zlib.adler32(first), zlib.adler32(second), len(second))
            assert combined == zlib.adler32(data)


def test_a_large_render_image_is_encoded_in_bands_as_one_zlib_stream():
    png = render_module("scene.png")
    pixels = np.zeros((600, 1000, 4), dtype=np.float32)
    pixels[100:500, 200:800] = np.linspace(0.0, 1.0, 600, dtype=np.float32)[:, np.newaxis]
    data = png.png_bytes(pixels, bands=3)
    assert data == png.png_bytes(pixels, bands=3)
    length = struct.unpack(">I", data[33:37])[0]
    assert data[37:41] == b"IDAT"
    rows = np.frombuffer(zlib.decompress(data[41 : 41 + length]), dtype=np.uint8)
    rows = rows.reshape(600, 1 + 4000)
    assert not rows[:, 0].any()
    expected = np.floor(np.clip(pixels[::-1], 0.0, 1.0) * 255.0 + 0.5)
    assert np.array_equal(rows[:, 1:], expected.reshape(600, 4000))
