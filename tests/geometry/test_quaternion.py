# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quaternion core: against mpmath (50 digits) Rodrigues rotations, hand-derived values,
each Shepperd branch, Blender's Euler convention, and hypothesis properties."""

import itertools
import math

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from addon.geometry import (
    EULER_ORDERS,
    DegenerateGeometryError,
    NonFiniteInputError,
    axis_angle_compatible,
    axis_angle_filter,
    euler_filter,
    quat_angle,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_euler,
    quat_from_matrix,
    quat_from_two_vectors,
    quat_inverse,
    quat_make_continuous,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_slerp,
    quat_to_axis_angle,
    quat_to_euler,
    quat_to_matrix,
)

mpmath.mp.dps = 50

# -- independent references ----------------------------------------------------------


def mp_rotation(axis, angle):
    """Rodrigues' rotation matrix at 50 digits: I + sin θ K + (1 - cos θ) K²."""
    axis = [mpmath.mpf(float(c)) for c in axis]
    norm = mpmath.sqrt(sum(c * c for c in axis))
    x, y, z = (c / norm for c in axis)
    theta = mpmath.mpf(float(angle))
    k = mpmath.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return mpmath.eye(3) + mpmath.sin(theta) * k + (1 - mpmath.cos(theta)) * (k * k)


def as_numpy(matrix) -> np.ndarray:
    return np.array(matrix.tolist(), dtype=np.float64)


def elementary(axis: str, angle: float) -> np.ndarray:
    """The textbook rotation about a coordinate axis, written out by hand."""
    c, s = math.cos(angle), math.sin(angle)
    return {
        "X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


def euler_matrix(euler, order: str) -> np.ndarray:
    """Blender's convention: the first letter's rotation is applied first."""
    matrix = np.eye(3)
    for axis in order:
        matrix = elementary(axis, euler["XYZ".index(axis)]) @ matrix
    return matrix


def same_rotation(a, b, atol=1e-12) -> bool:
    return bool(np.all(np.abs(np.abs(np.sum(np.atleast_2d(a) * np.atleast_2d(b), -1)) - 1) < atol))


# -- strategies ------------------------------------------------------------------------

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
vectors = arrays(np.float64, 3, elements=finite).filter(lambda v: np.linalg.norm(v) > 1e-3)
quats = arrays(np.float64, 4, elements=finite).filter(lambda q: np.linalg.norm(q) > 1e-3)
unit_quats = quats.map(lambda q: q / np.linalg.norm(q))
angles = st.floats(-4 * math.pi, 4 * math.pi, allow_nan=False)
ts = st.floats(-2.0, 3.0, allow_nan=False)


def random_unit_quats(count: int, seed: int = 0) -> np.ndarray:
    q = np.random.default_rng(seed).normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1)[:, np.newaxis]


# -- algebra ---------------------------------------------------------------------------


def test_hamilton_units():
    one, i, j, k = np.eye(4)
    assert np.array_equal(quat_multiply(i, j), k)
    assert np.array_equal(quat_multiply(j, k), i)
    assert np.array_equal(quat_multiply(k, i), j)
    assert np.array_equal(quat_multiply(j, i), -k)
    for unit in (i, j, k):
        assert np.array_equal(quat_multiply(unit, unit), -one)
    assert np.array_equal(quat_multiply(quat_multiply(i, j), k), -one)


def test_product_composes_rotations_b_first():
    rng = np.random.default_rng(3)
    for _ in range(20):
        ax1, ax2 = rng.normal(size=(2, 3))
        t1, t2 = rng.uniform(-6, 6, size=2)
        a, b = quat_from_axis_angle(ax1, t1), quat_from_axis_angle(ax2, t2)
        expected = as_numpy(mp_rotation(ax1, t1) * mp_rotation(ax2, t2))
        assert np.allclose(quat_to_matrix(quat_multiply(a, b)), expected, atol=1e-15)


