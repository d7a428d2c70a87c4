# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Barycentric weights against exact references: the 2D textbook formula by hand, fractions
(the weights of the orthogonal projection are rational: a 3×3 linear system solved exactly),
mpmath at 50 digits for slivers and for mean value coordinates (Floater's definition with
angles), hand-derived values, and hypothesis properties."""

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from addon.geometry import (
    DegenerateGeometryError,
    InsufficientInputError,
    NonFiniteInputError,
    barycentric,
    barycentric_2d,
    barycentric_batch,
    face_weights,
    polygon_weights,
    polygon_weights_batch,
    triangulation_colors,
)
from addon.geometry.barycentric import INSIDE_TOLERANCE

# --- independent references -------------------------------------------------------------


def _solve_exact(rows, rhs):
    """Gauss-Jordan elimination in whatever exact field the entries are (Fraction, mpf)."""
    m = [[*row, value] for row, value in zip(rows, rhs, strict=True)]
    size = len(m)
    for col in range(size):
        pivot = max(range(col, size), key=lambda r: abs(m[r][col]))
        m[col], m[pivot] = m[pivot], m[col]
        for r in range(size):
            if r != col and m[r][col] != 0:
                factor = m[r][col] / m[col][col]
                m[r] = [x - factor * y for x, y in zip(m[r], m[col], strict=True)]
    return [m[r][size] / m[r][r] for r in range(size)]


def _cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def weights_exact(p, a, b, c, number=Fraction):
    """Weights of the orthogonal projection of p: p - a = β e₁ + γ e₂ + t m, solved exactly.

    Returns (α, β, γ, t) in ``number`` (Fraction or mpmath.mpf); the signed distance is t |m|.
    """
    p, a, b, c = ([number(float(x)) for x in v] for v in (p, a, b, c))
    e1 = [y - x for x, y in zip(a, b, strict=True)]
    e2 = [y - x for x, y in zip(a, c, strict=True)]
    d = [y - x for x, y in zip(a, p, strict=True)]
    m = _cross(e1, e2)
    columns = (e1, e2, m)
    rows = [[columns[j][i] for j in range(3)] for i in range(3)]
    beta, gamma, t = _solve_exact(rows, d)
    return 1 - beta - gamma, beta, gamma, t


def mean_value_mpmath(point, polygon_2d, digits: int = 50):
    """Floater's mean value weights from their definition, with signed angles, in mpmath."""
    with mpmath.workdps(digits):
        x = [mpmath.mpf(float(v)) for v in point]
        s = [[mpmath.mpf(float(v[0])) - x[0], mpmath.mpf(float(v[1])) - x[1]] for v in polygon_2d]
        n = len(s)
        angle = [
            mpmath.atan2(
                s[i][0] * s[(i + 1) % n][1] - s[i][1] * s[(i + 1) % n][0],
                s[i][0] * s[(i + 1) % n][0] + s[i][1] * s[(i + 1) % n][1],
            )
            for i in range(n)
        ]
        w = [
            (mpmath.tan(angle[i - 1] / 2) + mpmath.tan(angle[i] / 2)) / mpmath.hypot(*s[i])
            for i in range(n)
        ]
        total = sum(w)
        return [float(v / total) for v in w]


UNIT_X, UNIT_Y = np.array([1.0, 0, 0]), np.array([0.0, 1, 0])

# --- the 2D textbook formula ---------------------------------------------------------------


def test_barycentric_2d_is_the_textbook_formula_by_hand():
    # A(0,0) B(4,0) C(0,2), X(1,1): den = (0-2)(0-0) + (0-4)(0-2) = 8,
    # α = ((0-2)(1-0) + (0-4)(1-2)) / 8 = 2/8, β = ((2-0)(1-0) + (0-0)(1-2)) / 8 = 2/8.
    assert barycentric_2d([1, 1], [0, 0], [4, 0], [0, 2]).tolist() == [0.25, 0.25, 0.5]


def test_barycentric_2d_ignores_z():
    weights = barycentric_2d([1, 1, 7], [0, 0, -3], [4, 0, 2], [0, 2, 9])
    assert weights.tolist() == [0.25, 0.25, 0.5]


