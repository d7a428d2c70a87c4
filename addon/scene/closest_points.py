# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The nearest analytic surface of mesh vertices, face centres and cloud points, as
attributes.

:func:`closest_points_from_objects` is the script API of
``cg_geometry.closest_points_from_mesh``: for every vertex (domain ``POINT``) or face
centre (``FACE``) of the selected meshes, and every point of the selected point clouds,
it finds the nearest of the visible analytic surfaces (:func:`.surfaces.scene_surfaces`:
sphere Empties, ellipsoids, sphere and ellipsoid quadrics, the points of point clouds)
through :func:`..geometry.point_queries.closest_points`, the objects measured left out,
and writes on that domain, in world space, for Geometry Nodes and shaders:

- ``cg_distance`` (float): the signed distance, negative inside the nearest surface;
- ``cg_closest_point`` and ``cg_closest_normal`` (vectors): the closest point and the
  unit outward normal there;
- ``cg_closest_index`` (int): the surface's object, an index into the data's ID property
  ``cg_closest_objects`` (the names of the surfaces' objects);
- ``cg_closest_element`` (int): the point of a point cloud (0 for other surfaces);
- ``cg_inside`` (boolean): whether any closed surface holds the element.

Elliptic quadrics (radii that differ, uneven scale or shear) and clipped spheres,
ellipsoids and hyperboloids are left out, and the result names them. An attribute of one of these names but of
another type or domain is replaced.
Everything is computed before any data changes; objects in Edit Mode are refused (their
edits are not in the mesh yet).
"""

import time
from typing import NamedTuple

import numpy as np

from ..geometry.point_queries import closest_points, handles_quadric
from ..geometry.quadrics import QuadricGroup
from ..geometry.surfaces import EllipsoidGroup, SceneSurfaces, SphereGroup
from .arrays import matrix_array, transform_points
from .errors import SceneInputError
from .surfaces import scene_surfaces

DOMAINS = ("POINT", "FACE")
# name -> (Blender data type, foreach_set field, Values field)
ATTRIBUTES = {
    "cg_distance": ("FLOAT", "value", "distance"),
    "cg_closest_point": ("FLOAT_VECTOR", "vector", "point"),
    "cg_closest_normal": ("FLOAT_VECTOR", "vector", "normal"),
    "cg_closest_index": ("INT", "value", "index"),
    "cg_closest_element": ("INT", "value", "element"),
    "cg_inside": ("BOOLEAN", "value", "inside"),
}
OBJECTS_PROPERTY = "cg_closest_objects"
KINDS = ("MESH", "POINTCLOUD")


class ClosestPoints(NamedTuple):
    """What a query did: the objects measured, the domain, the elements measured, how
    many lie inside a closed surface, the smallest and largest signed distance, the
    surfaces' objects (``cg_closest_index`` indexes them), the quadrics left out (the
    point queries do not handle their shape) and the time it took."""

    objects: tuple
    domain: str
    elements: int
    inside: int
    nearest: float
    farthest: float
    surfaces: tuple
    skipped: tuple
    seconds: float


class _Values(NamedTuple):
    """The attribute values of one object's elements, in the dtypes Blender stores."""

    distance: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    index: np.ndarray
    element: np.ndarray
    inside: np.ndarray


def measured_objects(context) -> list:
    """The selected meshes and point clouds, in the view layer's order of selection."""
    return [obj for obj in context.selected_objects if obj.type in KINDS]


def _require_writable(obj) -> None:
    if obj.data.library is not None or obj.data.override_library is not None:
        raise SceneInputError(
            'The data of "{name}" is linked from a library, so no attribute can be written '
            "on it; make it local first",
            name=obj.name,
        )
    if obj.mode != "OBJECT":
        raise SceneInputError(
            '"{name}" is in Edit Mode: switch to Object Mode first, so its edits are in '
            "the data that is measured",
            name=obj.name,
        )


# Messages per kind of element (whole sentences, so each translates as one).
NO_ELEMENTS = {
    "POINT": 'The mesh "{name}" has no vertices to measure from',
    "FACE": 'The mesh "{name}" has no faces to measure from',
    "CLOUD": 'The point cloud "{name}" has no points to measure from',
}


def _local_positions(obj, domain: str):
    """``(N, 3)`` float64 local positions of ``obj``'s elements and their kind (``POINT``
    or ``FACE`` of a mesh, ``CLOUD`` for a point cloud's points)."""
    data = obj.data
    if obj.type == "POINTCLOUD":
        kind, count = "CLOUD", len(data.points)
        positions = np.empty(count * 3, dtype=np.float32)
        if count:
            data.attributes["position"].data.foreach_get("vector", positions)
    else:
        kind = domain
        elements = data.vertices if domain == "POINT" else data.polygons
        count = len(elements)
        positions = np.empty(count * 3, dtype=np.float32)
        elements.foreach_get("co" if domain == "POINT" else "center", positions)
    if not count:
        raise SceneInputError(NO_ELEMENTS[kind], name=obj.name)
    return positions.reshape(-1, 3).astype(np.float64), kind


def _world_positions(obj, domain: str) -> np.ndarray:
    positions, _ = _local_positions(obj, domain)
    matrix = matrix_array(obj.matrix_world)
    if not np.all(np.isfinite(matrix)):
        raise SceneInputError(
            '"{name}" has a non-finite transform (NaN or infinity); fix its location, '
            "rotation and scale (and its parents')",
            name=obj.name,
        )
    world = transform_points(matrix, positions)
    bad = np.flatnonzero(~np.isfinite(world).all(axis=1))
    if bad.size:
        raise SceneInputError(
            '"{name}" has a non-finite position (NaN or infinity, or beyond the range of '
            "numbers) at element {index}; fix its geometry",
            name=obj.name,
            index=int(bad[0]),
        )
    return world


