# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: ``cg_geometry.fit_plane``, ``fit_circle`` and ``fit_sphere`` on 1,000,000
selected vertices, end to end, plain and robust.

    python bench/bench_fit.py [--vertices N] [--repeats R]

Installs the freshly built extension into a headless Blender, builds a mesh of N loose
vertices (near a plane, a circle or a sphere; for the robust cases 30 % of them are
replaced by outliers in the bounding box), selects them all in Edit Mode and times each
operator (bulk reads, fit, result object). Targets: 0.5 s per fit, 2 s robust. Printed
beside them, measured in the same run and interleaved with the operator: the bulk reads
the operator cannot avoid and the pure numpy fit, so the ratios show where the time goes.
"""

import argparse
import importlib
import statistics
import sys

from benchlib import (
    EXTENSION_MODULE,
    bulk_reads,
    interleaved_times,
    script_args,
    selected_cloud,
    start_blender_with_extension,
)

TARGETS = {False: 0.5, True: 2.0}
OUTLIERS = 0.3


def shape_points(np, shape: str, count: int):
    """``count`` points near a plane, a circle or a sphere, noise 1 % of the size."""
    rng = np.random.default_rng(0)
    if shape == "PLANE":
        points = np.column_stack((rng.uniform(-5, 5, (count, 2)), np.zeros(count)))
    elif shape == "CIRCLE":
        angles = rng.uniform(0, 2 * np.pi, count)
        points = 3.0 * np.column_stack((np.cos(angles), np.sin(angles), np.zeros(count)))
    else:
        directions = rng.normal(size=(count, 3))
        points = 3.0 * directions / np.linalg.norm(directions, axis=1)[:, np.newaxis]
    return points + 0.03 * rng.normal(size=(count, 3))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(script_args())
    bpy = start_blender_with_extension()
    import numpy as np

    geometry = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry")
    fits = {
        "PLANE": geometry.fit_plane,
        "CIRCLE": geometry.fit_circle,
        "SPHERE": geometry.fit_sphere,
    }
    n, repeats = args.vertices, args.repeats
    print(f"shape fits, {n:,} selected vertices in Edit Mode, median of {repeats} runs")
    print(f"{'case':28s} {'seconds':>8s} {'target/time':>12s} {'reads':>7s} {'core':>7s}")
    for robust in (False, True):
        for shape, core_fit in fits.items():
            points = shape_points(np, shape, n)
            if robust:
                rng = np.random.default_rng(1)
                count = int(OUTLIERS * n)
                low, high = points.min(axis=0), points.max(axis=0)
                points[:count] = rng.uniform(low - 1, high + 1, (count, 3))
            obj = selected_cloud(bpy, np, points, rotation=(0.3, -0.4, 0.5))
            operator = getattr(bpy.ops.cg_geometry, f"fit_{shape.lower()}")
            assert operator(robust=robust) == {"FINISHED"}
            world = bulk_reads(np, obj).astype(np.float64)
            times = interleaved_times(
                lambda op=operator, r=robust: op(robust=r),
                lambda o=obj: bulk_reads(np, o),
                lambda f=core_fit, w=world, r=robust: f(w, robust=r),
                repeats=repeats,
            )
            seconds, reads, core = (statistics.median(t) for t in times)
            label = f"fit_{shape.lower()}" + (" robust, 30 % outliers" if robust else "")
            target = TARGETS[robust]
            print(f"{label:28s} {seconds:8.3f} {target / seconds:12.2f} {reads:7.3f} {core:7.3f}")
            if shape == "PLANE" and not robust:  # the line fit, whose speed is documented
                line = statistics.median(
                    interleaved_times(bpy.ops.cg_geometry.fit_line, repeats=repeats)[0]
                )
                print(f"{'fit_line (reference)':28s} {line:8.3f} {0.5 / line:12.2f}")
    print("targets 0.5 s per fit, 2 s robust; target/time > 1 meets it.")
    print(
        "reads: sync + bulk reads of position and selection; core: the numpy fit of the same points."
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
