"""Overview demo: the CG Geometry sidebar tab on a simple lit scene."""

import bpy
from common import add_camera, add_instructions, add_sun, render_workbench, save_blend


def build(blend_dir, image_dir):
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, location=(0.0, 0.0, 1.0))
    bpy.ops.mesh.primitive_plane_add(size=8.0)
    add_camera((6.0, -6.0, 4.0), look_at=(0.0, 0.0, 0.8))
    add_sun()
    add_instructions(
        "CG Geometry overview",
        [
            "Open the sidebar in the 3D View (N) and choose the 'CG Geometry' tab.",
            "Each panel there is one tool: ray casting, barycentric weights,",
            "quaternion rotation and least-squares line fitting.",
        ],
    )
    return [save_blend(blend_dir / "overview.blend"), render_workbench(image_dir / "overview.png")]