def test_multiply_broadcasts_and_keeps_single_shape():
    many = random_unit_quats(5)
    one = many[0]
    assert quat_multiply(one, one).shape == (4,)
    assert quat_multiply(one, many).shape == (5, 4)
    assert np.allclose(quat_multiply(one, many)[3], quat_multiply(one, many[3]))
    with pytest.raises(ValueError):
        quat_multiply(many, random_unit_quats(3))
    with pytest.raises(ValueError):
        quat_multiply([1, 0, 0], one)


def test_conjugate_and_inverse():
    q = np.array([2.0, -1.0, 0.5, 3.0])
    assert np.array_equal(quat_conjugate(q), [2.0, 1.0, -0.5, -3.0])
    assert np.allclose(quat_multiply(q, quat_inverse(q)), [1, 0, 0, 0], atol=1e-15)
    assert np.allclose(quat_multiply(quat_inverse(q), q), [1, 0, 0, 0], atol=1e-15)
    with pytest.raises(DegenerateGeometryError):
        quat_inverse([[1, 0, 0, 0], [0, 0, 0, 0]])


def test_normalize():
    assert np.allclose(quat_normalize([0, 3, 0, 4]), [0, 0.6, 0, 0.8])
    assert quat_normalize(random_unit_quats(4) * 7).shape == (4, 4)
    with pytest.raises(DegenerateGeometryError, match="zero quaternion"):
        quat_normalize([0, 0, 0, 0])
    with pytest.raises(NonFiniteInputError):
        quat_normalize([1, math.nan, 0, 0])
    with pytest.raises(NonFiniteInputError):
        quat_normalize([math.inf, 0, 0, 0])


def test_error_message_is_a_template():
    with pytest.raises(DegenerateGeometryError) as info:
        quat_from_axis_angle([0, 0, 0], 1.0)
    assert info.value.template.startswith("{name}")
    assert info.value.values == {"name": "axis"}


@given(unit_quats, unit_quats)
def test_product_of_unit_quaternions_is_unit(a, b):
    assert abs(np.linalg.norm(quat_multiply(a, b)) - 1.0) < 1e-14


@given(quats, quats, quats)
def test_product_is_associative(a, b, c):
    left = quat_multiply(quat_multiply(a, b), c)
    right = quat_multiply(a, quat_multiply(b, c))
    scale = np.linalg.norm(a) * np.linalg.norm(b) * np.linalg.norm(c)
    assert np.allclose(left, right, atol=1e-13 * scale)


# -- axis and angle --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("axis", "angle"),
    [([0, 0, 1], math.pi / 2), ([1, 1, 1], 2.0), ([-3, 0.2, 5], -7.5), ([2e-6, 0, 0], 0.3)],
)
def test_axis_angle_matrix_matches_rodrigues(axis, angle):
    q = quat_from_axis_angle(axis, angle)
    assert abs(np.linalg.norm(q) - 1) < 1e-15
    assert np.allclose(quat_to_matrix(q), as_numpy(mp_rotation(axis, angle)), atol=2e-16)


def test_quarter_turn_about_z_by_hand():
    q = quat_from_axis_angle([0, 0, 1], math.pi / 2)
    assert np.allclose(q, [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], atol=1e-16)
    assert np.allclose(quat_rotate(q, [1, 0, 0]), [0, 1, 0], atol=3e-16)


def test_axis_angle_bad_input():
    with pytest.raises(DegenerateGeometryError, match="axis has zero length"):
        quat_from_axis_angle([0, 0, 0], 1.0)
    with pytest.raises(NonFiniteInputError):
        quat_from_axis_angle([0, 0, 1], math.nan)
    with pytest.raises(NonFiniteInputError):
        quat_from_axis_angle([0, math.inf, 1], 1.0)


def test_axis_angle_broadcasts():
    q = quat_from_axis_angle([0, 0, 1], np.array([0.0, 1.0, 2.0]))
    assert q.shape == (3, 4)
    assert np.allclose(q[2], quat_from_axis_angle([0, 0, 1], 2.0))


def test_to_axis_angle_identity_and_sign():
    axis, angle = quat_to_axis_angle([1, 0, 0, 0])
    assert np.array_equal(axis, [0, 1, 0]) and angle == 0.0
    axis, angle = quat_to_axis_angle([-1, 0, 0, 0])
    assert np.array_equal(axis, [0, 1, 0]) and angle == pytest.approx(2 * math.pi)
    axis, angle = quat_to_axis_angle(-quat_from_axis_angle([1, 0, 0], 1.0))
    assert np.allclose(axis, [-1, 0, 0]) and angle == pytest.approx(2 * math.pi - 1.0)


