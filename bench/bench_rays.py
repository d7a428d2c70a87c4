# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Benchmark: rays against analytic spheres at scale, against Embree and Blender.

    python bench/bench_rays.py [--quick] [--no-render] [--repeats R] [--cpu-time]

Scenes: 1 sphere (centre 0, radius 8: it covers 45 % of the camera's pixels); 1,000
spheres (centres uniform in [-10, 10]³, radii uniform in [0.1, 0.6]); 100,000
point-cloud spheres (same box, radii uniform in [0.01, 0.06]: the density of hits of
the 1,000-sphere scene with 100 times the spheres); a 1,000,000-point cloud (same box,
radii uniform in [0.005, 0.03]). Rays: 1024 × 1024 pinhole camera rays (from
(0, -30, 0) towards the origin, 40° field of view, through ``addon.geometry.camera``),
and 2^20 incoherent rays (origins uniform in the box, directions uniform on the sphere).

Implementations, in the same run, at one thread and at all cores (``os.cpu_count()``):

- CG Geometry native: ``addon.geometry.intersect_rays_spheres`` on the native backend
  (float64, exact, bit-identical to numpy) with ``threads=1`` and ``threads=N``, end to
  end: validation, the BVH build inside the call, points and normals;
- ``RayScene``: the public scene (``RayScene.from_spheres``) built once (its build
  timed alone on the query's threads, beside Embree's ``rtcCommitScene``), then ``intersect`` (t, index,
  points, normals, owners; written with ``out=`` into the previous repeat's result, as
  Embree's rows reuse their hit arrays) and, on incoherent rays, ``occluded``, on each instruction
  set this CPU runs (``avx2``, the default, and ``baseline``, SSE2), 1 and N threads;
- the native kernel alone (``native.SphereBVH.nearest``, the structure built
  beforehand), as Embree's ``rtcIntersect1`` is timed, per instruction set; its build
  (on one thread and on all cores, the same tree) and bytes per sphere are measured
  alone;
- CG Geometry numpy: ``intersect_rays_spheres`` on the numpy backend (one thread);
- Embree native: Debian's Embree 3 (``libembree3-3``), ``RTC_GEOMETRY_TYPE_SPHERE_POINT``
  (float32) through ``rtcIntersect1`` and ``rtcOccluded1`` at 1 and N threads (device
  ``threads=N``, rays split over N threads) and ``rtcIntersect16`` at one thread, looped
  in C by ``bench/embree_shim.c`` (compiled here with gcc and called once through
  ctypes). Installed with apt-get when missing, else skipped with the reason;
- embreex: Embree 4 through the ``embreex`` package on the spheres tessellated as UV
  spheres (32 segments × 16 rings, 960 triangles each); scenes up to 1,000 spheres;
- Blender's ``mathutils.bvhtree.BVHTree.ray_cast`` on the same tessellation, one Python
  call per ray on a subset (rays/s extrapolated); scenes up to 1,000 spheres.

Exactness is measured against an independent truth on a random subset of rays: the
textbook quadratic in extended precision (``numpy.longdouble``, 64-bit mantissa) over
every sphere. Shown: hit/miss agreement and the largest |Δt| on rays both call hits.

Then ``cg_geometry.render_surfaces`` at 1920 × 1080 on 1,000 sphere Empties, end to end
(read the scene, cast, write the image), in a headless Blender with the extension
installed from a freshly built zip and the native library of ``native/build``.

Times are the best of the repeats (wall time; with ``--cpu-time`` the one-thread rows,
ours and Embree's, which run in the calling thread, are timed by that thread's CPU time,
which other jobs on a shared machine disturb much less). Nothing is asserted: the
script prints a table and the targets of issue 22 beside the measured values.
"""

import os

for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_variable] = "1"

import argparse  # noqa: E402
import ctypes  # noqa: E402
import importlib  # noqa: E402
import pathlib  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from benchlib import EXTENSION_MODULE, ROOT, start_blender_with_extension  # noqa: E402

from addon.geometry import (  # noqa: E402
    RayScene,
    camera,
    intersect_rays_spheres,
    native,
    set_backend,
)
from addon.geometry.native_library import library_candidates  # noqa: E402

CAMERA_POSITION = np.array([0.0, -30.0, 0.0])
UV_SEGMENTS, UV_RINGS = 32, 16
RENDER_SIZE = (1920, 1080)
CORES = os.cpu_count() or 1

NATIVE_1 = "CG Geometry native, 1 thread"
NATIVE_N = f"CG Geometry native, {CORES} threads"
NUMPY = "CG Geometry numpy, 1 thread"
EMBREE_1 = "Embree 3 rtcIntersect1, 1 thread"
EMBREE_N = f"Embree 3 rtcIntersect1, {CORES} threads"
EMBREE_16 = "Embree 3 rtcIntersect16, 1 thread"
EMBREE_OCCLUDED_1 = "Embree 3 rtcOccluded1, 1 thread"
EMBREE_OCCLUDED_N = f"Embree 3 rtcOccluded1, {CORES} threads"
EMBREEX = "embreex, UV-sphere triangles"
BVHTREE = "Blender BVHTree.ray_cast loop"
# The instruction sets measured side by side (those this CPU runs): the default first.
ISAS = [isa for isa in ("avx2", "baseline") if native.load() and isa in native.supported_isas()]


def scene_row(query: str, isa: str, threads: int) -> str:
    """The row of ``RayScene.<query>`` (intersect, occluded) on ``isa`` at ``threads``."""
    return f"RayScene.{query}, {isa}, {threads} thread{'s' if threads > 1 else ''}"


def kernel_row(isa: str, threads: int) -> str:
    return f"  native kernel alone, {isa}, {threads} thread{'s' if threads > 1 else ''}"


# The Embree row each of ours is the ratio against: the same query, as many threads.
def embree_row(name: str) -> str | None:
    many = not name.endswith(" 1 thread")
    if name.startswith("RayScene.occluded"):
        return EMBREE_OCCLUDED_N if many else EMBREE_OCCLUDED_1
    if name.startswith(("CG Geometry native", "RayScene.intersect", "  native kernel")):
        return EMBREE_N if many else EMBREE_1
    return None


# Issue 22 (the 8-wide AVX2 traversal): (scene, rays, query) -> minimum ratio Embree
# time / ours, one thread, through RayScene; "today" is the figure before it.
RATIO_TARGETS = {
    ("1,000 spheres", "incoherent", "intersect"): (1.3, "0.73×"),
    ("100,000 spheres", "incoherent", "intersect"): (1.0, "0.68×"),
    ("1,000,000 points", "incoherent", "intersect"): (1.0, "—"),
    ("1,000 spheres", "incoherent", "occluded"): (1.3, "—"),
    ("1 sphere", "camera", "intersect"): (6.6, "6.6× (kernel)"),
    ("1,000 spheres", "camera", "intersect"): (2.8, "2.8× (kernel)"),
    ("1,000,000 points", "camera", "intersect"): (1.2, "1.2× (kernel)"),
}
BUILD_TARGETS = {"100,000 spheres": 0.1, "1,000,000 points": 0.5}
MEMORY_TARGET = 64.0  # bytes per sphere beyond the input arrays
RENDER_TARGET = 0.2
SCALING_TARGET = 1.8  # two threads against one, incoherent rays
EXACT_T_TARGET = 1e-9


# --- scenes and rays ---------------------------------------------------------------------


def scenes(rng, quick: bool):
    point_count = 10_000 if quick else 100_000
    cloud_count = 100_000 if quick else 1_000_000
    return {
        "1 sphere": (np.zeros((1, 3)), np.array([8.0])),
        "1,000 spheres": (rng.uniform(-10, 10, (1000, 3)), rng.uniform(0.1, 0.6, 1000)),
        "100,000 spheres": (
            rng.uniform(-10, 10, (point_count, 3)),
            rng.uniform(0.01, 0.06, point_count),
        ),
        "1,000,000 points": (
            rng.uniform(-10, 10, (cloud_count, 3)),
            rng.uniform(0.005, 0.03, cloud_count),
        ),
    }


def look_at(position, target) -> np.ndarray:
    """A camera world matrix at ``position`` looking at ``target`` (Blender: -Z forward, +Y up)."""
    forward = np.subtract(target, position, dtype=float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1], matrix[:3, 2], matrix[:3, 3] = right, up, -forward, position
    return matrix


def ray_sets(rng, quick: bool):
    side = 256 if quick else 1024
    # 40° horizontal field of view: sensor 36 mm, lens 36 / (2 tan 20°).
    lens = 36.0 / (2.0 * np.tan(np.radians(20.0)))
    params = camera.CameraParameters(
        matrix=look_at(CAMERA_POSITION, [0.0, 0.0, 0.0]),
        resolution=(side, side),
        lens=lens,
        clip=(0.0, 1e9),
    )
    rays = camera.camera_rays(params)
    count = side * side
    directions = rng.normal(size=(count, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, np.newaxis]
    return {
        "camera": (rays.origins, rays.directions),
        "incoherent": (rng.uniform(-10, 10, (count, 3)), directions),
    }


# --- the independent truth --------------------------------------------------------------


def truth(origins, directions, centers, radii):
    """Nearest ``t >= 0`` per ray (inf on a miss): the textbook quadratic in long double.

    A float64 pre-filter with a wide margin picks the pairs near a hit; every root is
    then computed from the inputs in extended precision.
    """
    best = np.full(len(origins), np.inf, dtype=np.longdouble)
    block = max(1, (1 << 22) // len(centers))
    for start in range(0, len(origins), block):
        o, d = origins[start : start + block], directions[start : start + block]
        f = o[:, np.newaxis, :] - centers[np.newaxis]
        a = np.sum(d * d, axis=1)[:, np.newaxis]
        b = np.einsum("rsk,rk->rs", f, d)
        ff = np.einsum("rsk,rsk->rs", f, f)
        near = b * b - a * (ff - radii**2) >= -1e-6 * a * (ff + radii**2)
        rows, columns = np.nonzero(near)
        ol = o[rows].astype(np.longdouble)
        dl = d[rows].astype(np.longdouble)
        fl = ol - centers[columns].astype(np.longdouble)
        al = np.sum(dl * dl, axis=1)
        bl = np.sum(fl * dl, axis=1)
        cl = np.sum(fl * fl, axis=1) - radii[columns].astype(np.longdouble) ** 2
        disc = bl * bl - al * cl
        real = disc >= 0
        root = np.sqrt(np.where(real, disc, 0))
        t0, t1 = (-bl - root) / al, (-bl + root) / al
        t = np.where(real & (t0 >= 0), t0, np.where(real & (t1 >= 0), t1, np.inf))
        np.minimum.at(best, start + rows, t)
    return best


def exactness(t, reference):
    """``(agreement %, max |Δt|)`` of ``t`` against ``reference`` (both ``inf`` on a miss)."""
    hit, expected = np.isfinite(t), np.isfinite(reference)
    both = hit & expected
    delta = np.abs(t[both].astype(np.longdouble) - reference[both]) if both.any() else [0.0]
    return 100.0 * np.mean(hit == expected), float(np.max(delta))


# --- implementations -------------------------------------------------------------------


# The clock of the one-thread traversals (ours and Embree's run in the calling thread):
# wall time, or with --cpu-time that thread's CPU time, which other jobs on a shared
# machine disturb much less.
ONE_THREAD_CLOCK = {"clock": time.perf_counter}


def best_time(function, repeats: int, threads=None):
    """``(seconds, result)``: the best time of ``repeats`` calls and the last result; wall
    time, or the one-thread clock when ``threads`` is 1."""
    clock = ONE_THREAD_CLOCK["clock"] if threads == 1 else time.perf_counter
    best, result = np.inf, None
    for _ in range(repeats):
        start = clock()
        result = function()
        best = min(best, clock() - start)
    return best, result


def cg_geometry(origins, directions, centers, radii, repeats: int, backend: str, threads=1):
    set_backend(backend)
    seconds, hits = best_time(
        lambda: intersect_rays_spheres(origins, directions, centers, radii, threads=threads),
        repeats,
        threads,
    )
    return {"seconds": seconds, "t": hits.t}


def native_kernel(origins, directions, centers, radii, repeats: int, threads=1, isa=None):
    """The native kernel alone, as Embree is timed: rays prepared (float64, C order),
    the structure built beforehand (brute force for few spheres), ``t`` and ``index``."""
    previous = native.set_isa(isa) if isa else None
    o = np.ascontiguousarray(np.broadcast_to(origins, directions.shape))
    d = np.ascontiguousarray(directions)
    t_min, t_max = np.zeros(len(d)), np.full(len(d), np.inf)
    try:
        if len(radii) <= native.BRUTE_FORCE_SPHERES:
            seconds, (t, _) = best_time(
                lambda: native.nearest_sphere_hits(o, d, centers, radii, t_min, t_max, threads),
                repeats,
                threads,
            )
            return {"seconds": seconds, "t": t}
        build, bvh = best_time(lambda: native.SphereBVH(centers, radii, threads), repeats, threads)
        shared = origins.ndim == 1
        seconds, (t, _) = best_time(
            lambda: bvh.nearest(o, d, t_min, t_max, shared, threads), repeats, threads
        )
        bvh.close()
        return {"seconds": seconds, "build": build, "t": t}
    finally:
        if previous:
            native.set_isa(previous)


def ray_scene(origins, directions, centers, radii, repeats: int, query: str, isa: str, threads):
    """``RayScene.intersect`` (t, index, points, normals, owners) or ``RayScene.occluded``
    on ``isa``, the scene built beforehand (its build timed alone, as Embree's
    ``rtcCommitScene``); occluded rows give ``t`` 0 where occluded, inf elsewhere.

    ``intersect`` writes into the previous repeat's result (``out=``), as Embree's rows
    reuse their hit arrays: the first repeat allocates them."""
    previous = native.set_isa(isa)
    try:
        build, scene = best_time(
            lambda: RayScene.from_spheres(centers, radii, threads=threads), repeats, threads
        )
        held = {}

        def call():
            if query == "occluded":
                return scene.occluded(origins, directions, threads=threads)
            held["out"] = scene.intersect(origins, directions, threads=threads, out=held.get("out"))
            return held["out"]

        seconds, result = best_time(call, repeats, threads)
        scene.close()
    finally:
        native.set_isa(previous)
    t = result.t if query == "intersect" else np.where(result, 0.0, np.inf)
    return {"seconds": seconds, "build": build, "t": t, "occluded": query == "occluded"}


def native_structure(centers, radii, repeats: int):
    """The native BVH's build time on one thread and on every core, and bytes per sphere."""
    one, bvh = best_time(lambda: native.SphereBVH(centers, radii, 1), repeats, 1)
    bvh.close()
    every, bvh = best_time(lambda: native.SphereBVH(centers, radii, CORES), repeats, CORES)
    size = bvh.bytes / len(radii)
    bvh.close()
    return one, every, size


def embree_library(work: pathlib.Path):
    """The compiled shim, or ``(None, reason)``: installs Debian's Embree 3 when missing."""
    header = pathlib.Path("/usr/include/embree3/rtcore.h")
    if not header.exists():
        if shutil.which("apt-get") is None or os.geteuid() != 0:
            return None, "Embree 3 is not installed and apt-get is not available as root"
        policy = subprocess.run(
            ["apt-cache", "policy", "libembree3-3"], capture_output=True, text=True
        ).stdout
        if "Candidate: (none)" in policy or "Candidate" not in policy:
            subprocess.run(["apt-get", "update", "-qq"], capture_output=True)
        install = subprocess.run(
            ["apt-get", "install", "-y", "-qq", "libembree3-3", "libembree-dev"],
            capture_output=True,
            text=True,
        )
        if install.returncode or not header.exists():
            return None, f"apt-get could not install Embree 3: {install.stderr.strip()[-200:]}"
    if shutil.which("gcc") is None:
        return None, "gcc is not available to compile bench/embree_shim.c"
    library = work / "libembree_shim.so"
    source = str(ROOT / "bench" / "embree_shim.c")
    command = [
        "gcc",
        "-O2",
        "-shared",
        "-fPIC",
        source,
        "-lembree3",
        "-lpthread",
        "-o",
        str(library),
    ]
    compiled = subprocess.run(command, capture_output=True, text=True)
    if compiled.returncode:
        return None, f"gcc failed: {compiled.stderr.strip()[-200:]}"
    shim = ctypes.CDLL(str(library))
    shim.shim_build.restype = ctypes.c_void_p
    shim.shim_build.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_uint]
    shim.shim_intersect.argtypes = (
        [ctypes.c_void_p] * 3
        + [ctypes.c_size_t]
        + [ctypes.c_void_p] * 2
        + [ctypes.c_uint, ctypes.c_int]
    )
    shim.shim_occluded.argtypes = [ctypes.c_void_p] * 3 + [
        ctypes.c_size_t,
        ctypes.c_void_p,
        ctypes.c_uint,
    ]
    shim.shim_release.argtypes = [ctypes.c_void_p]
    # Create the devices now, so no build below pays for them.
    for threads in {1, CORES}:
        shim.shim_release(shim.shim_build(np.zeros(4, dtype=np.float32).ctypes.data, 1, threads))
    return shim, None


def embree_native(
    shim, origins, directions, centers, radii, repeats: int, threads=1, packet=1, occluded=False
):
    """Embree's build (``rtcCommitScene``, timed alone) and ``rtcIntersect1`` (packet 16:
    ``rtcIntersect16``) or, with ``occluded``, ``rtcOccluded1`` over the rays."""
    spheres = np.ascontiguousarray(np.column_stack((centers, radii)), dtype=np.float32)
    o = np.ascontiguousarray(np.broadcast_to(origins, directions.shape), dtype=np.float32)
    d = np.ascontiguousarray(directions, dtype=np.float32)
    t = np.empty(len(d), dtype=np.float32)
    index = np.empty(len(d), dtype=np.int32)
    hit = np.empty(len(d), dtype=np.uint8)
    builds = []
    for _ in range(repeats):
        start = time.perf_counter()
        scene = shim.shim_build(spheres.ctypes.data, len(radii), threads)
        builds.append(time.perf_counter() - start)
        if _ is not repeats - 1:
            shim.shim_release(scene)
    if occluded:
        seconds, _ = best_time(
            lambda: shim.shim_occluded(
                scene, o.ctypes.data, d.ctypes.data, len(d), hit.ctypes.data, threads
            ),
            repeats,
            threads,
        )
        shim.shim_release(scene)
        t = np.where(hit.astype(bool), 0.0, np.inf)
        return {"seconds": seconds, "build": min(builds), "t": t, "occluded": True}
    seconds, _ = best_time(
        lambda: shim.shim_intersect(
            scene,
            o.ctypes.data,
            d.ctypes.data,
            len(d),
            t.ctypes.data,
            index.ctypes.data,
            threads,
            packet,
        ),
        repeats,
        threads,
    )
    shim.shim_release(scene)
    return {"seconds": seconds, "build": min(builds), "t": t.astype(np.float64)}


def uv_sphere_triangles():
    """Unit UV sphere (vertices on the sphere): ``(V, 3)`` vertices and ``(F, 3)`` triangles."""
    theta = np.pi * np.arange(1, UV_RINGS) / UV_RINGS
    phi = 2.0 * np.pi * np.arange(UV_SEGMENTS) / UV_SEGMENTS
    ring = np.stack(
        (
            np.outer(np.sin(theta), np.cos(phi)).ravel(),
            np.outer(np.sin(theta), np.sin(phi)).ravel(),
            np.repeat(np.cos(theta), UV_SEGMENTS),
        ),
        axis=1,
    )
    vertices = np.vstack(([0.0, 0.0, 1.0], ring, [0.0, 0.0, -1.0]))
    top, bottom = 0, len(vertices) - 1
    segment = np.arange(UV_SEGMENTS)
    following = (segment + 1) % UV_SEGMENTS
    faces = [np.stack((np.full(UV_SEGMENTS, top), 1 + segment, 1 + following), axis=1)]
    for k in range(UV_RINGS - 2):
        a, b = 1 + k * UV_SEGMENTS + segment, 1 + k * UV_SEGMENTS + following
        c, d = a + UV_SEGMENTS, b + UV_SEGMENTS
        faces += [np.stack((a, c, d), axis=1), np.stack((a, d, b), axis=1)]
    last = 1 + (UV_RINGS - 2) * UV_SEGMENTS
    faces.append(np.stack((last + segment, np.full(UV_SEGMENTS, bottom), last + following), axis=1))
    return vertices, np.vstack(faces)


def tessellate(centers, radii):
    """All spheres as one triangle mesh: ``(vertices, triangles, triangles per sphere)``."""
    unit_vertices, unit_faces = uv_sphere_triangles()
    vertices = (centers[:, np.newaxis] + radii[:, np.newaxis, np.newaxis] * unit_vertices).reshape(
        -1, 3
    )
    faces = (
        unit_faces[np.newaxis] + len(unit_vertices) * np.arange(len(radii))[:, None, None]
    ).reshape(-1, 3)
    return vertices, faces, len(unit_faces)


def embreex_tessellated(mesh, origins, directions, repeats: int):
    from embreex import rtcore_scene
    from embreex.mesh_construction import TriangleMesh

    vertices, faces, _ = mesh
    o = np.ascontiguousarray(np.broadcast_to(origins, directions.shape), dtype=np.float32)
    d = np.ascontiguousarray(directions, dtype=np.float32)
    start = time.perf_counter()
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, vertices.astype(np.float32), faces.astype(np.int32))
    scene.run(o[:1], d[:1])  # commits the scene: the build
    build = time.perf_counter() - start
    seconds, result = best_time(lambda: scene.run(o, d, output=1), repeats)
    t = np.where(result["geomID"] >= 0, result["tfar"].astype(np.float64), np.inf)
    return {"seconds": seconds, "build": build, "t": t}