def test_barycentric_2d_divides_by_zero_for_a_triangle_perpendicular_to_xy():
    with pytest.raises(DegenerateGeometryError, match="divides by zero"):
        barycentric_2d([0, 0.2, 0.3], [0, 0, 0], [0, 1, 0], [0, 0, 1])


def test_barycentric_2d_broadcasts_points():
    points = np.array([[0, 0], [4, 0], [0, 2]])
    np.testing.assert_array_equal(barycentric_2d(points, [0, 0], [4, 0], [0, 2]), np.eye(3))


def test_barycentric_2d_rejects_non_finite_input():
    with pytest.raises(NonFiniteInputError):
        barycentric_2d([np.nan, 0], [0, 0], [1, 0], [0, 1])


# --- 3D triangle weights --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("p", "a", "b", "c"),
    [
        ((0.25, 0.25, 3.0), (0, 0, 0), (1, 0, 0), (0, 1, 0)),
        (
            (0, 0.2, 0.3),
            (0, 0, 0),
            (0, 1, 0),
            (0, 0, 1),
        ),  # perpendicular to XY (the 2D formula fails)
        ((1.5, -0.5, 0.7), (0, 0, 1), (1, 0, 1), (1, 0, 2)),  # in the XZ plane
        ((2.0, 3.0, -1.0), (0.1, 0.7, -0.3), (1.3, -0.2, 0.9), (-0.6, 1.1, 1.7)),
        ((1e3, -2e3, 5e2), (1, 2, 3), (4, 5, 7), (-2, 8, 1)),  # far outside
    ],
)
def test_barycentric_matches_exact_fractions(p, a, b, c):
    alpha, beta, gamma, t = weights_exact(p, a, b, c)
    result = barycentric(p, a, b, c)
    np.testing.assert_allclose(
        result.weights, [float(alpha), float(beta), float(gamma)], rtol=1e-13, atol=1e-13
    )
    m = np.cross(np.subtract(b, a), np.subtract(c, a))
    assert result.distance == pytest.approx(float(t) * np.linalg.norm(m), rel=1e-13)
    exact_projected = [
        float(alpha * Fraction(float(x)) + beta * Fraction(float(y)) + gamma * Fraction(float(z)))
        for x, y, z in zip(a, b, c, strict=True)
    ]
    np.testing.assert_allclose(result.projected, exact_projected, rtol=1e-13, atol=1e-12)


def test_weights_of_a_triangle_perpendicular_to_xy():
    result = barycentric([0, 0.25, 0.5], [0, 0, 0], [0, 1, 0], [0, 0, 1])
    np.testing.assert_allclose(result.weights, [0.25, 0.25, 0.5], atol=1e-16)
    assert result.inside and result.distance == 0.0


@pytest.mark.parametrize("height", [1e-4, 1e-7, 1e-10])
def test_sliver_triangles_against_mpmath(height):
    a, b, c = np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.3, height, height])
    p = np.array([0.4, 0.3 * height, 0.1 * height + 2e-3])
    with mpmath.workdps(50):
        alpha, beta, gamma, _ = weights_exact(p, a, b, c, number=mpmath.mpf)
        expected = [float(alpha), float(beta), float(gamma)]
    # The weights of a sliver are as well conditioned as its height: errors scale with 1/height.
    np.testing.assert_allclose(barycentric(p, a, b, c).weights, expected, atol=1e-15 / height)


def test_weights_on_the_vertices_are_exact_at_the_first_vertex():
    a, b, c = [0.1, 0.2, 0.3], [1.7, -0.4, 0.2], [0.3, 0.9, -1.1]
    assert barycentric(a, a, b, c).weights.tolist() == [1.0, 0.0, 0.0]
    np.testing.assert_allclose(
        barycentric([b, c], a, b, c).weights, [[0, 1, 0], [0, 0, 1]], atol=1e-15
    )