@given(unit_quats)
def test_axis_angle_round_trip_keeps_the_sign(q):
    axis, angle = quat_to_axis_angle(q)
    assert 0.0 <= angle <= 2 * math.pi
    assert np.allclose(quat_from_axis_angle(axis, angle), q, atol=1e-14)


@given(unit_quats, vectors, angles)
def test_axis_angle_compatible_is_the_same_rotation_near_the_reference(q, ref_axis, ref_angle):
    axis, angle = axis_angle_compatible(q, ref_axis, ref_angle)
    assert same_rotation(quat_from_axis_angle(axis, angle), q, atol=1e-12)
    assert np.dot(axis, ref_axis) >= 0.0
    assert abs(angle - ref_angle) <= math.pi + 1e-12


def test_axis_angle_compatible_keeps_reference_axis_for_identity():
    axis, angle = axis_angle_compatible([1, 0, 0, 0], [0, 0, 2], 6.5)
    assert np.allclose(axis, [0, 0, 1]) and angle == pytest.approx(2 * math.pi)


# -- matrices --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("axis", "angle"),
    [
        ([0.3, 0.2, 0.9], 0.1),  # trace branch
        ([1, 0.01, 0.02], 3.0),  # x branch
        ([0.01, 1, -0.02], 3.1),  # y branch
        ([0.02, -0.01, 1], -3.05),  # z branch
        ([1, 2, 3], math.pi - 1e-9),  # near a half turn: trace ≈ -1, w ≈ 0
        ([0, 0, 1], math.pi),
    ],
)
def test_from_matrix_every_branch_is_accurate(axis, angle):
    matrix = as_numpy(mp_rotation(axis, angle))
    q = quat_from_matrix(matrix)
    expected = quat_from_axis_angle(axis, angle)
    expected = expected if expected[0] >= 0 else -expected
    assert q[0] >= 0.0
    assert np.allclose(q, expected, atol=3e-16)


def test_from_matrix_rejects_non_rotations():
    with pytest.raises(DegenerateGeometryError, match="not a rotation"):
        quat_from_matrix(np.diag([2.0, 1.0, 1.0]))
    with pytest.raises(DegenerateGeometryError, match="not a rotation"):
        quat_from_matrix(np.diag([-1.0, 1.0, 1.0]))
    with pytest.raises(NonFiniteInputError):
        quat_from_matrix(np.full((3, 3), math.nan))
    with pytest.raises(ValueError):
        quat_from_matrix(np.eye(4))


@given(unit_quats)
def test_matrix_round_trips(q):
    matrix = quat_to_matrix(q)
    assert np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-14)
    assert abs(np.linalg.det(matrix) - 1) < 1e-14
    back = quat_from_matrix(matrix)
    assert same_rotation(back, q, atol=1e-14) and back[0] >= 0
    assert np.allclose(quat_to_matrix(back), matrix, atol=1e-14)


def test_matrix_batch():
    q = random_unit_quats(200)
    matrices = quat_to_matrix(q)
    assert matrices.shape == (200, 3, 3)
    assert same_rotation(quat_from_matrix(matrices), q, atol=1e-14)


# -- rotating vectors ------------------------------------------------------------------


def test_rotate_matches_rodrigues_at_high_precision():
    rng = np.random.default_rng(7)
    for _ in range(30):
        axis, vector = rng.normal(size=(2, 3))
        angle = rng.uniform(-10, 10)
        expected = as_numpy(mp_rotation(axis, angle) * mpmath.matrix(vector.tolist()))[:, 0]
        rotated = quat_rotate(quat_from_axis_angle(axis, angle), vector)
        assert np.allclose(rotated, expected, rtol=0, atol=2e-15 * np.linalg.norm(vector))