def blender_bvhtree(bpy, mesh, origins, directions, subset):
    from mathutils import Vector
    from mathutils.bvhtree import BVHTree

    vertices, faces, _ = mesh
    start = time.perf_counter()
    data = bpy.data.meshes.new("bench spheres")
    data.vertices.add(len(vertices))
    data.vertices.foreach_set("co", vertices.astype(np.float32).ravel())
    data.loops.add(faces.size)
    data.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
    data.polygons.add(len(faces))
    data.polygons.foreach_set("loop_start", np.arange(0, faces.size, 3, dtype=np.int32))
    data.update()
    obj = bpy.data.objects.new("bench spheres", data)
    bpy.context.scene.collection.objects.link(obj)
    tree = BVHTree.FromObject(obj, bpy.context.evaluated_depsgraph_get())
    build = time.perf_counter() - start
    o = np.broadcast_to(origins, directions.shape)[subset]
    d = directions[subset]
    lengths = np.linalg.norm(d, axis=1)
    rays = [
        (Vector(a), Vector(b))
        for a, b in zip(o.tolist(), (d / lengths[:, None]).tolist(), strict=True)
    ]
    start = time.perf_counter()
    results = [tree.ray_cast(a, b) for a, b in rays]
    seconds = (time.perf_counter() - start) * len(directions) / len(subset)
    t = np.array([np.inf if hit[3] is None else hit[3] for hit in results]) / lengths
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(data)
    return {"seconds": seconds, "build": build, "t": t}


