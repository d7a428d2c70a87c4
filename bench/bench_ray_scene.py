# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: a RayScene built once against the one-shot functions, batch after batch.

    python bench/bench_ray_scene.py [--spheres M] [--batch B] [--batches K] [--repeats R]

Pure core, no Blender: K batches of B incoherent rays (random origins and directions in
the box of M random spheres) cast one after another, as a script casting a million rays
in batches does, on each backend, one thread: through one :class:`RayScene` (its build
timed apart: validation, read-only copies, the BVH on native or the uniform grid on
numpy) and through the one-shot ``intersect_rays_spheres`` and ``occluded_rays_spheres``
(which build what they need per call), the same rays. Printed: the best of R runs of all
K batches (process time, so other jobs on the machine count less), and the ratio
one-shot / scene (above 1: the scene is faster); and the scene's ``nbytes``.
"""

import argparse
import sys
import time

import numpy as np
from benchlib import ROOT  # noqa: F401  (puts the repository on sys.path)

from addon.geometry import RayScene, intersect_rays_spheres, native, set_backend
from addon.geometry.queries import occluded_rays_spheres


def best(function, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        samples.append(time.process_time() - start)
    return min(samples)


def measure(name: str, centers, radii, batches, repeats: int) -> None:
    """Print the build, and each query through the scene and one-shot, on ``name``."""
    scenes = []
    build = best(lambda: scenes.append(RayScene.from_spheres(centers, radii)), repeats)
    scene = scenes[-1]
    print(f"  {name:<6s} build {build * 1000:8.1f} ms, {scene.nbytes:,} bytes")
    rows = {
        "nearest": (
            lambda o, d: scene.intersect(o, d, threads=1),
            lambda o, d: intersect_rays_spheres(o, d, centers, radii, threads=1),
        ),
        "occluded": (
            lambda o, d: scene.occluded(o, d, threads=1),
            lambda o, d: occluded_rays_spheres(o, d, centers, radii, threads=1),
        ),
    }
    for query, (built, one_shot) in rows.items():
        times = [
            best(lambda f=f: [f(o, d) for o, d in batches], repeats) for f in (built, one_shot)
        ]
        print(
            f"  {name:<6s} {query:<8s} scene {times[0] * 1000:8.1f} ms, one-shot "
            f"{times[1] * 1000:8.1f} ms, one-shot/scene = {times[1] / times[0]:5.2f}"
        )
    for each in scenes:
        each.close()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spheres", type=int, default=100_000)
    parser.add_argument("--batch", type=int, default=1 << 16)
    parser.add_argument("--batches", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(1)
    side = 10.0 * (args.spheres / 1000) ** (1 / 3)  # the density of bench_rays' 1,000
    centers = rng.uniform(-side, side, (args.spheres, 3))
    radii = rng.uniform(0.1, 0.6, args.spheres)
    batches = [
        (rng.uniform(-side, side, (args.batch, 3)), rng.normal(size=(args.batch, 3)))
        for _ in range(args.batches)
    ]
    print(
        f"{args.batches} batches of {args.batch:,} incoherent rays, {args.spheres:,} spheres, "
        "1 thread, process time"
    )
    for name in ["numpy"] + (["native"] if native.load() is not None else []):
        previous = set_backend(name)
        try:
            measure(name, centers, radii, batches, args.repeats)
        finally:
            set_backend(previous)
    return 0


if __name__ == "__main__":
    sys.exit(main())
