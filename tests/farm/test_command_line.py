# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""``python -m cg_farm`` on bad input: one clear line, exit status 2, no traceback.

The command's ``main`` runs in this process for most cases (each is refused before any
cluster starts); a few run the real command in a subprocess, for its exit status. A
scheduler that does not answer is refused within its ``--timeout``.
"""

import socket
import time
import zipfile

import numpy as np
import pytest
from farm_helpers import farm

from cg_farm.__main__ import main


class Ran:
    """What a command run in this process returned and wrote."""

    def __init__(self, capsys, *args):
        self.returncode = main([str(arg) for arg in args])
        self.stdout, self.stderr = capsys.readouterr()


def refused(completed, *fragments) -> str:
    """The one error line of ``completed``, checked: status 2, no traceback, no output."""
    assert completed.returncode == 2, (completed.returncode, completed.stderr)
    assert "Traceback" not in completed.stderr
    lines = [line for line in completed.stderr.splitlines() if line.startswith("cg_farm: error: ")]
    assert len(lines) == 1, completed.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize(
    ("frames", "message"),
    [
        ("", "'' is not a frame or A-B"),
        ("9-3", "the range 9-3 is reversed"),
        ("1-x", "'1-x' is not a frame or A-B"),
        ("1,,2", "'' is not a frame or A-B"),
    ],
)
def test_bad_frame_ranges(capsys, animated_blend, extension_zip, tmp_path, frames, message):
    completed = Ran(
        capsys,
        "render",
        animated_blend,
        "--frames",
        frames,
        "--output",
        tmp_path,
        "--zip",
        extension_zip,
    )
    refused(completed, message)
    assert not list(tmp_path.iterdir())


def test_a_missing_blend_and_a_file_that_is_not_one(extension_zip, tmp_path):
    output = tmp_path / "out"
    missing = tmp_path / "missing.blend"
    refused(
        farm("render", missing, "--frames", "1", "--output", output, "--zip", extension_zip),
        str(missing),
        "no such file",
    )
    text = tmp_path / "notes.blend"
    text.write_text("not a blend file")
    refused(
        farm("chunk", text, "--frames", "1", "--output", output, "--zip", extension_zip),
        str(text),
        "not a .blend file",
    )
    assert not output.exists()


def test_an_output_folder_that_cannot_be_written(capsys, animated_blend, extension_zip, tmp_path):
    blocker = tmp_path / "a file"
    blocker.write_text("")
    output = blocker / "frames"
    refused(
        Ran(
            capsys,
            "render",
            animated_blend,
            "--frames",
            "1",
            "--output",
            output,
            "--zip",
            extension_zip,
        ),
        f"output folder {output}",
    )


def test_a_zip_that_is_not_the_extension(capsys, animated_blend, tmp_path):
    other = tmp_path / "other.zip"
    with zipfile.ZipFile(other, "w") as archive:
        archive.writestr("blender_manifest.toml", 'id = "another_extension"\n')
    refused(
        farm("render", animated_blend, "--frames", "1", "--output", tmp_path, "--zip", other),
        "'another_extension', not 'cg_geometry'",
    )
    plain = tmp_path / "plain.zip"
    plain.write_bytes(b"PK not really")
    refused(
        farm("render", animated_blend, "--frames", "1", "--output", tmp_path, "--zip", plain),
        "not a Blender extension",
    )
    assert not list(tmp_path.glob("frame_*"))


def test_a_scheduler_that_does_not_answer(animated_blend, extension_zip, tmp_path):
    with socket.socket() as probe:  # a free port on the loopback: nothing listens there
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    started = time.perf_counter()
    completed = farm(
        "render", animated_blend, "--frames", "1", "--output", tmp_path, "--zip", extension_zip,
        "--scheduler", address, "--timeout", "2",
    )  # fmt: skip
    refused(completed, f"scheduler {address} did not answer within 2 s")
    assert time.perf_counter() - started < 30
    refused(
        farm("cast", "s.npz", "r", "--output", tmp_path, "--scheduler", "tls://127.0.0.1:1"),
        "no such file",
    )


def test_bad_cluster_and_chunk_options(capsys, animated_blend, extension_zip, tmp_path):
    render = (
        "render",
        animated_blend,
        "--frames",
        "1",
        "--output",
        tmp_path,
        "--zip",
        extension_zip,
    )
    refused(Ran(capsys, *render, "--chunk", "0"), "--chunk must be at least 1 frame, not 0")
    refused(Ran(capsys, *render, "--pass", "DEPTH"), "--pass is for --renderer render_surfaces")
    refused(Ran(capsys, *render, "--workers", "0"), "--workers must be at least 1, not 0")
    refused(
        Ran(capsys, *render, "--scheduler", "tls://127.0.0.1:1"),
        "a tls:// address needs --tls-ca-file",
    )
    refused(
        Ran(capsys, *render, "--tls-ca-file", tmp_path / "ca.pem"),
        "TLS needs --tls-ca-file and --tls-cert",
    )
    missing = tmp_path / "ca.pem"
    refused(
        Ran(
            capsys,
            *render,
            "--scheduler",
            "tls://127.0.0.1:1",
            "--tls-ca-file",
            missing,
            "--tls-cert",
            missing,
        ),
        f"TLS CA file {missing}: no such file",
    )
    assert not list(tmp_path.glob("frame_*"))


def test_bad_scene_and_ray_files(capsys, tmp_path):
    rays = tmp_path / "rays"
    rays.mkdir()
    np.save(rays / "origins.npy", np.zeros((4, 3)))
    np.save(rays / "directions.npy", np.ones((4, 3)))
    scene = tmp_path / "scene.npz"
    output = tmp_path / "out"

    def cast(scene_arrays, rays_path=rays):
        np.savez(scene, **scene_arrays)
        return Ran(capsys, "cast", scene, rays_path, "--output", output)

    good = {"sphere_centers": np.zeros((2, 3)), "sphere_radii": np.ones(2)}
    refused(
        cast({**good, "sphere_centers": np.zeros((2, 2))}),
        "sphere_centers has shape (2, 2), not (N, 3)",
    )
    refused(cast({**good, "sphere_radii": np.array(["a", "b"])}), "sphere_radii has dtype <U1")
    refused(
        cast({**good, "sphere_radii": np.array([1.0, np.nan])}),
        "sphere_radii[1] is NaN or infinite",
    )
    refused(cast({**good, "sphere_radii": np.array([1.0, -1.0])}), f"scene {scene}:")
    refused(cast({"sphere_centers": np.zeros((2, 3))}), "sphere_centers needs sphere_radii too")
    refused(cast({**good, "cubes": np.zeros(3)}), "unknown array 'cubes'")
    refused(cast({"sphere_centers": np.zeros((0, 3)), "sphere_radii": np.zeros(0)}), "no surface")
    scene.write_text("not an npz")
    refused(Ran(capsys, "cast", scene, rays, "--output", output), f"scene {scene}: not a .npz file")

    np.save(rays / "directions.npy", np.ones((4, 3), dtype=np.float32))
    refused(cast(good), f"rays {rays / 'directions.npy'}: float32 (4, 3), not float64 (N, 3)")
    np.save(rays / "directions.npy", np.ones((5, 3)))
    refused(cast(good), "origins and directions differ in length")
    refused(cast(good, tmp_path / "none.npy"), "no such file")
    assert not output.exists()
