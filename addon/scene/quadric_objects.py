# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quadric Empties as Blender objects: add one, and make real meshes of them.

:func:`add_quadric` adds an Empty carrying a quadric's settings (shape, parameters,
height range) with its wire preview; :func:`quadrics_to_meshes` makes a mesh with faces
of each quadric's displayed part, placed where the Empty is, so it renders, exports and
can be edited like any mesh. Both compute everything before they add anything, so an
error leaves the scene unchanged.
"""

import bpy
import numpy as np
from mathutils import Matrix

from ..props.quadric import parameter_annotations
from .arrays import matrix_array
from .collections import add_empty, editable_collections
from .quadrics import is_quadric, local_quadric, named_errors, polygon_mesh, surface_mesh

# A world matrix further than this from location · rotation · scale (per entry) is sheared.
SHEAR_TOLERANCE = 1e-6
# The settings copied to the new Empty (the preview flag goes last).
PARAMETERS = tuple(parameter_annotations())


def add_quadric(context, settings, operator=None):
    """Add a quadric Empty with the parameters of ``settings``; return the Empty.

    ``settings`` is anything with the quadric parameter attributes (``shape``,
    ``radius``, ``semi_axes``, ``use_clip``, ``z_min``, ``z_max``): the Add operator, or
    another quadric's ``obj.cg_geometry.quadric``. The Empty goes where Blender's Add
    menu puts objects (the 3D cursor, or ``operator``'s ``AddObjectHelper`` placement).
    Raises :class:`~..geometry.errors.GeometryError` (nothing added) for parameters that
    describe no surface.
    """
    surface_mesh(settings, 3, 1)  # raises on parameters without a surface: nothing added yet
    obj = add_empty(context, "Quadric", operator=operator)
    obj.empty_display_type = "PLAIN_AXES"
    obj.empty_display_size = 0.25
    quadric = obj.cg_geometry.quadric
    for name in PARAMETERS:
        setattr(quadric, name, getattr(settings, name))
    quadric.enabled = True  # builds the preview once
    return obj


def quadrics_to_meshes(
    context, quadrics, segments: int = 64, rings: int = 32, smooth: bool = True
) -> list:
    """A mesh object with faces for each quadric Empty of ``quadrics``; return them.

    ``segments`` vertices around the axis, ``rings`` bands along it (per connected
    piece). The meshes are placed where the quadrics are (shear included) in the
    quadrics' collections (the nearest editable one for a quadric from a library), and
    become the selection. Raises :class:`~.errors.SceneInputError` or
    :class:`~..geometry.errors.GeometryError` naming the quadric (nothing made) for
    parameters without a surface or a singular or non-finite transform.
    """
    depsgraph = context.evaluated_depsgraph_get()
    built = []
    for obj in quadrics:  # compute every mesh first: a bad one cancels before any is made
        with named_errors(obj):
            settings = obj.cg_geometry.quadric
            matrix = obj.evaluated_get(depsgraph).matrix_world
            local_quadric(settings).transformed(matrix_array(matrix))  # checks the transform
            built.append((obj, Matrix(matrix), surface_mesh(settings, segments, rings)))
    # A quadric from a library goes to the nearest collection that can take objects.
    targets = [editable_collections(context.view_layer, obj.users_collection) for obj, *_ in built]

    for obj in context.selected_objects:
        obj.select_set(False)
    made = []
    for (obj, matrix, mesh), collections in zip(built, targets, strict=True):
        name = f"{obj.name} Mesh"
        result = bpy.data.objects.new(name, polygon_mesh(name, mesh, smooth))
        _place(result, matrix)
        for collection in collections:
            collection.objects.link(result)
        result.select_set(True)
        context.view_layer.objects.active = result
        made.append(result)
    return made


def selected_quadrics(context) -> list:
    """The selected quadric Empties."""
    return [obj for obj in context.selected_objects if is_quadric(obj)]


def _place(obj, matrix: Matrix) -> None:
    """Give the unparented ``obj`` the world matrix ``matrix``, shear included.

    An object's own transform (location, rotation, scale) cannot shear, so setting a
    sheared ``matrix_world`` (a quadric rotated under a non-uniformly scaled parent) keeps
    only its nearest location, rotation and scale; the rest goes into the vertices.
    """
    obj.matrix_world = matrix
    shear = obj.matrix_basis.inverted() @ matrix
    if np.abs(matrix_array(shear) - np.eye(4)).max() > SHEAR_TOLERANCE:
        obj.data.transform(shear)
