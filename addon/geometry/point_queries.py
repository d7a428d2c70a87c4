# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Point queries on analytic surfaces: the closest point, the signed distance, inside.

For each query point ``p`` and the surfaces of a :class:`.surfaces.SceneSurfaces`
(spheres, point-cloud points, ellipsoids, and quadrics of every canonical shape),
:func:`closest_points` finds the *nearest surface* (the smallest unsigned distance
from ``p`` to the surface itself, not to the solid; ties go to the earlier group, then
to the lowest index, as the rays' ties do) and gives, as a :class:`PointQuery`:

- ``distance``: the distance to that surface, negative when ``p`` lies inside it;
- ``point`` and ``normal``: the closest point on it and the unit outward normal there;
- ``group``, ``index``, ``owner``, ``element``: where that surface is (as
  :class:`.surfaces.SceneHits` names a hit);
- ``inside``: how many closed surfaces (all of them, not only the nearest) hold ``p``
  strictly inside.

How each distance is computed, and how exact it is:

- Spheres (and point-cloud points, which are spheres): ``|p - C| - r`` as
  ``c / (|f| + r)`` with ``f = p - C`` and ``c = |p - C|² - r²`` evaluated in twice the
  working precision (:func:`.kernel.offset_and_c`, the ray kernel's arithmetic), so no
  digit is lost to cancellation near the surface: a few ulps of the distance itself.
  ``p`` is inside when ``c < 0``. At the centre every surface point is nearest; the
  answer is the one along +Z.
- Ellipsoids: the world ellipsoid ``T + A S²`` (``S²`` the unit sphere) has semi-axes
  the singular values of ``A`` along its left singular vectors. ``p`` is mapped into that
  frame, reflected into the first octant, and the closest point found as Eberly does
  ("Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid", Geometric
  Tools, 2013): the one root of a monotone function of one variable, bracketed and
  bisected until the bracket's midpoint is one of its ends, so it is the root to the
  last bit of its own evaluation; points on an axis or in a coordinate plane (the centre
  included) take Eberly's lower-dimensional branches, which are exact there. The
  distance is ``|y - x| = s |y_i / (s + r_i)|``, free of the cancellation of ``y - x``.
  Far from the surface it is within a few ulps of the exact distance; within about
  ``1e-8`` semi-axes of the surface the evaluation of the root's function (whose terms
  are rounded once) bounds the error to a few ulps of the semi-axes instead.

- Cylinders, cones, paraboloids and hyperboloids of revolution (quadrics kept circular
  by a similarity transform; the first three clipped or not): in their frames. The
  cylinder and the cone have closed forms. A cylinder's radial distance is
  ``(u² + v² - R²) / (√(u² + v²) + R)``; a cone's distance to its generator
  ``(u² + v² - (a w)²) / ((√(u² + v²) + a |w|) √(1 + a²))``; both numerators in twice
  the working precision. The paraboloid's nearest point is the one sign change of a
  cubic, bracketed and bisected (:func:`paraboloid_pairs`); a hyperboloid's the one root
  of a monotone function in the point's quadrant (:func:`_hyperbola`), bracketed and
  bisected; both exact to a few ulps of the coordinates. Beyond the clip range the nearest point is on a rim (or the cone's apex).
  Open surfaces: the distance is never negative, no point is inside. Every pair is
  tested, in numpy on both backends (quadric Empties are few).

Elliptic quadrics (radii that differ, uneven scale or shear), general quadric forms and
clipped spheres, ellipsoids and hyperboloids are not handled: :func:`closest_points`
raises :class:`UnsupportedSurfaceError` saying which.

Backends: the native library (:mod:`.native`) walks the rays' 4-wide BVH over the
spheres, nearest box first, and prunes every box farther than the nearest surface
found (branch and bound); ellipsoids are tried one by one behind the bound
``max(|p - T| - e_max, e_min - |p - T|)``. The numpy backend tests every pair in blocks,
behind a cheap prefilter. Both evaluate each pair with the same float64 operations in
the same order, and the answer (the minimum with its tie rule) does not depend on the
search order, so both give the same bits.
"""

from dataclasses import dataclass

import numpy as np

from . import native
from ._arrays import as_float_array
from .backend import backend
from .errors import GeometryError, InsufficientInputError
from .kernel import offset_and_c, two_square, two_sum
from .quadrics import QuadricGroup
from .rays import PAIRS_PER_BLOCK, require_magnitudes
from .surfaces import SCALED_ROTATION_TOLERANCE, EllipsoidGroup, SceneSurfaces, SphereGroup

# The prefilter's slack: the plain |p - C| - r is within 4 ε (|p - C| + r) of the exact
# distance; pairs are kept while their plain distance is within this relative slack of
# the best plain one (many times that rounding).
PREFILTER_SLACK = 1e-12
# The bisection's longest run: the bracket of a double halves to adjacent doubles within
# 53 - (-1021) steps (Eberly's bound); it ends far sooner in practice.
MAX_BISECTIONS = 1074
# The closest point of a sphere's centre (every surface point is as close): along +Z.
CENTRE_DIRECTION = (0.0, 0.0, 1.0)
# Doubles per ellipsoid in the native layout: world -> local rotation (row-major 3x3),
# centre T, semi-axes e0 >= e1 >= e2.
ELLIPSOID_DOUBLES = 15

# Newton steps that polish the bisected root (the first lands within rounding of the
# exact problem's root, the second settles its last bit).
NEWTON_STEPS = 2

_SPLITTER = 134217729.0  # 2**27 + 1: Dekker's splitting constant
_NO_INDEX = np.iinfo(np.int64).max


class UnsupportedSurfaceError(GeometryError):
    """A surface the point queries do not handle (an elliptic or general quadric, a
    clipped sphere, ellipsoid or hyperboloid)."""


@dataclass(frozen=True, eq=False)
class PointQuery:
    """The nearest surface of each query point (see the module docstring).

    ``distance`` ``(N,)`` (signed: negative inside the nearest surface), ``point`` and
    ``normal`` ``(N, 3)``, ``group``, ``index``, ``owner``, ``element`` and ``inside``
    ``(N,)`` int64. For a single point the fields drop the leading axis.
    """

    distance: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    group: np.ndarray
    index: np.ndarray
    owner: np.ndarray
    element: np.ndarray
    inside: np.ndarray

    def single(self) -> "PointQuery":
        """The same query with the leading axis of every field dropped (one point)."""
        return PointQuery(**{name: value[0] for name, value in vars(self).items()})


@dataclass(frozen=True, eq=False)
class _Nearest:
    """One group's nearest element per point: signed ``distance``, ``point``, ``normal``,
    ``index`` into the group and the ``inside`` count."""

    distance: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    index: np.ndarray
    inside: np.ndarray


# --- spheres -------------------------------------------------------------------------


def sphere_pairs(points, centers, radii):
    """Signed distance, closest point and outward normal of point/sphere pairs.

    Parameters
    ----------
    points, centers : (..., 3) float64, broadcast against each other
    radii : (...) float64

    Returns
    -------
    distance : (...) float64, ``|p - C| - r`` to a few ulps (negative inside)
    point, normal : lists of three (...) arrays, the closest point's and the unit outward
        normal's components (along +Z at the centre)
    inside : (...) bool, ``|p - C|² < r²`` decided exactly

    Every value is computed elementwise in a fixed order (the native library repeats it).
    """
    high, c = offset_and_c(points, centers, radii)
    length = np.sqrt((high[0] * high[0] + high[1] * high[1]) + high[2] * high[2])
    distance = c / (length + radii)
    at_centre = length == 0.0
    safe = np.where(at_centre, 1.0, length)
    normal = [np.where(at_centre, CENTRE_DIRECTION[axis], high[axis] / safe) for axis in range(3)]
    near = np.abs(distance) <= radii  # from p inward or outward, else from the centre
    point = [
        np.where(
            near,
            points[..., axis] - distance * normal[axis],
            centers[..., axis] + radii * normal[axis],
        )
        for axis in range(3)
    ]
    return distance, point, normal, c < 0.0


def _sphere_bounds(points, centers, radii):
    """The prefilter of point/sphere pairs: ``(lower, upper, may_be_inside)`` ``(B, S)``
    from the plain distance, bounds of the exact ``|distance|`` with a wide slack."""

    def bounds(rows, spheres):
        offset = points[rows, np.newaxis, :] - centers[np.newaxis, spheres, :]
        length = np.sqrt(np.einsum("ijk,ijk->ij", offset, offset))
        radius = radii[spheres]
        plain = np.abs(length - radius)
        slack = PREFILTER_SLACK * (length + radius)
        return plain - slack, plain + slack, length <= radius * (1.0 + PREFILTER_SLACK)

    return bounds


def _sphere_exact(points, centers, radii):
    def exact(rows, spheres):
        distance, point, normal, inside = sphere_pairs(
            points[rows], centers[spheres], radii[spheres]
        )
        return distance, np.stack(point, axis=-1), np.stack(normal, axis=-1), inside

    return exact


# --- ellipsoids ------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class EllipsoidFrames:
    """Ellipsoids in their principal frames: ``rotation`` ``(K, 3, 3)`` (world → local,
    rows the principal directions), ``center`` ``(K, 3)`` and semi-axes ``axes``
    ``(K, 3)``, descending along each row."""

    rotation: np.ndarray
    center: np.ndarray
    axes: np.ndarray

    @classmethod
    def from_matrices(cls, matrices) -> "EllipsoidFrames":
        """The ellipsoids ``M S²`` of unit spheres under affine ``matrices`` ``(K, 4, 4)``
        (validated): ``A = U Σ Vᵀ`` gives semi-axes ``Σ`` along ``U``'s columns."""
        matrices = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
        if not len(matrices):
            return cls(np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3)))
        left, singular, _ = np.linalg.svd(matrices[:, :3, :3])
        return cls(
            rotation=np.ascontiguousarray(np.transpose(left, (0, 2, 1))),
            center=np.ascontiguousarray(matrices[:, :3, 3]),
            axes=np.ascontiguousarray(singular),
        )

    def __len__(self) -> int:
        return len(self.axes)

    def packed(self) -> np.ndarray:
        """``(K, ELLIPSOID_DOUBLES)`` C-contiguous: rotation, centre, semi-axes."""
        return np.ascontiguousarray(
            np.concatenate([self.rotation.reshape(-1, 9), self.center, self.axes], axis=1)
        )