# --- render_surfaces end to end ---------------------------------------------------------


def sphere_empties_scene(bpy, centers, radii):
    """An empty scene with a sphere Empty per sphere and the benchmark's camera; returns it."""
    from mathutils import Matrix

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    for index, (center, radius) in enumerate(zip(centers, radii, strict=True)):
        empty = bpy.data.objects.new(f"Sphere {index}", None)
        empty.empty_display_type = "SPHERE"
        empty.empty_display_size = float(radius)
        empty.location = center
        scene.collection.objects.link(empty)
    data = bpy.data.cameras.new("Camera")
    data.lens = 36.0 / (2.0 * np.tan(np.radians(20.0)))
    camera = bpy.data.objects.new("Camera", data)
    camera.matrix_world = Matrix(look_at(CAMERA_POSITION, [0.0, 0.0, 0.0]).tolist())
    scene.collection.objects.link(camera)
    scene.camera = camera
    return scene


def render_benchmark(bpy, centers, radii, repeats: int):
    scene = sphere_empties_scene(bpy, centers, radii)
    scene.render.resolution_x, scene.render.resolution_y = RENDER_SIZE
    scene.render.resolution_percentage = 100
    seconds, _ = best_time(
        lambda: bpy.ops.cg_geometry.render_surfaces(render_pass="LAMBERT"), repeats
    )
    installed = importlib.import_module(f"{EXTENSION_MODULE}.addon.geometry")
    return seconds, installed.backend_status()


