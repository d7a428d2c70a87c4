# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Least-squares line fits: ordinary ``y = a x + b`` and orthogonal (total) in 3D.

Ordinary least squares (OLS) minimises the vertical residuals ``Σ (a xᵢ + b - yᵢ)²``;
setting both partial derivatives to zero gives, from centred sums (references.md,
"Least squares"): ``a = Sxy / Sxx`` and ``b = ȳ - a x̄`` with ``Sxx = Σ (xᵢ - x̄)²`` and
``Sxy = Σ (xᵢ - x̄)(yᵢ - ȳ)``. It cannot represent a vertical line: all ``xᵢ`` equal, that is each within
``ZERO_LENGTH`` of ``x̄`` (:mod:`.tolerances`: the rule for coincident points).

Orthogonal (total) least squares minimises the perpendicular distances in 3D: the line
passes through the centroid along the eigenvector of the largest eigenvalue of the
scatter matrix ``Σ (pᵢ - p̄)(pᵢ - p̄)ᵀ`` (Pearson 1901; Golub & Van Loan, *Matrix
Computations*, §6.3). The ratio ``λ₂ / λ₁`` of the two largest eigenvalues says how well
the direction is defined: 0 for collinear points, 1 when no direction is preferred.
Coincident points (each within ``ZERO_LENGTH`` = 1e-6 of the centroid, the core's one
rule) define no line.

