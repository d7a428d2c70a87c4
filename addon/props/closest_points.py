# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Properties of the closest points: the sidebar's setting and the last query."""

import bpy

from ..translations import contexts

DOMAIN_ITEMS = (
    ("POINT", "Vertices", "Measure from every vertex; the attributes go on the point domain"),
    (
        "FACE",
        "Face Centres",
        "Measure from every face centre; the attributes go on the face domain",
    ),
)


def domain_property():
    return bpy.props.EnumProperty(
        name="Domain",
        translation_context=contexts.ADDON,
        items=DOMAIN_ITEMS,
        default="POINT",
        description="Which elements of the meshes are measured and carry the attributes (a "
        "point cloud's points always are)",
    )


class CGGeometryClosestPointsProps(bpy.types.PropertyGroup):
    """Properties of the closest points (the setting and the last query)."""

    domain: domain_property()

    has_result: bpy.props.BoolProperty(name="Has Result", default=False)
    object_name: bpy.props.StringProperty(name="Object", description="The first object measured")
    object_count: bpy.props.IntProperty(name="Objects", min=0, description="Objects measured")
    result_domain: domain_property()
    elements: bpy.props.IntProperty(
        name="Elements",
        translation_context=contexts.ADDON,
        min=0,
        description="Elements measured",
    )
    inside: bpy.props.IntProperty(
        name="Inside",
        translation_context=contexts.ADDON,
        min=0,
        description="Elements inside a closed surface",
    )
    nearest: bpy.props.FloatProperty(
        name="Smallest Distance", subtype="DISTANCE", description="The smallest signed distance"
    )
    farthest: bpy.props.FloatProperty(
        name="Largest Distance", subtype="DISTANCE", description="The largest signed distance"
    )
    seconds: bpy.props.FloatProperty(name="Time", min=0.0, subtype="TIME_ABSOLUTE")


CLASSES = (CGGeometryClosestPointsProps,)
