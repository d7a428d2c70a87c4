# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Property groups: per-feature settings and last results, attached once as
``Scene.cg_geometry``, ``Object.cg_geometry`` and ``ViewLayer.cg_geometry`` (the render
engine's own passes).

Each feature keeps its groups in its own module (a ``CLASSES`` tuple, nested groups
first); this module gathers them under the two root groups. A package rather than one
``props.py`` so each feature's settings stay small and separately owned.
"""

import bpy

from . import (
    barycentric,
    closest_points,
    fit,
    line_fit,
    mesh_rays,
    quadric,
    quaternion,
    ray,
    render,
)

FEATURE_MODULES = (
    ray,
    mesh_rays,
    closest_points,
    render,
    barycentric,
    quaternion,
    line_fit,
    fit,
    quadric,
)


class CGGeometrySceneProps(bpy.types.PropertyGroup):
    """Settings and last results of every CG Geometry tool, per scene."""

    ray: bpy.props.PointerProperty(type=ray.CGGeometryRayProps)
    mesh_rays: bpy.props.PointerProperty(type=mesh_rays.CGGeometryMeshRaysProps)
    closest_points: bpy.props.PointerProperty(type=closest_points.CGGeometryClosestPointsProps)
    render: bpy.props.PointerProperty(type=render.CGGeometryRenderProps)
    barycentric: bpy.props.PointerProperty(type=barycentric.CGGeometryBarycentricProps)
    quaternion: bpy.props.PointerProperty(type=quaternion.CGGeometryQuaternionProps)
    line_fit: bpy.props.PointerProperty(type=line_fit.CGGeometryLineFitProps)
    fit: bpy.props.PointerProperty(type=fit.CGGeometryFitProps)


class CGGeometryObjectProps(bpy.types.PropertyGroup):
    """Per-object CG Geometry settings."""

    quadric: bpy.props.PointerProperty(type=quadric.CGGeometryQuadricProps)


ROOT_CLASSES = (CGGeometrySceneProps, CGGeometryObjectProps)


def _classes():
    for module in FEATURE_MODULES:
        yield from module.CLASSES
    yield from ROOT_CLASSES


def register():
    for cls in _classes():
        bpy.utils.register_class(cls)
    bpy.types.Scene.cg_geometry = bpy.props.PointerProperty(type=CGGeometrySceneProps)
    bpy.types.Object.cg_geometry = bpy.props.PointerProperty(type=CGGeometryObjectProps)
    bpy.types.ViewLayer.cg_geometry = bpy.props.PointerProperty(
        type=render.CGGeometryViewLayerProps
    )


def unregister():
    del bpy.types.ViewLayer.cg_geometry
    del bpy.types.Object.cg_geometry
    del bpy.types.Scene.cg_geometry
    for cls in reversed(tuple(_classes())):
        bpy.utils.unregister_class(cls)
