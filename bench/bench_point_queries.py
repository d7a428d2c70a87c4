# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: the nearest sphere surface of many points, against three baselines.

    python bench/bench_point_queries.py [--points N] [--spheres M] [--repeats R]
                                        [--bvhtree-points K] [--vertices V] [--empties E]

Random query points in a cube against random spheres in it (2^20 points, 100,000
spheres of radius 0.05 to 0.5 in a cube of side 100 by default), on one thread:

- ours: the native library's point query through the BVH of the spheres
  (``SphereBVH.closest``: signed distance, closest point, normal, index, inside count);
- Embree: Debian's Embree 3 ``rtcPointQuery`` with a sphere callback
  (``bench/embree_shim.c``: the spheres as user geometry, the query ball shrunk to the
  best distance found), float32;
- cKDTree: scipy's ``cKDTree`` over the centres, the nearest centre with the radius
  subtracted (the obvious Python answer; exact only for equal radii, so it is wrong for
  some points here, and the table says for how many);
- BVHTree: Blender's ``mathutils.bvhtree.BVHTree.find_nearest`` on the spheres
  tessellated (UV spheres of 8 x 4, 48 triangles each), one Python call per point, on
  ``K`` of the points (its per-point time is scaled to N).

Times are the best of the repeats in CPU time of the one thread (``time.process_time``:
another job on a shared machine does not count), interleaved; the builds are timed
apart. Then, end to end in Blender: ``cg_geometry.closest_points_from_mesh`` on a grid
of ``V`` vertices (1,000,000) under ``E`` sphere Empties (1,000), on every core, wall time
(target: at most 1 s), and the core's ``closest_points`` alone on the same points.
"""

import argparse
import ctypes
import importlib
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bench_mesh_rays import add_spheres, grid_object
from bench_rays import embree_library
from benchlib import EXTENSION_MODULE, interleaved_times, script_args, start_blender_with_extension

TARGETS = {"Embree rtcPointQuery": 1.0, "cKDTree + radius": 3.0, "BVHTree.find_nearest": 20.0}
OPERATOR_TARGET = 1.0


def cpu_times(*functions, repeats: int) -> list[list[float]]:
    """CPU times of the calling thread of each of ``functions``, interleaved."""
    times = [[] for _ in functions]
    for _ in range(repeats):
        for function, samples in zip(functions, times, strict=True):
            start = time.process_time()
            function()
            samples.append(time.process_time() - start)
    return times


def scene(np, points: int, spheres: int):
    rng = np.random.default_rng(2026)
    centers = rng.uniform(0.0, 100.0, (spheres, 3))
    radii = rng.uniform(0.05, 0.5, spheres)
    return centers, radii, rng.uniform(0.0, 100.0, (points, 3))


def embree_runner(np, shim, centers, radii, points):
    """A closure running Embree's point query on every point, and its build time."""
    shim.shim_build_points.restype = ctypes.c_void_p
    shim.shim_build_points.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_uint]
    shim.shim_closest.argtypes = (
        [ctypes.c_void_p] * 3 + [ctypes.c_size_t] + [ctypes.c_void_p] * 2 + [ctypes.c_uint]
    )
    spheres = np.ascontiguousarray(np.column_stack((centers, radii)), dtype=np.float32)
    query = np.ascontiguousarray(points, dtype=np.float32)
    distance = np.empty(len(points), dtype=np.float32)
    index = np.empty(len(points), dtype=np.int32)
    start = time.perf_counter()
    built = shim.shim_build_points(spheres.ctypes.data, len(radii), 1)
    build = time.perf_counter() - start

    def run():
        shim.shim_closest(
            built, spheres.ctypes.data, query.ctypes.data, len(query),
            distance.ctypes.data, index.ctypes.data, 1,
        )  # fmt: skip

    return run, build, (distance, index), lambda: shim.shim_release(built)


def tessellated_tree(bpy, np, centers, radii):
    """Blender's BVHTree over UV spheres of 8 segments and 4 rings (triangles)."""
    from mathutils.bvhtree import BVHTree

    segments, rings = 8, 4
    theta = np.pi * np.arange(1, rings) / rings
    phi = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack(
        [np.outer(np.sin(theta), np.cos(phi)), np.outer(np.sin(theta), np.sin(phi)),
         np.outer(np.cos(theta), np.ones(segments))], axis=-1,
    ).reshape(-1, 3)  # fmt: skip
    unit = np.concatenate([[[0, 0, 1]], ring, [[0, 0, -1]]])
    last = len(unit) - 1
    triangles = []
    for s in range(segments):
        t = (s + 1) % segments
        triangles.append((0, 1 + s, 1 + t))
        triangles.append((last, 1 + (rings - 2) * segments + t, 1 + (rings - 2) * segments + s))
        for r in range(rings - 2):
            a, b = 1 + r * segments + s, 1 + r * segments + t
            triangles += [(a, a + segments, b + segments), (a, b + segments, b)]
    triangles = np.array(triangles)
    vertices = (centers[:, None, :] + radii[:, None, None] * unit[None]).reshape(-1, 3)
    faces = (triangles[None] + len(unit) * np.arange(len(radii))[:, None, None]).reshape(-1, 3)
    mesh = bpy.data.meshes.new("Tessellated")
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.astype(np.float32).ravel())
    mesh.loops.add(faces.size)
    mesh.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, faces.size, 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    bm = importlib.import_module("bmesh").new()
    bm.from_mesh(mesh)
    start = time.perf_counter()
    tree = BVHTree.FromBMesh(bm)
    build = time.perf_counter() - start
    bm.free()
    bpy.data.meshes.remove(mesh)
    return tree, build, len(faces)


