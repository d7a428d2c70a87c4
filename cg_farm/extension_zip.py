# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The extension zip the workers install: found, and checked to be CG Geometry's."""

import pathlib
import tomllib
import zipfile

from .errors import FarmInputError

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXTENSION_ID = "cg_geometry"


def default_zip() -> pathlib.Path | None:
    """This machine's zip as ``make build`` writes it (``dist/``), if it is there."""
    import sys

    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import extension
    finally:
        sys.path.remove(str(ROOT / "tools"))
    path = extension.zip_path(ROOT / "dist")
    return path if path.is_file() else None


def check_zip(path) -> pathlib.Path:
    """``path`` if it is a zip of the CG Geometry extension, else :class:`FarmInputError`."""
    if path is None:
        path = default_zip()
        if path is None:
            raise FarmInputError("no extension zip: run 'make build' or give --zip ZIP")
    path = pathlib.Path(path)
    if not path.is_file():
        raise FarmInputError(f"extension zip {path}: no such file")
    try:
        with zipfile.ZipFile(path) as archive:
            manifest = archive.read("blender_manifest.toml").decode("utf-8")
        extension_id = tomllib.loads(manifest).get("id")
    except (zipfile.BadZipFile, KeyError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        raise FarmInputError(
            f"extension zip {path}: not a Blender extension (no readable blender_manifest.toml)"
        ) from None
    if extension_id != EXTENSION_ID:
        raise FarmInputError(
            f"extension zip {path}: the extension {extension_id!r}, not {EXTENSION_ID!r}"
        )
    return path
