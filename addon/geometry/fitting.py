# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Least-squares planes, circles and spheres through 3D points, optionally robust (RANSAC).

Plane: orthogonal (total) least squares, as the 3D line fit: the plane through the
centroid whose normal is the eigenvector of the smallest eigenvalue of the scatter
matrix ``Σ (pᵢ - p̄)(pᵢ - p̄)ᵀ`` (Pearson 1901); it minimises the sum of the squared
perpendicular distances.

Circle and sphere: the geometric fit, minimising ``Σ (|pᵢ - c| - r)²`` over the centre
``c`` and the radius ``r`` (the squared distances of the points to the curve or surface).
A circle is fitted in the best-fit plane, as a circle of the plane's 2D coordinates; a
sphere in 3D: one code for both dimensions. The start is the algebraic fit of Kåsa
(1976), linear least squares for ``|p|² = 2 c·p + (r² - |c|²)``; then Newton's method on
the geometric residuals with the exact Hessian (Chernov, *Circular and Linear
Regression*, 2010, ch. 4-5, gives the Gauss-Newton/Levenberg-Marquardt form, which is
only linear for noisy points: its rate is about (noise / radius)²). Newton converges
quadratically for noisy points too, so from Kåsa's start (off by about noise² / radius)
three passes over the data reach rounding; points on the shape are exact to rounding.
Each pass runs over blocks of the points that stay in the cache and reduces them to one
small Gram matrix. Levenberg-Marquardt takes over where Newton's step fails.

Points coincide when each lies within ``ZERO_LENGTH`` (1e-6) of their centroid
(:mod:`.tolerances`, the one rule of the whole core); every fit refuses them.

Every fit first centres the points in two steps (first point, then mean; see
``_arrays.centred``) and scales them by a power of two, so data far from the origin
loses nothing and scaling adds no rounding.