def print_row(label, samples, scale, ours, target=None, note=""):
    best = min(samples) * scale
    ratio = best / ours
    aim = f"   ours {ratio:6.1f}x faster (target >= {target:g}x)" if target else ""
    print(
        f"  {label:<30s} {best:8.3f} s (median {statistics.median(samples) * scale:7.3f}){aim}{note}"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1 << 20)
    parser.add_argument("--spheres", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--bvhtree-points", type=int, default=1 << 13)
    parser.add_argument("--vertices", type=int, default=1_000_000)
    parser.add_argument("--empties", type=int, default=1_000)
    args = parser.parse_args(script_args(argv))
    bpy = start_blender_with_extension()
    import numpy as np
    from scipy.spatial import cKDTree

    native = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry.native")
    geometry = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry")
    centers, radii, points = scene(np, args.points, args.spheres)
    print(
        f"Nearest sphere surface: {args.points:,} random points, {args.spheres:,} spheres "
        f"(radius 0.05-0.5, cube of side 100), one thread, CPU time"
    )

    start = time.perf_counter()
    bvh = native.SphereBVH(centers, radii)
    builds = {"ours": time.perf_counter() - start}
    ours_result = {}

    def ours():
        ours_result["value"] = bvh.closest(points, threads=1)

    start = time.perf_counter()
    kdtree = cKDTree(centers)
    builds["cKDTree + radius"] = time.perf_counter() - start
    kd_result = {}

    def kd():
        gap, nearest = kdtree.query(points, k=1, workers=1)
        kd_result["value"] = (gap - radii[nearest], nearest)

    runners = [ours, kd]
    labels = ["ours", "cKDTree + radius"]
    shim, reason = embree_library(Path(tempfile.mkdtemp(prefix="cg_point_bench_")))
    release = None
    if shim is not None:
        embree, builds["Embree rtcPointQuery"], embree_out, release = embree_runner(
            np, shim, centers, radii, points
        )
        runners.append(embree)
        labels.append("Embree rtcPointQuery")
    times = dict(zip(labels, cpu_times(*runners, repeats=args.repeats), strict=True))

    tree, builds["BVHTree.find_nearest"], triangles = tessellated_tree(bpy, np, centers, radii)
    sample = [tuple(p) for p in points[: args.bvhtree_points]]

    def bvhtree():
        for p in sample:
            tree.find_nearest(p)

    times["BVHTree.find_nearest"] = cpu_times(bvhtree, repeats=args.repeats)[0]
    scale = dict.fromkeys(times, 1.0)
    scale["BVHTree.find_nearest"] = args.points / len(sample)

    best_ours = min(times["ours"])
    distance, _, _, index, _ = ours_result["value"]
    print_row("ours (native BVH)", times["ours"], 1.0, best_ours)
    wrong = np.count_nonzero(kd_result["value"][1] != index)
    print_row(
        "cKDTree + radius", times["cKDTree + radius"], 1.0, best_ours,
        TARGETS["cKDTree + radius"], f"   wrong nearest for {wrong:,} points",
    )  # fmt: skip
    if shim is None:
        print(f"  Embree rtcPointQuery: skipped ({reason})")
    else:
        agree = np.count_nonzero(embree_out[1] == index)
        print_row(
            "Embree rtcPointQuery", times["Embree rtcPointQuery"], 1.0, best_ours,
            TARGETS["Embree rtcPointQuery"], f"   same nearest for {agree / len(index):.4%}",
        )  # fmt: skip
        release()
    print_row(
        f"BVHTree.find_nearest x{scale['BVHTree.find_nearest']:.0f}", times["BVHTree.find_nearest"],
        scale["BVHTree.find_nearest"], best_ours, TARGETS["BVHTree.find_nearest"],
        f"   ({len(sample):,} points, {triangles:,} triangles)",
    )  # fmt: skip
    print("  builds: " + ", ".join(f"{name} {seconds:.3f} s" for name, seconds in builds.items()))
    print(f"  mean |distance| {np.abs(distance).mean():.4f}")
    bvh.close()

    bpy.ops.wm.read_homefile(use_empty=True)
    obj = grid_object(bpy, np, args.vertices)
    add_spheres(bpy, np, args.empties)
    count = len(obj.data.vertices)
    print(
        f"closest_points_from_mesh: {count:,} vertices, {args.empties:,} sphere Empties, wall time"
    )
    scene_surfaces = importlib.import_module(f"{EXTENSION_MODULE}.addon.scene.surfaces")

    def operator():
        assert bpy.ops.cg_geometry.closest_points_from_mesh() == {"FINISHED"}

    positions = np.empty(count * 3, dtype=np.float32)
    obj.data.vertices.foreach_get("co", positions)
    world = positions.reshape(-1, 3).astype(np.float64)
    surfaces, _ = scene_surfaces.scene_surfaces(bpy.context)

    def core_only():
        geometry.closest_points(world, surfaces)

    wall = interleaved_times(operator, core_only, repeats=args.repeats)
    for label, samples, target in (
        ("operator, end to end", wall[0], OPERATOR_TARGET),
        ("closest_points alone", wall[1], None),
    ):
        best = min(samples)
        aim = f"   target/best = {target / best:5.2f}" if target else ""
        print(f"  {label:<30s} {best:8.3f} s (median {statistics.median(samples):7.3f}){aim}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
