# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Files that are whole or absent: written under a temporary name, then renamed.

A process killed while writing leaves at most a ``.partial`` file beside the target,
which the next run overwrites; the target itself is only ever the complete content
(``os.replace`` is atomic within a folder). Nothing is forced to the disk (no
``fsync``): a crash of the whole machine can lose what its file system had not yet
written, and the manifest's checksums find such a frame (``verify``, resume).
"""

import hashlib
import os
import pathlib

from .errors import FarmInputError

PARTIAL = ".partial"
_BLOCK = 1 << 20


def write_whole(path: pathlib.Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through ``path.partial`` and a rename."""
    partial = path.with_name(path.name + PARTIAL)
    partial.write_bytes(data)
    os.replace(partial, path)


def sha256_of_file(path: pathlib.Path) -> str:
    """The SHA-256 of the file at ``path``, in hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        while block := stream.read(_BLOCK):
            digest.update(block)
    return digest.hexdigest()


def sha256_of_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def writable_folder(path) -> pathlib.Path:
    """``path`` as a folder the farm can write into (made if missing), or
    :class:`FarmInputError` saying why not."""
    folder = pathlib.Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise FarmInputError(f"output folder {folder}: {error.strerror or error}") from None
    if not folder.is_dir():
        raise FarmInputError(f"output folder {folder}: not a folder")
    probe = folder / f".cg_farm_probe_{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as error:
        raise FarmInputError(f"output folder {folder} is not writable: {error.strerror}") from None
    return folder


def readable_file(path, what: str) -> pathlib.Path:
    """``path`` as an existing readable file, or :class:`FarmInputError` naming ``what``."""
    file = pathlib.Path(path)
    if not file.is_file():
        raise FarmInputError(f"{what} {file}: no such file")
    if not os.access(file, os.R_OK):
        raise FarmInputError(f"{what} {file}: not readable")
    return file
