# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" render engine's job: a frame of passes, as Cycles defines them.

:func:`render_frame` is everything the engine's ``render()`` does: it reads the frame's
depsgraph through :class:`.view.DepsgraphView` into a :class:`.render.RenderJob` (the
same job the operator ``cg_geometry.render_surfaces`` runs), casts it in steps with
progress and Esc (``test_break``), and writes the view layer's passes into the
engine's render result. Nothing is written before every pixel is known: an error or
Esc leaves the render result empty.

The passes (:data:`PASSES`), per pixel, with Cycles' names and channels:

- ``Combined`` RGBA: diffuse shading by the lights and the world
  (:mod:`..geometry.shading`), averaged over the antialiasing samples; alpha is the
  coverage;
- ``Depth`` (Z): the camera-space depth of the hit at the pixel centre
  (:func:`~..geometry.camera.camera_depth`); 1e10 on the background, as in Cycles;
- ``Normal``, ``Position`` (XYZ): the world normal and point of the centre's hit, 0 on
  the background;
- ``IndexOB`` (X; "Object Index" in 5.x, :func:`.compat.pass_name`): the hit object's
  Pass Index, 0 on the background;
- ``AO`` (RGB; "Ambient Occlusion" in 5.x): the unoccluded fraction of the Ambient Occlusion rays at the centre's
  hit (AO Samples, AO Distance), 0 on the background;