def test_rotate_broadcasts():
    q = random_unit_quats(4)
    assert quat_rotate(q, [1, 0, 0]).shape == (4, 3)
    assert quat_rotate(q[0], np.eye(3)).shape == (3, 3)
    assert quat_rotate(q[0], [1, 0, 0]).shape == (3,)


@given(unit_quats, vectors)
def test_q_and_minus_q_rotate_alike(q, vector):
    assert np.allclose(quat_rotate(q, vector), quat_rotate(-q, vector), atol=1e-12)
    assert np.allclose(quat_rotate(q, vector), quat_to_matrix(q) @ vector, atol=1e-10)
    assert np.isclose(np.linalg.norm(quat_rotate(q, vector)), np.linalg.norm(vector), rtol=1e-14)


@given(quats, vectors)
def test_rotate_normalises_its_quaternion(q, vector):
    unit = q / np.linalg.norm(q)
    assert np.allclose(quat_rotate(q, vector), quat_rotate(unit, vector), atol=1e-11)


# -- angle between orientations ----------------------------------------------------------


def test_angle_between_is_sign_blind_and_accurate_for_tiny_angles():
    q = quat_from_axis_angle([1, 2, 3], 0.7)
    tiny = quat_multiply(quat_from_axis_angle([0, 1, 0], 1e-10), q)
    assert quat_angle(q, tiny) == pytest.approx(1e-10, rel=1e-6)
    assert quat_angle(q, -tiny) == pytest.approx(1e-10, rel=1e-6)
    half_turn = quat_multiply(quat_from_axis_angle([0, 1, 0], math.pi), q)
    assert quat_angle(q, half_turn) == pytest.approx(math.pi, abs=1e-15)


# -- slerp -----------------------------------------------------------------------------


def test_slerp_hits_its_endpoints():
    q0, q1 = random_unit_quats(2, seed=11)
    assert np.allclose(quat_slerp(q0, q1, 0.0), q0, atol=1e-15)
    end = quat_slerp(q0, q1, 1.0)
    assert same_rotation(end, q1, atol=1e-15)


def test_slerp_matches_high_precision_axis_angle():
    axis = [0.2, -0.5, 0.9]
    q0 = quat_from_axis_angle([1, 0, 0], 0.4)
    step = quat_from_axis_angle(axis, 2.5)
    q1 = quat_multiply(step, q0)
    for t in (0.1, 0.25, 0.5, 0.9):
        expected_matrix = as_numpy(mp_rotation(axis, 2.5 * t)) @ quat_to_matrix(q0)
        assert np.allclose(quat_to_matrix(quat_slerp(q0, q1, t)), expected_matrix, atol=1e-15)


def test_slerp_takes_the_shortest_path():
    q0 = quat_from_axis_angle([0, 0, 1], 0.0)
    q1 = -quat_from_axis_angle([0, 0, 1], 1.0)  # same rotation, other hemisphere
    middle = quat_slerp(q0, q1, 0.5)
    assert quat_angle(middle, quat_from_axis_angle([0, 0, 1], 0.5)) < 1e-15


def test_slerp_near_parallel_falls_back_without_nan():
    q0 = quat_from_axis_angle([0, 1, 0], 0.3)
    q1 = quat_multiply(quat_from_axis_angle([1, 0, 0], 1e-12), q0)
    for t in (0.0, 0.5, 1.0, 2.0):
        result = quat_slerp(q0, q1, t)
        assert np.all(np.isfinite(result)) and abs(np.linalg.norm(result) - 1) < 1e-15
        assert quat_angle(q0, result) == pytest.approx(abs(t) * 1e-12, rel=1e-3, abs=1e-20)
    assert np.allclose(quat_slerp(q0, q0, 0.3), q0, atol=1e-16)


def test_slerp_extrapolates_along_the_same_circle():
    q0 = quat_from_axis_angle([0, 0, 1], 0.2)
    q1 = quat_from_axis_angle([0, 0, 1], 0.5)
    assert quat_angle(quat_slerp(q0, q1, 2.0), quat_from_axis_angle([0, 0, 1], 0.8)) < 1e-15
    assert quat_angle(quat_slerp(q0, q1, -1.0), quat_from_axis_angle([0, 0, 1], -0.1)) < 1e-15