def _local(points, rotation, center):
    """``R (p - T)`` per component in a fixed order, and ``|p - T|``."""
    q = [points[..., k] - center[..., k] for k in range(3)]
    local = [
        (rotation[..., row, 0] * q[0] + rotation[..., row, 1] * q[1]) + rotation[..., row, 2] * q[2]
        for row in range(3)
    ]
    return local, np.sqrt((q[0] * q[0] + q[1] * q[1]) + q[2] * q[2])


def _two_product(a, b):
    """``a * b`` as ``(product, error)`` exactly (Dekker's TwoProduct), elementwise."""
    product = a * b
    a_high, a_low = _split(a)
    b_high, b_low = _split(b)
    error = ((a_high * b_high - product) + a_high * b_low + a_low * b_high) + a_low * b_low
    return product, error


def _split(a):
    scaled = _SPLITTER * a
    high = scaled - (scaled - a)
    return high, a - high


def _shifted(t, t_low, e_k):
    """``t + e_k²`` in twice the working precision for ``t = t + t_low`` (two doubles)."""
    square, square_low = two_square(e_k)
    high, low = two_sum(t, square)
    return two_sum(high, low + (t_low + square_low))


def _level_at(t, t_low, y, e):
    """``F(t) = Σ (e_k y_k / (t + e_k²))² - 1`` over the coordinates in the lists ``y``
    and ``e``, for ``t = t + t_low``, evaluated in twice the working precision and
    rounded once.

    ``F(0) = Σ (y_k / e_k)² - 1`` is the level of the point (negative inside); the
    closest point is ``x_k = e_k² y_k / (t + e_k²)`` at the largest root of ``F``.
    """
    total, total_low = -1.0, 0.0
    for y_k, e_k in zip(y, e, strict=True):
        denominator, denominator_low = _shifted(t, t_low, e_k)
        numerator, numerator_low = _two_product(e_k, y_k)
        quotient = numerator / denominator
        product, product_low = _two_product(quotient, denominator)
        remainder = (
            ((numerator - product) - product_low) + numerator_low
        ) - quotient * denominator_low
        quotient_low = remainder / denominator
        term, term_low = two_square(quotient)
        term_low = term_low + 2.0 * quotient * quotient_low
        total, error = two_sum(total, term)
        total_low = total_low + (error + term_low)
    return total + total_low


def _slope_at(t, t_low, y, e):
    """``F'(t) = -2 Σ q_k² / (t + e_k²)`` with ``q_k = e_k y_k / (t + e_k²)``, in float64."""
    total = 0.0
    for y_k, e_k in zip(y, e, strict=True):
        denominator, _ = _shifted(t, t_low, e_k)
        quotient = (e_k * y_k) / denominator
        total = total + quotient * quotient / denominator
    return -2.0 * total


def _level(y, axes):
    """The level ``F(0)`` of points ``y`` (three arrays) for semi-axes ``axes (..., 3)``."""
    return _level_at(0.0, 0.0, y, [axes[..., k] for k in range(3)])


def _robust_length(values):
    """``|v|`` as Eberly's RobustLength: scaled by the largest magnitude (all > 0 here)."""
    largest = values[0]
    for value in values[1:]:
        largest = np.maximum(largest, value)
    scaled = [value / largest for value in values]
    total = scaled[0] * scaled[0]
    for value in scaled[1:]:
        total = total + value * value
    return largest * np.sqrt(total)