- the engine's own: ``CG Point Index`` (X, the point of a point cloud, -1 elsewhere),
  ``CG Surface Kind`` (X, :data:`SURFACE_KINDS`, 0 on the background) and
  ``CG Shadow`` (RGB, irradiance / π of the sun and point lights with hard shadows:
  a white diffuse surface's radiance);
- ``CryptoObject00``… (RGBA): the Cryptomatte Object layer: each pixel's objects ranked
  by their coverage over the antialiasing samples
  (:func:`~..geometry.cryptomatte.ranked_coverage`), its manifest in the render's
  metadata.
"""

import numpy as np
from bpy.app.translations import pgettext_rpt

from ..geometry import cryptomatte
from ..geometry.camera import camera_depth, hit_positions
from .compat import pass_name
from .errors import USER_ERRORS, SceneInputError
from .render import RAYS_PER_STEP, FrameSettings, RenderJob
from .view import DepsgraphView

# Cycles' depth of the background.
BACKGROUND_DEPTH = 1e10
SURFACE_KINDS = {"sphere": 1, "ellipsoid": 2, "quadric": 3, "point": 4}


def _enabled(attribute):
    return lambda layer: getattr(layer, attribute)


def _own(attribute):
    return lambda layer: getattr(layer.cg_geometry, attribute)


# (name, channels, channel ids, type, whether the view layer asks for it)
PASSES = (
    ("Depth", 1, "Z", "VALUE", _enabled("use_pass_z")),
    ("Normal", 3, "XYZ", "VECTOR", _enabled("use_pass_normal")),
    ("Position", 3, "XYZ", "VECTOR", _enabled("use_pass_position")),
    (pass_name("IndexOB"), 1, "X", "VALUE", _enabled("use_pass_object_index")),
    (pass_name("AO"), 3, "RGB", "COLOR", _enabled("use_pass_ambient_occlusion")),
    ("CG Point Index", 1, "X", "VALUE", _own("use_pass_point_index")),
    ("CG Surface Kind", 1, "X", "VALUE", _own("use_pass_surface_kind")),
    ("CG Shadow", 3, "RGB", "COLOR", _own("use_pass_shadow")),
)
CRYPTO_OBJECT = "CryptoObject"


def cryptomatte_pass_names(view_layer) -> list:
    """The Cryptomatte Object passes of ``view_layer``: two ranks per pass, as Cycles."""
    if not view_layer.use_pass_cryptomatte_object:
        return []
    depth = view_layer.pass_cryptomatte_depth
    return [f"{CRYPTO_OBJECT}{k:02d}" for k in range(-(-depth // 2))]


def registered_passes(view_layer) -> list:
    """``(name, channels, channel ids, type)`` of every pass the view layer renders."""
    passes = [("Combined", 4, "RGBA", "COLOR")]
    passes += [entry[:4] for entry in PASSES if entry[4](view_layer)]
    passes += [(name, 4, "RGBA", "COLOR") for name in cryptomatte_pass_names(view_layer)]
    return passes


def border_window(render, width: int, height: int):
    """``(x, y, width, height)`` of the render border (Blender's rounding: the border's
    corners times the size, truncated), or None without a border."""
    if not render.use_border:
        return None
    left, right = int(render.border_min_x * width), int(render.border_max_x * width)
    bottom, top = int(render.border_min_y * height), int(render.border_max_y * height)
    if right <= left or top <= bottom:
        return None
    return left, bottom, right - left, top - bottom


def frame_settings(scene, window) -> FrameSettings:
    settings = scene.cg_geometry.render
    view_layers = scene.view_layers
    return FrameSettings(
        samples=settings.samples,
        world_occlusion=settings.use_world_occlusion,
        ambient_occlusion=any(layer.use_pass_ambient_occlusion for layer in view_layers),
        window=window,
        cryptomatte=any(layer.use_pass_cryptomatte_object for layer in view_layers),
    )


def surface_kinds(job: RenderJob) -> np.ndarray:
    """``(K + 1,)`` float32: the :data:`SURFACE_KINDS` code of each owner, 0 for -1."""
    kinds = np.zeros(len(job.objects) + 1, dtype=np.float32)
    for group in job.surfaces.groups:
        if len(group):
            kinds[np.asarray(group.owner)] = SURFACE_KINDS[group.kind]
    return kinds


def cryptomatte_ranks(job: RenderJob, depth: int):
    """The Cryptomatte ranks of the finished ``job``: ``(N, depth)`` ids and coverage over
    the antialiasing samples (id 0 and coverage 0 past a pixel's last object)."""
    ids = np.array(
        [cryptomatte.hash_to_float(cryptomatte.name_hash(name)) for name in job.object_names]
        + [0.0],
        dtype=np.float32,
    )
    owners = job.owner[:, np.newaxis] if job.sample_owner is None else job.sample_owner
    ranked, coverage = cryptomatte.ranked_coverage(owners, depth)
    return ids[ranked], coverage


# The last native frame's pass arrays, written again by the next frame of the same size
# (an animation's frames, repeated stills): a frame's passes go into Blender's render
# result before the next frame starts.
FRAME_BUFFERS = {}
# Blender pass name → the native frame's array of it (render.NATIVE_PASSES, written by
# RenderJob.write_passes).
NATIVE_PASS_ARRAYS = {
    "Combined": "combined",
    "Depth": "depth",
    "Normal": "normal",
    "Position": "position",
    "CG Shadow": "shadow",
}


def hit_values(job: RenderJob, owner: np.ndarray, point: np.ndarray, names) -> dict:
    """The passes ``names`` that are a value of what was hit, for hits of ``owner`` and
    ``point`` ``(n,)`` (-1: none): name → ``(n,)`` float32."""
    wanted = set(names)
    values = {}
    if pass_name("IndexOB") in wanted:
        index = np.array([obj.pass_index for obj in job.objects] + [0], dtype=np.float32)
        values[pass_name("IndexOB")] = index[owner]
    if "CG Point Index" in wanted:
        values["CG Point Index"] = point.astype(np.float32)
    if "CG Surface Kind" in wanted:
        values["CG Surface Kind"] = surface_kinds(job)[owner]
    return values


def write_natively(job: RenderJob, names) -> bool:
    """Have ``job`` write the passes ``names`` in its native pass over the pixels
    (:meth:`.render.RenderJob.write_passes`) where it can; False where it cannot: not
    every surface a sphere, occlusion rays (the AO pass), or Cryptomatte passes (their
    coverage counts the objects of every sample, :func:`cryptomatte_ranks`)."""
    hits = job.caster.sphere_hits
    if hits is None or any(name.startswith(CRYPTO_OBJECT) for name in names):
        return False
    owner, element, point_group = hits
    tables = hit_values(job, owner, np.where(point_group, element, -1), names)
    natives = [NATIVE_PASS_ARRAYS[n] for n in names if n in NATIVE_PASS_ARRAYS]
    return job.write_passes(natives, tables, FRAME_BUFFERS)


def frame_passes(job: RenderJob, names) -> dict:
    """The passes ``names`` of the finished ``job``: name → ``(N, channels)`` float32."""
    wanted = set(names)
    if job.passes is not None:
        arrays = {
            name: job.passes[NATIVE_PASS_ARRAYS[name]] for name in wanted & set(NATIVE_PASS_ARRAYS)
        }
        values = job.table_passes()
    else:
        arrays, values = reference_passes(job, names), hit_values(job, job.owner, job.point, names)
    arrays.update(values)
    count = job.caster.count
    return {
        name: np.ascontiguousarray(value, dtype=np.float32).reshape(count, -1)
        for name, value in arrays.items()
    }


def reference_passes(job: RenderJob, names) -> dict:
    """The passes of ``names`` that are no value of what was hit, from the finished
    ``job``'s hits (the reference way, beside the native frame's)."""
    wanted = set(names)
    result = job.result()
    hit = job.owner >= 0
    grid = job.caster.grid()
    arrays = {"Combined": result.combined.reshape(-1, 4)}
    if "Depth" in wanted:
        arrays["Depth"] = np.where(hit, camera_depth(grid, job.t), BACKGROUND_DEPTH)
    if "Normal" in wanted:
        arrays["Normal"] = np.where(hit[:, np.newaxis], job.normal, 0.0)
    if "Position" in wanted:
        arrays["Position"] = np.where(hit[:, np.newaxis], hit_positions(grid, job.t), 0.0)
    if pass_name("AO") in wanted and result.ambient is not None:
        arrays[pass_name("AO")] = np.repeat(result.ambient.reshape(-1, 1), 3, axis=1)
    if "CG Shadow" in wanted:
        arrays["CG Shadow"] = job.light / np.pi
    crypto = [name for name in names if name.startswith(CRYPTO_OBJECT)]
    if crypto:
        ids, coverage = cryptomatte_ranks(job, 2 * len(crypto))
        arrays.update(
            zip(crypto, cryptomatte.pass_pixels(ids, coverage, 2 * len(crypto)), strict=True)
        )
    return arrays


def render_frame(engine, depsgraph, stop_requested=None) -> None:
    """Render the frame of ``depsgraph`` into ``engine``'s result (see the module).

    ``stop_requested()`` says whether to stop (Esc); default ``engine.test_break``.
    """
    stop_requested = stop_requested or engine.test_break
    scene, view_layer = depsgraph.scene, depsgraph.view_layer
    render = scene.render
    try:
        full = (engine.resolution_x, engine.resolution_y)
        window = border_window(render, *full)
        settings = scene.cg_geometry.render
        job = RenderJob(
            DepsgraphView(depsgraph),
            rays_per_step=RAYS_PER_STEP,
            ao_samples=settings.ao_samples,
            ao_distance=settings.ao_distance,
            frame=frame_settings(scene, window),
        )
        names = [entry[0] for entry in registered_passes(view_layer)]
        write_natively(job, names)
        while not job.finished:
            if stop_requested():
                # an empty result (Blender crashes writing a frame that has none)
                cancelled = engine.begin_result(0, 0, job.caster.width, job.caster.height)
                engine.end_result(cancelled)
                return
            job.step()
            engine.update_progress(job.done / len(job.t))
        arrays = frame_passes(job, names)
        _, _, width, height = window or (0, 0, *full)
        # a border render's result is the border: its coordinates start at the border
        result = engine.begin_result(0, 0, width, height, layer=view_layer.name)
        if (result.resolution_x, result.resolution_y) != (width, height):
            engine.end_result(result, cancel=True)
            raise SceneInputError(
                "The render border is {blender} pixels in Blender and {ours} here; "
                "move the border a little",
                blender=f"{result.resolution_x} × {result.resolution_y}",
                ours=f"{width} × {height}",
            )
    except USER_ERRORS as error:
        message = error.translated(pgettext_rpt)
        engine.report({"ERROR"}, message)
        engine.error_set(message)
        return
    layer = result.layers[0]
    for render_pass in layer.passes:
        pixels = arrays.get(render_pass.name)
        if pixels is not None:
            # in bulk: assigning ``rect`` converts the array element by element (0.3 s
            # for 960 × 540 RGBA), foreach_set copies its buffer (0.3 ms)
            render_pass.rect.foreach_set(pixels.ravel())
    engine.end_result(result)
    if cryptomatte_pass_names(view_layer):
        layer_name = f"{view_layer.name}.{CRYPTO_OBJECT}"
        metadata = cryptomatte.layer_metadata(layer_name, job.object_names)
        full_result = engine.get_result()
        for key, value in metadata.items():
            full_result.stamp_data_add_field(key, value)
    engine.update_stats("", stats_line(job, depsgraph))


# Objects that draw nothing themselves in any engine.
NOT_DRAWN = ("CAMERA", "LIGHT", "EMPTY", "LIGHT_PROBE", "SPEAKER")


def stats_line(job: RenderJob, depsgraph) -> str:
    """The statistics line: the analytic surfaces drawn and the objects left out."""
    drawn = set(job.object_names)
    left_out = sum(
        1
        for obj in depsgraph.objects
        if obj.type not in NOT_DRAWN and obj.original.name not in drawn
    )
    return pgettext_rpt("{surfaces} analytic surfaces, {left_out} other objects left out").format(
        surfaces=len(job.objects), left_out=left_out
    )
