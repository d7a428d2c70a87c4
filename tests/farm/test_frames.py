# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Frames on a local cluster of 2 worker processes: bit for bit the frames of one process.

One cluster for the module. The reference is the per-chunk command run in one process
(``python -m cg_farm chunk``). Checked: the 8 frames and their manifest, resume after an
interrupted run (only the missing, changed or stale frames are rendered again),
verification, an input fault in the middle of the run (the frames before it stay
done), and, last, a worker killed by its pid while frames are in flight.
"""

import json
import os
import signal
import sys

import pytest
from farm_helpers import FRAMES, frame_bytes, make_scene

from cg_farm import FarmInputError, FrameSettings, render_on_cluster, verify
from cg_farm.cluster import run_prefix
from cg_farm.files import sha256_of_file
from cg_farm.frames import BlendInput, ExtensionPlugin
from cg_farm.manifest import Manifest, frame_file_name


def render(client, blend, output, zip_path, **options):
    return render_on_cluster(client, blend, FRAMES, output, zip_path=zip_path, **options)


def test_two_workers_render_the_frames_of_one_process(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    summary = render(local_client, animated_blend, tmp_path, extension_zip)
    assert frame_bytes(tmp_path) == reference_frames
    assert (summary.count, summary.skipped, summary.retried) == (8, 0, 0)
    assert len(summary.workers) == 2 and all(
        w.startswith("tcp://127.0.0.1:") for w in summary.workers
    )
    manifest = json.loads((tmp_path / "cg_farm.json").read_text())
    assert sorted(map(int, manifest["frames"])) == FRAMES
    for frame, entry in manifest["frames"].items():
        assert entry["file"] == f"frame_{int(frame):04d}.png"
        assert entry["sha256"] == sha256_of_file(tmp_path / entry["file"])
        assert entry["settings"] == {"renderer": "engine", "render_pass": None}
    assert len({entry["scene"] for entry in manifest["frames"].values()}) == 1
    assert verify(tmp_path) == {}


def test_resume_after_an_interrupted_run_renders_only_what_is_missing(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    written = []

    def interrupt(frames):
        written.extend(frames)
        if len(written) >= 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        render(local_client, animated_blend, tmp_path, extension_zip, on_chunk_done=interrupt)
    done = frame_bytes(tmp_path)
    assert 3 <= len(done) < 8 and not [name for name in done if name.endswith(".partial")]
    assert all(reference_frames[name] == data for name, data in done.items())

    summary = render(local_client, animated_blend, tmp_path, extension_zip)
    assert (summary.count, summary.skipped) == (8 - len(done), len(done))
    assert frame_bytes(tmp_path) == reference_frames

    # a deleted frame and a changed one are rendered again, and only they
    (tmp_path / "frame_0002.png").unlink()
    (tmp_path / "frame_0006.png").write_bytes(b"not the frame")
    assert verify(tmp_path) == {2: "missing", 6: "changed"}
    summary = render(local_client, animated_blend, tmp_path, extension_zip)
    assert (summary.count, summary.skipped) == (2, 6)
    assert frame_bytes(tmp_path) == reference_frames
    assert verify(tmp_path) == {}


def test_other_settings_make_every_frame_stale(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    render(local_client, animated_blend, tmp_path, extension_zip)
    summary = render(
        local_client,
        animated_blend,
        tmp_path,
        extension_zip,
        settings=FrameSettings("render_surfaces", "DEPTH"),
    )
    assert (summary.count, summary.skipped) == (8, 0)
    assert all(frame_bytes(tmp_path)[name] != data for name, data in reference_frames.items())


def test_an_input_fault_mid_run_stops_it_and_keeps_the_frames_done(
    local_client, extension_zip, tmp_path
):
    # from frame 8: a worker starts the last frame only after its earlier ones, so some
    # frames are written before the fault, however the tasks are spread
    blend = make_scene(tmp_path / "panoramic.blend", "--panoramic-from", "8")
    output = tmp_path / "out"
    with pytest.raises(FarmInputError, match=r"panoramic\.blend, frame 8: The camera .* panoramic"):
        render(local_client, blend, output, extension_zip)
    files = frame_bytes(output)
    assert files and not [name for name in files if name.endswith(".partial")]
    assert set(files) <= {f"frame_{frame:04d}.png" for frame in range(1, 8)}
    assert verify(output) == {}
    assert sorted(json.loads((output / "cg_farm.json").read_text())["frames"]) == sorted(
        str(int(name[6:10])) for name in files
    )


def test_frames_outside_the_scene_and_an_unreadable_blend(
    local_client, extension_zip, tmp_path, animated_blend
):
    with pytest.raises(
        FarmInputError, match=r"animated\.blend: frame 9 is outside the scene's frames 1-8"
    ):
        render_on_cluster(local_client, animated_blend, [8, 9], tmp_path, zip_path=extension_zip)
    corrupt = tmp_path / "corrupt.blend"
    corrupt.write_bytes(animated_blend.read_bytes()[:200])
    with pytest.raises(
        FarmInputError, match=r"corrupt\.blend: not a \.blend file Blender can read"
    ):
        render_on_cluster(local_client, corrupt, [1], tmp_path, zip_path=extension_zip)
    assert not list(tmp_path.glob("frame_*"))


def test_workers_can_run_a_blender_executable(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    """``--blender PATH``: the workers start PATH as Blender does it, ``-b
    --factory-startup --python cg_farm/child.py -- ...``. No Blender executable is on the
    test machine, so PATH is a stand-in that runs the script with this environment's
    ``bpy`` module, as Blender's own Python would; what is checked is the command."""
    shim = tmp_path / "blender"
    shim.write_text(
        "#!/bin/sh\n"
        '[ "$1 $2 $3" = "-b --factory-startup --python" ] || exit 3\n'
        f'script=$4; shift 4; exec "{sys.executable}" "$script" "$@"\n'
    )
    shim.chmod(0o755)
    output = tmp_path / "out"
    summary = render_on_cluster(
        local_client, animated_blend, [1, 2], output, zip_path=extension_zip, executable=str(shim)
    )
    assert summary.count == 2
    assert frame_bytes(output) == {
        name: reference_frames[name] for name in ("frame_0001.png", "frame_0002.png")
    }


