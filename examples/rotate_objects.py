# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Rotate objects of a .blend file by quaternions from a JSON list; print their orientations.

    .venv/bin/python examples/rotate_objects.py rotations.json demo_scenes/quaternion_slerp.blend
    blender --background --python examples/rotate_objects.py -- rotations.json FILE.blend

The JSON is a list of rotations applied in order, each
``{"object": "Name", "quaternion": [w, x, y, z]}`` (or ``"objects": [...]`` to turn
several about their median point). Each runs ``cg_geometry.rotate_quaternion``, so it
works in any rotation mode, with parents, delta transforms and locks. The output lists
every rotated object's world orientation (w, x, y, z), location and rotation channel.
``--save`` writes the rotated file.
"""

import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tools"))
import headless


def parse_args():
    parser = headless.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("rotations", type=pathlib.Path, help="JSON list of rotations")
    parser.add_argument("blend", type=pathlib.Path, help="the .blend file to open")
    parser.add_argument("--orientation", choices=("GLOBAL", "LOCAL"), default="GLOBAL")
    parser.add_argument(
        "--pivot",
        choices=("MEDIAN_POINT", "INDIVIDUAL_ORIGINS", "CURSOR", "ACTIVE_ELEMENT"),
        default="MEDIAN_POINT",
    )
    parser.add_argument("--output", type=pathlib.Path, help="write the JSON here, not stdout")
    parser.add_argument("--save", type=pathlib.Path, help="save the rotated file here")
    return parser.parse_args(headless.script_args())


def read_rotations(path: pathlib.Path) -> list[tuple[list[str], list[float]]]:
    """``(object names, quaternion)`` per entry of the JSON list."""
    entries = json.loads(path.read_text(encoding="utf-8"))
    if not isinstance(entries, list):
        raise SystemExit("rotate_objects: the JSON must be a list of rotations")
    rotations = []
    for number, entry in enumerate(entries, start=1):
        names = entry.get("objects") or [entry.get("object")]
        quaternion = entry.get("quaternion")
        if None in names or not isinstance(quaternion, list) or len(quaternion) != 4:
            raise SystemExit(
                f'rotate_objects: entry {number} needs "object" (or "objects") and '
                f'"quaternion": [w, x, y, z]'
            )
        rotations.append((names, [float(c) for c in quaternion]))
    return rotations


def rotate(bpy, names, quaternion, orientation, pivot) -> None:
    """Select the named objects and turn them with the extension's operator."""
    missing = [name for name in names if name not in bpy.data.objects]
    if missing:
        raise SystemExit(f"rotate_objects: no object {', '.join(missing)} in the file")
    objects = [bpy.data.objects[name] for name in names]
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = objects[0]
    bpy.ops.cg_geometry.rotate_quaternion(
        input_mode="QUATERNION", quaternion=quaternion, orientation=orientation, pivot=pivot
    )


def state(obj) -> dict:
    channel = {
        "QUATERNION": obj.rotation_quaternion,
        "AXIS_ANGLE": obj.rotation_axis_angle,
    }.get(obj.rotation_mode, obj.rotation_euler)
    return {
        "object": obj.name,
        "world_quaternion": list(obj.matrix_world.to_quaternion()),
        "location": list(obj.matrix_world.translation),
        "rotation_mode": obj.rotation_mode,
        "rotation": list(channel),
    }


def main() -> int:
    args = parse_args()
    rotations = read_rotations(args.rotations)
    with headless.log_to_stderr():  # stdout holds the JSON only
        bpy = headless.start(args.zip)
        bpy.ops.wm.open_mainfile(filepath=str(args.blend))
        if bpy.context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        try:
            for names, quaternion in rotations:
                rotate(bpy, names, quaternion, args.orientation, args.pivot)
        except RuntimeError as error:  # the operator's ERROR report
            print(f"rotate_objects: {error}", file=sys.stderr)
            return 1
        bpy.context.view_layer.update()
        rotated = dict.fromkeys(name for names, _ in rotations for name in names)
        states = [state(bpy.data.objects[name]) for name in rotated]
        if args.save:
            bpy.ops.wm.save_as_mainfile(filepath=str(args.save), copy=True)
    text = json.dumps(states, indent=2) + "\n"
    headless.write_output(text, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