def test_inside_uses_the_documented_tolerance():
    a, b, c = [0, 0, 0], [1, 0, 0], [0, 1, 0]
    # A weight is the signed distance to the opposite edge over the height (here 1).
    assert barycentric([0.5, -0.1 * INSIDE_TOLERANCE, 0], a, b, c).inside
    assert not barycentric([0.5, -10 * INSIDE_TOLERANCE, 0], a, b, c).inside
    assert barycentric([0.5, -1e-4, 0], a, b, c, tol=1e-3).inside
    assert not barycentric([2, 2, 0], a, b, c).inside
    assert barycentric([0.2, 0.2, 50.0], a, b, c).inside  # projected onto the plane


def test_outside_points_have_negative_weights_summing_to_one():
    result = barycentric([2, 2, 1], [0, 0, 0], [1, 0, 0], [0, 1, 0])
    assert result.weights.tolist() == [-3.0, 2.0, 2.0]
    assert not result.inside


def test_signed_distance_follows_the_corner_order():
    a, b, c = [0, 0, 0], [1, 0, 0], [0, 1, 0]
    assert barycentric([0.1, 0.1, 2], a, b, c).distance == 2.0
    assert barycentric([0.1, 0.1, 2], a, c, b).distance == -2.0


def test_broadcasting_points_and_triangles():
    points = np.array([[0.2, 0.2, 1.0], [0.5, 0.5, 0.0], [3.0, 0.0, 0.0]])
    one = barycentric(points, [0, 0, 0], [1, 0, 0], [0, 1, 0])
    assert one.weights.shape == (3, 3) and one.distance.shape == (3,)
    offsets = np.array([[0.0, 0, 0], [10, 0, 0], [0, 0, 5]])
    many = barycentric([0.2, 0.2, 1.0], offsets, offsets + UNIT_X, offsets + UNIT_Y)
    pairwise = barycentric(points, offsets, offsets + UNIT_X, offsets + UNIT_Y)
    for i in range(3):
        single = barycentric(points[i], offsets[i], offsets[i] + UNIT_X, offsets[i] + UNIT_Y)
        np.testing.assert_allclose(pairwise.weights[i], single.weights)
        single = barycentric([0.2, 0.2, 1.0], offsets[i], offsets[i] + UNIT_X, offsets[i] + UNIT_Y)
        np.testing.assert_allclose(many.weights[i], single.weights)
    assert np.shape(barycentric([0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0]).distance) == ()


@pytest.mark.parametrize(
    ("a", "b", "c"),
    [
        ([0, 0, 0], [1, 1, 1], [2, 2, 2]),  # collinear
        ([1, 2, 3], [1, 2, 3], [0, 5, 1]),  # two coincide
        ([1, 2, 3], [1, 2, 3], [1, 2, 3]),  # a point
        ([0, 0, 0], [1, 0, 0], [0.5, 1e-14, 0]),  # area below the relative threshold
    ],
)
def test_zero_area_triangles_raise_instead_of_returning_thirds(a, b, c):
    with pytest.raises(DegenerateGeometryError, match="zero area"):
        barycentric([0.3, 0.1, 0.0], a, b, c)


def test_batch_skips_degenerate_triangles_and_computes_the_others():
    a = np.array([[0.0, 0, 0], [0, 0, 0], [0, 0, 0]])
    b = np.array([[1.0, 0, 0], [1, 1, 1], [0, 1, 0]])
    c = np.array([[0.0, 1, 0], [2, 2, 2], [0, 0, 1]])
    result = barycentric_batch([0.0, 0.25, 0.25], a, b, c)
    assert result.valid.tolist() == [True, False, True]
    assert np.isnan(result.weights[1]).all() and np.isnan(result.distance[1])
    assert result.inside.tolist() == [True, False, True]
    np.testing.assert_allclose(result.weights[2], [0.5, 0.25, 0.25])
    with pytest.raises(DegenerateGeometryError, match="1 of 3 triangles"):
        barycentric([0.0, 0.25, 0.25], a, b, c)