Robust fits (``robust=True``): deterministic RANSAC (Fischler and Bolles 1981) with a
fixed seed. Minimal samples (3 points for a plane or circle, 4 for a sphere) give
candidates; each is scored on a fixed random subset of the points, by the median
distance (least median of squares, Rousseeuw 1984) or, with a ``threshold``, by the
truncated squared distances (MSAC, Torr and Zisserman 2000). The best candidate's
inliers are refitted by least squares, the inliers of that fit selected and refitted; the
automatic threshold is 3 robust standard deviations of the distances (1.4826 × the
median), then 3 RMS residuals of the refit inliers.
"""

from dataclasses import dataclass

import numpy as np

from ._arrays import (
    as_float_array,
    canonical_sign,
    centred,
    format_number,
    require_finite_sums,
)
from .errors import DegenerateGeometryError, InsufficientInputError
from .tolerances import points_coincide

# Points whose RMS extent across the fitted line (plane, circle) or plane (sphere) is
# below this fraction of their RMS extent along it do not determine the shape: float32
# vertices on a line or in a plane scatter by about 1e-7 of their extent.
FLATNESS_TOLERANCE = 1e-6
RANSAC_TRIALS = 256  # minimal samples drawn: 30 % outliers leave ~1e-40 odds of failure
RANSAC_SUBSET = 2048  # points each candidate is scored on
RANSAC_SEED = 0
REFIT_ROUNDS = 1
# Newton and Levenberg-Marquardt: pass limit, convergence, the damping where Newton fails,
# below which Newton takes over again, and at which the search stops.
MAX_ITERATIONS = 100
STEP_TOLERANCE = 1e-13
_INITIAL_DAMPING = 1e-3
_NEWTON_AGAIN = 1e-6
_MAX_DAMPING = 1e16
_COST_ROUNDING = 8.0 * np.finfo(np.float64).eps
# 1.4826 × median |d| estimates the standard deviation of Gaussian distances.
_MAD_TO_SIGMA = 1.4826
_INLIER_SIGMAS = 3.0
# The automatic threshold never falls below this fraction of the points' spread.
_THRESHOLD_FLOOR = 1e-12


@dataclass(frozen=True)
class PlaneFit:
    """The plane ``normal · (X - point) = 0`` fitted to ``count`` points.

    ``point`` is the centroid of the fitted points, ``normal`` a unit vector with its
    largest component positive, ``axes (2, 3)`` the in-plane unit axes (along the
    largest spread, then ``normal × axes[0]``), ``extent (2, 2)`` the smallest and
    largest coordinate of the points along each axis. ``eigenvalues (3,)`` of the
    scatter matrix are in descending order. ``inliers (N,)`` (robust fits only) marks
    the points used; ``threshold`` is the inlier distance then.
    """

    point: np.ndarray
    normal: np.ndarray
    axes: np.ndarray
    extent: np.ndarray
    rms_distance: float
    max_distance: float
    eigenvalues: np.ndarray
    count: int
    inliers: np.ndarray | None = None
    threshold: float | None = None

    def distances(self, points) -> np.ndarray:
        """``(N,)``: signed distances of ``points (N, 3)`` to the plane (along ``normal``)."""
        points, _ = as_float_array(points, "points")
        return (points - self.point) @ self.normal

    @property
    def corners(self) -> np.ndarray:
        """``(4, 3)``: the rectangle of the plane spanned by the points, counter-clockwise."""
        (u0, u1), (v0, v1) = self.extent
        uv = np.array([[u0, v0], [u1, v0], [u1, v1], [u0, v1]])
        return self.point + uv @ self.axes

    def equation(self) -> str:
        """The plane as ``"a x + b y + c z = d"`` with ``(a, b, c)`` the unit normal."""
        a, b, c = self.normal
        d = self.normal @ self.point
        return f"{format_number(a)} x + {format_number(b)} y + {format_number(c)} z = {format_number(d)}"


@dataclass(frozen=True)
class CircleFit:
    """The circle of ``centre``, unit ``normal`` (largest component positive) and ``radius``.

    ``rms_residual``/``max_residual`` are the radial residuals ``|qᵢ - c| - r`` in the
    plane (``qᵢ`` the points projected onto it); ``rms_plane_distance`` the RMS distance
    of the points to the plane. ``axes (2, 3)`` are the plane's in-plane axes.
    ``iterations`` counts the passes over the points of the geometric refinement.
    """

    centre: np.ndarray
    normal: np.ndarray
    radius: float
    axes: np.ndarray
    rms_residual: float
    max_residual: float
    rms_plane_distance: float
    iterations: int
    count: int
    inliers: np.ndarray | None = None
    threshold: float | None = None

    def distances(self, points) -> np.ndarray:
        """``(N,)``: 3D distances of ``points (N, 3)`` to the circle (a curve in space)."""
        points, _ = as_float_array(points, "points")
        return _circle_distances(self._params()[np.newaxis], (points - self.centre).T)[0]

    def _params(self) -> np.ndarray:
        return np.concatenate((np.zeros(3), self.normal, [self.radius]))


@dataclass(frozen=True)
class SphereFit:
    """The sphere of ``centre`` and ``radius``; residuals are ``|pᵢ - c| - r``.

    ``iterations`` counts the passes over the points of the geometric refinement.
    """

    centre: np.ndarray
    radius: float
    rms_residual: float
    max_residual: float
    iterations: int
    count: int
    inliers: np.ndarray | None = None
    threshold: float | None = None

    def distances(self, points) -> np.ndarray:
        """``(N,)``: signed distances of ``points (N, 3)`` to the sphere (outside > 0)."""
        points, _ = as_float_array(points, "points")
        return np.linalg.norm(points - self.centre, axis=1) - self.radius


# -- least-squares fits -----------------------------------------------------------------


def fit_plane(points, robust: bool = False, threshold: float | None = None) -> PlaneFit:
    """Orthogonal least-squares plane through ``points (N, 3)``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        The points, N >= 3.
    robust : bool
        Fit by RANSAC and refit the inliers (see the module notes) instead of all points.
    threshold : float, optional
        Robust fits: the largest distance of an inlier; None or 0 estimates it.

    Returns
    -------
    PlaneFit

    Raises
    ------
    InsufficientInputError
        Fewer than 3 points.
    DegenerateGeometryError
        Coincident points (each within ``ZERO_LENGTH`` of their centroid) or collinear
        points (no plane is determined).
    NonFiniteInputError
        NaN or infinity in ``points``, or sums that overflow.
    """
    points = _points(points, 3, "plane")
    if robust:
        return _ransac(points, _PLANE, threshold)
    return _plane(points)


def fit_circle(points, robust: bool = False, threshold: float | None = None) -> CircleFit:
    """Geometric least-squares circle through ``points (N, 3)``, in their best-fit plane.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        The points, N >= 3.
    robust : bool
        Fit by RANSAC and refit the inliers instead of all points.
    threshold : float, optional
        Robust fits: the largest 3D distance of an inlier to the circle; None or 0
        estimates it.

    Returns
    -------
    CircleFit

    Raises
    ------
    InsufficientInputError
        Fewer than 3 points.
    DegenerateGeometryError
        Coincident points (each within ``ZERO_LENGTH`` of their centroid) or collinear
        points.
    NonFiniteInputError
        NaN or infinity in ``points``, or sums that overflow.
    """
    points = _points(points, 3, "circle")
    if robust:
        return _ransac(points, _CIRCLE, threshold)
    return _circle(points)


def fit_sphere(points, robust: bool = False, threshold: float | None = None) -> SphereFit:
    """Geometric least-squares sphere through ``points (N, 3)``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        The points, N >= 4.
    robust : bool
        Fit by RANSAC and refit the inliers instead of all points.
    threshold : float, optional
        Robust fits: the largest distance of an inlier to the sphere; None or 0
        estimates it.

    Returns
    -------
    SphereFit

    Raises
    ------
    InsufficientInputError
        Fewer than 4 points.
    DegenerateGeometryError
        Coincident points (each within ``ZERO_LENGTH`` of their centroid), collinear or
        coplanar points (no sphere is determined).
    NonFiniteInputError
        NaN or infinity in ``points``, or sums that overflow.
    """
    points = _points(points, 4, "sphere")
    if robust:
        return _ransac(points, _SPHERE, threshold)
    return _sphere(points)


# The messages of each shape's bad input (whole sentences, so they translate as such).
MESSAGES = {
    ("plane", "few"): "A plane fit needs at least 3 points; got {count}",
    ("plane", "coincide"): "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a "
    "plane needs 3 points not on a line",
    ("plane", "collinear"): "The {count} points are collinear: they do not determine a plane",
    ("circle", "few"): "A circle fit needs at least 3 points; got {count}",
    ("circle", "coincide"): "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a "
    "circle needs 3 points not on a line",
    ("circle", "collinear"): "The {count} points are collinear: they do not determine a circle",
    ("circle", "none"): "The points do not determine a circle",
    ("sphere", "few"): "A sphere fit needs at least 4 points; got {count}",
    ("sphere", "coincide"): "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a "
    "sphere needs 4 points not in a plane",
    ("sphere", "collinear"): "The {count} points are collinear: they do not determine a sphere",
    ("sphere", "coplanar"): "The {count} points are coplanar: they do not determine a sphere",
    ("sphere", "none"): "The points do not determine a sphere",
}


def _points(points, minimum: int, shape: str) -> np.ndarray:
    points, _ = as_float_array(points, "points")
    if len(points) < minimum:
        raise InsufficientInputError(MESSAGES[shape, "few"], count=len(points))
    return points


class _Frame:
    """Centroid, power-of-two scale and principal axes of a point set (rows of ``axes``,
    largest spread first), with its centred coordinates ``deviations (3, N)``."""

    def __init__(self, points: np.ndarray, shape: str):
        self.centroid, deviations = centred(points.T)
        with np.errstate(over="ignore", invalid="ignore"):
            scatter = deviations @ deviations.T
        require_finite_sums(scatter)
        if points_coincide(deviations.T):
            raise DegenerateGeometryError(
                MESSAGES[shape, "coincide"],
                count=len(points),
                x=points[0, 0],
                y=points[0, 1],
                z=points[0, 2],
            )
        eigenvalues, eigenvectors = np.linalg.eigh(scatter)
        self.eigenvalues = np.clip(eigenvalues[::-1], 0.0, None)
        self.count = len(points)
        spread = np.sqrt(self.eigenvalues[0] / self.count)
        self.scale = float(np.ldexp(1.0, int(np.round(np.log2(spread)))))
        self.deviations = deviations
        normal = canonical_sign(eigenvectors[:, 0])
        first = eigenvectors[:, 2]
        self.axes = np.stack((first, np.cross(normal, first), normal))
        self.shape = shape

    def coordinates(self) -> np.ndarray:
        """``(3, N)``: the scaled centred coordinates along the principal axes (the power
        of two scales the axes, so the product rounds as the unscaled one)."""
        return (self.axes / self.scale) @ self.deviations

    def require_spread(self, axis: int, kind: str) -> None:
        """Raise :class:`DegenerateGeometryError` when the points are flat along ``axis``."""
        if not self.eigenvalues[axis] > FLATNESS_TOLERANCE**2 * self.eigenvalues[0]:
            raise DegenerateGeometryError(MESSAGES[self.shape, kind], count=self.count)


def _plane(points: np.ndarray) -> PlaneFit:
    frame = _Frame(points, "plane")
    frame.require_spread(1, "collinear")
    coordinates = frame.coordinates()
    distances = coordinates[2]
    extent = np.stack((coordinates[:2].min(axis=1), coordinates[:2].max(axis=1)), 1)
    return PlaneFit(
        point=frame.centroid,
        normal=frame.axes[2],
        axes=frame.axes[:2],
        extent=extent * frame.scale,
        rms_distance=float(np.sqrt(distances @ distances / len(points)) * frame.scale),
        max_distance=float(np.max(np.abs(distances)) * frame.scale),
        eigenvalues=frame.eigenvalues,
        count=len(points),
    )


def _circle(points: np.ndarray) -> CircleFit:
    frame = _Frame(points, "circle")
    frame.require_spread(1, "collinear")
    coordinates = frame.coordinates()
    heights = coordinates[2]
    centre, radius, iterations, rms, largest = _hypersphere(coordinates[:2], "circle")
    centre_3d = frame.centroid + frame.scale * (centre @ frame.axes[:2])
    return CircleFit(
        centre=centre_3d,
        normal=frame.axes[2],
        radius=float(radius * frame.scale),
        axes=frame.axes[:2],
        rms_residual=rms * frame.scale,
        max_residual=largest * frame.scale,
        rms_plane_distance=float(np.sqrt(heights @ heights / len(points)) * frame.scale),
        iterations=iterations,
        count=len(points),
    )


def _sphere(points: np.ndarray) -> SphereFit:
    frame = _Frame(points, "sphere")
    frame.require_spread(1, "collinear")
    frame.require_spread(2, "coplanar")
    centre, radius, iterations, rms, largest = _hypersphere(frame.coordinates(), "sphere")
    return SphereFit(
        centre=frame.centroid + frame.scale * (centre @ frame.axes),
        radius=float(radius * frame.scale),
        rms_residual=rms * frame.scale,
        max_residual=largest * frame.scale,
        iterations=iterations,
        count=len(points),
    )


def _hypersphere(rows: np.ndarray, shape: str):
    """Centre ``(d,)``, radius, iteration count, RMS and largest absolute residual of the
    geometric fit to centred coordinates ``rows (d, N)`` of spread about 1: Kåsa's
    algebraic start, then Newton's method (Levenberg-Marquardt where it fails)."""
    centre, radius = _kasa(rows)
    centre, radius, iterations, sums = _refine(rows, centre, radius)
    if not (np.all(np.isfinite(centre)) and radius > 0.0 and np.isfinite(radius)):
        raise DegenerateGeometryError(MESSAGES[shape, "none"])
    count = rows.shape[1]
    return centre, radius, iterations, float(np.sqrt(sums.cost / count)), sums.largest


