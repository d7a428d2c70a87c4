# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Light at surface points from occlusion rays: hard shadows and ambient occlusion.

Both shade points ``p`` with unit outward normals ``n`` (the hits of camera rays) by
casting occlusion rays (:func:`.queries.scene_occluded`) from them. A ray leaves its
surface at ``t_min = SURFACE_OFFSET · (1 + |p|∞)``, far below any feature of a scene in
float64 yet far above the rounding of ``p``, so a surface never shadows itself at its
own point.

- :func:`direct_light` (the ``SHADOW`` pass): Lambert shading by sun and point lights
  with hard shadows, ``L = Σ_lights color · E · max(0, n·l) · V``, where ``l`` is the
  unit direction towards the light, ``V`` is 1 when the occlusion ray towards the light
  is free (up to the light, for a point light) and 0 otherwise, and ``E`` the
  irradiance the light gives a surface facing it: a sun's strength, or a point light's
  power ``P`` spread over the sphere at its distance ``d``, ``P / (4π d²)``. Only points
  facing a light cast a ray towards it.
- :func:`ambient_occlusion` (the ``AMBIENT_OCCLUSION`` pass): the unoccluded fraction
  of ``samples`` occlusion rays per point, up to ``distance``, in cosine-weighted
  directions about ``n`` (Malley's method: uniform points of the unit disc lifted to
  the hemisphere), in the orthonormal basis of Duff et al., "Building an Orthonormal
  Basis, Revisited", JCGT 2017. Its expectation is ``1 - (1/π) ∫ occluded cos θ dω``.
  The random numbers are a hash (SplitMix64, Steele, Lea and Flood, "Fast Splittable
  Pseudorandom Number Generators", OOPSLA 2014) of ``seed``, the point's key (a
  render's pixel index) and the sample number: a render is the same every time,
  however it is split into steps.
"""

from typing import NamedTuple

import numpy as np

from . import native
from .backend import backend
from .errors import DegenerateGeometryError
from .kernel import dot3
from .queries import scene_occluded
from .rays import prepare_rays
from .surfaces import SceneSurfaces, SphereGroup

LIGHT_KINDS = ("SUN", "POINT")
SURFACE_OFFSET = 1e-9
# Points shaded together (their ambient occlusion rays are made per block).
POINTS_PER_BLOCK = 1 << 14


class Light(NamedTuple):
    """A light: ``kind`` ``"SUN"`` (``vector``: the unit direction towards the sun) or
    ``"POINT"`` (``vector``: its position); ``color`` ``(3,)`` linear RGB; ``strength``:
    a sun's irradiance (W/m²) or a point light's power (W)."""

    kind: str
    vector: np.ndarray
    color: np.ndarray
    strength: float


def surface_t_min(points: np.ndarray) -> np.ndarray:
    """``(N,)`` the start of occlusion rays leaving ``points`` ``(N, 3)`` (see the module)."""
    return SURFACE_OFFSET * (1.0 + np.abs(points).max(axis=1))


def _checked(lights) -> list:
    if not lights:
        raise DegenerateGeometryError("direct light needs at least one sun or point light")
    for light in lights:
        if light.kind not in LIGHT_KINDS:
            raise ValueError(f"light kind must be one of {LIGHT_KINDS}, not {light.kind!r}")
    return list(lights)


def _sun_towards(light: Light) -> np.ndarray:
    vector = np.asarray(light.vector, dtype=np.float64)
    return vector / np.linalg.norm(vector)


def packed_lights(lights) -> np.ndarray:
    """``(L, 8)`` float64: the lights as the native render reads them (``cg_render_spheres``
    in ``cg_geometry.h``): kind (0 sun, 1 point), the sun's unit vector towards it or the
    point light's position, colour, strength. Raises as :func:`direct_light`."""
    rows = []
    for light in _checked(lights):
        sun = light.kind == "SUN"
        vector = _sun_towards(light) if sun else np.asarray(light.vector, dtype=np.float64)
        rows.append([0.0 if sun else 1.0, *vector, *np.asarray(light.color), light.strength])
    return np.array(rows, dtype=np.float64).reshape(-1, 8)


def direct_light(surfaces: SceneSurfaces, points, normals, lights) -> np.ndarray:
    """Lambert shading with hard shadows of ``points`` ``(N, 3)`` with unit ``normals``.

    Parameters
    ----------
    surfaces : SceneSurfaces
        What casts shadows.
    points, normals : (N, 3) float64
    lights : sequence of Light
        At least one.

    Returns
    -------
    (N, 3) float64
        Linear RGB radiance factor ``Σ color · E · max(0, n·l) · V`` (see the module).

    Raises
    ------
    DegenerateGeometryError
        No light, or a light of another kind.
    """
    points, normals = np.asarray(points, np.float64), np.asarray(normals, np.float64)
    lights = _checked(lights)
    t_min = surface_t_min(points)
    color = np.zeros((len(points), 3))
    for light in lights:
        if light.kind == "SUN":
            towards = np.broadcast_to(_sun_towards(light), points.shape)
            irradiance = np.full(len(points), float(light.strength))
            reach = np.full(len(points), np.inf)
        else:
            offset = np.asarray(light.vector, dtype=np.float64) - points
            distance = np.sqrt(dot3(offset.T, offset.T))
            with np.errstate(divide="ignore", invalid="ignore"):
                towards = offset / distance[:, np.newaxis]
                irradiance = float(light.strength) / (4.0 * np.pi * (distance * distance))
            reach = distance
        cosine = dot3(normals.T, towards.T)
        lit = np.flatnonzero((cosine > 0.0) & (reach > t_min))
        if not lit.size:
            continue
        free = ~scene_occluded(
            surfaces, points[lit], towards[lit], t_min[lit], np.nextafter(reach[lit], 0.0)
        )
        rows = lit[free]
        color[rows] += (cosine[rows] * irradiance[rows])[:, np.newaxis] * np.asarray(light.color)
    return color


def orthonormal_basis(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents ``(N, 3)`` completing unit ``normals`` ``(N, 3)`` to a
    right-handed orthonormal basis (Duff et al. 2017, branchless)."""
    x, y, z = normals.T
    sign = np.where(z >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + z)
    b = x * y * a
    tangent = np.column_stack((1.0 + sign * x * x * a, sign * b, -sign * x))
    bitangent = np.column_stack((b, sign + y * y * a, -y))
    return tangent, bitangent


def seed_offset(seed: int) -> int:
    """What SplitMix64 adds to each counter for ``seed``: ``(seed + 1)`` golden gammas."""
    golden = 0x9E3779B97F4A7C15
    return (int(seed) * golden + golden) % 2**64


def uniforms(keys: np.ndarray, samples: int, seed: int) -> np.ndarray:
    """``(N, samples, 2)`` numbers in ``[0, 1)``, a function of ``(seed, key, sample)`` only:
    SplitMix64's output of the counter ``2 (key · samples + sample) + j`` plus the seed."""
    keys = np.asarray(keys, dtype=np.uint64)
    counter = (
        keys[:, None, None] * np.uint64(samples)
        + np.arange(samples, dtype=np.uint64)[None, :, None]
    ) * np.uint64(2) + np.arange(2, dtype=np.uint64)
    z = counter + np.uint64(seed_offset(seed))
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z ^= z >> np.uint64(31)
    return (z >> np.uint64(11)).astype(np.float64) * 2.0**-53


def cosine_directions(normals: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``(N, S, 3)`` cosine-weighted unit directions about unit ``normals`` ``(N, 3)`` from
    uniform numbers ``u`` ``(N, S, 2)`` (Malley's method)."""
    radius, angle = np.sqrt(u[..., 0]), 2.0 * np.pi * u[..., 1]
    height = np.sqrt(np.maximum(0.0, 1.0 - u[..., 0]))
    tangent, bitangent = orthonormal_basis(normals)
    return (
        (radius * np.cos(angle))[..., np.newaxis] * tangent[:, np.newaxis]
        + (radius * np.sin(angle))[..., np.newaxis] * bitangent[:, np.newaxis]
        + height[..., np.newaxis] * normals[:, np.newaxis]
    )


def joined_spheres(surfaces: SceneSurfaces) -> SphereGroup | None:
    """Every surface of ``surfaces`` as one :class:`.surfaces.SphereGroup` in casting
    order; None when some surface is not a sphere (or there is none)."""
    groups = [group for group in surfaces.groups if len(group)]
    if not groups or not all(isinstance(group, SphereGroup) for group in groups):
        return None
    # one group (a point cloud alone) as it is: no copy of a million spheres, validated
    return groups[0] if len(groups) == 1 else SphereGroup.join(*groups)


def ambient_occlusion(
    surfaces: SceneSurfaces,
    points,
    normals,
    samples: int = 16,
    distance=np.inf,
    seed: int = 0,
    keys=None,
    bvh=None,
) -> np.ndarray:
    """The unoccluded fraction of ``samples`` cosine-weighted rays per point, in ``[0, 1]``.

    Parameters
    ----------
    surfaces : SceneSurfaces
    points, normals : (N, 3) float64
        Surface points and their unit outward normals.
    samples : int
        Occlusion rays per point, at least 1.
    distance : float
        Only surfaces closer than this occlude (``inf``: any); positive.
    seed : int
        The random numbers' seed: the same seed gives the same result.
    keys : (N,) array_like of int, optional
        Each point's key for the random numbers (default ``arange(N)``): a point keeps
        its rays whatever other points are shaded with it.
    bvh : native.SphereBVH, optional
        The native backend's BVH of ``surfaces`` already built (its spheres joined in
        casting order, as a render's caster builds it), so that a render shading its
        pixels in steps builds it once; None: built here for the call.

    Returns
    -------
    (N,) float64

    Raises
    ------
    DegenerateGeometryError
        ``samples < 1`` or ``distance <= 0`` (or NaN).
    """
    if int(samples) != samples or samples < 1:
        raise DegenerateGeometryError(
            "ambient occlusion needs at least 1 sample per point, not {samples}", samples=samples
        )
    if not distance > 0.0:
        raise DegenerateGeometryError(
            "the ambient occlusion distance is {distance}; give a positive distance",
            distance=distance,
        )
    points, normals = np.asarray(points, np.float64), np.asarray(normals, np.float64)
    keys = np.arange(len(points)) if keys is None else np.asarray(keys)
    samples = int(samples)
    spheres = joined_spheres(surfaces) if backend() == "native" and len(points) else None
    if spheres is not None:  # every step natively (cg_bvh_ambient_occlusion), same bits
        points, normals, _ = prepare_rays(points, normals)  # the occlusion rays' checks
        owned = bvh is None
        if owned:
            bvh = native.SphereBVH(spheres.centers, spheres.radii)
        try:
            return bvh.ambient_occlusion(
                points,
                normals,
                np.ascontiguousarray(keys, dtype=np.int64),
                samples,
                distance,
                seed_offset(seed),
            )
        finally:
            if owned:
                bvh.close()
    visible = np.empty(len(points))
    for start in range(0, len(points), POINTS_PER_BLOCK):
        rows = slice(start, min(start + POINTS_PER_BLOCK, len(points)))
        u = uniforms(keys[rows], samples, seed)
        directions = cosine_directions(normals[rows], u).reshape(-1, 3)
        origins = np.repeat(points[rows], samples, axis=0)
        occluded = scene_occluded(
            surfaces, origins, directions, np.repeat(surface_t_min(points[rows]), samples), distance
        )
        visible[rows] = 1.0 - occluded.reshape(-1, samples).mean(axis=1)
    return visible
