# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""What counts as zero (and as too large): one rule for coincident points, zero lengths
and zero norms, and the range of magnitudes the ray solvers take.

Blender stores coordinates in float32 and welds points with *Merge by Distance*, whose
threshold defaults to ``1e-4`` and cannot be set below ``1e-6`` (nor can *Degenerate
Dissolve*'s). Points closer together than that smallest threshold are, for every
Blender tool, one point, and a direction through them is rounding noise. So:

- **Points coincide** when every one of them lies within :data:`ZERO_LENGTH` of their
  centroid (:func:`points_coincide`). Every fit (line, plane, circle, sphere) refuses
  coincident points, and a triangle or polygon whose corners coincide has zero area.
- **A vector has zero length** when its length is at most :data:`ZERO_LENGTH`: ray
  directions, rotation axes, and the norm of a quaternion (a rotation given as
  ``(w, x, y, z)``). A sphere whose radius is at most :data:`ZERO_LENGTH` is a point
  and has no surface to hit.
- **Too large**: the ray solvers square and multiply lengths (``|f|² |d|²`` and the
  like), so every ray origin and direction component, sphere centre coordinate and
  radius must be at most :data:`LARGEST_MAGNITUDE` (1e75) in magnitude: then no
  product overflows and none of the answers is lost to it. Scenes are refused beyond
  it, with a message, never answered wrongly.

The rule is absolute, in the units of the data (Blender units in the add-on), so it is
the same near the origin and 1e8 away from it, where the fits keep all their digits
(they centre the data first). Data on a scale where ``1e-6`` matters (micrometres in
metres) should be scaled up first, as it would be for Blender's own tools. Lines that
are nearly, but not exactly, degenerate (collinear points for a plane, a sliver
triangle) are judged by relative tolerances of their own, documented where they apply.
"""

import numpy as np

ZERO_LENGTH = 1e-6
LARGEST_MAGNITUDE = 1e75


def is_zero_length(lengths) -> np.ndarray:
    """Whether each length counts as zero: ``lengths <= ZERO_LENGTH`` (NaN is not zero)."""
    return np.asarray(lengths) <= ZERO_LENGTH


def largest_magnitude(array: np.ndarray) -> float:
    """The largest absolute value in ``array`` (0 for an empty one; NaN where it holds a
    NaN), from its largest and smallest values: no temporary array."""
    return float(np.maximum(np.max(array, initial=0.0), -np.min(array, initial=0.0)))


def too_large(array: np.ndarray) -> bool:
    """Whether any value of ``array`` exceeds :data:`LARGEST_MAGNITUDE` in magnitude."""
    return largest_magnitude(array) > LARGEST_MAGNITUDE


def points_coincide(deviations: np.ndarray) -> np.ndarray:
    """Whether points coincide, given as rows of deviations from their centroid
    ``(..., N, k)``: each lies within :data:`ZERO_LENGTH` of it. Returns ``(...)`` bool,
    one answer per set of ``N`` points."""
    squared = np.einsum("...ij,...ij->...i", deviations, deviations)
    return np.sqrt(np.max(squared, axis=-1)) <= ZERO_LENGTH
