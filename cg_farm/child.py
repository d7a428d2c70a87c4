# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The entry point of a worker's Blender child process (:mod:`.worker_blender`).

python -m cg_farm.child ZIP THREADS REQUEST_FD REPLY_FD
blender -b --factory-startup --python cg_farm/child.py -- ZIP THREADS REQUEST_FD REPLY_FD
"""

import os
import pathlib
import sys

if __package__ in (None, ""):  # run as a script by a Blender executable
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
    from cg_farm.blender import serve
else:
    from .blender import serve


def main(argv: list[str]) -> None:
    zip_path, threads, request_fd, reply_fd = argv
    try:
        with open(int(request_fd), "rb") as requests, open(int(reply_fd), "wb") as replies:
            serve(zip_path, int(threads), requests, replies)
    except BrokenPipeError:  # the worker is gone (killed, say): nobody to answer
        os._exit(0)  # at once: not even the reply pipe's last flush at exit


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:])
