# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Analytic surfaces of the scene for ray casting, and the default ray.

An analytic sphere is an Empty with display type 'SPHERE': the unit sphere under
``matrix_world @ Scale(empty_display_size)``, read from the evaluated depsgraph (so
animation, constraints and drivers count). A translated, uniformly scaled and rotated
Empty is a sphere of radius ``empty_display_size × scale``; a parented, sheared or
non-uniformly scaled one is an ellipsoid (see :mod:`..geometry.surfaces`). A negative
scale mirrors the sphere and is allowed. Hidden Empties and CG Geometry's own result
objects are skipped. Quadric Empties (see :mod:`.quadrics`) join as one extra
:class:`~..geometry.quadrics.QuadricGroup`, after the sphere Empties in the owner list,
and the points of the evaluated point clouds (see :mod:`.point_clouds`) as one more,
after the quadrics.
"""

from typing import NamedTuple

import numpy as np
from bpy.app.translations import pgettext_iface

from ..geometry.affine import singular_transforms
from ..geometry.quadrics import QuadricGroup
from ..geometry.ray_scene import RayScene
from ..geometry.surfaces import SceneSurfaces
from ..geometry.tolerances import ZERO_LENGTH
from .arrays import matrix_array
from .collections import add_empty
from .errors import SceneInputError
from .point_clouds import point_cloud_spheres
from .points import is_result_object
from .quadrics import is_quadric, quadric_empties, world_quadrics
from .view import DepsgraphView, is_visible


def is_analytic_sphere(obj) -> bool:
    """True for a sphere Empty that is not one of CG Geometry's result objects (or a quadric)."""
    return (
        obj.type == "EMPTY"
        and obj.empty_display_type == "SPHERE"
        and not is_result_object(obj)
        and not is_quadric(obj)
    )


def add_analytic_sphere(context, name: str, location, radius: float):
    """A new analytic sphere Empty ``name`` of ``radius`` centred at ``location (3,)``,
    added as Blender's Add menu adds objects (selected, active, in the nearest editable
    collection)."""
    obj = add_empty(context, name)
    obj.empty_display_type = "SPHERE"
    obj.empty_display_size = radius
    obj.location = tuple(location)
    return obj


def sphere_empties(context, selected_only: bool = False) -> list:
    """The visible analytic sphere Empties of the view layer (only selected ones if asked)."""
    candidates = context.selected_objects if selected_only else context.visible_objects
    return [obj for obj in candidates if is_analytic_sphere(obj) and is_visible(context, obj)]


def unit_sphere_matrices(context, objects) -> np.ndarray:
    """``(K, 4, 4)`` float64: each Empty's evaluated world matrix times its display size."""
    if isinstance(context, DepsgraphView):
        return context.unit_sphere_matrices(objects)
    depsgraph = context.evaluated_depsgraph_get()
    matrices = np.empty((len(objects), 4, 4))
    for row, obj in enumerate(objects):
        evaluated = obj.evaluated_get(depsgraph)
        matrices[row] = matrix_array(evaluated.matrix_world)
        matrices[row, :3, :3] *= evaluated.empty_display_size
    return matrices


def scene_surfaces(
    context, selected_only: bool = False, required: bool = True
) -> tuple[SceneSurfaces, list]:
    """The scene's analytic surfaces and their owner objects (``owner`` indexes the list).

    Raises :class:`SceneInputError` naming the object when there is no sphere or quadric
    Empty nor point cloud to cast against (unless not ``required``: a render engine
    renders an empty frame), when an Empty's world matrix is non-finite or
    singular (a zero scale on some axis, its own or a parent's), when a quadric's
    parameters describe no surface, or when a point cloud has non-finite points.
    """
    objects = sphere_empties(context, selected_only)
    quadric_objects = quadric_empties(context, selected_only)
    points, cloud_objects = point_cloud_spheres(
        context, selected_only, first_owner=len(objects) + len(quadric_objects)
    )
    if required and not objects and not quadric_objects and not len(points):
        if selected_only:
            raise SceneInputError(
                "No selected sphere Empty or quadric to cast against, nor a point cloud: "
                "select one, or turn off Selected Only"
            )
        raise SceneInputError(
            "No visible sphere Empty or quadric to cast against, nor a point cloud: add one "
            "with Add › CG Geometry › Analytic Sphere or Quadric (or an Empty with display "
            "type Sphere)"
        )
    matrices = unit_sphere_matrices(context, objects)
    non_finite = np.flatnonzero(~np.all(np.isfinite(matrices), axis=(1, 2)))
    if non_finite.size:
        raise SceneInputError(
            'Sphere Empty "{name}" has a non-finite transform (NaN or infinity); '
            "fix its location, rotation and scale (and its parents')",
            name=objects[non_finite[0]].name,
        )
    singular = np.flatnonzero(singular_transforms(matrices, shortest=ZERO_LENGTH))
    if singular.size:
        raise SceneInputError(
            'Sphere Empty "{name}" has a zero scale on some axis (its world matrix is '
            "singular); give every axis a non-zero scale (check its parents too)",
            name=objects[singular[0]].name,
        )
    quadrics = QuadricGroup(
        world_quadrics(context, quadric_objects),
        owner=np.arange(len(objects), len(objects) + len(quadric_objects)),
    )
    extra = (quadrics, points) if len(points) else (quadrics,)
    surfaces = SceneSurfaces.from_sphere_matrices(matrices, extra=extra)
    return surfaces, objects + quadric_objects + cloud_objects


class SceneRays(NamedTuple):
    """The scene's analytic surfaces built once for casting (:func:`ray_scene`)."""

    scene: RayScene  # its hits' ``owner`` indexes ``objects``
    objects: list  # the sphere Empties, quadric Empties and point cloud objects


def ray_scene(context, selected_only: bool = False) -> SceneRays:
    """A :class:`..geometry.ray_scene.RayScene` of the surfaces :func:`scene_surfaces`
    finds, with their owner objects. The scene holds copies: changing the Blender scene
    afterwards does not change it. Raises as :func:`scene_surfaces`."""
    surfaces, objects = scene_surfaces(context, selected_only)
    return SceneRays(RayScene(surfaces), objects)


def _ray_frame(context) -> tuple[np.ndarray, str]:
    """The world matrix the default ray comes from and its name (object or 3D cursor)."""
    obj = context.active_object
    if obj is not None:
        return matrix_array(obj.matrix_world), obj.name
    return matrix_array(context.scene.cursor.matrix), pgettext_iface("3D Cursor")


def default_origin(context) -> np.ndarray:
    """The default ray origin: the active object's world location, else the 3D cursor's."""
    matrix, _ = _ray_frame(context)
    return matrix[:3, 3].copy()


def default_direction(context) -> np.ndarray:
    """The default ray direction: the active object's local −Z axis in world space (unit),
    else the 3D cursor's −Z axis.

    Raises :class:`SceneInputError` when the active object has a zero scale along Z or a
    non-finite world matrix.
    """
    matrix, source = _ray_frame(context)
    if not np.all(np.isfinite(matrix)):
        raise SceneInputError(
            '"{source}" has a non-finite transform (NaN or infinity); fix its location, '
            "rotation and scale, or set the ray origin and direction",
            source=source,
        )
    direction = -matrix[:3, 2]
    length = float(np.linalg.norm(direction))
    if length == 0.0:
        raise SceneInputError(
            '"{source}" has no −Z axis to cast along (zero scale on Z); '
            "give it a non-zero scale or set the ray direction",
            source=source,
        )
    return direction / length
