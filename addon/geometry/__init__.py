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
from .line_fit import (
    LineFit2D,
    LineFit3D,
    PlaneLineFit,
    fit_line_2d,
    fit_line_3d,
    fit_line_in_plane,
    line_mesh_arrays,
)

__all__ = [
    "DegenerateGeometryError",
    "GeometryError",
    "InsufficientInputError",
    "LineFit2D",
    "LineFit3D",
    "NonFiniteInputError",
    "PlaneLineFit",
    "fit_line_2d",
    "fit_line_3d",
    "fit_line_in_plane",
    "line_mesh_arrays",
]
