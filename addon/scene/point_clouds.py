# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Point clouds as analytic spheres: every point of every evaluated point cloud.

A point is the sphere Cycles renders for it (``intern/cycles/blender/pointcloud.cpp``
and ``PointCloud::apply_transform``): centre = the world matrix applied to its
``position``; radius = its ``radius`` attribute (:data:`DEFAULT_RADIUS`, Cycles' value,
when there is none) times the cube root of ``|det A|`` (``A`` the matrix's linear part),
which is exact for uniform scale and Cycles' approximation otherwise.

The point clouds are those of the evaluated depsgraph: PointCloud objects, and point
cloud geometry that other objects' modifiers make (a Geometry Nodes "Mesh to Points" on
a mesh) or instance. The owner named for a point is the object the geometry comes from
(the point cloud object, or the object whose modifiers made the points). Points with a
radius of zero length (at most ``ZERO_LENGTH``, 1e-6: the core's rule) or less are no
sphere and are left out; a point cloud without points is
skipped; a NaN or infinite position or radius is an error that names the object.
"""

from dataclasses import dataclass

import numpy as np

from ..geometry.surfaces import PointGroup
from ..geometry.tolerances import is_zero_length
from .arrays import matrix_array, transform_points
from .errors import SceneInputError
from .points import is_result_object
from .view import is_visible

# Cycles' radius for point clouds without a "radius" attribute.
DEFAULT_RADIUS = 0.01


@dataclass(frozen=True, eq=False)
class PointCloudSpheres(PointGroup):
    """The points of point clouds as spheres: ``owner`` the object, ``element`` the point."""


def point_cloud_arrays(pointcloud) -> tuple[np.ndarray, np.ndarray]:
    """Local positions ``(P, 3)`` and radii ``(P,)`` float64 of a PointCloud (bulk reads)."""
    count = len(pointcloud.points)
    positions = np.empty(count * 3, dtype=np.float32)
    radii = np.full(count, DEFAULT_RADIUS, dtype=np.float32)
    if count:
        pointcloud.attributes["position"].data.foreach_get("vector", positions)
        radius = pointcloud.attributes.get("radius")
        if radius is not None and radius.domain == "POINT" and radius.data_type == "FLOAT":
            radius.data.foreach_get("value", radii)
    return positions.reshape(-1, 3).astype(np.float64), radii.astype(np.float64)


def world_spheres(matrix: np.ndarray, positions: np.ndarray, radii: np.ndarray, name: str):
    """World centres and radii of a point cloud under ``matrix``; raises on non-finite input."""
    for values, what in ((positions, "position"), (radii, "radius"), (matrix, "transform")):
        if np.isfinite(values).all():
            continue
        bad = np.flatnonzero(~np.isfinite(values.reshape(len(values), -1)).all(axis=1))
        if bad.size:
            raise SceneInputError(
                'Point cloud "{name}" has a non-finite {what} (NaN or infinity) at {where}; '
                "fix the point cloud or the modifiers that make it",
                name=name,
                what=what,
                where=f"point {int(bad[0])}" if what != "transform" else "its world matrix",
            )
    scale = abs(float(np.linalg.det(matrix[:3, :3]))) ** (1.0 / 3.0)
    return transform_points(matrix, positions), radii * scale


def _is_chosen(context, instance, owner, selected_only: bool) -> bool:
    """Whether a depsgraph instance's point cloud takes part (visible, selected if asked)."""
    source = instance.parent if instance.is_instance and instance.parent else owner
    if is_result_object(owner) or (not instance.is_instance and not is_visible(context, owner)):
        return False
    return not selected_only or source.select_get() or owner.select_get()


def point_cloud_spheres(context, selected_only: bool = False, first_owner: int = 0):
    """Every point of the evaluated point clouds as a sphere: ``(group, owner objects)``.

    ``group`` is a :class:`PointCloudSpheres` whose ``owner`` indexes ``owner objects``
    offset by ``first_owner`` (so it can follow other owners), and whose ``element`` is
    the point's index in its point cloud.

    Raises :class:`SceneInputError` naming the object on a NaN or infinite position,
    radius or world matrix.
    """
    depsgraph = context.evaluated_depsgraph_get()
    centers, radii, owners, elements, objects = [], [], [], [], []
    for instance in depsgraph.object_instances:
        evaluated = instance.object
        if evaluated.type != "POINTCLOUD":
            continue
        owner = evaluated.original
        if not _is_chosen(context, instance, owner, selected_only):
            continue
        positions, point_radii = point_cloud_arrays(evaluated.data)
        if not len(positions):
            continue
        world_centers, world_radii = world_spheres(
            matrix_array(instance.matrix_world), positions, point_radii, owner.name
        )
        kept = np.flatnonzero(~is_zero_length(world_radii))
        if len(kept) < len(world_radii):  # else no copies: every point is a sphere
            world_centers, world_radii = world_centers[kept], world_radii[kept]
        centers.append(world_centers)
        radii.append(world_radii)
        elements.append(kept)
        owners.append(np.full(len(kept), first_owner + len(objects), dtype=np.int64))
        objects.append(owner)
    if not objects:
        return PointCloudSpheres(np.zeros((0, 3)), np.zeros(0)), []
    group = PointCloudSpheres(
        centers=_joined(centers),
        radii=_joined(radii),
        owner=_joined(owners),
        element=_joined(elements),
    )
    return group, objects


def _joined(arrays: list) -> np.ndarray:
    """The arrays one after another (the one array itself when there is one: no copy)."""
    return arrays[0] if len(arrays) == 1 else np.concatenate(arrays)
