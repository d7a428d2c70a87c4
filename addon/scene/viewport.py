# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" engine in the viewport's Rendered mode: the frame job, in slices.

:class:`ViewportRender` renders the 3D View's own view (its view and projection
matrices, :func:`~..geometry.camera.camera_from_projection`) with the same
:class:`.render.RenderJob` as F12: a quarter-resolution frame first, then the full
one (the quarter frame with one sample, the full one with the Combined pass's
samples). Each redraw casts one step of :data:`RAYS_PER_STEP` rays (a few milliseconds
on the native backend), so no redraw blocks the interface for long; the image drawn is the
last finished frame. A change of the view, the region's size or the scene starts over.
"""

import numpy as np

from ..geometry.camera import camera_from_projection
from .arrays import matrix_array
from .errors import USER_ERRORS
from .render import FrameSettings, RenderJob
from .view import DepsgraphView

# Rays per redraw (per sample of the Combined pass).
RAYS_PER_STEP = 1 << 16
# The first frame's pixels are this many times fewer per side.
PREVIEW_DIVISOR = 4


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
        self.jobs = []
        self.image = None  # (height, width, 4) float32: the last finished frame
        self.error = None

    @property
    def finished(self) -> bool:
        return not self.jobs

    def scene_changed(self) -> None:
        self.key = None

    def follow(self, region, region_data, depsgraph) -> None:
        """Start over when the view, the region or (after :meth:`scene_changed`) the
        scene is not what the frames were made for."""
        key = view_key(region, region_data)
        if key == self.key:
            return
        self.key, self.error = key, None
        view_to_world = np.linalg.inv(matrix_array(region_data.view_matrix))
        projection = matrix_array(region_data.window_matrix)
        settings = depsgraph.scene.cg_geometry.render
        sizes = [
            (max(1, region.width // PREVIEW_DIVISOR), max(1, region.height // PREVIEW_DIVISOR)),
            (region.width, region.height),
        ]
        try:
            context = DepsgraphView(depsgraph)
            self.jobs = [
                RenderJob(
                    context,
                    rays_per_step=max(1, RAYS_PER_STEP // samples),
                    ao_samples=settings.ao_samples,
                    ao_distance=settings.ao_distance,
                    frame=FrameSettings(
                        samples=samples, world_occlusion=settings.use_world_occlusion
                    ),
                    camera=camera_from_projection(view_to_world, projection, size),
                )
                for size, samples in zip(sizes, (1, settings.samples), strict=True)
            ]
            for job in self.jobs:
                job.write_passes(["combined"])
        except USER_ERRORS as error:
            self.jobs, self.image, self.error = [], None, error

    def advance(self) -> None:
        """Cast one step of the current frame; a finished frame becomes the image."""
        if not self.jobs:
            return
        job = self.jobs[0]
        try:
            job.step()
        except USER_ERRORS as error:
            self.jobs, self.image, self.error = [], None, error
            return
        if job.finished:
            self.image = np.ascontiguousarray(job.combined_image())
            self.jobs.pop(0)
