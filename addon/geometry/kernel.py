# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The exact ray/sphere pair arithmetic shared by every sphere ray caster of the core.

A ray ``X(t) = o + t d`` meets the sphere ``|X - C|² = r²`` where
``a t² - 2 b' t + c = 0`` with ``f = o - C``, ``a = d·d``, ``b' = -f·d`` and
``c = f·f - r²`` (the textbook form writes ``b = -2 b'``). The roots are computed the
numerically careful way of Haines, Günther and Akenine-Möller, "Precision Improvements
for Ray/Sphere Intersection", Ray Tracing Gems (2019), ch. 7:

- the discriminant as ``Δ = r² - |f + (b'/a) d|²`` (the squared distance from the
  centre to the line, subtracted from ``r²``), which keeps ``r`` for spheres that are
  small and far away, where ``b'² - a c`` loses it to cancellation;
- the roots through ``q = b' + sign(b') sqrt(a Δ)``: ``t = c/q`` and ``t = q/a``, which
  avoids the cancellation of ``b' - sqrt(a Δ)`` for hits close to the ray origin.

One more step: ``c = f·f - r²`` itself cancels when the origin lies close to a large
sphere, so it is evaluated with error-free transformations (Dekker's exact product,
Knuth's two-sum; Ogita, Rump and Oishi, "Accurate sum and dot product", SIAM J. Sci.
Comput. 2005) as if in twice the working precision, ``f`` included. The near root
``c/q`` is then accurate to a few ulps of itself.

