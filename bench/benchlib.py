# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Shared pieces of the benchmarks: paths, headless Blender with the built zip, timing.

Benchmarks are plain scripts (``make bench`` runs every ``bench/bench_*.py``); they print
measured times and ratios against targets and baselines from the same run, never assert.
"""

import pathlib
import statistics
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tools")]

import extension  # noqa: E402
import headless  # noqa: E402
from headless import EXTENSION_MODULE, script_args  # noqa: E402

__all__ = [
    "EXTENSION_MODULE",
    "ROOT",
    "interleaved_times",
    "median_time",
    "script_args",
    "start_blender_with_extension",
]


def start_blender_with_extension():
    """Build the extension zip into a temporary folder, install it headless; return ``bpy``."""
    zip_path = extension.build(pathlib.Path(tempfile.mkdtemp(prefix="cg_geometry_bench_")))
    return headless.start(zip_path)


def interleaved_times(*functions, repeats: int) -> list[list[float]]:
    """Wall times in seconds of each of ``functions``, called in turn ``repeats`` times.

    Interleaving keeps a baseline and the operator it is compared with under the same load.
    """
    times = [[] for _ in functions]
    for _ in range(repeats):
        for function, samples in zip(functions, times, strict=True):
            start = time.perf_counter()
            function()
            samples.append(time.perf_counter() - start)
    return times


def median_time(function, repeats: int) -> float:
    """The median wall time of ``function()`` over ``repeats`` runs, in seconds."""
    return statistics.median(interleaved_times(function, repeats=repeats)[0])


def bulk_reads(np, obj):
    """What any bulk reader must do: sync the edit mesh, read positions and selection.

    Read as the add-on reads them: from the attributes of a ``to_mesh`` copy, one bulk
    copy each (the per-vertex ``co`` and ``select`` of ``mesh.vertices`` are ~50× slower).
    """
    obj.update_from_editmode()
    mesh = obj.to_mesh()
    count = len(mesh.vertices)
    positions = np.empty(count * 3, dtype=np.float32)
    selection = np.empty(count, dtype=bool)
    mesh.attributes["position"].data.foreach_get("vector", positions)
    mesh.attributes[".select_vert"].data.foreach_get("value", selection)
    obj.to_mesh_clear()
    return positions.reshape(-1, 3)[selection]


def selected_cloud(bpy, np, points, rotation=(0.0, 0.0, 0.0)):
    """A fresh file with one mesh of loose vertices at ``points`` ``(N, 3)``, all selected,
    placed at (1000, -2000, 500) with Euler ``rotation``, active and in Edit Mode."""
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    bpy.ops.wm.read_homefile(use_empty=True)
    mesh = bpy.data.meshes.new("Cloud")
    mesh.vertices.add(len(points))
    mesh.vertices.foreach_set("co", points.astype(np.float32).ravel())
    mesh.vertices.foreach_set("select", np.ones(len(points), dtype=bool))
    mesh.update()
    obj = bpy.data.objects.new("Cloud", mesh)
    obj.location = (1e3, -2e3, 5e2)
    obj.rotation_euler = rotation
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.update()
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    return obj
