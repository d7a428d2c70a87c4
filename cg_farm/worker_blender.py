# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""A Dask worker's headless Blender: a child process that renders on its main thread.

:class:`BlenderChild` starts ``python -m cg_farm.child`` (the ``bpy`` module of this
environment) or a Blender executable running ``cg_farm/child.py``, with a private
Blender user folder, and talks to it through two pipes (requests and replies; Blender's
messages on standard error go to the worker's log, the rest is dropped). The child installs the extension zip once, when
it starts. It ends when the worker closes the request pipe, and also when the worker
is killed: the pipe closes with the worker.
"""

import contextlib
import os
import pathlib
import subprocess
import sys
import tempfile
import threading

from . import blender
from .errors import FarmInputError

ROOT = pathlib.Path(__file__).resolve().parents[1]


class BlenderChild:
    """A Blender child process with the extension ``zip_path`` installed, rendering with
    ``threads`` threads; ``executable`` is a Blender to run instead of the ``bpy`` module.
    One request at a time (a lock): Blender renders one frame at a time. A child that
    has died (a crash, a kill) is started again for the next request; the request it
    died in raises, and Dask runs that task again."""

    def __init__(self, zip_path, threads: int, executable: str | None = None):
        self._lock = threading.Lock()
        self._arguments = [str(zip_path), str(threads)]
        self._executable = executable
        self.starts = 0
        self._start()

    def _start(self) -> None:
        request_read, request_write = os.pipe()
        reply_read, reply_write = os.pipe()
        arguments = [*self._arguments, str(request_read), str(reply_write)]
        if self._executable is None:
            command = [sys.executable, "-m", "cg_farm.child", *arguments]
        else:
            script = str(pathlib.Path(__file__).with_name("child.py"))
            command = [self._executable, "-b", "--factory-startup", "--python", script, "--"]
            command += arguments
        environment = dict(os.environ)
        # Dask's nanny sets this for its workers' memory figures; in Blender's process it
        # makes each frame's large arrays go back to the system and fault in again
        # (some 18 % more CPU time per frame of the render engine)
        environment.pop("MALLOC_TRIM_THRESHOLD_", None)
        environment["BLENDER_USER_RESOURCES"] = tempfile.mkdtemp(prefix="cg_farm_blender_")
        environment["PYTHONPATH"] = os.pathsep.join(
            [str(ROOT), *filter(None, [environment.get("PYTHONPATH")])]
        )
        try:
            self.process = subprocess.Popen(
                command,
                pass_fds=(request_read, reply_write),
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                env=environment,
                cwd=str(ROOT),
            )
        except OSError as error:
            os.close(request_write)
            os.close(reply_read)
            raise FarmInputError(f"Blender {command[0]}: {error.strerror or error}") from None
        finally:
            os.close(request_read)
            os.close(reply_write)
        # open for the life of the child, closed by close()
        self._requests = open(request_write, "wb")  # noqa: SIM115
        self._replies = open(reply_read, "rb")  # noqa: SIM115
        self.starts += 1
        self._answer()  # "ready", once the extension is installed

    def _answer(self):
        try:
            status, value = blender.receive(self._replies)
        except EOFError:
            code = self.process.wait()
            raise RuntimeError(f"the Blender child process ended (exit status {code})") from None
        if status == "input_error":
            raise FarmInputError(value)
        if status == "error":
            raise RuntimeError(f"in the Blender child process:\n{value}")
        return value

    def call(self, name: str, *args):
        """Run the request ``name`` (one of :data:`.blender.REQUESTS`) in the child."""
        with self._lock:
            if self.process.poll() is not None:  # died since the last request
                self.close()
                self._start()
            try:
                blender.send(self._requests, (name, args))
            except BrokenPipeError:
                raise RuntimeError("the Blender child process ended") from None
            return self._answer()

    def close(self) -> None:
        with contextlib.suppress(BrokenPipeError):  # the child is gone
            self._requests.close()
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self._replies.close()