def _bisect(numerators, ratios, s0, s1):
    """The root ``s`` of ``Σ (n_k / (s + r_k))² = 1`` in ``[s0, s1]`` (Eberly's GetRoot),
    bisected until the midpoint is an end of the bracket or the function is zero."""
    s = np.zeros_like(s0)
    active = np.arange(len(s0))
    for _ in range(MAX_BISECTIONS):
        if not active.size:
            break
        low, high = s0[active], s1[active]
        middle = 0.5 * (low + high)
        s[active] = middle
        moving = np.flatnonzero((middle != low) & (middle != high))
        active, middle = active[moving], middle[moving]
        terms = [n[active] / (middle + r[active]) for n, r in zip(numerators, ratios, strict=True)]
        total = terms[0] * terms[0]
        for term in terms[1:]:
            total = total + term * term
        g = total - 1.0
        above, below = g > 0.0, g < 0.0
        s0[active[above]] = middle[above]
        s1[active[below]] = middle[below]
        active = active[above | below]
    return s


def _general_root(a, f, level):
    """Eberly's general case over ``n`` coordinates (lists of 1-D arrays): every ``a_k > 0``,
    semi-axes ``f`` descending, ``level = F(0)``. Returns the closest point and the
    distance.

    The root is bracketed and bisected on Eberly's scaled function (``s = t / f_n²``,
    ``r_k = (f_k / f_n)²``); its rounded terms move the surface by a few ulps of the
    semi-axes, so :data:`NEWTON_STEPS` Newton steps on the unscaled ``F`` evaluated in
    twice the working precision (:func:`_level_at`) polish it to the root of the exact
    problem; ``t`` is carried as two doubles, so ``t + f_k²`` keeps its digits where it
    cancels (deep inside, near an axis). The distance is ``|t| |y_k / (t + f_k²)|``,
    free of the cancellation of ``y - x`` near the surface.
    """
    last = f[-1]
    ratios = [(f_k / last) * (f_k / last) for f_k in f[:-1]] + [np.ones_like(last)]
    z = [a_k / f_k for a_k, f_k in zip(a, f, strict=True)]
    numerators = [r_k * z_k for r_k, z_k in zip(ratios[:-1], z[:-1], strict=True)] + [z[-1]]
    s1 = np.where(level < 0.0, 0.0, _robust_length(numerators) - 1.0)
    t = _bisect(numerators, ratios, z[-1] - 1.0, s1) * (last * last)
    t_low = np.zeros_like(t)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(NEWTON_STEPS):
            step = _level_at(t, t_low, a, f) / _slope_at(t, t_low, a, f)
            moved, error = two_sum(t, -np.where(np.isfinite(step), step, 0.0))
            t, t_low = two_sum(moved, t_low + error)
        w = [a_k / _shifted(t, t_low, f_k)[0] for a_k, f_k in zip(a, f, strict=True)]
    on_surface = level == 0.0  # Eberly's exact case: the point itself
    x = [
        np.where(on_surface, a_k, (f_k * f_k) * w_k) for a_k, f_k, w_k in zip(a, f, w, strict=True)
    ]
    total = w[0] * w[0]
    for w_k in w[1:]:
        total = total + w_k * w_k
    return x, np.where(on_surface, 0.0, np.abs(t) * np.sqrt(total))


def _ellipse(e0, e1, y0, y1):
    """Eberly's DistancePointEllipse for ``e0 >= e1 > 0``, ``y0, y1 >= 0`` (1-D arrays):
    the closest point ``(x0, x1)`` and the distance."""
    x0, x1, distance = np.empty_like(y0), np.empty_like(y0), np.empty_like(y0)
    upper = y1 > 0.0
    general = np.flatnonzero(upper & (y0 > 0.0))
    if general.size:
        a, f = [y0[general], y1[general]], [e0[general], e1[general]]
        (x0[general], x1[general]), distance[general] = _general_root(
            a, f, _level_at(0.0, 0.0, a, f)
        )
    on_minor = np.flatnonzero(upper & (y0 <= 0.0))
    x0[on_minor], x1[on_minor] = 0.0, e1[on_minor]
    distance[on_minor] = np.abs(y1[on_minor] - e1[on_minor])
    on_major = np.flatnonzero(~upper)
    if on_major.size:
        a0, f0, f1 = y0[on_major], e0[on_major], e1[on_major]
        numerator, denominator = f0 * a0, (f0 - f1) * (f0 + f1)
        inner = numerator < denominator
        safe = np.where(inner, denominator, 1.0)
        ratio = np.where(inner, numerator / safe, 1.0)
        p0 = np.where(inner, f0 * ratio, f0)
        square, square_low = two_square(f1)
        with np.errstate(divide="ignore", invalid="ignore"):  # 1 - ratio² as -F(-e1²)
            rest = -_level_at(-square, -square_low, [a0], [f0])
        p1 = np.where(inner, f1 * np.sqrt(np.where(inner, rest, 0.0)), 0.0)
        gap = (a0 * (f1 * f1)) / safe  # x0 - y0 without its cancellation
        x0[on_major], x1[on_major] = p0, p1
        distance[on_major] = np.where(inner, np.sqrt(gap * gap + p1 * p1), np.abs(a0 - f0))
    return x0, x1, distance


def _ellipsoid_octant(e, y, g):
    """Eberly's DistancePointEllipsoid in the first octant: semi-axes ``e`` (three 1-D
    arrays, ``e0 >= e1 >= e2 > 0``), the point ``y`` (three arrays ``>= 0``) and its
    level ``g`` (:func:`_level`); returns the closest point ``x`` (three arrays) and the
    distance."""
    x = [np.empty_like(y[0]) for _ in range(3)]
    distance = np.empty_like(y[0])
    raised = y[2] > 0.0
    general = np.flatnonzero(raised & (y[1] > 0.0) & (y[0] > 0.0))
    if general.size:
        a, f = [y[k][general] for k in range(3)], [e[k][general] for k in range(3)]
        local, distance[general] = _general_root(a, f, g[general])
        for k in range(3):
            x[k][general] = local[k]
    # y0 = 0 < y1 or y1 = 0 < y0: the closest point stays in that plane (Eberly's 2-D case)
    for zero, kept in ((0, 1), (1, 0)):
        plane = np.flatnonzero(raised & (y[zero] <= 0.0) & (y[kept] > 0.0))
        if plane.size:
            x[zero][plane] = 0.0
            x[kept][plane], x[2][plane], distance[plane] = _ellipse(
                e[kept][plane], e[2][plane], y[kept][plane], y[2][plane]
            )
    axis = np.flatnonzero(raised & (y[1] <= 0.0) & (y[0] <= 0.0))
    x[0][axis], x[1][axis], x[2][axis] = 0.0, 0.0, e[2][axis]
    distance[axis] = np.abs(y[2][axis] - e[2][axis])
    flat = np.flatnonzero(~raised)
    if flat.size:
        a = [y[k][flat] for k in range(3)]
        f = [e[k][flat] for k in range(3)]
        denominators = [(f[0] - f[2]) * (f[0] + f[2]), (f[1] - f[2]) * (f[1] + f[2])]
        numerators = [f[0] * a[0], f[1] * a[1]]
        tried = (numerators[0] < denominators[0]) & (numerators[1] < denominators[1])
        safe = [np.where(tried, d, 1.0) for d in denominators]
        xde = [np.where(tried, n / d, 0.0) for n, d in zip(numerators, safe, strict=True)]
        square, square_low = two_square(f[2])
        with np.errstate(divide="ignore", invalid="ignore"):  # 1 - Σ xde² as -F(-e2²)
            discriminant = -_level_at(-square, -square_low, a[:2], f[:2])
        off_plane = tried & (discriminant > 0.0)
        p = [f[0] * xde[0], f[1] * xde[1], f[2] * np.sqrt(np.where(off_plane, discriminant, 0.0))]
        in_plane = np.flatnonzero(~off_plane)
        q0, q1, in_plane_distance = _ellipse(
            f[0][in_plane], f[1][in_plane], a[0][in_plane], a[1][in_plane]
        )
        p[0][in_plane], p[1][in_plane], p[2][in_plane] = q0, q1, 0.0
        square = f[2] * f[2]  # x_k - y_k = y_k e2² / (e_k² - e2²), without its cancellation
        dx, dy = (a[0] * square) / safe[0], (a[1] * square) / safe[1]
        flat_distance = np.sqrt((dx * dx + dy * dy) + p[2] * p[2])
        flat_distance[in_plane] = in_plane_distance
        for k in range(3):
            x[k][flat] = p[k]
        distance[flat] = flat_distance
    return x, distance


