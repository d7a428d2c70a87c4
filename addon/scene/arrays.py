"""Bulk conversion of Blender data to float64 numpy arrays and back."""

import numpy as np


def matrix_array(matrix) -> np.ndarray:
    """A ``mathutils.Matrix`` (or nested sequence) as a float64 ``(rows, cols)`` array."""
    return np.array([tuple(row) for row in matrix], dtype=np.float64)


def transform_points(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a 4×4 affine ``matrix`` to points ``(N, 3)``; returns ``(N, 3)`` float64."""
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def mesh_vertex_positions(mesh) -> np.ndarray:
    """Local vertex positions of ``mesh`` as ``(N, 3)`` float64 (one bulk read)."""
    buffer = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", buffer)
    return buffer.reshape(-1, 3).astype(np.float64)


def mesh_vertex_selection(mesh) -> np.ndarray:
    """Vertex selection flags of ``mesh`` as a ``(N,)`` bool array (one bulk read)."""
    flags = np.empty(len(mesh.vertices), dtype=bool)
    mesh.vertices.foreach_get("select", flags)
    return flags


def mesh_face_selection(mesh) -> np.ndarray:
    """Face selection flags of ``mesh`` as a ``(F,)`` bool array (one bulk read)."""
    flags = np.empty(len(mesh.polygons), dtype=bool)
    mesh.polygons.foreach_get("select", flags)
    return flags


def mesh_polygon_loops(mesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Polygon topology: ``loop_start (F,)``, ``loop_total (F,)``, ``corner_vertex (L,)``."""
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    totals = np.empty(len(mesh.polygons), dtype=np.int32)
    corners = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    mesh.loops.foreach_get("vertex_index", corners)
    return starts, totals, corners


def sync_edit_meshes(objects) -> None:
    """Write Edit Mode changes of ``objects`` back to their meshes so bulk reads see them."""
    for obj in objects:
        if obj.type == "MESH" and obj.mode == "EDIT":
            obj.update_from_editmode()
