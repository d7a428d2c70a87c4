# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The Blender side of a frame job: headless Blender (``bpy``) in the process that renders.

Runs in the per-chunk command (``python -m cg_farm chunk``, the command a Flamenco or
Deadline job would run), or as the Blender child process of a Dask worker
(:func:`serve`, started by :mod:`.worker_blender`): Blender must run on its process's
main thread (opening a file on another one crashes it), and a worker runs its tasks on
other threads. :func:`install_extension` installs the extension zip into a user folder
of this process's own, once; :func:`render_frames` opens the .blend and renders frames
with the renderer the settings name: the extension's render engine "CG Analytic" (the
default), or its operator ``cg_geometry.render_surfaces``.

The child's entry point is :mod:`.child`.
"""

import os
import pathlib
import pickle
import struct
import sys
import tempfile
import traceback

from .errors import FarmInputError

EXTENSION_REPO = "user_default"
IMAGE_NAME = "CG Geometry Render"  # the image cg_geometry.render_surfaces writes
ENGINE_ID = "CG_ANALYTIC"  # the extension's render engine
# Blender's file metadata ("stamp") fields that change with the run, not the scene.
UNREPEATABLE_METADATA = (
    "use_stamp_date",
    "use_stamp_time",
    "use_stamp_render_time",
    "use_stamp_memory",
    "use_stamp_hostname",
    "use_stamp_filename",
)
_state = {"module": None, "blend": None}


def use_threads(threads: int) -> None:
    """Make this process's renders use ``threads`` threads: the add-on's native backend
    takes every core (``os.cpu_count()``) unless told otherwise, and N workers on N cores
    would each start N threads. Only for a process that does nothing but render."""
    count = max(1, int(threads))
    os.cpu_count = lambda: count


def install_extension(zip_path) -> str:
    """Install and enable the extension zip in this process, once; return its module.

    Before ``bpy`` is first imported, Blender's user folder is pointed to a new private
    one (``BLENDER_USER_RESOURCES``), so the worker's own Blender configuration, if any,
    is never touched."""
    if _state["module"] is not None:
        return _state["module"]
    if "bpy" not in sys.modules:
        os.environ["BLENDER_USER_RESOURCES"] = tempfile.mkdtemp(prefix="cg_farm_blender_")
    import bpy  # noqa: I001  (first: it makes Blender's own modules importable)
    import addon_utils

    from .extension_zip import EXTENSION_ID

    module = f"bl_ext.{EXTENSION_REPO}.{EXTENSION_ID}"
    bpy.context.preferences.use_preferences_save = False
    result = bpy.ops.extensions.package_install_files(
        filepath=str(zip_path), repo=EXTENSION_REPO, enable_on_install=True
    )
    enabled, loaded = addon_utils.check(module)
    if result != {"FINISHED"} or not (enabled and loaded):
        raise FarmInputError(f"extension zip {zip_path}: Blender did not install it")
    _state["module"] = module
    return module


def _error_text(error: Exception) -> str:
    """Blender's operator error without its ``Error:`` prefix and trailing newline."""
    return str(error).strip().removeprefix("Error:").strip()


def open_blend(path, name: str) -> None:
    """Open the .blend at ``path`` (``name`` is how messages call it), unless it is the
    file this process opened last and has not changed since: a worker rendering frame
    after frame of one file opens it once, as a loop over the frames would."""
    import bpy

    stat = os.stat(path)
    opened = (str(path), stat.st_mtime_ns, stat.st_size)
    if _state["blend"] == opened and bpy.data.filepath == str(path):
        return
    _state["blend"] = None
    try:
        bpy.ops.wm.open_mainfile(filepath=str(path), load_ui=False)
    except RuntimeError as error:
        raise FarmInputError(
            f"{name}: not a .blend file Blender can read ({_error_text(error)})"
        ) from None
    _state["blend"] = opened


def scene_info(path, name: str) -> dict:
    """The frame range and picture size of the .blend's scene (opened for it)."""
    import bpy

    open_blend(path, name)
    scene = bpy.context.scene
    render = scene.render
    return {
        "scene": scene.name,
        "frame_start": scene.frame_start,
        "frame_end": scene.frame_end,
        "resolution": [render.resolution_x, render.resolution_y, render.resolution_percentage],
    }