def _kasa(rows: np.ndarray) -> tuple[np.ndarray, float]:
    """Kåsa's algebraic fit: least squares for ``|x|² = 2 c·x + (r² - |c|²)``, solved from
    the moments of its normal equations (the design ``[x, 1]``, never formed)."""
    dimension, count = rows.shape
    squares = np.einsum("ij,ij->j", rows, rows)
    normal = np.empty((dimension + 1, dimension + 1))
    normal[:dimension, :dimension] = rows @ rows.T
    normal[:dimension, dimension] = normal[dimension, :dimension] = rows.sum(axis=1)
    normal[dimension, dimension] = count
    try:
        solution = np.linalg.solve(normal, np.append(rows @ squares, squares.sum()))
    except np.linalg.LinAlgError:
        solution = np.full(dimension + 1, np.nan)
    centre = 0.5 * solution[:dimension]
    return centre, float(np.sqrt(max(solution[dimension] + centre @ centre, 0.0)))


@dataclass(frozen=True)
class _Sums:
    """The sums over the points that a Newton step of the geometric fit needs, at one
    centre and radius: the Gram matrix ``gram (d+2, d+2)`` of the rows ``[uᵢ, 1, rᵢ]``
    (``uᵢ`` the unit vector from the centre, ``rᵢ`` the residual ``|xᵢ - c| - r``) and the
    curvature terms ``Σ (rᵢ/dᵢ) uᵢuᵢᵀ`` ``(d, d)`` and ``Σ rᵢ/dᵢ`` of the residuals."""

    gram: np.ndarray
    bending: np.ndarray
    bending_trace: float
    largest: float

    @property
    def cost(self) -> float:
        """``Σ rᵢ²``."""
        return float(self.gram[-1, -1])


