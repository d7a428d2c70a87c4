# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The engine's viewport frames (Rendered mode) in the background window's 3D View.

The ``bpy`` module has a window with a 3D View but no GPU, so what is checked here is
the frame job: its rays against Blender's own unprojection
(``bpy_extras.view3d_utils``), the quarter-resolution frame before the full one, the
step size, and the full frame against an F12 render of the same view. Drawing it is
checked in the real window (``tests/gui``).
"""

import sys
import threading
import types

import bpy
import numpy as np
from bpy_extras import view3d_utils
from engine_scenes import (
    add_camera,
    add_sphere,
    addon_module,
    mixed_scene,
    read_exr,
    render_exr,
)

from helpers import view3d_override_args


def view():
    args = view3d_override_args()
    return args["region"], args["area"].spaces.active


def test_viewport_rays_are_blenders_unprojection():
    """The startup 3D View's perspective view (its matrices as its last redraw left them:
    without a GPU they cannot be recomputed here; orthographic and off-centre
    projections are checked against hand-built frustums in tests/geometry)."""
    mixed_scene()
    region, space = view()
    rv3d = space.region_3d
    camera = addon_module("geometry.camera")
    params = camera.camera_from_projection(
        np.linalg.inv(np.array(rv3d.view_matrix)),
        np.array(rv3d.window_matrix),
        (region.width, region.height),
    )
    rays = camera.camera_rays(params)
    rng = np.random.default_rng(1)
    for x, y in rng.integers(0, (region.width, region.height), size=(20, 2)):
        pixel = (x + 0.5, y + 0.5)
        expected = np.array(view3d_utils.region_2d_to_vector_3d(region, rv3d, pixel))
        # view3d_utils unprojects in float32 a point just past the near plane (0.01)
        # and subtracts the eye, 9 units away: ~1e-4 of cancellation
        np.testing.assert_allclose(rays.directions[y * region.width + x], expected, atol=5e-4)
        origin = np.array(view3d_utils.region_2d_to_origin_3d(region, rv3d, pixel))
        np.testing.assert_allclose(rays.origins, origin, atol=1e-5)


def spheres_scene():
    """Sphere Empties only (the native backend's one-call render) and a sun."""
    add_camera()
    for k in range(12):
        add_sphere(f"Sphere {k}", (1.5 * (k % 4) - 2.25, 1.2 * (k // 4), 0.8 * (k % 3)), 0.6)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.rotation_euler = (0.9, 0.3, 0.4)
    bpy.context.scene.collection.objects.link(sun)


def test_the_quarter_frame_comes_first_and_every_redraw_casts_one_step():
    spheres_scene()
    bpy.context.scene.cg_geometry.render.samples = 2
    region, space = view()
    viewport = addon_module("scene.viewport")
    frames = viewport.ViewportRender()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    frames.follow(region, space.region_3d, depsgraph)
    assert not frames.jobs and not frames.finished  # the work is the redraws'
    frames.advance()  # the first redraw reads the scene
    sizes = [(job.caster.width, job.caster.height) for job in frames.jobs]
    quarter = (region.width // 4, region.height // 4)
    assert sizes == [quarter, (region.width, region.height)]
    assert all(job.done == 0 for job in frames.jobs)
    shapes, cast = [], {quarter: [], (region.width, region.height): []}
    while not frames.finished:
        job = frames.jobs[0]
        done = job.done
        frames.advance()
        if job.done != done:  # a redraw while the BVH builds casts nothing
            cast[job.caster.width, job.caster.height].append(job.done - done)
        if frames.image is not None and (not shapes or shapes[-1] != frames.image.shape):
            shapes.append(frames.image.shape)
    assert shapes == [(*quarter[::-1], 4), (region.height, region.width, 4)]
    full_samples = bpy.context.scene.cg_geometry.render.samples
    for ((width, height), steps), samples in zip(cast.items(), (1, full_samples), strict=True):
        assert sum(steps) == width * height
        assert all(pixels * samples <= viewport.RAYS_PER_STEP for pixels in steps[:-1])
        assert all(pixels >= viewport.MIN_STEP_RAYS // samples for pixels in steps[:-1])
    assert cast[quarter][0] == min(viewport.FIRST_STEP_RAYS, quarter[0] * quarter[1])
    # the same view again: nothing to do; a changed scene starts over (a moved view
    # too: the view matrices are part of the key, but only a redraw moves them)
    frames.follow(region, space.region_3d, depsgraph)
    assert frames.finished
    frames.scene_changed()
    frames.follow(region, space.region_3d, depsgraph)
    frames.advance()
    assert len(frames.jobs) == 2


def test_each_step_takes_the_time_the_last_step_says(monkeypatch):
    """Steps sized by the measured rate: with no time to spend (a budget of 0) every step
    after the first is the smallest; with all the time in the world, the largest."""
    spheres_scene()
    samples = bpy.context.scene.cg_geometry.render.samples = 2
    region, space = view()
    viewport = addon_module("scene.viewport")
    for budget, expected in ((0.0, viewport.MIN_STEP_RAYS), (1e9, viewport.RAYS_PER_STEP)):
        monkeypatch.setattr(viewport, "STEP_SECONDS", budget)
        frames = viewport.ViewportRender()
        frames.follow(region, space.region_3d, bpy.context.evaluated_depsgraph_get())
        frames.advance()
        full = frames.jobs[1]
        while frames.jobs and frames.jobs[0] is not full:
            frames.advance()
        steps = []
        while not frames.finished:
            done = full.done
            frames.advance()
            steps.append(full.done - done)
        assert steps[:-1] and set(steps[:-1]) == {expected // samples}, steps
    monkeypatch.setattr(viewport, "STEP_SECONDS", 0.02)
    assert viewport.step_pixels(None, 4) == viewport.FIRST_STEP_RAYS // 4
    # 1 µs a ray, 20 ms: 20,000 rays, 5,000 pixels of 4 samples
    assert viewport.step_pixels(1e-6, 4) == 5000
    # 2^-16 s (15 µs) a ray, as the reference way casts: 327 pixels of 4 samples
    # (20 ms × 2^16 / 4 = 327.68), fewer than the least step of 1 sample's
    assert viewport.step_pixels(2.0**-16, 4) == 327
    # the bounds in rays, a pixel at the least
    assert viewport.step_pixels(1.0, 4) == viewport.MIN_STEP_RAYS // 4
    assert viewport.step_pixels(1.0, 4096) == 1
    assert viewport.step_pixels(1e-12, 16) == viewport.RAYS_PER_STEP // 16


class HeldBuild:
    """``native.SphereBVH`` that records its builds' threads and, while ``hold`` is
    set, waits (up to 10 s) for ``release`` before building: a build under way."""

    def __init__(self, real):
        self.real, self.threads = real, []
        self.hold, self.release = True, threading.Event()
        self.timed_out = False

    def __call__(self, centers, radii, threads=None):
        self.threads.append(threading.current_thread())
        if self.hold and not self.release.wait(timeout=10.0):
            self.timed_out = True
        return self.real(centers, radii, threads=threads)


def test_the_bvh_builds_on_a_worker_thread_while_redraws_go_on(monkeypatch):
    """The BVH build is held (as a million points hold it for half a second): redraws
    return without waiting for it and cast nothing, and a scene changed meanwhile
    starts no second build until it is done; then the frames finish. Both frames
    share one build; a moved view (a new key) keeps the scene and its BVH, a changed
    scene builds again."""
    native = addon_module("geometry.native")
    build = HeldBuild(native.SphereBVH)
    monkeypatch.setattr(native, "SphereBVH", build)
    spheres_scene()
    region, space = view()
    frames = addon_module("scene.viewport").ViewportRender()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    frames.follow(region, space.region_3d, depsgraph)
    frames.advance()  # the scene read; the build starts
    for _ in range(3):
        frames.advance()
    assert not build.timed_out, "a redraw waited for the build"
    assert len(build.threads) == 1 and build.threads[0] is not threading.main_thread()
    assert frames.jobs[0].done == 0 and frames.image is None
    # the scene changes during the build: no second build until the first is done
    frames.scene_changed()
    frames.follow(region, space.region_3d, depsgraph)
    for _ in range(3):
        frames.advance()
    assert len(build.threads) == 1 and not frames.jobs and not frames.finished
    build.release.set()
    while not frames.finished:
        frames.advance()
    assert frames.image is not None and not build.timed_out
    # the changed scene's build, after the first; both frames used its one BVH
    assert len(build.threads) == 2
    build.hold = False
    frames.key = None  # what a moved view does: another key, the same scene
    frames.follow(region, space.region_3d, depsgraph)
    while not frames.finished:
        frames.advance()
    assert len(build.threads) == 2
    frames.scene_changed()
    frames.follow(region, space.region_3d, depsgraph)
    while not frames.finished:
        frames.advance()
    assert len(build.threads) == 3


def test_the_viewport_frame_is_the_f12_render_of_the_same_view(tmp_path):
    """A camera set up like the viewport (the viewport's 72 mm sensor is a 36 mm one at
    half the lens), the scene at the region's size."""
    spheres_scene()
    camera = bpy.context.scene.camera
    region, space = view()
    rv3d = space.region_3d
    # the camera where the startup view is (its matrices are what the view draws with)
    camera.matrix_world = rv3d.view_matrix.inverted()
    camera.data.lens = space.lens / 2.0
    camera.data.sensor_fit = "HORIZONTAL"
    camera.data.clip_start, camera.data.clip_end = space.clip_start, space.clip_end
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = region.width, region.height
    scene.cg_geometry.render.samples = 1
    frames = addon_module("scene.viewport").ViewportRender()
    frames.follow(region, rv3d, bpy.context.evaluated_depsgraph_get())
    while not frames.finished:
        frames.advance()
    render_exr(tmp_path / "f12.exr")
    f12 = read_exr(tmp_path / "f12.exr")["Combined"]
    # lit pixels (the world is black): where a sphere faces the sun
    hit_viewport = frames.image[..., :3].max(axis=-1) > 0
    hit_f12 = f12[..., :3].max(axis=-1) > 0
    agreement = np.mean(hit_viewport == hit_f12)
    print(f"viewport vs F12: {agreement:.5f} of {hit_f12.size} pixels agree")
    assert hit_f12.mean() > 0.01 and agreement >= 0.999
    # the same colours, but for silhouette pixels the two camera models round apart
    close = np.all(np.abs(frames.image - f12) <= 1e-3, axis=-1)
    assert close.mean() >= 0.9995


def test_a_new_frame_never_writes_into_the_image_drawn():
    """What the engine's kept texture relies on (``engine/viewport.py``): every frame's
    image is memory of its own, and a finished image is never written again, whatever
    the frames after it (a moved view, a changed scene)."""
    spheres_scene()
    region, space = view()
    frames = addon_module("scene.viewport").ViewportRender()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    images = []
    for change in ("view", "scene", "view"):
        frames.follow(region, space.region_3d, depsgraph)
        while not frames.finished:
            frames.advance()
            if frames.image is not None and all(frames.image is not seen for seen, _ in images):
                images.append((frames.image, frames.image.copy()))
        if change == "scene":
            bpy.context.scene.objects["Sphere 0"].location.x += 0.5
            frames.scene_changed()
        else:
            frames.key = None  # what a moved view does
    assert len(images) == 6  # a quarter and a full frame each time
    for k, (image, pixels) in enumerate(images):
        np.testing.assert_array_equal(image, pixels)
        assert not any(np.shares_memory(image, other) for other, _ in images[k + 1 :])


class StandInGPU:
    """``gpu`` and ``gpu_extras.presets`` as ``engine/viewport.py`` uses them, recording
    the textures made and drawn (the background ``bpy`` has no GPU)."""

    def __init__(self):
        self.made, self.drawn = [], []
        self.types = types.SimpleNamespace(Buffer=self.buffer, GPUTexture=self.texture)
        self.state = types.SimpleNamespace(blend_set=lambda mode: None)

    @staticmethod
    def buffer(kind, length, data):
        assert kind == "FLOAT" and length == data.size
        return np.array(data, copy=True)

    def texture(self, size, format, data):
        texture = types.SimpleNamespace(size=size, format=format, pixels=data)
        self.made.append(texture)
        return texture

    def draw_texture_2d(self, texture, position, width, height):
        self.drawn.append(texture)


def test_redraws_of_the_same_frame_draw_the_texture_made_for_it(monkeypatch):
    """A texture per frame image, not per redraw; a new image, a new texture."""
    stand_in = StandInGPU()
    monkeypatch.setitem(sys.modules, "gpu", stand_in)
    monkeypatch.setitem(sys.modules, "gpu_extras.presets", stand_in)
    draw_frame = addon_module("engine.viewport").draw_frame
    engine = types.SimpleNamespace(
        bind_display_space_shader=lambda scene: None, unbind_display_space_shader=lambda: None
    )
    context = types.SimpleNamespace(
        region=types.SimpleNamespace(width=8, height=6), scene=bpy.context.scene
    )
    rng = np.random.default_rng(5)
    first, second = (rng.random((6, 8, 4), dtype=np.float32) for _ in range(2))
    for image in (first, first, first, second, second):
        draw_frame(engine, context, image)
    assert len(stand_in.made) == 2
    assert stand_in.drawn == [stand_in.made[0]] * 3 + [stand_in.made[1]] * 2
    for texture, image in zip(stand_in.made, (first, second), strict=True):
        assert texture.size == (8, 6) and texture.format == "RGBA16F"
        np.testing.assert_array_equal(texture.pixels, image.ravel())
