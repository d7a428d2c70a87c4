# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Exact ray / sphere intersection: the public entry points, a replacement for
Embree's ``rtcIntersect`` on analytic spheres.

The arithmetic of one ray/sphere pair (the careful roots of Ray Tracing Gems ch. 7 with
an error-free ``c = |o - C|² - r²``) lives in :mod:`.kernel`; this module validates the
input, then runs the backend of :func:`.backend.backend`: the compiled kernels of
:mod:`.native` (brute force for few pairs, a 4-wide BVH for many), or numpy, which
finds each ray's nearest sphere through :func:`.accel.nearest_sphere_hits` (brute force
for few pairs, a uniform or an angular grid for many) and computes points and normals
with :func:`.kernel.hits_from_nearest`. Both are bit-identical to the brute force.

Everything is float64 and backward stable: the hit is the exact hit of inputs perturbed
by a few ulps of ``|o - C|``. Grazing rays are ill-conditioned by nature (the root moves
with the square root of a perturbation); a ray counts as a hit when the computed
``Δ >= 0``, the same rule as Embree's ``|perp|² <= r²``. Ties between spheres at the
same ``t`` go to the lowest sphere index.
"""

import numpy as np

from . import native
from ._arrays import as_float_array, as_float_vector
from .accel import nearest_sphere_hits
from .backend import backend
from .errors import DegenerateGeometryError
from .kernel import hits_from_nearest, pair_roots
from .rays import (
    TANGENT_TOLERANCE,
    RayHits,
    SphereRoots,
    prepare_interval,
    prepare_rays,
    require_magnitudes,
)
from .tolerances import is_zero_length

__all__ = [
    "TANGENT_TOLERANCE",
    "SphereRoots",
    "intersect_prepared",
    "intersect_rays_spheres",
    "prepare_spheres",
    "sphere_hit_geometry",
    "sphere_roots",
]


def prepare_spheres(centers, radii) -> tuple[np.ndarray, np.ndarray]:
    """Validate spheres: ``(M, 3)`` float64 centres and ``(M,)`` radii, broadcast.

    Raises :class:`NonFiniteInputError` on NaN or infinity or a value beyond
    :data:`.tolerances.LARGEST_MAGNITUDE`, and :class:`DegenerateGeometryError` on a
    radius of zero length (at most :data:`.tolerances.ZERO_LENGTH`) or a negative one.
    """
    centers, _ = as_float_array(centers, "sphere centre")
    radii, _ = as_float_vector(radii, "sphere radius")
    require_magnitudes(centers, "sphere centre")
    require_magnitudes(radii, "sphere radius")
    bad = np.flatnonzero(is_zero_length(radii))
    if bad.size:
        raise DegenerateGeometryError(
            "sphere {index} has radius {radius}; the radius must be greater than 1e-06",
            index=int(bad[0]),
            radius=float(radii[bad[0]]),
        )
    try:
        centers, radii = np.broadcast_arrays(centers, radii[:, np.newaxis])
    except ValueError:
        raise ValueError(f"{len(centers)} sphere centres do not match {len(radii)} radii") from None
    return np.ascontiguousarray(centers), np.ascontiguousarray(radii[:, 0])


def intersect_rays_spheres(
    origins, directions, centers, radii, t_min=0.0, t_max=np.inf, threads=None
) -> RayHits:
    """Nearest hit of each ray among the spheres, with ``t_min <= t <= t_max``.

    Args:
        origins, directions: ``(3,)`` or ``(N, 3)``, broadcast against each other.
            Directions need not be unit length; ``t`` is in units of the direction.
        centers, radii: ``(3,)``/scalar (one sphere) or ``(M, 3)``/``(M,)``.
        t_min, t_max: the accepted interval, both ends inclusive (Embree's
            ``tnear``/``tfar``); scalars or ``(N,)``.
        threads: threads of the native backend (default: every core,
            ``os.cpu_count()``); the numpy backend runs on one.

    Returns:
        :class:`RayHits` (``index`` into the spheres). A ray starting inside a sphere
        hits its far side; the normal is the unit outward normal there as well. For a
        single ray the fields drop the leading axis.

    Raises:
        DegenerateGeometryError: a zero-length direction or a radius ``<= 0``.
        NonFiniteInputError: NaN or infinity in rays or spheres, NaN in the interval.
    """
    from .ray_scene import RayScene
    from .surfaces import SceneSurfaces, SphereGroup

    origins, directions, single = prepare_rays(origins, directions)
    spheres = SphereGroup(centers, radii)
    t_min, t_max = prepare_interval(t_min, t_max, len(origins))
    scene = RayScene._transient(SceneSurfaces(spheres=spheres))
    threads = native.thread_count(threads)
    hits = scene._intersect(origins, directions, t_min, t_max, threads, labels=False)
    hits = RayHits(t=hits.t, index=hits.index, point=hits.point, normal=hits.normal)
    return hits.single() if single else hits


def intersect_prepared(
    origins, directions, centers, radii, t_min, t_max, threads=None, bvh=None, grid=None
) -> RayHits:
    """:func:`intersect_rays_spheres` of inputs validated already.

    Parameters
    ----------
    origins, directions : (N, 3) float64, from :func:`.rays.prepare_rays`
    centers : (M, 3) float64 and radii : (M,) float64, from :func:`prepare_spheres`
    t_min, t_max : (N,) float64, from :func:`.rays.prepare_interval`
    threads : int or None, for the native backend (None: every core)
    bvh : native.SphereBVH or None
        A BVH over exactly these spheres (a :class:`.ray_scene.RayScene`'s) for the
        native backend; without one the native backend picks brute force or builds a
        BVH for this call.
    grid : accel.SphereGrid or None
        The same for the numpy backend: a grid over exactly these spheres.

    Returns
    -------
    RayHits with ``(N,)`` fields (``index`` into the spheres).
    """
    if backend() == "native":
        if bvh is None:
            t, index = native.nearest_sphere_hits(
                origins, directions, centers, radii, t_min, t_max, threads
            )
        else:  # points and normals in the traversal's pass
            t, index, point, normal, *_ = bvh.nearest_hits(
                origins, directions, t_min, t_max, centers, threads=threads
            )
            return RayHits(t=t, index=index, point=point, normal=normal)
    else:
        t, index = nearest_sphere_hits(origins, directions, centers, radii, t_min, t_max, grid)
    return sphere_hit_geometry(origins, directions, centers, t, index, threads)


def sphere_hit_geometry(origins, directions, centers, t, index, threads=None) -> RayHits:
    """The :class:`RayHits` of chosen sphere hits ``(t, index)`` of validated ``(N, 3)``
    rays: points ``o + t d`` and unit outward normals (NaN rows where ``index`` is -1),
    by the backend of :func:`.backend.backend` (the same bits on both)."""
    if backend() == "native":
        point, normal = native.sphere_hit_geometry(origins, directions, centers, t, index, threads)
        return RayHits(t=t, index=index, point=point, normal=normal)
    return hits_from_nearest(origins, directions, centers, t, index)


def sphere_roots(origin, direction, center, radius) -> SphereRoots:
    """The classification of the line ``origin + t direction`` against a sphere.

    Returns a :class:`SphereRoots`: ``kind`` ``"miss"``/``"tangent"``/``"secant"`` and the
    real roots ``t`` ascending (all of them, behind the origin too), in units of
    ``direction`` as given. The line is tangent when ``|Δ| <= TANGENT_TOLERANCE * r *
    (r + |origin - center|)``, i.e. ``Δ = 0`` up to its rounding error; the single root
    is then the foot of the perpendicular from the centre, ``t = b'/a``.

    Raises :class:`DegenerateGeometryError` on a zero-length direction or a radius
    ``<= 0`` and :class:`NonFiniteInputError` on NaN or infinity.
    """
    origins, directions, _ = prepare_rays(origin, direction)
    centers, radii = prepare_spheres(center, radius)
    if len(origins) != 1 or len(centers) != 1:
        raise ValueError("sphere_roots takes one line and one sphere")
    delta, t_near, t_far = (
        float(value[0]) for value in pair_roots(origins, directions, centers, radii)
    )
    r, offset = float(radii[0]), float(np.linalg.norm(origins[0] - centers[0]))
    if abs(delta) <= TANGENT_TOLERANCE * r * (r + offset):
        foot = -float(np.dot(origins[0] - centers[0], directions[0]))
        return SphereRoots("tangent", (foot / float(np.dot(directions[0], directions[0])),))
    if delta < 0.0:
        return SphereRoots("miss", ())
    return SphereRoots("secant", (t_near, t_far))