# Points per block of the passes over the data: the block's few rows stay in the cache.
_BLOCK = 32768


def _sums(rows: np.ndarray, centre: np.ndarray, radius: float) -> _Sums:
    """:class:`_Sums` of ``rows (d, N)`` at ``centre (d,)`` and ``radius``: one pass over the
    data in blocks, the unit vectors and residuals never stored for all points (a point at
    the centre has the unit vector 0)."""
    dimension, count = rows.shape
    width = min(_BLOCK, count)
    block = np.empty((dimension + 2, width))
    block[dimension] = 1.0
    lengths, weights = np.empty(width), np.empty((dimension, width))
    gram = np.zeros((dimension + 2, dimension + 2))
    bending = np.zeros((dimension, dimension))
    bending_trace = largest = 0.0
    column = centre[:, np.newaxis]
    for start in range(0, count, width):
        size = min(width, count - start)
        part, units, residuals = block[:, :size], block[:dimension, :size], block[-1, :size]
        length, weight = lengths[:size], weights[:, :size]
        np.subtract(rows[:, start : start + size], column, out=units)
        np.einsum("ij,ij->j", units, units, out=length)
        np.sqrt(length, out=length)
        np.subtract(length, radius, out=residuals)
        if length.min() == 0.0:
            length[length == 0.0] = np.inf
        np.divide(1.0, length, out=length)
        units *= length
        gram += part @ part.T
        length *= residuals  # rᵢ / dᵢ
        bending_trace += length.sum()
        np.multiply(units, length, out=weight)
        bending += weight @ units.T
        largest = max(largest, residuals.max(), -residuals.min())
    return _Sums(gram, bending, float(bending_trace), float(largest))


