"""Pure numpy geometry core of CG Geometry: no ``bpy``, ``mathutils`` or ``gpu`` here.

Everything works on float64 arrays, accepts one element ``(3,)`` or many ``(N, 3)``,
and raises a :class:`GeometryError` subclass for input without an answer.
"""

from .errors import (
    DegenerateGeometryError,
    GeometryError,
    InsufficientInputError,
    NonFiniteInputError,
)

__all__ = [
    "DegenerateGeometryError",
    "GeometryError",
    "InsufficientInputError",
    "NonFiniteInputError",
]
