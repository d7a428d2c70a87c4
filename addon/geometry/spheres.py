"""Exact ray / sphere intersection (the seed's chapter 1, a replacement for Embree's
``rtcIntersect`` on analytic spheres).

A ray ``X(t) = o + t d`` meets the sphere ``|X - C|² = r²`` where
``a t² - 2 b' t + c = 0`` with ``f = o - C``, ``a = d·d``, ``b' = -f·d`` and
``c = f·f - r²`` (the seed's ``b`` is ``-2 b'``; its root formula has a typo, see the
seed's errata). The roots are computed the numerically careful way of Haines, Günther
and Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection", Ray Tracing
Gems (2019), ch. 7:

- the discriminant as ``Δ = r² - |f + (b'/a) d|²`` (the squared distance from the
  centre to the line, subtracted from ``r²``), which keeps ``r`` for spheres that are
  small and far away, where ``b'² - a c`` loses it to cancellation;
- the roots through ``q = b' + sign(b') sqrt(a Δ)``: ``t = c/q`` and ``t = q/a``, which
  avoids the cancellation of ``b' - sqrt(a Δ)`` for hits close to the ray origin.

This module adds one more step to the chapter: ``c = f·f - r²`` itself cancels when the
origin lies close to a large sphere, so it is evaluated with error-free transformations
(Dekker's exact product, Knuth's two-sum; Ogita, Rump and Oishi, "Accurate sum and dot
product", SIAM J. Sci. Comput. 2005) as if in twice the working precision, ``f``
included. The near root ``c/q`` is then accurate to a few ulps of itself.

Everything else is float64 and backward stable: the hit is the exact hit of inputs
perturbed by a few ulps of ``|o - C|``. Grazing rays are ill-conditioned by nature (the
root moves with the square root of a perturbation); a ray counts as a hit when the
computed ``Δ >= 0``, the same rule as Embree's ``|perp|² <= r²``.

Structure, for the acceleration structures that build on it: :func:`intersect_rays_spheres`
validates, then calls :func:`_nearest_hits_brute_force` (every ray against every sphere,
chunked to bound memory) and :func:`_hits_from_nearest`. The arithmetic of one
ray/sphere pair lives in :func:`_pair_hit_t` alone, so a BVH that tests candidate pairs
with it (or runs the brute-force kernel on a leaf) gets bit-identical ``t``; ties between
spheres at the same ``t`` go to the lowest sphere index.
"""

from typing import NamedTuple

import numpy as np

from ._arrays import as_float_array, as_float_vector
from .errors import DegenerateGeometryError
from .rays import RayHits, nearest_in_blocks, prepare_interval, prepare_rays

# Tangency tolerance of sphere_roots: |Δ| <= TANGENT_TOLERANCE * r * (r + |f|) counts as
# Δ = 0. It bounds the rounding error of the computed Δ (a few ulps of r² from the
# subtraction, plus the perpendicular vector's error of a few ulps of |f| times 2r).
TANGENT_TOLERANCE = 16.0 * np.finfo(np.float64).eps

# Ray/sphere pairs evaluated at once by the brute-force kernel (bounds temporary memory
# to a few tens of MB).
PAIRS_PER_CHUNK = 1 << 16

_SPLITTER = 134217729.0  # 2**27 + 1: Dekker's splitting constant for float64


class SphereRoots(NamedTuple):
    """The seed's classification of a line against a sphere.

    ``kind`` is ``"miss"`` (Δ < 0, ``t == ()``), ``"tangent"`` (Δ = 0 within
    :data:`TANGENT_TOLERANCE`, one root) or ``"secant"`` (Δ > 0, two roots ascending).
    ``t`` holds the real roots of the whole line, negative ones included, in units of
    the direction as given.
    """

    kind: str
    t: tuple[float, ...]


def _two_sum(a, b):
    """``a + b`` as ``(sum, error)`` exactly (Knuth's TwoSum)."""
    total = a + b
    b_virtual = total - a
    error = (a - (total - b_virtual)) + (b - b_virtual)
    return total, error


def _two_square(a):
    """``a * a`` as ``(product, error)`` exactly (Dekker's TwoProduct with a split)."""
    product = a * a
    scaled = _SPLITTER * a
    high = scaled - (scaled - a)
    low = a - high
    error = ((high * high - product) + 2.0 * high * low) + low * low
    return product, error


def _dot(u, v):
    """``u·v`` of component triples, summed in a fixed order (bit-reproducible)."""
    return (u[0] * v[0] + u[1] * v[1]) + u[2] * v[2]


