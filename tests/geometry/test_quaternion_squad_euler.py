# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Squad and the direct quaternion-to-Euler conversion against independent references:
Shoemake's squad written in mpmath with the power form of slerp (``p (p⁻¹ q)^h``, not
the sine form the core uses), one-sided numerical derivatives for the continuity of the
angular velocity, and Euler round trips rebuilt exactly in mpmath at every distance
from gimbal lock."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from addon.geometry import (
    EULER_ORDERS,
    InsufficientInputError,
    euler_filter,
    quat_angle,
    quat_from_axis_angle,
    quat_from_euler,
    quat_slerp,
    quat_squad,
    quat_to_euler,
)

EPS = np.finfo(np.float64).eps
AXES = {"X": 0, "Y": 1, "Z": 2}


# --- mpmath quaternions -----------------------------------------------------------------


def mp(q):
    return [mpmath.mpf(float(v)) for v in q]


def mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]


def conj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def unit(q):
    n = mpmath.sqrt(sum(v * v for v in q))
    return [v / n for v in q]


def log(q):
    length = mpmath.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    half = mpmath.atan2(length, q[0])
    return [mpmath.mpf(0)] + [v * half / length if length else mpmath.mpf(0) for v in q[1:]]


def exp(v):
    length = mpmath.sqrt(v[1] ** 2 + v[2] ** 2 + v[3] ** 2)
    s = mpmath.sin(length) / length if length else mpmath.mpf(1)
    return [mpmath.cos(length), v[1] * s, v[2] * s, v[3] * s]


def power_slerp(p, q, h, shortest=True):
    """``p (p⁻¹ q)^h``, on the shorter arc unless told otherwise: slerp in its power form."""
    if shortest and sum(a * b for a, b in zip(p, q, strict=True)) < 0:
        q = [-v for v in q]
    relative = log(mul(conj(p), q))
    return mul(p, exp([h * v for v in relative]))


def shoemake_squad(keys, h_of_t):
    """Shoemake's squad for equally spaced keys: sᵢ = qᵢ exp(-(log(qᵢ⁻¹qᵢ₊₁) + log(qᵢ⁻¹qᵢ₋₁))/4)."""
    q = [unit(mp(k)) for k in keys]
    for i in range(1, len(q)):
        if sum(a * b for a, b in zip(q[i - 1], q[i], strict=True)) < 0:
            q[i] = [-v for v in q[i]]
    s = [q[0]]
    for i in range(1, len(q) - 1):
        forward, backward = log(mul(conj(q[i]), q[i + 1])), log(mul(conj(q[i]), q[i - 1]))
        s.append(mul(q[i], exp([-(f + b) / 4 for f, b in zip(forward, backward, strict=True)])))
    s.append(q[-1])
    segment, h = h_of_t
    h = mpmath.mpf(h)
    outer = power_slerp(q[segment], q[segment + 1], h)
    inner = power_slerp(s[segment], s[segment + 1], h, shortest=False)
    return power_slerp(outer, inner, 2 * h * (1 - h), shortest=False)


def mp_angle(a, b):
    a, b = unit(a), unit(b)
    if sum(x * y for x, y in zip(a, b, strict=True)) < 0:
        b = [-v for v in b]
    chord = mpmath.sqrt(sum((x - y) ** 2 for x, y in zip(a, b, strict=True)))
    return float(
        4 * mpmath.atan2(chord, mpmath.sqrt(sum((x + y) ** 2 for x, y in zip(a, b, strict=True))))
    )


KEYS = quat_from_axis_angle([[0, 0, 1], [0, 1, 0], [1, 0, 0], [1, 1, 1], [0, 1, -1]],
                            [0.3, 1.0, 2.0, -0.5, 2.8])  # fmt: skip


# --- squad ------------------------------------------------------------------------------


def test_squad_matches_shoemakes_definition_in_mpmath():
    times = np.arange(5.0)
    samples = np.linspace(0, 4, 57)
    values = quat_squad(KEYS, times, samples)
    with mpmath.workdps(40):
        for t, value in zip(samples, values, strict=True):
            segment = min(int(t), 3)
            reference = shoemake_squad(KEYS, (segment, t - segment))
            assert mp_angle(mp(value), reference) <= 16 * EPS