def test_slerp_vectorised_over_t():
    q0, q1 = random_unit_quats(2, seed=5)
    t = np.linspace(0, 1, 7)
    many = quat_slerp(q0, q1, t)
    assert many.shape == (7, 4)
    assert np.allclose(many[3], quat_slerp(q0, q1, t[3]))


@given(unit_quats, unit_quats, ts, ts)
def test_slerp_moves_at_constant_angular_speed(q0, q1, t1, t2):
    total = quat_angle(q0, q1)
    moved = quat_angle(quat_slerp(q0, q1, t1), quat_slerp(q0, q1, t2))
    expected = abs(t1 - t2) * total
    expected = min(expected % (2 * math.pi), 2 * math.pi - expected % (2 * math.pi))
    assert abs(moved - expected) < 1e-9


@given(unit_quats, unit_quats, ts)
def test_slerp_stays_unit(q0, q1, t):
    assert abs(np.linalg.norm(quat_slerp(q0, q1, t)) - 1) < 1e-14


def test_slerp_bad_input():
    with pytest.raises(DegenerateGeometryError):
        quat_slerp([0, 0, 0, 0], [1, 0, 0, 0], 0.5)
    with pytest.raises(NonFiniteInputError):
        quat_slerp([1, 0, 0, 0], [1, 0, 0, 0], math.inf)


# -- two vectors -----------------------------------------------------------------------


@given(vectors, vectors)
def test_two_vectors_maps_a_onto_b_by_the_shortest_arc(a, b):
    q = quat_from_two_vectors(a, b)
    a_hat, b_hat = a / np.linalg.norm(a), b / np.linalg.norm(b)
    assert np.allclose(quat_rotate(q, a_hat), b_hat, atol=1e-14)
    between = math.atan2(np.linalg.norm(np.cross(a_hat, b_hat)), np.dot(a_hat, b_hat))
    assert quat_angle([1, 0, 0, 0], q) == pytest.approx(between, abs=1e-14)


@pytest.mark.parametrize("a", [[1, 0, 0], [0, 1, 0], [0, 0, -3], [1, 2, 3], [1e-8, 1, 1e-8]])
def test_two_vectors_exactly_opposite(a):
    a = np.array(a, dtype=float)
    q = quat_from_two_vectors(a, -a)
    axis, angle = quat_to_axis_angle(q)
    assert angle == pytest.approx(math.pi, abs=1e-15)
    assert abs(np.dot(axis, a)) < 1e-15 * np.linalg.norm(a)
    assert np.allclose(quat_rotate(q, a), -a, atol=1e-15 * np.linalg.norm(a))


@pytest.mark.parametrize("offset", [1e-4, 1e-8, 1e-12, 1e-15])
def test_two_vectors_nearly_opposite_lands_on_b(offset):
    a = np.array([1.0, 2.0, 3.0]) / math.sqrt(14)
    b = -a + offset * np.array([0.6, -0.3, 0.0])
    b_hat = b / np.linalg.norm(b)
    q = quat_from_two_vectors(a, b)
    assert np.linalg.norm(quat_rotate(q, a) - b_hat) < 1e-15
    axis, _ = quat_to_axis_angle(q)
    assert abs(np.dot(axis, a)) < 1e-15


def test_two_vectors_parallel_is_identity_and_zero_is_an_error():
    assert np.allclose(quat_from_two_vectors([0, 0, 2], [0, 0, 5]), [1, 0, 0, 0])
    with pytest.raises(DegenerateGeometryError, match="b has zero length"):
        quat_from_two_vectors([1, 0, 0], [0, 0, 0])


# -- Euler angles ----------------------------------------------------------------------


