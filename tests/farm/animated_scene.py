# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Write an animated .blend of analytic spheres for the farm's tests and benchmark.

    python tests/farm/animated_scene.py OUT.blend [--spheres N] [--size W H] [--frames N]
                                                  [--panoramic-from FRAME]

Sphere Empties (what the add-on renders) in a seeded random cloud, a camera that moves
along x over the frames and every tenth sphere keyframed, so each frame differs. With
``--panoramic-from``, a timeline marker makes a panoramic camera the scene's camera
from that frame on, which the analytic render refuses (an input fault in the middle of
a run). Pure ``bpy``: the scene needs no add-on to be made.
"""

import argparse

import bpy
import numpy as np


def build(
    path: str, spheres: int = 12, size=(32, 24), frames: int = 8, panoramic_from=None
) -> None:
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.frame_start, scene.frame_end = 1, frames
    random = np.random.default_rng(7)
    centers = random.uniform((-4, -4, -1), (4, 4, 1), (spheres, 3))
    radii = random.uniform(0.3, 0.9, spheres)
    for index, (center, radius) in enumerate(zip(centers, radii, strict=True)):
        obj = bpy.data.objects.new(f"Sphere {index}", None)
        obj.empty_display_type = "SPHERE"
        obj.empty_display_size = float(radius)
        obj.location = tuple(center)
        scene.collection.objects.link(obj)
        if index % 10 == 0:
            obj.keyframe_insert("location", frame=1)
            obj.location.z += 1.5
            obj.keyframe_insert("location", frame=frames)
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    camera.location = (-2.0, 0.0, 12.0)
    camera.keyframe_insert("location", frame=1)
    camera.location = (2.0, 0.0, 12.0)
    camera.keyframe_insert("location", frame=frames)
    if panoramic_from is not None:
        panoramic = bpy.data.objects.new("Panoramic", bpy.data.cameras.new("Panoramic"))
        panoramic.data.type = "PANO"
        panoramic.location = camera.location
        scene.collection.objects.link(panoramic)
        scene.timeline_markers.new("first", frame=1).camera = camera
        scene.timeline_markers.new("panoramic", frame=panoramic_from).camera = panoramic
    bpy.ops.wm.save_as_mainfile(filepath=path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("path")
    parser.add_argument("--spheres", type=int, default=12)
    parser.add_argument("--size", type=int, nargs=2, default=(32, 24))
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--panoramic-from", type=int)
    args = parser.parse_args()
    build(args.path, args.spheres, tuple(args.size), args.frames, args.panoramic_from)


if __name__ == "__main__":
    main()
