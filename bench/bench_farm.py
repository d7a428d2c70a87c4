# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: the farm (cg_farm) on local clusters of 1 and 2 workers of one thread.

    python bench/bench_farm.py [--frames 48] [--spheres 1000] [--size 960 540]
                               [--rays 2^24] [--ray-spheres 100000] [--ray-chunk 2^20]
                               [--skip-frames] [--skip-rays]

Frames: an animated scene of ``--spheres`` sphere Empties at ``--size``
(``tests/farm/animated_scene.py``), ``--frames`` frames rendered (the render engine CG
Analytic with the scene's default settings, PNG) by a local cluster of 1 worker and of
2 workers, each of 1 thread, and by one process of 1 thread rendering them in a loop
(the baseline: Blender and the extension ready, the .blend opened in the loop, no
farm). Printed: the time from the first task
submitted to the last frame written (the cluster and each worker's Blender started
before, by a first frame into another folder), the speed-up of 2 workers over 1 (target >= 1.7x),
the farm's overhead per frame (1 worker's time per frame over the loop's, less 1:
scheduling, transfer, PNG files and manifest; target <= 10 %; with tasks of 1 frame, the
default, and of 4), and a run of 2 workers
in which one worker is killed (SIGKILL) when half the frames are written, against the
undisturbed run (target <= 1.6x).

Rays: ``--rays`` incoherent rays (origins in the box of ``--ray-spheres`` random
spheres, directions uniform) from memory-mapped ``.npy`` files, nearest hits in chunks
of ``--ray-chunk`` into ``.npy`` files, on 1 and 2 workers of 1 thread, against one
``RayScene.intersect`` call on every ray with 1 thread in this process (the plain
call: the scene built, the rays read from the same files). Targets: 2 workers >= 1.8x
one; one worker within 10 % of the plain call. The targets are stated for 2^26 rays
(``--rays 2^26``: 3.2 GB of ray files, 4.8 GB of outputs per run, and the plain call
holds all 4.8 GB of results in memory at once); ``make bench`` casts 2^24, which a
shared 2-core machine with 24 GB runs in minutes.