def _offset_and_c(origins, centers, radii):
    """``f = o - C`` (rounded, as components) and ``c = |o - C|² - r²`` to a few ulps of ``c``.

    The exact difference ``o - C`` is ``high + low`` per component; the squares of the
    highs and ``r²`` are split into exact products and summed with compensation
    (Ogita-Rump-Oishi Sum2); the terms of ``2 high low + low²`` are below rounding of
    the result and are added plainly.
    """
    high, squares, errors = [], [], []
    for axis in range(3):
        h, h_low = _two_sum(origins[..., axis], -centers[..., axis])
        square, error = _two_square(h)
        high.append(h)
        squares.append(square)
        errors.append(error + (2.0 * h + h_low) * h_low)
    r_square, r_error = _two_square(radii)
    total, error_0 = _two_sum(squares[0], squares[1])
    total, error_1 = _two_sum(total, squares[2])
    total, error_2 = _two_sum(total, -r_square)
    corrections = ((error_0 + error_1) + (error_2 - r_error)) + (
        (errors[0] + errors[1]) + errors[2]
    )
    return high, total + corrections


def _roots(origins, directions, centers, radii, offset=None):
    """``(Δ, t_near, t_far)`` of each ray/sphere pair; the inputs broadcast elementwise.

    ``origins``/``directions``/``centers`` end in an axis of 3, ``radii`` does not.
    ``offset`` is ``_offset_and_c(origins, centers, radii)`` when the caller has it
    already (rays sharing an origin need it once per sphere); it replaces the first two.
    ``t_near <= t_far`` are meaningful where ``Δ >= 0``; ``Δ`` has the sign of the
    textbook discriminant (it is that discriminant divided by ``4 a``). Written per
    component with fixed summation order, so a pair gives the same bits whatever the
    shape of the arrays it is evaluated in.
    """
    f, c = _offset_and_c(origins, centers, radii) if offset is None else offset
    d = [directions[..., axis] for axis in range(3)]
    a = _dot(d, d)
    b = -_dot(f, d)
    ratio = b / a
    perpendicular = [f[axis] + ratio * d[axis] for axis in range(3)]
    delta = radii * radii - _dot(perpendicular, perpendicular)
    q = b + np.copysign(np.sqrt(np.maximum(a * delta, 0.0)), b)
    t_q = q / a
    t_c = np.divide(c, q, out=np.array(t_q, copy=True), where=q != 0.0)
    return delta, np.minimum(t_q, t_c), np.maximum(t_q, t_c)


def _pair_hit_t(origins, directions, centers, radii, t_min, t_max, offset=None):
    """The nearest ``t`` with ``t_min <= t <= t_max`` per ray/sphere pair, ``inf`` if none.

    Elementwise over broadcast pairs; the single source of per-pair arithmetic
    (``offset`` as in :func:`_roots`).
    """
    delta, t_near, t_far = _roots(origins, directions, centers, radii, offset)
    real = delta >= 0.0
    near_ok = real & (t_near >= t_min) & (t_near <= t_max)
    far_ok = real & (t_far >= t_min) & (t_far <= t_max)
    return np.where(near_ok, t_near, np.where(far_ok, t_far, np.inf))


def _nearest_hits_brute_force(origins, directions, centers, radii, t_min, t_max):
    """Every ray against every sphere: ``(t, index)`` of each ray's nearest hit.

    Inputs are validated arrays: ``(N, 3)`` origins and directions, ``(M, 3)`` centres,
    ``(M,)`` radii, ``(N,)`` interval bounds. Returns ``t`` ``(N,)`` (``inf`` on a miss)
    and ``index`` ``(N,)`` int64 into the spheres (``-1`` on a miss; the lowest index
    among spheres hit at the same ``t``). Works in blocks of rays × spheres of at most
    :data:`PAIRS_PER_CHUNK` pairs.
    """

    def pair_t(rays, spheres):
        return _pair_hit_t(
            origins[rays, np.newaxis],
            directions[rays, np.newaxis],
            centers[np.newaxis, spheres],
            radii[np.newaxis, spheres],
            t_min[rays, np.newaxis],
            t_max[rays, np.newaxis],
        )

    return nearest_in_blocks(len(origins), len(centers), pair_t, PAIRS_PER_CHUNK)