# --- report -------------------------------------------------------------------------------


def implementations(
    shim, bpy, scene_name, ray_name, centers, radii, origins, directions, mesh, subset, repeats
):
    """Every implementation's result on one scene and ray set, in a fixed order."""
    results = {
        NATIVE_1: cg_geometry(origins, directions, centers, radii, repeats, "native", 1),
        NATIVE_N: cg_geometry(origins, directions, centers, radii, repeats, "native", CORES),
    }
    queries = ["intersect", "occluded"] if ray_name == "incoherent" else ["intersect"]
    for query in queries:
        for isa in ISAS:
            for threads in (1, CORES):
                results[scene_row(query, isa, threads)] = ray_scene(
                    origins, directions, centers, radii, repeats, query, isa, threads
                )
    for isa in ISAS:
        results[kernel_row(isa, 1)] = native_kernel(
            origins, directions, centers, radii, repeats, 1, isa
        )
    results[kernel_row(ISAS[0], CORES)] = native_kernel(
        origins, directions, centers, radii, repeats, CORES, ISAS[0]
    )
    if len(radii) <= 100_000:  # numpy on a million points takes minutes: left out
        results[NUMPY] = cg_geometry(origins, directions, centers, radii, 1, "numpy")
    set_backend("native")
    if shim is not None:
        results[EMBREE_1] = embree_native(shim, origins, directions, centers, radii, repeats)
        results[EMBREE_N] = embree_native(
            shim, origins, directions, centers, radii, repeats, threads=CORES
        )
        results[EMBREE_16] = embree_native(
            shim, origins, directions, centers, radii, repeats, packet=16
        )
        if "occluded" in queries:
            for threads, name in ((1, EMBREE_OCCLUDED_1), (CORES, EMBREE_OCCLUDED_N)):
                results[name] = embree_native(
                    shim, origins, directions, centers, radii, repeats, threads, occluded=True
                )
    if mesh is not None:
        results[EMBREEX] = embreex_tessellated(mesh, origins, directions, repeats)
        bvh_subset = subset[: 4096 if len(radii) == 1 else 2048]
        results[BVHTREE] = blender_bvhtree(bpy, mesh, origins, directions, bvh_subset)
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, for a smoke run")
    parser.add_argument("--no-render", action="store_true", help="skip render_surfaces")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--cpu-time",
        action="store_true",
        help="time the one-thread rows by the calling thread's CPU time (shared machines)",
    )
    args = parser.parse_args(argv)
    if args.cpu_time:
        ONE_THREAD_CLOCK["clock"] = time.thread_time
    if native.load() is None:
        print(f"The native library is not built ({native.load_error()}): run make native")
        return 1
    # The extension installed in Blender loads the library of this checkout.
    os.environ.setdefault("CG_GEOMETRY_NATIVE_LIB", str(library_candidates()[-1]))
    work = pathlib.Path(tempfile.mkdtemp(prefix="cg_bench_rays_"))
    bpy = start_blender_with_extension()
    shim, embree_reason = embree_library(work)
    rng = np.random.default_rng(20240607)
    all_scenes, all_rays = scenes(rng, args.quick), ray_sets(rng, args.quick)
    rows, measured, structures = [], {}, {}
    for scene_name, (centers, radii) in all_scenes.items():
        small = len(radii) <= 1000
        mesh = tessellate(centers, radii) if small else None
        structures[scene_name] = native_structure(centers, radii, args.repeats)
        for ray_name, (origins, directions) in all_rays.items():
            count = len(directions)
            subset = np.sort(rng.choice(count, 4096 if small else 1024, replace=False))
            reference = truth(
                np.broadcast_to(origins, directions.shape)[subset],
                directions[subset],
                centers,
                radii,
            )
            results = implementations(
                shim,
                bpy,
                scene_name,
                ray_name,
                centers,
                radii,
                origins,
                directions,
                mesh,
                subset,
                args.repeats,
            )
            for name, result in results.items():
                t = result["t"]
                sub = t[subset] if len(t) == count else t
                agreement, delta = exactness(sub, reference[: len(sub)])
                if result.get("occluded"):  # hit or miss only: no t to compare
                    delta = float("nan")
                measured[(scene_name, ray_name, name)] = dict(
                    result, agreement=agreement, delta=delta
                )
                rows.append((scene_name, ray_name, name, result, agreement, delta, len(sub)))
                print(f"  measured {scene_name} / {ray_name} / {name}", file=sys.stderr)
    print_table(rows, measured, embree_reason, len(all_rays["camera"][1]))
    render = None
    if not args.no_render:
        centers, radii = all_scenes["1,000 spheres"]
        render = render_benchmark(bpy, centers, radii, args.repeats)
    print_targets(measured, structures, render, all_scenes)
    return 0


