# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The analytic render: one primary ray per pixel from the scene camera, as result records.

:class:`RenderJob` reads the scene camera (perspective or orthographic; resolution,
percentage, pixel aspect, sensor fit and shift as Blender defines them, see
:mod:`..geometry.camera`) and every visible analytic surface (sphere Empties,
ellipsoids, quadrics and the points of point clouds) up front, then casts the pixels in
steps, writing nothing: the interactive operator runs it on a timer, a dropped job
leaves no trace. :func:`finish_render` writes the finished job into the Image
"CG Geometry Render" and the panel's properties; :func:`render_surfaces` does the whole
render at once for scripts and returns the :class:`RenderResult` arrays.
"""

import functools
import os
import time
from dataclasses import dataclass

import bpy
import numpy as np

from ..geometry.backend import backend_status
from ..geometry.camera import LIGHT_PASSES, pixel_samples, shade_pass
from ..geometry.lighting import ambient_occlusion
from ..geometry.pixels import PixelCaster
from ..geometry.shading import shade_combined
from .camera import camera_parameters
from .colors import point_colors, surface_albedos, world_color
from .lights import scene_lights
from .png import png_bytes
from .surfaces import scene_surfaces

IMAGE_NAME = "CG Geometry Render"
# Rays cast per step of the interactive (modal) render; a script renders in one step.
RAYS_PER_STEP = 1 << 18
ONE_STEP = 1 << 62
# Keys of the index pass: owner · KEY_STRIDE + point, so points of a cloud differ.
KEY_STRIDE = 1 << 20
# The Ambient Occlusion pass's random numbers: the same render every time.
AO_SEED = 0
# The passes the native frame writes (RenderJob.write_passes): name → channels shape.
NATIVE_PASSES = {"combined": (4,), "depth": (), "normal": (3,), "position": (3,), "shadow": (3,)}


@dataclass(frozen=True)
class FrameSettings:
    """What a render engine's frame adds to a job (see :class:`RenderJob`).

    ``samples``: antialiasing samples per pixel of the Combined pass
    (:func:`~..geometry.camera.pixel_samples`); ``world_occlusion``: whether the world's
    light on a surface is occluded (traced with the job's ambient occlusion rays) or
    reaches every surface whole; ``ambient_occlusion``: whether to make the Ambient
    Occlusion pass; ``window``: the pixels rendered ``(x, y, width, height)`` (a border
    render's), None for all; ``cryptomatte``: whether to keep the object each sample hit
    (:attr:`RenderJob.sample_owner`, the Cryptomatte passes' coverage).
    """

    samples: int = 1
    world_occlusion: bool = False
    ambient_occlusion: bool = False
    window: tuple | None = None
    cryptomatte: bool = False


@dataclass(frozen=True)
class RenderResult:
    """A finished render. Arrays are ``(height, width, ...)``, rows from the bottom.

    ``image`` ``(H, W, 4)`` float32 is the pass as shown; ``depth`` ``(H, W)`` the
    distance from the camera (its plane, for orthographic), ``inf`` on the background;
    ``normal`` ``(H, W, 3)`` the unit world normal (NaN on the background);
    ``object_index`` indexes ``objects`` (the names of the objects hit, -1 on the
    background) and ``point_index`` is the point of a point cloud (-1 elsewhere).
    ``backend`` says which ray casting backend ran (``geometry.backend_status()``).
    ``light`` is the light passes' shading before display: ``(H, W, 3)`` irradiance for
    ``SHADOW`` (:func:`~..geometry.lighting.direct_light`), ``(H, W)`` the unoccluded
    fraction for ``AMBIENT_OCCLUSION``; None for the other passes. A frame of the render
    engine (a job with :class:`FrameSettings`) has ``light`` (zero without lights),
    ``combined`` ``(H, W, 4)`` float64, the Combined pass averaged over its samples
    (:mod:`..geometry.shading`), and ``ambient`` ``(H, W)`` the Ambient Occlusion pass
    (when asked for; 0 on the background).
    """

    render_pass: str
    width: int
    height: int
    image: np.ndarray
    depth: np.ndarray
    normal: np.ndarray
    object_index: np.ndarray
    point_index: np.ndarray
    objects: tuple
    seconds: float
    backend: str
    light: np.ndarray | None = None
    combined: np.ndarray | None = None
    ambient: np.ndarray | None = None

    @functools.cached_property
    def hit_pixels(self) -> int:
        return int(np.count_nonzero(self.object_index >= 0))


class RenderJob:
    """A render in steps: the scene is read up front, each step casts a run of pixels.

    Nothing is written to Blender data: :meth:`result` gives the finished render, and a
    job that is dropped before it finishes leaves no trace. ``camera``, a
    :class:`~..geometry.camera.CameraParameters`, replaces the scene camera (the
    viewport's view). ``scene_of``, another job of a frame, gives the scene as it read
    it (surfaces, lights, colours and its BVH) instead of reading it again: the
    viewport's quarter and full frames. The pixels and the Shadow
    pass's light come from a :class:`~..geometry.pixels.PixelCaster` (one native call
    per step for scenes of spheres on the native backend).
    """

    def __init__(
        self,
        context,
        render_pass: str = "LAMBERT",
        rays_per_step: int = ONE_STEP,
        ao_samples: int = 16,
        ao_distance: float = 1.0,
        frame: FrameSettings | None = None,
        camera=None,
        scene_of: "RenderJob | None" = None,
    ):
        self.render_pass = render_pass
        if render_pass == "COMBINED" and frame is None:  # the engine's frame, one pass shown
            settings = context.scene.cg_geometry.render
            frame = FrameSettings(settings.samples, settings.use_world_occlusion)
        self.frame = frame
        camera = camera_parameters(context) if camera is None else camera
        if scene_of is not None:
            self.surfaces, objects, lights = scene_of.surfaces, scene_of.objects, scene_of.lights
        else:
            self.surfaces, objects = scene_surfaces(context, required=frame is None)
            if frame is not None:  # a frame is lit by whatever lights there are, if any
                lights = scene_lights(context, required=False) or None
            else:
                lights = scene_lights(context) if render_pass == "SHADOW" else None
        self.lights = lights
        self.ambient = render_pass == "AMBIENT_OCCLUSION" or (
            frame is not None and frame.ambient_occlusion
        )
        occlusion = self.ambient or (frame is not None and frame.world_occlusion)
        shown = frame is None and render_pass in ("LAMBERT", "SHADOW")  # what native shows
        window = None if frame is None else frame.window
        self.caster = PixelCaster(
            camera,
            self.surfaces,
            lights,
            points=occlusion,
            image=shown,
            window=window,
            shares=None if scene_of is None else scene_of.caster,
        )
        self.ao_samples, self.ao_distance = ao_samples, ao_distance
        self.objects = tuple(objects)
        self.object_names = tuple(obj.name for obj in objects)
        count = self.caster.count
        self.rays_per_step = max(1, int(rays_per_step))
        # Filled by the steps (a single step hands over its arrays instead).
        self.t = np.empty(count)
        self.normal = np.empty((count, 3))
        self.owner = np.empty(count, dtype=np.int64)
        self.point = np.empty(count, dtype=np.int64)
        self.light = None
        if render_pass in LIGHT_PASSES and frame is None:
            self.light = np.zeros((count, 3) if render_pass == "SHADOW" else count)
        self.image = None  # the pass as shown, where the native render made it
        self.combined = None
        if frame is not None:
            # every step writes its pixels of these (a frame written natively never
            # touches them: np.empty costs no memory until written)
            self.light = np.empty((count, 3))
            if self.ambient:
                self.light_ambient = np.empty(count)
            self.combined = np.empty((count, 4))
            if scene_of is not None:
                self.albedo, self.point_colors = scene_of.albedo, scene_of.point_colors
                self.world, self.transparent = scene_of.world, scene_of.transparent
            else:
                # per owner, and a last row for -1 (a miss)
                self.albedo = np.vstack([surface_albedos(objects), np.zeros(3)])
                self.point_colors = point_colors(objects, context.evaluated_depsgraph_get())
                self.world = world_color(context.scene)
                self.transparent = bool(context.scene.render.film_transparent)
            self.jitters = pixel_samples(frame.samples)
        # (P, S) the owner each antialiasing sample hit, where asked for and S > 1 (with
        # one sample, the centre's ``owner``)
        self.sample_owner = None
        if frame is not None and frame.cryptomatte and len(self.jitters) > 1:
            dtype = np.min_scalar_type(-len(objects) - 1)
            self.sample_owner = np.empty((count, len(self.jitters)), dtype=dtype)
        self.passes = None  # the native frame's float32 passes (see write_passes)
        self._scene_of = scene_of
        self.done = 0
        self.started = time.perf_counter()

    def write_passes(self, names, tables=None, buffers=None) -> bool:
        """Have the steps write an engine frame's passes straight into float32 arrays
        (:attr:`passes`), in the native render's one pass over the pixels
        (:meth:`~..geometry.pixels.PixelCaster.frame`), instead of the hits and the
        Combined sum; False (nothing changed) where that cannot run: without a frame,
        off the native backend or with a scene not all spheres, with occlusion rays.

        ``names``: of :data:`NATIVE_PASSES`; ``tables``: name → ``(M + 1,)`` values
        per sphere of the native render (:attr:`.PixelCaster.sphere_hits`, a miss's
        last), each a pass ``(N,)`` of the centre's hit sphere's value. ``buffers``: a
        dict of arrays to write into where their shapes fit, and to keep the new ones in
        (frames of one size reuse their memory: fresh memory costs a page fault per 4 KiB
        on first write; every pixel is written, so old values never show).
        """
        occlusion = self.ambient or self.frame is None or self.frame.world_occlusion
        if occlusion or not self.caster.native or self.render_pass == "COMBINED":
            return False
        count = len(self.t)
        buffers = {} if buffers is None else buffers

        def buffer(name, shape):
            if name not in buffers or buffers[name].shape != shape:
                buffers[name] = np.empty(shape, dtype=np.float32)
            return buffers[name]

        passes = {name: buffer(name, (count, *NATIVE_PASSES[name])) for name in names}
        tables = dict(tables or {})
        if tables:
            passes["tables"] = np.ascontiguousarray(list(tables.values()), dtype=np.float32)
            passes["tables_out"] = buffer("tables_out", (len(tables), count))
        self.passes, self._table_names = passes, list(tables)
        shared = self._scene_of is not None and self._scene_of.passes is not None
        if shared and self._scene_of.caster.sphere_hits[0] is self.caster.sphere_hits[0]:
            self._shading = self._scene_of._shading  # the same spheres' colours
            return True
        owner, element, point_group = (values[:-1] for values in self.caster.sphere_hits)
        albedo = np.ascontiguousarray(self._albedo(owner, point_group, element))
        self._shading = (albedo, np.asarray(self.world, dtype=np.float64), self.transparent)
        return True

    def table_passes(self) -> dict:
        """name → ``(N,)`` float32: the finished native frame's table passes."""
        return dict(zip(self._table_names, self.passes.get("tables_out", ()), strict=True))

    def combined_image(self) -> np.ndarray:
        """``(H, W, 4)`` float32: the finished frame's Combined pass."""
        shape = (self.caster.height, self.caster.width, 4)
        if self.passes is not None:
            return self.passes["combined"].reshape(shape)
        return (self.combined / len(self.jitters)).astype(np.float32).reshape(shape)

    @property
    def steps(self) -> int:
        return -(-len(self.t) // self.rays_per_step)

    @property
    def finished(self) -> bool:
        return self.done >= len(self.t)

    def step(self) -> None:
        """Cast the next run of pixels."""
        rays = slice(self.done, min(self.done + self.rays_per_step, len(self.t)))
        if self.passes is not None:
            self.caster.frame(rays.start, rays.stop, self.jitters, self._shading, self.passes)
            self.done = rays.stop
            return
        hits = self.caster.cast(rays.start, rays.stop)
        point = np.where(hits.point_group, hits.element, -1)
        if self.frame is not None:
            self._frame_step(rays, hits)
        elif rays == slice(0, len(self.t)):
            self.t, self.normal, self.owner, self.point = hits.t, hits.normal, hits.owner, point
            if hits.light is not None:
                self.light = hits.light
            self.image = hits.image
        else:
            self.t[rays] = hits.t
            self.normal[rays] = hits.normal
            self.owner[rays] = hits.owner
            self.point[rays] = point
            if hits.light is not None:
                self.light[rays] = hits.light
            if hits.image is not None:
                if self.image is None:
                    self.image = np.empty((len(self.t), 4), dtype=np.float32)
                self.image[rays] = hits.image
        if self.frame is None and self.render_pass == "AMBIENT_OCCLUSION":
            self._ambient(rays, hits)
        self.done = rays.stop

    def _occlusion(self, rays: slice, hits, sample: int = 0) -> np.ndarray:
        """``(P,)`` the unoccluded fraction at the hits of the pixels ``rays`` (0 on a
        miss); ``sample`` numbers the antialiasing sample (its own random numbers)."""
        rows = np.flatnonzero(hits.owner >= 0)
        fraction = np.zeros(len(hits.t))
        keys = (rays.start + rows) + sample * len(self.t)
        fraction[rows] = ambient_occlusion(
            self.surfaces,
            hits.point[rows],
            hits.normal[rows],
            self.ao_samples,
            self.ao_distance,
            AO_SEED,
            keys,
            bvh=self.caster.bvh if self.caster.native else None,  # built once per frame
        )
        return fraction

    def _ambient(self, rays: slice, hits) -> None:
        """The Ambient Occlusion pass's shading of the pixels ``rays`` hit."""
        rows = np.flatnonzero(hits.owner >= 0)
        self.light[rays.start + rows] = self._occlusion(rays, hits)[rows]

    def _frame_step(self, rays: slice, hits) -> None:
        """A render engine frame's step: the centre's passes, then every sample's
        Combined; the first sample passes through the centre
        (:func:`~..geometry.camera.pixel_samples`), so its hits are the centre's."""
        self.t[rays], self.normal[rays], self.owner[rays] = hits.t, hits.normal, hits.owner
        self.point[rays] = np.where(hits.point_group, hits.element, -1)
        self.light[rays] = 0.0 if hits.light is None else hits.light
        centre_occlusion = None
        if self.ambient or self.frame.world_occlusion:
            centre_occlusion = self._occlusion(rays, hits)
        if self.ambient:
            self.light_ambient[rays] = centre_occlusion
        combined = 0.0
        for sample, jitter in enumerate(self.jitters):
            if sample:
                hits = self.caster.cast(rays.start, rays.stop, jitter)
            visibility = None
            if self.frame.world_occlusion:
                visibility = self._occlusion(rays, hits, sample) if sample else centre_occlusion
            hit = hits.owner >= 0
            if self.sample_owner is not None:
                self.sample_owner[rays, sample] = hits.owner
            albedo = self._albedo(hits.owner, hits.point_group, hits.element)
            combined = combined + shade_combined(
                albedo, hits.light, self.world, visibility, hit, self.transparent
            )
        self.combined[rays] = combined

    def _albedo(self, owner, point_group, element) -> np.ndarray:
        """``(P, 3)`` the surface colour of each hit (0 on a miss) of ``owner``,
        ``point_group`` and ``element`` ``(P,)``: the owner's, or its point's own
        (:func:`.colors.point_colors`)."""
        albedo = self.albedo.take(owner, axis=0)
        if self.point_colors is not None:
            offsets, colors = self.point_colors
            start = offsets.take(owner)
            rows = np.flatnonzero((start >= 0) & point_group)
            albedo[rows] = colors[start[rows] + element[rows]]
        return albedo

    def result(self) -> RenderResult:
        """The finished render (every step done)."""
        width, height = self.caster.width, self.caster.height
        keys = None
        if self.render_pass == "INDEX":
            keys = self.owner * KEY_STRIDE + np.maximum(self.point, 0)
        if self.render_pass == "COMBINED":
            image = display_image(self.combined / len(self.jitters)).reshape(height, width, 4)
        elif self.frame is not None:
            image = np.zeros((height, width, 4), dtype=np.float32)  # the engine has passes
        elif self.image is not None:
            image = self.image.reshape(height, width, 4)
        else:
            directions = self.caster.rays.directions if self.render_pass == "LAMBERT" else None
            image = shade_pass(
                self.render_pass, self.t, self.normal, directions, keys, width, height, self.light
            )
        combined = ambient = None
        if self.frame is not None:
            combined = (self.combined / len(self.jitters)).reshape(height, width, 4)
            if self.ambient:
                ambient = self.light_ambient.reshape(height, width)
        return RenderResult(
            render_pass=self.render_pass,
            width=width,
            height=height,
            image=image,
            depth=self.t.reshape(height, width),
            normal=self.normal.reshape(height, width, 3),
            object_index=self.owner.reshape(height, width),
            point_index=self.point.reshape(height, width),
            objects=self.object_names,
            seconds=time.perf_counter() - self.started,
            backend=backend_status(),
            light=None
            if self.light is None
            else self.light.reshape(height, width, *self.light.shape[1:]),
            combined=combined,
            ambient=ambient,
        )


def display_image(rgba: np.ndarray) -> np.ndarray:
    """Linear RGBA as the Standard view transform shows it: RGB clipped to [0, 1] and
    sRGB-encoded (IEC 61966-2-1), alpha kept; float32."""
    rgb = np.clip(rgba[..., :3], 0.0, 1.0)
    encoded = np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1.0 / 2.4) - 0.055)
    return np.concatenate((encoded, rgba[..., 3:]), axis=-1).astype(np.float32)


def write_image(result: RenderResult, show_in_editors=()) -> "bpy.types.Image":
    """Write ``result`` into the Image "CG Geometry Render" (created or resized).

    An 8-bit image, packed as PNG into the file (written by :func:`.png.png_bytes`, much
    faster than Blender's own packing) and kept by a fake user: it saves with the .blend
    even when no editor shows it, and undo and redo restore its pixels (a generated
    image's pixels are in no undo step otherwise). The exact values are in the
    :class:`RenderResult`.
    """
    image = bpy.data.images.get(IMAGE_NAME)
    if image is not None and tuple(image.size) != (result.width, result.height):
        image.scale(result.width, result.height)
    if image is None:
        image = bpy.data.images.new(IMAGE_NAME, result.width, result.height, alpha=True)
        image.use_fake_user = True
    # set only when different: assigning the colour space, even the same one, frees the
    # image's buffer, and the pixels below would first decode the packed PNG again
    if image.colorspace_settings.name != "Non-Color":
        image.colorspace_settings.name = "Non-Color"
    if image.file_format != "PNG":
        image.file_format = "PNG"
    image.pixels.foreach_set(result.image.ravel())
    image.update()
    data = png_bytes(result.image)
    image.pack(data=data, data_len=len(data))
    image.source = "FILE"  # read from the packed file from now on, as image.pack() does
    for space in show_in_editors:
        space.image = image
    return image


def image_editors(context) -> list:
    """The Image Editor spaces of the current window (to show the render in)."""
    screen = context.screen
    if screen is None:
        return []
    return [area.spaces.active for area in screen.areas if area.type == "IMAGE_EDITOR"]


def render_surfaces(
    context,
    render_pass: str = "LAMBERT",
    filepath: str | None = None,
    ao_samples: int = 16,
    ao_distance: float = 1.0,
):
    """Render the analytic surfaces from the scene camera; for scripts.

    Writes the Image "CG Geometry Render" and, if ``filepath`` is given, saves it there
    as PNG (``//`` is the .blend file's folder; a relative path, or ``//`` in an unsaved
    file, is relative to the working directory). ``ao_samples`` and ``ao_distance`` are
    the Ambient Occlusion pass's rays per pixel and reach. Returns the
    :class:`RenderResult`. Raises :class:`~.errors.SceneInputError` without a camera or
    analytic surfaces, or without a sun or point light for the Shadow pass.
    """
    job = RenderJob(context, render_pass, ao_samples=ao_samples, ao_distance=ao_distance)
    job.step()
    result = job.result()
    image = write_image(result)
    if filepath:
        image.save(filepath=os.path.abspath(bpy.path.abspath(filepath)), save_copy=True)
    return result


def store_result(props, result: RenderResult) -> None:
    """Record the render in ``scene.cg_geometry.render`` for the panel."""
    props.has_result = True
    props.image_name = IMAGE_NAME
    props.width, props.height = result.width, result.height
    props.hit_pixels = result.hit_pixels
    props.surface_count = len(result.objects)
    props.seconds = result.seconds


def finish_render(context, job: RenderJob, show_in_editors=()) -> RenderResult:
    """Write the finished ``job`` into the Image and ``scene.cg_geometry.render``.

    ``show_in_editors`` are Image Editor spaces to show the image in (see
    :func:`image_editors`). Returns the :class:`RenderResult`.
    """
    result = job.result()
    write_image(result, show_in_editors)
    store_result(context.scene.cg_geometry.render, result)
    return result
