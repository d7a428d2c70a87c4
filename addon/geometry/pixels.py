# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The nearest hits of a camera's pixels over a scene, and the Shadow pass's light there.

:class:`PixelCaster` casts runs of pixels (in image order, rows from the bottom) in one
of two ways that give the same bits:

- the reference, for every scene and backend: :func:`.camera.camera_rays`, then
  :func:`.surfaces.cast_scene`, then :func:`.lighting.direct_light` on the hits;
- on the native backend, when every surface of the scene is a sphere (sphere Empties,
  points of point clouds): one native call per run (``cg_render_spheres``) makes the
  camera rays, finds their nearest hits through a BVH, casts the shadow rays towards
  each light and sums the light, so no ray or hit array passes through numpy. The
  groups are joined in casting order, so a tie between groups goes to the earlier one,
  as in :func:`.surfaces.cast_scene`.

On the native backend a render engine's frame of such a scene goes further
(:meth:`PixelCaster.frame`, ``cg_render_frame``): every antialiasing sample of a pixel
and its shading, and the float32 passes, in the same native pass over the pixels.

The native way's BVH is built when the first run is cast, or on a worker thread
(:meth:`PixelCaster.build_in_background`: the library's build runs without Python's
GIL, so the caller is free meanwhile, as the viewport needs); casters of the same
surfaces from other cameras share it (``shares``).
"""

import threading
from dataclasses import dataclass

import numpy as np

from . import native
from .backend import backend
from .camera import CENTRE, CameraParameters, camera_rays, full_window, pixel_grid
from .lighting import direct_light, joined_spheres, packed_lights
from .surfaces import SceneSurfaces, SphereGroup, cast_scene


@dataclass(frozen=True)
class PixelHits:
    """The hits of pixels ``P``: ``t`` ``(P,)`` (``inf`` on a miss), unit ``normal``
    ``(P, 3)`` (NaN on a miss), ``owner`` and ``element`` ``(P,)`` (-1 on a miss),
    ``point_group`` ``(P,)`` bool (the hit is a point of a point cloud), ``point`` the hit
    points ``(P, 3)`` (None unless asked for, where the native render ran), ``light`` ``(P, 3)``, the
    Shadow pass's irradiance (0 on a miss; None without lights), and ``image`` ``(P, 4)``
    float32, the pass as :func:`.camera.shade_pass` shows it (Shadow with lights, else
    Lambert), where the native render made it (else None)."""

    t: np.ndarray
    normal: np.ndarray
    owner: np.ndarray
    element: np.ndarray
    point_group: np.ndarray
    point: np.ndarray | None
    light: np.ndarray | None
    image: np.ndarray | None = None


def sphere_scene(surfaces: SceneSurfaces) -> tuple[SphereGroup, np.ndarray] | None:
    """Every surface of ``surfaces`` as one :class:`SphereGroup` in casting order, with
    ``(K,)`` bool "is a point of a point cloud"; None when some surface is not a sphere."""
    spheres = joined_spheres(surfaces)
    if spheres is None:
        return None
    groups = [group for group in surfaces.groups if len(group)]
    return spheres, np.concatenate([np.full(len(g), g.kind == "point") for g in groups])


class SphereBVHBuild:
    """A :class:`.native.SphereBVH` of ``centers``, ``radii``, built on ``threads``
    threads (None: every core) on the first :meth:`get` or on a worker thread from
    :meth:`start`."""

    def __init__(self, centers, radii, threads=None):
        self._spheres, self._threads = (centers, radii), threads
        self._bvh = self._error = self._thread = None

    def _build(self, grid=None) -> None:
        try:
            bvh = native.SphereBVH(*self._spheres, threads=self._threads)
            if grid is not None:
                bvh.prepare_camera(grid, self._threads)
            self._bvh = bvh
        except Exception as error:  # raised again by get(), in the caller's thread
            self._error = error

    def start(self, grid=None) -> None:
        """Build on a worker thread (once), and there make the camera terms of ``grid``
        (a :class:`.camera.PixelGrid`) too."""
        if self._thread is None and self._bvh is None:
            self._thread = threading.Thread(target=self._build, args=(grid,), daemon=True)
            self._thread.start()

    @property
    def ready(self) -> bool:
        """Whether :meth:`get` returns at once."""
        return self._bvh is not None or self._error is not None

    def get(self) -> "native.SphereBVH":
        """The BVH (built now when no build is under way); raises what the build raised."""
        if self._thread is not None:
            self._thread.join()
        elif not self.ready:
            self._build()
        if self._error is not None:
            raise self._error
        return self._bvh


class PixelCaster:
    """Casts runs of a camera's pixels over ``surfaces`` (see the module).

    Parameters
    ----------
    camera : CameraParameters
    surfaces : SceneSurfaces
    lights : sequence of lighting.Light, optional
        Lights of the Shadow pass: :meth:`cast` then sums their light at the hits.
    points : bool
        Whether :meth:`cast` must give the hit points.
    image : bool
        Whether the native render should make the pass's image too (the Shadow pass
        with lights, else the Lambert pass).
    threads : int, optional
        Threads of the native backend (default every core).
    window : tuple of int, optional
        ``(x, y, width, height)``: the pixels cast (default the whole image; see
        :func:`.camera.pixel_grid`). :meth:`cast` counts pixels within the window.
    shares : PixelCaster, optional
        A caster of the same ``surfaces`` (another camera): its joined spheres and BVH
        are this one's.
    """

    def __init__(
        self,
        camera: CameraParameters,
        surfaces: SceneSurfaces,
        lights=None,
        points: bool = False,
        image: bool = False,
        threads=None,
        window=None,
        shares=None,
    ):
        self.camera, self.surfaces, self.threads = camera, surfaces, threads
        self.image, self.points = image, points
        self.lights = None if lights is None else list(lights)
        self.window = full_window(camera) if window is None else tuple(window)
        self.width, self.height = self.window[2:]
        self.count = self.width * self.height
        native_way = backend() == "native"
        shared = native_way and shares is not None and shares.native
        shared = shared and shares.surfaces is surfaces
        spheres = sphere_scene(surfaces) if native_way and not shared else None
        self.native = shared or spheres is not None
        if shared:
            self._spheres, self._bvh_build = shares._spheres, shares._bvh_build
            self._owner_of, self._element_of = shares._owner_of, shares._element_of
            self._point_group_of = shares._point_group_of
        elif self.native:
            self._spheres, point_group = spheres
            # per sphere index, with -1 (a miss) reading the last entry
            self._owner_of = np.append(self._spheres.owner, -1)
            self._element_of = np.append(self._spheres.element, -1)
            self._point_group_of = np.append(point_group, False)
            self._bvh_build = SphereBVHBuild(
                self._spheres.centers, self._spheres.radii, self.threads
            )
        self._rays = {}  # the grid (native) of the last jitter cast, or the rays of `rays`
        if self.native:
            self._packed = None if self.lights is None else packed_lights(self.lights)
        else:
            self._point_groups = np.array([g.kind == "point" for g in surfaces.groups] + [False])

    def build_in_background(self) -> None:
        """Start building the native BVH on a worker thread (see the module), and the
        camera terms of this caster's view after it."""
        if self.native:
            self._bvh_build.start(self.grid())

    @property
    def ready(self) -> bool:
        """Whether :meth:`cast` starts at once (no BVH is still to be built)."""
        return not self.native or self._bvh_build.ready

    @property
    def bvh(self) -> "native.SphereBVH":
        """The native way's BVH (built now when it is not yet)."""
        return self._bvh_build.get()

    @property
    def rays(self):
        """The :class:`.camera.CameraRays` of every pixel's centre (made on first use)."""
        return self._rays_for(CENTRE)

    def grid(self, jitter=CENTRE):
        """The :class:`.camera.PixelGrid` of the window's pixels at ``jitter``."""
        return pixel_grid(self.camera, jitter, self.window)

    def _rays_for(self, jitter):
        """The camera rays (reference) or pixel grid (native) of ``jitter``; the last
        one is kept (the steps of a render cast the same jitter many times)."""
        jitter = tuple(float(v) for v in jitter)
        if jitter not in self._rays:
            made = (
                self.grid(jitter) if self.native else camera_rays(self.camera, jitter, self.window)
            )
            self._rays = {jitter: made}
        return self._rays[jitter]

    def _run_rays(self, begin: int, end: int, jitter):
        """The reference way's camera rays of the window's rows holding pixels
        ``begin:end`` at ``jitter``, and the pixel they start at: the kept rays of the
        whole window when they are of ``jitter``, else only those rows (a frame of
        several samples casts each of them in every step: the work stays the step's).
        A pixel's ray is the same bits either way (:func:`.camera.camera_rays` works
        pixel by pixel)."""
        key = tuple(float(v) for v in jitter)
        if key in self._rays:
            return self._rays[key], 0
        left, bottom, width, height = self.window
        first_row = min(begin // width, height - 1)  # a row even for no pixel
        last_row = max(-(-end // width), first_row + 1)
        rows = (left, bottom + first_row, width, last_row - first_row)
        return camera_rays(self.camera, jitter, rows), first_row * width

    def cast(self, begin: int, end: int, jitter=CENTRE) -> PixelHits:
        """The :class:`PixelHits` of pixels ``begin:end`` (of the window), their rays
        passing at ``jitter`` in each pixel (see :func:`.camera.pixel_grid`)."""
        if self.native:
            return self._cast_native(begin, end, self._rays_for(jitter))
        rays, first = self._run_rays(begin, end, jitter)
        run = slice(begin - first, end - first)
        origins = rays.origins if rays.origins.ndim == 1 else rays.origins[run]
        hits = cast_scene(
            self.surfaces,
            origins,
            rays.directions[run],
            rays.t_min[run],
            rays.t_max[run],
            self.threads,
        )
        light = None
        if self.lights is not None:
            light = np.zeros((end - begin, 3))
            rows = np.flatnonzero(hits.owner >= 0)
            light[rows] = direct_light(
                self.surfaces, hits.point[rows], hits.normal[rows], self.lights
            )
        point_group = self._point_groups[hits.group]
        return PixelHits(
            hits.t, hits.normal, hits.owner, hits.element, point_group, hits.point, light
        )

    @property
    def sphere_hits(self):
        """``(owner, element, point_group)`` ``(M + 1,)`` of each sphere of the native
        render, the last entry a miss's (-1, -1, False); None without the native render."""
        if not self.native:
            return None
        return self._owner_of, self._element_of, self._point_group_of

    def frame(self, begin: int, end: int, jitters, shading, outputs) -> None:
        """Write pixels ``begin:end`` of an engine frame into ``outputs`` (native only).

        ``jitters`` ``(S, 2)``: the Combined pass's samples, the pixel centre first
        (:func:`.camera.pixel_samples`; the passes of the centre are its hits);
        ``shading`` and ``outputs`` as :meth:`.native.SphereBVH.render_frame` takes them.
        """
        key = tuple(map(tuple, np.asarray(jitters, dtype=float)))
        if key[0] != CENTRE:
            raise ValueError(f"the first sample must pass through the pixel centre, not {key[0]}")
        if key not in self._rays:
            self._rays = {key: [self.grid(jitter) for jitter in jitters]}
        self.bvh.render_frame(
            self._spheres.centers,
            self._rays[key],
            begin,
            end,
            self._packed,
            shading,
            outputs,
            self.threads,
        )

    def _cast_native(self, begin: int, end: int, grid) -> PixelHits:
        spheres = self._spheres
        t, index, normal, point, light, image = self.bvh.render(
            spheres.centers, grid, begin, end, self._packed, self.image, self.threads, self.points
        )
        owner = self._owner_of.take(index)
        element = self._element_of.take(index)
        point_group = self._point_group_of.take(index)
        return PixelHits(t, normal, owner, element, point_group, point, light, image)