def print_table(rows, measured, embree_reason, ray_count):
    print()
    print(f"Rays against analytic spheres: {ray_count:,} rays per set, {CORES} cores")
    if embree_reason:
        print(f"Embree native: skipped ({embree_reason}); no ratios.")
    header = (
        f"{'scene':<17} {'rays':<11} {'implementation':<40} {'build ms':>9} {'rays/s':>9} "
        f"{'× Embree':>9} {'agree %':>8} {'max |Δt|':>9} {'checked':>7}"
    )
    print(header)
    print("-" * len(header))
    for scene_name, ray_name, name, result, agreement, delta, checked in rows:
        theirs = embree_row(name)
        baseline = measured.get((scene_name, ray_name, theirs)) if theirs else None
        ratio = f"{baseline['seconds'] / result['seconds']:9.3f}" if baseline else f"{'':>9}"
        build = f"{result['build'] * 1e3:9.1f}" if "build" in result else f"{'':>9}"
        delta = f"{'—':>9}" if np.isnan(delta) else f"{delta:9.1e}"
        print(
            f"{scene_name:<17} {ray_name:<11} {name:<40} {build} "
            f"{ray_count / result['seconds']:9.3g} {ratio} {agreement:8.3f} {delta} {checked:7d}"
        )
    print(
        "(× Embree: against Embree's same query, rtcIntersect1 or rtcOccluded1, on as many"
        " threads; build ms: RayScene's build beside Embree's rtcCommitScene)"
    )


