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
from .rays import RayHits, prepare_interval, prepare_rays
from .spheres import SphereRoots, intersect_rays_spheres, sphere_roots

__all__ = [
    "DegenerateGeometryError",
    "GeometryError",
    "InsufficientInputError",
    "LineFit2D",
    "LineFit3D",
    "NonFiniteInputError",
    "PlaneLineFit",
    "RayHits",
    "SphereRoots",
    "fit_line_2d",
    "fit_line_3d",
    "fit_line_in_plane",
    "intersect_rays_spheres",
    "line_mesh_arrays",
    "prepare_interval",
    "prepare_rays",
    "sphere_roots",
]
