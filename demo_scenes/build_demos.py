# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Build the demo .blend files and the README pictures, headless.

    .venv/bin/python demo_scenes/build_demos.py --zip dist/cg_geometry-*.zip
    blender --background --python demo_scenes/build_demos.py -- --zip dist/...zip

Each demo is a module in ``demo_scenes/`` (listed in ``DEMO_MODULES``) with ``set_up()``,
which builds its scene from the empty file, and ``build(blend_dir, image_dir)``, which
sets it up, saves ``<name>.blend`` and then writes its pictures (running the tool first,
so the saved file is the one ready to try). It prints the path of each file it wrote on
stdout; Blender's log goes to stderr.

The files go to ``build/demo/`` (``build/demo/images/`` for the pictures), outside the
tracked tree: a .blend file records memory addresses, so no two saves of the same scene
are the same bytes. ``--committed`` writes the committed copies instead,
``demo_scenes/*.blend`` and ``docs/images/`` (``make demo-update``), for a change to a
demo. The pictures carry no time stamps or paths, so the same pixels are the same file.
The committed files are reproducible from this script: ``tests/blender/test_demo_scenes.py``
compares each with a fresh build, and ``tests/test_demo_build.py`` the pictures.
"""

import importlib
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path[:0] = [str(ROOT / "tools"), str(HERE)]

import headless  # noqa: E402

# One module per demo, in the order they are built.
DEMO_MODULES = (
    "overview",
    "ray_spheres",
    "ray_ellipsoid",
    "quadrics",
    "ray_point_cloud",
    "ray_queries",
    "closest_points",
    "barycentric",
    "quaternion_slerp",
    "line_fit",
    "shape_fits",
    "render_engine",
)
# Where the .blend files and the pictures go: by default, and with --committed.
OUTPUT = (ROOT / "build" / "demo", ROOT / "build" / "demo" / "images")
COMMITTED = (HERE, ROOT / "docs" / "images")


def main() -> int:
    parser = headless.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", help="build only these demos")
    parser.add_argument(
        "--committed",
        action="store_true",
        help="write the committed copies (demo_scenes/, docs/images/) instead of build/demo/",
    )
    parser.add_argument("--images", type=pathlib.Path, help="where to write the pictures")
    parser.add_argument("--blends", type=pathlib.Path, help="where to save the .blend files")
    args = parser.parse_args(headless.script_args())
    blends, images = COMMITTED if args.committed else OUTPUT
    blends, images = args.blends or blends, args.images or images
    with headless.log_to_stderr():
        bpy = headless.start(args.zip)
    for folder in (images, blends):
        folder.mkdir(parents=True, exist_ok=True)
    for name in args.only or DEMO_MODULES:
        with headless.log_to_stderr():
            bpy.ops.wm.read_homefile(use_empty=True)
            outputs = importlib.import_module(name).build(blend_dir=blends, image_dir=images)
        for path in outputs:
            print(f"wrote {path}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
