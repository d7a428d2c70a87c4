# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray batches cast on a Dask cluster, in chunks, bit-identical to one process.

The scene (:mod:`.scene_file`) is a :class:`addon.geometry.ray_scene.RayScene`, the
result of a task: it reaches each worker that casts once, pickled as its arrays, and
is built there once (a lost copy is made again from the arrays in the task). Rays
come from memory-mapped ``.npy`` files or from ``dask.array``\\ s:

- :func:`cast_files`: the workers memory-map the ray files and write their chunk's
  slice of every output ``.npy`` in place; only paths and ray ranges cross the network,
  so the files must be on a file system every worker sees (always so on one machine).
  The outputs are ``<field>.npy.partial`` until the last chunk is done, then renamed:
  a chunk whose worker died is cast again and writes the same bytes, and a run that
  fails leaves no output at all.
- :func:`cast_dask`: lazily, one structured block per chunk of rays (:data:`FIELDS`).

Each ray is cast on its own (the core's kernels have no cross-ray state), so the
chunks together equal one call of :func:`addon.geometry.cast_scene` on every ray, bit
for bit (and ``scene_occluded``, ``scene_all_hits`` for the other modes). Rays a chunk cannot cast (NaN, a zero direction) end the run with an error
naming the ray range; such a chunk is not retried.
"""

import pathlib
import time
from dataclasses import dataclass

import numpy as np
from distributed import as_completed, get_worker, wait

from .cluster import retried_tasks, run_prefix
from .errors import FarmInputError
from .files import writable_folder
from .progress import ProgressBar, Summary
from .scene_file import build_ray_scene, check_scene, read_scene, scene_sha256

# The outputs per mode: name -> (dtype, per-ray shape).
FIELDS = {
    "nearest": {
        "t": (np.float64, ()),
        "index": (np.int64, ()),
        "group": (np.int64, ()),
        "point": (np.float64, (3,)),
        "normal": (np.float64, (3,)),
    },
    "occluded": {"occluded": (np.bool_, ())},
    "counts": {"count": (np.int64, ())},
}
CHUNK = 1 << 20


def cast_chunk(scene, origins, directions, mode: str, threads: int | None = None) -> dict:
    """The fields of ``mode`` for one chunk of rays (arrays ``(n, 3)``) against the
    :class:`~addon.geometry.ray_scene.RayScene` ``scene``."""
    if mode == "occluded":
        return {"occluded": scene.occluded(origins, directions, threads=threads)}
    if mode == "counts":
        return {"count": scene.all_hits(origins, directions, threads=threads).counts()}
    hits = scene.intersect(origins, directions, threads=threads)
    return {
        "t": hits.t,
        "index": hits.index,
        "group": hits.group,
        "point": hits.point,
        "normal": hits.normal,
    }


def check_chunk(scene, origins, directions, mode, threads, where: str, start: int) -> dict:
    """:func:`cast_chunk` of rays ``start...``, or :class:`FarmInputError` naming ``where``
    and the ray range (and the first non-finite ray)."""
    stop = start + len(origins)
    finite = np.isfinite(origins).all(axis=1) & np.isfinite(directions).all(axis=1)
    if not finite.all():
        ray = start + int(np.argmin(finite))
        raise FarmInputError(f"{where}, rays {start}-{stop - 1}: ray {ray} is NaN or infinite")
    try:
        return cast_chunk(scene, origins, directions, mode, threads)
    except (ValueError, ArithmeticError) as error:  # the geometry core's checks
        raise FarmInputError(f"{where}, rays {start}-{stop - 1}: {error}") from None


def hit_count(fields: dict) -> int:
    """Rays that hit something (occluded, a nearest hit, at least one hit)."""
    if "occluded" in fields:
        return int(np.count_nonzero(fields["occluded"]))
    if "count" in fields:
        return int(np.count_nonzero(fields["count"]))
    return int(np.count_nonzero(fields["index"] >= 0))


class RayFiles:
    """Rays as ``.npy`` files: a folder with ``origins.npy`` and ``directions.npy``
    (each ``(N, 3)`` float64), or one ``(N, 6)`` float64 file (origin, direction)."""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        if self.path.is_dir():
            self.files = (self.path / "origins.npy", self.path / "directions.npy")
        else:
            self.files = (self.path,)
        shape = (None, 3) if len(self.files) == 2 else (None, 6)
        lengths = []
        for file in self.files:
            array = self._open(file)
            if array.dtype != np.float64 or array.ndim != 2 or array.shape[1] != shape[1]:
                raise FarmInputError(
                    f"rays {file}: {array.dtype} {array.shape}, not float64 (N, {shape[1]})"
                )
            lengths.append(len(array))
        if len(set(lengths)) > 1:
            raise FarmInputError(f"rays {self.path}: origins and directions differ in length")
        self.count = lengths[0]
        if not self.count:
            raise FarmInputError(f"rays {self.path}: no ray")

    @staticmethod
    def _open(file: pathlib.Path) -> np.ndarray:
        if not file.is_file():
            raise FarmInputError(f"rays {file}: no such file")
        try:
            return np.load(file, mmap_mode="r", allow_pickle=False)
        except (OSError, ValueError) as error:
            raise FarmInputError(f"rays {file}: not a .npy file ({error})") from None

    def slice(self, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
        """Origins and directions of rays ``start:stop`` (read from the memory map)."""
        if len(self.files) == 2:
            origins, directions = (self._open(file)[start:stop] for file in self.files)
        else:
            both = self._open(self.files[0])[start:stop]
            origins, directions = both[:, :3], both[:, 3:]
        return np.ascontiguousarray(origins), np.ascontiguousarray(directions)


def _file_task(scene, rays: RayFiles, start, stop, mode, partials) -> dict:
    """Cast rays ``start:stop`` of ``rays`` against the ray scene ``scene`` and write them
    into the ``partials`` files."""
    worker = get_worker()
    origins, directions = rays.slice(start, stop)
    threads = worker.state.nthreads
    try:
        fields = check_chunk(scene, origins, directions, mode, threads, f"rays {rays.path}", start)
    except FarmInputError as error:  # returned, not raised: Dask must not retry it
        return {"input_error": str(error)}
    for name, values in fields.items():  # through the page cache, no msync (as files.py)
        output = np.load(partials[name], mmap_mode="r+")
        output[start:stop] = values
        del output
    return {"rays": stop - start, "hits": hit_count(fields), "worker": worker.address}


@dataclass(frozen=True)
class CastJob:
    """A ray cast with its input checked (:func:`prepare_cast`), ready to run."""

    scene: dict
    rays: RayFiles
    folder: pathlib.Path
    mode: str
    chunk: int


def prepare_cast(scene, rays, output, mode: str = "nearest", chunk: int = CHUNK) -> CastJob:
    """Check everything :func:`run_cast` can check without a worker: ``scene`` (checked
    arrays, or a scene file for :func:`.scene_file.read_scene`), the ray files (a path or
    a :class:`RayFiles`), the output folder, ``mode`` and ``chunk``."""
    if mode not in FIELDS:
        raise FarmInputError(f"mode {mode!r}: one of {', '.join(FIELDS)}")
    if chunk < 1:
        raise FarmInputError(f"--chunk must be at least 1 ray, not {chunk}")
    arrays = check_scene(scene) if isinstance(scene, dict) else read_scene(scene)
    rays = rays if isinstance(rays, RayFiles) else RayFiles(rays)
    return CastJob(arrays, rays, writable_folder(output), mode, chunk)


def run_cast(client, job: CastJob, retries: int = 2, progress_stream=None) -> Summary:
    """Cast the rays of the prepared ``job`` on the cluster of ``client``, writing
    ``<field>.npy`` of :data:`FIELDS` ``[job.mode]`` into its folder. Returns the
    :class:`.progress.Summary`; raises :class:`FarmInputError` naming the ray range of
    the first chunk with rays that cannot be cast, leaving no output file."""
    from addon.geometry import backend_status

    started = time.perf_counter()
    rays, mode, chunk = job.rays, job.mode, job.chunk
    finals = {name: job.folder / f"{name}.npy" for name in FIELDS[mode]}
    partials = {name: path.with_name(path.name + ".partial") for name, path in finals.items()}
    for name, (dtype, shape) in FIELDS[mode].items():
        np.lib.format.open_memmap(partials[name], "w+", dtype, (rays.count, *shape)).flush()
    summary = Summary("rays", backend=backend_status())
    sha = scene_sha256(job.scene)
    scene = client.submit(build_ray_scene, job.scene, key=f"ray-scene-{sha[:16]}")
    # on every worker before the chunks go out: the scheduler would otherwise keep the
    # chunks near the one copy (a scene of 10^5 spheres is megabytes with its BVH)
    wait(scene)
    client.replicate([scene])
    prefix = run_prefix("rays")
    submitted = time.perf_counter()
    futures = [
        client.submit(
            _file_task,
            scene,
            rays,
            start,
            min(start + chunk, rays.count),
            mode,
            {name: str(path) for name, path in partials.items()},
            key=f"{prefix}-{start}",
            retries=retries,
        )
        for start in range(0, rays.count, chunk)
    ]
    bar = ProgressBar(rays.count, "rays", progress_stream)
    finished = False
    try:
        for future, result in as_completed(futures, with_results=True):
            future.release()  # written: a worker lost later must not cast it again
            if "input_error" in result:
                raise FarmInputError(result["input_error"])
            summary.workers.add(result["worker"])
            summary.hits += result["hits"]
            bar.advance(result["rays"])
        summary.retried = retried_tasks(client, prefix)
        finished = True
    finally:
        bar.close()
        client.cancel(futures)
        for name, partial in partials.items():
            if finished:
                partial.replace(finals[name])
            else:
                partial.unlink(missing_ok=True)
    summary.count = rays.count
    summary.seconds = time.perf_counter() - submitted
    summary.total_seconds = time.perf_counter() - started
    return summary


def cast_files(
    client,
    scene,
    rays,
    output,
    mode: str = "nearest",
    chunk: int = CHUNK,
    retries: int = 2,
    progress_stream=None,
) -> Summary:
    """:func:`prepare_cast` and :func:`run_cast` in one: cast the rays of the ``.npy``
    files ``rays`` against ``scene`` on the cluster of ``client`` into ``output``."""
    return run_cast(
        client, prepare_cast(scene, rays, output, mode, chunk), retries, progress_stream
    )


def _block_task(scene, mode, origins, directions, block_info=None) -> np.ndarray:
    """One block of :func:`cast_dask`: a structured array of the fields of ``mode``."""
    start = block_info[None]["array-location"][0][0] if block_info else 0
    try:
        threads = get_worker().state.nthreads
    except ValueError:  # not on a worker (dask's local scheduler)
        threads = None
    fields = check_chunk(scene, origins, directions, mode, threads, "dask.array rays", start)
    block = np.empty(len(origins), dtype=record_dtype(mode))
    for name, values in fields.items():
        block[name] = values
    return block


def record_dtype(mode: str) -> np.dtype:
    """The structured dtype of :func:`cast_dask`'s result: one field per output."""
    return np.dtype([(name, dtype, shape) for name, (dtype, shape) in FIELDS[mode].items()])


def cast_dask(scene: dict, origins, directions, mode: str = "nearest"):
    """Lazily cast ``dask.array`` rays ``origins`` and ``directions`` (N, 3) against the
    ``scene`` arrays (name -> array, as in a scene file; checked here): a ``dask.array`` ``(N,)`` of :func:`record_dtype` records
    (``result["t"]``, ``result["normal"]`` ...), chunked as ``origins``. Computing it
    raises :class:`FarmInputError` for rays that cannot be cast, naming their range."""
    import dask
    import dask.array as da

    scene = check_scene(scene)
    if mode not in FIELDS:
        raise FarmInputError(f"mode {mode!r}: one of {', '.join(FIELDS)}")
    origins, directions = da.asarray(origins), da.asarray(directions)
    for name, array in (("origins", origins), ("directions", directions)):
        if array.ndim != 2 or array.shape[1] != 3 or array.dtype != np.float64:
            raise FarmInputError(
                f"dask.array rays: {name} {array.dtype} {array.shape}, not float64 (N, 3)"
            )
    if origins.shape != directions.shape:
        raise FarmInputError("dask.array rays: origins and directions differ in shape")
    origins = origins.rechunk({1: 3})
    directions = directions.rechunk(origins.chunks)
    sha = scene_sha256(scene)
    ray_scene = dask.delayed(build_ray_scene, pure=True)(
        scene, dask_key_name=f"ray-scene-{sha[:16]}"
    )
    return da.map_blocks(
        _block_task,
        ray_scene,
        mode,
        origins,
        directions,
        dtype=record_dtype(mode),
        drop_axis=1,
        chunks=(origins.chunks[0],),
    )