def ellipsoid_pairs(points, rotation, center, axes):
    """Signed distance, closest point and outward normal of point/ellipsoid pairs.

    Parameters
    ----------
    points : (P, 3) float64
    rotation : (P, 3, 3), center : (P, 3), axes : (P, 3) float64, the ellipsoids as
        :class:`EllipsoidFrames` holds them (semi-axes descending)

    Returns
    -------
    distance : (P,) float64, negative inside
    point, normal : lists of three (P,) arrays, the closest point and the unit outward
        normal there, in world space
    inside : (P,) bool, ``Σ (y_k / e_k)² < 1`` in the ellipsoid's frame
    """
    y, _ = _local(points, rotation, center)
    level = _level(y, axes)
    e = [axes[:, k] for k in range(3)]
    sign = [np.where(y[k] < 0.0, -1.0, 1.0) for k in range(3)]
    local, distance = _ellipsoid_octant(e, [np.abs(y[k]) for k in range(3)], level)
    local = [sign[k] * local[k] for k in range(3)]
    gradient = [local[k] / (e[k] * e[k]) for k in range(3)]
    length = np.sqrt(
        (gradient[0] * gradient[0] + gradient[1] * gradient[1]) + gradient[2] * gradient[2]
    )
    gradient = [gradient[k] / length for k in range(3)]

    def to_world(vector):
        return [
            (rotation[:, 0, j] * vector[0] + rotation[:, 1, j] * vector[1])
            + rotation[:, 2, j] * vector[2]
            for j in range(3)
        ]

    point = [center[:, j] + offset for j, offset in enumerate(to_world(local))]
    inside = level < 0.0
    return np.where(inside, -distance, distance), point, to_world(gradient), inside


def _ellipsoid_bounds(points, frames: EllipsoidFrames):
    """The prefilter of point/ellipsoid pairs: every surface point lies between
    ``e_min`` and ``e_max`` from the centre, which bounds the distance both ways."""

    def bounds(rows, ids):
        y, length = _local(
            points[rows, np.newaxis, :], frames.rotation[np.newaxis, ids], frames.center[ids]
        )
        largest, smallest = frames.axes[ids, 0], frames.axes[ids, 2]
        slack = PREFILTER_SLACK * (length + largest)
        lower = np.maximum(np.maximum(length - largest, smallest - length), 0.0)
        upper = np.maximum(np.abs(length - smallest), np.abs(length - largest))
        return lower - slack, upper + slack, _level(y, frames.axes[ids]) < 0.0

    return bounds


def _ellipsoid_exact(points, frames: EllipsoidFrames):
    def exact(rows, ids):
        distance, point, normal, inside = ellipsoid_pairs(
            points[rows], frames.rotation[ids], frames.center[ids], frames.axes[ids]
        )
        return distance, np.stack(point, axis=-1), np.stack(normal, axis=-1), inside

    return exact


# --- the search ------------------------------------------------------------------------


def _no_nearest(count: int) -> _Nearest:
    return _Nearest(
        distance=np.full(count, np.inf),
        point=np.full((count, 3), np.nan),
        normal=np.full((count, 3), np.nan),
        index=np.full(count, -1, dtype=np.int64),
        inside=np.zeros(count, dtype=np.int64),
    )


