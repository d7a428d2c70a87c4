# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: the render's Shadow pass (sun shadows) at 1920 x 1080 on 1,000 spheres.

    python bench/bench_render_light.py [--size W H] [--spheres M] [--repeats R]

Installs the freshly built extension into a headless Blender, builds the render scene
of ``bench_rays.py`` (M random sphere Empties, the same seed, a camera) with a sun, and
times ``cg_geometry.render_surfaces`` end to end with the Shadow pass (target: under
0.5 s on all cores). Measured in the same run, interleaved:

- the baseline: the same operator with the pixels cast the reference way (camera_rays,
  cast_scene and direct_light in numpy around the native kernels), what the Shadow
  pass did before the one-call native render (``cg_render_spheres``);
- where the time goes: the native render call alone (camera rays, nearest hits,
  shadow rays, the image) and the image written into Blender (8-bit PNG packed into
  the file), beside Blender's own ``image.pack()`` of the same pixels (what it did
  before);
- the Lambert pass (primary rays only) and the Ambient Occlusion pass at 4 samples
  (target ≤ 0.8 s), beside the same pass the reference way (camera rays, hits and the
  ambient occlusion rays' numbers and directions in numpy around the native kernels),
  what it did before the native ambient occlusion (``cg_bvh_ambient_occlusion``).

Times are the best of the repeats, with the median beside it (the machine may be
shared). Ratios are target / best: above 1 means faster than the target.
"""

import argparse
import importlib
import statistics
import sys

from bench_rays import sphere_empties_scene
from benchlib import EXTENSION_MODULE, interleaved_times, script_args, start_blender_with_extension

TARGET = 0.5
AO_TARGET = 0.8


def build_scene(bpy, np, spheres: int, size) -> None:
    rng = np.random.default_rng(1)
    centers, radii = rng.uniform(-10, 10, (spheres, 3)), rng.uniform(0.1, 0.6, spheres)
    scene = sphere_empties_scene(bpy, centers, radii)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.rotation_euler = (0.6, 0.2, 0.8)
    scene.collection.objects.link(sun)
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100


def line(label: str, samples: list[float], target: float | None = None) -> None:
    best, median = min(samples), statistics.median(samples)
    ratio = f"   target/best = {target / best:5.2f}" if target else ""
    print(f"  {label:<44s} {best * 1000:8.1f} ms (median {median * 1000:7.1f}){ratio}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, nargs=2, default=(1920, 1080))
    parser.add_argument("--spheres", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(script_args(argv))
    bpy = start_blender_with_extension()
    import numpy as np

    pixels = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry.pixels")
    lighting = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry.lighting")
    render_module = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.render")
    build_scene(bpy, np, args.spheres, args.size)
    print(f"render_surfaces: {args.size[0]} x {args.size[1]}, {args.spheres:,} spheres, a sun")

    def render(render_pass, **options):
        return lambda: bpy.ops.cg_geometry.render_surfaces(render_pass=render_pass, **options)

    def reference_way(render_pass="SHADOW", **options):
        def run():
            sphere_scene, joined_spheres = pixels.sphere_scene, lighting.joined_spheres
            # every scene takes the reference way
            pixels.sphere_scene = lighting.joined_spheres = lambda surfaces: None
            try:
                render(render_pass, **options)()
            finally:
                pixels.sphere_scene, lighting.joined_spheres = sphere_scene, joined_spheres

        return run

    job = render_module.RenderJob(bpy.context, "SHADOW")
    job.step()
    result = job.result()

    def blender_pack():
        image = render_module.write_image(result)
        image.pixels.foreach_set(result.image.ravel())
        image.pack()

    ambient = {"ao_samples": 4, "ao_distance": 2.0}
    times = interleaved_times(
        render("SHADOW"),
        reference_way(),
        lambda: job.caster.cast(0, job.caster.count),
        lambda: render_module.write_image(result),
        blender_pack,
        render("LAMBERT"),
        render("AMBIENT_OCCLUSION", **ambient),
        reference_way("AMBIENT_OCCLUSION", **ambient),
        repeats=args.repeats,
    )
    print(f"  backend: {result.backend}, native render: {job.caster.native}")
    line("Shadow pass (sun), end to end", times[0], TARGET)
    line("  baseline: the reference way, end to end", times[1])
    line("  the native render call alone", times[2])
    line("  writing the image into Blender", times[3])
    line("    Blender's own image.pack() after it", times[4])
    line("Lambert pass (primary rays only)", times[5])
    line("Ambient Occlusion pass, 4 samples", times[6], AO_TARGET)
    line("  the reference way, end to end", times[7])
    for name, ours, baseline in (("Shadow", times[0], times[1]), ("AO", times[6], times[7])):
        print(f"  baseline / {name} pass = {min(baseline) / min(ours):5.2f} (best of each)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
