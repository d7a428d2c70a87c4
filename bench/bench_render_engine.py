# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: the "CG Analytic" render engine against Cycles, in the same run.

    python bench/bench_render_engine.py [--size W H] [--spheres M] [--points P]
                                        [--frames F] [--repeats R] [--no-cycles]
                                        [--cases f12 viewport animation cloud ...]

Installs the freshly built extension into a headless Blender and times, end to end
(``bpy.ops.render.render()``: scene read, casting, passes into Blender's render
result), on the scene of ``bench_render_light.py`` (M random sphere Empties, a sun
with shadows) with the Depth, Normal and Object Index passes on:

- F12 at W × H with 1 and 4 samples per pixel, beside Cycles on the same spheres (a
  point cloud of the same centres and radii, which Cycles renders as spheres) with
  the same passes, no bounces, no denoising, 1 and 4 samples (targets: ≤ 0.3 s at 1
  sample, ≥ 3× faster than Cycles at 1 and ≥ 4× at 4);
- a cloud of P points at W × H, 1 sample (target ≤ 1.5 s), and the same cloud in the
  viewport (:class:`scene.viewport.ViewportRender` at 960 × 540 from the camera's
  view: the longest redraw, target ≤ 50 ms, and the time to the full frame);
- the viewport's full frame at 960 × 540 (the :class:`scene.render.RenderJob` of
  :class:`scene.viewport.ViewportRender`'s full frame, all its steps, no drawing;
  target ≤ 50 ms) after a scene change (the scene read again, a new BVH) and after a
  view change (the scene as read and its BVH, as the viewport keeps them);