def ratio(measured, scene_name, ray_name, ours, theirs):
    mine, other = (
        measured.get((scene_name, ray_name, ours)),
        measured.get((scene_name, ray_name, theirs)),
    )
    return other["seconds"] / mine["seconds"] if mine and other else None


def shown(value, unit="×"):
    return "n/a" if value is None else f"{value:.2f}{unit}"


def print_targets(measured, structures, render, all_scenes):
    print()
    print("Targets of issue 22 (ratio = Embree time / ours, same run, one thread unless said):")
    print(
        "  RayScene: the public scene built once, its query timed (intersect: t, index,"
        " points, normals, owners); kernel: the traversal alone, as rtcIntersect1 is timed;"
        f" {CORES} threads against Embree on {CORES} threads"
    )
    columns = [(scene_row, isa, 1) for isa in ISAS] + [(scene_row, ISAS[0], CORES)]
    heads = [f"{isa}, {threads}" for _, isa, threads in columns]
    print(
        f"  {'case':<46} {'today':>14} {'target':>7} "
        + " ".join(f"{head:>12}" for head in heads)
        + f" {'kernel ' + ISAS[0]:>13}"
    )
    for (scene_name, ray_name, query), (target, today) in RATIO_TARGETS.items():
        values = []
        for _, isa, threads in columns:
            ours = scene_row(query, isa, threads)
            values.append(ratio(measured, scene_name, ray_name, ours, embree_row(ours)))
        if query == "intersect":
            values.append(ratio(measured, scene_name, ray_name, kernel_row(ISAS[0], 1), EMBREE_1))
        else:
            values.append(None)
        case = f"{scene_name}, {ray_name}, {query}"
        print(
            f"  {case:<46} {today:>14} {'≥ ' + str(target) + '×':>7} "
            + " ".join(f"{shown(value):>12}" for value in values[:-1])
            + f" {shown(values[-1]):>13}"
        )
    for scene_name, limit in BUILD_TARGETS.items():
        count = len(all_scenes[scene_name][1])
        one, every, _ = structures[scene_name]
        scene = measured.get((scene_name, "incoherent", scene_row("intersect", ISAS[0], 1)))
        embree = measured.get((scene_name, "incoherent", EMBREE_1))
        embree_text = f", Embree rtcCommitScene {embree['build']:.3f} s" if embree else ""
        print(
            f"  build, {count:,} spheres: ≤ {limit} s  measured {one:.3f} s on 1 thread,"
            f" {every:.3f} s on {CORES} (RayScene {scene['build']:.3f} s{embree_text})"
        )
    sizes = ", ".join(f"{name}: {size:.0f}" for name, (*_, size) in structures.items())
    print(f"  memory: ≤ {MEMORY_TARGET:.0f} bytes per sphere  measured {sizes}")
    for scene_name in ("1,000 spheres", "100,000 spheres", "1,000,000 points"):
        if ONE_THREAD_CLOCK["clock"] is not time.perf_counter:
            print(f"  {CORES} threads / 1 thread: not measured with --cpu-time (two clocks)")
            break
        scaling = ratio(
            measured, scene_name, "incoherent", kernel_row(ISAS[0], CORES), kernel_row(ISAS[0], 1)
        )
        print(
            f"  {CORES} threads / 1 thread, {scene_name}, incoherent: ≥ {SCALING_TARGET}×  "
            f"measured {shown(scaling)}"
        )
    ours = (NATIVE_1, NATIVE_N, NUMPY, "RayScene.", "  native kernel")
    native_rows = [v for k, v in measured.items() if k[2].startswith(ours)]
    worst_agreement = min(v["agreement"] for v in native_rows)
    worst_delta = max(v["delta"] for v in native_rows if not v.get("occluded"))
    print(
        f"  exactness: 100 % agreement, max |Δt| ≤ {EXACT_T_TARGET:g}  "
        f"measured {worst_agreement:.3f} %, {worst_delta:.1e}"
    )
    if render is not None:
        print(
            f"  render_surfaces {RENDER_SIZE[0]} × {RENDER_SIZE[1]}, 1,000 spheres, end to end: "
            f"≤ {RENDER_TARGET} s  measured {render[0]:.3f} s ({render[1]} backend)"
        )


if __name__ == "__main__":
    raise SystemExit(main())