def test_squad_passes_through_every_key_and_clamps_outside():
    times = np.array([0.0, 0.5, 2.0, 2.25, 5.0])
    assert np.all(quat_angle(quat_squad(KEYS, times, times), KEYS) <= 4 * EPS)
    assert quat_angle(quat_squad(KEYS, times, -3.0), KEYS[0]) == 0.0
    assert quat_angle(quat_squad(KEYS, times, 9.0), KEYS[-1]) <= 4 * EPS


def test_squad_of_two_keys_is_the_slerp():
    t = np.linspace(0, 1, 11)
    squad = quat_squad(KEYS[:2], [0.0, 1.0], t)
    assert np.all(quat_angle(squad, quat_slerp(KEYS[0], KEYS[1], t)) <= 4 * EPS)


def body_velocity(q, dq):
    """``2 q⁻¹ q'``: the angular velocity in the body frame (its vector part)."""
    w, x, y, z = q
    conjugate = np.array([w, -x, -y, -z])
    product = np.array(mul(mp(conjugate), mp(dq)), dtype=float)
    return 2 * product[1:]


@pytest.mark.parametrize("times", [np.arange(5.0), np.array([0.0, 0.5, 2.0, 2.25, 5.0])])
def test_squad_angular_velocity_is_continuous_at_inner_keys(times):
    step = 1e-5
    for index in range(1, 4):
        t = times[index]
        far_left, left, centre, right, far_right = quat_squad(
            KEYS, times, t + step * np.arange(-2.0, 3.0)
        )
        # Second-order one-sided differences: each side sees only its own segment.
        incoming = body_velocity(centre, (3 * centre - 4 * left + far_left) / (2 * step))
        outgoing = body_velocity(centre, (-3 * centre + 4 * right - far_right) / (2 * step))
        assert np.linalg.norm(incoming - outgoing) <= 1e-6 * np.linalg.norm(incoming)
        # The velocity is the Catmull-Rom-like (Lᵢ₋₁ + Lᵢ) / (Δᵢ₋₁ + Δᵢ), times 2.
        with mpmath.workdps(30):
            q = [unit(mp(k)) for k in KEYS]
            forward = log(mul(conj(q[index]), q[index + 1]))
            backward = log(mul(conj(q[index - 1]), q[index]))
        expected = 2 * np.array(
            [float(f + b) for f, b in zip(forward[1:], backward[1:], strict=True)]
        )
        expected /= times[index + 1] - times[index - 1]
        np.testing.assert_allclose(incoming, expected, rtol=1e-4, atol=1e-6)
    # Piecewise slerp, by contrast, jumps in velocity at the keys.
    left = quat_slerp(KEYS[0], KEYS[1], 1 - step)
    right = quat_slerp(KEYS[1], KEYS[2], step)
    jump = body_velocity(KEYS[1], (KEYS[1] - left) / step) - body_velocity(
        KEYS[1], (right - KEYS[1]) / step
    )
    assert np.linalg.norm(jump) > 0.1


def test_squad_is_continuous_inside_segments_with_large_turns():
    keys = quat_from_axis_angle([[0, 0, 1], [0, 1, 0], [1, 0, 0], [1, 1, 1]], [0.3, 1.2, 2.0, -0.6])
    times = np.array([1.0, 9, 25, 33])
    values = quat_squad(keys, times, np.linspace(1, 33, 3201))
    steps = quat_angle(values[1:], values[:-1])
    assert steps.max() < 0.01  # 3200 steps over a few radians: no jump
    assert np.all(np.einsum("ij,ij->i", values[1:], values[:-1]) > 0)  # nor a sign change


def test_squad_takes_the_short_way_whatever_the_key_signs():
    flipped = KEYS * np.array([[1], [-1], [1], [-1], [-1]])
    times = np.arange(5.0)
    t = np.linspace(0, 4, 33)
    assert np.all(quat_angle(quat_squad(flipped, times, t), quat_squad(KEYS, times, t)) <= 4 * EPS)


def test_squad_bad_input():
    with pytest.raises(InsufficientInputError, match="Squad needs at least 2 keys; got 1"):
        quat_squad(KEYS[:1], [0.0], 0.0)
    with pytest.raises(ValueError, match="strictly increasing"):
        quat_squad(KEYS[:3], [0.0, 1.0, 1.0], 0.5)
    with pytest.raises(ValueError, match="strictly increasing"):
        quat_squad(KEYS[:3], [0.0, 1.0], 0.5)


# --- Euler angles near gimbal lock -------------------------------------------------------


