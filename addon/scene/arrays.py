# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Bulk conversion of Blender data to float64 numpy arrays and back."""

import numpy as np


def matrix_array(matrix) -> np.ndarray:
    """A ``mathutils.Matrix`` (or nested sequence) as a float64 ``(rows, cols)`` array."""
    return np.array([tuple(row) for row in matrix], dtype=np.float64)


def transform_points(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a 4×4 affine ``matrix`` to points ``(N, 3)``; returns ``(N, 3)`` float64.

    Non-finite input gives non-finite output without a console warning: the callers
    check the result and report the object by name.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        return points @ matrix[:3, :3].T + matrix[:3, 3]


def mesh_vertex_selection(mesh) -> np.ndarray:
    """Vertex selection flags of ``mesh`` as a ``(N,)`` bool array (one bulk read)."""
    flags = np.empty(len(mesh.vertices), dtype=bool)
    mesh.vertices.foreach_get("select", flags)
    return flags


def sync_edit_meshes(objects) -> None:
    """Write Edit Mode changes of ``objects`` back to their meshes so bulk reads see them."""
    for obj in objects:
        if obj.type == "MESH" and obj.mode == "EDIT":
            obj.update_from_editmode()


# Attribute data type -> (``foreach_get`` field, components, dtype). The dtype is the one
# Blender stores, so ``foreach_get`` copies the array directly (a mismatched dtype goes
# through a per-element conversion, orders of magnitude slower on large meshes).
ATTRIBUTE_FIELDS = {
    "FLOAT": ("value", 1, np.float32),
    "INT": ("value", 1, np.int32),
    "INT8": ("value", 1, np.int32),
    "BOOLEAN": ("value", 1, bool),
    "FLOAT2": ("vector", 2, np.float32),
    "INT32_2D": ("value", 2, np.int32),
    "FLOAT_VECTOR": ("vector", 3, np.float32),
    "FLOAT_COLOR": ("color", 4, np.float32),
    "BYTE_COLOR": ("color", 4, np.float32),
    "QUATERNION": ("value", 4, np.float32),
    "FLOAT4X4": ("value", 16, np.float32),
}


def attribute_array(geometry, name: str) -> np.ndarray | None:
    """Attribute ``name`` of ``geometry`` as ``(domain size, components)``, or None if absent.

    ``geometry`` is a mesh (not in Edit Mode: there its attributes have no bulk access),
    point cloud or curves data-block. Values keep Blender's dtype (float32, int32, bool;
    byte colors are read as float32 in linear space). Raises ``ValueError`` for a data
    type without numeric values (strings).
    """
    attribute = geometry.attributes.get(name)
    if attribute is None:
        return None
    if attribute.data_type not in ATTRIBUTE_FIELDS:
        raise ValueError(f"attribute {name!r} of type {attribute.data_type} has no numeric values")
    field, components, dtype = ATTRIBUTE_FIELDS[attribute.data_type]
    values = np.empty(len(attribute.data) * components, dtype=dtype)
    attribute.data.foreach_get(field, values)
    return values.reshape(-1, components)