def test_a_blender_child_killed_mid_run_is_started_again(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    """Blender itself dies (a crash, say), not the worker: the task it died in (if any)
    fails and runs again, the worker starts a new Blender for its next request, and the
    frames are the same."""

    plugin = ExtensionPlugin(extension_zip.name, extension_zip.read_bytes()).name

    def child_pids():  # the Blender child of this run's plugin, on each worker
        from cg_farm.frames import _children

        return _children[plugin].process.pid if plugin in _children else None

    killed = []

    def kill_a_child(frames):
        if not killed:
            pid = sorted(local_client.run(child_pids).values())[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    summary = render(
        local_client, animated_blend, tmp_path, extension_zip, on_chunk_done=kill_a_child
    )
    assert killed and summary.count == 8
    assert frame_bytes(tmp_path) == reference_frames
    # the killed child's worker may have had no frame left to render: a request on
    # each worker is the next request it gets either way
    blend = BlendInput.read(animated_blend)

    def ask_the_child():
        from cg_farm.blender import local_copy
        from cg_farm.frames import _children

        path = local_copy(blend.name, blend.sha256, blend.data)
        return _children[plugin].call("scene_info", path, blend.name)["frame_end"]

    assert list(local_client.run(ask_the_child).values()) == [8, 8]
    alive = list(local_client.run(child_pids).values())
    assert killed[0] not in alive and None not in alive and len(alive) == 2


def test_a_worker_killed_mid_run_costs_only_its_chunk(
    local_client, animated_blend, extension_zip, reference_frames, tmp_path
):
    pids = local_client.run(os.getpid)
    killed = []

    def kill_one(frames):
        if not killed:
            address = sorted(pids)[0]
            os.kill(pids[address], signal.SIGKILL)
            killed.append(address)

    summary = render(local_client, animated_blend, tmp_path, extension_zip, on_chunk_done=kill_one)
    assert killed
    assert frame_bytes(tmp_path) == reference_frames
    assert summary.count == 8 and summary.retried >= 1
    assert verify(tmp_path) == {}
    # the nanny starts a new worker in its place, with its own Blender
    local_client.wait_for_workers(2, timeout=60)
    assert os.getpid() not in local_client.run(os.getpid).values()


def test_manifests_of_chunk_commands_running_at_once_keep_each_others_frames(tmp_path):
    first, second = Manifest(tmp_path), Manifest(tmp_path)  # both read an empty folder
    for manifest, frames in ((first, (1, 2)), (second, (3,))):
        for frame in frames:
            (tmp_path / frame_file_name(frame)).write_bytes(b"%d" % frame)
            entry = {
                "file": frame_file_name(frame),
                "sha256": sha256_of_file(tmp_path / frame_file_name(frame)),
            }
            manifest.record(frame, entry)
    first.save()
    second.save()
    assert sorted(Manifest(tmp_path).frames) == [1, 2, 3]
    assert verify(tmp_path) == {}
    (tmp_path / "cg_farm.json").write_text('{"format": 99}')
    with pytest.raises(FarmInputError, match="not a cg_farm manifest"):
        Manifest(tmp_path)


def test_a_run_prefix_is_what_dask_groups_the_run_s_tasks_by():
    from dask.utils import key_split

    prefixes = {run_prefix("frames") for _ in range(20)}
    assert len(prefixes) == 20
    assert all(key_split(f"{prefix}-12-12") == prefix for prefix in prefixes)
