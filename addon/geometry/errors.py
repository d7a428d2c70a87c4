"""Domain errors of the geometry core.

Every function in ``addon.geometry`` raises one of these for input it cannot answer
(degenerate, non-finite, too little of it) instead of returning a silent default.
Operators turn them into an error report; the message is written for the user.
"""


class GeometryError(ValueError):
    """Input that has no geometric answer; the message says what to change."""


class DegenerateGeometryError(GeometryError):
    """Zero length, zero area, coincident points, a singular matrix and the like."""


class NonFiniteInputError(GeometryError):
    """NaN or infinity in the input."""


class InsufficientInputError(GeometryError):
    """Fewer elements than the computation needs (points, faces, vertices)."""
