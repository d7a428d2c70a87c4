# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Properties of the analytic surface render: the pass to show and the last render."""

import bpy

from ..translations import contexts

PASS_ITEMS = (
    ("LAMBERT", "Lambert", "Diffuse shading with a light at the camera"),
    (
        "COMBINED",
        "Combined",
        "The CG Analytic render engine's Combined pass: the scene's lights, world and "
        "surface colours, antialiased (Samples), as the Standard view shows it",
    ),
    ("DEPTH", "Depth", "Distance from the camera: bright near, dark far"),
    ("NORMAL", "Normal", "World-space surface normal as colour, (n + 1) / 2"),
    ("INDEX", "Object / Point Index", "A false colour per object (per point for point clouds)"),
    (
        "SHADOW",
        "Shadow",
        "The scene's sun and point lights with hard shadows from occlusion rays (Lambert)",
    ),
    (
        "AMBIENT_OCCLUSION",
        "Ambient Occlusion",
        "The share of cosine-weighted occlusion rays per pixel that escape (fixed seed)",
    ),
)


def render_pass_property():
    return bpy.props.EnumProperty(
        name="Pass",
        translation_context=contexts.ADDON,
        items=PASS_ITEMS,
        default="LAMBERT",
        description="What the image shows of each pixel's hit",
    )


def ao_samples_property():
    return bpy.props.IntProperty(
        name="AO Samples",
        default=16,
        min=1,
        soft_max=256,
        max=4096,
        description="Occlusion rays per pixel of the Ambient Occlusion pass",
    )


def ao_distance_property():
    return bpy.props.FloatProperty(
        name="AO Distance",
        default=1.0,
        min=1e-6,
        soft_max=100.0,
        subtype="DISTANCE",
        description="Only surfaces closer than this occlude, in the Ambient Occlusion pass",
    )


class CGGeometryRenderProps(bpy.types.PropertyGroup):
    """Properties of the analytic surface render (pass, output image) and of the
    "CG Analytic" render engine (samples, world occlusion)."""

    render_pass: render_pass_property()
    ao_samples: ao_samples_property()
    ao_distance: ao_distance_property()
    samples: bpy.props.IntProperty(
        name="Samples",
        default=4,
        min=1,
        soft_max=64,
        max=4096,
        description="Antialiasing samples per pixel of the Combined pass (stratified, "
        "with a fixed seed); the data passes take the pixel centre",
    )
    use_world_occlusion: bpy.props.BoolProperty(
        name="World Occlusion",
        default=False,
        description="Trace the world's light on surfaces with ambient occlusion rays "
        "(AO Samples, AO Distance); off, the world lights every surface whole",
    )
    has_result: bpy.props.BoolProperty(name="Has Result", default=False)
    image_name: bpy.props.StringProperty(name="Image", description="The image last rendered")
    width: bpy.props.IntProperty(name="Width", min=0)
    height: bpy.props.IntProperty(name="Height", min=0)
    hit_pixels: bpy.props.IntProperty(name="Pixels Hit", min=0)
    surface_count: bpy.props.IntProperty(name="Surfaces", min=0)
    seconds: bpy.props.FloatProperty(name="Time", min=0.0, subtype="TIME_ABSOLUTE")


class CGGeometryViewLayerProps(bpy.types.PropertyGroup):
    """The "CG Analytic" engine's own passes of a view layer."""

    use_pass_point_index: bpy.props.BoolProperty(
        name="Point Index",
        description="The point of a point cloud each pixel shows (-1 elsewhere)",
    )
    use_pass_surface_kind: bpy.props.BoolProperty(
        name="Surface Kind",
        description="What each pixel shows: 0 nothing, 1 sphere, 2 ellipsoid, 3 quadric, "
        "4 point of a point cloud",
    )
    use_pass_shadow: bpy.props.BoolProperty(
        name="Shadow",
        translation_context=contexts.ADDON,
        description="The sun and point lights on a white diffuse surface, with hard shadows",
    )


CLASSES = (CGGeometryRenderProps, CGGeometryViewLayerProps)