def _refine(rows, centre, radius):
    """Minimise ``Σ (|xᵢ - c| - r)²`` from ``(c, r)``.

    Newton's method with the exact Hessian ``JᵀJ + Σ rᵢ ∇²rᵢ`` (``J = [-uᵢ, -1]``,
    ``∇²rᵢ = (I - uᵢuᵢᵀ)/dᵢ`` in the centre): quadratic convergence also for noisy points,
    so from the algebraic start two or three passes over the data reach rounding. Where the
    Hessian is not positive definite or a step does not decrease the cost (beyond its
    rounding), Levenberg-Marquardt (Gauss-Newton with damping) takes over.

    Stops when a step is below ``STEP_TOLERANCE`` of the size of ``(c, r)``; that step is
    taken (it changes the residuals below their rounding). Returns the centre, the radius,
    the passes over the data and the :class:`_Sums` there."""
    dimension = len(centre)
    sums = _sums(rows, centre, radius)
    damping = 0.0  # 0: Newton; otherwise the Levenberg-Marquardt damping
    for iteration in range(1, MAX_ITERATIONS + 1):
        gram = sums.gram
        normal = gram[: dimension + 1, : dimension + 1].copy()
        gradient = gram[: dimension + 1, dimension + 1]
        if damping == 0.0:
            normal[:dimension, :dimension] += sums.bending_trace * np.eye(dimension) - sums.bending
            step = _newton_step(normal, gradient)
            if step is None:
                damping = _INITIAL_DAMPING
        if damping > 0.0:
            step = np.linalg.solve(normal + damping * np.diag(np.diag(normal)), gradient)
        size = np.linalg.norm(centre) + radius
        if np.linalg.norm(step) <= STEP_TOLERANCE * size:
            return centre + step[:dimension], radius + step[dimension], iteration, sums
        trial = _sums(rows, centre + step[:dimension], radius + step[dimension])
        count = gram[dimension, dimension]
        # Near the minimum the cost changes below its rounding (each residual is off by
        # about eps × size): a step not worse than that is taken.
        if trial.cost <= sums.cost + _COST_ROUNDING * size * np.sqrt(sums.cost * count):
            centre, radius, sums = centre + step[:dimension], radius + step[dimension], trial
            if sums.cost == 0.0:
                return centre, radius, iteration, sums
            if damping > 0.0:
                # Levenberg-Marquardt has reached the region where Gauss-Newton works:
                # there Newton's method works too, and converges faster.
                damping = 0.0 if damping <= _NEWTON_AGAIN else damping / 10.0
        elif damping == 0.0:
            damping = _INITIAL_DAMPING
        elif damping < _MAX_DAMPING:
            damping *= 10.0
        else:
            return centre, radius, iteration, sums
    return centre, radius, MAX_ITERATIONS, sums


