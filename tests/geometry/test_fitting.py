# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Plane, circle and sphere fits against exact references: integer points on circles and
spheres (Pythagorean triples, exact in float64 even 1e8 from the origin), mpmath
eigenvectors of the exact scatter matrix (planes), the first-order optimality of the
geometric fit evaluated in mpmath (circles, spheres), robust fits with gross outliers,
bad input and hypothesis properties."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from addon.geometry import (
    DegenerateGeometryError,
    InsufficientInputError,
    NonFiniteInputError,
    fit_circle,
    fit_plane,
    fit_sphere,
    fitting,
)

EPS = np.finfo(np.float64).eps
# The 12 integer points of x² + y² = 25.
CIRCLE_5 = np.array(
    [(3, 4), (4, 3), (5, 0), (4, -3), (3, -4), (0, -5), (-3, -4), (-4, -3), (-5, 0), (-4, 3),
     (-3, 4), (0, 5)], dtype=float)  # fmt: skip
# Integer points of x² + y² + z² = 9: the permutations of (±1, ±2, ±2) and (±3, 0, 0).
SPHERE_3 = np.array(
    sorted(
        {
            tuple(s * v for s, v in zip(signs, perm, strict=True))
            for perm in ((1, 2, 2), (2, 1, 2), (2, 2, 1), (3, 0, 0), (0, 3, 0), (0, 0, 3))
            for signs in np.ndindex(2, 2, 2)
            for signs in [tuple(1 - 2 * b for b in signs)]
        }
    ),
    dtype=float,
)
# Orthogonal integer vectors of length 3: a tilted frame with exact coordinates.
U, V, N = np.array([1.0, 2, 2]), np.array([2.0, 1, -2]), np.array([2.0, -2, 1])


