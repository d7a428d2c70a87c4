# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Rays and ray hits shared by every ray caster of the geometry core.

:class:`RayHits` is the one result type of all ray/surface kernels (spheres, ellipsoids,
quadrics): for each ray the nearest hit's parameter ``t``, the index of the surface
element that was hit, the hit point and the unit outward normal. :func:`prepare_rays`
and :func:`prepare_interval` normalise the input once, the same way for every kernel.

A ray is ``X(t) = origin + t * direction``; ``t`` is measured in units of the direction
as given (a non-unit direction is allowed, a zero-length one is an error).

:class:`SphereRoots` is the classification of a whole line against one surface element
(miss, tangent or secant), the same record for spheres, ellipsoids and quadrics.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import native
from ._arrays import as_float_array, real_array, require_finite
from .backend import backend
from .errors import DegenerateGeometryError, NonFiniteInputError
from .tolerances import LARGEST_MAGNITUDE, is_zero_length, largest_magnitude, too_large

# Ray/element pairs evaluated at once by the numpy kernels (bounds their temporary
# memory to a few tens of MB).
PAIRS_PER_BLOCK = 1 << 16
# A discriminant within this many rounding errors of its own scale counts as zero: the
# line is tangent (the scale is r (r + |o - C|) for a sphere, β² + |a c| for a quadric).
TANGENT_TOLERANCE = 16.0 * np.finfo(np.float64).eps


class SphereRoots(NamedTuple):
    """The classification of a line against a sphere (or another quadric surface).

    ``kind`` is ``"miss"`` (Δ < 0, ``t == ()``), ``"tangent"`` (Δ = 0 within
    :data:`TANGENT_TOLERANCE`, one root) or ``"secant"`` (Δ > 0, two roots ascending;
    one in the linear case of a quadric). ``t`` holds the real roots of the whole line,
    negative ones included, in units of the direction as given.
    """

    kind: str
    t: tuple[float, ...]


@dataclass(frozen=True, eq=False)
class RayHits:
    """Nearest hits of N rays.

    For a single ray (``(3,)`` input) the kernels return the fields without the leading
    axis: ``t`` and ``index`` are scalars, ``point`` and ``normal`` have shape ``(3,)``.

    Attributes
    ----------
    t : numpy.ndarray, shape (N,)
        The ray parameter of the hit, float64; ``inf`` where the ray misses.
    index : numpy.ndarray of int64, shape (N,)
        The index of the element hit; ``-1`` where the ray misses.
    point : numpy.ndarray, shape (N, 3)
        ``origin + t * direction``; NaN where the ray misses.
    normal : numpy.ndarray, shape (N, 3)
        The unit outward surface normal; NaN where the ray misses.
    """

    t: np.ndarray
    index: np.ndarray
    point: np.ndarray
    normal: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        """``(N,)`` bool: whether each ray hit something."""
        return np.asarray(self.index) >= 0

    @classmethod
    def miss(cls, count: int) -> "RayHits":
        """The result of ``count`` rays that all miss."""
        return cls(
            t=np.full(count, np.inf),
            index=np.full(count, -1, dtype=np.int64),
            point=np.full((count, 3), np.nan),
            normal=np.full((count, 3), np.nan),
        )

    def single(self) -> "RayHits":
        """The first ray's hit without the leading axis (for single-ray input)."""
        return type(self)(**{name: value[0] for name, value in vars(self).items()})


