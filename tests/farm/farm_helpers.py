# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Helpers of the farm's tests: subprocesses with a bound, scenes, frame folders."""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE_SCRIPT = pathlib.Path(__file__).with_name("animated_scene.py")
FRAMES = list(range(1, 9))
# Bound on every subprocess of these tests (seconds).
TIMEOUT = 240


def run_python(*args, timeout=TIMEOUT, check=True, **kwargs) -> subprocess.CompletedProcess:
    """This environment's python with ``args`` in the repository, output captured."""
    return subprocess.run(
        [sys.executable, *map(str, args)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=check,
        **kwargs,
    )


def farm(*args, timeout=TIMEOUT) -> subprocess.CompletedProcess:
    """``python -m cg_farm ARGS`` (not checked: the tests look at its status)."""
    return run_python("-m", "cg_farm", *args, timeout=timeout, check=False)


def make_scene(path: pathlib.Path, *options) -> pathlib.Path:
    run_python(SCENE_SCRIPT, path, *options)
    return path


def frame_bytes(folder: pathlib.Path) -> dict[str, bytes]:
    """Every file of ``folder`` but the manifest and its lock, by name."""
    manifest = ("cg_farm.json", "cg_farm.json.lock")
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.name not in manifest}
