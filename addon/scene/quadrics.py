# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quadric Empties: their settings as world-space quadrics, their preview and meshes.

A quadric is an Empty with ``cg_geometry.quadric.enabled`` set; its shape sits in the
Empty's local frame (axis along local Z) and the Empty's evaluated world matrix places
it, so rotation, parenting and non-uniform scale count (a scaled sphere is an
ellipsoid, a scaled cylinder an elliptic one).

Preview: the Empty instances a small collection of its own (``instance_type`` =
``'COLLECTION'``) holding one object with a loose-edge mesh of the surface. Instancing
rather than a child object: the wire moves, hides and gets selected with the Empty
(clicking it selects the Empty), it cannot be picked or edited by mistake, edges alone
never render, and deleting the Empty leaves no stray object in the scene. Every
parameter change rebuilds the wire (the property ``update`` callbacks call
:func:`sync_preview`); parameters without a surface leave the previous wire in place.
"""

import contextlib

import bpy
import numpy as np
from bpy.app.translations import pgettext_tip

from ..geometry.errors import GeometryError
from ..geometry.quadric_mesh import SurfaceMesh, tessellate_quadric
from ..geometry.quadrics import Quadric, canonical_quadric
from .arrays import matrix_array
from .errors import SceneInputError
from .results import edge_mesh
from .view import is_visible

PREVIEW_PROPERTY = "cg_geometry_quadric_preview"
CLOSED = frozenset({"SPHERE", "ELLIPSOID"})


def is_quadric(obj) -> bool:
    """True for an Empty marked as a quadric surface."""
    return obj.type == "EMPTY" and obj.cg_geometry.quadric.enabled


def quadric_empties(context, selected_only: bool = False) -> list:
    """The visible quadric Empties of the view layer (only selected ones if asked)."""
    candidates = context.selected_objects if selected_only else context.visible_objects
    return [obj for obj in candidates if is_quadric(obj) and is_visible(context, obj)]


def semi_axes(settings) -> tuple[float, float, float]:
    """The core's ``(a, b, c)`` for ``settings`` (the property group or the add operator)."""
    if settings.shape in {"SPHERE", "CYLINDER", "CONE"}:
        return (settings.radius, settings.radius, 1.0)
    return tuple(settings.semi_axes)


def local_quadric(settings, for_display: bool = False) -> Quadric:
    """The quadric of ``settings`` in its local frame; raises :class:`GeometryError`.

    ``for_display`` clips open shapes to the height range even when clipping is off
    (the part a preview or mesh shows).
    """
    clip = settings.use_clip or (for_display and settings.shape not in CLOSED)
    z_range = (settings.z_min, settings.z_max) if clip else None
    return canonical_quadric(settings.shape, semi_axes(settings), z_range)


def surface_mesh(settings, segments: int, rings: int) -> SurfaceMesh:
    """The displayed part of ``settings``' surface as a local-frame mesh (GeometryError)."""
    return tessellate_quadric(local_quadric(settings, for_display=True), segments, rings)


def settings_problem(settings) -> str | None:
    """Why ``settings`` describe no surface (a translated message), or None when they do."""
    try:
        surface_mesh(settings, 3, 1)
    except GeometryError as error:
        return error.translated(pgettext_tip)
    return None


@contextlib.contextmanager
def named_errors(obj):
    """Turn a :class:`GeometryError` inside the block into a SceneInputError naming ``obj``."""
    try:
        yield
    except GeometryError as error:
        raise SceneInputError(
            'Quadric "{name}": {problem}', name=obj.name, problem=error.translated(pgettext_tip)
        ) from error


def world_quadrics(context, objects) -> list[Quadric]:
    """The world-space quadric of each quadric Empty in ``objects`` (evaluated matrices).

    Raises :class:`SceneInputError` naming the Empty when its parameters describe no
    surface or its world matrix is singular or non-finite.
    """
    depsgraph = context.evaluated_depsgraph_get()
    quadrics = []
    for obj in objects:
        matrix = matrix_array(obj.evaluated_get(depsgraph).matrix_world)
        with named_errors(obj):
            quadrics.append(local_quadric(obj.cg_geometry.quadric).transformed(matrix))
    return quadrics


# --- the preview -----------------------------------------------------------------------


def _preview_collection(obj):
    """The Empty's own preview collection, or None."""
    collection = obj.instance_collection
    if collection is not None and collection.get(PREVIEW_PROPERTY):
        return collection
    return None


def sync_preview(obj) -> bool:
    """Rebuild the wire preview of ``obj`` from its settings; False when there is none.

    Not a quadric: the preview is removed. Parameters without a surface: the previous
    wire stays (the panel shows what is wrong).
    """
    if not is_quadric(obj):
        remove_preview(obj)
        return False
    settings = obj.cg_geometry.quadric
    try:
        mesh = surface_mesh(settings, settings.segments, settings.rings)
    except GeometryError:
        return False
    wire = edge_mesh(f"{obj.name} Preview", mesh.vertices, mesh.edges)
    wire[PREVIEW_PROPERTY] = True
    collection = _preview_collection(obj)
    if collection is None or collection.users > 1:  # none yet, or shared with a duplicate
        collection = bpy.data.collections.new(f"{obj.name} Preview")
        collection[PREVIEW_PROPERTY] = True
        holder = bpy.data.objects.new(f"{obj.name} Preview", wire)
        holder[PREVIEW_PROPERTY] = True
        holder.hide_render = True
        collection.objects.link(holder)
    else:
        holder = collection.objects[0]
        previous = holder.data
        holder.data = wire
        if previous.users == 0:
            bpy.data.meshes.remove(previous)
    obj.instance_type = "COLLECTION"
    obj.instance_collection = collection
    return True


def remove_preview(obj) -> None:
    """Stop instancing the preview and delete it when nothing else uses it."""
    collection = _preview_collection(obj)
    if collection is None:
        return
    obj.instance_collection = None
    obj.instance_type = "NONE"
    if collection.users == 0:
        for holder in list(collection.objects):
            mesh = holder.data
            bpy.data.objects.remove(holder)
            if mesh is not None and mesh.users == 0:
                bpy.data.meshes.remove(mesh)
        bpy.data.collections.remove(collection)


# --- real meshes -----------------------------------------------------------------------


def polygon_mesh(name: str, mesh: SurfaceMesh, smooth: bool = True) -> "bpy.types.Mesh":
    """A new Blender mesh with the faces of ``mesh`` (set in bulk), smooth-shaded if asked."""
    data = bpy.data.meshes.new(name)
    data.vertices.add(len(mesh.vertices))
    data.vertices.foreach_set("co", mesh.vertices.astype(np.float32).ravel())
    data.loops.add(len(mesh.corners))
    data.loops.foreach_set("vertex_index", mesh.corners)
    data.polygons.add(len(mesh.starts))
    data.polygons.foreach_set("loop_start", mesh.starts)
    data.update(calc_edges=True)
    if smooth:
        data.shade_smooth()
    return data
