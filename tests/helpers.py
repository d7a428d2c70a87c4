"""Helpers for Blender tests: view operators through temp_override, Edit Mode selections."""

import contextlib
import os

EXTENSION_ID = "cg_geometry"
EXTENSION_REPO = "user_default"
ADDON_MODULE = f"bl_ext.{EXTENSION_REPO}.{EXTENSION_ID}"

# Examples per hypothesis-driven fuzz test: small in `make test`, large in `make fuzz`.
FUZZ_EXAMPLES = int(os.environ.get("CG_GEOMETRY_FUZZ_EXAMPLES", "25"))


def view3d_override_args() -> dict:
    """``window``/``area``/``region`` of the background window's 3D View, for temp_override."""
    import bpy

    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "screen": window.screen, "area": area, "region": region}


@contextlib.contextmanager
def view3d_context():
    """Run view operators (and anything needing a 3D View) inside this ``with`` block."""
    import bpy

    with bpy.context.temp_override(**view3d_override_args()):
        yield bpy.context


def enter_edit_mode(objects, vertices=None, faces=None, active=None):
    """Make ``objects`` the selection, enter Edit Mode and select the given elements.

    ``vertices``/``faces`` map an object to the indices to select (everything else is
    deselected); ``None`` selects all. Returns after the selection is in the edit mesh.
    """
    import bpy

    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = active or objects[0]
    for obj in objects:
        mesh = obj.data
        if faces is not None:
            chosen = set(faces.get(obj, ()))
            for face in mesh.polygons:
                face.select = face.index in chosen
            chosen_vertices = {v for f in mesh.polygons if f.select for v in f.vertices}
            for vertex in mesh.vertices:
                vertex.select = vertex.index in chosen_vertices
            for edge in mesh.edges:
                edge.select = all(v in chosen_vertices for v in edge.vertices)
        elif vertices is not None:
            chosen = set(vertices.get(obj, ()))
            for vertex in mesh.vertices:
                vertex.select = vertex.index in chosen
            for edge in mesh.edges:
                edge.select = all(v in chosen for v in edge.vertices)
            for face in mesh.polygons:
                face.select = all(v in chosen for v in face.vertices)
        else:
            for element in (*mesh.vertices, *mesh.edges, *mesh.polygons):
                element.select = True
    bpy.ops.object.mode_set(mode="EDIT")
