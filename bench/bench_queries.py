# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: occlusion (any hit) against nearest hit, on both backends, same rays.

    python bench/bench_queries.py [--rays N] [--spheres M] [--repeats R]

Pure core, no Blender: N incoherent rays (random origins and directions in the box of
M random spheres, the scene of ``bench_rays.py``) through ``occluded_rays_spheres`` and
``intersect_rays_spheres`` on the numpy and the native backend (all cores), and
``all_hits_rays_spheres`` on a 64th of the rays: numpy (every pair, the baseline) and
native (count then fill, through the BVH), then natively on every ray. Occlusion stops
at the first hit found, so it should beat nearest hit: the ratio nearest / occluded is
printed per backend (above 1: occlusion is faster); for all hits, numpy / native.
"""

import argparse
import statistics
import sys
import time

import numpy as np
from benchlib import ROOT  # noqa: F401  (puts the repository on sys.path)

from addon.geometry import intersect_rays_spheres, native, set_backend
from addon.geometry.queries import all_hits_rays_spheres, occluded_rays_spheres


def best(function, repeats: int) -> tuple[float, float]:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return min(samples), statistics.median(samples)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rays", type=int, default=1 << 20)
    parser.add_argument("--spheres", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(1)
    centers = rng.uniform(-10, 10, (args.spheres, 3))
    radii = rng.uniform(0.1, 0.6, args.spheres)
    origins = rng.uniform(-10, 10, (args.rays, 3))
    directions = rng.normal(size=(args.rays, 3))
    backends = ["numpy"] + (["native"] if native.load() is not None else [])
    print(f"{args.rays:,} incoherent rays, {args.spheres:,} spheres")
    for name in backends:
        previous = set_backend(name)
        try:
            nearest = best(
                lambda: intersect_rays_spheres(origins, directions, centers, radii), args.repeats
            )
            occluded = best(
                lambda: occluded_rays_spheres(origins, directions, centers, radii), args.repeats
            )
        finally:
            set_backend(previous)
        print(
            f"  {name:<7s} nearest  {nearest[0] * 1000:9.1f} ms (median {nearest[1] * 1000:9.1f})"
        )
        print(
            f"  {name:<7s} occluded {occluded[0] * 1000:9.1f} ms (median {occluded[1] * 1000:9.1f})"
            f"   nearest/occluded = {nearest[0] / occluded[0]:5.2f}"
        )
    few = slice(0, max(1, args.rays // 64))
    every = {}
    for name, rays in [(name, few) for name in backends] + [("native", slice(None))] * (
        "native" in backends
    ):
        previous = set_backend(name)
        try:
            seconds = best(
                lambda rays=rays: all_hits_rays_spheres(
                    origins[rays], directions[rays], centers, radii
                ),
                args.repeats,
            )
        finally:
            set_backend(previous)
        count = len(origins[rays])
        every.setdefault(count, {})[name] = seconds[0]
        ratio = ""
        if name == "native" and "numpy" in every[count]:
            ratio = f"   numpy/native = {every[count]['numpy'] / seconds[0]:6.1f}"
        print(
            f"  {name:<7s} all hits of {count:,} rays {seconds[0] * 1000:9.1f} ms"
            f" (median {seconds[1] * 1000:9.1f}){ratio}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
