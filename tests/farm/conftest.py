# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Fixtures of the farm's tests: scenes, the one-process reference, loopback clusters.

Every cluster listens on 127.0.0.1 only, every wait has a bound, and the Blender work
happens in subprocesses and worker processes (this process never imports ``bpy`` for
these tests). Frames are tiny (32 × 24) so that the 2-core test machine renders them
in milliseconds; what is checked is the farm, not the render.
"""

import os
import pathlib

import pytest
from farm_helpers import FRAMES, farm, frame_bytes, make_scene


def pytest_collection_modifyitems(config, items):
    """The ``farm_long`` runs only when asked for (``-m farm_long``)."""
    if "farm_long" in (config.option.markexpr or ""):
        return
    skip = pytest.mark.skip(reason="a long run: pytest -m farm_long tests/farm")
    for item in items:
        if item.get_closest_marker("farm_long"):
            item.add_marker(skip)


@pytest.fixture(scope="session")
def animated_blend(tmp_path_factory) -> pathlib.Path:
    """8 frames of 12 moving spheres at 32 × 24."""
    return make_scene(tmp_path_factory.mktemp("scene") / "animated.blend")


@pytest.fixture(scope="session")
def reference_frames(animated_blend, extension_zip, tmp_path_factory) -> dict[str, bytes]:
    """The 8 frames rendered in one process (``python -m cg_farm chunk``)."""
    output = tmp_path_factory.mktemp("reference")
    completed = farm(
        "chunk", animated_blend, "--frames", "1-8", "--output", output, "--zip", extension_zip
    )
    assert completed.returncode == 0, completed.stderr
    frames = frame_bytes(output)
    assert sorted(frames) == [f"frame_{frame:04d}.png" for frame in FRAMES]
    assert len(set(frames.values())) == len(FRAMES), "the frames of the scene should differ"
    return frames


@pytest.fixture(scope="module")
def local_client():
    """A ``LocalCluster`` of 2 worker processes of 1 thread on 127.0.0.1, per module."""
    os.environ.setdefault("DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT", "30s")
    from cg_farm.cluster import connect

    with connect(workers=2) as client:
        client.wait_for_workers(2, timeout=60)
        yield client
