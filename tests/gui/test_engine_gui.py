# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The "CG Analytic" render engine in Debian's Blender: the list, F12, the viewport's
Rendered mode against F12 of the same view, and ``blender -b ... -E CG_ANALYTIC -a``.

One Blender run (``scenarios/engine.py``) for the window; the command line is a second,
background Blender on the .blend that run saved.
"""

import struct
import subprocess

import numpy as np
import pytest

from harness import addon_tracebacks

ENGINE = "CG_ANALYTIC"


@pytest.fixture(scope="module")
def run(gui):
    return gui.run("engine")


def png_size(path) -> tuple[int, int]:
    """``(width, height)`` from a PNG file's IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_no_traceback_from_the_addon(run):
    assert addon_tracebacks(run["log"]) == []


def test_the_engine_is_in_the_render_engine_list(run):
    assert ENGINE in run["engines"]
    assert run["engine_set"] == ENGINE


def test_f12_opens_the_render_result(run):
    """The F12 key, pressed over the 3D View (by its keycode: see
    ``driver.UI.press_key_code``), opens the render window showing the result."""
    assert run["f12_key_opened_a_window"]
    assert run["windows_opened"] == 1
    assert run["result_shown"] >= 1


def test_the_rendered_viewport_shows_the_surfaces_where_f12_does(run):
    viewport = np.load(run["out"] / run["viewport_shot"])
    f12 = np.load(run["out"] / run["f12"])
    assert viewport.shape == f12.shape
    lit_viewport = viewport.max(axis=-1) > 24
    lit_f12 = f12.max(axis=-1) > 24
    agreement = np.mean(lit_viewport == lit_f12)
    print(f"Rendered viewport vs F12: {agreement:.4f} of the pixels agree")
    assert lit_f12.mean() > 0.01
    assert agreement >= 0.99


def test_the_command_line_renders_the_frames(run, gui):
    blend = f"{gui.workdir}/out/engine/{run['blend']}"
    output = f"{gui.workdir}/out/engine/frame_####"
    command = gui.chroot.command(
        ["blender", "-b", blend, "-E", ENGINE, "-o", output, "-F", "PNG", "-a"], gui.env
    )
    completed = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stdout[-3000:] + completed.stderr[-3000:]
    for frame in (1, 2, 3):
        frame_png = run["out"] / f"frame_{frame:04d}.png"
        assert frame_png.is_file(), completed.stdout[-3000:]
        assert png_size(frame_png) == (160, 120)
    assert addon_tracebacks(completed.stdout + completed.stderr) == []
