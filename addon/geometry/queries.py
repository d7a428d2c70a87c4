# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray queries beyond the nearest hit: occlusion (any hit) and every hit along a ray.

Both rest on the exact ray/sphere pair arithmetic of the nearest-hit kernel (the same
roots, bit for bit), so they agree with it exactly:

- :func:`occluded_rays_spheres` is Embree's ``rtcOccluded``: whether any sphere is hit
  with ``t_min <= t <= t_max``, by the native any-hit kernels when that backend runs
  (:mod:`.native`: brute force or the BVH, stopping at the first hit), else in numpy. A ray is occluded exactly when
  :func:`.spheres.intersect_rays_spheres` on the same interval finds a hit (its nearest
  ``t <= t_max``): a pair counts when its admissible root exists, and the nearest hit is
  the least admissible root. In numpy, small scenes run every pair, sphere by sphere,
  and retire a ray at the first sphere that hits it; large ones go through the
  nearest-hit acceleration limited to ``[t_min, t_max]``, whose culls are conservative.
- :func:`all_hits_rays_spheres` lists, per ray, both roots of every sphere whose roots
  fall in ``[t_min, t_max]``, sorted by ``t`` (ties: the lower sphere index first, and a
  sphere's entry before its exit), as a ragged result (:class:`AllHits`). A ray enters a
  sphere at its smaller root and leaves at the larger one (for a ray starting inside,
  only the leaving root lies ahead). The native backend counts each ray's hits, then
  fills arrays of exactly that size, through a BVH for large scenes; numpy evaluates
  every pair, so its cost grows with rays × spheres.

:func:`scene_occluded` and :func:`scene_all_hits` do the same over every group of a
:class:`.surfaces.SceneSurfaces` (spheres, ellipsoids, point clouds, quadrics).
"""

from typing import NamedTuple

import numpy as np

from . import native
from .accel import nearest_sphere_hits
from .backend import backend
from .errors import GeometryError
from .kernel import pair_hit_t, pair_roots
from .rays import PAIRS_PER_BLOCK, prepare_interval, prepare_rays
from .surfaces import SceneSurfaces, SphereGroup

# Occlusion runs every pair up to this many spheres; beyond, the nearest-hit acceleration.
ALL_PAIRS_SPHERES = 64


class AllHits(NamedTuple):
    """Every hit of N rays, ragged: ray ``i``'s hits are ``offsets[i]:offsets[i + 1]``.

    ``offsets`` ``(N + 1,)`` int64; ``t`` ``(H,)`` float64 sorted within each ray;
    ``index`` ``(H,)`` int64, the element hit; ``entering`` ``(H,)`` bool, True where the
    ray enters the surface (leaves it where False).
    """

    offsets: np.ndarray
    t: np.ndarray
    index: np.ndarray
    entering: np.ndarray

    def counts(self) -> np.ndarray:
        """``(N,)`` int64: the number of hits of each ray."""
        return np.diff(self.offsets)

    def of_ray(self, ray: int) -> "AllHits":
        """The hits of ray ``ray`` alone (``offsets`` ``(2,)``)."""
        rows = slice(self.offsets[ray], self.offsets[ray + 1])
        start = self.offsets[ray]
        return AllHits(self.offsets[ray : ray + 2] - start, *(a[rows] for a in self[1:]))


def _prepared(origins, directions, centers, radii, t_min, t_max):
    origins, directions, single = prepare_rays(origins, directions)
    spheres = SphereGroup(centers, radii)
    t_min, t_max = prepare_interval(t_min, t_max, len(origins))
    return origins, directions, spheres, t_min, t_max, single


def occluded_rays_spheres(
    origins, directions, centers, radii, t_min=0.0, t_max=np.inf, threads=None
):
    """Whether each ray hits any sphere with ``t_min <= t <= t_max`` (Embree's rtcOccluded).

    Parameters
    ----------
    origins, directions : (3,) or (N, 3) array_like
        The rays, broadcast against each other; any non-zero direction length (``t`` is
        in its units).
    centers : (3,) or (M, 3) array_like
    radii : scalar or (M,) array_like
    t_min, t_max : scalar or (N,) array_like
        The accepted interval, both ends inclusive.
    threads : int, optional
        Threads of the native backend (default: every core); numpy runs on one.

    Returns
    -------
    (N,) bool ndarray, or a bool for a single ray
        True exactly where :func:`.spheres.intersect_rays_spheres` on the same interval
        hits.

    Raises
    ------
    DegenerateGeometryError
        A zero-length direction or a radius ``<= 0``.
    NonFiniteInputError
        NaN or infinity in rays or spheres, NaN in the interval.
    """
    from .ray_scene import RayScene

    origins, directions, spheres, t_min, t_max, single = _prepared(
        origins, directions, centers, radii, t_min, t_max
    )
    occluded = RayScene._transient(SceneSurfaces(spheres=spheres))._occluded(
        origins, directions, t_min, t_max, native.thread_count(threads)
    )
    return bool(occluded[0]) if single else occluded


def occluded_prepared(
    origins, directions, centers, radii, t_min, t_max, threads=None, bvh=None, grid=None
):
    """:func:`occluded_rays_spheres` of validated ``(N, 3)`` rays, ``(N,)`` bounds and
    spheres from :func:`.spheres.prepare_spheres`: ``(N,)`` bool, by the backend of
    :func:`.backend.backend` (the native any-hit kernels, or numpy). ``bvh``: a native
    BVH over exactly these spheres and ``grid`` a numpy grid, as
    :func:`.spheres.intersect_prepared` takes them."""
    if backend() == "native":
        if bvh is not None:
            return bvh.occluded(origins, directions, t_min, t_max, threads)
        return native.occluded_rays_spheres(
            origins, directions, centers, radii, t_min, t_max, threads
        )
    count = len(origins)
    if len(radii) > ALL_PAIRS_SPHERES:
        _, index = nearest_sphere_hits(origins, directions, centers, radii, t_min, t_max, grid)
        return index >= 0
    occluded = np.zeros(count, dtype=bool)
    if not len(radii):
        return occluded
    ray_block = max(1, PAIRS_PER_BLOCK // len(radii))
    for start in range(0, count, ray_block):
        rays = np.arange(start, min(start + ray_block, count))
        for sphere in range(len(radii)):
            t = pair_hit_t(
                origins[rays], directions[rays], centers[sphere], radii[sphere],
                t_min[rays], t_max[rays],
            )  # fmt: skip
            hit = t < np.inf
            occluded[rays[hit]] = True
            rays = rays[~hit]  # a ray retires at its first hit
            if not rays.size:
                break
    return occluded


def _check_max_hits(max_hits) -> int | None:
    if max_hits is None:
        return None
    if int(max_hits) != max_hits or max_hits < 0:
        raise GeometryError(
            "max_hits is {value}; give a whole number of hits >= 0, or None for all",
            value=max_hits,
        )
    return int(max_hits)


def all_hits_rays_spheres(
    origins, directions, centers, radii, t_min=0.0, t_max=np.inf, max_hits=None, threads=None
) -> AllHits:
    """Every root of every sphere along each ray within ``[t_min, t_max]``, sorted by ``t``.

    Parameters
    ----------
    origins, directions : (3,) or (N, 3) array_like
    centers : (3,) or (M, 3) array_like
    radii : scalar or (M,) array_like
    t_min, t_max : scalar or (N,) array_like
        As in :func:`occluded_rays_spheres`.
    max_hits : int, optional
        Keep at most this many hits per ray (the nearest); None keeps all.
    threads : int, optional
        Threads of the native backend (default: every core); numpy runs on one.

    Returns
    -------
    AllHits
        ``offsets`` ``(N + 1,)`` (a single ray is ``N = 1``), ``t``, ``index`` and
        ``entering`` ``(H,)``. A tangent ray gives the same ``t`` twice, entering then
        leaving. The first hit of each ray is bit for bit the nearest hit of
        :func:`.spheres.intersect_rays_spheres`.

    Raises
    ------
    GeometryError
        ``max_hits`` negative or not a whole number; and as :func:`occluded_rays_spheres`.
    """
    from .ray_scene import RayScene

    max_hits = _check_max_hits(max_hits)
    origins, directions, spheres, t_min, t_max, _ = _prepared(
        origins, directions, centers, radii, t_min, t_max
    )
    hits = RayScene._transient(SceneSurfaces(spheres=spheres))._all_hits(
        origins, directions, t_min, t_max, max_hits, native.thread_count(threads), details=False
    )
    return AllHits(hits.offsets, hits.t, hits.index, hits.entering)


def all_hits_prepared(
    origins, directions, centers, radii, t_min, t_max, max_hits=None, threads=None, bvh=None
):
    """:func:`all_hits_rays_spheres` of validated input (see :func:`occluded_prepared`),
    by the native all-hits kernels when that backend runs (the same bits), else in numpy
    (:func:`all_hits_numpy`)."""
    if backend() == "native":
        return AllHits(
            *native.all_hits_rays_spheres(
                origins, directions, centers, radii, t_min, t_max, max_hits, threads, bvh
            )
        )
    return all_hits_numpy(origins, directions, centers, radii, t_min, t_max, max_hits)


def all_hits_numpy(origins, directions, centers, radii, t_min, t_max, max_hits=None):
    """The numpy reference of :func:`all_hits_prepared`: every pair in blocks, then one
    sort of all hits by ray, ``t``, index and entry first."""
    count, spheres = len(origins), len(radii)
    parts = []
    ray_block = max(1, PAIRS_PER_BLOCK // max(spheres, 1))
    for start in range(0, count if spheres else 0, ray_block):
        rays = slice(start, min(start + ray_block, count))
        delta, t_near, t_far = pair_roots(
            origins[rays, np.newaxis], directions[rays, np.newaxis],
            centers[np.newaxis], radii[np.newaxis],
        )  # fmt: skip
        low, high = t_min[rays, np.newaxis], t_max[rays, np.newaxis]
        for t, entering in ((t_near, True), (t_far, False)):
            row, column = np.nonzero((delta >= 0.0) & (t >= low) & (t <= high))
            parts.append((row + start, t[row, column], column, np.full(row.size, entering)))
    return _ragged(count, parts, max_hits)


def _ragged(count: int, parts, max_hits) -> AllHits:
    """Sort hits ``(ray, t, index, entering)`` by ray, ``t``, index, entry first; keep at
    most ``max_hits`` per ray."""
    if parts:
        ray, t, index, entering = (np.concatenate(column) for column in zip(*parts, strict=True))
    else:
        ray, t, index = np.zeros(0, np.int64), np.zeros(0), np.zeros(0, np.int64)
        entering = np.zeros(0, dtype=bool)
    order = np.lexsort((~entering, index, t, ray))
    ray, t, index, entering = ray[order], t[order], index[order].astype(np.int64), entering[order]
    offsets = np.zeros(count + 1, dtype=np.int64)
    np.cumsum(np.bincount(ray, minlength=count), out=offsets[1:])
    if max_hits is not None:
        rank = np.arange(len(ray)) - offsets[ray]
        keep = rank < max_hits
        ray, t, index, entering = ray[keep], t[keep], index[keep], entering[keep]
        offsets[1:] = np.cumsum(np.bincount(ray, minlength=count))
    return AllHits(offsets, t, index, entering)


# --- every analytic surface of a scene -------------------------------------------------------


def scene_occluded(
    surfaces: SceneSurfaces, origins, directions, t_min=0.0, t_max=np.inf, threads=None
):
    """Whether each ray hits any surface of ``surfaces`` with ``t_min <= t <= t_max``.

    Rays and interval as in :func:`occluded_rays_spheres`. True exactly where
    :func:`.surfaces.cast_scene` hits on the same interval. Each group only sees the
    rays no earlier group occluded. Returns ``(N,)`` bool (a bool for a single ray).
    """
    from .ray_scene import RayScene

    origins, directions, single = prepare_rays(origins, directions)
    t_min, t_max = prepare_interval(t_min, t_max, len(origins))
    occluded = RayScene._transient(surfaces)._occluded(
        origins, directions, t_min, t_max, native.thread_count(threads)
    )
    return bool(occluded[0]) if single else occluded


class SceneAllHits(NamedTuple):
    """Every hit of one ray over a scene, sorted by ``t``: per hit ``t``, the ``group``
    (position in :attr:`.surfaces.SceneSurfaces.groups`), ``index`` within it, ``owner``,
    ``element``, ``entering``, and the ``point`` and unit outward ``normal`` ``(H, 3)``."""

    t: np.ndarray
    group: np.ndarray
    index: np.ndarray
    owner: np.ndarray
    element: np.ndarray
    entering: np.ndarray
    point: np.ndarray
    normal: np.ndarray


def scene_all_hits(
    surfaces: SceneSurfaces, origin, direction, t_min=0.0, t_max=np.inf, max_hits=None
) -> SceneAllHits:
    """Every hit of one ray (``(3,)`` origin and direction) over every surface, by ``t``.

    Spheres, point clouds and ellipsoids list both roots of every element crossed (an
    ellipsoid's from its unit sphere in local coordinates: the same ``t``); other kinds
    (quadrics) list their hits one after another, each the nearest past the previous one
    (hits at exactly the same ``t`` within one such group count once). ``max_hits`` keeps
    the nearest ones. Raises like :func:`all_hits_rays_spheres`.
    """
    from .ray_scene import RayScene

    max_hits = _check_max_hits(max_hits)
    origins, directions, _ = prepare_rays(origin, direction)
    if len(origins) != 1:
        raise ValueError("scene_all_hits takes one ray; RayScene.all_hits takes many")
    t_min, t_max = prepare_interval(t_min, t_max, 1)
    hits = RayScene._transient(surfaces)._all_hits(
        origins, directions, t_min, t_max, max_hits, native.thread_count(None)
    )
    return hits.of_ray(0)
