# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" engine's passes against Cycles' own on the same scene.

Cycles renders the points of a point cloud as true spheres; the sphere Empty, the
ellipsoid and the quadric it cannot render are given to it as fine meshes of the same
surfaces (a 192 × 96 UV sphere under the Empty's matrix; ``cg_geometry.quadric_to_mesh``
at 192 × 96), which the analytic engine does not draw. Both render 1 sample through
the pixel centre (Cycles: a 0.01-pixel filter), and both write multilayer OpenEXR. On
the pixels both hit, away from silhouettes (where float32 against float64 moves an
edge by a pixel): the same object (Object Index, everywhere), Depth and Position to
1e-3 of the distance, and Normal to 0.01 (a mesh's interpolated normals against the
exact ones) on 99.5 % of the pixels, all on the point cloud's pixels.
"""

import bpy
import numpy as np
import pytest
from engine_scenes import enable_passes, mixed_scene, read_exr, render_exr
from mathutils import Matrix

SIZE = (96, 72)


def stand_in_meshes():
    """Meshes of the Empties' surfaces, for Cycles (the analytic engine skips meshes)."""
    for name in ("Sphere", "Ellipsoid"):
        empty = bpy.data.objects[name]
        bpy.ops.mesh.primitive_uv_sphere_add(segments=192, ring_count=96, radius=1.0)
        mesh = bpy.context.view_layer.objects.active
        bpy.ops.object.shade_smooth()
        mesh.matrix_world = empty.matrix_world @ Matrix.Scale(empty.empty_display_size, 4)
        mesh.pass_index = empty.pass_index
    quadric = bpy.data.objects["Quadric"]
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj is quadric)
    bpy.context.view_layer.objects.active = quadric
    bpy.ops.cg_geometry.quadric_to_mesh(segments=192, rings=96)
    bpy.context.view_layer.objects.active.pass_index = quadric.pass_index


def cycles_settings():
    cycles = bpy.context.scene.cycles
    cycles.device = "CPU"
    cycles.samples = 1
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.filter_width = 0.01


def silhouette(index: np.ndarray) -> np.ndarray:
    """Pixels with another object (or the background) among their 3 × 3 neighbours."""
    padded = np.pad(index, 1, constant_values=-1)
    height, width = index.shape
    windows = [padded[r : r + height, c : c + width] for r in range(3) for c in range(3)]
    return np.any([w != index for w in windows], axis=0)


@pytest.mark.parametrize("orthographic", [False, True], ids=["perspective", "orthographic"])
def test_data_passes_match_cycles(tmp_path, orthographic):
    camera = mixed_scene(orthographic)
    bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y = SIZE
    stand_in_meshes()
    enable_passes()
    render_exr(tmp_path / "analytic.exr")
    cycles_settings()
    render_exr(tmp_path / "cycles.exr", engine="CYCLES")
    ours, theirs = read_exr(tmp_path / "analytic.exr"), read_exr(tmp_path / "cycles.exr")
    index = ours["IndexOB"][..., 0]
    cycles_index = theirs["IndexOB"][..., 0]
    assert set(np.unique(index)) == {0.0, 3.0, 5.0, 7.0, 9.0}  # every surface is seen
    inner = (index > 0) & ~silhouette(index)
    assert np.array_equal(index[inner], cycles_index[inner])
    scale = np.linalg.norm(camera.location) if not orthographic else 10.0
    depth = np.abs(ours["Depth"][..., 0] - theirs["Depth"][..., 0])
    position = np.linalg.norm(ours["Position"] - theirs["Position"], axis=-1)
    normal = np.linalg.norm(ours["Normal"] - theirs["Normal"], axis=-1)
    cloud = inner & (index == 7.0)
    stats = {
        "inner": int(inner.sum()),
        "depth": float(depth[inner].max()),
        "position": float(position[inner].max()),
        "normal p99.5": float(np.quantile(normal[inner], 0.995)),
        "cloud normal": float(normal[cloud].max()),
    }
    print(f"CG Analytic vs Cycles: {stats}")
    assert inner.sum() > 0.1 * index.size
    assert np.quantile(depth[inner], 0.995) < 1e-3 * scale, stats
    assert np.quantile(position[inner], 0.995) < 1e-3 * scale, stats
    assert np.quantile(normal[inner], 0.995) < 0.01, stats
    # the point cloud: exact spheres on both sides (Cycles in float32)
    assert depth[cloud].max() < 1e-4 * scale and normal[cloud].max() < 1e-3, stats
    # the background: Cycles' depth 1e10, no normal, no position, index 0
    background = (index == 0) & (cycles_index == 0) & ~silhouette(index)
    assert np.all(ours["Depth"][background] == theirs["Depth"][background])
    assert np.all(ours["Normal"][background] == theirs["Normal"][background])
    assert np.all(ours["Position"][background] == theirs["Position"][background])


def principled(name, base_color):
    """A Principled BSDF material of ``base_color`` without its specular layer (Specular
    IOR Level 0), so Cycles renders it as the Lambertian surface the engine shades."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:  # 4.5 makes the tree when asked; 5.x always has it
        material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*base_color, 1.0)
    bsdf.inputs["Specular IOR Level"].default_value = 0.0
    return material


def test_combined_matches_cycles_direct_light_at_high_samples(tmp_path):
    """A red and a grey point of a cloud and a sphere Empty's stand-in: sharp sun, no
    bounces, black world. Cycles (64 samples) and the engine (16 samples) agree on the
    pixels two pixels away from every silhouette (where the pixel filters differ)."""
    scene = bpy.context.scene
    mixed_scene()
    scene.render.resolution_x, scene.render.resolution_y = 80, 60
    cloud = bpy.data.objects["Cloud"]
    cloud.data.materials.append(principled("Red", (0.8, 0.2, 0.1)))
    for name in ("Ellipsoid", "Quadric", "Sphere"):
        bpy.data.objects.remove(bpy.data.objects[name])
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy, sun.data.angle = 3.0, 0.0
    sun.rotation_euler = (0.9, 0.3, 0.4)
    scene.collection.objects.link(sun)
    scene.world = None
    scene.cg_geometry.render.samples = 16
    enable_passes()
    render_exr(tmp_path / "analytic.exr")
    cycles_settings()
    scene.cycles.samples = 64
    scene.cycles.filter_width = 1.5
    scene.cycles.max_bounces = 0
    render_exr(tmp_path / "cycles.exr", engine="CYCLES")
    ours, theirs = read_exr(tmp_path / "analytic.exr"), read_exr(tmp_path / "cycles.exr")
    hit = ours["CG Surface Kind"][..., 0] > 0
    inner = hit.copy()
    for _ in range(2):
        inner &= ~silhouette(np.where(inner, 1, -1))
    difference = np.abs(ours["Combined"][..., :3] - theirs["Combined"][..., :3])[inner]
    lit = ours["Combined"][..., :3][inner]
    stats = {
        "pixels": int(inner.sum()),
        "mean difference": float(difference.mean()),
        "max difference": float(difference.max()),
        "mean value": float(lit.mean()),
    }
    print(f"Combined vs Cycles: {stats}")
    assert inner.sum() > 80 and lit.max() > 0.3 and lit.min() < 0.05  # lit and dark
    assert difference.mean() < 0.01 * max(lit.mean(), 0.1), stats
    assert np.quantile(difference, 0.99) < 0.05, stats