def nearest_in_blocks(ray_count: int, element_count: int, pair_t, pairs_per_block: int):
    """Each ray's nearest element by brute force over blocks of rays × elements.

    Parameters
    ----------
    ray_count, element_count : int
        The numbers of rays (N) and elements (K).
    pair_t : callable
        ``pair_t(rays, elements)`` gets two slices and returns the ``(rays, elements)``
        array of each pair's hit ``t`` (``inf`` where there is none).
    pairs_per_block : int
        At most this many pairs per block, which bounds memory.

    Returns
    -------
    t : numpy.ndarray, shape (N,)
        The nearest hit's ``t`` per ray, ``inf`` on a miss.
    index : numpy.ndarray of int64, shape (N,)
        The element hit, ``-1`` on a miss; the lowest index among elements hit at the same
        ``t``.
    """
    best_t = np.full(ray_count, np.inf)
    best_index = np.full(ray_count, -1, dtype=np.int64)
    if ray_count == 0 or element_count == 0:
        return best_t, best_index
    element_block = min(element_count, pairs_per_block)
    ray_block = max(1, pairs_per_block // element_block)
    for ray_start in range(0, ray_count, ray_block):
        rays = slice(ray_start, ray_start + ray_block)
        for element_start in range(0, element_count, element_block):
            t = pair_t(rays, slice(element_start, element_start + element_block))
            column = np.argmin(t, axis=1)
            block_t = np.take_along_axis(t, column[:, np.newaxis], axis=1)[:, 0]
            closer = block_t < best_t[rays]
            best_t[rays] = np.where(closer, block_t, best_t[rays])
            best_index[rays] = np.where(closer, column + element_start, best_index[rays])
    return best_t, best_index


def prepare_rays(origins, directions, threads: int = 1) -> tuple[np.ndarray, np.ndarray, bool]:
    """Normalise ray input: ``(origins, directions, single)``.

    Parameters
    ----------
    origins, directions : array_like, shape (3,) or (N, 3)
        Broadcast against each other (one origin with many directions and the reverse).
    threads : int
        Threads of the native backend's scan of large arrays (checked already); the
        checks decide the same on any count.

    Returns
    -------
    origins, directions : numpy.ndarray, shape (N, 3)
        C-contiguous float64.
    single : bool
        Whether both inputs were a single ray.

    Raises
    ------
    NonFiniteInputError
        On NaN or infinity.
    DegenerateGeometryError
        On a direction of zero length (at most :data:`.tolerances.ZERO_LENGTH`, so its
        squared length never underflows).
    NonFiniteInputError
        Also on a value beyond :data:`.tolerances.LARGEST_MAGNITUDE` (1e75).
    ValueError
        On shapes that do not broadcast.
    """
    origins, single_origin = as_float_array(origins, "ray origin", check_finite=False)
    directions, single_direction = as_float_array(directions, "ray direction", check_finite=False)
    # one scan of each array decides both checks: its largest magnitude is NaN or
    # infinite exactly where it holds such a value (the errors come in the same order);
    # on the native backend that one pass also gives the shortest squared row
    named = ((origins, "ray origin"), (directions, "ray direction"))
    native_backend = backend() == "native"
    scans = [native.rows_scan(array, threads) if native_backend else None for array, _ in named]
    largest = [
        largest_magnitude(array) if scan is None else scan[0]
        for (array, _), scan in zip(named, scans, strict=True)
    ]
    for (array, name), value in zip(named, largest, strict=True):
        if not np.isfinite(value):
            require_finite(array, name)
    for (array, name), value in zip(named, largest, strict=True):
        if value > LARGEST_MAGNITUDE:
            require_magnitudes(array, name)
    # sqrt is monotonic, so the shortest direction decides
    shortest = _shortest_squared(directions) if scans[1] is None else scans[1][1]
    if is_zero_length(np.sqrt(shortest)):
        raise DegenerateGeometryError(
            "ray direction has zero length (1e-06 or less); give a non-zero vector"
        )
    try:
        origins, directions = np.broadcast_arrays(origins, directions)
    except ValueError:
        raise ValueError(
            f"{len(origins)} ray origins do not match {len(directions)} ray directions"
        ) from None
    return (
        np.ascontiguousarray(origins),
        np.ascontiguousarray(directions),
        single_origin and single_direction,
    )


def _shortest_squared(directions: np.ndarray) -> float:
    """The smallest squared length of the rows of ``directions`` (inf for none)."""
    with np.errstate(under="ignore"):
        squared = np.einsum("ij,ij->i", directions, directions)
    return float(np.min(squared, initial=np.inf))


def require_magnitudes(array: np.ndarray, name: str) -> None:
    """Raise :class:`NonFiniteInputError` when a value of ``array`` is beyond
    :data:`.tolerances.LARGEST_MAGNITUDE` (1e75), where the solvers' products overflow."""
    if too_large(array):
        raise NonFiniteInputError(
            "{name} has a value of magnitude {value:.3g}, beyond 1e75, the largest the ray "
            "solvers square without overflow; scale the scene down",
            name=name,
            value=largest_magnitude(array),
        )


def prepare_interval(t_min, t_max, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Broadcast the accepted ray interval ``t_min <= t <= t_max`` to one bound per ray.

    An empty interval (``t_min > t_max``) is allowed: that ray hits nothing.

    Parameters
    ----------
    t_min, t_max : float or array_like, shape (count,)
        A scalar or one value per ray; infinities are allowed (``t_max=inf`` is the usual
        open end).
    count : int
        The number of rays.

    Returns
    -------
    t_min, t_max : numpy.ndarray, shape (count,)
        C-contiguous float64.

    Raises
    ------
    NonFiniteInputError
        On NaN.
    ValueError
        On a bound that is neither a scalar nor one value per ray.
    """
    bounds = []
    for value, name in ((t_min, "t_min"), (t_max, "t_max")):
        array = real_array(value, name)
        if np.any(np.isnan(array)):
            raise NonFiniteInputError("{name} is NaN; give a number or infinity", name=name)
        try:
            bounds.append(np.ascontiguousarray(np.broadcast_to(array, (count,))))
        except ValueError:
            raise ValueError(
                f"{name} must be a scalar or have one value per ray ({count}), "
                f"not shape {array.shape}"
            ) from None
    return bounds[0], bounds[1]
