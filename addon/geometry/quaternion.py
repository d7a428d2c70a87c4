# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Unit quaternions for rotations in space: products, conversions, interpolation.

Component order is (w, x, y, z), as in Blender's ``Object.rotation_quaternion``; the
product is Hamilton's (``i² = j² = k² = ijk = -1``), and ``quat_multiply(a, b)``
rotates by ``b`` first, then by ``a`` (like matrices, ``R(a b) = R(a) R(b)``).
Matrices act on column vectors (``v' = R v``). q and -q are the same rotation: compare
rotations with :func:`quat_angle`, never component by component.

Every function accepts one quaternion ``(4,)`` or many ``(N, 4)`` (vectors ``(3,)`` or
``(N, 3)``, matrices ``(3, 3)`` or ``(N, 3, 3)``, angles scalar or ``(N,)``) and
broadcasts a single element against many. Results are float64; a single element in
gives a single element out. Functions that read a quaternion as a rotation normalise it
first; a zero quaternion or a zero axis raises :class:`DegenerateGeometryError`,
NaN or infinity raises :class:`NonFiniteInputError`.

Euler angles follow Blender's convention exactly: the order "XYZ" applies the X rotation
first, then Y, then Z (``R = Rz Ry Rx``), and the angles are about fixed (global) axes.
"""

import numpy as np

from ._angles import Angle, atan2_turns, stack, two_sum
from ._arrays import as_float_array, as_float_vector, require_finite, require_nonzero_rows
from .errors import DegenerateGeometryError, InsufficientInputError
from .tolerances import is_zero_length

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
_AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}
_TWO_PI = 2.0 * np.pi
# The Euler decomposition is in gimbal lock when one of its two pairs of combined
# quaternion components is below this fraction of the quaternion (it is then rounding
# noise, and setting the third angle to zero moves the rotation by less than that).
_GIMBAL_PAIR = np.finfo(np.float64).eps
# Slerp falls back to normalised lerp below this half-angle (radians): there the two
# agree to ~angle², below float64 resolution.
_SLERP_NLERP_ANGLE = 1e-8
_IDENTITY_AXIS = np.array([0.0, 1.0, 0.0])  # Blender's axis for a zero angle


# -- input handling ---------------------------------------------------------------------


def _quats(values, name: str) -> tuple[np.ndarray, bool]:
    return as_float_array(values, name, width=4)


def _nonzero_quats(values, name: str) -> tuple[np.ndarray, np.ndarray, bool]:
    """The quaternions ``(N, 4)``, their norms ``(N,)`` and whether one was given."""
    quats, single = _quats(values, name)
    norms = np.linalg.norm(quats, axis=1)
    if np.any(is_zero_length(norms)):
        raise DegenerateGeometryError(
            "{name} is a zero quaternion, which is no rotation; give a non-zero (w, x, y, z)",
            name=name,
        )
    return quats, norms, single


def _unit_quats(values, name: str) -> tuple[np.ndarray, bool]:
    quats, norms, single = _nonzero_quats(values, name)
    return quats / norms[:, np.newaxis], single


def _unit_vectors(values, name: str) -> tuple[np.ndarray, bool]:
    vectors, single = as_float_array(values, name)
    return vectors / require_nonzero_rows(vectors, name)[:, np.newaxis], single


def _matrices(values, name: str) -> tuple[np.ndarray, bool]:
    array = np.asarray(values, dtype=np.float64)
    single = array.ndim == 2
    if single:
        array = array[np.newaxis]
    if array.ndim != 3 or array.shape[1:] != (3, 3):
        raise ValueError(f"{name} must have shape (3, 3) or (N, 3, 3), not {np.shape(values)}")
    require_finite(array, name)
    return array, single


def _broadcast(*arrays: np.ndarray) -> list[np.ndarray]:
    """Broadcast arrays along their first (element) axis only."""
    count = np.broadcast_shapes(*((len(a),) for a in arrays))[0]
    return [np.broadcast_to(a, (count, *a.shape[1:])) for a in arrays]


def _out(array: np.ndarray, single: bool) -> np.ndarray:
    return array[0] if single else array


def _order_indices(order: str) -> tuple[int, int, int, bool]:
    """Axis indices (first, second, third applied) and parity of a Blender Euler order."""
    if order not in EULER_ORDERS:
        raise ValueError(f"order must be one of {', '.join(EULER_ORDERS)}, not {order!r}")
    i, j, k = (_AXIS_INDEX[axis] for axis in order)
    odd = order in ("XZY", "YXZ", "ZYX")
    return i, j, k, odd


# -- algebra ----------------------------------------------------------------------------


def quat_multiply(a, b) -> np.ndarray:
    """Hamilton product ``a b`` of quaternions ``(4,)``/``(N, 4)``: rotate by b, then by a."""
    a, single_a = _quats(a, "a")
    b, single_b = _quats(b, "b")
    a, b = _broadcast(a, b)
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    product = np.stack(
        (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ),
        axis=1,
    )
    return _out(product, single_a and single_b)


def quat_conjugate(q) -> np.ndarray:
    """``(w, -x, -y, -z)``: the inverse rotation of a unit quaternion."""
    q, single = _quats(q, "q")
    return _out(q * np.array([1.0, -1.0, -1.0, -1.0]), single)


def quat_inverse(q) -> np.ndarray:
    """``conj(q) / |q|²``, so that ``q q⁻¹ = 1``; a zero quaternion has no inverse."""
    q, single = _quats(q, "q")
    norm2 = np.einsum("ij,ij->i", q, q)
    if np.any(is_zero_length(np.sqrt(norm2))):
        raise DegenerateGeometryError("{name} is a zero quaternion and has no inverse", name="q")
    return _out(q * np.array([1.0, -1.0, -1.0, -1.0]) / norm2[:, np.newaxis], single)


def quat_normalize(q) -> np.ndarray:
    """``q / |q|``; a zero quaternion raises :class:`DegenerateGeometryError`."""
    q, single = _unit_quats(q, "q")
    return _out(q, single)


def quat_angle(a, b) -> np.ndarray:
    """Angle in radians, in ``[0, π]``, of the rotation taking orientation ``a`` to ``b``.

    Sign-blind (``q`` and ``-q`` are the same orientation). Uses the chord form
    ``4 atan2(|a - b|, |a + b|)`` (with ``b`` on ``a``'s side), accurate for tiny angles
    where ``2 acos(|a·b|)`` loses half the digits.
    """
    a, single_a = _unit_quats(a, "a")
    b, single_b = _unit_quats(b, "b")
    a, b = _broadcast(a, b)
    b = np.where((np.einsum("ij,ij->i", a, b) < 0.0)[:, np.newaxis], -b, b)
    chord = np.linalg.norm(a - b, axis=1)
    return _out(4.0 * np.arctan2(chord, np.linalg.norm(a + b, axis=1)), single_a and single_b)


# -- axis and angle ---------------------------------------------------------------------


def quat_from_axis_angle(axis, angle) -> np.ndarray:
    """Rotation by ``angle`` radians about ``axis`` (right-hand rule): ``(cos θ/2, sin θ/2 â)``.

    ``axis`` ``(3,)``/``(N, 3)`` need not be unit length but must not be zero.
    """
    axis, single_axis = _unit_vectors(axis, "axis")
    angle, single_angle = as_float_vector(angle, "angle")
    axis, angle = _broadcast(axis, angle)
    half = 0.5 * angle
    quats = np.concatenate((np.cos(half)[:, np.newaxis], np.sin(half)[:, np.newaxis] * axis), 1)
    return _out(quats, single_axis and single_angle)


def quat_to_axis_angle(q) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis ``(N, 3)`` and angle ``(N,)`` in ``[0, 2π]`` of (normalised) ``q``.

    ``angle = 2 atan2(|xyz|, w)``, so ``quat_from_axis_angle`` gives back ``q`` itself,
    sign included (as Blender's ``Quaternion.to_axis_angle``). The identity has no axis;
    it is reported as angle 0 about +Y, Blender's default.
    """
    q, single = _unit_quats(q, "q")
    vector = q[:, 1:]
    length = np.linalg.norm(vector, axis=1)
    angle = 2.0 * np.arctan2(length, q[:, 0])
    axis = np.where(
        (length > 0.0)[:, np.newaxis],
        vector / np.where(length > 0.0, length, 1.0)[:, np.newaxis],
        _IDENTITY_AXIS,
    )
    return _out(axis, single), _out(angle, single)


def axis_angle_compatible(q, ref_axis, ref_angle) -> tuple[np.ndarray, np.ndarray]:
    """Axis and angle of ``q`` closest to a reference axis-angle (for continuous keys).

    Of the equivalent forms ``(θ + 2πk, â)`` and ``(-θ + 2πk, -â)`` this picks the axis on
    the reference axis's side and the angle nearest ``ref_angle``; a zero rotation keeps
    the reference axis. ``ref_axis`` must be non-zero.
    """
    axis, angle = quat_to_axis_angle(q)
    single = np.ndim(angle) == 0
    axis, angle = np.atleast_2d(axis), np.atleast_1d(angle)
    ref_axis, _ = _unit_vectors(ref_axis, "ref_axis")
    ref_angle, _ = as_float_vector(ref_angle, "ref_angle")
    axis, angle, ref_axis, ref_angle = _broadcast(axis, angle, ref_axis, ref_angle)
    identity = np.sin(0.5 * angle) == 0.0
    axis = np.where(identity[:, np.newaxis], ref_axis, axis)
    flip = np.einsum("ij,ij->i", axis, ref_axis) < 0.0
    axis = np.where(flip[:, np.newaxis], -axis, axis)
    angle = np.where(flip, -angle, angle)
    angle = angle + _TWO_PI * np.round((ref_angle - angle) / _TWO_PI)
    return _out(axis, single), _out(angle, single)


def axis_angle_filter(quats, start=None) -> tuple[np.ndarray, np.ndarray]:
    """Axes ``(K, 3)`` and angles ``(K,)`` for a sequence of orientations ``(K, 4)``, continuous.

    Each element is made compatible with the previous one (:func:`axis_angle_compatible`),
    so the axis does not flip and the angle does not jump by whole turns between keys.
    ``start`` is an ``(axis, angle)`` pair for the first element to follow; without it
    the first takes its shortest form (angle in ``[0, π]``).
    """
    quats, _ = _unit_quats(quats, "quats")
    if start is None:
        first = quats[0] if quats[0, 0] >= 0.0 else -quats[0]
        previous_axis, previous_angle = quat_to_axis_angle(first)
    else:
        previous_axis, previous_angle = start
    axes, angles = np.empty((len(quats), 3)), np.empty(len(quats))
    for index, q in enumerate(quats):
        previous_axis, previous_angle = axis_angle_compatible(q, previous_axis, previous_angle)
        axes[index], angles[index] = previous_axis, previous_angle
    return axes, angles


# -- matrices ---------------------------------------------------------------------------


def quat_to_matrix(q) -> np.ndarray:
    """3×3 rotation matrix ``(3, 3)``/``(N, 3, 3)`` of (normalised) ``q``, for ``v' = R v``."""
    q, single = _unit_quats(q, "q")
    w, x, y, z = q.T
    matrices = np.empty((len(q), 3, 3))
    matrices[:, 0, 0] = 1.0 - 2.0 * (y * y + z * z)
    matrices[:, 0, 1] = 2.0 * (x * y - w * z)
    matrices[:, 0, 2] = 2.0 * (x * z + w * y)
    matrices[:, 1, 0] = 2.0 * (x * y + w * z)
    matrices[:, 1, 1] = 1.0 - 2.0 * (x * x + z * z)
    matrices[:, 1, 2] = 2.0 * (y * z - w * x)
    matrices[:, 2, 0] = 2.0 * (x * z - w * y)
    matrices[:, 2, 1] = 2.0 * (y * z + w * x)
    matrices[:, 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return _out(matrices, single)


def quat_from_matrix(matrix, tolerance: float = 1e-6) -> np.ndarray:
    """Unit quaternion (with ``w >= 0``) of a rotation matrix ``(3, 3)``/``(N, 3, 3)``.

    Shepperd (1978) / Shoemake (1985): the largest of ``4w² = 1 + tr``, ``4x² = 1 + m00 -
    m11 - m22`` (and y, z alike) is computed from the diagonal, the other three components
    from sums and differences of the off-diagonal pairs divided by it, so no branch
    divides by a small number. A matrix further than ``tolerance`` from orthonormal with
    determinant +1 raises :class:`DegenerateGeometryError` (it is not a rotation).
    """
    m, single = _matrices(matrix, "matrix")
    gram = np.einsum("nji,njk->nik", m, m) - np.eye(3)
    if np.any(np.abs(gram) > tolerance) or np.any(np.linalg.det(m) < 0.0):
        raise DegenerateGeometryError(
            "{name} is not a rotation matrix (orthonormal with determinant +1)", name="matrix"
        )
    m00, m11, m22 = m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]
    squares4 = np.stack((1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22,
                         1 - m00 - m11 + m22), axis=1)  # fmt: skip
    branch = np.argmax(squares4, axis=1)
    big = 0.5 * np.sqrt(np.maximum(squares4[np.arange(len(m)), branch], 0.0))
    scale = 0.25 / big
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    candidates = np.stack(
        (
            np.stack((big, d21 * scale, d02 * scale, d10 * scale), axis=1),
            np.stack((d21 * scale, big, s01 * scale, s02 * scale), axis=1),
            np.stack((d02 * scale, s01 * scale, big, s12 * scale), axis=1),
            np.stack((d10 * scale, s02 * scale, s12 * scale, big), axis=1),
        ),
        axis=1,
    )
    quats = candidates[np.arange(len(m)), branch]
    quats /= np.linalg.norm(quats, axis=1)[:, np.newaxis]
    quats[quats[:, 0] < 0.0] *= -1.0
    return _out(quats, single)


# -- acting on vectors ------------------------------------------------------------------


def quat_rotate(q, vectors) -> np.ndarray:
    """Rotate ``vectors`` ``(3,)``/``(N, 3)`` by (normalised) ``q``: ``q v q*``.

    Uses ``v' = v + 2w (u × v) + 2 u × (u × v)`` with ``u = (x, y, z)``.
    """
    q, single_q = _unit_quats(q, "q")
    vectors, single_v = as_float_array(vectors, "vectors")
    q, vectors = _broadcast(q, vectors)
    w, u = q[:, :1], q[:, 1:]
    uv = np.cross(u, vectors)
    return _out(vectors + 2.0 * (w * uv + np.cross(u, uv)), single_q and single_v)


def quat_from_two_vectors(a, b) -> np.ndarray:
    """The shortest-arc rotation taking direction ``a`` to direction ``b`` (neither zero).

    With ``ĥ`` the unit bisector of ``â`` and ``b̂``, ``q = (â·ĥ, â × ĥ)`` (a rotation by
    twice the angle from ``â`` to ``ĥ``). When ``a·b < 0`` the bisector is ill-conditioned,
    so the rotation is split into a half turn about an axis ``m ⟂ â`` (in the direction of
    ``â × b̂``; any perpendicular axis for exactly opposite vectors) followed by the small,
    well-conditioned rotation from ``-â`` to ``b̂``: ``â`` still lands on ``b̂`` to rounding.
    """
    a, single_a = _unit_vectors(a, "a")
    b, single_b = _unit_vectors(b, "b")
    a, b = _broadcast(a, b)
    obtuse = np.einsum("ij,ij->i", a, b) < 0.0
    start = np.where(obtuse[:, np.newaxis], -a, a)
    bisector = start + b
    bisector /= np.linalg.norm(bisector, axis=1)[:, np.newaxis]
    quats = np.concatenate(
        (np.einsum("ij,ij->i", start, bisector)[:, np.newaxis], np.cross(start, bisector)), 1
    )
    if np.any(obtuse):
        half_turn = np.zeros((int(np.count_nonzero(obtuse)), 4))
        half_turn[:, 1:] = _half_turn_axes(a[obtuse], b[obtuse])
        quats[obtuse] = quat_multiply(quats[obtuse], half_turn)
    return _out(quats, single_a and single_b)


def _half_turn_axes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Unit axes ⟂ ``a``, along ``a × b`` where that is usable, else along ``a × eₖ``."""
    axes = np.cross(a, b)
    axes -= np.einsum("ij,ij->i", axes, a)[:, np.newaxis] * a
    length = np.linalg.norm(axes, axis=1)
    usable = length > 1e-300
    least_aligned = np.eye(3)[np.argmin(np.abs(a), axis=1)]
    fallback = np.cross(a, least_aligned)
    axes = np.where(usable[:, np.newaxis], axes, fallback)
    return axes / np.linalg.norm(axes, axis=1)[:, np.newaxis]


# -- interpolation ----------------------------------------------------------------------


def quat_slerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Spherical linear interpolation from ``q0`` (t = 0) to ``q1`` (t = 1), shortest path.

    Shoemake (1985): ``(sin((1-t)φ) q0 + sin(tφ) q1) / sin φ`` with ``φ`` the angle
    between the unit 4-vectors, after negating ``q1`` when ``q0·q1 < 0`` (so the path is
    the shorter of the two arcs; ``shortest=False`` keeps ``q1`` as given, so the result
    moves continuously with its inputs). ``φ = 2 atan2(|q0 - q1|, |q0 + q1|)`` stays accurate
    for close inputs; below ``φ = 1e-8`` normalised lerp is used. ``t`` (scalar or
    ``(N,)``) outside ``[0, 1]`` extrapolates along the same great circle at the same
    angular speed. Inputs are normalised; the result is a unit quaternion.
    """
    q0, single_0 = _unit_quats(q0, "q0")
    q1, single_1 = _unit_quats(q1, "q1")
    t, single_t = as_float_vector(t, "t")
    q0, q1, t = _broadcast(q0, q1, t)
    if shortest:
        q1 = np.where((np.einsum("ij,ij->i", q0, q1) < 0.0)[:, np.newaxis], -q1, q1)
    phi = 2.0 * np.arctan2(np.linalg.norm(q0 - q1, axis=1), np.linalg.norm(q0 + q1, axis=1))
    near = phi < _SLERP_NLERP_ANGLE
    safe_sin = np.where(near, 1.0, np.sin(phi))
    w0 = np.where(near, 1.0 - t, np.sin((1.0 - t) * phi) / safe_sin)
    w1 = np.where(near, t, np.sin(t * phi) / safe_sin)
    result = w0[:, np.newaxis] * q0 + w1[:, np.newaxis] * q1
    result /= np.linalg.norm(result, axis=1)[:, np.newaxis]
    return _out(result, single_0 and single_1 and single_t)


def quat_squad(keys, times, t) -> np.ndarray:
    """Spherical quadrangle interpolation (squad) through ``keys`` at ``times``, at ``t``.

    Shoemake (1987): on the segment from ``qᵢ`` to ``qᵢ₊₁`` with ``h = (t - tᵢ) / Δᵢ``,
    ``squad = slerp(slerp(qᵢ, qᵢ₊₁, h), slerp(sᵢ, sᵢ₊₁, h), 2h(1 - h))``. The inner
    control points ``sᵢ = qᵢ exp(aᵢ)`` make the angular velocity continuous at every
    inner key, also for unequal spacing: with ``Lᵢ = log(qᵢ⁻¹ qᵢ₊₁)``,
    ``aᵢ = (Δᵢ Lᵢ₋₁ - Δᵢ₋₁ Lᵢ) / (2 (Δᵢ₋₁ + Δᵢ))``, so the velocity at ``qᵢ`` is
    ``qᵢ (Lᵢ₋₁ + Lᵢ) / (Δᵢ₋₁ + Δᵢ)`` from both sides (for equal spacing this is
    Shoemake's ``sᵢ = qᵢ exp(-(log(qᵢ⁻¹ qᵢ₊₁) + log(qᵢ⁻¹ qᵢ₋₁)) / 4)``). The end keys
    are their own control points. The curve passes through every key; for two keys it
    is the slerp.

    Parameters
    ----------
    keys : array_like, shape (K, 4)
        Orientations, K >= 2 (normalised; signs are made continuous first).
    times : array_like, shape (K,)
        Strictly increasing key times.
    t : float or array_like, shape (M,)
        Where to evaluate; before the first key the first key, after the last the last.

    Returns
    -------
    numpy.ndarray, shape (4,) or (M, 4)
        Unit quaternions.

    Raises
    ------
    InsufficientInputError
        Fewer than 2 keys.
    ValueError
        ``times`` not of length K or not strictly increasing.
    DegenerateGeometryError, NonFiniteInputError
        A zero quaternion; NaN or infinity.
    """
    keys, _ = _unit_quats(keys, "keys")
    times, _ = as_float_vector(times, "times")
    t, single = as_float_vector(t, "t")
    if len(keys) < 2:
        raise InsufficientInputError("Squad needs at least 2 keys; got {count}", count=len(keys))
    if times.shape != (len(keys),) or not np.all(np.diff(times) > 0.0):
        raise ValueError("times must be strictly increasing, one per key")
    keys = quat_make_continuous(keys)
    spans = np.diff(times)
    logs = _quat_log(quat_multiply(quat_conjugate(keys[:-1]), keys[1:]))  # (K-1, 3)
    offsets = np.zeros((len(keys), 3))
    before, after = spans[:-1, np.newaxis], spans[1:, np.newaxis]
    offsets[1:-1] = (after * logs[:-1] - before * logs[1:]) / (2.0 * (before + after))
    controls = quat_multiply(keys, _quat_exp(offsets))
    t = np.clip(t, times[0], times[-1])
    segment = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(keys) - 2)
    h = (t - times[segment]) / spans[segment]
    outer = quat_slerp(keys[segment], keys[segment + 1], h)
    # The control points and the blend take the arc as given (the keys are continuous):
    # choosing the shorter arc could switch inside a segment, a jump.
    inner = quat_slerp(controls[segment], controls[segment + 1], h, shortest=False)
    squad = quat_slerp(outer, inner, 2.0 * h * (1.0 - h), shortest=False)
    return _out(np.atleast_2d(squad), single)


def _quat_log(q: np.ndarray) -> np.ndarray:
    """``(N, 3)``: the vector ``θ/2 â`` of unit quaternions ``(cos θ/2, sin θ/2 â)`` ``(N, 4)``."""
    length = np.linalg.norm(q[:, 1:], axis=1)
    half = np.arctan2(length, q[:, 0])
    scale = np.where(length > 0.0, half / np.where(length > 0.0, length, 1.0), 1.0)
    return q[:, 1:] * scale[:, np.newaxis]


def _quat_exp(vectors: np.ndarray) -> np.ndarray:
    """``(N, 4)``: the unit quaternions ``(cos |v|, sin |v| v̂)`` of vectors ``(N, 3)``."""
    length = np.linalg.norm(vectors, axis=1)
    sinc = np.where(length > 0.0, np.sin(length) / np.where(length > 0.0, length, 1.0), 1.0)
    return np.column_stack((np.cos(length), vectors * sinc[:, np.newaxis]))


def quat_make_continuous(quats) -> np.ndarray:
    """Flip signs along a sequence ``(K, 4)`` so neighbours lie on the same side (q·q' ≥ 0).

    The orientations are unchanged; interpolating the components of the result then
    never passes near the zero quaternion (for keyframes).
    """
    quats, _ = _quats(quats, "quats")
    dots = np.einsum("ij,ij->i", quats[1:], quats[:-1])
    signs = np.concatenate(([1.0], np.cumprod(np.where(dots < 0.0, -1.0, 1.0))))
    return quats * signs[:, np.newaxis]


# -- Euler angles -----------------------------------------------------------------------


def quat_from_euler(euler, order: str = "XYZ") -> np.ndarray:
    """Quaternion of Blender Euler angles ``(3,)``/``(N, 3)`` (radians) in ``order``.

    ``order = "ABC"`` rotates about A first, then B, then C, all about fixed axes:
    ``q = q_C q_B q_A``.
    """
    euler, single = as_float_array(euler, "euler")
    quats = np.zeros((len(euler), 4))
    quats[:, 0] = 1.0
    _order_indices(order)
    for axis in order:
        index = _AXIS_INDEX[axis]
        half = 0.5 * euler[:, index]
        elementary = np.zeros((len(euler), 4))
        elementary[:, 0] = np.cos(half)
        elementary[:, 1 + index] = np.sin(half)
        quats = quat_multiply(elementary, quats)
    return _out(quats, single)


def _euler_solutions(q: np.ndarray, order: str) -> tuple[Angle, Angle]:
    """Both Euler triples ``(N, 3)`` of ``q`` (any length) in ``order``, wrapped into
    ``[-π, π]``, as :class:`~._angles.Angle` (the second is the flip).

    Read directly from the quaternion (Bernardes and Viollet, "Quaternion to Euler angles
    conversion: A direct, general and computationally efficient method", PLoS ONE 17(11),
    2022), not from matrix entries: for ``R = R_k(c) R_j(b) R_i(a)`` with ``s = ±1`` the
    parity of ``(i, j, k)``, the pairs ``(α, β) = (w - q_j, q_i + s q_k)`` and
    ``(γ, δ) = (q_j + w, s q_k - q_i)`` give ``b = 2 atan2(|γδ|, |αβ|) - π/2``,
    ``a = θ₊ - θ₋`` and ``c = s (θ₊ + θ₋)`` with ``θ₊ = atan2(β, α)`` and
    ``θ₋ = atan2(δ, γ)``. Each angle is then as accurate as the quaternion: near gimbal
    lock (``b → ±π/2``) the one pair is small, its angle ill-determined, and its error is
    scaled by that small pair again when the rotation is rebuilt.

    Every angle is rounded once (:mod:`._angles`): the pairs are error-free sums (their
    roundings go into the corrections of ``θ±``), ``θ±`` are quarter turns plus an
    ``atan2`` within ±π/4, ``b = 2 atan2(|γδ| - |αβ|, |γδ| + |αβ|)`` (the same angle
    turned by π/4, so ``- π/2`` is not rounded), and sums, flips and wraps move quarter
    turns. The quaternion is scaled by a power of two, never normalised (the angles do
    not depend on its length, and normalising would round it).

    Exactly at the lock (the small pair below ``_GIMBAL_PAIR`` of the quaternion, where
    its angle is rounding noise) the third angle is 0 as in Blender, and both solutions
    coincide; this moves the rotation by less than the pair itself. The second solution
    is ``(a + π, π - b, c + π)``.
    """
    i, j, k, odd = _order_indices(order)
    s = -1.0 if odd else 1.0
    q = np.ldexp(q, -np.frexp(np.abs(q).max(axis=1, keepdims=True))[1])
    w, vector = q[:, 0], q[:, 1:]
    alpha, alpha_error = two_sum(w, -vector[:, j])
    beta, beta_error = two_sum(vector[:, i], s * vector[:, k])
    gamma, gamma_error = two_sum(vector[:, j], w)
    delta, delta_error = two_sum(s * vector[:, k], -vector[:, i])
    plus = atan2_turns(beta, alpha, beta_error, alpha_error)  # θ₊
    minus = atan2_turns(delta, gamma, delta_error, gamma_error)  # θ₋
    outer, inner = np.hypot(alpha, beta), np.hypot(gamma, delta)
    size = np.hypot(outer, inner)
    at_minus = inner <= _GIMBAL_PAIR * size  # middle angle -π/2
    at_plus = ~at_minus & (outer <= _GIMBAL_PAIR * size)  # middle angle +π/2
    locked = at_minus | at_plus
    zero = np.zeros(len(q))
    first_angle = plus.plus(minus.scaled(-1.0))
    first_angle = plus.scaled(2.0).where(at_minus, first_angle)
    first_angle = minus.scaled(-2.0).where(at_plus, first_angle)
    third_angle = Angle(zero, zero, zero).where(locked, plus.plus(minus).scaled(s))
    middle = Angle(zero, 2.0 * np.arctan2(inner - outer, inner + outer), zero)
    columns = [None, None, None]
    columns[i], columns[j], columns[k] = first_angle, middle, third_angle
    first = stack(columns).wrapped()
    columns[i], columns[j], columns[k] = (
        first_angle.turned(2.0),
        middle.scaled(-1.0).turned(2.0),
        third_angle.turned(2.0),
    )
    second = first.where(locked[:, np.newaxis], stack(columns).wrapped())
    return first, second


def quat_to_euler(q, order: str = "XYZ", compatible=None) -> np.ndarray:
    """Blender Euler angles ``(3,)``/``(N, 3)`` in radians of (normalised) ``q`` in ``order``.

    Without ``compatible``: of the two solutions (both in ``[-π, π]``) the one with the
    smaller sum of absolute angles, Blender's choice in ``mat3_normalized_to_eulO``.
    With ``compatible`` (Euler angles ``(3,)``/``(N, 3)``): each component of each solution
    is shifted by whole turns to lie within π of the reference, and the solution closer
    to it (sum of absolute differences) is returned, as Blender's
    ``mat3_normalized_to_compatible_eulO`` / ``Euler.make_compatible`` do, so animation
    curves stay continuous.

    Each angle is rounded once (see ``_euler_solutions``), so the rotation of the result
    is within about 2.5 eps (radians) of ``q``'s: the rounding of three float angles.
    """
    q, _, single = _nonzero_quats(q, "q")
    first, second = _euler_solutions(q, order)
    if compatible is None:
        take_second = np.abs(first.approx()).sum(axis=1) > np.abs(second.approx()).sum(axis=1)
    else:
        reference, _ = as_float_array(compatible, "compatible")
        shape = np.broadcast_shapes(first.turns.shape, reference.shape)
        reference = np.broadcast_to(reference, shape)
        first = first.broadcast_to(shape).near(reference)
        second = second.broadcast_to(shape).near(reference)
        take_second = np.abs(first.approx() - reference).sum(axis=1) > np.abs(
            second.approx() - reference
        ).sum(axis=1)
        single = single and np.ndim(compatible) == 1
    return _out(second.where(take_second[:, np.newaxis], first).value(), single)


def euler_filter(quats, order: str = "XYZ", start=None) -> np.ndarray:
    """Euler angles ``(K, 3)`` for a sequence of orientations ``(K, 4)``, free of flips.

    Each element is converted compatibly with the previous one (see
    :func:`quat_to_euler`), so consecutive angles never jump by a whole turn or flip to
    the other solution, like Blender's Discontinuity (Euler) Filter. The first element is
    made compatible with ``start`` (Euler angles) if given, else takes Blender's choice.
    The loop is over the sequence (each step depends on the previous), vectorised within.
    """
    quats, _, _ = _nonzero_quats(quats, "quats")
    first, second = _euler_solutions(quats, order)
    if start is None:
        previous = quat_to_euler(quats[0], order)
    else:
        previous, _ = as_float_array(start, "start")
        previous = previous[0]
    # The loop decides on the angles rounded several times; the result rounds once.
    candidates = np.stack((first.approx(), second.approx()), axis=1)  # (K, 2, 3)
    picks = np.empty(len(quats), dtype=int)
    turns = np.empty((len(quats), 3))
    for index, options in enumerate(candidates):
        shifts = np.round((previous - options) / _TWO_PI)
        options = options + _TWO_PI * shifts
        picks[index] = np.argmin(np.abs(options - previous).sum(axis=1))
        previous, turns[index] = options[picks[index]], shifts[picks[index]]
    return second.where(picks[:, np.newaxis] == 1, first).turned(4.0 * turns).value()
