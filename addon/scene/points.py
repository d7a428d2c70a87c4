# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Points to fit, read in bulk, and the space they are fitted in.

Edit Mode: the selected vertices of every mesh in (multi-object) Edit Mode, each through
its object's world matrix, so transformed and parented objects count where they are
seen. Object Mode: the world-space origins of the selected objects. Result objects (the
"CG Geometry Results" collection) never count as input.
"""

import numpy as np

from .arrays import (
    attribute_array,
    matrix_array,
    mesh_vertex_selection,
    sync_edit_meshes,
)
from .errors import SceneInputError
from .results import RESULT_KEY_PROPERTY


def is_result_object(obj) -> bool:
    """True for the objects CG Geometry writes its results to."""
    return obj.get(RESULT_KEY_PROPERTY) is not None


def selected_vertices_world(objects) -> np.ndarray:
    """World positions ``(N, 3)`` float64 of the selected vertices of the mesh ``objects``.

    Meshes in Edit Mode are synced first, so the reads see the edit mesh.
    """
    sync_edit_meshes(objects)
    chunks = []
    for obj in objects:
        local = selected_positions(obj)
        if len(local):
            chunks.append(_to_world(matrix_array(obj.matrix_world), local))
    return chunks[0] if len(chunks) == 1 else np.concatenate([np.empty((0, 3)), *chunks])


def _to_world(matrix: np.ndarray, local: np.ndarray) -> np.ndarray:
    """World positions ``(N, 3)`` float64 of ``local (N, 3)`` under the 4×4 ``matrix``.

    Computed as rows ``(3, N)``, one matrix product of contiguous rows (a product with
    the float32 ``(N, 3)`` is several times slower); the result is that array's transpose,
    the layout in which the fits centre the points. Non-finite input gives non-finite
    output without a warning, as :func:`.arrays.transform_points`.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        world = matrix[:3, :3] @ local.T.astype(np.float64, order="C")
        world += matrix[:3, 3:]
    return world.T


def selected_positions(obj) -> np.ndarray:
    """Local positions ``(N, 3)`` float32 of the selected vertices of the mesh object ``obj``.

    Read from a temporary copy of its mesh (``to_mesh``, without modifiers; it shares the
    arrays, so it costs nothing): a mesh in Edit Mode offers the edit mesh's layers as its
    attributes, while the copy's ``position`` and ``.select_vert`` attributes are read in
    one bulk copy each, fifty times faster than the per-vertex ``co`` and ``select``.
    """
    mesh = obj.to_mesh()
    try:
        positions = attribute_array(mesh, "position")
        selection = attribute_array(mesh, ".select_vert")
        selection = mesh_vertex_selection(mesh) if selection is None else selection[:, 0]
    finally:
        obj.to_mesh_clear()
    return positions if selection.all() else positions[selection]


def object_origins(objects) -> np.ndarray:
    """World positions ``(N, 3)`` float64 of the origins of ``objects``."""
    origins = [tuple(obj.matrix_world.translation) for obj in objects]
    return np.array(origins, dtype=np.float64).reshape(-1, 3)


def points_to_fit(context) -> tuple[np.ndarray, str]:
    """The points the line fit uses in ``context``'s mode, and their source.

    Returns ``(points (N, 3), "VERTICES")`` in mesh Edit Mode, ``(points, "OBJECTS")``
    otherwise.
    """
    if context.mode == "EDIT_MESH":
        objects = [
            obj
            for obj in context.objects_in_mode
            if obj.type == "MESH" and not is_result_object(obj)
        ]
        return selected_vertices_world(objects), "VERTICES"
    objects = [obj for obj in context.selected_objects if not is_result_object(obj)]
    return object_origins(objects), "OBJECTS"


def local_space(context) -> tuple[np.ndarray, np.ndarray]:
    """The active object's local space: its world matrix ``(4, 4)`` and that matrix's inverse.

    Raises :class:`SceneInputError` without an active object, or when its matrix is
    non-finite or singular (a zero scale), since local coordinates do not exist then.
    """
    obj = context.active_object
    if obj is None:
        raise SceneInputError("Local space needs an active object; make one active first")
    matrix = matrix_array(obj.matrix_world)
    if not np.all(np.isfinite(matrix)):
        raise SceneInputError(
            "The active object '{name}' has a non-finite transform (NaN or infinity), so it "
            "has no local space",
            name=obj.name,
        )
    if not abs(np.linalg.det(matrix[:3, :3])) > 0.0:
        raise SceneInputError(
            "The active object '{name}' has a zero scale, so it has no local space",
            name=obj.name,
        )
    return matrix, np.linalg.inv(matrix)


def transform_direction(matrix: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """The unit direction ``(3,)`` that ``direction`` becomes under the 4×4 affine ``matrix``."""
    mapped = matrix[:3, :3] @ direction
    return mapped / np.linalg.norm(mapped)