def unit_circle_points(centre, normal, radius, angles):
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0, 0] if abs(normal[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    angles = np.asarray(angles)[:, np.newaxis]
    return np.asarray(centre) + radius * (np.cos(angles) * u + np.sin(angles) * v)


def sphere_points(centre, radius, count, seed=0):
    directions = np.random.default_rng(seed).normal(size=(count, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, np.newaxis]
    return np.asarray(centre) + radius * directions


def smallest_eigenvector_mpmath(points, digits=50):
    """The unit normal of the total least-squares plane: exact centroid and scatter matrix
    (fractions), then the eigen-decomposition in mpmath."""
    rows = [[Fraction(float(v)) for v in p] for p in points]
    n = len(rows)
    centroid = [sum(r[k] for r in rows) / n for k in range(3)]
    centred = [[r[k] - centroid[k] for k in range(3)] for r in rows]
    scatter = [[sum(c[i] * c[j] for c in centred) for j in range(3)] for i in range(3)]
    with mpmath.workdps(digits):
        matrix = mpmath.matrix(
            [[mpmath.mpf(v.numerator) / v.denominator for v in r] for r in scatter]
        )
        values, vectors = mpmath.eigsy(matrix)
        smallest = min(range(3), key=lambda k: values[k])
        normal = np.array([float(vectors[i, smallest]) for i in range(3)])
        rms = float(mpmath.sqrt(values[smallest] / n))
    return np.array([float(c) for c in centroid]), normal, rms


def geometric_gradient_mpmath(points, centre, radius, digits=40):
    """``(Σ rᵢ uᵢ, Σ rᵢ)`` in mpmath: zero at the minimum of ``Σ rᵢ²`` with ``rᵢ = |pᵢ - c| - r``
    (the first-order conditions of the geometric fit), and the RMS residual."""
    with mpmath.workdps(digits):
        c = [mpmath.mpf(float(v)) for v in centre]
        r = mpmath.mpf(float(radius))
        gradient = [mpmath.mpf(0)] * (len(c) + 1)
        total = mpmath.mpf(0)
        for p in points:
            offset = [mpmath.mpf(float(v)) - cv for v, cv in zip(p, c, strict=True)]
            length = mpmath.sqrt(sum(o * o for o in offset))
            residual = length - r
            total += residual**2
            for k, o in enumerate(offset):
                gradient[k] += residual * o / length
            gradient[-1] += residual
        return [float(g) for g in gradient], float(mpmath.sqrt(total / len(points)))


def assert_parallel(u, v, tolerance):
    assert np.linalg.norm(np.cross(u, v)) <= tolerance * np.linalg.norm(u) * np.linalg.norm(v)


# --- planes ----------------------------------------------------------------------------


def test_plane_through_a_unit_square_by_hand():
    fit = fit_plane([(0, 0, 2), (1, 0, 2), (1, 1, 2), (0, 1, 2)])
    np.testing.assert_array_equal(fit.normal, [0, 0, 1])
    np.testing.assert_array_equal(fit.point, [0.5, 0.5, 2])
    assert fit.rms_distance == fit.max_distance == 0.0
    assert fit.count == 4 and fit.inliers is None
    assert fit.equation() == "0 x + 0 y + 1 z = 2"
    np.testing.assert_allclose(np.sort(np.abs(fit.corners - fit.point), axis=0)[-1], [0.5, 0.5, 0])


def test_plane_distances_of_a_tilted_box_by_hand():
    # Points ±1 along the normal (2, -2, 1)/3 and spread in the plane: distances ±1.
    points = np.array([3 * U + N / 3, -3 * U + N / 3, 3 * V - N / 3, -3 * V - N / 3]) + 7.0
    fit = fit_plane(points)
    np.testing.assert_allclose(fit.normal, N / 3, atol=4 * EPS)
    assert fit.rms_distance == pytest.approx(1.0, rel=8 * EPS)
    np.testing.assert_allclose(np.abs(fit.distances(points)), 1.0, rtol=8 * EPS)


@pytest.mark.parametrize("seed", range(4))
def test_plane_matches_mpmath(seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(30, 3)) * [5.0, 2.0, 0.3] @ np.linalg.qr(rng.normal(size=(3, 3)))[0]
    centroid, normal, rms = smallest_eigenvector_mpmath(points)
    fit = fit_plane(points + 0.0)
    np.testing.assert_allclose(fit.point, centroid, rtol=1e-15, atol=1e-15)
    assert_parallel(fit.normal, normal, 1e-14)
    assert fit.rms_distance == pytest.approx(rms, rel=1e-13)


def test_points_on_a_plane_far_from_the_origin_lose_nothing():
    grid = np.array([(a, b) for a in range(-3, 4) for b in range(-2, 3)], dtype=float)
    points = 1e8 + grid[:, :1] * U + grid[:, 1:] * V  # exact integer coordinates
    fit = fit_plane(points)
    np.testing.assert_array_equal(fit.point, [1e8, 1e8, 1e8])
    np.testing.assert_allclose(fit.normal, N / 3, atol=2 * EPS)
    assert fit.max_distance <= 1e-15 * 9


def test_plane_fit_is_exact_for_random_points_on_a_random_plane():
    rng = np.random.default_rng(5)
    normal = rng.normal(size=3)
    normal /= np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    ab = rng.uniform(-4, 4, (200, 2))
    points = np.array([3.0, -1, 2]) + ab[:, :1] * u + ab[:, 1:] * v
    fit = fit_plane(points)
    assert_parallel(fit.normal, normal, 1e-15)
    assert fit.max_distance <= 8 * EPS * 4


@pytest.mark.parametrize("points", [[(0, 0, 0), (1, 1, 1)], [], [(1, 2, 3)]])
def test_too_few_points_for_a_plane(points):
    with pytest.raises(InsufficientInputError, match="plane fit needs at least 3 points"):
        fit_plane(np.reshape(points, (-1, 3)))


def test_collinear_points_are_no_plane():
    with pytest.raises(DegenerateGeometryError, match="5 points are collinear"):
        fit_plane(np.outer(np.arange(5.0), [1, 2, 3]) + 1e3)


def test_float32_collinear_points_are_no_plane():
    points = (np.outer(np.linspace(-1, 1, 7), [0.3, 0.5, 0.7]) + 1.5).astype(np.float32)
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        fit_plane(points.astype(np.float64))


def test_coincident_points_are_no_plane():
    with pytest.raises(DegenerateGeometryError, match=r"All 4 points coincide at \(1, 2, 3\)"):
        fit_plane([(1, 2, 3)] * 4)


def test_non_finite_points_are_an_error():
    with pytest.raises(NonFiniteInputError, match="points contains 1 non-finite"):
        fit_plane([(0, 0, 0), (1, 0, 0), (0, np.nan, 0)])


def test_overflow_is_an_error_not_garbage():
    with pytest.raises(NonFiniteInputError, match="overflow"):
        fit_plane([(0, 0, 0), (1e300, 0, 0), (0, 1e300, 0)])


# --- circles ---------------------------------------------------------------------------


def test_integer_circle_far_from_the_origin_is_exact():
    centre = np.array([1e8, -1e8, 1e8])
    points = centre + CIRCLE_5[:, :1] * U + CIRCLE_5[:, 1:] * V  # radius 15, exact coordinates
    fit = fit_circle(points)
    np.testing.assert_array_equal(fit.centre, centre)
    assert fit.radius == pytest.approx(15.0, rel=1e-15)
    np.testing.assert_allclose(fit.normal, N / 3, atol=2 * EPS)
    assert fit.rms_residual <= 4 * EPS * 15 and fit.rms_plane_distance <= 4 * EPS * 15


@pytest.mark.parametrize(
    ("arc", "radius"), [(2 * np.pi, 1.0), (np.pi, 1e-3), (0.5, 40.0), (0.05, 2.0)]
)
def test_points_on_a_circle_give_its_parameters(arc, radius):
    centre, normal = np.array([0.3, -2.0, 5.0]), np.array([0.2, -0.7, 0.4])
    angles = np.random.default_rng(1).uniform(0, arc, 25)
    points = unit_circle_points(centre, normal, radius, angles)
    fit = fit_circle(points)
    # A short arc leaves the centre less well conditioned: 1e-12 relative, times 1/arc².
    tolerance = 1e-12 * max(1.0, 1.0 / arc**2)
    np.testing.assert_allclose(fit.centre, centre, atol=tolerance * radius)
    assert fit.radius == pytest.approx(radius, rel=tolerance)
    assert_parallel(fit.normal, normal, 1e-12 / arc)
    assert fit.rms_residual <= 8 * EPS * (radius + np.linalg.norm(centre))


def test_three_points_give_their_circumcircle():
    # The right triangle (0, 0), (6, 0), (0, 8): its hypotenuse is a diameter.
    fit = fit_circle([(0, 0, 1), (6, 0, 1), (0, 8, 1)])
    np.testing.assert_allclose(fit.centre, [3, 4, 1], atol=8 * EPS)
    assert fit.radius == pytest.approx(5.0, rel=4 * EPS)


@pytest.mark.parametrize("seed", range(3))
def test_noisy_circle_satisfies_the_optimality_conditions_in_mpmath(seed):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0, 4.0, 40)
    points = unit_circle_points([1, 2, 3], [0, 0, 1], 2.0, angles)
    points[:, :2] += 0.05 * rng.normal(size=(40, 2))
    fit = fit_circle(points)
    gradient, rms = geometric_gradient_mpmath(points[:, :2], fit.centre[:2], fit.radius)
    assert np.max(np.abs(gradient)) <= 1e-12 * len(points)
    assert fit.rms_residual == pytest.approx(rms, rel=1e-12)
    # Any other circle has a larger sum of squared residuals.
    for delta in np.eye(3) * 1e-4:
        assert _cost(points[:, :2], fit.centre[:2] + delta[:2], fit.radius + delta[2]) > _cost(
            points[:, :2], fit.centre[:2], fit.radius
        )


def test_noisy_fits_converge_in_three_passes_over_the_data():
    """Newton's method converges quadratically for noisy points too: from Kåsa's start
    (off by about noise²/radius) the second step is below 1e-8 and the third at rounding
    (Gauss-Newton, linear at a rate of (noise/radius)², needs four or five)."""
    rng = np.random.default_rng(5)
    angles = rng.uniform(0, 2 * np.pi, 20000)
    ring = unit_circle_points([1e3, -2e3, 5e2], [1, 2, 3], 3.0, angles)
    assert fit_circle(ring + 0.03 * rng.normal(size=ring.shape)).iterations == 3
    ball = sphere_points([1e3, -2e3, 5e2], 3.0, 20000, seed=6)
    assert fit_sphere(ball + 0.03 * rng.normal(size=ball.shape)).iterations == 3


@pytest.mark.parametrize(("count", "noise", "seed"), [(14, 0.3, 1), (13, 0.1, 6), (25, 1.0, 3)])
def test_noisy_short_arcs_reach_the_minimum_where_newton_needs_help(count, noise, seed):
    """Points scattered across a short arc (0.1 to 1 rad, noise up to the radius): at
    Kåsa's start the Hessian is not positive definite or Newton's step raises the cost,
    so Levenberg-Marquardt takes over until Newton works; the result still meets the
    first-order conditions in mpmath."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0, 0.1 if noise < 1 else 1.0, count)
    points = unit_circle_points([0, 0, 0], [0, 0, 1], 1.0, angles)
    points[:, :2] += noise * rng.normal(size=(count, 2))
    fit = fit_circle(points)
    gradient, rms = geometric_gradient_mpmath(points[:, :2], fit.centre[:2], fit.radius)
    scale = fit.radius + np.linalg.norm(fit.centre)
    assert np.max(np.abs(gradient)) <= 1e-12 * count * scale
    assert fit.rms_residual == pytest.approx(rms, rel=1e-12)


def test_levenberg_marquardt_alone_reaches_the_same_minimum(monkeypatch):
    """With Newton's step refused everywhere, the damped Gauss-Newton steps find the
    same circle (the fallback is a complete method on its own)."""
    rng = np.random.default_rng(2)
    points = unit_circle_points([1, 2, 3], [0, 0, 1], 2.0, rng.uniform(0, 4.0, 40))
    points[:, :2] += 0.05 * rng.normal(size=(40, 2))
    newton = fit_circle(points)
    monkeypatch.setattr(fitting, "_newton_step", lambda hessian, gradient: None)
    damped = fit_circle(points)
    assert damped.iterations > newton.iterations
    np.testing.assert_allclose(damped.centre, newton.centre, atol=1e-12)
    assert damped.radius == pytest.approx(newton.radius, rel=1e-12)


def _cost(points, centre, radius):
    return np.sum((np.linalg.norm(points - centre, axis=1) - radius) ** 2)


def test_too_few_points_for_a_circle():
    with pytest.raises(InsufficientInputError, match="circle fit needs at least 3 points; got 2"):
        fit_circle([(0, 0, 0), (1, 0, 0)])


def test_collinear_points_are_no_circle():
    with pytest.raises(DegenerateGeometryError, match=r"4 points are collinear: .* a circle"):
        fit_circle(np.outer(np.arange(4.0), [1, 1, 0]))


# --- spheres ---------------------------------------------------------------------------


def test_integer_sphere_far_from_the_origin_is_exact():
    centre = np.array([1e8, 2e8, -3e8])
    fit = fit_sphere(centre + SPHERE_3)
    np.testing.assert_array_equal(fit.centre, centre)
    assert fit.radius == pytest.approx(3.0, rel=1e-15)
    assert fit.rms_residual <= 4 * EPS * 3


@pytest.mark.parametrize(("count", "radius"), [(4, 1.0), (50, 1e-4), (500, 3e3)])
def test_points_on_a_sphere_give_its_parameters(count, radius):
    centre = np.array([-4.0, 0.5, 2.0]) * radius
    points = sphere_points(centre, radius, count, seed=count)
    fit = fit_sphere(points)
    np.testing.assert_allclose(fit.centre, centre, atol=1e-12 * radius)
    assert fit.radius == pytest.approx(radius, rel=1e-12)
    assert fit.rms_residual <= 1e-14 * radius


def test_points_on_a_spherical_cap_give_the_sphere():
    directions = sphere_points([0, 0, 0], 1.0, 400, seed=3)
    cap = directions[directions[:, 2] > 0.8]  # a cap of half-angle 37°
    fit = fit_sphere(5.0 * cap + [1, 2, 3])
    np.testing.assert_allclose(fit.centre, [1, 2, 3], atol=1e-11)
    assert fit.radius == pytest.approx(5.0, rel=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_noisy_sphere_satisfies_the_optimality_conditions_in_mpmath(seed):
    rng = np.random.default_rng(seed)
    points = sphere_points([0.5, -1, 2], 3.0, 60, seed) + 0.02 * rng.normal(size=(60, 3))
    fit = fit_sphere(points)
    gradient, rms = geometric_gradient_mpmath(points, fit.centre, fit.radius)
    assert np.max(np.abs(gradient)) <= 1e-12 * len(points)
    assert fit.rms_residual == pytest.approx(rms, rel=1e-12)


def test_too_few_points_for_a_sphere():
    with pytest.raises(InsufficientInputError, match="sphere fit needs at least 4 points; got 3"):
        fit_sphere([(0, 0, 0), (1, 0, 0), (0, 1, 0)])


def test_coplanar_points_are_no_sphere():
    with pytest.raises(DegenerateGeometryError, match="12 points are coplanar"):
        fit_sphere(CIRCLE_5[:, :1] * U + CIRCLE_5[:, 1:] * V)


def test_collinear_points_are_no_sphere():
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        fit_sphere(np.outer(np.arange(6.0), [0, 0, 1]))


# --- robust fits -----------------------------------------------------------------------

NOISE = 0.01


def with_outliers(points, fraction, seed=7):
    rng = np.random.default_rng(seed)
    noisy = points + NOISE * rng.normal(size=points.shape)
    count = int(fraction * len(points))
    low, high = points.min(axis=0) - 1.0, points.max(axis=0) + 1.0
    corrupted = noisy.copy()
    corrupted[:count] = rng.uniform(low, high, (count, 3))
    return noisy, corrupted, count


def test_robust_sphere_with_30_percent_outliers_stays_within_the_noise():
    clean, corrupted, count = with_outliers(sphere_points([1, 2, 3], 2.0, 3000), 0.3)
    reference = fit_sphere(clean[count:])
    fit = fit_sphere(corrupted, robust=True)
    plain = fit_sphere(corrupted)
    assert abs(plain.radius - 2.0) > 0.1  # the outliers ruin the plain fit
    # The clean fit's own error is about NOISE / sqrt(N); the robust fit stays as close.
    assert np.linalg.norm(fit.centre - reference.centre) <= 0.1 * NOISE
    assert abs(fit.radius - reference.radius) <= 0.1 * NOISE
    assert fit.inliers.shape == (3000,)
    assert np.count_nonzero(fit.inliers[count:]) >= 0.99 * (3000 - count)
    assert fit.count == np.count_nonzero(fit.inliers)
    assert 2 * NOISE < fit.threshold < 5 * NOISE


def test_robust_plane_and_circle_with_30_percent_outliers():
    angles = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    circle = unit_circle_points([0, 1, 2], [1, 1, 1], 3.0, angles)
    clean, corrupted, count = with_outliers(circle, 0.3, seed=2)
    reference = fit_circle(clean[count:])
    fit = fit_circle(corrupted, robust=True)
    assert np.linalg.norm(fit.centre - reference.centre) <= 0.1 * NOISE
    assert abs(fit.radius - reference.radius) <= 0.1 * NOISE
    assert_parallel(fit.normal, reference.normal, 0.1 * NOISE)
    plane_reference = fit_plane(clean[count:])
    plane = fit_plane(corrupted, robust=True)
    assert_parallel(plane.normal, plane_reference.normal, 0.1 * NOISE)
    assert abs(plane.distances(plane_reference.point[np.newaxis])[0]) <= 0.1 * NOISE


def test_robust_fit_with_a_given_threshold_counts_its_inliers():
    _, corrupted, _ = with_outliers(sphere_points([0, 0, 0], 1.0, 1000), 0.3)
    fit = fit_sphere(corrupted, robust=True, threshold=0.05)
    assert fit.threshold == 0.05
    distances = np.abs(fit.distances(corrupted))
    np.testing.assert_array_equal(fit.inliers, distances <= 0.05 + 1e-15)
    assert fit.radius == pytest.approx(1.0, abs=0.002)


def test_robust_fits_are_deterministic():
    _, corrupted, _ = with_outliers(sphere_points([0, 0, 0], 1.0, 500), 0.3)
    first, second = fit_sphere(corrupted, robust=True), fit_sphere(corrupted, robust=True)
    np.testing.assert_array_equal(first.centre, second.centre)
    np.testing.assert_array_equal(first.inliers, second.inliers)


def test_robust_fit_of_exact_points_is_exact():
    centre = np.array([1e8, 2e8, -3e8])
    fit = fit_sphere(centre + SPHERE_3, robust=True)
    assert fit.count == len(SPHERE_3)
    np.testing.assert_array_equal(fit.centre, centre)


def test_robust_fit_keeps_the_bad_input_errors():
    with pytest.raises(DegenerateGeometryError, match="coplanar"):
        fit_sphere(CIRCLE_5[:, :1] * U + CIRCLE_5[:, 1:] * V, robust=True)
    with pytest.raises(InsufficientInputError):
        fit_circle([(0, 0, 0), (1, 1, 1)], robust=True)


# --- properties ------------------------------------------------------------------------

coordinate = st.floats(-100, 100, allow_nan=False, width=64)


@given(
    centre=st.tuples(coordinate, coordinate, coordinate),
    radius=st.floats(0.01, 100),
    seed=st.integers(0, 2**16),
)
def test_points_on_any_sphere_give_it_back(centre, radius, seed):
    points = sphere_points(centre, radius, 12, seed)
    fit = fit_sphere(points)
    scale = radius + np.linalg.norm(centre)
    np.testing.assert_allclose(fit.centre, centre, atol=1e-11 * scale)
    assert abs(fit.radius - radius) <= 1e-11 * scale


@given(
    normal=st.tuples(coordinate, coordinate, coordinate).filter(lambda n: np.linalg.norm(n) > 1e-3),
    shift=st.tuples(coordinate, coordinate, coordinate),
    seed=st.integers(0, 2**16),
)
def test_circle_fit_moves_with_the_points(normal, shift, seed):
    angles = np.random.default_rng(seed).uniform(0, 2 * np.pi, 8)
    points = unit_circle_points([0, 0, 0], normal, 1.5, angles)
    fit, moved = fit_circle(points), fit_circle(points + shift)
    np.testing.assert_allclose(
        moved.centre, fit.centre + shift, atol=1e-12 * (1 + np.max(np.abs(shift)))
    )
    assert moved.radius == pytest.approx(fit.radius, rel=1e-12)
    assert_parallel(moved.normal, fit.normal, 1e-10)
