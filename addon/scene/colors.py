# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The colours the render engine shades with: each surface's albedo and the world's.

A surface's colour (linear RGB) is, in this order:

1. the Base Color of the Principled BSDF (or the Color of a Diffuse BSDF) that feeds
   its material's output, as the socket's own value (a texture or other node linked to
   the socket is not evaluated: the socket's value is used);
2. else the material's viewport colour (Material › Viewport Display › Color);
3. else Cycles' default surface, 0.8 grey.

The material is the object's first material slot's (point clouds). An Empty has no
material: a sphere Empty or quadric takes its Object Color (Object › Viewport Display)
when it is not the default white, else the 0.8 grey.

A point cloud's points take the point colour attribute of its evaluated geometry
where it has one (a colour attribute on points: the active colour attribute, else the
first), each point its own colour; the material's colour otherwise.

The world's colour is the Color × Strength of the Background node that feeds the world
output (the socket values), else the world's viewport colour; a scene without a world
is black, as in Cycles.
"""

import numpy as np

from .compat import uses_nodes

DEFAULT_ALBEDO = (0.8, 0.8, 0.8)
WHITE = (1.0, 1.0, 1.0, 1.0)


def _output_shader(node_tree, output_type: str):
    """The node linked to the first input of the active ``output_type`` node, or None."""
    if node_tree is None:
        return None
    outputs = [node for node in node_tree.nodes if node.type == output_type]
    active = [node for node in outputs if getattr(node, "is_active_output", False)]
    for output in active or outputs:
        links = output.inputs[0].links
        if links:
            return links[0].from_node
    return None


def material_albedo(material) -> tuple:
    """The linear RGB a material renders with (see the module)."""
    if material is None:
        return DEFAULT_ALBEDO
    if uses_nodes(material):
        shader = _output_shader(material.node_tree, "OUTPUT_MATERIAL")
        socket = {"BSDF_PRINCIPLED": "Base Color", "BSDF_DIFFUSE": "Color"}.get(
            getattr(shader, "type", None)
        )
        if socket is not None:
            return tuple(shader.inputs[socket].default_value[:3])
    return tuple(material.diffuse_color[:3])


def object_albedo(obj) -> tuple:
    """The linear RGB an object's surfaces render with (see the module)."""
    if obj.type == "EMPTY":
        return DEFAULT_ALBEDO if tuple(obj.color) == WHITE else tuple(obj.color[:3])
    slots = [slot.material for slot in obj.material_slots if slot.material is not None]
    return material_albedo(slots[0] if slots else None)


def surface_albedos(objects) -> np.ndarray:
    """``(K, 3)`` float64: the albedo of each owner object (``owner`` indexes them)."""
    return np.array([object_albedo(obj) for obj in objects], dtype=np.float64).reshape(-1, 3)


def world_color(scene) -> np.ndarray:
    """``(3,)`` float64: the world's radiance (see the module)."""
    world = scene.world
    if world is None:
        return np.zeros(3)
    if uses_nodes(world):
        background = _output_shader(world.node_tree, "OUTPUT_WORLD")
        if getattr(background, "type", None) == "BACKGROUND":
            color = np.array(background.inputs["Color"].default_value[:3], dtype=np.float64)
            return color * float(background.inputs["Strength"].default_value)
    return np.array(world.color[:3], dtype=np.float64)


COLOR_TYPES = ("FLOAT_COLOR", "BYTE_COLOR")


def point_color_attribute(pointcloud):
    """The point colour attribute of a PointCloud (see the module), or None."""
    attributes = pointcloud.attributes
    candidates = [a for a in attributes if a.domain == "POINT" and a.data_type in COLOR_TYPES]
    active = getattr(attributes, "active_color", None)
    if active is not None and active in candidates:
        return active
    return candidates[0] if candidates else None


def point_colors(objects, depsgraph):
    """Per-point colours of the point cloud owners: ``(offsets (K + 1,), colors (C, 3))``.

    ``offsets[owner]`` is where the owner's points start in ``colors`` (-1: the owner
    has none, and the last entry is -1 for a miss); a point's colour is
    ``colors[offsets[owner] + point]``. None when no owner has point colours.
    """
    offsets = np.full(len(objects) + 1, -1, dtype=np.int64)
    blocks, start = [], 0
    for owner, obj in enumerate(objects):
        if obj.type != "POINTCLOUD":
            continue
        data = obj.evaluated_get(depsgraph).data
        attribute = point_color_attribute(data)
        if attribute is None or not len(attribute.data):
            continue
        values = np.empty(len(attribute.data) * 4, dtype=np.float32)
        attribute.data.foreach_get("color", values)
        blocks.append(values.reshape(-1, 4)[:, :3].astype(np.float64))
        offsets[owner] = start
        start += len(blocks[-1])
    if not blocks:
        return None
    return offsets, np.concatenate(blocks)
