# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Checks of affine 4×4 transforms shared by the ellipsoids and the quadrics.

A transform is affine when its bottom row is exactly ``(0, 0, 0, 1)``; its linear part
``A`` counts as singular (not invertible in floating point) when the ratio of its
smallest to its largest singular value is at most
:data:`SINGULAR_TRANSFORM_TOLERANCE`. The callers word the error for their own input.
"""

import numpy as np

# A linear part whose smallest/largest singular values fall below this is not invertible.
SINGULAR_TRANSFORM_TOLERANCE = 1e-12

_BOTTOM_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def non_affine(matrices) -> np.ndarray:
    """Which matrices have a bottom row other than ``(0, 0, 0, 1)``.

    Parameters
    ----------
    matrices : (K, 4, 4) or (4, 4) float64

    Returns
    -------
    (K,) bool (one entry for a single matrix)
    """
    matrices = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
    return np.any(matrices[:, 3] != _BOTTOM_ROW, axis=1)


def singular_transforms(matrices, shortest: float = 0.0) -> np.ndarray:
    """Which affine matrices have a (numerically) singular linear part.

    Parameters
    ----------
    matrices : (K, 4, 4) or (4, 4) float64, finite
    shortest : float
        Also singular: a smallest singular value at most this. The matrices of unit
        spheres pass ``ZERO_LENGTH``: their semi-axes are those values, and a semi-axis
        of zero length (:mod:`.tolerances`) leaves no surface.

    Returns
    -------
    (K,) bool: smallest singular value of ``A`` ``<= SINGULAR_TRANSFORM_TOLERANCE``
    times its largest, or ``<= shortest``.
    """
    matrices = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
    if not len(matrices):
        return np.zeros(0, dtype=bool)
    values = np.linalg.svd(matrices[:, :3, :3], compute_uv=False)
    smallest = values[:, -1]
    return (smallest <= SINGULAR_TRANSFORM_TOLERANCE * values[:, 0]) | (smallest <= shortest)