def test_non_finite_and_badly_shaped_input():
    with pytest.raises(NonFiniteInputError):
        barycentric([np.inf, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0])
    with pytest.raises(NonFiniteInputError):
        barycentric([0, 0, 0], [0, 0, np.nan], [1, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="shape"):
        barycentric([0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0])


# --- hypothesis properties ------------------------------------------------------------------

coordinates = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vectors = arrays(np.float64, 3, elements=coordinates)


def _well_shaped(a, b, c) -> bool:
    m = np.linalg.norm(np.cross(b - a, c - a))
    longest = max(np.sum((b - a) ** 2), np.sum((c - a) ** 2), np.sum((c - b) ** 2))
    return longest > 1e-6 and m > 1e-3 * longest


@given(vectors, vectors, vectors, vectors)
def test_weights_reproduce_the_projected_point(p, a, b, c):
    assume(_well_shaped(a, b, c))
    result = barycentric(p, a, b, c)
    assert result.weights.sum() == pytest.approx(1.0, abs=1e-12)
    scale = 1 + np.abs([p, a, b, c]).max()
    np.testing.assert_allclose(
        result.weights @ np.array([a, b, c]), result.projected, atol=1e-9 * scale
    )
    # The projection is orthogonal: p - projected is along the normal, |p - projected| = |distance|.
    m = np.cross(b - a, c - a)
    offset = p - result.projected
    np.testing.assert_allclose(np.cross(offset, m / np.linalg.norm(m)), 0, atol=1e-9 * scale)
    assert np.linalg.norm(offset) == pytest.approx(abs(result.distance), abs=1e-9 * scale)


@given(
    vectors,
    vectors,
    vectors,
    arrays(np.float64, 3, elements=st.floats(-2, 3)),
    arrays(np.float64, (3, 4), elements=coordinates),
)
def test_weights_are_affine_invariant_for_points_in_the_plane(a, b, c, raw, affine):
    assume(_well_shaped(a, b, c))
    matrix, shift = affine[:, :3], affine[:, 3]
    assume(abs(np.linalg.det(matrix)) > 1e-2 * max(1.0, np.abs(matrix).max() ** 3))
    ta, tb, tc = (matrix @ v + shift for v in (a, b, c))
    assume(_well_shaped(ta, tb, tc))
    weights = np.array([1 - raw[1] - raw[2], raw[1], raw[2]])
    point = weights @ np.array([a, b, c])
    np.testing.assert_allclose(barycentric(point, a, b, c).weights, weights, atol=1e-7)
    np.testing.assert_allclose(
        barycentric(matrix @ point + shift, ta, tb, tc).weights, weights, atol=1e-7
    )


@given(vectors, vectors, vectors, vectors, st.floats(-math.pi, math.pi))
def test_weights_and_distance_are_invariant_under_rigid_motion(p, a, b, c, angle):
    assume(_well_shaped(a, b, c))
    rotation = np.array(
        [[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]]
    ) @ np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    shift = np.array([3.0, -1.0, 2.0])
    before = barycentric(p, a, b, c)
    after = barycentric(rotation @ p + shift, *(rotation @ v + shift for v in (a, b, c)))
    np.testing.assert_allclose(after.weights, before.weights, atol=1e-7)
    assert after.distance == pytest.approx(before.distance, abs=1e-8)


# --- polygons: mean value coordinates ------------------------------------------------------

SQUARE = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
HEXAGON = np.array([[math.cos(k * math.pi / 3), math.sin(k * math.pi / 3), 0.0] for k in range(6)])
# An L shape (non-convex), counter-clockwise.
L_SHAPE = np.array([[0.0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]])


def test_centres_of_regular_polygons_get_equal_weights():
    np.testing.assert_allclose(polygon_weights([0.5, 0.5, 0], SQUARE).weights, 0.25, atol=1e-15)
    np.testing.assert_allclose(polygon_weights([0, 0, 0], HEXAGON).weights, 1 / 6, atol=1e-15)


@pytest.mark.parametrize(
    ("point", "polygon"),
    [
        ((0.3, 0.2, 0.0), SQUARE),
        ((0.9, 0.15, 0.0), SQUARE),
        ((2.5, -0.7, 0.0), SQUARE),  # outside
        ((0.1, 0.4, 0.0), HEXAGON),
        ((0.5, 0.5, 0.0), L_SHAPE),
        ((1.5, 0.5, 0.0), L_SHAPE),
        ((1.5, 0.9, 0.0), L_SHAPE),  # a negative weight, behind the reflex corner
        ((0.5, 1.5, 0.0), L_SHAPE),
        ((1.5, 1.5, 0.0), L_SHAPE),  # in the notch, outside the polygon
    ],
)
def test_mean_value_weights_against_the_definition_in_mpmath(point, polygon):
    expected = mean_value_mpmath(point[:2], polygon[:, :2])
    np.testing.assert_allclose(polygon_weights(point, polygon).weights, expected, atol=1e-13)


def test_non_convex_inside_and_outside_by_winding():
    inside = polygon_weights([[0.5, 1.5, 0], [1.5, 0.5, 0], [0.99, 0.99, 0]], L_SHAPE).inside
    assert inside.tolist() == [True, True, True]
    assert not polygon_weights([1.5, 1.5, 0], L_SHAPE).inside
    weights = polygon_weights([1.5, 0.9, 0], L_SHAPE).weights
    assert weights.min() < 0  # mean value weights can be negative inside a non-convex polygon


def test_vertices_are_exact():
    for i, vertex in enumerate(L_SHAPE):
        weights = polygon_weights(vertex, L_SHAPE).weights
        assert weights.tolist() == np.eye(len(L_SHAPE))[i].tolist()


@pytest.mark.parametrize("offset", [1e-300, 1e-200, 1e-12])
def test_points_next_to_a_vertex_do_not_overflow(offset):
    weights = polygon_weights(L_SHAPE[2] + [-offset, 0, 0], L_SHAPE).weights
    np.testing.assert_allclose(weights, np.eye(len(L_SHAPE))[2], atol=1e-11)


@pytest.mark.parametrize(("t", "edge"), [(0.25, 0), (0.5, 2), (0.875, 5), (1e-9, 3)])
def test_edges_are_linear_interpolation(t, edge):
    start, end = L_SHAPE[edge], L_SHAPE[(edge + 1) % len(L_SHAPE)]
    result = polygon_weights(start + t * (end - start), L_SHAPE)
    expected = np.zeros(len(L_SHAPE))
    expected[edge], expected[(edge + 1) % len(L_SHAPE)] = 1 - t, t
    np.testing.assert_allclose(result.weights, expected, atol=1e-15)
    assert np.count_nonzero(result.weights) == 2 and result.inside


def test_non_planar_polygon_projects_onto_the_best_fit_plane():
    h = 0.1
    skew = np.array([[0, 0, h], [1, 0, -h], [1, 1, h], [0, 1, -h]])
    result = polygon_weights([0.5, 0.5, 0.3], skew)
    np.testing.assert_allclose(result.weights, 0.25, atol=1e-14)
    assert result.distance == pytest.approx(0.3, abs=1e-14)
    np.testing.assert_allclose(result.projected, [0.5, 0.5, 0.0], atol=1e-14)


def test_non_planar_polygons_use_newells_normal():
    # An asymmetric skew pentagon: its least-squares and Newell planes differ.
    polygon = np.array([[0, 0, 0], [2, 0, 0.4], [2.5, 1.5, -0.2], [1, 2.5, 0.3], [-0.5, 1, 0.1]])
    point = np.array([0.9, 1.1, 0.7])
    frac = [[Fraction(float(x)) for x in v] for v in polygon]
    newell = [sum(_cross(frac[i], frac[(i + 1) % 5])[k] for i in range(5)) for k in range(3)]
    newell = np.array([float(x) for x in newell])
    unit = newell / np.linalg.norm(newell)
    result = polygon_weights(point, polygon)
    np.testing.assert_allclose(np.cross(point - result.projected, unit), 0, atol=1e-14)
    assert result.distance == pytest.approx((point - polygon.mean(axis=0)) @ unit, abs=1e-14)
    assert result.weights.sum() == pytest.approx(1.0, abs=1e-14)


def test_polygon_distance_sign_follows_the_corner_order():
    assert polygon_weights([0.5, 0.5, 2], SQUARE).distance == pytest.approx(2)
    assert polygon_weights([0.5, 0.5, 2], SQUARE[::-1]).distance == pytest.approx(-2)


def test_polygon_batches_over_points_and_polygons():
    points = np.array([[0.5, 0.5, 1.0], [0.2, 0.7, 0.0], [3.0, 3.0, 0.0]])
    result = polygon_weights(points, SQUARE)
    assert result.weights.shape == (3, 4) and result.inside.tolist() == [True, True, False]
    polygons = np.stack([SQUARE, SQUARE + 5 * UNIT_X, SQUARE * 2])
    many = polygon_weights_batch([0.5, 0.5, 0.0], polygons)
    assert many.weights.shape == (3, 4)
    for i in range(3):
        np.testing.assert_allclose(
            many.weights[i], polygon_weights([0.5, 0.5, 0.0], polygons[i]).weights
        )


def test_degenerate_polygons():
    collinear = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    with pytest.raises(DegenerateGeometryError, match="zero area"):
        polygon_weights([0.5, 0.5, 0], collinear)
    batch = polygon_weights_batch([0.5, 0.5, 0], np.stack([SQUARE, collinear]))
    assert batch.valid.tolist() == [True, False]
    np.testing.assert_allclose(batch.weights[0], 0.25)
    with pytest.raises(InsufficientInputError):
        polygon_weights([0, 0, 0], SQUARE[:2])
    with pytest.raises(NonFiniteInputError):
        polygon_weights([np.nan, 0, 0], SQUARE)


polygon_triangles = st.tuples(vectors, vectors, vectors).filter(lambda t: _well_shaped(*t))


@given(polygon_triangles, vectors)
def test_mean_value_weights_equal_triangle_weights_for_n_3(triangle, point):
    a, b, c = triangle
    expected = barycentric(point, a, b, c)
    result = polygon_weights(point, np.array([a, b, c]))
    np.testing.assert_allclose(result.weights, expected.weights, atol=1e-7)
    assert result.distance == pytest.approx(expected.distance, abs=1e-8)


@given(
    st.integers(3, 9),
    arrays(np.float64, 9, elements=st.floats(0.3, 2.0)),
    arrays(np.float64, 2, elements=st.floats(-4, 4)),
    arrays(np.float64, (3, 4), elements=coordinates),
)
def test_linear_precision_and_affine_invariance(n, radii, point_2d, affine):
    # Star-shaped polygons around the origin (non-convex in general), points inside or out.
    angles = np.arange(n) * 2 * math.pi / n
    polygon = np.column_stack([radii[:n] * np.cos(angles), radii[:n] * np.sin(angles), np.zeros(n)])
    point = np.array([*point_2d, 0.0])
    distances = np.linalg.norm(polygon[:, :2] - point_2d, axis=1)
    assume(distances.min() > 1e-3)
    result = polygon_weights(point, polygon)
    assert result.weights.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(result.weights @ polygon, result.projected, atol=1e-9)
    matrix, shift = affine[:, :3], affine[:, 3]
    assume(abs(np.linalg.det(matrix)) > 1e-2 * max(1.0, np.abs(matrix).max() ** 3))
    moved = polygon_weights(matrix @ point + shift, polygon @ matrix.T + shift)
    # Mean value coordinates are similarity invariant; under a general affine map they
    # change, but keep reproducing the mapped point (linear precision).
    np.testing.assert_allclose(
        moved.weights @ (polygon @ matrix.T + shift),
        matrix @ point + shift,
        atol=1e-6 * (1 + np.abs(affine).max()),
    )


@given(
    st.integers(3, 9),
    arrays(np.float64, 9, elements=st.floats(0.3, 2.0)),
    st.floats(0.1, 10),
    st.floats(-math.pi, math.pi),
)
def test_mean_value_weights_are_similarity_invariant(n, radii, scale, angle):
    angles = np.arange(n) * 2 * math.pi / n
    polygon = np.column_stack([radii[:n] * np.cos(angles), radii[:n] * np.sin(angles), np.zeros(n)])
    point = np.array([0.1, -0.05, 0.0])
    rotation = np.array(
        [[math.cos(angle), 0, -math.sin(angle)], [0, 1, 0], [math.sin(angle), 0, math.cos(angle)]]
    )
    before = polygon_weights(point, polygon).weights
    after = polygon_weights(
        scale * rotation @ point + 1.0, scale * polygon @ rotation.T + 1.0
    ).weights
    np.testing.assert_allclose(after, before, atol=1e-9)


# --- many faces of a mesh --------------------------------------------------------------------


def test_face_weights_over_a_ragged_mix_with_a_degenerate_face():
    positions = np.array(
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [3, 0, 0], [0, 0, 1], [0, 1, 1]],
        dtype=float,
    )
    corner_vertices = np.array([0, 1, 2, 3, 0, 1, 2, 1, 4, 5, 0, 3, 7, 6, 4])
    starts, sizes = np.array([0, 4, 7, 10]), np.array([4, 3, 3, 5])
    point = np.array([0.25, 0.5, 0.1])
    result = face_weights(point, positions, corner_vertices, starts, sizes)
    assert result.valid.tolist() == [True, True, False, True]  # face 2 is collinear
    assert result.offsets.tolist() == [0, 4, 7, 10]
    np.testing.assert_allclose(
        result.weights[0:4], polygon_weights(point, positions[[0, 1, 2, 3]]).weights
    )
    np.testing.assert_allclose(
        result.weights[4:7], barycentric(point, *positions[[0, 1, 2]]).weights
    )
    assert np.isnan(result.weights[7:10]).all()
    pentagon = polygon_weights(point, positions[[0, 3, 7, 6, 4]])
    np.testing.assert_allclose(result.weights[10:15], pentagon.weights)
    assert result.distance[3] == pytest.approx(pentagon.distance)