def render_with_engine(settings: dict) -> tuple[str, bytes]:
    """One frame with the extension's render engine ("CG Analytic"), written by Blender
    in the scene's output format (Output Properties: PNG, OpenEXR ...), as ``blender -b
    FILE -E CG_ANALYTIC -f N`` would: ``(file extension, file bytes)``. The metadata
    that differs from run to run (:data:`UNREPEATABLE_METADATA`) is left out, so that a
    frame's file is the same whoever renders it, and its checksum means something."""
    import bpy

    render = bpy.context.scene.render
    render.engine = ENGINE_ID
    for name in UNREPEATABLE_METADATA:
        setattr(render, name, False)
    with tempfile.TemporaryDirectory(prefix="cg_farm_frame_") as folder:
        render.filepath = os.path.join(folder, "frame")
        render.use_file_extension = True
        result = bpy.ops.render.render(write_still=True)
        if result != {"FINISHED"}:
            raise FarmInputError("the render was cancelled")
        extension = render.file_extension
        return extension, pathlib.Path(folder, "frame" + extension).read_bytes()


def render_with_operator(settings: dict) -> tuple[str, bytes]:
    """One frame with ``cg_geometry.render_surfaces``: the PNG it packs into the image."""
    import bpy

    result = bpy.ops.cg_geometry.render_surfaces(render_pass=settings["render_pass"])
    if result != {"FINISHED"}:
        raise FarmInputError("the render was cancelled")
    return ".png", bytes(bpy.data.images[IMAGE_NAME].packed_file.data)


RENDERERS = {"engine": render_with_engine, "render_surfaces": render_with_operator}


def render_frames(path, name: str, frames, settings: dict) -> list[tuple[int, str, bytes]]:
    """Render ``frames`` of the .blend at ``path``: ``[(frame, file extension, file
    bytes), ...]`` (``.png`` ...).

    Raises :class:`FarmInputError` naming the file and frame when Blender cannot read
    the file or the scene cannot be rendered (no camera, no analytic surface ...)."""
    import bpy

    renderer = RENDERERS[settings["renderer"]]
    open_blend(path, name)
    scene = bpy.context.scene
    rendered = []
    for frame in frames:
        scene.frame_set(frame)
        try:
            rendered.append((frame, *renderer(settings)))
        except RuntimeError as error:
            raise FarmInputError(f"{name}, frame {frame}: {_error_text(error)}") from None
    return rendered


def local_copy(name: str, sha256: str, data: bytes) -> pathlib.Path:
    """The .blend ``data`` as a file of this machine (written once per content)."""
    folder = pathlib.Path(tempfile.gettempdir()) / "cg_farm_blends" / sha256
    path = folder / pathlib.Path(name).name
    if not path.is_file():
        from .files import write_whole

        folder.mkdir(parents=True, exist_ok=True)
        write_whole(path, data)
    return path


# The requests the worker sends its Blender child (see :func:`serve`).
REQUESTS = {"scene_info": scene_info, "render_frames": render_frames}
_LENGTH = struct.Struct("<Q")


def send(stream, message) -> None:
    """Write one pickled ``message`` with its length to the binary ``stream``."""
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_LENGTH.pack(len(data)) + data)
    stream.flush()


def receive(stream):
    """The next message of ``stream``; EOFError when the other end has closed it."""
    header = stream.read(_LENGTH.size)
    if len(header) < _LENGTH.size:
        raise EOFError
    (length,) = _LENGTH.unpack(header)
    data = stream.read(length)
    if len(data) < length:
        raise EOFError
    return pickle.loads(data)


def serve(zip_path, threads: int, requests, replies) -> None:
    """Install the extension, then answer requests ``(name, args)`` from ``requests``
    with ``("ok", value)``, ``("input_error", message)`` or ``("error", traceback)`` on
    ``replies``, until ``requests`` closes (the worker has ended, or was killed)."""
    use_threads(threads)
    try:
        install_extension(zip_path)
        send(replies, ("ok", "ready"))
    except FarmInputError as error:
        send(replies, ("input_error", str(error)))
        return
    while True:
        try:
            name, args = receive(requests)
        except EOFError:
            return
        try:
            send(replies, ("ok", REQUESTS[name](*args)))
        except FarmInputError as error:
            send(replies, ("input_error", str(error)))
        except Exception:  # reported to the worker, which raises it there
            send(replies, ("error", traceback.format_exc()))
