# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: ``cg_geometry.fit_line`` on 1,000,000 selected vertices, end to end.

    python bench/bench_line_fit.py [--vertices N] [--repeats R]

Installs the freshly built extension into a headless Blender, builds a mesh of N loose
vertices scattered around a line, selects them all in Edit Mode and times the operator
(bulk reads, fit, result object). Target: under 0.5 s for 1,000,000 vertices with the
residual edges off. Printed beside it, measured in the same run: the bare bulk reads
the operator cannot avoid (sync of the edit mesh, bulk reads of the position and
selection attributes) and the pure numpy fit, so the ratios show where the time goes.
"""

import argparse
import importlib
import sys

from benchlib import (
    EXTENSION_MODULE,
    bulk_reads,
    median_time,
    script_args,
    selected_cloud,
    start_blender_with_extension,
)

TARGET_SECONDS = 0.5


def line_points(np, count: int):
    """``count`` points near a line through the origin."""
    rng = np.random.default_rng(0)
    t = rng.uniform(-10, 10, (count, 1))
    return t * np.array([0.6, 0.64, 0.48]) + 0.05 * rng.normal(size=(count, 3))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(script_args())
    bpy = start_blender_with_extension()
    import numpy as np

    geometry = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry")

    n, repeats = args.vertices, args.repeats
    obj = selected_cloud(bpy, np, line_points(np, n))
    print(f"line fit, {n:,} selected vertices in Edit Mode, median of {repeats} runs")

    reads = median_time(lambda: bulk_reads(np, obj), repeats)
    points = bulk_reads(np, obj).astype(np.float64)
    core = median_time(lambda: geometry.fit_line_3d(points), repeats)
    rows = [
        ("baseline: sync + bulk reads", reads),
        ("baseline: core fit_line_3d", core),
    ]
    cases = [
        ("fit_line, Orthogonal 3D", {}),
        ("fit_line, Least squares y = ax + b (XY)", {"method": "LEAST_SQUARES"}),
        ("fit_line, Orthogonal 3D + residual edges", {"residual_edges": True}),
        (
            "fit_line, Least squares + residual edges",
            {"method": "LEAST_SQUARES", "residual_edges": True},
        ),
    ]
    for label, options in cases:
        result = bpy.ops.cg_geometry.fit_line(**options)
        assert result == {"FINISHED"}, result
        rows.append(
            (label, median_time(lambda o=options: bpy.ops.cg_geometry.fit_line(**o), repeats))
        )

    print(f"{'case':46s} {'seconds':>8s} {'target/time':>12s} {'time/baseline':>14s}")
    for label, seconds in rows:
        print(
            f"{label:46s} {seconds:8.3f} {TARGET_SECONDS / seconds:12.2f} "
            f"{seconds / (reads + core):14.2f}"
        )
    print(f"target {TARGET_SECONDS} s (residual edges off); target/time > 1 meets it.")
    print("time/baseline: time over (bulk reads + core fit) of the same run.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
