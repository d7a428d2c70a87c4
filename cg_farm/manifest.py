# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The manifest of a frame render: what each frame file was made from, and its checksum.

``cg_farm.json`` in the output folder, rewritten whole (:func:`.files.write_whole`)
after every finished chunk, under a lock (``cg_farm.json.lock``, ``flock``) and merged
with what is on disk then, so per-chunk commands of one render running at the same
time on a farm (``python -m cg_farm chunk``) keep each other's entries::

    {"format": 1,
     "frames": {"7": {"file": "frame_0007.png", "sha256": "...", "bytes": 5012,
                      "scene": "<scene hash>", "settings": {...}}, ...}}

The scene hash covers the .blend's bytes, the extension zip's bytes and the settings,
so a frame is *done* when its entry has the current scene hash and its file still has
the recorded checksum; anything else is missing or stale and is rendered again.
"""

import fcntl
import json
import pathlib

from .errors import FarmInputError
from .files import sha256_of_file, write_whole

NAME = "cg_farm.json"
FORMAT = 1


def frame_file_name(frame: int, extension: str = ".png") -> str:
    """``frame_0007.png`` (Blender's four-digit padding; a sign for negative frames)."""
    number = f"{frame:04d}" if frame >= 0 else f"-{-frame:04d}"
    return f"frame_{number}{extension}"


class Manifest:
    """The manifest of ``folder``: read on creation (empty when there is none)."""

    def __init__(self, folder: pathlib.Path):
        self.folder = pathlib.Path(folder)
        self.path = self.folder / NAME
        self.frames = self._read()
        self._recorded: dict[int, dict] = {}

    def _read(self) -> dict[int, dict]:
        if not self.path.exists():
            return {}
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
            if data.get("format") != FORMAT:
                raise ValueError(f"format {data.get('format')!r}, not {FORMAT}")
            return {int(key): entry for key, entry in data["frames"].items()}
        except (ValueError, KeyError, TypeError, AttributeError) as error:
            raise FarmInputError(f"{self.path}: not a cg_farm manifest ({error})") from None

    def record(self, frame: int, entry: dict) -> None:
        self.frames[frame] = self._recorded[frame] = entry

    def save(self) -> None:
        """Write the entries recorded so far over what the file holds now."""
        with open(self.path.with_name(NAME + ".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            self.frames = {**self._read(), **self._recorded}
            frames = {str(frame): self.frames[frame] for frame in sorted(self.frames)}
            text = json.dumps({"format": FORMAT, "frames": frames}, indent=1, sort_keys=True)
            write_whole(self.path, text.encode("utf-8") + b"\n")

    def problem(self, frame: int, scene_hash: str | None = None) -> str | None:
        """Why ``frame`` is not done (``"missing"``, ``"stale"``, ``"changed"``), or None.

        With ``scene_hash`` None only the file's checksum is checked (verification)."""
        entry = self.frames.get(frame)
        if entry is None:
            return "missing"
        if scene_hash is not None and entry.get("scene") != scene_hash:
            return "stale"
        file = self.folder / entry["file"]
        if not file.is_file():
            return "missing"
        if sha256_of_file(file) != entry["sha256"]:
            return "changed"
        return None

    def verify(self) -> dict[int, str]:
        """Every recorded frame whose file is missing or differs from its checksum."""
        problems = {frame: self.problem(frame) for frame in sorted(self.frames)}
        return {frame: problem for frame, problem in problems.items() if problem}
