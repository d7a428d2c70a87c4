# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The once-rounded angles of the Euler conversion against exact rational arithmetic:
TwoSum's error term, the three-part π/2 and the value of quarter turns plus a residual
(correctly rounded to within a hair of half an ulp), and atan2 in quarter turns."""

from fractions import Fraction

import mpmath
import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from addon.geometry._angles import HALF_PI_PARTS, Angle, atan2_turns, two_sum

finite = st.floats(-1e300, 1e300, allow_nan=False, allow_infinity=False)
with mpmath.workdps(70):
    PI = Fraction(mpmath.nstr(mpmath.pi, 65))  # an independent π, to 65 digits


@given(finite, finite)
def test_two_sum_is_error_free(a, b):
    total, error = two_sum(np.float64(a), np.float64(b))
    assert Fraction(float(total)) + Fraction(float(error)) == Fraction(a) + Fraction(b)
    assert float(total) == a + b


def test_the_three_parts_of_half_pi():
    first, second, third = HALF_PI_PARTS
    assert abs(Fraction(first) + Fraction(second) + Fraction(third) - PI / 2) < Fraction(1, 2**105)
    # Few enough bits that every multiple up to 2**24 quarter turns is exact.
    assert Fraction(first) * 2**28 == int(Fraction(first) * 2**28)
    assert Fraction(second) * 2**56 == int(Fraction(second) * 2**56)
    for turns in (3.0, 5.0, 2.0**24 - 1):
        assert Fraction(turns * first) == turns * Fraction(first)
        assert Fraction(turns * second) == turns * Fraction(second)


@given(
    st.integers(-4000, 4000),
    st.floats(-1.6, 1.6),
    st.floats(-1e-15, 1e-15),
)
def test_value_is_rounded_once(turns, residual, correction):
    angle = Angle(np.array([float(turns)]), np.array([residual]), np.array([correction]))
    exact = turns * PI / 2 + Fraction(residual) + Fraction(correction)
    value = float(angle.value()[0])
    # Within half an ulp of the exact value, plus the roundings of the small terms (below
    # 1e-30: they matter only where turns and residual cancel to a tiny angle).
    bound = Fraction(np.spacing(abs(value))) * Fraction(51, 100) + Fraction(1, 2**100)
    assert abs(Fraction(value) - exact) <= bound


@settings(max_examples=2000)
@given(st.floats(-10, 10), st.floats(-10, 10))
def test_atan2_in_quarter_turns_is_atan2(y, x):
    assume(x != 0.0 or y != 0.0)  # the angle of (±0, ±0) is IEEE's convention, not mpmath's
    angle = atan2_turns(np.array([y]), np.array([x]), np.zeros(1), np.zeros(1))
    assert abs(angle.residual[0]) <= np.pi / 4 + 1e-15
    with mpmath.workdps(40):
        exact = mpmath.atan2(mpmath.mpf(y), mpmath.mpf(x))
        value = float(angle.wrapped().value()[0])
        # The final rounding, plus atan2's own error within ±π/4 (below its ulp there).
        assert abs(value - exact) <= 0.5 * np.spacing(abs(value)) + np.spacing(np.pi / 4)


def test_atan2_correction_is_the_first_order_error():
    y, x, dy, dx = 1.0, 1e-3, 1e-17, -3e-18
    angle = atan2_turns(np.array([y]), np.array([x]), np.array([dy]), np.array([dx]))
    with mpmath.workdps(40):
        exact = mpmath.atan2(mpmath.mpf(y) + mpmath.mpf(dy), mpmath.mpf(x) + mpmath.mpf(dx))
        assert abs(mpmath.mpf(float(angle.value()[0])) - exact) <= 0.51 * np.spacing(1.5)
        assert abs(angle.correction[0] - float(exact - mpmath.atan2(y, x))) <= 1e-30
