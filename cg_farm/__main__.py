# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The farm's command line (``python -m cg_farm --help``; ``docs/farm.md``).

    python -m cg_farm render FILE.blend --frames 1-250 --output DIR
    python -m cg_farm cast SCENE.npz RAYS --output DIR
    python -m cg_farm chunk FILE.blend --frames 1-10 --output DIR   (one process, no Dask)
    python -m cg_farm verify DIR

Bad input (a missing file, an empty frame range, NaN rays, a scheduler that does not
answer ...) prints one line, ``cg_farm: error: ...``, and exits with status 2; a finished
run prints the dashboard's address first and a summary at the end.
"""

import argparse
import sys

from .blender import RENDERERS
from .cluster import CONNECT_TIMEOUT, TLSFiles, connect, dashboard
from .errors import FarmInputError
from .frame_range import parse_frames
from .frames import RENDER_PASSES, FrameSettings, prepare_frames, render_here, run_frames, verify
from .rays import CHUNK, FIELDS, prepare_cast, run_cast

EXIT_INPUT = 2


def _cluster_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("cluster")
    group.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="an existing scheduler, tcp://HOST:PORT or tls://HOST:PORT (default: a local "
        "cluster on 127.0.0.1)",
    )
    group.add_argument(
        "--workers", type=int, help="worker processes of the local cluster (default: one per core)"
    )
    group.add_argument(
        "--threads-per-worker", type=int, default=1, help="threads of each local worker (default 1)"
    )
    group.add_argument(
        "--timeout",
        type=float,
        default=CONNECT_TIMEOUT,
        help=f"seconds to wait for the scheduler (default {CONNECT_TIMEOUT:g})",
    )
    group.add_argument(
        "--retries", type=int, default=2, help="reruns of a task that failed (default 2)"
    )
    group.add_argument("--tls-ca-file", help="TLS: the CA certificate the scheduler's is signed by")
    group.add_argument("--tls-cert", help="TLS: this client's certificate")
    group.add_argument("--tls-key", help="TLS: this client's private key (if not in --tls-cert)")


def parser() -> argparse.ArgumentParser:
    main = argparse.ArgumentParser(
        prog="python -m cg_farm",
        description="CG Geometry's farm: frames and ray batches on a Dask cluster.",
    )
    commands = main.add_subparsers(dest="command", required=True)

    render = commands.add_parser("render", help="render frames of a .blend on the cluster")
    chunk = commands.add_parser("chunk", help="render frames in this process (no Dask)")
    for command in (render, chunk):
        command.add_argument("blend", metavar="FILE.blend")
        command.add_argument("--frames", required=True, help="frames: 1-250, or 1-9,20,30-40")
        command.add_argument("--output", required=True, metavar="DIR")
        command.add_argument(
            "--zip", help="the extension zip (default: this machine's from make build)"
        )
        command.add_argument(
            "--renderer",
            choices=tuple(RENDERERS),
            default="engine",
            help="engine: the render engine CG Analytic, with the scene's render settings and"
            " output format (default); render_surfaces: the operator, one pass, PNG",
        )
        command.add_argument(
            "--pass", dest="render_pass", choices=RENDER_PASSES, help="render_surfaces' pass"
        )
    render.add_argument("--chunk", type=int, default=1, help="frames per task (default 1)")
    render.add_argument(
        "--blender", metavar="PATH", help="a Blender executable for the workers (default: bpy)"
    )
    _cluster_options(render)

    cast = commands.add_parser("cast", help="cast ray batches against a scene file on the cluster")
    cast.add_argument("scene", metavar="SCENE.npz")
    cast.add_argument(
        "rays",
        metavar="RAYS",
        help="a folder of origins.npy and directions.npy, or one (N, 6) .npy",
    )
    cast.add_argument("--output", required=True, metavar="DIR")
    cast.add_argument("--mode", choices=tuple(FIELDS), default="nearest")
    cast.add_argument("--chunk", type=int, default=CHUNK, help=f"rays per task (default {CHUNK})")
    _cluster_options(cast)

    check = commands.add_parser("verify", help="check the frames of DIR against its manifest")
    check.add_argument("output", metavar="DIR")
    return main


def _tls(args) -> TLSFiles | None:
    if not (args.tls_ca_file or args.tls_cert or args.tls_key):
        return None
    if not (args.tls_ca_file and args.tls_cert):
        raise FarmInputError("TLS needs --tls-ca-file and --tls-cert")
    return TLSFiles(args.tls_ca_file, args.tls_cert, args.tls_key)


def _on_cluster(args, job) -> None:
    """Run ``job(client)`` on the cluster the options name; print the dashboard's address
    and the summary."""
    if args.workers is not None and args.workers < 1:
        raise FarmInputError(f"--workers must be at least 1, not {args.workers}")
    with connect(
        args.scheduler, args.workers, args.threads_per_worker, _tls(args), args.timeout
    ) as client:
        link = dashboard(client)
        print(f"dashboard: {link or 'none (the scheduler serves no dashboard)'}", file=sys.stderr)
        summary = job(client)
    print(summary.text())


def run(args) -> int:
    if args.command == "verify":
        problems = verify(args.output)
        for frame, problem in problems.items():
            print(f"frame {frame}: {problem}")
        print(
            f"{args.output}: {'every frame is intact' if not problems else f'{len(problems)} frames are not'}"
        )
        return 1 if problems else 0
    if args.command == "chunk":
        settings = FrameSettings(args.renderer, args.render_pass)
        summary = render_here(
            args.blend, parse_frames(args.frames), args.output, args.zip, settings
        )
        print(summary.text())
        return 0
    # the input is checked before any cluster starts
    if args.command == "render":
        frames = parse_frames(args.frames)
        settings = FrameSettings(args.renderer, args.render_pass)
        job = prepare_frames(args.blend, args.output, args.zip, settings, args.chunk, args.blender)
        _on_cluster(args, lambda client: run_frames(client, job, frames, args.retries))
        return 0
    job = prepare_cast(args.scene, args.rays, args.output, args.mode, args.chunk)
    _on_cluster(args, lambda client: run_cast(client, job, args.retries))
    return 0


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        return run(args)
    except FarmInputError as error:
        print(f"cg_farm: error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("cg_farm: interrupted; the frames written so far are kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