def _unhandled_owners(surfaces: SceneSurfaces) -> list:
    """The owners of the quadrics the point queries do not handle (cylinders, cones,
    paraboloids, hyperboloids, clipped quadrics)."""
    return [
        int(owner)
        for group in surfaces.extra
        if isinstance(group, QuadricGroup)
        for quadric, owner in zip(group.quadrics, group.owner, strict=True)
        if not handles_quadric(quadric)
    ]


def _without_owners(surfaces: SceneSurfaces, owners) -> SceneSurfaces:
    """``surfaces`` without the elements whose owner is in ``owners`` (the objects
    measured, as a point cloud is not measured against its own points; the quadrics the
    point queries do not handle)."""

    def keep(group):
        mask = ~np.isin(group.owner, owners)
        if mask.all():
            return group
        if isinstance(group, SphereGroup):
            return type(group)(
                group.centers[mask], group.radii[mask], group.owner[mask], group.element[mask]
            )
        if isinstance(group, EllipsoidGroup):
            return EllipsoidGroup(group.matrices[mask], group.owner[mask], group.element[mask])
        if isinstance(group, QuadricGroup):
            quadrics = [q for q, kept in zip(group.quadrics, mask, strict=True) if kept]
            return QuadricGroup(quadrics, group.owner[mask], group.element[mask])
        return group

    return SceneSurfaces(
        spheres=keep(surfaces.spheres),
        ellipsoids=keep(surfaces.ellipsoids),
        extra=tuple(keep(group) for group in surfaces.extra),
    )


def closest_points_from_objects(context, objects=None, domain: str = "POINT") -> ClosestPoints:
    """Measure the elements of ``objects`` (default: the selected meshes and point
    clouds) against the scene's analytic surfaces and write the attributes.

    ``domain`` is ``"POINT"`` (vertices) or ``"FACE"`` (face centres) for meshes; a point
    cloud's points are always measured. Raises :class:`SceneInputError` (nothing to
    measure, a linked or edited object, an object without elements, non-finite data, no
    surface) or a :class:`~..geometry.errors.GeometryError` (a surface the point queries
    do not handle, a degenerate surface) with every object unchanged.
    """
    started = time.perf_counter()
    if domain not in DOMAINS:
        raise ValueError(f"domain must be one of {DOMAINS}, not {domain!r}")
    objects = measured_objects(context) if objects is None else list(objects)
    if not objects:
        raise SceneInputError(
            "Select a mesh or a point cloud: the distances are measured from its vertices, "
            "face centres or points"
        )
    for obj in objects:
        if obj.type not in KINDS:
            raise SceneInputError(
                '"{name}" is neither a mesh nor a point cloud, so it has no points to measure from',
                name=obj.name,
            )
        _require_writable(obj)
    positions = [_world_positions(obj, domain) for obj in objects]
    surfaces, owners = scene_surfaces(context)
    measured = [row for row, owner in enumerate(owners) if owner in objects]
    skipped = _unhandled_owners(surfaces)
    surfaces = _without_owners(surfaces, measured + skipped)
    if not len(surfaces):
        raise SceneInputError(
            "No analytic surface to measure to besides the objects measured (elliptic quadrics "
            "and clipped spheres, ellipsoids and hyperboloids have no closest points here): "
            "add a sphere Empty, a quadric or a point cloud"
        )
    query = closest_points(np.concatenate(positions), surfaces)
    values = _values(query)
    names = [owner.name for owner in owners]

    # Everything is computed: from here on the data changes.
    start = 0
    for obj, rows in zip(objects, positions, strict=True):
        part = slice(start, start + len(rows))
        start += len(rows)
        on = "POINT" if obj.type == "POINTCLOUD" else domain
        _write(obj.data, on, _Values(*(field[part] for field in values)), names)
    return ClosestPoints(
        objects=tuple(obj.name for obj in objects),
        domain=domain,
        elements=len(query.distance),
        inside=int(np.count_nonzero(query.inside)),
        nearest=float(query.distance.min()),
        farthest=float(query.distance.max()),
        surfaces=tuple(names),
        skipped=tuple(names[row] for row in skipped),
        seconds=time.perf_counter() - started,
    )


def _values(query) -> _Values:
    return _Values(
        distance=query.distance.astype(np.float32),
        point=query.point.astype(np.float32),
        normal=query.normal.astype(np.float32),
        index=query.owner.astype(np.int32),
        element=query.element.astype(np.int32),
        inside=query.inside > 0,
    )


def _write(data, domain: str, values: _Values, names) -> None:
    """Set the attributes of ``data`` (a mesh or point cloud) on ``domain`` from
    ``values`` and the surfaces' object names (what ``cg_closest_index`` indexes)."""
    for name, (data_type, field, source) in ATTRIBUTES.items():
        attribute = data.attributes.get(name)
        if attribute is not None and (attribute.data_type, attribute.domain) != (data_type, domain):
            data.attributes.remove(attribute)
            attribute = None
        if attribute is None:
            attribute = data.attributes.new(name, data_type, domain)
        attribute.data.foreach_set(field, getattr(values, source).ravel())
    data[OBJECTS_PROPERTY] = list(names)
    data.update_tag()