def _hits_from_nearest(origins, directions, centers, radii, t, index) -> RayHits:
    """The :class:`RayHits` of the chosen ``(t, index)`` per ray: points and unit normals.

    ``t`` and ``index`` become the result's own arrays (``inf``/``-1`` on a miss, as the
    search leaves them). Points and normals are computed for the rays that hit only, per
    component, in blocks of :data:`PAIRS_PER_CHUNK` rays that stay in the CPU cache; the
    normal is ``(f + t d) / |f + t d|`` with ``f = o - C`` carried exactly as
    ``high + low`` (the same sums, so the same bits, as on whole ``(N, 3)`` arrays).
    """
    count = len(origins)
    point, normal = np.empty((count, 3)), np.empty((count, 3))
    for start in range(0, count, PAIRS_PER_CHUNK):
        block = slice(start, min(start + PAIRS_PER_CHUNK, count))
        block_point, block_normal = point[block], normal[block]
        block_index = index[block]
        rows = np.flatnonzero(block_index >= 0)
        if rows.size < len(block_index):
            block_point.fill(np.nan)
            block_normal.fill(np.nan)
        if not rows.size:
            continue
        hit_t = t[block][rows]
        o = np.take(origins[block], rows, axis=0).T
        d = np.take(directions[block], rows, axis=0).T
        c = np.take(centers, block_index[rows], axis=0).T
        point_axes, outward = np.empty((3, rows.size)), np.empty((3, rows.size))
        for axis in range(3):
            step = hit_t * d[axis]
            high, low = _two_sum(o[axis], -c[axis])
            np.add(o[axis], step, out=point_axes[axis])
            np.add(high, step, out=outward[axis])
            outward[axis] += low
        length = np.sqrt(_dot(outward, outward))
        outward /= length
        block_point[rows] = point_axes.T
        block_normal[rows] = outward.T
    return RayHits(t=t, index=index, point=point, normal=normal)


def prepare_spheres(centers, radii) -> tuple[np.ndarray, np.ndarray]:
    """Validate spheres: ``(M, 3)`` float64 centres and ``(M,)`` radii, broadcast.

    Raises :class:`NonFiniteInputError` on NaN or infinity and
    :class:`DegenerateGeometryError` on a zero or negative radius.
    """
    centers, _ = as_float_array(centers, "sphere centre")
    radii, _ = as_float_vector(radii, "sphere radius")
    bad = np.flatnonzero(radii <= 0.0)
    if bad.size:
        raise DegenerateGeometryError(
            "sphere {index} has radius {radius}; the radius must be greater than zero",
            index=int(bad[0]),
            radius=float(radii[bad[0]]),
        )
    try:
        centers, radii = np.broadcast_arrays(centers, radii[:, np.newaxis])
    except ValueError:
        raise ValueError(f"{len(centers)} sphere centres do not match {len(radii)} radii") from None
    return np.ascontiguousarray(centers), np.ascontiguousarray(radii[:, 0])


def intersect_rays_spheres(origins, directions, centers, radii, t_min=0.0, t_max=np.inf) -> RayHits:
    """Nearest hit of each ray among the spheres, with ``t_min <= t <= t_max``.

    Args:
        origins, directions: ``(3,)`` or ``(N, 3)``, broadcast against each other.
            Directions need not be unit length; ``t`` is in units of the direction.
        centers, radii: ``(3,)``/scalar (one sphere) or ``(M, 3)``/``(M,)``.
        t_min, t_max: the accepted interval, both ends inclusive (Embree's
            ``tnear``/``tfar``); scalars or ``(N,)``.

    Returns:
        :class:`RayHits` (``index`` into the spheres). A ray starting inside a sphere
        hits its far side; the normal is the unit outward normal there as well. For a
        single ray the fields drop the leading axis.

    Raises:
        DegenerateGeometryError: a zero-length direction or a radius ``<= 0``.
        NonFiniteInputError: NaN or infinity in rays or spheres, NaN in the interval.
    """
    origins, directions, single = prepare_rays(origins, directions)
    centers, radii = prepare_spheres(centers, radii)
    t_min, t_max = prepare_interval(t_min, t_max, len(origins))
    hits = _intersect_prepared(origins, directions, centers, radii, t_min, t_max)
    return hits.single() if single else hits


def _intersect_prepared(origins, directions, centers, radii, t_min, t_max) -> RayHits:
    """:func:`intersect_rays_spheres` of inputs validated already (``(N, 3)`` rays,
    ``(N,)`` bounds, spheres from :func:`prepare_spheres`)."""
    from .accel import nearest_sphere_hits  # builds on this module: brute force when small

    t, index = nearest_sphere_hits(origins, directions, centers, radii, t_min, t_max)
    return _hits_from_nearest(origins, directions, centers, radii, t, index)


def sphere_roots(origin, direction, center, radius) -> SphereRoots:
    """The seed's classification of the line ``origin + t direction`` against a sphere.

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
        float(value[0]) for value in _roots(origins, directions, centers, radii)
    )
    r, offset = float(radii[0]), float(np.linalg.norm(origins[0] - centers[0]))
    if abs(delta) <= TANGENT_TOLERANCE * r * (r + offset):
        foot = -float(np.dot(origins[0] - centers[0], directions[0]))
        return SphereRoots("tangent", (foot / float(np.dot(directions[0], directions[0])),))
    if delta < 0.0:
        return SphereRoots("miss", ())
    return SphereRoots("secant", (t_near, t_far))
