# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""CG Geometry's farm: frames and ray batches on a Dask cluster (not part of the extension).

:func:`render` renders frames of a .blend with the extension installed in every worker's
headless Blender; :func:`cast` casts ray batches from ``.npy`` files against a scene
file, and :func:`.rays.cast_dask` casts ``dask.array`` rays. Both run on an existing
scheduler (``scheduler="tcp://HOST:PORT"``) or on a local cluster on 127.0.0.1, and
survive a worker that dies: its chunk runs again elsewhere. The command line is
``python -m cg_farm`` (``docs/farm.md``).
"""

from .cluster import TLSFiles, connect
from .errors import FarmInputError
from .frame_range import parse_frames
from .frames import (
    FrameSettings,
    prepare_frames,
    render_here,
    render_on_cluster,
    run_frames,
    verify,
)
from .progress import Summary
from .rays import RayFiles, cast_dask, cast_files, prepare_cast, run_cast
from .scene_file import read_scene

__all__ = [
    "FarmInputError",
    "FrameSettings",
    "RayFiles",
    "Summary",
    "TLSFiles",
    "cast",
    "cast_dask",
    "cast_files",
    "connect",
    "parse_frames",
    "prepare_cast",
    "prepare_frames",
    "read_scene",
    "render",
    "render_here",
    "render_on_cluster",
    "run_cast",
    "run_frames",
    "verify",
]


def render(
    blend,
    frames,
    output,
    *,
    zip_path=None,
    renderer: str = "engine",
    render_pass: str | None = None,
    chunk: int = 1,
    retries: int = 2,
    executable: str | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    threads_per_worker: int = 1,
    tls: TLSFiles | None = None,
    progress_stream=None,
) -> Summary:
    """Render ``frames`` (``"1-250"`` or a list of ints) of the .blend ``blend`` into the
    folder ``output`` as ``frame_NNNN.png`` (the scene's output format) with a manifest,
    skipping frames already done. ``renderer``: ``engine`` (the render engine CG Analytic)
    or ``render_surfaces`` (the operator, with ``render_pass``); see
    :class:`FrameSettings`.

    ``zip_path``: the extension zip (default: this machine's from ``make build``);
    ``executable``: a Blender executable for the workers (default: the ``bpy`` module).
    The cluster is ``scheduler`` (with ``tls``) or a local one of ``workers`` processes
    of ``threads_per_worker`` threads. Returns the :class:`Summary`; raises
    :class:`FarmInputError` for bad input.
    """
    frame_list = parse_frames(frames) if isinstance(frames, str) else [int(f) for f in frames]
    settings = FrameSettings(renderer, render_pass)
    job = prepare_frames(blend, output, zip_path, settings, chunk, executable)
    with connect(scheduler, workers, threads_per_worker, tls) as client:
        return run_frames(client, job, frame_list, retries, progress_stream)


def cast(
    scene,
    rays,
    output,
    *,
    mode: str = "nearest",
    chunk: int = 1 << 20,
    retries: int = 2,
    scheduler: str | None = None,
    workers: int | None = None,
    threads_per_worker: int = 1,
    tls: TLSFiles | None = None,
    progress_stream=None,
) -> Summary:
    """Cast the rays of ``rays`` (a folder of ``origins.npy`` and ``directions.npy``, or
    one ``(N, 6)`` ``.npy``) against the scene file ``scene`` (``.npz``) in chunks of
    ``chunk`` rays, writing ``t.npy``, ``index.npy``, ``group.npy``, ``point.npy`` and
    ``normal.npy`` (``mode="nearest"``) or ``occluded.npy`` into ``output``. The cluster
    as in :func:`render`. Returns the :class:`Summary`."""
    arrays = read_scene(scene)
    ray_files = RayFiles(rays)
    with connect(scheduler, workers, threads_per_worker, tls) as client:
        return cast_files(client, arrays, ray_files, output, mode, chunk, retries, progress_stream)
