# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" engine in the viewport's Rendered mode: the frame job, in slices.

:class:`ViewportRender` renders the 3D View's own view (its view and projection
matrices, :func:`~..geometry.camera.camera_from_projection`) with the same
:class:`.render.RenderJob` as F12: a quarter-resolution frame first, then the full
one (the quarter frame with one sample, the full one with the Combined pass's
samples). Every redraw does one bounded piece of the work, so no redraw blocks the
interface for long; the image drawn is the last finished frame:

1. the scene is read (Blender's data, on the main thread, in bulk), once for both
   frames, and the native BVH build starts on a worker thread (it runs without
   Python's GIL; a million points take about half a second);
2. while it builds, a redraw draws the last image and returns;
3. then each redraw casts one step of the current frame, sized to take about
   :data:`STEP_SECONDS` at the rate the last step cast (a first step of
   :data:`FIRST_STEP_RAYS` rays measures it), within :data:`MIN_STEP_RAYS` and
   :data:`RAYS_PER_STEP` rays (a step's rays are its pixels times the frame's samples):
   a million points cast several times slower a ray than a thousand spheres, and a
   scene the native frame does not render (an ellipsoid, a quadric) ten times slower
   still.

A change of the view or the region's size starts the frames over from the scene as
read (and its BVH); a change of the scene (:meth:`ViewportRender.scene_changed`)
reads it again, once the BVH build under way (if any) is done.
"""

import time

import numpy as np

from ..geometry.camera import camera_from_projection
from .arrays import matrix_array
from .errors import USER_ERRORS
from .render import FrameSettings, RenderJob
from .view import DepsgraphView

# The time a redraw's step aims at, and its bounds in rays (pixels times the Combined
# pass's samples): at most, at least (a pixel at the least), and the first step's
# (about 20 ms at the reference way's rate with a quadric in the scene).
STEP_SECONDS = 0.02
RAYS_PER_STEP = 1 << 16
MIN_STEP_RAYS = 1 << 10
FIRST_STEP_RAYS = 1 << 11
# The first frame's pixels are this many times fewer per side.
PREVIEW_DIVISOR = 4


def step_pixels(seconds_per_ray: float | None, samples: int) -> int:
    """The pixels of the next step (see the module), ``samples`` rays each."""
    if seconds_per_ray is None:
        return max(1, FIRST_STEP_RAYS // samples)
    least = max(1, MIN_STEP_RAYS // samples)
    most = max(least, RAYS_PER_STEP // samples)
    wanted = STEP_SECONDS / max(seconds_per_ray * samples, 1e-12)
    return int(min(max(wanted, least), most))


def view_key(region, region_data) -> tuple:
    """What the picture depends on besides the scene: the region's size and matrices."""
    return (
        region.width,
        region.height,
        tuple(matrix_array(region_data.view_matrix).ravel()),
        tuple(matrix_array(region_data.window_matrix).ravel()),
    )


class ViewportRender:
    """The viewport's frames (see the module)."""

    def __init__(self):
        self.key = None
        self.view = None  # (view to world, projection, region size, depsgraph) to render
        self.scene_job = None  # the job whose scene (and BVH) the frames use
        self.jobs = []
        self.image = None  # (height, width, 4) float32: the last finished frame
        self.error = None
        self.seconds_per_ray = None  # as the last step cast
        self.building = None  # the caster whose BVH was last built on the worker thread

    @property
    def finished(self) -> bool:
        return not self.jobs and self.view is None

    def scene_changed(self) -> None:
        self.key = self.scene_job = None

    def follow(self, region, region_data, depsgraph) -> None:
        """Start over when the view, the region or (after :meth:`scene_changed`) the
        scene is not what the frames were made for (the work is :meth:`advance`'s)."""
        key = view_key(region, region_data)
        if key == self.key:
            return
        self.key, self.error, self.jobs = key, None, []
        view_to_world = np.linalg.inv(matrix_array(region_data.view_matrix))
        projection = matrix_array(region_data.window_matrix)
        self.view = (view_to_world, projection, (region.width, region.height), depsgraph)

    def _start_frames(self) -> None:
        """The quarter and full frames' jobs of :attr:`view`; the scene is read unless
        :attr:`scene_job` holds it, and its BVH build starts on a worker thread."""
        view_to_world, projection, (width, height), depsgraph = self.view
        self.view = None
        settings = depsgraph.scene.cg_geometry.render
        sizes = [
            (max(1, width // PREVIEW_DIVISOR), max(1, height // PREVIEW_DIVISOR)),
            (width, height),
        ]
        context = DepsgraphView(depsgraph)
        for size, samples in zip(sizes, (1, settings.samples), strict=True):
            job = RenderJob(
                context,
                rays_per_step=FIRST_STEP_RAYS,
                ao_samples=settings.ao_samples,
                ao_distance=settings.ao_distance,
                frame=FrameSettings(samples=samples, world_occlusion=settings.use_world_occlusion),
                camera=camera_from_projection(view_to_world, projection, size),
                scene_of=self.scene_job,
            )
            if self.scene_job is None:
                self.scene_job = job
            job.write_passes(["combined"])
            self.jobs.append(job)
        self.building = self.jobs[0].caster
        self.building.build_in_background()

    def advance(self) -> None:
        """One piece of work (see the module); a finished frame becomes the image."""
        try:
            if self.view is not None:
                # one build at a time: a scene changed during a build is read after it
                # (edits in a row would otherwise start a build each)
                if self.scene_job is None and self.building and not self.building.ready:
                    return
                self._start_frames()
                return
            if not self.jobs or not self.jobs[0].caster.ready:
                return
            job = self.jobs[0]
            samples = len(job.jitters)
            job.rays_per_step = step_pixels(self.seconds_per_ray, samples)
            started, done = time.perf_counter(), job.done
            job.step()
            spent = time.perf_counter() - started
            self.seconds_per_ray = spent / ((job.done - done) * samples)
        except USER_ERRORS as error:
            self.jobs, self.view, self.image, self.error = [], None, None, error
            self.scene_job = None
            return
        if job.finished:
            self.image = np.ascontiguousarray(job.combined_image())
            self.jobs.pop(0)
