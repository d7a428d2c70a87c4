# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Closest points demo: a distance field from a point cloud, coloured on a mesh.

"Samples", a point cloud of spheres of several radii, floats over "Field" (a flat grid,
active). Field's vertices have been measured against the cloud (Closest Points panel):
its attributes hold the signed distance to the nearest sphere (``cg_distance``), the
closest point, the normal there, which object and point it is, and whether the vertex is
inside a sphere; its material colours it by ``cg_distance`` (yellow near, blue far, red
inside), so the field shows the cloud's spheres as rings of isolines.
"""

import importlib

import bpy
import headless
import numpy as np
from common import (
    add_camera,
    add_grid,
    add_instructions,
    add_point_cloud,
    make_active,
    new_node_material,
    save_blend,
    set_up_screen,
)

BLEND = "closest_points.blend"
FIELD_SIZE = 6.0
FIELD_VERTICES = 120
# Distances the colour ramp spans (a vertex this far from every sphere is dark blue).
FAR = 1.5


def sample_points():
    """Centres ``(P, 3)`` and radii ``(P,)`` of the cloud's spheres (fixed seed)."""
    rng = np.random.default_rng(7)
    count = 24
    xy = rng.uniform(-2.4, 2.4, (count, 2))
    radii = rng.uniform(0.15, 0.5, count)
    z = rng.uniform(-0.3, 0.6, count)
    return np.round(np.column_stack((xy, z)), 5), np.round(radii, 5)


def add_samples(name="Samples"):
    return add_point_cloud(name, *sample_points())


def distance_material() -> "bpy.types.Material":
    """Emission coloured by ``cg_distance``: inside red, on the surface yellow, far blue,
    with dark isolines every 0.25."""
    material = new_node_material("Distance Field")
    nodes, links = material.node_tree.nodes, material.node_tree.links
    for node in list(nodes):
        if node.type != "OUTPUT_MATERIAL":
            nodes.remove(node)
    attribute = nodes.new("ShaderNodeAttribute")
    attribute.attribute_name = "cg_distance"
    scale = nodes.new("ShaderNodeMapRange")  # -0.5 .. FAR to 0 .. 1
    scale.inputs["From Min"].default_value = -0.5
    scale.inputs["From Max"].default_value = FAR
    ramp = nodes.new("ShaderNodeValToRGB")
    elements = ramp.color_ramp.elements
    elements[0].position, elements[0].color = 0.0, (0.7, 0.05, 0.1, 1.0)
    elements[1].position, elements[1].color = 1.0, (0.02, 0.05, 0.35, 1.0)
    for position, color in ((0.25, (1.0, 0.85, 0.1, 1.0)), (0.6, (0.1, 0.5, 0.7, 1.0))):
        element = elements.new(position)
        element.color = color
    bands = nodes.new("ShaderNodeMath")  # isolines: a triangle wave of period 0.25
    bands.operation = "PINGPONG"
    bands.inputs[1].default_value = 0.125
    lines = nodes.new("ShaderNodeMath")
    lines.operation = "GREATER_THAN"
    lines.inputs[1].default_value = 0.01
    emission = nodes.new("ShaderNodeEmission")
    links.new(attribute.outputs["Fac"], scale.inputs["Value"])
    links.new(scale.outputs["Result"], ramp.inputs["Fac"])
    links.new(attribute.outputs["Fac"], bands.inputs[0])
    links.new(bands.outputs[0], lines.inputs[0])
    links.new(ramp.outputs["Color"], emission.inputs["Color"])
    links.new(lines.outputs[0], emission.inputs["Strength"])  # dark on the isolines
    links.new(emission.outputs[0], nodes["Material Output"].inputs["Surface"])
    return material


def add_field(name="Field"):
    """A flat grid through the cloud, its vertices measured against the cloud."""
    obj = add_grid(name, FIELD_SIZE, FIELD_VERTICES)
    obj.data.materials.append(distance_material())
    make_active(obj)
    # The script API: the same attributes as the operator, without the panel's record
    # (its time would differ from build to build).
    api = importlib.import_module(f"{headless.EXTENSION_MODULE}.addon.api")
    api.closest_points_from_objects(bpy.context, [obj])
    return obj


def set_up():
    """The scene of ``closest_points.blend``, from the empty file."""
    add_samples()
    field = add_field()
    add_camera((0.0, -7.5, 7.0), look_at=(0.0, 0.0, 0.0), lens=35.0)
    make_active(field)
    text = add_instructions(
        "CG Geometry: closest points, a distance field from a point cloud",
        [
            "'Samples' is a point cloud of spheres; 'Field' (active) is a grid through it.",
            "",
            "1. Closest Points panel: Field's vertices have been measured against the",
            "   cloud. Its attributes cg_distance (signed: negative inside a sphere),",
            "   cg_closest_point, cg_closest_normal, cg_closest_index, cg_closest_element",
            "   and cg_inside hold the answer; its material shows cg_distance (red",
            "   inside, yellow on a sphere, blue far away, dark isolines every 0.25).",
            "2. View it in Material Preview or Rendered shading. Move 'Samples' (or a",
            "   point of it), select 'Field' and click Closest Points from Mesh again.",
        ],
    )
    set_up_screen(text, view_location=(0.0, 0.0, 0.0), view_distance=12.0, view_angles=(50, 0))


def build(blend_dir, image_dir):
    set_up()
    return [save_blend(blend_dir / BLEND)]