Every function here is elementwise over broadcast arrays and written per component with
a fixed summation order, so a ray/sphere pair gives the same bits whatever the shape of
the arrays it is evaluated in: :func:`pair_hit_t` is the single source of per-pair
arithmetic for the brute-force kernel (:func:`nearest_hits_brute_force`), the numpy
acceleration structures of :mod:`.accel` and the ellipsoids of :mod:`.surfaces`; the
compiled backend (``native/``) repeats the same float64 operations in the same order.
Ties between spheres at the same ``t`` go to the lowest sphere index.
"""

import numpy as np

from .rays import PAIRS_PER_BLOCK, RayHits, nearest_in_blocks

_SPLITTER = 134217729.0  # 2**27 + 1: Dekker's splitting constant for float64


def two_sum(a, b):
    """``a + b`` as ``(sum, error)`` exactly (Knuth's TwoSum), elementwise."""
    total = a + b
    b_virtual = total - a
    error = (a - (total - b_virtual)) + (b - b_virtual)
    return total, error


def two_square(a):
    """``a * a`` as ``(product, error)`` exactly (Dekker's TwoProduct with a split)."""
    product = a * a
    scaled = _SPLITTER * a
    high = scaled - (scaled - a)
    low = a - high
    error = ((high * high - product) + 2.0 * high * low) + low * low
    return product, error


def dot3(u, v):
    """``u·v`` of component triples, summed in a fixed order (bit-reproducible)."""
    return (u[0] * v[0] + u[1] * v[1]) + u[2] * v[2]


def offset_and_c(origins, centers, radii):
    """``f = o - C`` (rounded, as components) and ``c = |o - C|² - r²`` to a few ulps of ``c``.

    Parameters
    ----------
    origins, centers : (..., 3) float64, broadcast against each other
    radii : (...) float64

    Returns
    -------
    f : list of three (...) arrays, the rounded components of ``o - C``
    c : (...) float64

    The exact difference ``o - C`` is ``high + low`` per component; the squares of the
    highs and ``r²`` are split into exact products and summed with compensation
    (Ogita-Rump-Oishi Sum2); the terms of ``2 high low + low²`` are below rounding of
    the result and are added plainly.
    """
    high, squares, errors = [], [], []
    for axis in range(3):
        h, h_low = two_sum(origins[..., axis], -centers[..., axis])
        square, error = two_square(h)
        high.append(h)
        squares.append(square)
        errors.append(error + (2.0 * h + h_low) * h_low)
    r_square, r_error = two_square(radii)
    total, error_0 = two_sum(squares[0], squares[1])
    total, error_1 = two_sum(total, squares[2])
    total, error_2 = two_sum(total, -r_square)
    corrections = ((error_0 + error_1) + (error_2 - r_error)) + (
        (errors[0] + errors[1]) + errors[2]
    )
    return high, total + corrections


def pair_roots(origins, directions, centers, radii, offset=None):
    """``(Δ, t_near, t_far)`` of each ray/sphere pair; the inputs broadcast elementwise.

    Parameters
    ----------
    origins, directions, centers : (..., 3) float64
    radii : (...) float64
    offset : tuple, optional
        ``offset_and_c(origins, centers, radii)`` when the caller has it already (rays
        sharing an origin need it once per sphere); it replaces ``origins`` and
        ``centers`` then.

    Returns
    -------
    delta, t_near, t_far : (...) float64
        ``t_near <= t_far`` are meaningful where ``Δ >= 0``; ``Δ`` has the sign of the
        textbook discriminant (it is that discriminant divided by ``4 a``).
    """
    f, c = offset_and_c(origins, centers, radii) if offset is None else offset
    d = [directions[..., axis] for axis in range(3)]
    a = dot3(d, d)
    b = -dot3(f, d)
    ratio = b / a
    perpendicular = [f[axis] + ratio * d[axis] for axis in range(3)]
    delta = radii * radii - dot3(perpendicular, perpendicular)
    q = b + np.copysign(np.sqrt(np.maximum(a * delta, 0.0)), b)
    t_q = q / a
    with np.errstate(over="ignore"):  # a root beyond the float64 range is inf: no hit
        t_c = np.divide(c, q, out=np.array(t_q, copy=True), where=q != 0.0)
    return delta, np.minimum(t_q, t_c), np.maximum(t_q, t_c)


def pair_hit_t(origins, directions, centers, radii, t_min, t_max, offset=None):
    """The nearest ``t`` with ``t_min <= t <= t_max`` per ray/sphere pair, ``inf`` if none.

    Elementwise over broadcast pairs (shapes and ``offset`` as in :func:`pair_roots`;
    ``t_min``, ``t_max`` broadcast too). Returns a float64 array of the broadcast shape.
    """
    delta, t_near, t_far = pair_roots(origins, directions, centers, radii, offset)
    real = delta >= 0.0
    near_ok = real & (t_near >= t_min) & (t_near <= t_max)
    far_ok = real & (t_far >= t_min) & (t_far <= t_max)
    return np.where(near_ok, t_near, np.where(far_ok, t_far, np.inf))


def nearest_hits_brute_force(origins, directions, centers, radii, t_min, t_max):
    """Every ray against every sphere: ``(t, index)`` of each ray's nearest hit.

    Parameters
    ----------
    origins, directions : (N, 3) float64, validated
    centers : (M, 3) float64
    radii : (M,) float64
    t_min, t_max : (N,) float64

    Returns
    -------
    t : (N,) float64, ``inf`` on a miss
    index : (N,) int64 into the spheres, ``-1`` on a miss; the lowest index among
        spheres hit at the same ``t``

    Works in blocks of rays × spheres of at most :data:`PAIRS_PER_BLOCK` pairs.
    """

    def pair_t(rays, spheres):
        return pair_hit_t(
            origins[rays, np.newaxis],
            directions[rays, np.newaxis],
            centers[np.newaxis, spheres],
            radii[np.newaxis, spheres],
            t_min[rays, np.newaxis],
            t_max[rays, np.newaxis],
        )

    return nearest_in_blocks(len(origins), len(centers), pair_t, PAIRS_PER_BLOCK)


def hits_from_nearest(origins, directions, centers, t, index) -> RayHits:
    """The :class:`RayHits` of the chosen ``(t, index)`` per ray: points and unit normals.

    Parameters
    ----------
    origins, directions : (N, 3) float64
    centers : (M, 3) float64
    t : (N,) float64 and index : (N,) int64, as :func:`nearest_hits_brute_force` leaves
        them; they become the result's own arrays

    Points and normals are computed for the rays that hit only, per component, in blocks
    of :data:`PAIRS_PER_BLOCK` rays that stay in the CPU cache; the point is
    ``o + t d`` and the normal ``(f + t d) / |f + t d|`` with ``f = o - C`` carried
    exactly as ``high + low`` (the same sums, so the same bits, as on whole arrays).
    """
    count = len(origins)
    point, normal = np.empty((count, 3)), np.empty((count, 3))
    for start in range(0, count, PAIRS_PER_BLOCK):
        block = slice(start, min(start + PAIRS_PER_BLOCK, count))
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
            high, low = two_sum(o[axis], -c[axis])
            np.add(o[axis], step, out=point_axes[axis])
            np.add(high, step, out=outward[axis])
            outward[axis] += low
        length = np.sqrt(dot3(outward, outward))
        outward /= length
        block_point[rows] = point_axes.T
        block_normal[rows] = outward.T
    return RayHits(t=t, index=index, point=point, normal=normal)
