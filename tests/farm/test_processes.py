# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The command line against a real cluster: ``dask scheduler`` and two ``dask worker``
processes on 127.0.0.1, as a user starts them on a farm.

``python -m cg_farm render --scheduler tcp://127.0.0.1:PORT`` renders the 8 frames bit
for bit as one process does, and ``cast`` casts a ray batch as one process does; both
print the dashboard's address, a progress bar and the summary. Then a scheduler and a
worker that speak TLS only (certificates made with ``openssl`` for 127.0.0.1): the
command with the client's certificate casts through them, and one with a certificate
of another CA is refused (status 2, within its timeout). Every process is ended by the
test, every wait is bounded.
"""

import os
import shutil
import socket
import subprocess
import sys

import numpy as np
import pytest
from farm_helpers import ROOT, TIMEOUT, farm, frame_bytes

from addon.geometry import cast_scene
from cg_farm.scene_file import build_surfaces, read_scene


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def start(*args) -> subprocess.Popen:
    environment = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen(
        [sys.executable, "-m", "dask", *args],
        cwd=ROOT,
        env=environment,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


@pytest.fixture(scope="module")
def scheduler_address():
    """A scheduler and two workers of one thread, each its own process, on 127.0.0.1."""
    from distributed import Client

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    processes = [
        start(
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--dashboard-address",
            "127.0.0.1:0",
        )
    ]
    try:
        for name in ("worker-a", "worker-b"):
            worker = ("worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--name", name)
            processes.append(start(*worker, "--no-dashboard", "--no-nanny"))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=120)
        yield address
    finally:
        stop(processes)


def stop(processes: list[subprocess.Popen]) -> None:
    """End the workers first (each ends its Blender child), then the scheduler."""
    for process in reversed(processes):
        process.terminate()
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def test_frames_through_a_scheduler_and_two_worker_processes(
    scheduler_address, animated_blend, extension_zip, reference_frames, tmp_path
):
    completed = farm(
        "render", animated_blend, "--frames", "1-8", "--output", tmp_path, "--zip", extension_zip,
        "--scheduler", scheduler_address, "--timeout", "30",
    )  # fmt: skip
    assert completed.returncode == 0, completed.stderr
    assert frame_bytes(tmp_path) == reference_frames
    assert completed.stderr.startswith("dashboard: http://127.0.0.1:")
    assert "frames 8/8 [" in completed.stderr
    summary = completed.stdout.strip().splitlines()[-1]
    assert summary.startswith("8 frames in ") and summary.endswith("2 workers"), summary


def test_rays_through_a_scheduler_and_two_worker_processes(scheduler_address, tmp_path):
    random = np.random.default_rng(11)
    np.savez(
        tmp_path / "scene.npz",
        sphere_centers=random.uniform(-4, 4, (30, 3)),
        sphere_radii=random.uniform(0.3, 1.0, 30),
    )
    rays = np.hstack([random.uniform(-5, 5, (50_000, 3)), random.normal(size=(50_000, 3))])
    np.save(tmp_path / "rays.npy", rays)
    completed = farm(
        "cast", tmp_path / "scene.npz", tmp_path / "rays.npy", "--output", tmp_path / "out",
        "--chunk", "6000", "--scheduler", scheduler_address, "--timeout", "30",
        timeout=TIMEOUT,
    )  # fmt: skip
    assert completed.returncode == 0, completed.stderr
    reference = cast_scene(
        build_surfaces(read_scene(tmp_path / "scene.npz")), rays[:, :3], rays[:, 3:]
    )
    for name in ("t", "index", "group", "point", "normal"):
        written = np.load(tmp_path / "out" / f"{name}.npy")
        assert written.tobytes() == np.ascontiguousarray(getattr(reference, name)).tobytes(), name
    summary = completed.stdout.strip().splitlines()[-1]
    assert (
        summary.startswith("50,000 rays in ")
        and f"{np.count_nonzero(reference.index >= 0):,} hit" in summary
    )


def openssl(*args, cwd) -> None:
    subprocess.run(
        ["openssl", *map(str, args)], cwd=cwd, check=True, capture_output=True, timeout=60
    )


def self_signed(folder, name: str) -> None:
    """``name.pem`` and ``name.key``: a self-signed certificate (a CA, or a stranger)."""
    subject = f"/CN={name}"
    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key",
            "-out", f"{name}.pem", "-days", "1", "-subj", subject, cwd=folder)  # fmt: skip


@pytest.fixture(scope="module")
def tls_files(tmp_path_factory):
    """A CA and one certificate it signed for 127.0.0.1 (scheduler, worker and client)."""
    if shutil.which("openssl") is None:
        pytest.skip("no openssl to make the test certificates")
    folder = tmp_path_factory.mktemp("tls")
    self_signed(folder, "ca")
    openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", "node.key", "-out", "node.csr",
            "-subj", "/CN=127.0.0.1", cwd=folder)  # fmt: skip
    (folder / "san.cnf").write_text("subjectAltName=IP:127.0.0.1\n")
    openssl("x509", "-req", "-in", "node.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
            "-CAcreateserial", "-out", "node.pem", "-days", "1", "-extfile", "san.cnf",
            cwd=folder)  # fmt: skip
    return folder


def tls_options(folder, ca: str, name: str) -> list[str]:
    return ["--tls-ca-file", f"{folder / ca}.pem", "--tls-cert", f"{folder / name}.pem",
            "--tls-key", f"{folder / name}.key"]  # fmt: skip


def test_rays_through_a_tls_scheduler(tls_files, tmp_path):
    port = free_port()
    address = f"tls://127.0.0.1:{port}"
    tls = tls_options(tls_files, "ca", "node")
    scheduler = ("scheduler", "--host", "127.0.0.1", "--port", str(port), "--protocol", "tls")
    worker = ("worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny")
    processes = [start(*scheduler, "--no-dashboard", *tls)]
    try:
        processes.append(start(*worker, "--no-dashboard", *tls))
        np.savez(tmp_path / "scene.npz", sphere_centers=[[0.0, 0.0, 5.0]], sphere_radii=[1.0])
        np.save(tmp_path / "rays.npy", np.tile([0.0, 0.0, 0.0, 0.0, 0.0, 1.0], (1000, 1)))
        cast = ("cast", tmp_path / "scene.npz", tmp_path / "rays.npy", "--output", tmp_path / "out",
                "--scheduler", address)  # fmt: skip
        completed = farm(*cast, "--timeout", "60", *tls)
        assert completed.returncode == 0, completed.stderr
        assert (np.load(tmp_path / "out" / "t.npy") == 4.0).all()
        assert completed.stdout.strip().splitlines()[-1].startswith("1,000 rays in ")
        # a client whose certificate the cluster's CA did not sign is turned away
        self_signed(tmp_path, "stranger")
        refused = farm(*cast, "--timeout", "3", *tls_options(tmp_path, "stranger", "stranger"))
        assert refused.returncode == 2 and "Traceback" not in refused.stderr
        assert f"cg_farm: error: scheduler {address} did not answer within 3 s" in refused.stderr
    finally:
        stop(processes)
