# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The script API of CG Geometry: what the operators do, as functions returning records.

Import it from the installed extension (inside Blender, or with the ``bpy`` module)::

    import importlib
    api = importlib.import_module("bl_ext.user_default.cg_geometry.addon.api")
    result = api.render_surfaces(bpy.context, "DEPTH")   # RenderResult arrays

Each function takes ``bpy.context`` (it reads the scene, the selection and the mode from
it) and the options of its operator as arguments, does exactly what the operator does
(the same result objects, panel properties and image), and returns a result record
instead of a report. The guarantees are the operators': bad input raises one of
:data:`USER_ERRORS` with the message the operator would report, before anything in the
scene has changed; nothing else is raised for bad input. The operators' poll checks
(Object Mode, Edit Mode on a mesh, a selection) are the caller's: called in another
state a function reports what it found (for example "No face is selected").

- :func:`cast_ray` (``cg_geometry.cast_ray``) returns a :class:`RayResult`;
- :func:`cast_rays_from_mesh` (``cg_geometry.cast_rays_from_mesh``, on a mesh object)
  a :class:`MeshCast`;
- :func:`render_surfaces` (``cg_geometry.render_surfaces``) a :class:`RenderResult`;
- :func:`fit_line` (``cg_geometry.fit_line``) a :class:`LineFitResult`;
- :func:`fit_shape` (``cg_geometry.fit_plane``, ``fit_circle``, ``fit_sphere``, by its
  ``shape`` argument) a :class:`FitResult`;
- :func:`make_quaternions_continuous` (the operator of the same name, on any objects)
  a :class:`ContinuityResult`;
- :func:`rotate_objects` (``cg_geometry.rotate_quaternion``) a :class:`RotateResult`,
  :func:`animate_rotation` (``cg_geometry.slerp_keyframes``) an
  :class:`AnimationResult`, :func:`convert_rotation_mode` (the operator of the same
  name) a :class:`ConvertResult`;
- :func:`barycentric_weights`, :func:`interpolate_at_point`, :func:`barycentric_colors`
  (the operators of the same names) :class:`Weights`, :class:`Interpolation`,
  :class:`Coloring`;
- :func:`add_quadric` (``cg_geometry.add_quadric``) the new Empty, and
  :func:`quadrics_to_meshes` (``cg_geometry.quadric_to_mesh``, on
  :func:`selected_quadrics` or any quadric Empties) the new mesh objects;
- :func:`ray_scene` (no operator: what ``cast_ray`` casts against, built once) a
  :class:`SceneRays`, whose ``scene`` casts batch after batch of rays.

``render_surfaces`` renders at once and also saves a PNG when given ``filepath``; unlike
the operator it leaves ``scene.cg_geometry.render`` (the panel's record) alone. The
pure core, without Blender, is :mod:`.geometry`.
"""

from .scene.barycentric import (
    Coloring,
    Interpolation,
    Weights,
    barycentric_colors,
    barycentric_weights,
    interpolate_at_point,
)
from .scene.closest_points import ClosestPoints, closest_points_from_objects
from .scene.errors import USER_ERRORS, GeometryError, SceneInputError
from .scene.fits import FitResult, fit_shape
from .scene.line_fit import LineFitResult, fit_line
from .scene.mesh_rays import MeshCast, cast_rays_from_mesh
from .scene.quadric_objects import add_quadric, quadrics_to_meshes, selected_quadrics
from .scene.ray_cast import RayResult, cast_ray
from .scene.render import RenderResult, render_surfaces
from .scene.rotation import (
    AnimationResult,
    ConvertResult,
    RotateResult,
    animate_rotation,
    convert_rotation_mode,
    rotate_objects,
)
from .scene.rotation_keys import ContinuityResult, make_quaternions_continuous
from .scene.surfaces import SceneRays, ray_scene

__all__ = [
    "USER_ERRORS",
    "AnimationResult",
    "ClosestPoints",
    "Coloring",
    "ContinuityResult",
    "ConvertResult",
    "FitResult",
    "GeometryError",
    "Interpolation",
    "LineFitResult",
    "MeshCast",
    "RayResult",
    "RenderResult",
    "RotateResult",
    "SceneInputError",
    "SceneRays",
    "Weights",
    "add_quadric",
    "animate_rotation",
    "barycentric_colors",
    "barycentric_weights",
    "cast_ray",
    "cast_rays_from_mesh",
    "closest_points_from_objects",
    "convert_rotation_mode",
    "fit_line",
    "fit_shape",
    "interpolate_at_point",
    "make_quaternions_continuous",
    "quadrics_to_meshes",
    "ray_scene",
    "render_surfaces",
    "rotate_objects",
    "selected_quadrics",
]