def _search_numpy(count: int, element_count: int, bounds, exact) -> _Nearest:
    """Each point's nearest element by brute force in blocks of pairs.

    ``bounds(rows, ids)`` gives ``(lower, upper, may_be_inside)`` ``(B, S)`` for the
    points ``rows`` against the elements ``ids``: bounds of the exact ``|distance|``
    and a superset of the pairs whose point is inside; ``exact(rows, ids)`` the exact
    ``(distance, point, normal, inside)`` of pairs. Only pairs whose lower bound does not
    exceed the point's smallest upper bound (or that may be inside) are evaluated.
    """
    best = _no_nearest(count)
    point_block = max(1, PAIRS_PER_BLOCK // element_count)
    element_block = max(1, PAIRS_PER_BLOCK // point_block)
    for start in range(0, count, point_block):
        rows = np.arange(start, min(start + point_block, count))
        parts = []
        for first in range(0, element_count, element_block):
            ids = np.arange(first, min(first + element_block, element_count))
            parts.append((ids, *bounds(rows, ids)))
        limit = np.min([np.min(upper, axis=1) for _, _, upper, _ in parts], axis=0)
        local, elements, near = [], [], []
        for ids, lower, _, may_be_inside in parts:
            close = lower <= limit[:, np.newaxis]
            pair_row, pair_id = np.nonzero(close | may_be_inside)
            local.append(pair_row)
            elements.append(ids[pair_id])
            near.append(close[pair_row, pair_id])
        local, elements, near = (np.concatenate(part) for part in (local, elements, near))
        if len(parts) > 1:
            order = np.argsort(local, kind="stable")
            local, elements, near = local[order], elements[order], near[order]
        distance, point, normal, inside = exact(rows[local], elements)
        best.inside[rows] = np.bincount(local[inside], minlength=len(rows))
        _merge_pairs(
            best, rows, local[near], elements[near], distance[near], point[near], normal[near]
        )
    return best


def _merge_pairs(best: _Nearest, rows, local, element, distance, point, normal) -> None:
    """Each row's nearest pair (smallest ``|distance|``, then lowest ``element``) among
    pairs of ``local`` (non-decreasing indices into ``rows``), written into ``best``."""
    if not len(local):
        return
    starts = np.flatnonzero(np.concatenate(([True], local[1:] != local[:-1])))
    lengths = np.diff(np.append(starts, len(local)))
    unsigned = np.abs(distance)
    tied = unsigned == np.repeat(np.minimum.reduceat(unsigned, starts), lengths)
    lowest = np.minimum.reduceat(np.where(tied, element, _NO_INDEX), starts)
    winner = np.flatnonzero(tied & (element == np.repeat(lowest, lengths)))
    target = rows[local[winner]]
    best.distance[target] = distance[winner]
    best.point[target] = point[winner]
    best.normal[target] = normal[winner]
    best.index[target] = element[winner]


def _sphere_nearest(points, group: SphereGroup, threads, use_native: bool, bvh=None) -> _Nearest:
    if use_native:
        if bvh is not None:  # built once with a ray scene
            return _Nearest(*bvh.closest(points, threads))
        bvh = native.SphereBVH(group.centers, group.radii, threads)
        try:
            return _Nearest(*bvh.closest(points, threads))
        finally:
            bvh.close()
    return _search_numpy(
        len(points),
        len(group),
        _sphere_bounds(points, group.centers, group.radii),
        _sphere_exact(points, group.centers, group.radii),
    )


def _ellipsoid_nearest(points, frames: EllipsoidFrames, threads, use_native: bool) -> _Nearest:
    if use_native:
        return _Nearest(*native.closest_ellipsoids(points, frames.packed(), threads))
    return _search_numpy(
        len(points),
        len(frames),
        _ellipsoid_bounds(points, frames),
        _ellipsoid_exact(points, frames),
    )


# --- cylinders ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class AxialFrames:
    """Quadrics of revolution in world units: ``rotation`` ``(K, 3, 3)`` (world → local,
    its last row the axis), ``center`` ``(K, 3)``, ``size`` ``(K,)`` (a cylinder's
    radius; a cone's slope, the radius at unit height) and the clip range ``z_low``,
    ``z_high`` ``(K,)`` along the axis from the centre (``∓inf`` unclipped)."""

    rotation: np.ndarray
    center: np.ndarray
    size: np.ndarray
    z_low: np.ndarray
    z_high: np.ndarray

    def __len__(self) -> int:
        return len(self.size)


def similarity_scale(matrix) -> float | None:
    """``s`` when the linear part of the affine ``matrix`` is ``s`` times an orthogonal
    matrix (to :data:`.surfaces.SCALED_ROTATION_TOLERANCE`), else None: a cylinder or
    cone under it stays circular."""
    linear = np.asarray(matrix)[:3, :3]
    gram = linear.T @ linear
    scale = float(np.sqrt(np.median(np.diag(gram))))
    deviation = float(np.max(np.abs(gram - scale**2 * np.eye(3))))
    return scale if deviation <= SCALED_ROTATION_TOLERANCE * scale**2 else None


def axial_frames(quadrics) -> AxialFrames:
    """The world frames of cylinder or cone quadrics under similarity transforms (a
    cylinder's radius scales with the transform, a cone's slope does not)."""
    rotations, centers, sizes, lows, highs = [], [], [], [], []
    for quadric in quadrics:
        scale = similarity_scale(quadric.to_world)
        rotations.append(quadric.to_world[:3, :3].T / scale)
        centers.append(quadric.to_world[:3, 3])
        a, _, c = quadric.semi_axes
        sizes.append(
            {
                "CYLINDER": scale * a,
                "CONE": a,
                "PARABOLOID": scale * a * a,
                "HYPERBOLOID_ONE_SHEET": (scale * a, scale * c),
                "HYPERBOLOID_TWO_SHEETS": (scale * a, scale * c),
            }[quadric.shape]
        )
        low, high = quadric.z_range if quadric.z_range is not None else (-np.inf, np.inf)
        lows.append(scale * low)
        highs.append(scale * high)
    return AxialFrames(
        *(np.array(values).reshape(shape) for values, shape in (
            (rotations, (-1, 3, 3)), (centers, (-1, 3)), (sizes, np.shape(sizes)),
            (lows, -1), (highs, -1)
        ))
    )  # fmt: skip


def _axial_to_world(rotation, vector):
    """``Rᵀ v`` per component, in a fixed order."""
    return [
        (rotation[:, 0, j] * vector[0] + rotation[:, 1, j] * vector[1])
        + rotation[:, 2, j] * vector[2]
        for j in range(3)
    ]


def _radial_direction(local):
    """The unit radial direction ``(u, v) / √(u² + v²)`` (``(1, 0)`` on the axis) and
    ``√(u² + v²)``."""
    length = np.sqrt(local[0] * local[0] + local[1] * local[1])
    on_axis = length == 0.0
    safe = np.where(on_axis, 1.0, length)
    direction = [np.where(on_axis, 1.0, local[0] / safe), np.where(on_axis, 0.0, local[1] / safe)]
    return direction, length


def cylinder_pairs(points, rotation, center, radius, z_low, z_high):
    """Distance, closest point and outward normal of point/cylinder pairs (``(P, ...)``
    arrays as :class:`AxialFrames` holds them, ``radius`` its ``size``).

    In the cylinder's frame ``(u, v, w)`` (``w`` along the axis), the radial distance
    ``√(u² + v²) - R`` is ``(u² + v² - R²) / (√(u² + v²) + R)`` with the numerator in
    twice the working precision (no cancellation near the surface); beyond the clip range
    the nearest point is on the rim, ``√(radial² + (w - w_clip)²)`` away. A cylinder is
    an open surface: the distance is never negative and no point is inside.
    """
    local, _ = _local(points, rotation, center)
    planar = np.stack([local[0], local[1], np.zeros_like(local[0])], axis=-1)
    _, c = offset_and_c(planar, np.zeros(3), radius)
    direction, length = _radial_direction(local)
    radial = c / (length + radius)
    clipped = np.minimum(np.maximum(local[2], z_low), z_high)
    gap = local[2] - clipped
    distance = np.where(gap == 0.0, np.abs(radial), np.sqrt(radial * radial + gap * gap))
    surface = _axial_to_world(rotation, [radius * direction[0], radius * direction[1], clipped])
    point = [center[:, j] + surface[j] for j in range(3)]
    normal = _axial_to_world(rotation, [direction[0], direction[1], np.zeros_like(radial)])
    return distance, point, normal, np.zeros(len(distance), dtype=bool)


def _nappe(rho, w, slope, length, sign, z_low, z_high):
    """The point nearest to ``(rho, w)`` on one nappe of the cone ``rho = slope |w|``
    (``sign`` +1 above the apex, -1 below), within the clip range: ``(rho_c, w_c)``,
    whether it lies inside the generator (not at the apex or a rim), and whether the clip
    range leaves any of the nappe."""
    low = np.where(sign > 0, np.maximum(z_low, 0.0), -np.minimum(z_high, 0.0)) * length
    high = np.where(sign > 0, z_high, -z_low) * length
    along = (slope * rho + sign * w) / length  # the projection onto the generator
    t = np.minimum(np.maximum(along, low), high)
    interior = (t == along) & (t > 0.0)
    return t * (slope / length), sign * t / length, interior, low <= high


def cone_pairs(points, rotation, center, slope, z_low, z_high):
    """Distance, closest point and outward normal of point/cone pairs (``(P, ...)``
    arrays as :class:`AxialFrames` holds them; ``slope`` the radius at unit height).

    The double cone ``√(u² + v²) = slope |w|`` in its frame: in the half-plane of
    ``(ρ, w)`` each nappe is a ray from the apex along ``(slope, ±1)``; the nearest point
    is the projection onto the nearer ray, clamped to the clip range (then at a rim, or
    the apex). Off the rims and the apex the distance is ``|ρ - slope |w|| / √(1 +
    slope²)``, as ``(u² + v² - (slope w)²) / ((ρ + slope |w|) √(1 + slope²))`` with
    ``slope |w|`` exact (two doubles) and the numerator in twice the working precision,
    so no digit is lost near the surface. An open surface: the distance is never
    negative and no point is inside.
    """
    local, _ = _local(points, rotation, center)
    direction, rho = _radial_direction(local)
    w = local[2]
    length = np.sqrt(1.0 + slope * slope)
    planar = np.stack([local[0], local[1], np.zeros_like(w)], axis=-1)
    upper, lower = _two_product(slope, np.abs(w))  # slope |w| = upper + lower exactly
    _, c = offset_and_c(planar, np.zeros(3), upper)
    numerator = c - (2.0 * upper * lower + lower * lower)  # u² + v² - (slope w)²
    choice = None
    for sign in (1.0, -1.0):
        rho_c, w_c, interior, exists = _nappe(rho, w, slope, length, sign, z_low, z_high)
        with np.errstate(divide="ignore", invalid="ignore"):  # 0 / 0 at the apex: unused
            across = np.where(
                sign * w >= 0.0,
                np.abs(numerator) / ((rho + upper) * length),
                (rho + upper) / length,  # the other nappe's side: a sum, no cancellation
            )
        d_rho, d_w = rho - rho_c, w - w_c
        distance = np.where(interior, across, np.sqrt(d_rho * d_rho + d_w * d_w))
        # outward (away from the axis) normal of the nappe, in the half-plane
        candidate = (np.where(exists, distance, np.inf), rho_c, w_c, 1.0 / length,
                     -sign * slope / length)  # fmt: skip
        if choice is None:
            choice = candidate
            continue
        nearer = candidate[0] < choice[0]
        choice = tuple(np.where(nearer, a, b) for a, b in zip(candidate, choice, strict=True))
    distance, rho_c, w_c, normal_rho, normal_w = choice
    surface = _axial_to_world(rotation, [rho_c * direction[0], rho_c * direction[1], w_c])
    point = [center[:, j] + surface[j] for j in range(3)]
    normal = _axial_to_world(
        rotation, [normal_rho * direction[0], normal_rho * direction[1], normal_w]
    )
    return distance, point, normal, np.zeros(len(distance), dtype=bool)


def _bisect_cubic(rho0, w0, k, high):
    """The root of ``g(ρ) = 2ρ³/k² + ρ (1 - 2 w0 / k) - ρ0`` in ``[0, high]`` (its one
    sign change on ρ > 0), bisected until the midpoint is an end of the bracket."""
    low, high = np.zeros_like(rho0), high.copy()
    active = np.flatnonzero(high > low)
    for _ in range(MAX_BISECTIONS):
        if not active.size:
            break
        a, b = low[active], high[active]
        middle = 0.5 * (a + b)
        moving = (middle != a) & (middle != b)
        active, middle = active[moving], middle[moving]
        r, w, kk = middle, w0[active], k[active]
        g = (2.0 * r * r * r) / (kk * kk) + r * (1.0 - 2.0 * w / kk) - rho0[active]
        above = g > 0.0
        high[active[above]] = middle[above]
        low[active[~above]] = middle[~above]
    return 0.5 * (low + high)


def paraboloid_pairs(points, rotation, center, k, z_low, z_high):
    """Distance, closest point and outward normal of point/paraboloid pairs (``(P, ...)``
    arrays as :class:`AxialFrames` holds them; ``k`` the ``a²`` of ``w = ρ² / a²`` in
    world units).

    In the half-plane ``(ρ, w)`` the squared distance to ``(r, r²/k)`` has one minimum on
    ``r ≥ 0``: where ``g(r) = 2r³/k² + r (1 - 2 w0/k) - ρ0`` changes sign, bracketed by
    ``[0, max(ρ0, √(k w0))]`` and bisected to the last bit; on the axis the closed form
    (the vertex, or ``r = k √((2 w0/k - 1) / 2)`` above the focus' height). The clip range
    clamps ``r`` (the distance along the parabola is unimodal). Exact to a few ulps of the
    coordinates: near the surface the distance is a difference of nearly equal
    coordinates, so its relative error grows as it shrinks. An open surface.
    """
    local, _ = _local(points, rotation, center)
    direction, rho0 = _radial_direction(local)
    w0 = local[2]
    high = np.maximum(rho0, np.sqrt(k * np.maximum(w0, 0.0)))
    on_axis = rho0 == 0.0
    lifted = np.where(on_axis & (w0 > 0.5 * k), 2.0 * w0 / k - 1.0, 0.0)
    r = np.where(on_axis, k * np.sqrt(0.5 * lifted), _bisect_cubic(rho0, w0, k, high))
    with np.errstate(invalid="ignore"):  # no part of the surface in the clip range: inf
        r_low = np.sqrt(k * np.maximum(z_low, 0.0))
        r_high = np.sqrt(k * z_high)
    exists = z_high >= 0.0
    r = np.minimum(np.maximum(r, r_low), np.where(exists, r_high, r_low))
    w = (r * r) / k
    d_rho, d_w = r - rho0, w - w0
    distance = np.where(exists, np.sqrt(d_rho * d_rho + d_w * d_w), np.inf)
    slope = 2.0 * r / k  # outward normal ∝ (2r/k, -1): away from the inside above it
    length = np.sqrt(slope * slope + 1.0)
    surface = _axial_to_world(rotation, [r * direction[0], r * direction[1], w])
    point = [center[:, j] + surface[j] for j in range(3)]
    normal = _axial_to_world(
        rotation, [slope / length * direction[0], slope / length * direction[1], -1.0 / length]
    )
    return distance, point, normal, np.zeros(len(distance), dtype=bool)


def _bisect_increasing(function, low, high):
    """The root of the increasing ``function(t, rows)`` in ``(low, high)`` (arrays),
    bisected until the midpoint is an end of the bracket or the function is zero; the
    ends themselves are never evaluated."""
    low, high = low.copy(), high.copy()
    t = 0.5 * (low + high)
    active = np.arange(len(low))
    for _ in range(MAX_BISECTIONS):
        if not active.size:
            break
        a, b = low[active], high[active]
        middle = 0.5 * (a + b)
        t[active] = middle
        moving = np.flatnonzero((middle != a) & (middle != b))
        active, middle = active[moving], middle[moving]
        g = function(middle, active)
        above, below = g > 0.0, g < 0.0
        high[active[above]] = middle[above]
        low[active[below]] = middle[below]
        active = active[above | below]
    return t


def _hyperbola(p0, q0, big_p, big_q):
    """The point of the branch ``p²/P² - q²/Q² = 1``, ``p > 0``, nearest to ``(p0, q0)``
    with ``p0, q0 >= 0`` (1-D arrays): ``(p, q)`` and the distance.

    It lies in the point's quadrant, where the Lagrange condition gives
    ``p = p0 P² / (P² - t)``, ``q = q0 Q² / (Q² + t)`` and ``t`` is the one root in
    ``(-Q², P²)`` of the increasing ``(P p0 / (P² - t))² - (Q q0 / (Q² + t))² - 1``,
    bracketed and bisected. On the axes: ``q0 = 0`` gives the vertex ``(P, 0)`` or
    ``t = -Q²``, the nearer; ``p0 = 0`` gives ``t = P²``.
    """
    pp, qq = big_p * big_p, big_q * big_q
    general = (p0 > 0.0) & (q0 > 0.0)

    def level(t, rows):
        u = big_p[rows] * p0[rows] / (pp[rows] - t)
        v = big_q[rows] * q0[rows] / (qq[rows] + t)
        return (u * u - v * v) - 1.0

    t = np.zeros_like(p0)
    rows = np.flatnonzero(general)
    if rows.size:
        t[rows] = _bisect_increasing(lambda s, r: level(s, rows[r]), -qq[rows], pp[rows])
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(general, p0 * pp / (pp - t), big_p)
        q = np.where(general, q0 * qq / (qq + t), 0.0)
        # q0 = 0: the vertex, or t = -Q² (p = p0 P² / (P² + Q²), q from the curve)
        side_p = p0 * pp / (pp + qq)
        side_q2 = qq * (side_p * side_p / pp - 1.0)
        vertex = np.abs(p0 - big_p)
        side = np.sqrt((side_p - p0) * (side_p - p0) + side_q2)
        use_side = (q0 <= 0.0) & (side_q2 > 0.0) & (side < vertex)
        p = np.where(use_side, side_p, p)
        q = np.where(use_side, np.sqrt(np.maximum(side_q2, 0.0)), q)
        # p0 = 0: t = P², q = q0 Q² / (Q² + P²), p from the curve
        axis_q = q0 * qq / (qq + pp)
        axis_p = big_p * np.sqrt(1.0 + axis_q * axis_q / qq)
        on_axis = (p0 <= 0.0) & (q0 > 0.0)
        p = np.where(on_axis, axis_p, p)
        q = np.where(on_axis, axis_q, q)
    d_p, d_q = p - p0, q - q0
    return p, q, np.sqrt(d_p * d_p + d_q * d_q)


def _hyperboloid_pairs(points, rotation, center, axes, two_sheets: bool):
    """Distance, closest point and outward normal of point/hyperboloid pairs (unclipped,
    of revolution: ``axes`` ``(P, 2)`` the world ``a`` and ``c``). One sheet:
    ``ρ²/a² - w²/c² = 1``; two sheets: ``w²/c² - ρ²/a² = 1``, the same branch with ``ρ``
    and ``w`` swapped. An open surface."""
    local, _ = _local(points, rotation, center)
    direction, rho = _radial_direction(local)
    w = local[2]
    a, c = axes[:, 0], axes[:, 1]
    if two_sheets:
        height, radial, distance = _hyperbola(np.abs(w), rho, c, a)
    else:
        radial, height, distance = _hyperbola(rho, np.abs(w), a, c)
    # outward, the gradient of the form (negative inside): ∝ (ρ/a², -w/c²) for both
    normal_rho, normal_w = radial / (a * a), -height / (c * c)
    sign = np.where(w < 0.0, -1.0, 1.0)
    height, normal_w = sign * height, sign * normal_w
    length = np.sqrt(normal_rho * normal_rho + normal_w * normal_w)
    surface = _axial_to_world(rotation, [radial * direction[0], radial * direction[1], height])
    point = [center[:, j] + surface[j] for j in range(3)]
    normal = _axial_to_world(
        rotation,
        [normal_rho / length * direction[0], normal_rho / length * direction[1], normal_w / length],
    )
    return distance, point, normal, np.zeros(len(distance), dtype=bool)


def hyperboloid_one_sheet_pairs(points, rotation, center, size, z_low, z_high):
    """:func:`_hyperboloid_pairs` of one sheet (``size`` ``(P, 2)``: ``a``, ``c``)."""
    return _hyperboloid_pairs(points, rotation, center, size, two_sheets=False)


def hyperboloid_two_sheets_pairs(points, rotation, center, size, z_low, z_high):
    """:func:`_hyperboloid_pairs` of two sheets (``size`` ``(P, 2)``: ``a``, ``c``)."""
    return _hyperboloid_pairs(points, rotation, center, size, two_sheets=True)


def _axial_nearest(points, frames: AxialFrames, pairs) -> _Nearest:
    """Every point against every cylinder or cone (few: quadric Empties) through
    ``pairs`` (:func:`cylinder_pairs` or :func:`cone_pairs`), in numpy on every backend
    (the same bits by construction)."""

    def bounds(rows, ids):
        shape = (len(rows), len(ids))
        return np.zeros(shape), np.full(shape, np.inf), np.zeros(shape, dtype=bool)

    def exact(rows, ids):
        distance, point, normal, inside = pairs(
            points[rows],
            frames.rotation[ids],
            frames.center[ids],
            frames.size[ids],
            frames.z_low[ids],
            frames.z_high[ids],
        )
        return distance, np.stack(point, axis=-1), np.stack(normal, axis=-1), inside

    return _search_numpy(len(points), len(frames), bounds, exact)


def _merge_nearest(first: _Nearest, second: _Nearest) -> _Nearest:
    """Per point the nearer of two searches over one group (indices into that group; the
    lower index on a tie), with both inside counts."""
    a, b = np.abs(first.distance), np.abs(second.distance)
    take = (b < a) | ((b == a) & (second.index >= 0) & (second.index < first.index))
    pick = take[:, np.newaxis]
    return _Nearest(
        distance=np.where(take, second.distance, first.distance),
        point=np.where(pick, second.point, first.point),
        normal=np.where(pick, second.normal, first.normal),
        index=np.where(take, second.index, first.index),
        inside=first.inside + second.inside,
    )


def _remapped(nearest: _Nearest, indices) -> _Nearest:
    """``nearest`` over a subset of a group, its indices mapped to the group's."""
    index = np.where(nearest.index >= 0, np.append(indices, -1)[nearest.index], -1)
    return _Nearest(nearest.distance, nearest.point, nearest.normal, index, nearest.inside)


AXIAL_SHAPES = {
    "CYLINDER": cylinder_pairs,
    "CONE": cone_pairs,
    "PARABOLOID": paraboloid_pairs,
    "HYPERBOLOID_ONE_SHEET": hyperboloid_one_sheet_pairs,
    "HYPERBOLOID_TWO_SHEETS": hyperboloid_two_sheets_pairs,
}
# Shapes whose clipped surfaces the point queries do not handle.
UNCLIPPED_ONLY = ("SPHERE", "ELLIPSOID", "HYPERBOLOID_ONE_SHEET", "HYPERBOLOID_TWO_SHEETS")


def handles_quadric(quadric) -> bool:
    """Whether the point queries handle ``quadric``: an unclipped sphere or ellipsoid, or a
    cylinder or cone (clipped or not) that a similarity transform keeps circular."""
    if quadric.shape in UNCLIPPED_ONLY and quadric.z_range is not None:
        return False
    if quadric.shape in ("SPHERE", "ELLIPSOID"):
        return True
    circular = quadric.semi_axes[0] == quadric.semi_axes[1]
    return (
        quadric.shape in AXIAL_SHAPES
        and circular
        and similarity_scale(quadric.to_world) is not None
    )


def _require_handled(index: int, quadric) -> None:
    if quadric.shape in UNCLIPPED_ONLY and quadric.z_range is not None:
        raise UnsupportedSurfaceError(
            "closest points are not computed on clipped spheres, ellipsoids and "
            "hyperboloids (quadric {index}); remove its height range",
            index=index,
        )
    if quadric.shape in AXIAL_SHAPES and not handles_quadric(quadric):
        raise UnsupportedSurfaceError(
            "closest points are computed on quadrics of revolution only: quadric {index} is "
            "elliptic (its radii differ, or it is scaled unevenly or sheared)",
            index=index,
        )
    if quadric.shape not in ("SPHERE", "ELLIPSOID", *AXIAL_SHAPES):
        raise UnsupportedSurfaceError(
            "closest points are not computed on general quadrics (quadric {index}): give it "
            "one of the canonical shapes",
            index=index,
        )


def _quadric_search(group: QuadricGroup):
    """The search over a group of quadrics: its spheres and ellipsoids as ellipsoids, its
    cylinders and cones in their frames, merged by quadric index. Raises
    :class:`UnsupportedSurfaceError` for a quadric not handled."""
    for index, quadric in enumerate(group.quadrics):
        _require_handled(index, quadric)
    shapes = np.array([quadric.shape for quadric in group.quadrics])
    ellipsoids = np.flatnonzero(~np.isin(shapes, list(AXIAL_SHAPES)))
    frames = EllipsoidFrames.from_matrices(
        [
            group.quadrics[i].to_world @ np.diag([*group.quadrics[i].semi_axes, 1.0])
            for i in ellipsoids
        ]
    )
    axial = [
        (members, axial_frames([group.quadrics[i] for i in members]), pairs)
        for shape, pairs in AXIAL_SHAPES.items()
        if len(members := np.flatnonzero(shapes == shape))
    ]

    def search(points, threads, use_native):
        parts = []
        if len(ellipsoids):
            parts.append(
                _remapped(_ellipsoid_nearest(points, frames, threads, use_native), ellipsoids)
            )
        for members, shape_frames, pairs in axial:
            parts.append(_remapped(_axial_nearest(points, shape_frames, pairs), members))
        nearest = parts[0]
        for part in parts[1:]:
            nearest = _merge_nearest(nearest, part)
        return nearest

    return search


def _group_searches(surfaces: SceneSurfaces, bvhs):
    """``(group position, search(points, threads, native))`` for every non-empty group,
    each checked before any search runs; ``bvhs`` maps group positions to native BVHs
    built ahead."""
    searches = []
    for position, group in enumerate(surfaces.groups):
        if not len(group):
            continue
        if isinstance(group, SphereGroup):
            bvh = bvhs.get(position)
            searches.append(
                (position, lambda p, t, n, g=group, b=bvh: _sphere_nearest(p, g, t, n, b))
            )
            continue
        if isinstance(group, QuadricGroup):
            searches.append((position, _quadric_search(group)))
            continue
        if isinstance(group, EllipsoidGroup):
            frames = EllipsoidFrames.from_matrices(group.matrices)
        else:
            raise UnsupportedSurfaceError(
                "closest points are not computed on surfaces of kind {kind}", kind=group.kind
            )
        searches.append((position, lambda p, t, n, f=frames: _ellipsoid_nearest(p, f, t, n)))
    if not searches:
        raise InsufficientInputError("there is no surface to measure the distance to")
    return searches


def closest_points(points, surfaces: SceneSurfaces, threads=None) -> PointQuery:
    """The nearest surface of each point: signed distance, closest point, normal, inside.

    Parameters
    ----------
    points : (3,) or (N, 3) array_like
        The query points (world space).
    surfaces : SceneSurfaces
        Spheres, point clouds, ellipsoids and quadrics (see the module docstring for
        which are handled).
    threads : int or None
        Threads of the native backend (default every core); numpy ignores it.

    Returns
    -------
    PointQuery
        Per point (see the module docstring); single-point fields for a ``(3,)`` input.

    Raises
    ------
    NonFiniteInputError
        NaN or infinity in ``points``, or a coordinate beyond
        :data:`.tolerances.LARGEST_MAGNITUDE` (1e75), where the squares overflow.
    InsufficientInputError
        ``surfaces`` holds no surface.
    UnsupportedSurfaceError
        An elliptic or general quadric, or a clipped sphere, ellipsoid or hyperboloid
        among ``surfaces``.
    """
    return closest_points_built(points, surfaces, threads, {})


def closest_points_built(points, surfaces: SceneSurfaces, threads, bvhs) -> PointQuery:
    """:func:`closest_points` with native BVHs built ahead (``bvhs``: group position →
    :class:`.native.SphereBVH` over that group's spheres), as a ray scene holds them."""
    points, single = as_float_array(points, "query points")
    require_magnitudes(points, "query points")
    points = np.ascontiguousarray(points)
    threads = native.thread_count(threads)
    use_native = backend() == "native"
    searches = _group_searches(surfaces, bvhs)
    count = len(points)
    result = PointQuery(
        distance=np.full(count, np.inf),
        point=np.full((count, 3), np.nan),
        normal=np.full((count, 3), np.nan),
        group=np.full(count, -1, dtype=np.int64),
        index=np.full(count, -1, dtype=np.int64),
        owner=np.full(count, -1, dtype=np.int64),
        element=np.full(count, -1, dtype=np.int64),
        inside=np.zeros(count, dtype=np.int64),
    )
    for position, search in searches if count else ():
        nearest = search(points, threads, use_native)
        group = surfaces.groups[position]
        closer = np.flatnonzero(np.abs(nearest.distance) < np.abs(result.distance))
        chosen = nearest.index[closer]
        result.distance[closer] = nearest.distance[closer]
        result.point[closer] = nearest.point[closer]
        result.normal[closer] = nearest.normal[closer]
        result.group[closer] = position
        result.index[closer] = chosen
        result.owner[closer] = group.owner[chosen]
        result.element[closer] = group.element[chosen]
        np.add(result.inside, nearest.inside, out=result.inside)
    return result.single() if single else result


def closest_points_spheres(points, centers, radii, threads=None) -> PointQuery:
    """:func:`closest_points` against the spheres ``centers (M, 3)``, ``radii (M,)``.

    Raises as :func:`closest_points`, and :class:`DegenerateGeometryError` on a radius
    ``<= 0``.
    """
    return closest_points(points, SceneSurfaces(spheres=SphereGroup(centers, radii)), threads)
