# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray casting demo at scale: a point cloud whose every point is an analytic sphere.

"Point Cloud" holds a few thousand points on a spiral galaxy-like disc, each a sphere
of its own radius (the "radius" attribute, as Cycles renders points). "Ray Emitter"
(active) points into the disc; the camera frames it for the Analytic Render panel.
"""

import bpy
import numpy as np
from common import (
    add_camera,
    add_instructions,
    add_point_cloud,
    add_ray_emitter,
    make_active,
    render_analytic,
    save_blend,
    set_up_screen,
)

BLEND = "ray_point_cloud.blend"
IMAGE = "ray_point_cloud.png"
CLOUD = "Point Cloud"
POINT_COUNT = 3000
EMITTER_LOCATION = (0.0, -7.0, 2.5)


def cloud_points() -> tuple[np.ndarray, np.ndarray]:
    """Positions ``(POINT_COUNT, 3)`` on two spiral arms and radii, reproducibly."""
    rng = np.random.default_rng(7)
    arm = rng.integers(0, 2, POINT_COUNT)
    distance = 0.3 + 3.7 * np.sqrt(rng.random(POINT_COUNT))
    angle = 1.6 * distance + np.pi * arm + rng.normal(0.0, 0.25, POINT_COUNT)
    height = rng.normal(0.0, 0.12, POINT_COUNT) * (4.5 - distance) / 4.5
    positions = np.column_stack((distance * np.cos(angle), distance * np.sin(angle), height))
    radii = 0.03 + 0.05 * rng.random(POINT_COUNT)
    return np.round(positions, 5), np.round(radii, 5)


def set_up():
    """The scene of ``ray_point_cloud.blend``, from the empty file."""
    add_point_cloud(CLOUD, *cloud_points())
    target = cloud_points()[0][0]  # aimed at a point, so the ray hits the cloud
    emitter = add_ray_emitter(EMITTER_LOCATION, tuple(target))
    make_active(emitter)
    add_camera((0.0, -9.5, 7.0), look_at=(0.0, -0.2, 0.0), lens=42.0)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = 960, 640
    text = add_instructions(
        "CG Geometry: ray casting at scale, a point cloud",
        [
            f"'{CLOUD}' has {POINT_COUNT} points; each is an analytic sphere of its own",
            "radius (its 'radius' attribute), as Cycles renders points. The caster finds",
            "the nearest of them through a uniform grid, exactly: the same t as",
            "testing every point. 'Ray Emitter' (the cone, active) casts along -Z.",
            "",
            "1. In the Ray Casting panel, click Cast Ray: the surface is a point cloud",
            "   point, with the index of the point hit, t, the point and the normal.",
            "2. Open the Analytic Render panel and click Render Analytic Surfaces: one",
            "   exact ray per pixel from the scene camera, against every sphere Empty,",
            "   quadric and point. Choose the pass (Lambert, depth, normal, index);",
            "   the result is the image 'CG Geometry Render' (open an Image Editor).",
            "   Esc cancels a render in progress.",
            "3. Pick Ray casts view rays with the mouse; Esc or right-click ends it.",
        ],
    )
    set_up_screen(text, view_distance=13.0, view_angles=(55, 20))


def build(blend_dir, image_dir):
    set_up()
    return [save_blend(blend_dir / BLEND), render_analytic(image_dir / IMAGE, "LAMBERT")]
