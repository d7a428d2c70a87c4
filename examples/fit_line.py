# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Fit a least-squares line to the vertices of meshes in a .blend file and print JSON.

    .venv/bin/python examples/fit_line.py demo_scenes/line_fit.blend --object Samples
    blender --background --python examples/fit_line.py -- demo_scenes/line_fit.blend

The meshes (default: the active object) enter Edit Mode with every vertex selected and
``cg_geometry.fit_line`` runs on them, in world space, exactly as the Fit Line button
does. The JSON holds the panel's result: equation, point and direction, residuals and,
for y = ax + b, the slope, intercept, angle and R². ``--save`` keeps the file with the
"Fitted Line" object.
"""

import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tools"))
import headless


def parse_args():
    parser = headless.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("blend", type=pathlib.Path, help="the .blend file to open")
    parser.add_argument("--object", nargs="+", help="mesh objects to fit (default: active)")
    parser.add_argument("--method", choices=("ORTHOGONAL", "LEAST_SQUARES"), default="ORTHOGONAL")
    parser.add_argument("--plane", choices=("XY", "XZ", "YZ"), default="XY")
    parser.add_argument("--space", choices=("GLOBAL", "LOCAL"), default="GLOBAL")
    parser.add_argument("--residual-edges", action="store_true", help="edges point → line")
    parser.add_argument("--output", type=pathlib.Path, help="write the JSON here, not stdout")
    parser.add_argument("--save", type=pathlib.Path, help="save the file with the result")
    return parser.parse_args(headless.script_args())


def select_meshes(bpy, names):
    """Edit Mode on the named meshes (or the active one), every vertex selected."""
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    objects = [bpy.data.objects[name] for name in names] if names else [bpy.context.object]
    if not objects or any(obj is None or obj.type != "MESH" for obj in objects):
        raise SystemExit("fit_line: name mesh objects with --object (no active mesh)")
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = objects[0]
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    return objects


def result(fit, objects) -> dict:
    """The fit stored in ``scene.cg_geometry.line_fit``, as plain JSON values."""
    values = {
        "objects": [obj.name for obj in objects],
        "method": fit.result_method,
        "points": fit.point_count,
        "equation": fit.equation,
        "point": list(fit.point),
        "direction": list(fit.direction),
        "rms_residual": fit.rms_residual,
        "max_residual": fit.max_residual,
    }
    if fit.result_method == "LEAST_SQUARES":
        values.update(
            plane=fit.result_plane,
            space=fit.result_space,
            slope=fit.slope,
            intercept=fit.intercept,
            angle_degrees=fit.angle,
            r_squared=fit.r_squared,
        )
    else:
        values["eigenvalue_ratio"] = fit.eigenvalue_ratio
    return values


def main() -> int:
    args = parse_args()
    with headless.log_to_stderr():  # stdout holds the JSON only
        bpy = headless.start(args.zip)
        bpy.ops.wm.open_mainfile(filepath=str(args.blend))
        objects = select_meshes(bpy, args.object)
        try:
            bpy.ops.cg_geometry.fit_line(
                method=args.method,
                plane=args.plane,
                space=args.space,
                residual_edges=args.residual_edges,
            )
        except RuntimeError as error:  # the operator's ERROR report
            print(f"fit_line: {error}", file=sys.stderr)
            return 1
        fit = result(bpy.context.scene.cg_geometry.line_fit, objects)
        if args.save:
            bpy.ops.object.mode_set(mode="OBJECT")
            bpy.ops.wm.save_as_mainfile(filepath=str(args.save), copy=True)
    text = json.dumps(fit, indent=2) + "\n"
    headless.write_output(text, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