def test_face_weights_with_one_point_per_face():
    positions = SQUARE
    result = face_weights(
        [[0.75, 0.25, 1], [0.1, 0.5, 0]], positions, [0, 1, 2, 0, 2, 3], [0, 3], [3, 3]
    )
    assert result.distance.tolist() == [1.0, 0.0]
    np.testing.assert_allclose(result.weights, [0.25, 0.5, 0.25, 0.5, 0.1, 0.4], atol=1e-15)


# --- coloring triangulations -------------------------------------------------------------


def _assert_each_triangle_has_every_color(triangles, colors):
    np.testing.assert_array_equal(
        np.sort(colors[np.asarray(triangles)], axis=1), [[0, 1, 2]] * len(triangles)
    )


def test_triangle_and_quad_colors():
    # A triangle (corners 0-2), a quad split 0-2 (corners 3-6) and one split 1-3 (7-10).
    triangles = [[0, 1, 2], [3, 4, 5], [3, 5, 6], [7, 8, 10], [8, 9, 10]]
    colors = triangulation_colors(triangles, [0, 1, 1, 2, 2], 12)
    assert colors.tolist() == [0, 1, 2, 0, 1, 2, 1, 0, 1, 0, 2, -1]
    _assert_each_triangle_has_every_color(triangles, colors)


def test_ngon_colors_for_a_non_fan_triangulation_in_any_order():
    # A hexagon cut by the diagonals 0-2, 2-4, 4-0 (a central triangle), listed out of order.
    triangles = [[2, 3, 4], [0, 1, 2], [4, 5, 0], [0, 2, 4]]
    colors = triangulation_colors(triangles, [7, 7, 7, 7], 6)
    _assert_each_triangle_has_every_color(triangles, colors)
    assert colors[[2, 3, 4]].tolist() == [0, 1, 2]  # the face's first triangle starts the colors


def test_triangles_that_are_not_a_polygon_triangulation_raise():
    tetrahedron = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]
    with pytest.raises(DegenerateGeometryError, match="cannot get one red"):
        triangulation_colors(tetrahedron, [0, 0, 0, 0], 4)
