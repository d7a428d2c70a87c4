# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray queries demo: sun shadows, ambient occlusion, and rays from a mesh into attributes.

Sphere Empties of several sizes stand on "Ground", a sphere Empty of radius 1000 whose
top is the plane z = 0 near the origin, lit by a sun; the camera frames them for the
Shadow and Ambient Occlusion passes. "Sensor Grid" (a mesh, active), above a point cloud
of spheres off to the side, has cast its vertices' rays straight down: its material
colours it by the attribute ``cg_hit_distance``.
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
    add_sun,
    make_active,
    new_node_material,
    render_analytic,
    render_still,
    save_blend,
    set_up_screen,
)

BLEND = "ray_queries.blend"
SHADOW_IMAGE = "ray_queries_shadow.png"
AO_IMAGE = "ray_queries_ao.png"
MESH_IMAGE = "ray_queries_mesh_rays.png"
GROUND_RADIUS = 1000.0
# (radius, x, y) of the spheres standing on the ground.
SPHERES = ((1.0, 0.0, 0.0), (0.6, 1.9, 0.6), (0.4, -1.6, 0.9), (0.3, 0.9, -1.4), (0.8, -1.2, -1.2))
GRID_SIZE = 4.0
GRID_HEIGHT = 2.0
GRID_VERTICES = 96
CLOUD_OFFSET = (8.0, 0.0, 0.0)


def add_sphere(name: str, radius: float, location) -> None:
    bpy.ops.cg_geometry.add_analytic_sphere(radius=radius, location=location)
    bpy.context.active_object.name = name


def add_ground_and_spheres() -> None:
    add_sphere("Ground", GROUND_RADIUS, (0.0, 0.0, -GROUND_RADIUS))
    for index, (radius, x, y) in enumerate(SPHERES):
        add_sphere(f"Ball {index + 1}", radius, (x, y, radius))


def cloud_points():
    """Centres ``(P, 3)`` and radii of a heap of spheres under the sensor grid (fixed seed)."""
    rng = np.random.default_rng(11)
    count = 60
    xy = rng.uniform(-1.6, 1.6, (count, 2))
    radii = rng.uniform(0.15, 0.45, count)
    positions = np.column_stack((xy, radii + rng.uniform(0.0, 0.6, count)))
    return np.round(positions + CLOUD_OFFSET, 5), np.round(radii, 5)


def add_sphere_cloud(name="Sphere Cloud"):
    return add_point_cloud(name, *cloud_points())


def distance_material() -> "bpy.types.Material":
    """Emission coloured by ``cg_hit_distance``: near yellow, far blue, misses (-1) black."""
    material = new_node_material("Hit Distance")
    nodes, links = material.node_tree.nodes, material.node_tree.links
    for node in list(nodes):
        if node.type != "OUTPUT_MATERIAL":
            nodes.remove(node)
    attribute = nodes.new("ShaderNodeAttribute")
    attribute.attribute_name = "cg_hit_distance"
    ramp = nodes.new("ShaderNodeValToRGB")
    elements = ramp.color_ramp.elements
    elements[0].position, elements[0].color = 0.0, (0.0, 0.0, 0.0, 1.0)
    elements[1].position, elements[1].color = 1.0, (0.05, 0.1, 0.6, 1.0)
    for position, color in ((0.001, (1.0, 0.85, 0.1, 1.0)), (0.5, (0.9, 0.2, 0.3, 1.0))):
        element = elements.new(position)
        element.color = color
    scale = nodes.new("ShaderNodeMath")
    scale.operation = "MULTIPLY_ADD"  # distance / height, misses (-1) below 0
    scale.inputs[1].default_value = 1.0 / GRID_HEIGHT
    scale.inputs[2].default_value = 0.0
    emission = nodes.new("ShaderNodeEmission")
    links.new(attribute.outputs["Fac"], scale.inputs[0])
    links.new(scale.outputs[0], ramp.inputs["Fac"])
    links.new(ramp.outputs["Color"], emission.inputs["Color"])
    links.new(emission.outputs[0], nodes["Material Output"].inputs["Surface"])
    return material


def add_sensor_grid(name="Sensor Grid"):
    """A flat grid above the sphere cloud, its vertices cast straight down."""
    obj = add_grid(name, GRID_SIZE, GRID_VERTICES)
    obj.location = (CLOUD_OFFSET[0], CLOUD_OFFSET[1], GRID_HEIGHT)
    obj.data.materials.append(distance_material())
    make_active(obj)
    # The script API: the same attributes as the operator, without the panel's record
    # (its time would differ from build to build).
    api = importlib.import_module(f"{headless.EXTENSION_MODULE}.addon.api")
    api.cast_rays_from_mesh(
        bpy.context, obj, along_normals=False, direction=(0.0, 0.0, -1.0), selected_only=False
    )
    return obj


def set_up():
    """The scene of ``ray_queries.blend``, from the empty file."""
    add_ground_and_spheres()
    add_sphere_cloud()
    grid = add_sensor_grid()
    add_sun(rotation=(0.7, 0.0, 0.9), energy=3.0)
    add_camera((5.5, -6.0, 4.0), look_at=(0.2, 0.0, 0.4), lens=40.0)
    make_active(grid)
    text = add_instructions(
        "CG Geometry: ray queries, shadows and rays from a mesh",
        [
            "'Ground' is a sphere Empty of radius 1000: its top is flat here. The balls",
            "stand on it; the sun lights them.",
            "",
            "1. Analytic Render panel: choose the pass Shadow (sun shadows from",
            "   occlusion rays) or Ambient Occlusion, click Render Analytic Surfaces.",
            "2. 'Sensor Grid' (active) has cast a ray from every vertex straight down",
            "   onto 'Sphere Cloud' (Rays from Mesh panel: Along Fixed Direction, 0 0 -1).",
            "   Its attributes cg_hit_distance, cg_hit_point, cg_hit_normal and",
            "   cg_hit_index hold the hits; its material shows cg_hit_distance.",
            "   Move the cloud and click Cast Rays from Mesh again; view it in Material",
            "   Preview or Rendered shading.",
        ],
    )
    set_up_screen(text, view_location=(2.0, 0.0, 0.5), view_distance=16.0, view_angles=(60, 30))


def render_mesh_rays(path):
    """The sensor grid from above with Cycles (emission only: no noise at few samples)."""
    scene = bpy.context.scene
    camera = scene.camera
    top = add_camera((CLOUD_OFFSET[0], CLOUD_OFFSET[1] - 0.5, 8.5), look_at=CLOUD_OFFSET, lens=30)
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 4
    scene.cycles.use_denoising = False
    scene.view_settings.view_transform = "Standard"
    scene.render.resolution_x, scene.render.resolution_y = 480, 320
    scene.render.resolution_percentage = 100
    render_still(path)
    scene.camera = camera
    bpy.data.objects.remove(top)
    return path


def build(blend_dir, image_dir):
    set_up()
    outputs = [save_blend(blend_dir / BLEND)]
    outputs.append(render_analytic(image_dir / SHADOW_IMAGE, "SHADOW"))
    outputs.append(
        render_analytic(image_dir / AO_IMAGE, "AMBIENT_OCCLUSION", ao_samples=8, ao_distance=2.0)
    )
    outputs.append(render_mesh_rays(image_dir / MESH_IMAGE))
    return outputs
