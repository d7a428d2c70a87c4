# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Angles that round once: quarter turns, error-free sums and a three-part π/2.

An :class:`Angle` is carried as ``turns · π/2 + residual + correction``: an integer
number of quarter turns, a float residual of at most about π/2 and a float correction
below its rounding (the rounding errors of the inputs and of the sums, to first order).
Quarter turns, wraps into ``[-π, π]`` and shifts by whole turns change only the integer,
and :meth:`Angle.value` adds ``turns · π/2`` split into three parts (Cody and Waite
1980: the first two have so few bits that their multiples are exact), so the angle is
rounded once, at the end. Computed directly, an angle near π picks up several roundings
of about eps each: ``atan2`` itself, a difference ``θ₊ - θ₋`` of two such angles, and a
wrap by the float ``2π`` (itself off by 1.1 eps).
"""

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

_PI = Fraction("3.14159265358979323846264338327950288419716939937510582097494459230781")


def _half_pi_parts() -> tuple[float, float, float]:
    """π/2 as ``first + second + third``: ``first`` has 29 significant bits and ``second``
    28, so ``turns × first`` and ``turns × second`` are exact for ``|turns| < 2²⁴``."""
    half_pi = _PI / 2
    first = Fraction(int(half_pi * 2**28), 2**28)
    second = Fraction(int((half_pi - first) * 2**56), 2**56)
    return float(first), float(second), float(half_pi - first - second)


HALF_PI_PARTS = _half_pi_parts()
_QUARTER = float(_PI / 2)
_TURN = float(2 * _PI)


def two_sum(a, b) -> tuple[np.ndarray, np.ndarray]:
    """``(s, e)`` with ``s = fl(a + b)`` and ``s + e = a + b`` exactly (Knuth's TwoSum)."""
    total = a + b
    virtual = total - a
    return total, (a - (total - virtual)) + (b - virtual)


@dataclass(frozen=True)
class Angle:
    """Angles ``turns · π/2 + residual + correction``, arrays of one shape."""

    turns: np.ndarray
    residual: np.ndarray
    correction: np.ndarray

    def approx(self) -> np.ndarray:
        """The angles rounded several times (for choices, not for results)."""
        return self.turns * _QUARTER + self.residual

    def value(self) -> np.ndarray:
        """The angles rounded once."""
        first, second, third = HALF_PI_PARTS
        total, error = two_sum(self.turns * first, self.residual)
        total, more = two_sum(total, self.turns * second)
        return total + (error + more + self.turns * third + self.correction)

    def scaled(self, factor: float) -> "Angle":
        """``factor ×`` the angles, for a factor of ±1 or ±2 (exact)."""
        return Angle(factor * self.turns, factor * self.residual, factor * self.correction)

    def plus(self, other: "Angle") -> "Angle":
        """The sum of two angles, its residual's rounding kept in the correction."""
        residual, error = two_sum(self.residual, other.residual)
        return Angle(self.turns + other.turns, residual, self.correction + other.correction + error)

    def turned(self, quarters) -> "Angle":
        """The angles plus ``quarters`` (integers) quarter turns."""
        return Angle(self.turns + quarters, self.residual, self.correction)

    def wrapped(self) -> "Angle":
        """The same angles moved by whole turns into ``[-π, π]``."""
        return self.turned(-4.0 * np.round(self.approx() / _TURN))

    def near(self, reference: np.ndarray) -> "Angle":
        """The same angles moved by whole turns to within π of ``reference``."""
        return self.turned(4.0 * np.round((reference - self.approx()) / _TURN))

    def where(self, condition: np.ndarray, other: "Angle") -> "Angle":
        """These angles where ``condition`` holds, else ``other``'s."""
        return Angle(
            *(
                np.where(condition, mine, theirs)
                for mine, theirs in zip(
                    (self.turns, self.residual, self.correction),
                    (other.turns, other.residual, other.correction),
                    strict=True,
                )
            )
        )

    def broadcast_to(self, shape) -> "Angle":
        """The angles broadcast to ``shape``."""
        return Angle(
            *(np.broadcast_to(part, shape) for part in (self.turns, self.residual, self.correction))
        )


def stack(angles, axis: int = -1) -> Angle:
    """The :class:`Angle` of ``angles`` (a sequence) stacked along a new ``axis``."""
    return Angle(
        np.stack([a.turns for a in angles], axis),
        np.stack([a.residual for a in angles], axis),
        np.stack([a.correction for a in angles], axis),
    )


def atan2_turns(y, x, dy, dx) -> Angle:
    """``atan2(y + dy, x + dx)`` for small errors ``dy``, ``dx`` of ``y``, ``x``.

    ``(x, y)`` is turned by whole quarter turns (exactly: swaps and signs) into the
    quarter ``|y| ≤ x``, where ``atan2`` lies within ±π/4 (its ulp there is eps/2); the first
    order effect of the errors, ``(x dy - y dx) / (x² + y²)``, is the correction.
    """
    horizontal = np.abs(y) <= np.abs(x)
    turns = np.where(horizontal, np.where(x >= 0.0, 0.0, np.where(y >= 0.0, 2.0, -2.0)),
                     np.where(y > 0.0, 1.0, -1.0))  # fmt: skip
    cases = [turns == 0.0, turns == 1.0, turns == -1.0]
    turned_x = np.select(cases, [x, y, -y], -x)
    turned_y = np.select(cases, [y, -x, x], -y)
    turned_dx = np.select(cases, [dx, dy, -dy], -dx)
    turned_dy = np.select(cases, [dy, -dx, dx], -dy)
    squares = turned_x * turned_x + turned_y * turned_y
    correction = np.divide(
        turned_x * turned_dy - turned_y * turned_dx,
        squares,
        out=np.zeros_like(squares),
        where=squares > 0.0,
    )
    return Angle(turns, np.arctan2(turned_y, turned_x), correction)
