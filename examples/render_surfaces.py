# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Render the analytic surfaces of a .blend file to a PNG, one exact ray per pixel.

    .venv/bin/python examples/render_surfaces.py demo_scenes/quadrics.blend --output quadrics.png
    blender --background --python examples/render_surfaces.py -- FILE.blend --output OUT.png

The scene camera sees every visible sphere Empty, ellipsoid, quadric and point cloud
point, intersected analytically (``render_surfaces``, the script side of
``cg_geometry.render_surfaces``). ``--pass`` picks what the image shows: Lambert shading
lit from the camera, depth, the world normal or a false colour per object. The
resolution is the scene's unless ``--resolution`` is given. A JSON summary goes to
stdout: size, pixels hit, the objects hit and the time.
"""

import importlib
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tools"))
import headless


def parse_args():
    parser = headless.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("blend", type=pathlib.Path, help="the .blend file to render")
    parser.add_argument("--output", type=pathlib.Path, required=True, help="PNG to write")
    parser.add_argument(
        "--pass",
        dest="render_pass",
        choices=("LAMBERT", "DEPTH", "NORMAL", "INDEX"),
        default="LAMBERT",
    )
    parser.add_argument("--resolution", type=int, nargs=2, metavar=("WIDTH", "HEIGHT"))
    return parser.parse_args(headless.script_args())


def main() -> int:
    args = parse_args()
    with headless.log_to_stderr():  # stdout holds the JSON only
        bpy = headless.start(args.zip)
        api = importlib.import_module(f"{headless.EXTENSION_MODULE}.addon.api")
        bpy.ops.wm.open_mainfile(filepath=str(args.blend))
        settings = bpy.context.scene.render
        if args.resolution:
            settings.resolution_x, settings.resolution_y = args.resolution
            settings.resolution_percentage = 100
        try:
            result = api.render_surfaces(
                bpy.context, render_pass=args.render_pass, filepath=str(args.output.resolve())
            )
        except api.USER_ERRORS as error:
            print(f"render_surfaces: {error}", file=sys.stderr)
            return 1
    summary = {
        "output": str(args.output),
        "pass": result.render_pass,
        "width": result.width,
        "height": result.height,
        "hit_pixels": result.hit_pixels,
        "objects": list(result.objects),
        "seconds": result.seconds,
    }
    sys.stdout.write(json.dumps(summary, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