Two clocks: wall time, and the CPU time of this process and every process under it
(scheduler, nannies, workers, their Blender children; psutil), which other jobs on a
shared machine disturb far less. The overheads are given on both, the speed-ups on wall
time (they are what a second worker buys). The machine is shared: compare the ratios of
one run. Every output is checked against the baseline, bit for bit.
"""

import argparse
import io
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np
from benchlib import ROOT, extension

from cg_farm import connect, prepare_cast, prepare_frames, run_cast, run_frames
from cg_farm.scene_file import build_ray_scene

SCENE_SCRIPT = ROOT / "tests" / "farm" / "animated_scene.py"
# The baseline loop, in a process of its own (python -c): one thread, Blender and the
# extension ready (a worker's are, before its first task), the .blend opened in the loop.
LOOP = """
import sys, time, os
from cg_farm import blender
zip_path, blend, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
blender.use_threads(1)
blender.install_extension(zip_path)
settings = {"renderer": "engine", "render_pass": None}
start, cpu = time.perf_counter(), time.process_time()  # the file is opened, as a farm's
frames = blender.render_frames(blend, blend, list(range(1, count + 1)), settings)
print(time.perf_counter() - start, time.process_time() - cpu)
import pickle
open(sys.argv[4], "wb").write(pickle.dumps(frames))
"""


def power_of_two(text: str) -> int:
    return 1 << int(text[2:]) if text.startswith("2^") else int(text)


def tree_cpu_seconds() -> float:
    """CPU seconds of this process and every live process under it."""
    import psutil

    total = 0.0
    me = psutil.Process()
    for process in [me, *me.children(recursive=True)]:
        try:
            times = process.cpu_times()
        except psutil.NoSuchProcess:
            continue
        total += times.user + times.system
    return total


class Clocks:
    """Wall and process-tree CPU seconds of a ``with`` block."""

    def __enter__(self):
        self.wall, self.cpu = time.perf_counter(), tree_cpu_seconds()
        return self

    def __exit__(self, *exc_info):
        self.wall, self.cpu = time.perf_counter() - self.wall, tree_cpu_seconds() - self.cpu


def frame_files(folder: pathlib.Path) -> dict[int, bytes]:
    return {int(p.stem[6:]): p.read_bytes() for p in folder.glob("frame_*.png")}


def farm_frames(workers: int, zip_path, blend, frames, output, kill_at=None, chunk=1):
    """The :class:`Clocks` of the frames on ``workers`` workers of 1 thread, and the
    retried tasks; with ``kill_at``, one worker is killed after that many frames. Not
    timed: the cluster's start and each worker's Blender (a first frame rendered into
    another folder starts them), which a farm pays once, not per frame."""
    with connect(workers=workers) as client:
        client.wait_for_workers(workers, timeout=120)
        warm_up = prepare_frames(blend, output.with_name(output.name + "_start"), zip_path)
        run_frames(client, warm_up, frames[:1], progress_stream=io.StringIO())
        pids = client.run(os.getpid)
        written = []

        def maybe_kill(done):
            written.extend(done)
            if kill_at is not None and len(written) >= kill_at and pids:
                address = sorted(pids)[0]
                os.kill(pids.pop(address), signal.SIGKILL)
                pids.clear()

        job = prepare_frames(blend, output, zip_path, chunk=chunk)
        with Clocks() as clocks:
            summary = run_frames(
                client, job, frames, on_chunk_done=maybe_kill, progress_stream=io.StringIO()
            )
    return clocks, summary.retried


def bench_frames(args, work: pathlib.Path, zip_path: pathlib.Path) -> None:
    width, height = args.size
    blend = work / "frames.blend"
    subprocess.run(
        [sys.executable, SCENE_SCRIPT, blend, "--spheres", str(args.spheres), "--size", str(width), str(height), "--frames", str(args.frames)],
        check=True, capture_output=True,
    )  # fmt: skip
    frames = list(range(1, args.frames + 1))
    loop_output = work / "loop.pickle"
    completed = subprocess.run(
        [sys.executable, "-c", LOOP, str(zip_path), str(blend), str(args.frames), str(loop_output)],
        check=True, capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    loop_wall, loop_cpu = map(float, completed.stdout.strip().splitlines()[-1].split())
    import pickle

    reference = {frame: data for frame, _, data in pickle.loads(loop_output.read_bytes())}
    count = args.frames
    print(f"  {'run':24s} {'wall':>8s} {'ms/frame':>9s} {'CPU':>8s} {'ms/frame':>9s}")
    print(
        f"  {'one process, a loop':24s} {loop_wall:7.2f}s {loop_wall / count * 1e3:9.1f} {loop_cpu:7.2f}s {loop_cpu / count * 1e3:9.1f}"
    )
    runs = {}
    for name, workers, kill_at, chunk in (
        ("1 worker", 1, None, 1),
        ("1 worker, chunks of 4", 1, None, 4),
        ("2 workers", 2, None, 1),
        ("2 workers, one killed", 2, count // 2, 1),
    ):
        output = work / name.replace(" ", "_").replace(",", "")
        clocks, retried = farm_frames(workers, zip_path, blend, frames, output, kill_at, chunk)
        runs[name] = clocks
        same = frame_files(output) == reference
        print(
            f"  {name:24s} {clocks.wall:7.2f}s {clocks.wall / count * 1e3:9.1f} {clocks.cpu:7.2f}s"
            f" {clocks.cpu / count * 1e3:9.1f}  retried {retried}, frames equal to the loop: {same}"
        )
    one, two = runs["1 worker"], runs["2 workers"]
    print(f"  2 workers / 1 worker (wall): {one.wall / two.wall:.2f}x (target >= 1.7x)")
    for name in ("1 worker", "1 worker, chunks of 4"):
        print(
            f"  farm overhead per frame, {name} vs the loop:"
            f" {(runs[name].wall / loop_wall - 1) * 100:+.1f} % wall,"
            f" {(runs[name].cpu / loop_cpu - 1) * 100:+.1f} % CPU (target <= 10 %)"
        )
    killed = runs["2 workers, one killed"].wall / two.wall
    print(f"  one worker killed / undisturbed (wall): {killed:.2f}x (target <= 1.6x)")


def bench_rays(args, work: pathlib.Path) -> None:
    random = np.random.default_rng(26)
    scene = {
        "sphere_centers": random.uniform(-50, 50, (args.ray_spheres, 3)),
        "sphere_radii": random.uniform(0.05, 0.5, args.ray_spheres),
    }
    rays = work / "rays"
    rays.mkdir()
    for name, values in (
        ("origins", lambda n: random.uniform(-50, 50, (n, 3))),
        ("directions", lambda n: random.normal(size=(n, 3))),
    ):
        array = np.lib.format.open_memmap(rays / f"{name}.npy", "w+", np.float64, (args.rays, 3))
        for start in range(0, args.rays, 1 << 22):
            stop = min(start + (1 << 22), args.rays)
            array[start:stop] = values(stop - start)
        array.flush()
        del array
    origins, directions = (
        np.load(rays / f"{name}.npy", mmap_mode="r") for name in ("origins", "directions")
    )
    with Clocks() as plain_clocks:
        plain = build_ray_scene(scene).intersect(origins, directions, threads=1)
    rate = args.rays / plain_clocks.wall / 1e6
    print(
        f"  {'one call in this process':24s} {plain_clocks.wall:7.2f}s wall {plain_clocks.cpu:7.2f}s CPU  {rate:6.2f} M rays/s"
    )
    runs = {}
    for workers in (1, 2):
        output = work / f"out_{workers}"
        with connect(workers=workers) as client:
            client.wait_for_workers(workers, timeout=120)
            job = prepare_cast(scene, rays, output, chunk=args.ray_chunk)
            with Clocks() as clocks:
                run_cast(client, job, progress_stream=io.StringIO())
        same = all(
            np.load(output / f"{name}.npy", mmap_mode="r").tobytes()
            == np.ascontiguousarray(getattr(plain, name)).tobytes()
            for name in ("t", "index", "group", "point", "normal")
        )
        runs[workers] = clocks
        rate = args.rays / clocks.wall / 1e6
        print(
            f"  {f'{workers} worker(s)':24s} {clocks.wall:7.2f}s wall {clocks.cpu:7.2f}s CPU  {rate:6.2f} M rays/s"
            f"  equal to the call: {same}"
        )
    print(f"  2 workers / 1 worker (wall): {runs[1].wall / runs[2].wall:.2f}x (target >= 1.8x)")
    print(
        f"  1 worker / the plain call: {runs[1].wall / plain_clocks.wall:.2f}x wall,"
        f" {runs[1].cpu / plain_clocks.cpu:.2f}x CPU (target <= 1.10x)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=48)
    parser.add_argument("--spheres", type=int, default=1000)
    parser.add_argument("--size", type=int, nargs=2, default=(960, 540))
    parser.add_argument("--rays", type=power_of_two, default=1 << 24)
    parser.add_argument("--ray-spheres", type=int, default=100_000)
    parser.add_argument("--ray-chunk", type=power_of_two, default=1 << 20)
    parser.add_argument("--skip-frames", action="store_true")
    parser.add_argument("--skip-rays", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="cg_farm_bench_") as folder:
        work = pathlib.Path(folder)
        if not args.skip_frames:
            zip_path = extension.build(work / "dist")
            print(
                f"== frames: {args.frames} frames, {args.spheres} spheres, {args.size[0]}x{args.size[1]}"
            )
            bench_frames(args, work, zip_path)
        if not args.skip_rays:
            print(
                f"== rays: {args.rays:,} incoherent rays, {args.ray_spheres:,} spheres, chunks of {args.ray_chunk:,}"
            )
            bench_rays(args, work)


if __name__ == "__main__":
    main()