def _newton_step(hessian: np.ndarray, gradient: np.ndarray) -> np.ndarray | None:
    """The Newton step ``H⁻¹ g``, or None where ``H`` is not positive definite."""
    try:
        factor = np.linalg.cholesky(hessian)
    except np.linalg.LinAlgError:
        return None
    return np.linalg.solve(factor.T, np.linalg.solve(factor, gradient))


# -- RANSAC -----------------------------------------------------------------------------


def _plane_candidates(samples: np.ndarray) -> np.ndarray:
    """``(T, 4)``: unit normal and offset ``(n, -n·p₀)`` of the planes through ``(T, 3, 3)``."""
    normals = np.cross(samples[:, 1] - samples[:, 0], samples[:, 2] - samples[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, np.newaxis]
    return np.column_stack((normals, -np.einsum("ij,ij->i", normals, samples[:, 0])))


def _plane_distances(params: np.ndarray, rows: np.ndarray) -> np.ndarray:
    return np.abs(params[:, :3] @ rows + params[:, 3:])


def _circle_candidates(samples: np.ndarray) -> np.ndarray:
    """``(T, 7)``: centre, unit normal and radius of the circles through ``(T, 3, 3)``.

    The circumcentre ``p₀ + ((|a|² b - |b|² a) × (a × b)) / (2 |a × b|²)`` with
    ``a = p₁ - p₀`` and ``b = p₂ - p₀``.
    """
    start = samples[:, 0]
    a, b = samples[:, 1] - start, samples[:, 2] - start
    normal = np.cross(a, b)
    norm2 = np.einsum("ij,ij->i", normal, normal)
    weighted = (
        np.einsum("ij,ij->i", a, a)[:, np.newaxis] * b
        - np.einsum("ij,ij->i", b, b)[:, np.newaxis] * a
    )
    offset = np.cross(weighted, normal) / (2.0 * norm2[:, np.newaxis])
    radius = np.linalg.norm(offset, axis=1)
    return np.column_stack((start + offset, normal / np.sqrt(norm2)[:, np.newaxis], radius))


def _circle_distances(params: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``(T, S)``: 3D distances of the points ``rows (3, S)`` to the circles ``params (T, 7)``,
    from the height ``h`` along the normal and the squared distance ``|o|²`` to the centre:
    ``sqrt(h² + (sqrt(|o|² - h²) - r)²)`` (no in-plane offsets formed)."""
    offsets = rows[np.newaxis] - params[:, :3, np.newaxis]  # (T, 3, S)
    heights = (params[:, np.newaxis, 3:6] @ offsets)[:, 0]
    heights *= heights
    squares = np.einsum("tjs,tjs->ts", offsets, offsets)
    squares -= heights
    radial = np.sqrt(np.maximum(squares, 0.0, out=squares), out=squares)
    radial -= params[:, 6:7]
    radial *= radial
    radial += heights
    return np.sqrt(radial, out=radial)


def _sphere_candidates(samples: np.ndarray) -> np.ndarray:
    """``(T, 4)``: centre and radius of the spheres through ``(T, 4, 3)``, by Cramer's rule
    on ``2 aᵢ · c' = |aᵢ|²`` with ``aᵢ = pᵢ - p₀`` and ``c' = c - p₀``."""
    start = samples[:, 0]
    a1, a2, a3 = (samples[:, index] - start for index in (1, 2, 3))
    squares = [np.einsum("ij,ij->i", a, a)[:, np.newaxis] for a in (a1, a2, a3)]
    cross23, cross31, cross12 = np.cross(a2, a3), np.cross(a3, a1), np.cross(a1, a2)
    determinant = 2.0 * np.einsum("ij,ij->i", a1, cross23)[:, np.newaxis]
    offset = (squares[0] * cross23 + squares[1] * cross31 + squares[2] * cross12) / determinant
    return np.column_stack((start + offset, np.linalg.norm(offset, axis=1)))


def _sphere_distances(params: np.ndarray, rows: np.ndarray) -> np.ndarray:
    offsets = rows[np.newaxis] - params[:, :3, np.newaxis]  # (T, 3, S)
    lengths = np.sqrt(np.einsum("tjs,tjs->ts", offsets, offsets))
    lengths -= params[:, 3:4]
    return np.abs(lengths, out=lengths)


@dataclass(frozen=True)
class _Model:
    """What RANSAC needs of a shape: minimal sample size, candidates from samples,
    distances of points to candidates, the least-squares fit and its parameters."""

    size: int
    candidates: object
    distances: object
    fit: object
    params: object


def _plane_params(fit: PlaneFit, origin: np.ndarray) -> np.ndarray:
    return np.append(fit.normal, -fit.normal @ (fit.point - origin))


_PLANE = _Model(3, _plane_candidates, _plane_distances, fit_plane, _plane_params)
_CIRCLE = _Model(
    3,
    _circle_candidates,
    _circle_distances,
    fit_circle,
    lambda fit, origin: np.concatenate((fit.centre - origin, fit.normal, [fit.radius])),
)
_SPHERE = _Model(
    4,
    _sphere_candidates,
    _sphere_distances,
    fit_sphere,
    lambda fit, origin: np.append(fit.centre - origin, fit.radius),
)


def _ransac(points: np.ndarray, model: _Model, threshold: float | None):
    """RANSAC with a fixed seed, then least-squares refits of the inliers (module notes)."""
    frame_origin, local = centred(points.T)  # (3, N)
    spread = float(np.sqrt(np.einsum("ij,ij->", local, local) / len(points)))
    require_finite_sums(spread)
    rng = np.random.default_rng(RANSAC_SEED)
    samples = rng.integers(0, len(points), (RANSAC_TRIALS, model.size))
    subset = local[:, rng.integers(0, len(points), min(RANSAC_SUBSET, len(points)))]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        candidates = model.candidates(local[:, samples].transpose(1, 2, 0))
        distances = model.distances(candidates, subset)
    usable = np.all(np.isfinite(candidates), axis=1)
    if not np.any(usable):
        return model.fit(points)  # no sample determines the shape: the plain fit says why
    given = threshold is not None and threshold > 0.0
    if given:
        costs = np.minimum(distances, threshold) ** 2
        costs = costs.sum(axis=1)
    else:
        costs = np.median(distances, axis=1)
    costs[~usable] = np.inf
    best = candidates[int(np.argmin(costs))]
    all_distances = model.distances(best[np.newaxis], local)[0]
    floor = _THRESHOLD_FLOOR * spread
    limit = (
        threshold
        if given
        else max(_INLIER_SIGMAS * _MAD_TO_SIGMA * np.median(all_distances), floor)
    )
    for _ in range(REFIT_ROUNDS):
        inliers = all_distances <= limit
        fit = model.fit(points[inliers])
        all_distances = model.distances(model.params(fit, frame_origin)[np.newaxis], local)[0]
        if not given:
            limit = max(_INLIER_SIGMAS * np.sqrt(np.mean(all_distances[inliers] ** 2)), floor)
    inliers = all_distances <= limit
    fit = model.fit(points[inliers])
    return _with_inliers(fit, inliers, float(limit))


def _with_inliers(fit, inliers: np.ndarray, threshold: float):
    values = dict(fit.__dict__, inliers=inliers, threshold=threshold)
    return type(fit)(**values)
