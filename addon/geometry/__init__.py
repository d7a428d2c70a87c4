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
from .quadrics import (
    Quadric,
    SurfaceMesh,
    canonical_quadric,
    cone,
    cylinder,
    ellipsoid,
    hyperboloid_one_sheet,
    hyperboloid_two_sheets,
    intersect_rays_quadrics,
    paraboloid,
    sphere,
    tessellate_quadric,
    transform_quadric,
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
    "Quadric",
    "RayHits",
    "SphereRoots",
    "SurfaceMesh",
    "canonical_quadric",
    "cone",
    "cylinder",
    "ellipsoid",
    "fit_line_2d",
    "fit_line_3d",
    "fit_line_in_plane",
    "hyperboloid_one_sheet",
    "hyperboloid_two_sheets",
    "intersect_rays_quadrics",
    "intersect_rays_spheres",
    "line_mesh_arrays",
    "paraboloid",
    "prepare_interval",
    "prepare_rays",
    "sphere",
    "sphere_roots",
    "tessellate_quadric",
    "transform_quadric",
]
