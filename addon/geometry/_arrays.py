# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Input normalisation shared by the geometry core: shapes, dtype and finiteness."""

import numpy as np

from .errors import DegenerateGeometryError, NonFiniteInputError
from .tolerances import is_zero_length

# Components of a direction equal in magnitude to within this relative tolerance count
# as tied for the sign convention of canonical_sign.
SIGN_TIE_TOLERANCE = 1e-9


def as_float_array(
    values, name: str, width: int = 3, check_finite: bool = True
) -> tuple[np.ndarray, bool]:
    """Return ``values`` as a float64 array of shape ``(N, width)`` and whether it was one row.

    Accepts ``(width,)`` (one element) or ``(N, width)``. Raises
    :class:`NonFiniteInputError` on NaN or infinity (unless ``check_finite`` is false:
    the caller checks) and ``ValueError`` on a wrong shape.
    """
    array = real_array(values, name)
    single = array.ndim == 1
    if single:
        array = array[np.newaxis, :]
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(
            f"{name} must have shape ({width},) or (N, {width}), not {np.shape(values)}"
        )
    if check_finite:
        require_finite(array, name)
    return array, single


def real_array(values, name: str) -> np.ndarray:
    """``values`` as a float64 array. Anything but booleans, integers and floats raises
    ``TypeError``: numpy would drop a complex number's imaginary part with only a
    warning, and convert strings and objects with an unclear message or not at all."""
    array = np.asarray(values)
    if array.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be real numbers (float64), not an array of {array.dtype}")
    return array.astype(np.float64, copy=False)


def as_float_vector(values, name: str) -> tuple[np.ndarray, bool]:
    """Return ``values`` as a float64 array of shape ``(N,)`` and whether it was a scalar."""
    array = real_array(values, name)
    single = array.ndim == 0
    array = np.atleast_1d(array)
    if array.ndim != 1:
        raise ValueError(f"{name} must be a scalar or have shape (N,), not {np.shape(values)}")
    require_finite(array, name)
    return array, single


def require_finite(array: np.ndarray, name: str) -> None:
    """Raise :class:`NonFiniteInputError` if ``array`` holds NaN or infinity."""
    if not np.all(np.isfinite(array)):
        bad = int(np.count_nonzero(~np.isfinite(array)))
        raise NonFiniteInputError(
            "{name} contains {bad} non-finite value(s) (NaN or infinity)", name=name, bad=bad
        )


def require_nonzero_rows(array: np.ndarray, name: str) -> np.ndarray:
    """Return the row norms of ``array``; raise :class:`DegenerateGeometryError` on a zero row."""
    norms = np.linalg.norm(array, axis=-1)
    if np.any(is_zero_length(norms)):
        raise DegenerateGeometryError("{name} has zero length; give a non-zero vector", name=name)
    return norms


def centred(coordinates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The centroid ``(k,)`` and the centred coordinates ``(k, N)`` of ``coordinates (k, N)``.

    Centred in two steps: first subtract the first point (exact for data far from the
    origin with a small spread, by Sterbenz's lemma), then the mean of those differences.
    So coordinates like 1e8 plus a spread of a few units keep all their digits.
    The centred coordinates are a new C-contiguous array even for a transposed view
    (``points.T``), written in place: one copy of the data.
    """
    origin = coordinates[:, :1]
    shifted = np.subtract(coordinates, origin, out=np.empty(coordinates.shape))
    offset = shifted.mean(axis=1, keepdims=True)
    shifted -= offset
    return (origin + offset)[:, 0], shifted


def canonical_sign(vector: np.ndarray) -> np.ndarray:
    """``vector (3,)`` normalised, its sign chosen so its largest component is positive.

    Components equal in magnitude to within a relative 1e-9 are tied; the first wins.
    """
    vector = vector / np.linalg.norm(vector)
    magnitudes = np.abs(vector)
    axis = int(np.argmax(magnitudes >= magnitudes.max() * (1.0 - SIGN_TIE_TOLERANCE)))
    return vector if vector[axis] > 0.0 else -vector


def require_finite_sums(*sums) -> None:
    """Raise :class:`NonFiniteInputError` when sums of products of the data overflowed."""
    if not all(np.all(np.isfinite(value)) for value in sums):
        raise NonFiniteInputError(
            "The points are spread too far apart to fit in double precision (overflow)"
        )


def format_number(value: float) -> str:
    """``value`` with 6 significant digits, ``-0`` written as ``0`` (for equations)."""
    return f"{value + 0.0:.6g}"
