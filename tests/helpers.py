# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Helpers for Blender tests: view operators through temp_override, Edit Mode selections."""

import contextlib
import os

EXTENSION_ID = "cg_geometry"
EXTENSION_REPO = "user_default"
ADDON_MODULE = f"bl_ext.{EXTENSION_REPO}.{EXTENSION_ID}"

# Examples per hypothesis-driven fuzz test: a fixed 200 in `make test`, 2000 in `make fuzz`
# (both set CG_GEOMETRY_FUZZ_EXAMPLES), 25 in a targeted run without it.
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
    deselected; edges and faces follow the vertices, or vertices and edges the faces);
    ``None`` selects all. The selection is set through bmesh in Edit Mode: setting
    ``edge.select`` on a mesh whose edges ``from_pydata`` computed crashes Blender 5.0.1.
    """
    import bmesh
    import bpy

    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = active or objects[0]
    bpy.ops.object.mode_set(mode="EDIT")
    for obj in objects:
        edit_mesh = bmesh.from_edit_mesh(obj.data)
        if faces is not None:
            chosen = set(faces.get(obj, ()))
            elements, select_mode = edit_mesh.faces, {"FACE"}
        elif vertices is not None:
            chosen = set(vertices.get(obj, ()))
            elements, select_mode = edit_mesh.verts, {"VERT"}
        else:
            chosen, elements, select_mode = None, edit_mesh.verts, {"VERT"}
        for element in (*edit_mesh.verts, *edit_mesh.edges, *edit_mesh.faces):
            element.select = False
        for element in elements:
            element.select = chosen is None or element.index in chosen
        edit_mesh.select_mode = select_mode
        edit_mesh.select_flush_mode()
        bmesh.update_edit_mesh(obj.data)
