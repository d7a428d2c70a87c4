# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Barycentric weights of points read from a CSV file, on the faces of a mesh; JSON or CSV.

    .venv/bin/python examples/barycentric_csv.py points.csv demo_scenes/barycentric.blend
    blender --background --python examples/barycentric_csv.py -- points.csv FILE.blend

Each row of the input holds a world-space point ``x,y,z`` (a header row is skipped).
For each point ``cg_geometry.barycentric_weights`` runs on every face of the mesh
(default: the active object), the point projected onto each face's plane. The face
reported is the one that contains the projected point, else the nearest by distance to
its plane; its corners' vertices and weights (mean value coordinates on polygons) are
written as JSON (a list of rows) or CSV (``vertices`` and ``weights`` space-separated).
"""

import csv
import io
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tools"))
import headless

FIELDS = ("x", "y", "z", "object", "face", "inside", "distance", "vertices", "weights")


def parse_args():
    parser = headless.argument_parser(__doc__.splitlines()[0])
    parser.add_argument("points", type=pathlib.Path, help="CSV file of x,y,z rows")
    parser.add_argument("blend", type=pathlib.Path, help="the .blend file with the mesh")
    parser.add_argument("--object", help="mesh object (default: the active object)")
    parser.add_argument("--format", choices=("json", "csv"), default="json")
    parser.add_argument("--output", type=pathlib.Path, help="write here, not to stdout")
    return parser.parse_args(headless.script_args())


def read_points(path: pathlib.Path) -> list[tuple[float, float, float]]:
    """The ``x,y,z`` rows of a CSV file; a first row that is not numeric is a header."""
    points = []
    with path.open(newline="", encoding="utf-8") as stream:
        for number, row in enumerate(csv.reader(stream)):
            if not row or row[0].lstrip().startswith("#"):
                continue
            try:
                x, y, z = (float(value) for value in row[:3])
            except ValueError:
                if number == 0:
                    continue  # the header
                message = f"barycentric_csv: row {number + 1} is not x,y,z: {row}"
                raise SystemExit(message) from None
            points.append((x, y, z))
    return points


def edit_all_faces(bpy, bmesh, name):
    """Edit Mode on the mesh with every face selected and no active face, so the face
    reported is the one containing each point."""
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    obj = bpy.data.objects[name] if name else bpy.context.object
    if obj is None or obj.type != "MESH":
        raise SystemExit("barycentric_csv: name a mesh object with --object (no active mesh)")
    for other in bpy.context.view_layer.objects:
        other.select_set(other == obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="FACE")
    bpy.ops.mesh.select_all(action="SELECT")
    edit_mesh = bmesh.from_edit_mesh(obj.data)
    edit_mesh.faces.active = None
    bmesh.update_edit_mesh(obj.data)
    return obj


def weights_row(bpy, point) -> dict:
    """Weights of ``point`` on its face, from ``scene.cg_geometry.barycentric``."""
    bpy.ops.cg_geometry.barycentric_weights(source="POINT", point=point)
    face = bpy.context.scene.cg_geometry.barycentric.active
    return {
        "x": point[0],
        "y": point[1],
        "z": point[2],
        "object": face.object_name,
        "face": face.face,
        "inside": face.inside,
        "distance": face.distance,
        "vertices": [corner.vertex for corner in face.corners],
        "weights": [corner.weight for corner in face.corners],
    }


def as_csv(rows) -> str:
    stream = io.StringIO()
    writer = csv.DictWriter(stream, FIELDS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        flat = dict(row)
        flat["vertices"] = " ".join(map(str, row["vertices"]))
        flat["weights"] = " ".join(repr(weight) for weight in row["weights"])
        writer.writerow(flat)
    return stream.getvalue()


def main() -> int:
    args = parse_args()
    points = read_points(args.points)
    with headless.log_to_stderr():  # stdout holds the result only
        bpy = headless.start(args.zip)
        import bmesh  # importable once bpy is

        bpy.ops.wm.open_mainfile(filepath=str(args.blend))
        edit_all_faces(bpy, bmesh, args.object)
        try:
            rows = [weights_row(bpy, point) for point in points]
        except RuntimeError as error:  # the operator's ERROR report
            print(f"barycentric_csv: {error}", file=sys.stderr)
            return 1
    text = as_csv(rows) if args.format == "csv" else json.dumps(rows, indent=2) + "\n"
    headless.write_output(text, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