Both fits centre the data before any product is formed, and centre it in two steps:
first subtract the first point (exact for data far from the origin with a small spread,
by Sterbenz's lemma), then the mean of those differences. So coordinates like 1e8 plus
a spread of a few units keep all their digits, where the uncentred normal equations, or
even ``x - mean(x)`` of the raw data, lose them.
"""

from dataclasses import dataclass

import numpy as np

from ._arrays import (
    as_float_array,
    as_float_vector,
    canonical_sign,
    centred,
    format_number,
    require_finite_sums,
)
from .errors import DegenerateGeometryError, InsufficientInputError
from .tolerances import is_zero_length, points_coincide

# The coordinate planes for fit_line_in_plane: the axes playing x, y and the depth.
PLANE_AXES = {"XY": (0, 1, 2), "XZ": (0, 2, 1), "YZ": (1, 2, 0)}
AXIS_NAMES = "xyz"


@dataclass(frozen=True)
class LineFit2D:
    """The ordinary least-squares line ``y = slope x + intercept``.

    ``centroid`` is ``(x̄, ȳ)``, which the line passes through; ``x_range`` the smallest
    and largest x of the points. Residuals are vertical: ``yᵢ - (a xᵢ + b)``.
    """

    slope: float
    intercept: float
    angle_degrees: float
    rms_residual: float
    max_residual: float
    r_squared: float
    centroid: np.ndarray
    x_range: np.ndarray
    count: int

    def predict(self, x) -> np.ndarray:
        """The line's y at ``x`` (any shape), as ``ȳ + a (x - x̄)``: exact near the data."""
        x = np.asarray(x, dtype=np.float64)
        return self.centroid[1] + self.slope * (x - self.centroid[0])

    @property
    def endpoints(self) -> np.ndarray:
        """``(2, 2)``: the points of the line above the smallest and the largest x."""
        return np.column_stack([self.x_range, self.predict(self.x_range)])

    def equation(self, x_name: str = "x", y_name: str = "y") -> str:
        """The line as text, e.g. ``"y = 1.5 x - 1"`` (6 significant digits)."""
        text = f"{y_name} = {format_number(self.slope)} {x_name}"
        if self.intercept != 0.0:
            sign = "-" if self.intercept < 0 else "+"
            text += f" {sign} {format_number(abs(self.intercept))}"
        return text


@dataclass(frozen=True)
class LineFit3D:
    """The orthogonal least-squares line ``X(t) = centroid + t direction``.

    ``direction`` is a unit vector whose largest component is positive (ties within a
    relative 1e-9 go to the first axis, x before y before z). ``eigenvalues`` of the
    scatter matrix are in descending order; ``eigenvalue_ratio = λ₂ / λ₁`` lies in
    ``[0, 1]``. ``t_range`` spans the parameters of the points' projections.
    """

    centroid: np.ndarray
    direction: np.ndarray
    rms_distance: float
    max_distance: float
    eigenvalues: np.ndarray
    eigenvalue_ratio: float
    t_range: np.ndarray
    count: int

    @property
    def point(self) -> np.ndarray:
        """A point of the line: the centroid."""
        return self.centroid

    @property
    def endpoints(self) -> np.ndarray:
        """``(2, 3)``: the projections of the two extreme points onto the line."""
        return self.centroid + self.t_range[:, np.newaxis] * self.direction

    def feet(self, points) -> np.ndarray:
        """``(N, 3)``: the orthogonal projections of ``points (N, 3)`` onto the line."""
        points, _ = as_float_array(points, "points")
        t = (points - self.centroid) @ self.direction
        return self.centroid + t[:, np.newaxis] * self.direction

    def equation(self) -> str:
        """The line in parametric form: ``"X(t) = (x, y, z) + t (u, v, w)"``."""
        return f"X(t) = {_vector(self.centroid)} + t {_vector(self.direction)}"


@dataclass(frozen=True)
class PlaneLineFit:
    """``y = a x + b`` fitted to 3D points in a coordinate plane (``"XY"``, ``"XZ"``, ``"YZ"``).

    The plane's first axis plays x and its second y (in ``"XZ"``: ``z = a x + b``). The
    3D line lies in the plane parallel to the chosen one through the points' mean depth
    (third coordinate), so for points in that plane it passes through them. Residuals
    stay vertical: a point's foot keeps its x and its depth and lies on the line's y.
    """

    plane: str
    line: LineFit2D
    depth: float

    def _embed(self, x, y, depth) -> np.ndarray:
        first, second, third = PLANE_AXES[self.plane]
        x = np.asarray(x, dtype=np.float64)
        points = np.empty((*x.shape, 3))
        points[..., first] = x
        points[..., second] = y
        points[..., third] = depth
        return points

    @property
    def point(self) -> np.ndarray:
        """``(3,)``: the centroid of the points in the plane, at the mean depth."""
        return self._embed(self.line.centroid[0], self.line.centroid[1], self.depth)

    @property
    def direction(self) -> np.ndarray:
        """``(3,)``: the unit direction ``(1, a) / √(1 + a²)`` of the line in the plane."""
        unit = np.array([1.0, self.line.slope]) / np.hypot(1.0, self.line.slope)
        return self._embed(unit[0], unit[1], 0.0)

    @property
    def endpoints(self) -> np.ndarray:
        """``(2, 3)``: the line above the smallest and the largest x, at the mean depth."""
        ends = self.line.endpoints
        return self._embed(ends[:, 0], ends[:, 1], self.depth)

    def feet(self, points) -> np.ndarray:
        """``(N, 3)``: each point moved along the plane's y axis onto the line."""
        points, _ = as_float_array(points, "points")
        first, _, third = PLANE_AXES[self.plane]
        x = points[:, first]
        return self._embed(x, self.line.predict(x), points[:, third])

    def equation(self) -> str:
        """The line with the plane's axis names, e.g. ``"z = 0.5 x + 2"`` for ``"XZ"``."""
        first, second, _ = PLANE_AXES[self.plane]
        return self.line.equation(AXIS_NAMES[first], AXIS_NAMES[second])


def fit_line_2d(x, y) -> LineFit2D:
    """Ordinary least squares ``y = a x + b`` through the points ``(xᵢ, yᵢ)``.

    When all y are equal the line ``y = ȳ`` fits every point exactly and R² is defined as 1.

    Parameters
    ----------
    x, y : array_like, shape (N,)
        The coordinates of the points, ``N >= 2``.

    Returns
    -------
    LineFit2D
        The slope a, the intercept b, the angle of the line to the x axis in degrees
        (``atan a``, in ``(-90, 90)``), the RMS and the largest absolute vertical residual,
        and ``R² = 1 - SSres / Syy`` (the share of the variance of y the line explains, in
        ``[0, 1]``).

    Raises
    ------
    InsufficientInputError
        For fewer than 2 points.
    DegenerateGeometryError
        When all x are equal, each within ``ZERO_LENGTH`` of their mean (a vertical
        line: use :func:`fit_line_3d`).
    NonFiniteInputError
        For NaN or infinity (or sums that overflow).
    ValueError
        When ``x`` and ``y`` differ in length.
    """
    x, _ = as_float_vector(x, "x")
    y, _ = as_float_vector(y, "y")
    if x.shape != y.shape:
        raise ValueError(f"x and y must have the same length, not {x.size} and {y.size}")
    _require_count(x.size)
    centroid, (dx, dy) = centred(np.stack([x, y]))
    with np.errstate(over="ignore", invalid="ignore"):
        sxx, sxy, syy = dx @ dx, dx @ dy, dy @ dy
    require_finite_sums(sxx, sxy, syy)
    if np.all(is_zero_length(np.abs(dx))):
        raise DegenerateGeometryError(
            "All {count} points have the same x = {x:.6g}: the line is vertical, which "
            "y = a x + b cannot represent; use the orthogonal fit instead",
            count=x.size,
            x=x[0],
        )
    slope = sxy / sxx
    residuals = dy - slope * dx
    ss_res = residuals @ residuals
    r_squared = 1.0 if syy == 0.0 else min(max(1.0 - ss_res / syy, 0.0), 1.0)
    return LineFit2D(
        slope=float(slope),
        intercept=float(centroid[1] - slope * centroid[0]),
        angle_degrees=float(np.degrees(np.arctan(slope))),
        rms_residual=float(np.sqrt(ss_res / x.size)),
        max_residual=float(np.max(np.abs(residuals))),
        r_squared=float(r_squared),
        centroid=centroid,
        x_range=np.array([x.min(), x.max()]),
        count=x.size,
    )


def fit_line_3d(points) -> LineFit3D:
    """Orthogonal (total) least-squares line through 3D points.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        The points, ``N >= 2``.

    Returns
    -------
    LineFit3D
        The centroid ``(3,)``, the unit direction ``(3,)`` (largest eigenvector of the
        scatter matrix, sign chosen so its largest component is positive), the RMS and the
        largest perpendicular distance of the points to the line, the scatter matrix's
        eigenvalues ``(3,)`` (descending), their ratio ``λ₂ / λ₁`` and the parameter range
        ``(2,)`` of the projections.

    Raises
    ------
    InsufficientInputError
        For fewer than 2 points.
    DegenerateGeometryError
        When all points coincide: each lies within ``ZERO_LENGTH`` (1e-6, see
        :mod:`.tolerances`) of their centroid.
    NonFiniteInputError
        For NaN or infinity (or sums that overflow).
    """
    points, _ = as_float_array(points, "points")
    _require_count(len(points))
    centroid, deviations = centred(points.T)
    with np.errstate(over="ignore", invalid="ignore"):
        scatter = deviations @ deviations.T
    require_finite_sums(scatter)
    if points_coincide(deviations.T):
        raise DegenerateGeometryError(
            "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a line needs at "
            "least 2 distinct points",
            count=len(points),
            x=points[0, 0],
            y=points[0, 1],
            z=points[0, 2],
        )
    eigenvalues, eigenvectors = np.linalg.eigh(scatter)
    eigenvalues = np.clip(eigenvalues[::-1], 0.0, None)
    direction = canonical_sign(eigenvectors[:, -1])
    t = direction @ deviations
    offsets = deviations - direction[:, np.newaxis] * t
    distances_squared = np.einsum("ij,ij->j", offsets, offsets)
    return LineFit3D(
        centroid=centroid,
        direction=direction,
        rms_distance=float(np.sqrt(distances_squared.mean())),
        max_distance=float(np.sqrt(distances_squared.max())),
        eigenvalues=eigenvalues,
        eigenvalue_ratio=float(eigenvalues[1] / eigenvalues[0]),
        t_range=np.array([t.min(), t.max()]),
        count=len(points),
    )


def fit_line_in_plane(points, plane: str = "XY") -> PlaneLineFit:
    """:func:`fit_line_2d` on two coordinates of 3D points, chosen by ``plane``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        The points, ``N >= 2``.
    plane : {"XY", "XZ", "YZ"}, optional
        ``"XY"`` fits y = a x + b, ``"XZ"`` z = a x + b, ``"YZ"`` z = a y + b.

    Returns
    -------
    PlaneLineFit
        The 2D fit, with the plane and the points' mean depth along the third axis.

    Raises
    ------
    InsufficientInputError, DegenerateGeometryError, NonFiniteInputError
        As :func:`fit_line_2d`; a vertical line here means all points share the plane's
        first coordinate.
    ValueError
        For an unknown ``plane``.
    """
    if plane not in PLANE_AXES:
        raise ValueError(f"plane must be one of {sorted(PLANE_AXES)}, not {plane!r}")
    points, _ = as_float_array(points, "points")
    first, second, third = PLANE_AXES[plane]
    line = fit_line_2d(points[:, first], points[:, second])
    depth, _ = centred(points[np.newaxis, :, third])
    return PlaneLineFit(plane=plane, line=line, depth=float(depth[0]))


def line_mesh_arrays(endpoints, points=None, feet=None) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and edges of a fitted line for an edge mesh.

    Parameters
    ----------
    endpoints : array_like, shape (2, 3)
        The ends of the drawn line; edge 0 joins them.
    points, feet : array_like, shape (N, 3), optional
        Points and their feet on the line; edge ``1 + i`` joins point i to its foot (the
        residual).

    Returns
    -------
    vertices : numpy.ndarray, shape (V, 3)
        ``V = 2`` or ``2 + 2 N``.
    edges : numpy.ndarray of int32, shape (E, 2)
        ``E = 1`` or ``1 + N``.

    Raises
    ------
    NonFiniteInputError
        For NaN or infinity.
    """
    endpoints, _ = as_float_array(endpoints, "endpoints")
    if points is None:
        return endpoints, np.array([[0, 1]], dtype=np.int32)
    points, _ = as_float_array(points, "points")
    feet, _ = as_float_array(feet, "feet")
    count = len(points)
    starts = np.arange(2, 2 + count, dtype=np.int32)
    edges = np.vstack([[[0, 1]], np.column_stack([starts, starts + count])]).astype(np.int32)
    return np.vstack([endpoints, points, feet]), edges


def _require_count(count: int) -> None:
    if count < 2:
        raise InsufficientInputError(
            "A line fit needs at least 2 points; got {count}", count=int(count)
        )


def _vector(values) -> str:
    return "(" + ", ".join(format_number(v) for v in values) + ")"
