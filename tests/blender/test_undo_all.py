# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Undo and redo after every operator that changes data.

For each operator with ``'UNDO'`` in ``bl_options`` (found from ``dir(bpy.ops.cg_geometry)``:
a new one fails :func:`test_every_undo_operator_is_covered` until it is added here), in a
healthy scene: ``ed.undo()`` restores exactly the ``snapshot()`` from before the
operator and ``ed.redo()`` exactly the one after it.

Background Blender pushes no undo step for an operator called from a script, so each
test pushes the steps the user interface pushes: one before (the first push only starts
the stack) and one after the operator.

Edit Mode too: Blender 5.0 stores the whole file along with the edit-mesh step when
other data changed, so undo there also removes a fitted line and restores the scene
properties (the Edit Mode steps below check the full snapshot, and
:func:`test_edit_mode_undo_as_the_user_does_it` the user's sequence).
"""

from typing import NamedTuple

import bpy
import hostile_scenes
import pytest
from hostile_scenes import CASES
from scene_state import snapshot

from helpers import view3d_override_args

TO_QUATERNION = {"target": "QUATERNION", "target_quaternion": (0.5, 0.5, 0.5, 0.5)}


class Step(NamedTuple):
    """Run ``operator(**options)`` in scene ``case``, after ``before`` (a setup call)."""

    case: str
    options: dict = {}
    before: object = None


def _cast_first():
    bpy.ops.cg_geometry.cast_ray(origin=(0.2, 0, 0), direction=(0, 0, -1))


def _fit_first():
    bpy.ops.cg_geometry.fit_line(method="LEAST_SQUARES")


def _slerp_first():
    bpy.ops.cg_geometry.slerp_keyframes(**TO_QUATERNION)


def _flipped_quaternion_keys():
    """Quaternion keys on the active object, the middle one on the far side."""
    obj = bpy.context.view_layer.objects.active
    obj.rotation_mode = "QUATERNION"
    for frame, q in ((1, (1, 0, 0, 0)), (10, (-0.8, 0, 0, -0.6)), (20, (0, 0, 0, 1))):
        obj.rotation_quaternion = q
        obj.keyframe_insert("rotation_quaternion", frame=frame)
    bpy.context.scene.frame_set(bpy.context.scene.frame_current)  # the pose of the keys


def _mesh_rays_first():
    bpy.ops.cg_geometry.cast_rays_from_mesh(domain="FACE", along="FIXED", direction=(1, 0, 0))


def _closest_first():
    bpy.ops.cg_geometry.closest_points_from_mesh(domain="FACE")


STEPS = {
    "add_analytic_sphere": [Step("healthy_objects", {"radius": 2.0})],
    "add_quadric": [Step("healthy_objects", {"shape": "CONE"})],
    "cast_ray": [
        Step("healthy_objects"),
        Step("healthy_objects", {"origin": (0, 0, 0), "direction": (1, 0, 0)}, _cast_first),
        Step("healthy_objects", {"direction": (0, 0, 1)}, _cast_first),  # a miss: no hit arrow
        Step("healthy_objects", {"origin": (0, 0, 0), "direction": (0, 0, -1), "all_hits": True}),
    ],
    "fit_line": [
        Step("healthy_objects", {"residual_edges": True}),
        Step("healthy_objects", {}, _fit_first),
        Step("mesh_edit_mode"),
    ],
    "fit_plane": [Step("healthy_objects"), Step("mesh_edit_mode", {"robust": True})],
    "fit_circle": [Step("healthy_objects", {"robust": True}), Step("mesh_edit_mode")],
    # The four origins of "wrong_types" are the only four-point set not in a plane.
    "fit_sphere": [Step("wrong_types"), Step("wrong_types", {"robust": True, "threshold": 5.0})],
    "rotate_quaternion": [
        Step("healthy_objects", {"pivot": "CURSOR", "orientation": "LOCAL"}),
        Step("healthy_objects", {"use_quaternion_mode": True}),
    ],
    "slerp_keyframes": [
        Step("healthy_objects", TO_QUATERNION),
        Step("healthy_objects", {**TO_QUATERNION, "keys": "ENDS", "frame_end": 10}, _slerp_first),
    ],
    "convert_rotation_mode": [
        Step("healthy_objects", {"rotation_mode": "AXIS_ANGLE"}),
        Step("healthy_objects", {"rotation_mode": "ZYX"}, _slerp_first),  # re-keys the action
    ],
    "make_quaternions_continuous": [Step("healthy_objects", {}, _flipped_quaternion_keys)],
    "barycentric_weights": [Step("mesh_edit_mode")],
    "barycentric_colors": [Step("mesh_edit_mode")],
    "interpolate_at_point": [Step("mesh_edit_mode", {"attribute": "weight"})],
    "quadric_to_mesh": [Step("healthy_objects", {"segments": 12, "rings": 4})],
    "cast_rays_from_mesh": [
        Step("healthy_objects", {"selected_only": False}),
        Step("healthy_objects", {"domain": "FACE"}, _mesh_rays_first),  # replaces them
        Step("mesh_edit_mode", {"along": "FIXED", "direction": (0, 0, -1)}),
    ],
    "closest_points_from_mesh": [
        Step("healthy_objects"),
        Step("healthy_objects", {"domain": "POINT"}, _closest_first),  # replaces them
    ],
    "render_surfaces": [
        Step("healthy_objects", {"render_pass": "DEPTH"}, hostile_scenes.add_camera),
        Step(
            "healthy_objects",
            {"render_pass": "AMBIENT_OCCLUSION", "ao_samples": 4},
            hostile_scenes.add_camera,
        ),
    ],
}
# Modal: its clicks need a window's event loop (not run in background Blender). It
# pushes one undo step for all its casts; what a cast writes is cast_ray's, tested above.
MODAL = {"pick_ray"}
INVOKED = {"rotate_quaternion", "slerp_keyframes"}


def undo_operators() -> set:
    names = {name for name in dir(bpy.ops.cg_geometry) if not name.startswith("_")}
    return {
        name
        for name in names
        if "UNDO" in getattr(bpy.types, getattr(bpy.ops.cg_geometry, name).idname()).bl_options
    }


def test_every_undo_operator_is_covered():
    assert undo_operators() == set(STEPS) | MODAL


@pytest.mark.parametrize(
    ("operator", "index"),
    [(operator, index) for operator, steps in STEPS.items() for index in range(len(steps))],
)
def test_undo_restores_and_redo_repeats(operator, index):
    step = STEPS[operator][index]
    CASES[step.case][1]()
    if step.before is not None:
        step.before()
    bpy.ops.ed.undo_push(message="scene")  # the first step only starts the undo stack
    bpy.ops.ed.undo_push(message="before")
    before = snapshot()
    mode = "INVOKE_DEFAULT" if operator in INVOKED else "EXEC_DEFAULT"
    with bpy.context.temp_override(**view3d_override_args()):
        assert getattr(bpy.ops.cg_geometry, operator)(mode, **step.options) == {"FINISHED"}
    bpy.ops.ed.undo_push(message=operator)
    after = snapshot()
    assert after != before

    bpy.ops.ed.undo()
    assert snapshot() == before
    bpy.ops.ed.redo()
    assert snapshot() == after


def test_edit_mode_undo_as_the_user_does_it():
    """Object Mode, Tab into Edit Mode, Fit Line, Ctrl+Z: the line goes, the mesh stays."""
    mesh = hostile_scenes.mesh_object()
    hostile_scenes.select([mesh])
    bpy.ops.ed.undo_push(message="scene")
    bpy.ops.ed.undo_push(message="Add Mesh")
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.ed.undo_push(message="Toggle Edit Mode")
    before = snapshot()
    bpy.ops.cg_geometry.fit_line()
    bpy.ops.ed.undo_push(message="Fit Line")
    bpy.ops.ed.undo()
    assert bpy.context.mode == "EDIT_MESH"
    assert "Fitted Line" not in bpy.data.objects
    assert snapshot() == before
    bpy.ops.ed.undo()
    assert bpy.context.mode == "OBJECT"
