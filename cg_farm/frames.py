# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Frames of a .blend rendered on a Dask cluster, each frame file whole or absent.

The client checks the input, sends the extension zip to every worker once (the worker
plugin :class:`ExtensionPlugin` installs it in the worker's headless Blender) and the
.blend's bytes once per worker that needs them, and submits one task per chunk of
frames. A task returns the chunk's frame files; the client writes each one under a
temporary name and renames it (:func:`.files.write_whole`), and records it in the
manifest (:mod:`.manifest`). A worker that dies costs its chunk: the scheduler runs it
again on another worker, and since only the client writes, nothing is written twice or
half. A fault in the input (a .blend Blender cannot read, a scene without a camera)
comes back as a message, not an exception, so it is never retried: the run stops with
it and the frames done so far stay done.
"""

import hashlib
import json
import pathlib
import time
from dataclasses import asdict, dataclass

from distributed import WorkerPlugin, as_completed, get_worker

from . import blender
from .cluster import retried_tasks, run_prefix
from .errors import FarmInputError
from .extension_zip import check_zip
from .files import readable_file, sha256_of_bytes, writable_folder, write_whole
from .frame_range import check_in_scene
from .manifest import Manifest, frame_file_name
from .progress import ProgressBar, Summary
from .worker_blender import BlenderChild

# The first bytes of a .blend: plain, gzip- or zstd-compressed.
BLEND_MAGIC = (b"BLENDER", b"\x1f\x8b", b"\x28\xb5\x2f\xfd")
RENDER_PASSES = ("LAMBERT", "DEPTH", "NORMAL", "INDEX", "SHADOW", "AMBIENT_OCCLUSION")


@dataclass(frozen=True)
class FrameSettings:
    """How frames are rendered: the renderer, ``engine`` (the extension's render engine
    "CG Analytic", with the scene's own render settings, passes and output format) or
    ``render_surfaces`` (the extension's operator, with ``render_pass``, default
    ``LAMBERT``; PNG). Part of the scene hash: a change renders every frame again."""

    renderer: str = "engine"
    render_pass: str | None = None

    def __post_init__(self):
        if self.renderer not in blender.RENDERERS:
            raise FarmInputError(f"renderer {self.renderer!r}: one of {sorted(blender.RENDERERS)}")
        if self.renderer == "engine":
            if self.render_pass is not None:
                raise FarmInputError(
                    "--pass is for --renderer render_surfaces; the engine renders the"
                    " passes of the scene's view layer"
                )
            return
        if self.render_pass is None:
            object.__setattr__(self, "render_pass", "LAMBERT")
        if self.render_pass not in RENDER_PASSES:
            raise FarmInputError(
                f"render pass {self.render_pass!r}: one of {', '.join(RENDER_PASSES)}"
            )


@dataclass(frozen=True)
class BlendInput:
    """The .blend to render: its name in messages, its bytes and their SHA-256."""

    name: str
    data: bytes
    sha256: str

    @classmethod
    def read(cls, path) -> "BlendInput":
        file = readable_file(path, ".blend")
        data = file.read_bytes()
        if not data.startswith(BLEND_MAGIC):
            raise FarmInputError(f"{file}: not a .blend file")
        return cls(str(file), data, sha256_of_bytes(data))


def scene_hash(blend: BlendInput, zip_sha256: str, settings: FrameSettings) -> str:
    """The hash a frame is made from: the .blend, the extension and the settings."""
    text = json.dumps([blend.sha256, zip_sha256, asdict(settings)], sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class FrameWriter:
    """Writes rendered frames into the output folder and records them in its manifest."""

    def __init__(
        self, folder: pathlib.Path, manifest: Manifest, scene: str, settings: FrameSettings
    ):
        self.folder, self.manifest = folder, manifest
        self.scene, self.settings = scene, asdict(settings)

    def write(self, rendered: list[tuple[int, str, bytes]]) -> None:
        for frame, extension, data in rendered:
            name = frame_file_name(frame, extension)
            write_whole(self.folder / name, data)
            self.manifest.record(
                frame,
                {
                    "file": name,
                    "sha256": sha256_of_bytes(data),
                    "bytes": len(data),
                    "scene": self.scene,
                    "settings": self.settings,
                },
            )
        self.manifest.save()


def chunks(frames: list[int], size: int) -> list[list[int]]:
    return [frames[start : start + size] for start in range(0, len(frames), size)]


class ExtensionPlugin(WorkerPlugin):
    """Gives each worker a headless Blender with the extension zip installed, once: a
    :class:`.worker_blender.BlenderChild` rendering with the worker's threads (a worker
    that joins later gets one too). ``executable`` is a Blender executable to run
    instead of the ``bpy`` module. Its name is made from the zip and the executable, so
    that a second run with the same ones finds it registered and starts nothing."""

    def __init__(self, zip_name: str, zip_data: bytes, executable: str | None = None):
        self.zip_name, self.zip_data, self.executable = zip_name, zip_data, executable
        key = json.dumps([sha256_of_bytes(zip_data), executable])
        self.name = f"cg-farm-blender-{hashlib.sha256(key.encode()).hexdigest()[:16]}"

    def setup(self, worker):
        path = pathlib.Path(worker.local_directory) / self.zip_name
        write_whole(path, self.zip_data)
        _children[self.name] = BlenderChild(path, worker.state.nthreads, self.executable)

    def teardown(self, worker):
        child = _children.pop(self.name, None)
        if child is not None:
            child.close()


# The Blender children of this worker process, by plugin name (a process has one worker).
_children: dict[str, BlenderChild] = {}


def _in_blender(plugin: str, request: str, name: str, sha256: str, data: bytes, *args) -> dict:
    """Run ``request`` on the .blend ``data`` in this worker's Blender child of ``plugin``:
    ``{"value": ..., "worker": address}``, or ``{"input_error": message}`` for a fault in
    the input (returned, not raised, so that Dask does not retry it)."""
    worker = get_worker()
    try:
        path = blender.local_copy(name, sha256, data)
        value = _children[plugin].call(request, path, name, *args)
    except FarmInputError as error:
        return {"input_error": str(error)}
    return {"value": value, "worker": worker.address}


def _has_plugin(dask_scheduler, name: str) -> bool:
    return name in dask_scheduler.worker_plugins


def _blend_bytes(data: bytes) -> bytes:
    return data


def _value(result: dict):
    if "input_error" in result:
        raise FarmInputError(result["input_error"])
    return result["value"]


@dataclass(frozen=True)
class FrameJob:
    """A frame render with its input checked (:func:`prepare_frames`), ready to run."""

    blend: BlendInput
    folder: pathlib.Path
    manifest: Manifest
    zip_name: str
    zip_data: bytes
    settings: FrameSettings
    scene: str
    chunk: int
    executable: str | None


def prepare_frames(
    blend_path,
    output,
    zip_path=None,
    settings: FrameSettings = FrameSettings(),
    chunk: int = 1,
    executable: str | None = None,
) -> FrameJob:
    """Check everything :func:`run_frames` can check without a worker: the .blend, the
    output folder and its manifest, the zip, the chunk size. Raises
    :class:`FarmInputError`."""
    blend = BlendInput.read(blend_path)
    folder = writable_folder(output)
    manifest = Manifest(folder)
    zip_file = check_zip(zip_path)
    zip_data = zip_file.read_bytes()
    if chunk < 1:
        raise FarmInputError(f"--chunk must be at least 1 frame, not {chunk}")
    scene = scene_hash(blend, sha256_of_bytes(zip_data), settings)
    return FrameJob(
        blend, folder, manifest, zip_file.name, zip_data, settings, scene, chunk, executable
    )


def run_frames(
    client,
    job: FrameJob,
    frames: list[int],
    retries: int = 2,
    progress_stream=None,
    on_chunk_done=None,
) -> Summary:
    """Render ``frames`` of the prepared ``job`` on the cluster of ``client``.

    Frames already in the output folder's manifest with the current scene hash and an
    intact file are skipped (resume). ``job.chunk`` frames go to a task; ``retries`` is
    how often a task that raised is run again (a lost worker's task is rerun by the
    scheduler itself). ``on_chunk_done(frames)`` is called after each chunk is written.
    Returns the :class:`.progress.Summary`; raises :class:`FarmInputError` for a fault
    in the input, after the frames finished before it were written.
    """
    started = time.perf_counter()
    blend, manifest, settings = job.blend, job.manifest, job.settings
    summary = Summary("frames")
    plugin = ExtensionPlugin(job.zip_name, job.zip_data, job.executable)
    if not client.run_on_scheduler(_has_plugin, name=plugin.name):
        client.register_plugin(plugin)
    # A task's result, not scattered data: if the worker holding it dies, it is made again.
    data = client.submit(_blend_bytes, blend.data, key=f"blend-{blend.sha256[:16]}")
    inspect = client.submit(
        _in_blender, plugin.name, "scene_info", blend.name, blend.sha256, data, pure=False
    )
    info = _value(inspect.result())
    inspect.release()
    check_in_scene(frames, info["frame_start"], info["frame_end"], blend.name)
    todo = [frame for frame in frames if manifest.problem(frame, job.scene) is not None]
    summary.skipped = len(frames) - len(todo)

    writer = FrameWriter(job.folder, manifest, job.scene, settings)
    bar = ProgressBar(len(todo), "frames", progress_stream)
    prefix = run_prefix("frames")
    submitted = time.perf_counter()
    futures = [
        client.submit(
            _in_blender,
            plugin.name,
            "render_frames",
            blend.name,
            blend.sha256,
            data,
            part,
            asdict(settings),
            key=f"{prefix}-{part[0]}-{part[-1]}",
            retries=retries,
        )
        for part in chunks(todo, job.chunk)
    ]
    try:
        for future in as_completed(futures):
            result = future.result()
            future.release()  # written: a worker lost later must not make it again
            rendered = _value(result)
            writer.write(rendered)
            summary.workers.add(result["worker"])
            summary.count += len(rendered)
            bar.advance(len(rendered))
            if on_chunk_done is not None:
                on_chunk_done([frame for frame, _, _ in rendered])
        summary.retried = retried_tasks(client, prefix)
    finally:
        bar.close()
        client.cancel(futures)
    summary.seconds = time.perf_counter() - submitted
    summary.total_seconds = time.perf_counter() - started
    return summary


def render_on_cluster(
    client,
    blend_path,
    frames: list[int],
    output,
    zip_path=None,
    settings: FrameSettings = FrameSettings(),
    chunk: int = 1,
    retries: int = 2,
    executable: str | None = None,
    progress_stream=None,
    on_chunk_done=None,
) -> Summary:
    """:func:`prepare_frames` and :func:`run_frames` in one: render ``frames`` of
    ``blend_path`` into ``output`` on the cluster of ``client``. ``zip_path`` is the
    extension zip (default: this machine's from ``make build``), ``executable`` a Blender
    executable for the workers to run instead of the ``bpy`` module."""
    job = prepare_frames(blend_path, output, zip_path, settings, chunk, executable)
    return run_frames(client, job, frames, retries, progress_stream, on_chunk_done)


def render_here(
    blend_path, frames: list[int], output, zip_path=None, settings=FrameSettings()
) -> Summary:
    """Render ``frames`` in this process (the per-chunk command a Flamenco or Deadline job
    runs): the same files and manifest as :func:`render_on_cluster`."""
    started = time.perf_counter()
    blend = BlendInput.read(blend_path)
    folder = writable_folder(output)
    manifest = Manifest(folder)
    zip_file = check_zip(zip_path)
    current = scene_hash(blend, sha256_of_bytes(zip_file.read_bytes()), settings)
    blender.install_extension(zip_file)
    path = pathlib.Path(blend.name)
    info = blender.scene_info(path, blend.name)
    check_in_scene(frames, info["frame_start"], info["frame_end"], blend.name)
    todo = [frame for frame in frames if manifest.problem(frame, current) is not None]
    writer = FrameWriter(folder, manifest, current, settings)
    summary = Summary("frames", skipped=len(frames) - len(todo), workers={"this process"})
    submitted = time.perf_counter()
    for frame in todo:
        writer.write(blender.render_frames(path, blend.name, [frame], asdict(settings)))
        summary.count += 1
    summary.seconds = time.perf_counter() - submitted
    summary.total_seconds = time.perf_counter() - started
    return summary


def verify(output) -> dict[int, str]:
    """The frames of ``output``'s manifest whose files are missing or changed."""
    folder = pathlib.Path(output)
    if not (folder / "cg_farm.json").is_file():
        raise FarmInputError(f"{folder}: no cg_farm.json manifest")
    return Manifest(folder).verify()