- an animation of F frames of the M spheres moving (keyed), 960 × 540, 1 sample,
  per frame (target ≤ 0.15 s), by default and with the render setting Persistent Data
  (Blender keeps the render's depsgraph from one frame to the next), each beside an
  engine that renders nothing (:class:`NothingEngine`: the same passes, an empty render
  result) in the same run: Blender's own work per frame, and ours the difference.

Times are the best of the repeats, the median beside it (the machine may be shared);
the animation and viewport rows give the process's CPU time too (every thread: the
native cast runs on every core), which other jobs on a shared machine change less than
the wall time. Ratios are measured in this run.
"""

import argparse
import importlib
import statistics
import sys
import time

from bench_render_light import build_scene
from benchlib import EXTENSION_MODULE, interleaved_times, script_args, start_blender_with_extension

ENGINE = "CG_ANALYTIC"


def line(label: str, samples: list[float], target: float | None = None, cpu=None) -> None:
    best, median = min(samples), statistics.median(samples)
    ratio = f"   target/best = {target / best:5.2f}" if target else ""
    spent = f"   CPU {min(cpu) * 1000:7.1f} ms" if cpu else ""
    print(f"  {label:<48s} {best * 1000:9.1f} ms (median {median * 1000:8.1f}){ratio}{spent}")


def wall_and_cpu(function):
    """``function`` timed: a callable returning (wall seconds, process CPU seconds)."""

    def timed():
        wall, cpu = time.perf_counter(), time.process_time()
        function()
        return time.perf_counter() - wall, time.process_time() - cpu

    return timed


def set_passes(bpy) -> None:
    layer = bpy.context.view_layer
    layer.use_pass_z = layer.use_pass_normal = layer.use_pass_object_index = True


def cycles_point_cloud(bpy, np, centres, radii) -> None:
    """The spheres as a point cloud, for Cycles (which does not render Empties)."""
    mesh = bpy.data.meshes.new("Cloud")
    mesh.from_pydata(centres.tolist(), [], [])
    cloud = bpy.data.objects.new("Cloud", mesh)
    bpy.context.scene.collection.objects.link(cloud)
    bpy.context.view_layer.update()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj is cloud)
    bpy.context.view_layer.objects.active = cloud
    bpy.ops.object.convert(target="POINTCLOUD")
    cloud = bpy.context.view_layer.objects.active
    cloud.data.attributes.new("radius", "FLOAT", "POINT").data.foreach_set(
        "value", radii.astype(np.float32)
    )
    return cloud


def f12(bpy, engine: str, samples: int):
    def render():
        scene = bpy.context.scene
        scene.render.engine = engine
        scene.cg_geometry.render.samples = samples
        scene.cycles.samples = samples
        bpy.ops.render.render()

    return render


CASES = ("f12", "viewport", "animation", "cloud")
NOTHING = "CG_BENCH_NOTHING"


def nothing_engine(bpy, registered_passes):
    """A render engine that renders nothing: its passes are those of ours
    (``registered_passes``, the view layer's), its render result stays empty."""

    class NothingEngine(bpy.types.RenderEngine):
        bl_idname = NOTHING
        bl_label = "Nothing (benchmark)"
        bl_use_postprocess = True

        def render(self, depsgraph):
            size = (self.resolution_x, self.resolution_y)
            self.end_result(self.begin_result(0, 0, *size, layer=depsgraph.view_layer.name))

        def update_render_passes(self, scene=None, renderlayer=None):
            for name, channels, channel_ids, kind in registered_passes(renderlayer):
                self.register_pass(scene, renderlayer, name, channels, channel_ids, kind)

    bpy.utils.register_class(NothingEngine)


class ViewStandIn:
    """The region and region data :class:`scene.viewport.ViewportRender` follows: the
    scene camera's view at ``size``."""

    def __init__(self, bpy, size):
        scene = bpy.context.scene
        camera = scene.camera
        self.width, self.height = size
        self.view_matrix = camera.matrix_world.inverted()
        self.window_matrix = camera.calc_matrix_camera(
            bpy.context.evaluated_depsgraph_get(), x=size[0], y=size[1]
        )


def cloud_viewport(bpy, viewport, size, repeats: int) -> None:
    """The cloud in the viewport: every redraw timed, from a changed scene to the full
    frame (the scene read, redraws while the BVH builds, the steps)."""
    view = ViewStandIn(bpy, size)
    reads, waits, steps, totals = [], [], [], []
    for _ in range(repeats):
        frames = viewport.ViewportRender()
        frames.follow(view, view, bpy.context.evaluated_depsgraph_get())
        started = time.perf_counter()
        frames.advance()
        reads.append(time.perf_counter() - started)
        wait = step = 0.0
        while not frames.finished:
            ready = frames.jobs[0].caster.ready
            at = time.perf_counter()
            frames.advance()
            spent = time.perf_counter() - at
            if ready:
                step = max(step, spent)
            else:
                wait = max(wait, spent)
                time.sleep(0.005)  # the interface's own work between redraws
        totals.append(time.perf_counter() - started)
        waits.append(wait)
        steps.append(step)
    line("  viewport 960 x 540: the redraw reading the scene", reads, 0.05)
    line("    the longest redraw while the BVH builds", waits, 0.05)
    line("    the longest redraw casting a step", steps, 0.05)
    line("    from the changed scene to the full frame", totals)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, nargs=2, default=(1920, 1080))
    parser.add_argument("--spheres", type=int, default=1000)
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-cycles", action="store_true")
    parser.add_argument("--cases", nargs="+", choices=CASES, default=CASES)
    args = parser.parse_args(script_args(argv))
    bpy = start_blender_with_extension()
    import numpy as np

    build_scene(bpy, np, args.spheres, args.size)
    set_passes(bpy)
    scene = bpy.context.scene
    cycles = scene.cycles
    cycles.device, cycles.use_adaptive_sampling, cycles.use_denoising = "CPU", False, False
    cycles.max_bounces = 0
    rng = np.random.default_rng(1)
    centres, radii = rng.uniform(-10, 10, (args.spheres, 3)), rng.uniform(0.1, 0.6, args.spheres)
    if "f12" in args.cases:
        print(
            f"F12: {args.size[0]} x {args.size[1]}, {args.spheres:,} spheres, a sun, Z/Normal/IndexOB"
        )
        ours = interleaved_times(f12(bpy, ENGINE, 1), f12(bpy, ENGINE, 4), repeats=args.repeats)
        line("CG Analytic, 1 sample", ours[0], 0.3)
        line("CG Analytic, 4 samples", ours[1])
        if not args.no_cycles:
            cloud = cycles_point_cloud(bpy, np, centres, radii)
            theirs = interleaved_times(
                f12(bpy, "CYCLES", 1), f12(bpy, "CYCLES", 4), repeats=max(1, args.repeats - 1)
            )
            line("Cycles, 1 sample (the same spheres as points)", theirs[0])
            line("Cycles, 4 samples", theirs[1])
            print(
                f"  Cycles / CG Analytic: {min(theirs[0]) / min(ours[0]):5.2f} at 1 sample "
                f"(target 3), {min(theirs[1]) / min(ours[1]):5.2f} at 4 (target 4)"
            )
            bpy.data.objects.remove(cloud)

    viewport = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.viewport")
    camera_module = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.camera")
    geometry_camera = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry.camera")
    render_module = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.render")
    view_module = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.view")
    scene.cg_geometry.render.samples = 1

    if "viewport" in args.cases:
        params = camera_module.camera_parameters(bpy.context)
        camera = geometry_camera.CameraParameters(**{**vars(params), "resolution": (960, 540)})

        def viewport_job(scene_of=None):
            """A full frame's job as the viewport's: after a scene change it reads the
            scene (``scene_of`` None), after a view change it has the scene as read."""
            job = render_module.RenderJob(
                view_module.DepsgraphView(bpy.context.evaluated_depsgraph_get()),
                rays_per_step=viewport.RAYS_PER_STEP,
                frame=render_module.FrameSettings(),
                camera=camera,
                scene_of=scene_of,
            )
            job.write_passes(["combined"])  # as the viewport's jobs do
            return job

        def viewport_frame(cpu, scene_of=None):
            def frame():
                spent = time.process_time()
                job = viewport_job(scene_of)
                longest = 0.0
                while not job.finished:
                    started = time.perf_counter()
                    job.step()
                    longest = max(longest, time.perf_counter() - started)
                job.combined_image()
                steps.append(longest)
                cpu.append(time.process_time() - spent)

            return frame

        steps, scene_cpu, view_cpu = [], [], []
        as_read = viewport_job()
        while not as_read.finished:  # its BVH built, as after the viewport's first frame
            as_read.step()
        scene_change, view_change = interleaved_times(
            viewport_frame(scene_cpu), viewport_frame(view_cpu, as_read), repeats=args.repeats
        )
        line("viewport full frame 960 x 540, scene change: read+BVH", scene_change, 0.05, scene_cpu)
        line("viewport full frame 960 x 540, view change: steps only", view_change, 0.05, view_cpu)
        line("  the longest step of either (one redraw)", steps, 0.05)

    empties = [obj for obj in scene.objects if obj.type == "EMPTY"]
    if "animation" in args.cases:
        for index, obj in enumerate(empties):
            obj.keyframe_insert("location", frame=1)
            obj.location.x += 0.02 * args.frames * (1 if index % 2 else -1)
            obj.keyframe_insert("location", frame=args.frames)
        scene.render.resolution_x, scene.render.resolution_y = 960, 540
        frames_module = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.frames")
        nothing_engine(bpy, frames_module.registered_passes)

        def animation(engine, persistent):
            def frames():
                scene.render.engine = engine
                # Persistent Data: Blender keeps the render depsgraph from frame to frame
                scene.render.use_persistent_data = persistent
                for frame in range(1, args.frames + 1):
                    scene.frame_set(frame)
                    bpy.ops.render.render()

            return wall_and_cpu(frames)

        for persistent in (False, True):
            label = "Persistent Data" if persistent else "default"
            # per engine: (wall, CPU) per frame of each run, the two engines in turn
            runs = {ENGINE: [], NOTHING: []}
            for _ in range(max(1, args.repeats // 2)):
                for engine, times in runs.items():
                    wall, cpu = animation(engine, persistent)()
                    times.append((wall / args.frames, cpu / args.frames))
            (ours_wall, ours_cpu), (nothing_wall, nothing_cpu) = (
                zip(*runs[engine], strict=True) for engine in (ENGINE, NOTHING)
            )
            line(f"animation, {args.frames} frames 960 x 540, {label}", ours_wall, 0.15, ours_cpu)
            line("  an engine rendering nothing (Blender's own)", nothing_wall, None, nothing_cpu)
            print(
                f"    ours beyond it: {(min(ours_wall) - min(nothing_wall)) * 1000:.1f} ms wall, "
                f"{(min(ours_cpu) - min(nothing_cpu)) * 1000:.1f} ms CPU a frame"
            )
        scene.render.use_persistent_data = False
        scene.render.engine = ENGINE

    for obj in empties:
        bpy.data.objects.remove(obj)
    if "cloud" in args.cases:
        points = rng.uniform(-10, 10, (args.points, 3))
        cycles_point_cloud(bpy, np, points, np.full(args.points, 0.02))
        scene.render.resolution_x, scene.render.resolution_y = args.size
        (cloud_times,) = interleaved_times(f12(bpy, ENGINE, 1), repeats=args.repeats)
        line(f"{args.points:,}-point cloud, 1 sample", cloud_times, 1.5)
        cloud_viewport(bpy, viewport, (960, 540), args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