def exact_quaternion(euler, order):
    """The quaternion of Blender Euler angles, composed in mpmath from the float angles."""
    q = [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    for axis in order:
        half = mpmath.mpf(float(euler[AXES[axis]])) / 2
        elementary = [mpmath.cos(half), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
        elementary[1 + AXES[axis]] = mpmath.sin(half)
        q = mul(elementary, q)
    return q


# Distances from the lock, down to the smallest: the middle angle is π/2 - d (inside
# Blender's range) or π/2 + d (beyond it: the other solution is the canonical one).
DISTANCES = [0.0, 1e-300, 1e-20, 1e-17, 1e-16, 3e-16, 1e-15, 1e-14, 1e-12, 1e-10, 1e-9,
             1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 1.0, math.pi / 2]  # fmt: skip
# The round trip's bound, in radians of rotation (see round_trip_errors): representing
# the three float angles costs up to eps (first and third near π) + eps/2 (middle).
ROUND_TRIP = 4 * EPS


def round_trip_errors(euler, order):
    """The errors of ``quat_to_euler`` on the quaternions of ``euler (N, 3)``, as rotation
    angles in radians (sign-blind: q and -q are one rotation, so no component-wise
    comparison): ``exact`` between ``q`` and the rotation of the returned float angles
    composed in 40-digit mpmath (the conversion alone), ``through_floats`` between ``q``
    and ``quat_from_euler`` of them by ``quat_angle``, as a script would check it."""
    q = quat_from_euler(euler, order)
    back = quat_to_euler(q, order)
    with mpmath.workdps(40):
        exact = [mp_angle(mp(a), exact_quaternion(b, order)) for a, b in zip(q, back, strict=True)]
    return np.array(exact), quat_angle(q, quat_from_euler(back, order))


def lock_eulers(order, distance, count, seed):
    """``count`` random Euler triples of ``order`` with the middle angle ±(π/2 ∓ distance)."""
    rng = np.random.default_rng(seed)
    euler = rng.uniform(-math.pi, math.pi, (count, 3))
    signs = np.where(np.arange(count) % 2, 1.0, -1.0)
    beyond = np.where(np.arange(count) % 4 >= 2, 1.0, -1.0)
    euler[:, AXES[order[1]]] = signs * (math.pi / 2 + beyond * distance)
    return euler


@pytest.mark.parametrize("order", EULER_ORDERS)
@pytest.mark.parametrize("distance", DISTANCES)
def test_round_trip_is_within_4_eps_at_every_distance_from_the_lock(order, distance):
    euler = lock_eulers(
        order, distance, 32, int(-math.log2(distance + 1e-300)) + 7 * EULER_ORDERS.index(order)
    )
    exact, through_floats = round_trip_errors(euler, order)
    # A matrix-based extraction loses eps / cos(middle) instead (1e7 eps at 1e-9 from
    # the lock); each angle computed directly but rounded several times, up to 6.4 eps.
    assert exact.max() <= ROUND_TRIP
    assert np.median(exact) <= 2 * EPS
    assert through_floats.max() <= ROUND_TRIP


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_dense_sweep_across_the_lock_stays_within_4_eps(order):
    """Middle angles on a dense grid through ±π/2, including the float nearest π/2 and
    its neighbours, where the small pair of the quaternion is exactly zero or a few ulps."""
    half_pi = math.pi / 2
    steps = np.concatenate(
        (np.arange(-40, 41), np.geomspace(1, 2**40, 60), -np.geomspace(1, 2**40, 60))
    )
    middles = half_pi + steps * np.spacing(half_pi)
    rng = np.random.default_rng(EULER_ORDERS.index(order))
    euler = rng.uniform(-math.pi, math.pi, (2 * len(middles), 3))
    euler[:, AXES[order[1]]] = np.concatenate((middles, -middles))
    exact, through_floats = round_trip_errors(euler, order)
    assert exact.max() <= ROUND_TRIP
    assert through_floats.max() <= ROUND_TRIP


@given(
    st.floats(-math.pi, math.pi),
    st.floats(-math.pi, math.pi),
    st.one_of(st.just(0.0), st.floats(1e-300, 1.0).map(lambda d: d**4), st.floats(0.0, 1.0)),
    st.sampled_from([1.0, -1.0]),
    st.sampled_from(EULER_ORDERS),
)
def test_round_trip_near_the_lock_is_within_4_eps(first, third, distance, sign, order):
    euler = np.zeros((1, 3))
    euler[0, AXES[order[0]]], euler[0, AXES[order[2]]] = first, third
    euler[0, AXES[order[1]]] = sign * (math.pi / 2 - distance)
    exact, through_floats = round_trip_errors(euler, order)
    assert exact[0] <= ROUND_TRIP
    assert through_floats[0] <= ROUND_TRIP


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_compatible_angles_round_once_too(order):
    """Shifted by whole turns towards a reference far away, each angle is still rounded
    once: the error grows only with the ulps of the larger angles."""
    euler = lock_eulers(order, 1e-9, 24, 3 + EULER_ORDERS.index(order))
    q = quat_from_euler(euler, order)
    reference = euler + np.random.default_rng(4).integers(-30, 30, euler.shape) * 2 * math.pi
    back = quat_to_euler(q, order, compatible=reference)
    assert np.all(np.abs(back - reference) <= math.pi + 1e-9)
    with mpmath.workdps(40):
        for a, b in zip(q, back, strict=True):
            error = mp_angle(mp(a), exact_quaternion(b, order))
            assert error <= ROUND_TRIP + 1.5 * np.spacing(np.abs(b)).sum()


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_filter_rounds_once_over_many_turns(order):
    """A spin of 40 turns about the first axis, tilted to 1e-9 from the lock: the
    filtered angles unwrap to about ±250 rad, each rounded once: within half an ulp of
    each angle of the exact rotation (adding the float 2π once per turn, off by 1.1 eps
    each time, would add up to a third of an ulp more)."""
    steps = np.linspace(0.0, 80 * math.pi, 401)
    euler = np.zeros((len(steps), 3))
    euler[:, AXES[order[0]]] = steps
    euler[:, AXES[order[1]]] = math.pi / 2 - 1e-9
    euler[:, AXES[order[2]]] = 0.3
    q = quat_from_euler(euler, order)
    filtered = euler_filter(q, order)
    assert np.all(np.abs(np.diff(filtered, axis=0)) < 1.0)  # continuous: no wraps, no flips
    assert np.max(np.abs(filtered)) > 200.0
    with mpmath.workdps(40):
        for a, b in zip(q, filtered, strict=True):
            error = mp_angle(mp(a), exact_quaternion(b, order))
            assert error <= ROUND_TRIP + 0.5 * np.spacing(np.abs(b)).sum()


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_exactly_at_the_lock_the_third_angle_is_zero_as_in_blender(order):
    for sign in (1, -1):
        for first, third in [(0.7, -0.2), (3.0, 2.9), (-3.1, 3.1), (0.0, 0.0)]:
            euler = np.zeros(3)
            euler[AXES[order[0]]], euler[AXES[order[1]]], euler[AXES[order[2]]] = (
                first,
                sign * math.pi / 2,
                third,
            )
            back = quat_to_euler(quat_from_euler(euler, order), order)
            assert back[AXES[order[2]]] == 0.0
            assert back[AXES[order[1]]] == pytest.approx(sign * math.pi / 2, abs=EPS)
            # The first angle carries their sum (middle +π/2) or difference (-π/2), by
            # parity; the rotation is kept to the round trip's bound.
            exact, through_floats = round_trip_errors(euler[np.newaxis], order)
            assert exact[0] <= ROUND_TRIP and through_floats[0] <= ROUND_TRIP


@given(
    st.tuples(
        st.floats(-math.pi, math.pi),
        st.floats(-math.pi / 2, math.pi / 2),
        st.floats(-math.pi, math.pi),
    ),
    st.sampled_from(EULER_ORDERS),
)
def test_canonical_angles_come_back_as_they_were(angles, order):
    """Inside Blender's canonical ranges (middle within ±π/2, away from the lock and from
    the tie between the two solutions) the conversion returns the angles themselves."""
    first, middle, third = angles
    euler = np.zeros(3)
    euler[AXES[order[0]]], euler[AXES[order[1]]], euler[AXES[order[2]]] = first, middle, third
    if abs(abs(middle) - math.pi / 2) < 1e-3 or abs(first) + abs(third) > math.pi - 1e-3:
        return  # the lock, or where the other solution (a ± π, π - b, c ± π) may be smaller
    back = quat_to_euler(quat_from_euler(euler, order), order)
    scale = 1.0 / max(math.cos(middle), 1e-3)
    np.testing.assert_allclose(back, euler, atol=16 * EPS * scale)
