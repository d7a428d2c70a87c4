# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Rays from a mesh's vertices or face centres, their hits written as attributes.

:func:`cast_rays_from_mesh` is the script API of ``cg_geometry.cast_rays_from_mesh``:
one ray per selected vertex (domain ``POINT``) or face centre (``FACE``, the mean of
its vertices, as Blender's ``MeshPolygon.center``) of a mesh object, along the
element's normal (``vertex_normals``/``polygon_normals``) or a fixed world direction,
against every visible analytic surface (:func:`.surfaces.scene_surfaces`). It writes
four attributes on that domain, in world space, so Geometry Nodes and shaders can read
them:

- ``cg_hit_distance`` (float): the distance to the hit, -1 on a miss;
- ``cg_hit_point`` and ``cg_hit_normal`` (vectors): the hit point and unit normal,
  zero on a miss;
- ``cg_hit_index`` (int): the surface hit, an index into the mesh's ID property
  ``cg_hit_objects`` (the names of the objects cast against), -1 on a miss.

Elements that are not cast (not selected, when only the selection casts) get the miss
values. An attribute of one of these names but of another type or domain is replaced.
Everything is computed before the mesh changes; a mesh in Edit Mode is written outside
it (:func:`.faces.object_mode`) and Edit Mode is entered again.
"""

import contextlib
import time
from typing import NamedTuple

import numpy as np

from ..geometry.affine import singular_transforms
from ..geometry.mesh_rays import element_rays, hit_attribute_values
from ..geometry.surfaces import cast_scene
from .arrays import attribute_array, matrix_array
from .errors import SceneInputError
from .faces import object_mode, synced_copy
from .surfaces import scene_surfaces

DOMAINS = ("POINT", "FACE")
# name -> (Blender data type, foreach_set field, HitAttributes field)
ATTRIBUTES = {
    "cg_hit_distance": ("FLOAT", "value", "distance"),
    "cg_hit_point": ("FLOAT_VECTOR", "vector", "point"),
    "cg_hit_normal": ("FLOAT_VECTOR", "vector", "normal"),
    "cg_hit_index": ("INT", "value", "index"),
}
OBJECTS_PROPERTY = "cg_hit_objects"
_SELECTION = {"POINT": ".select_vert", "FACE": ".select_poly"}


class MeshCast(NamedTuple):
    """What a cast from a mesh did: the object, the domain, the rays cast and hit, the
    objects cast against (``cg_hit_index`` indexes them) and the time it took."""

    obj: object
    domain: str
    rays: int
    hits: int
    objects: tuple
    seconds: float


def require_mesh(obj) -> None:
    """Raise :class:`SceneInputError` unless ``obj`` is a mesh object whose data can change."""
    if obj is None or obj.type != "MESH":
        raise SceneInputError(
            "Make a mesh object active: rays start from its vertices or faces "
            '("{name}" is no mesh)',
            name=obj.name if obj is not None else "",
        )
    if obj.data.library is not None or obj.data.override_library is not None:
        raise SceneInputError(
            'The mesh of "{name}" is linked from a library, so no attribute can be written '
            "on it; make it local first",
            name=obj.name,
        )


@contextlib.contextmanager
def _readable_mesh(obj):
    """``obj``'s mesh for bulk reads: itself in Object Mode (its normals are cached), a
    synced copy in Edit Mode (:func:`.faces.synced_copy`)."""
    if obj.mode != "EDIT":
        yield obj.data
        return
    with synced_copy(obj) as mesh:
        yield mesh


def _element_arrays(mesh, domain: str, normals: bool, selection: bool):
    """Local positions, normals (or None) and selection (None unless asked for) of
    ``mesh``'s ``domain``."""
    if domain == "POINT":
        count, elements = len(mesh.vertices), mesh.vertices
        field, normal_source = "co", mesh.vertex_normals
    else:
        count, elements = len(mesh.polygons), mesh.polygons
        field, normal_source = "center", mesh.polygon_normals
    positions = np.empty(count * 3, dtype=np.float32)
    elements.foreach_get(field, positions)
    normal = None
    if normals:
        normal = np.empty(count * 3, dtype=np.float32)
        normal_source.foreach_get("vector", normal)
        normal = normal.reshape(-1, 3)
    selected = None
    if selection:
        values = attribute_array(mesh, _SELECTION[domain])
        selected = np.zeros(count, dtype=bool) if values is None else values[:, 0]
    return positions.reshape(-1, 3), normal, selected


# Messages per domain (whole sentences, so each translates as one).
NO_ELEMENTS = {
    "POINT": 'The mesh "{name}" has no vertices to cast from',
    "FACE": 'The mesh "{name}" has no faces to cast from',
}
NONE_SELECTED = {
    "POINT": 'No vertex of "{name}" is selected: select some in Edit Mode, or turn off '
    "Selected Only",
    "FACE": 'No face of "{name}" is selected: select some in Edit Mode, or turn off Selected Only',
}
NON_FINITE = {
    "POINT": 'The mesh "{name}" has a non-finite position (NaN or infinity) at vertex '
    "{index}; fix the mesh",
    "FACE": 'The mesh "{name}" has a non-finite position (NaN or infinity) at face {index}; '
    "fix the mesh",
}
NO_NORMAL = {
    "POINT": 'Vertex {index} of "{name}" has no normal ({count} in all): a loose vertex at '
    "the origin, or one whose faces all have zero area; cast along a fixed direction instead",
    "FACE": 'Face {index} of "{name}" has no normal ({count} in all); cast along a fixed '
    "direction instead",
}


def _check_elements(obj, domain, count, positions, normals, chosen, selected_only, matrix):
    """Raise :class:`SceneInputError` naming ``obj`` and the element when the rays from
    elements ``chosen`` of the ``count`` (the indices of ``positions`` and ``normals``
    given, which hold the chosen elements only) cannot be cast."""
    if not chosen.size:
        none_selected = selected_only and count
        message = NONE_SELECTED[domain] if none_selected else NO_ELEMENTS[domain]
        raise SceneInputError(message, name=obj.name)
    if not np.isfinite(positions).all():
        bad = chosen[~np.isfinite(positions).all(axis=1)]
        raise SceneInputError(NON_FINITE[domain], name=obj.name, index=int(bad[0]))
    if not np.all(np.isfinite(matrix)):
        raise SceneInputError(
            '"{name}" has a non-finite transform (NaN or infinity); fix its location, '
            "rotation and scale (and its parents')",
            name=obj.name,
        )
    if normals is None:
        return
    if singular_transforms(matrix)[0]:
        raise SceneInputError(
            '"{name}" has a zero scale on some axis, so its normals have no direction in '
            "world space; give every axis a non-zero scale, or cast along a fixed direction",
            name=obj.name,
        )
    has_normal = normals.any(axis=1)
    if not has_normal.all():
        zero = chosen[~has_normal]
        raise SceneInputError(
            NO_NORMAL[domain], count=int(zero.size), name=obj.name, index=int(zero[0])
        )


def cast_rays_from_mesh(
    context,
    obj,
    domain: str = "POINT",
    along_normals: bool = True,
    direction=(0.0, 0.0, -1.0),
    selected_only: bool = True,
) -> MeshCast:
    """Cast from the elements of mesh object ``obj`` and write the hit attributes.

    ``domain`` is ``"POINT"`` (vertices) or ``"FACE"`` (face centres); the rays follow
    the elements' normals, or the world ``direction`` when ``along_normals`` is False;
    only the selected elements cast when ``selected_only``. Raises
    :class:`SceneInputError` (no mesh, a linked mesh, no element to cast from, no
    analytic surface) or a :class:`~..geometry.errors.GeometryError` (non-finite data,
    a zero direction or normal, a zero scale) with the mesh unchanged.
    """
    started = time.perf_counter()
    if domain not in DOMAINS:
        raise ValueError(f"domain must be one of {DOMAINS}, not {domain!r}")
    require_mesh(obj)
    with _readable_mesh(obj) as mesh:
        positions, normals, selected = _element_arrays(mesh, domain, along_normals, selected_only)
    count = len(positions)
    chosen = np.flatnonzero(selected) if selected_only else np.arange(count)
    if chosen.size < count:  # the chosen elements only, from here on
        positions = positions[chosen]
        normals = None if normals is None else normals[chosen]
    matrix = matrix_array(obj.matrix_world)
    _check_elements(obj, domain, count, positions, normals, chosen, selected_only, matrix)
    rays = element_rays(
        matrix, positions, normals=normals, direction=None if along_normals else direction
    )
    surfaces, objects = scene_surfaces(context)
    hits = cast_scene(surfaces, rays.origins, rays.directions)
    values = hit_attribute_values(hits).expanded(count, chosen)

    # Everything is computed: from here on the mesh changes.
    editing = obj.mode == "EDIT"
    if editing:
        with object_mode(context):
            _write(obj.data, domain, values, objects)
    else:
        _write(obj.data, domain, values, objects)
    return MeshCast(
        obj=obj,
        domain=domain,
        rays=int(chosen.size),
        hits=int(np.count_nonzero(hits.owner >= 0)),
        objects=tuple(o.name for o in objects),
        seconds=time.perf_counter() - started,
    )


def _write(mesh, domain: str, values, objects) -> None:
    """Set the four attributes of ``mesh`` on ``domain`` from ``values`` (one per element)
    and the names of ``objects`` (what ``cg_hit_index`` indexes)."""
    for name, (data_type, field, source) in ATTRIBUTES.items():
        attribute = mesh.attributes.get(name)
        if attribute is not None and (attribute.data_type, attribute.domain) != (data_type, domain):
            mesh.attributes.remove(attribute)
            attribute = None
        if attribute is None:
            attribute = mesh.attributes.new(name, data_type, domain)
        attribute.data.foreach_set(field, getattr(values, source).ravel())
    mesh[OBJECTS_PROPERTY] = [obj.name for obj in objects]
    mesh.update()
