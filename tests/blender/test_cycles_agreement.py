# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The analytic render against Cycles: the same pixels hit, on scenes Cycles draws exactly.

Cycles renders the points of a point cloud as true spheres (its own ray-sphere test, in
float32). Rendered with one sample, no denoising and the narrowest pixel filter Cycles
allows (0.01 pixel: every sample lies within 0.005 pixel of the pixel centre, where the
analytic render casts), with a transparent film, Cycles' alpha is 1 exactly where its
camera ray hits a point, 0 elsewhere. That mask must agree with the analytic render's
on at least 99.9 % of the pixels, and the pixels that differ must lie on a silhouette
(both hit and background among their 3 × 3 neighbours in the analytic render): float32
against float64 can only move an edge.

Scenes: the point-cloud demo (its camera, at a smaller resolution), and the sphere demo
whose sphere Empties (rendered analytically) are turned into a point cloud of the same
centres and radii for Cycles, which does not render Empties.

The Shadow pass against Cycles' direct light: white diffuse points, the sun's angle 0
(a sharp sun), no bounces, one sample at each pixel centre. Cycles' radiance is then
E cos θ / π where the sun is visible and 0 where it is not, the Shadow pass's
``light / π``; they must agree to 1e-3 (Cycles works in float32) on 99.9 % of the
pixels inside the silhouettes.
"""

import importlib
import pathlib
import sys

import bpy
import numpy as np

from helpers import ADDON_MODULE

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEMO_DIR = ROOT / "demo_scenes"
MIN_AGREEMENT = 0.999
# Every demo is rendered this wide (its aspect kept): a few seconds of Cycles.
WIDTH = 360


def demo(name: str):
    if str(DEMO_DIR) not in sys.path:
        sys.path.append(str(DEMO_DIR))
    return importlib.import_module(name)


def open_demo(name: str) -> None:
    bpy.ops.wm.open_mainfile(filepath=str(DEMO_DIR / demo(name).BLEND))
    render = bpy.context.scene.render
    render.resolution_y = round(render.resolution_y * WIDTH / render.resolution_x)
    render.resolution_x, render.resolution_percentage = WIDTH, 100


def analytic_mask() -> np.ndarray:
    """``(H, W)`` bool: the pixels whose analytic camera ray hits a surface."""
    render = importlib.import_module(f"{ADDON_MODULE}.addon.api")
    return render.render_surfaces(bpy.context, "INDEX").object_index >= 0


def cycles_mask(directory: pathlib.Path) -> np.ndarray:
    """``(H, W)`` bool: Cycles' alpha (1 sample, 0.01-pixel filter, transparent film) > 0.5.

    Only point clouds render: every other object is hidden from the render first.
    """
    return render_with_cycles(directory / "cycles.png", {"POINTCLOUD"})[..., 3] > 0.5


def render_with_cycles(path: pathlib.Path, rendered_types: set) -> np.ndarray:
    """Render the scene with Cycles to ``path`` (PNG or OpenEXR, by its suffix): 1 sample
    at each pixel centre (0.01-pixel filter), transparent film, only the objects of
    ``rendered_types``; returns the ``(H, W, 4)`` float32 pixels read back."""
    scene = bpy.context.scene
    for obj in scene.objects:
        obj.hide_render = obj.type not in rendered_types
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.filter_width = 0.01
    scene.render.film_transparent = True
    settings = scene.render.image_settings
    settings.file_format = "PNG" if path.suffix == ".png" else "OPEN_EXR"
    if path.suffix == ".png":
        settings.color_mode = "RGBA"
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    width, height = image.size
    pixels = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)


def silhouette(mask: np.ndarray) -> np.ndarray:
    """``(H, W)`` bool: pixels with both a hit and a background pixel among their 3 × 3
    neighbours (the image border counts as background)."""
    padded = np.pad(mask, 1)
    height, width = mask.shape
    windows = [padded[r : r + height, c : c + width] for r in range(3) for c in range(3)]
    return np.any(windows, axis=0) & ~np.all(windows, axis=0)


def spheres_to_point_cloud() -> None:
    """A point cloud "Spheres as Points" with one point per sphere Empty: its world
    centre and its radius (display size × the uniform world scale)."""
    empties = [o for o in bpy.context.scene.objects if o.empty_display_type == "SPHERE"]
    centres = np.array([o.matrix_world.translation for o in empties])
    radii = np.array([o.empty_display_size * o.matrix_world.to_scale()[0] for o in empties])
    cloud = demo("common").add_mesh("Spheres as Points", centres)
    demo("common").make_active(cloud)
    bpy.ops.object.convert(target="POINTCLOUD")
    cloud.data.attributes.new("radius", "FLOAT", "POINT").data.foreach_set(
        "value", radii.astype(np.float32)
    )


def compare(analytic: np.ndarray, cycles: np.ndarray) -> dict:
    differ = analytic != cycles
    return {
        "pixels": analytic.size,
        "hit": int(analytic.sum()),
        "differ": int(differ.sum()),
        "agreement": 1.0 - differ.mean(),
        "off_silhouette": int((differ & ~silhouette(analytic)).sum()),
        "where": [tuple(int(v) for v in rc) for rc in np.argwhere(differ)[:10]],
    }


def check(stats: dict) -> None:
    print(f"Cycles agreement: {stats}")
    assert stats["hit"] > 0.05 * stats["pixels"], "the scene must cover part of the image"
    assert stats["agreement"] >= MIN_AGREEMENT, stats
    assert stats["off_silhouette"] == 0, stats


def test_point_cloud_demo_matches_cycles(tmp_path):
    open_demo("ray_point_cloud")
    analytic = analytic_mask()
    check(compare(analytic, cycles_mask(tmp_path)))


def test_sphere_empties_match_cycles_points(tmp_path):
    open_demo("ray_spheres")
    analytic = analytic_mask()
    spheres_to_point_cloud()
    check(compare(analytic, cycles_mask(tmp_path)))


def test_a_cloud_moved_by_three_pixels_fails_the_comparison(tmp_path):
    """The comparison can fail: Cycles' mask of the cloud moved sideways by about three
    pixels differs from the analytic render of the unmoved Empties off the silhouettes."""
    open_demo("ray_spheres")
    analytic = analytic_mask()
    spheres_to_point_cloud()
    camera = bpy.context.scene.camera
    pixel_angle = camera.data.sensor_width / camera.data.lens / analytic.shape[1]
    distance = camera.matrix_world.translation.length
    right = camera.matrix_world.to_3x3().col[0]
    bpy.data.objects["Spheres as Points"].location += 3.0 * pixel_angle * distance * right
    stats = compare(analytic, cycles_mask(tmp_path))
    assert stats["off_silhouette"] > 0 and stats["agreement"] < 1.0, stats


def cycles_direct_light(directory: pathlib.Path) -> np.ndarray:
    """``(H, W, 3)`` Cycles' linear radiance of white diffuse points lit by the scene's
    lights directly (no bounces, sharp suns), 1 sample at each pixel centre."""
    scene = bpy.context.scene
    material = demo("common").new_node_material("White Diffuse")
    nodes = material.node_tree.nodes
    for node in list(nodes):
        if node.type != "OUTPUT_MATERIAL":
            nodes.remove(node)
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    material.node_tree.links.new(diffuse.outputs[0], nodes["Material Output"].inputs[0])
    for obj in scene.objects:
        if obj.type == "POINTCLOUD":
            obj.data.materials.append(material)
        elif obj.type == "LIGHT" and obj.data.type == "SUN":
            obj.data.angle = 0.0
    scene.world = None
    scene.cycles.max_bounces = 0
    return render_with_cycles(directory / "cycles.exr", {"POINTCLOUD", "LIGHT"})[..., :3]


def test_the_shadow_pass_matches_cycles_direct_light(tmp_path):
    """The sphere demo's sun on its spheres: the Shadow pass (irradiance / π) and Cycles'
    white diffuse points agree to float32 rounding away from silhouettes."""
    open_demo("ray_spheres")
    analytic = importlib.import_module(f"{ADDON_MODULE}.addon.api").render_surfaces(
        bpy.context, "SHADOW"
    )
    spheres_to_point_cloud()
    cycles = cycles_direct_light(tmp_path)
    mask = analytic.object_index >= 0
    inner = mask & ~silhouette(mask)
    expected = analytic.light / np.pi
    difference = np.abs(cycles[inner] - expected[inner]).max(axis=1)
    print(
        f"Shadow vs Cycles: {inner.sum()} pixels, max |difference| {difference.max():.2e}, "
        f"{(difference > 1e-3).sum()} above 1e-3"
    )
    assert (expected[inner] == 0).any() and (expected[inner] > 0.1).any()  # shade and light
    assert np.mean(difference <= 1e-3) >= 0.999