def test_blender_xyz_applies_x_first_by_hand():
    q = quat_from_euler([math.pi / 2, math.pi / 2, 0], "XYZ")
    # X first leaves +X alone; then Y by 90° takes +X to -Z.
    assert np.allclose(quat_rotate(q, [1, 0, 0]), [0, 0, -1], atol=1e-15)
    q = quat_from_euler([math.pi / 2, math.pi / 2, 0], "YXZ")
    # Y first takes +X to -Z; then X by 90° takes -Z to +Y.
    assert np.allclose(quat_rotate(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_from_euler_composes_elementary_rotations(order):
    rng = np.random.default_rng(hash(order) % 2**32)
    for euler in rng.uniform(-7, 7, size=(25, 3)):
        assert np.allclose(
            quat_to_matrix(quat_from_euler(euler, order)), euler_matrix(euler, order), atol=1e-14
        )


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_to_euler_recovers_the_rotation_with_blenders_choice(order):
    q = random_unit_quats(300, seed=EULER_ORDERS.index(order))
    euler = quat_to_euler(q, order)
    assert euler.shape == (300, 3)
    assert np.all(np.abs(euler) <= math.pi)
    assert same_rotation(quat_from_euler(euler, order), q, atol=1e-13)
    # The other solution (a + π, π - b, c + π) is never smaller in sum of |angles|.
    i, j, k = ("XYZ".index(axis) for axis in order)
    other = euler.copy()
    other[:, [i, k]] += math.pi
    other[:, j] = math.pi - other[:, j]
    other = (other + math.pi) % (2 * math.pi) - math.pi
    assert same_rotation(quat_from_euler(other, order), q, atol=1e-13)
    assert np.all(np.abs(euler).sum(1) <= np.abs(other).sum(1) + 1e-12)


@pytest.mark.parametrize(("order", "sign"), list(itertools.product(EULER_ORDERS, (1, -1))))
def test_to_euler_in_gimbal_lock(order, sign):
    middle = "XYZ".index(order[1])
    for first, third in [(0.3, 0.4), (-1.0, 2.5), (0.0, 0.0)]:
        euler = np.zeros(3)
        euler["XYZ".index(order[0])] = first
        euler[middle] = sign * math.pi / 2
        euler["XYZ".index(order[2])] = third
        q = quat_from_euler(euler, order)
        back = quat_to_euler(q, order)
        assert back["XYZ".index(order[2])] == 0.0
        assert same_rotation(quat_from_euler(back, order), q, atol=1e-14)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_to_euler_compatible_is_nearest_equivalent(order):
    rng = np.random.default_rng(17)
    q = random_unit_quats(300, seed=99)
    reference = rng.uniform(-15, 15, size=(300, 3))
    euler = quat_to_euler(q, order, compatible=reference)
    assert same_rotation(quat_from_euler(euler, order), q, atol=1e-12)
    assert np.all(np.abs(euler - reference) <= math.pi + 1e-12)
    # No equivalent Euler triple (two solutions × whole turns) is closer.
    flipped = quat_to_euler(q, order).copy()
    i, j, k = ("XYZ".index(axis) for axis in order)
    flipped[:, [i, k]] += math.pi
    flipped[:, j] = math.pi - flipped[:, j]
    for candidate in (quat_to_euler(q, order), flipped):
        nearest = candidate + 2 * math.pi * np.round((reference - candidate) / (2 * math.pi))
        assert np.all(np.abs(euler - reference).sum(1) <= np.abs(nearest - reference).sum(1) + 1e-9)


def test_to_euler_compatible_keeps_whole_turns():
    q = quat_from_euler([0, 0, math.radians(370)], "XYZ")
    assert np.allclose(quat_to_euler(q, "XYZ"), [0, 0, math.radians(10)], atol=1e-15)
    assert np.allclose(
        quat_to_euler(q, "XYZ", compatible=[0, 0, math.radians(350)]),
        [0, 0, math.radians(370)],
        atol=1e-13,
    )


def test_euler_bad_order():
    with pytest.raises(ValueError, match="order"):
        quat_from_euler([0, 0, 0], "XXY")
    with pytest.raises(ValueError, match="order"):
        quat_to_euler([1, 0, 0, 0], "xyz")


@given(arrays(np.float64, 3, elements=st.floats(-10, 10)), st.sampled_from(EULER_ORDERS))
def test_euler_round_trip_is_the_same_rotation(euler, order):
    q = quat_from_euler(euler, order)
    assert abs(np.linalg.norm(q) - 1) < 1e-14
    assert same_rotation(quat_from_euler(quat_to_euler(q, order), order), q, atol=1e-12)
    compatible = quat_to_euler(q, order, compatible=euler)
    assert np.allclose(compatible, euler, atol=1e-9) or (
        # near gimbal lock only the first ± third angle is determined
        abs(math.cos(euler["XYZ".index(order[1])])) < 1e-6
    )


# -- sequences -------------------------------------------------------------------------


def test_euler_filter_unwraps_a_spin():
    angles = np.radians(np.arange(0, 721, 30))
    q = quat_from_axis_angle([0, 0, 1], angles)
    euler = euler_filter(q, "XYZ")
    assert np.allclose(euler[:, 2], angles, atol=1e-12)
    assert np.allclose(euler[:, :2], 0.0, atol=1e-12)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_filter_avoids_flips_through_the_middle_axis(order):
    # Tumble about the middle axis through 90° (gimbal lock, sampled exactly) and beyond,
    # where the canonical solution flips to (π, 180° - b, π).
    middle = "XYZ".index(order[1])
    angles = np.radians(np.arange(0, 361, 10))
    q = quat_from_axis_angle(np.eye(3)[middle], angles)
    canonical = quat_to_euler(q, order)
    filtered = euler_filter(q, order)
    assert np.abs(np.diff(canonical, axis=0)).max() > 3.0  # the flip is there to fix
    expected = np.zeros((len(angles), 3))
    expected[:, middle] = angles
    assert np.allclose(filtered, expected, atol=1e-7)
    assert same_rotation(quat_from_euler(filtered, order), q, atol=1e-12)


def test_euler_filter_keeps_a_smooth_path_smooth():
    # Small steps along a random smooth path, away from gimbal lock: no step jumps.
    q = quat_slerp(quat_from_euler([0.2, 0.3, 0.1], "XYZ"), quat_from_euler([2.9, -1.2, 3.0], "XYZ"),
                   np.linspace(-3, 3, 200))  # fmt: skip
    for order in EULER_ORDERS:
        filtered = euler_filter(q, order)
        steps = np.abs(np.diff(filtered, axis=0)).max(axis=1)
        cos_middle = np.abs(np.cos(filtered[:, "XYZ".index(order[1])]))
        assert np.all(steps[cos_middle[1:] > 0.2] < 0.5)
        assert same_rotation(quat_from_euler(filtered, order), q, atol=1e-12)


def test_euler_filter_starts_from_a_reference():
    q = quat_from_axis_angle([1, 0, 0], np.radians([10.0, 20.0]))
    start = [2 * math.pi, 0, 0]
    assert np.allclose(euler_filter(q, "XYZ", start=start)[:, 0], np.radians([370, 380]))


def test_make_continuous():
    q = quat_from_axis_angle([0, 1, 0], np.radians(np.arange(0, 721, 45)))
    q[1::2] *= -1
    continuous = quat_make_continuous(q)
    assert np.all(np.einsum("ij,ij->i", continuous[1:], continuous[:-1]) > 0)
    assert same_rotation(continuous, q)
    assert np.array_equal(continuous[0], q[0])


def test_axis_angle_filter_keeps_the_axis_through_the_identity():
    # A swing about +Z from -60° to +60° passes the identity, where the shortest form's
    # axis flips to -Z; the filtered angle keeps going on one axis.
    angles = np.radians(np.arange(-60, 61, 15))
    q = quat_from_axis_angle([0, 0, 1], angles)
    axes, filtered = axis_angle_filter(q)
    assert np.allclose(axes, [0, 0, -1]) or np.allclose(axes, [0, 0, 1])
    assert np.allclose(np.abs(np.diff(filtered)), np.radians(15))
    assert same_rotation(quat_from_axis_angle(axes, filtered), q)


def test_axis_angle_filter_unwraps_whole_turns_from_a_start():
    q = quat_from_axis_angle([1, 0, 0], np.radians(np.arange(0, 721, 45)))
    axes, angles = axis_angle_filter(q, start=([1, 0, 0], 0.0))
    assert np.allclose(axes, [1, 0, 0])
    assert np.allclose(angles, np.radians(np.arange(0, 721, 45)))
