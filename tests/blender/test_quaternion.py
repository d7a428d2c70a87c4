# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quaternion rotation in real Blender, against the installed extension.

The core is compared with ``mathutils`` (Blender's own float32 implementation) on random
inputs, rotations by |q1·q2| ≈ 1. The operators are checked through ``matrix_world``
after a depsgraph update (what Blender shows), against expectations built with
``mathutils`` matrices, and against Blender's own ``transform.rotate``.
"""

import importlib
import math

import bpy
import numpy as np
import pytest
from bpy_extras import anim_utils
from mathutils import Euler, Matrix, Quaternion, Vector
from scene_state import snapshot

from helpers import ADDON_MODULE, view3d_context


@pytest.fixture
def core(installed_addon):
    """The installed add-on's geometry core (importable once the zip is installed)."""
    return importlib.import_module(f"{installed_addon}.addon.geometry")


MODES = ("QUATERNION", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "AXIS_ANGLE")
EULER_ORDERS = MODES[1:7]


# --- helpers ------------------------------------------------------------------------------


def random_quats(count: int, seed: int) -> np.ndarray:
    q = np.random.default_rng(seed).normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1)[:, np.newaxis]


def same_rotation(a, b, atol=2e-6) -> bool:
    dots = np.abs(np.sum(np.atleast_2d(a) * np.atleast_2d(b), axis=-1))
    return bool(np.all(np.abs(dots - 1.0) < atol))


def add_empty(name, location=(0, 0, 0), mode="XYZ", parent=None):
    obj = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = mode
    obj.location = location
    if parent is not None:
        obj.parent = parent
    return obj


def set_rotation(obj, q: Quaternion):
    """Give ``obj`` the rotation ``q`` in whatever mode it is in."""
    mode = obj.rotation_mode
    if mode == "QUATERNION":
        obj.rotation_quaternion = q
    elif mode == "AXIS_ANGLE":
        axis, angle = q.to_axis_angle()
        obj.rotation_axis_angle = (angle, *axis)
    else:
        obj.rotation_euler = q.to_euler(mode)


def select_only(objects, active=None):
    bpy.context.view_layer.update()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj in objects)
    bpy.context.view_layer.objects.active = active or (objects[0] if objects else None)
    bpy.context.view_layer.update()


def world(obj) -> np.ndarray:
    bpy.context.view_layer.update()
    return np.array(obj.matrix_world)


def rotation_about(q: Quaternion, pivot) -> np.ndarray:
    """4×4 world rotation by ``q`` about ``pivot`` (mathutils)."""
    pivot = Vector(pivot)
    return np.array(Matrix.Translation(pivot) @ q.to_matrix().to_4x4() @ Matrix.Translation(-pivot))


def random_scene(count=6, seed=0):
    """Objects in every rotation mode, with deltas, scales and random rotations."""
    rng = np.random.default_rng(seed)
    objects = []
    for index in range(count):
        obj = add_empty(f"Obj{index}", rng.uniform(-5, 5, 3), MODES[index % len(MODES)])
        set_rotation(obj, Quaternion(random_quats(1, seed + index)[0]))
        obj.scale = rng.uniform(0.5, 2.0, 3)
        obj.delta_location = rng.uniform(-1, 1, 3)
        obj.delta_rotation_euler = rng.uniform(-1, 1, 3)
        obj.delta_rotation_quaternion = Quaternion(random_quats(1, 100 + index)[0])
        objects.append(obj)
    return objects


def channel_fcurves(obj, path, width):
    bag = anim_utils.action_get_channelbag_for_slot(
        obj.animation_data.action, obj.animation_data.action_slot
    )
    return [bag.fcurves.find(path, index=i) for i in range(width)]


def assert_undo_restores(run, label):
    """Operators called from a script push no undo step of their own: push the steps the
    user interface pushes around ``run()``, then undo and compare."""
    scene = bpy.context.scene
    scene.frame_set(scene.frame_current)  # animated channels at their evaluated values
    bpy.ops.ed.undo_push(message="scene")  # the first step only starts the undo stack
    bpy.ops.ed.undo_push(message="before")
    before = snapshot()
    assert run() == {"FINISHED"}
    bpy.ops.ed.undo_push(message=label)
    assert snapshot() != before
    bpy.ops.ed.undo()
    bpy.context.view_layer.update()  # evaluate the restored animation, as before
    assert snapshot() == before


def rotate(**kwargs):
    return bpy.ops.cg_geometry.rotate_quaternion(**kwargs)


# --- the core against mathutils ---------------------------------------------------------------


def test_core_products_matrices_and_vectors_match_mathutils(core):
    a, b = random_quats(200, 1), random_quats(200, 2)
    vectors = np.random.default_rng(3).normal(size=(200, 3))
    product = core.quat_multiply(a, b)
    matrices = core.quat_to_matrix(a)
    rotated = core.quat_rotate(a, vectors)
    for i in range(200):
        qa, qb = Quaternion(a[i]), Quaternion(b[i])
        assert np.allclose(product[i], qa @ qb, atol=1e-6)
        assert np.allclose(matrices[i], np.array(qa.to_matrix()), atol=1e-6)
        assert np.allclose(rotated[i], qa @ Vector(vectors[i]), atol=1e-5)
        assert np.allclose(core.quat_inverse(a[i] * 3), (qa * 3).inverted(), atol=1e-6)
        assert np.allclose(core.quat_conjugate(a[i]), qa.conjugated(), atol=1e-7)


def test_core_matrix_to_quaternion_matches_mathutils(core):
    matrices = core.quat_to_matrix(random_quats(300, 4))
    ours = core.quat_from_matrix(matrices)
    theirs = np.array([Matrix(m.tolist()).to_quaternion() for m in matrices])
    assert same_rotation(ours, theirs)


def test_core_axis_angle_matches_mathutils(core):
    rng = np.random.default_rng(5)
    axes, angles = rng.normal(size=(200, 3)), rng.uniform(-7, 7, 200)
    ours = core.quat_from_axis_angle(axes, angles)
    theirs = np.array([Quaternion(Vector(x), t) for x, t in zip(axes, angles, strict=True)])
    assert same_rotation(ours, theirs)  # mathutils wraps the angle to [-π, π]: signs differ
    q = random_quats(200, 6)
    axis, angle = core.quat_to_axis_angle(q)
    for i in range(200):
        their_axis, their_angle = Quaternion(q[i]).to_axis_angle()
        assert np.allclose(axis[i], their_axis, atol=1e-4)
        assert angle[i] == pytest.approx(their_angle, abs=1e-5)


def test_core_slerp_and_two_vectors_match_mathutils(core):
    q0, q1 = random_quats(200, 7), random_quats(200, 8)
    t = np.random.default_rng(9).uniform(0, 1, 200)
    ours = core.quat_slerp(q0, q1, t)
    theirs = np.array(
        [Quaternion(a).slerp(Quaternion(b), x) for a, b, x in zip(q0, q1, t, strict=True)]
    )
    assert same_rotation(ours, theirs)
    a, b = np.random.default_rng(10).normal(size=(2, 200, 3))
    ours = core.quat_from_two_vectors(a, b)
    theirs = np.array([Vector(x).rotation_difference(Vector(y)) for x, y in zip(a, b, strict=True)])
    assert same_rotation(ours, theirs)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_core_euler_matches_mathutils_exactly(core, order):
    q = random_quats(300, EULER_ORDERS.index(order))
    ours = core.quat_to_euler(q, order)
    theirs = np.array([Quaternion(x).to_euler(order) for x in q])
    assert np.allclose(ours, theirs, atol=2e-5)  # same solution, not only the same rotation
    eulers = np.random.default_rng(11).uniform(-7, 7, size=(300, 3))
    ours = core.quat_from_euler(eulers, order)
    theirs = np.array([Euler(e, order).to_quaternion() for e in eulers])
    assert same_rotation(ours, theirs)
    reference = np.random.default_rng(12).uniform(-12, 12, size=(300, 3))
    ours = core.quat_to_euler(q, order, compatible=reference)
    theirs = np.array(
        [Quaternion(x).to_euler(order, Euler(r, order)) for x, r in zip(q, reference, strict=True)]
    )
    assert np.all(np.abs(ours - reference).sum(1) <= np.abs(theirs - reference).sum(1) + 1e-4)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_core_euler_near_gimbal_lock_matches_mathutils(core, order):
    """mathutils reads the angles from float32 matrix entries: near the lock it is exact
    only to ~2.4e-7 / cos(middle), and within 16 float32 eps of it (cos(middle) ≈ 2e-6)
    it sets the third angle to zero. Where it is exact enough, the core gives the same
    angles; at the lock both set the third to zero and agree on the first."""
    middle = "XYZ".index(order[1])
    rng = np.random.default_rng(20 + EULER_ORDERS.index(order))
    for distance in (0.0, 1e-3, 1e-2, 0.1):
        euler = rng.uniform(-3, 3, (60, 3))
        euler[:, middle] = np.where(np.arange(60) % 2, 1, -1) * (math.pi / 2 - distance)
        q = core.quat_from_euler(euler, order)
        ours = core.quat_to_euler(q, order)
        theirs = np.array([Quaternion(x).to_euler(order) for x in q])
        tolerance = 1e-5 if distance == 0.0 else 1e-6 / distance
        assert np.allclose(ours, theirs, atol=tolerance), (distance, np.abs(ours - theirs).max())
        if distance == 0.0:
            assert np.all(ours[:, "XYZ".index(order[2])] == 0.0)
            assert np.all(theirs[:, "XYZ".index(order[2])] == 0.0)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_core_euler_filter_matches_chained_make_compatible(core, order):
    q = core.quat_slerp(random_quats(1, 13)[0], random_quats(1, 14)[0], np.linspace(-2, 2, 60))
    ours = core.euler_filter(q, order)
    previous = Quaternion(q[0]).to_euler(order)
    for index, x in enumerate(q):
        previous = Quaternion(x).to_euler(order, previous)
        assert np.allclose(ours[index], previous, atol=1e-4)


# --- rotate_quaternion ------------------------------------------------------------------------


@pytest.mark.parametrize("pivot", ["INDIVIDUAL_ORIGINS", "MEDIAN_POINT", "CURSOR"])
def test_rotate_every_rotation_mode_about_a_pivot(pivot):
    objects = random_scene(8)
    select_only(objects)
    bpy.context.scene.cursor.location = (1.0, -2.0, 0.5)
    before = {obj.name: world(obj) for obj in objects}
    modes = {obj.name: obj.rotation_mode for obj in objects}
    axis, angle = Vector((1.0, 2.0, -0.5)), 1.1
    assert rotate(axis=axis, angle=angle, pivot=pivot) == {"FINISHED"}
    median = np.mean([m[:3, 3] for m in before.values()], axis=0)
    for obj in objects:
        origin = {"INDIVIDUAL_ORIGINS": before[obj.name][:3, 3], "MEDIAN_POINT": median}.get(
            pivot, (1.0, -2.0, 0.5)
        )
        expected = rotation_about(Quaternion(axis, angle), origin) @ before[obj.name]
        assert np.allclose(world(obj), expected, atol=2e-5), obj.name
        assert obj.rotation_mode == modes[obj.name]


def test_rotate_matches_blenders_own_rotate_tool():
    objects = random_scene(5, seed=3)
    twins = []
    for obj in objects:
        twin = obj.copy()
        bpy.context.scene.collection.objects.link(twin)
        twins.append(twin)
    select_only(objects)
    rotate(axis=(0, 0, 1), angle=0.7, pivot="MEDIAN_POINT", orientation="GLOBAL")
    select_only(twins)
    bpy.context.scene.tool_settings.transform_pivot_point = "MEDIAN_POINT"
    with view3d_context():
        # transform.rotate turns by -value about the axis (clockwise seen from +Z)
        bpy.ops.transform.rotate(value=-0.7, orient_axis="Z", orient_type="GLOBAL")
    for obj, twin in zip(objects, twins, strict=True):
        assert np.allclose(world(obj), world(twin), atol=1e-5)


def test_rotate_about_the_active_object():
    objects = random_scene(3, seed=5)
    select_only(objects, active=objects[1])
    centre = world(objects[1])[:3, 3]
    before = [world(obj) for obj in objects]
    rotate(axis=(0, 1, 0), angle=-2.0, pivot="ACTIVE_ELEMENT")
    for obj, matrix in zip(objects, before, strict=True):
        expected = rotation_about(Quaternion((0, 1, 0), -2.0), centre) @ matrix
        assert np.allclose(world(obj), expected, atol=2e-5)


def test_rotate_by_an_unnormalised_quaternion():
    obj = random_scene(1)[0]
    select_only([obj])
    before = world(obj)
    q = Quaternion((2.0, 1.0, -0.5, 0.3))
    rotate(input_mode="QUATERNION", quaternion=q, pivot="INDIVIDUAL_ORIGINS")
    expected = rotation_about(q.normalized(), before[:3, 3]) @ before
    assert np.allclose(world(obj), expected, atol=2e-5)


def test_rotate_in_local_axes():
    obj = add_empty("Local", (1, 2, 3), "YZX")
    set_rotation(obj, Quaternion((0.3, -0.4, 0.8), 1.3))
    select_only([obj])
    before = world(obj)
    rotate(axis=(1, 0, 0), angle=0.6, orientation="LOCAL", pivot="INDIVIDUAL_ORIGINS")
    expected = before @ np.array(Matrix.Rotation(0.6, 4, "X"))  # about its own X axis
    assert np.allclose(world(obj), expected, atol=2e-5)


def test_rotate_in_view_axes():
    obj = random_scene(1, seed=8)[0]
    select_only([obj])
    before = world(obj)
    view = Quaternion((0.2, 0.9, -0.4), 0.8)
    with view3d_context() as context:
        context.space_data.region_3d.view_rotation = view
        rotate(axis=(0, 0, 1), angle=0.5, orientation="VIEW", pivot="INDIVIDUAL_ORIGINS")
    world_q = view @ Quaternion((0, 0, 1), 0.5) @ view.inverted()
    expected = rotation_about(world_q, before[:3, 3]) @ before
    assert np.allclose(world(obj), expected, atol=2e-5)


def test_view_axes_without_a_view_fall_back_to_global():
    obj = random_scene(1, seed=9)[0]
    select_only([obj])
    before = world(obj)
    assert rotate(axis=(0, 0, 1), angle=0.5, orientation="VIEW") == {"FINISHED"}
    expected = rotation_about(Quaternion((0, 0, 1), 0.5), before[:3, 3]) @ before
    assert np.allclose(world(obj), expected, atol=2e-5)


def test_rotate_parented_objects_in_world_space():
    parent = add_empty("Parent", (2, 0, 1), "ZXY")
    set_rotation(parent, Quaternion((1, 1, 0), 0.9))
    parent.scale = (2.0, 2.0, 2.0)
    child = add_empty("Child", (0, 0, 0), "AXIS_ANGLE", parent=parent)
    child.matrix_parent_inverse = Matrix.Translation((1, -1, 0)) @ Matrix.Rotation(0.4, 4, "Y")
    child.location = (1, 2, 3)
    set_rotation(child, Quaternion((0, 1, 1), 0.5))
    child.delta_location = (0.1, 0.2, 0.3)
    select_only([child])
    before = world(child)
    pivot = (0.5, 0.5, 0.5)
    bpy.context.scene.cursor.location = pivot
    rotate(axis=(1, -1, 2), angle=2.2, pivot="CURSOR")
    expected = rotation_about(Quaternion((1, -1, 2), 2.2), pivot) @ before
    assert np.allclose(world(child), expected, atol=5e-5)
    assert child.rotation_mode == "AXIS_ANGLE"


def test_a_selected_childs_parent_carries_it():
    parent = add_empty("Parent", (1, 0, 0))
    child = add_empty("Child", (0, 3, 0), parent=parent)
    select_only([parent, child])
    before = {obj.name: world(obj) for obj in (parent, child)}
    child_basis = np.array(child.matrix_basis)
    rotate(axis=(0, 0, 1), angle=0.8, pivot="CURSOR")
    for obj in (parent, child):
        expected = rotation_about(Quaternion((0, 0, 1), 0.8), (0, 0, 0)) @ before[obj.name]
        assert np.allclose(world(obj), expected, atol=2e-5)
    assert np.allclose(np.array(child.matrix_basis), child_basis)  # not rotated twice


def test_non_uniformly_scaled_parent_gets_the_nearest_rotation(capfd):
    parent = add_empty("Parent")
    parent.scale = (1.0, 3.0, 1.0)
    set_rotation(parent, Quaternion((1, 0, 0), 0.3))
    child = add_empty("Child", (1, 1, 0), parent=parent)
    select_only([child])
    before = world(child)
    assert rotate(axis=(0, 0, 1), angle=0.5, pivot="INDIVIDUAL_ORIGINS") == {"FINISHED"}
    assert "non-uniformly scaled parent" in capfd.readouterr().out
    assert np.allclose(world(child)[:3, 3], before[:3, 3], atol=1e-6)
    assert not np.allclose(world(child), before, atol=1e-3)


def test_euler_whole_turns_are_kept():
    obj = add_empty("Spin", mode="XYZ")
    obj.rotation_euler = (0.0, 0.0, math.radians(350))
    select_only([obj])
    rotate(axis=(0, 0, 1), angle=math.radians(20), pivot="INDIVIDUAL_ORIGINS")
    assert np.allclose(obj.rotation_euler, (0, 0, math.radians(370)), atol=1e-5)


def test_switch_to_quaternion_mode_keeps_the_world_result():
    objects = random_scene(8, seed=11)
    select_only(objects)
    before = {obj.name: world(obj) for obj in objects}
    rotate(axis=(0, 1, 1), angle=0.4, pivot="INDIVIDUAL_ORIGINS", use_quaternion_mode=True)
    for obj in objects:
        assert obj.rotation_mode == "QUATERNION"
        expected = rotation_about(Quaternion((0, 1, 1), 0.4), before[obj.name][:3, 3])
        assert np.allclose(world(obj), expected @ before[obj.name], atol=2e-5)


def test_locked_channels_are_respected():
    free = add_empty("Free", (1, 0, 0))
    lock_z = add_empty("LockZ", (2, 0, 0))
    lock_z.lock_rotation[2] = True
    lock_w = add_empty("LockW", (3, 0, 0), "QUATERNION")
    lock_w.lock_rotations_4d = True
    lock_w.lock_rotation_w = True
    lock_location = add_empty("LockLocation", (4, 0, 0))
    lock_location.lock_location[1] = True
    objects = [free, lock_z, lock_w, lock_location]
    select_only(objects)
    before = {obj.name: world(obj) for obj in objects}
    # About X at individual origins: Z Euler angle and W unchanged? W changes; Z does not.
    rotate(axis=(1, 0, 0), angle=0.5, pivot="INDIVIDUAL_ORIGINS")
    assert not np.allclose(world(free), before["Free"])
    assert not np.allclose(world(lock_z), before["LockZ"])  # only X changes: allowed
    assert np.allclose(world(lock_w), before["LockW"])  # w would change: skipped
    assert not np.allclose(world(lock_location), before["LockLocation"])  # location kept
    before = {obj.name: world(obj) for obj in objects}
    rotate(axis=(0, 0, 1), angle=0.5, pivot="CURSOR")
    assert np.allclose(world(lock_z), before["LockZ"])  # Z would change: skipped
    assert np.allclose(world(lock_location), before["LockLocation"])  # y would change
    assert not np.allclose(world(free), before["Free"])


def test_everything_locked_is_an_error_and_changes_nothing():
    obj = add_empty("Locked")
    obj.lock_rotation = (True, True, True)
    select_only([obj])
    before = snapshot()
    with pytest.raises(RuntimeError, match="Nothing was rotated"):
        rotate(axis=(0, 0, 1), angle=0.5)
    assert snapshot() == before


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"axis": (0, 0, 0)}, "axis has zero length"),
        ({"axis": (0, math.nan, 1)}, "non-finite"),
        ({"angle": math.nan}, "non-finite"),
        ({"input_mode": "QUATERNION", "quaternion": (0, 0, 0, 0)}, "zero quaternion"),
        ({"input_mode": "QUATERNION", "quaternion": (1, math.nan, 0, 0)}, "non-finite"),
    ],
)
def test_bad_rotation_is_an_error_and_changes_nothing(kwargs, message):
    objects = random_scene(3)
    select_only(objects)
    before = snapshot()
    with pytest.raises(RuntimeError, match=message):
        rotate(**kwargs)
    assert snapshot() == before


def test_no_selection_is_refused():
    obj = add_empty("Alone")
    select_only([])
    assert not bpy.ops.cg_geometry.rotate_quaternion.poll()
    before = snapshot()
    with pytest.raises(RuntimeError, match="Select at least one object"):
        rotate()  # the poll message
    # Selected but not editable (e.g. linked): the operator itself refuses.
    override = {"selected_objects": [obj], "selected_editable_objects": []}
    with bpy.context.temp_override(**override), pytest.raises(RuntimeError, match="editable"):
        rotate()
    assert snapshot() == before


def test_no_active_object_for_the_active_pivot():
    obj = random_scene(1)[0]
    select_only([obj])
    bpy.context.view_layer.objects.active = None
    before = snapshot()
    with pytest.raises(RuntimeError, match="no active object"):
        rotate(pivot="ACTIVE_ELEMENT")
    assert snapshot() == before


def test_rotate_undo_restores_everything():
    objects = random_scene(6)
    select_only(objects)
    assert_undo_restores(
        lambda: rotate(axis=(1, 1, 1), angle=1.0, pivot="MEDIAN_POINT"), "Rotate by Quaternion"
    )


def test_bulk_and_per_object_paths_agree():
    objects = random_scene(8, seed=21)
    copies = [obj.copy() for obj in objects]
    for copy in copies:
        bpy.context.scene.collection.objects.link(copy)
    select_only(objects)  # exactly the selection: the foreach_get path
    rotate(axis=(0.3, 1, 0), angle=0.9, pivot="CURSOR")
    select_only([])
    with bpy.context.temp_override(selected_objects=copies, selected_editable_objects=copies):
        rotate(axis=(0.3, 1, 0), angle=0.9, pivot="CURSOR")  # a list: attribute by attribute
    for obj, copy in zip(objects, copies, strict=True):
        assert np.allclose(world(obj), world(copy), atol=1e-6)


def test_stale_matrices_are_refreshed_first():
    obj = add_empty("Stale")
    select_only([obj])
    obj.location = (5.0, 0.0, 0.0)  # matrix_world is stale until an update
    rotate(axis=(0, 0, 1), angle=math.pi / 2, pivot="CURSOR")
    assert np.allclose(world(obj)[:3, 3], (0.0, 5.0, 0.0), atol=1e-5)


def test_many_objects_in_bulk():
    objects = [add_empty(f"E{i}", (i % 10, i // 10, 0), MODES[i % 8]) for i in range(400)]
    select_only(objects)
    before = np.array([world(obj) for obj in objects[:20]])
    rotate(axis=(1, 0, 0), angle=0.25, pivot="MEDIAN_POINT")
    median = np.mean([(i % 10, i // 10, 0) for i in range(400)], axis=0)
    expected = rotation_about(Quaternion((1, 0, 0), 0.25), median) @ before
    after = np.array([world(obj) for obj in objects[:20]])
    assert np.allclose(after, expected, atol=2e-5)


# --- slerp_keyframes ---------------------------------------------------------------------------


def evaluated_quaternion(obj, frame) -> np.ndarray:
    bpy.context.scene.frame_set(int(frame), subframe=frame - int(frame))
    return np.array(obj.matrix_world.to_quaternion())


def test_slerp_every_frame_follows_the_slerp():
    obj = add_empty("Animated", mode="XYZ")
    obj.rotation_euler = (0.3, 0.2, 0.1)
    start = obj.rotation_euler.to_quaternion()
    target = Quaternion((0.2, -1, 0.5), 2.6)
    select_only([obj])
    assert bpy.ops.cg_geometry.slerp_keyframes(
        target="QUATERNION", target_quaternion=target, frame_start=1, frame_end=21
    ) == {"FINISHED"}
    assert obj.rotation_mode == "QUATERNION"
    fcurves = channel_fcurves(obj, "rotation_quaternion", 4)
    assert all(len(f.keyframe_points) == 21 for f in fcurves)
    for frame in (1, 5, 11, 17, 21):
        expected = start.slerp(target, (frame - 1) / 20)
        assert same_rotation(evaluated_quaternion(obj, frame), expected, atol=1e-6)
    props = bpy.context.scene.cg_geometry.quaternion
    assert props.has_slerp_result and props.slerp_object == "Animated"
    assert props.slerp_deviation < math.radians(0.1)  # linear between per-frame keys


def test_two_keys_are_not_a_slerp_and_the_deviation_is_reported():
    obj = add_empty("Two", mode="QUATERNION")
    select_only([obj])
    target = Quaternion((0, 0, 1), math.radians(170))
    bpy.ops.cg_geometry.slerp_keyframes(
        target="QUATERNION", target_quaternion=target, frame_start=1, frame_end=41, keys="ENDS"
    )
    fcurves = channel_fcurves(obj, "rotation_quaternion", 4)
    assert all(len(f.keyframe_points) == 2 for f in fcurves)
    # Independent measurement: Blender's evaluated orientation against mathutils' slerp.
    start = Quaternion()
    worst = max(
        Quaternion(evaluated_quaternion(obj, f))
        .rotation_difference(start.slerp(target, (f - 1) / 40))
        .angle
        for f in np.arange(1, 41.01, 0.25)
    )
    props = bpy.context.scene.cg_geometry.quaternion
    assert worst > math.radians(5)
    assert props.slerp_deviation == pytest.approx(worst, abs=1e-5)
    # At the middle frame the component blend and the slerp agree (by symmetry).
    assert same_rotation(evaluated_quaternion(obj, 21), start.slerp(target, 0.5), atol=1e-6)


def test_slerp_to_another_objects_world_orientation():
    parent = add_empty("Parent")
    set_rotation(parent, Quaternion((1, 0, 0), 0.7))
    obj = add_empty("Animated", mode="ZYX", parent=parent)
    set_rotation(obj, Quaternion((0, 1, 0), 0.4))
    obj.delta_rotation_quaternion = Quaternion((0, 0, 1), 0.3)
    target = add_empty("Target", mode="AXIS_ANGLE")
    set_rotation(target, Quaternion((1, 1, 1), 2.0))
    select_only([obj, target], active=obj)
    start_world = evaluated_quaternion(obj, 1)
    bpy.ops.cg_geometry.slerp_keyframes(frame_start=1, frame_end=10)  # the other selected one
    assert same_rotation(evaluated_quaternion(obj, 1), start_world, atol=1e-5)
    assert same_rotation(
        evaluated_quaternion(obj, 10), np.array(target.matrix_world.to_quaternion()), atol=1e-5
    )


def test_slerp_takes_the_short_way_and_replaces_keys_in_range():
    obj = add_empty("Keys", mode="QUATERNION")
    for frame in (1, 5, 30):
        obj.keyframe_insert("rotation_quaternion", frame=frame)
    select_only([obj])
    target = -Quaternion((0, 0, 1), 0.5)  # the same orientation from the other hemisphere
    bpy.ops.cg_geometry.slerp_keyframes(
        target="QUATERNION", target_quaternion=target, frame_start=1, frame_end=10
    )
    fcurves = channel_fcurves(obj, "rotation_quaternion", 4)
    frames = sorted(k.co[0] for k in fcurves[0].keyframe_points)
    assert frames == [*range(1, 11), 30]
    w = [k.co[1] for k in sorted(fcurves[0].keyframe_points, key=lambda k: k.co[0])][:10]
    assert min(w) > 0.96  # stays near identity: a quarter-radian turn, not the long way


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"frame_start": 10, "frame_end": 10}, "must come after"),
        ({"target_name": "Missing"}, "no object 'Missing'"),
        ({"target_name": "Animated"}, "another object"),
        ({}, "select exactly one object"),
        ({"target": "QUATERNION", "target_quaternion": (0, 0, 0, 0)}, "zero quaternion"),
    ],
)
def test_slerp_bad_input_changes_nothing(kwargs, message):
    obj = add_empty("Animated")
    select_only([obj])
    before = snapshot()
    with pytest.raises(RuntimeError, match=message):
        bpy.ops.cg_geometry.slerp_keyframes(**kwargs)
    assert snapshot() == before


def test_slerp_undo():
    obj = add_empty("Animated")
    select_only([obj])
    assert_undo_restores(
        lambda: bpy.ops.cg_geometry.slerp_keyframes(
            target="QUATERNION", target_quaternion=(0, 1, 0, 0)
        ),
        "Slerp Keyframes",
    )


# --- convert_rotation_mode -----------------------------------------------------------------------


@pytest.mark.parametrize("target", MODES)
def test_convert_keeps_every_orientation(target):
    objects = random_scene(8, seed=31)
    select_only(objects)
    before = {obj.name: world(obj) for obj in objects}
    result = bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode=target)
    assert result == {"FINISHED"}
    for obj in objects:
        assert obj.rotation_mode == target
        assert np.allclose(world(obj), before[obj.name], atol=2e-5), obj.name


def key_euler_spin(obj):
    """Keys every 10 frames: a spin of two whole turns about Z with a tilt about X."""
    frames = list(range(1, 82, 10))
    for index, frame in enumerate(frames):
        obj.rotation_euler = (math.radians(20 * math.sin(index)), 0.0, math.radians(90 * index))
        obj.keyframe_insert("rotation_euler", frame=frame)
    return frames


@pytest.mark.parametrize("target", ["QUATERNION", "AXIS_ANGLE", "ZXY", "YXZ"])
def test_convert_rekeys_the_animation(target):
    obj = add_empty("Spinning", mode="XYZ")
    obj.delta_rotation_euler = (0.2, -0.1, 0.3)  # applies in Euler modes only
    obj.delta_rotation_quaternion = Quaternion((1, 0, 0), 0.5)  # in Quaternion mode only
    frames = key_euler_spin(obj)
    select_only([obj])
    expected = [evaluated_quaternion(obj, f) for f in frames]
    bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode=target)
    path = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
        target, "rotation_euler"
    )
    width = 3 if path == "rotation_euler" else 4
    bag = anim_utils.action_get_channelbag_for_slot(
        obj.animation_data.action, obj.animation_data.action_slot
    )
    if path != "rotation_euler":
        assert bag.fcurves.find("rotation_euler", index=0) is None  # old curves removed
    fcurves = channel_fcurves(obj, path, width)
    assert all(sorted(k.co[0] for k in f.keyframe_points) == frames for f in fcurves)
    assert fcurves[0].group.name == "Object Transforms"
    for frame, q in zip(frames, expected, strict=True):
        assert same_rotation(evaluated_quaternion(obj, frame), q, atol=1e-5)
    values = np.array([[f.evaluate(frame) for f in fcurves] for frame in frames])
    assert np.abs(np.diff(values, axis=0)).max() < 3.0  # continuous: no flips, no turn jumps


def test_convert_filters_euler_flips_from_quaternion_keys():
    obj = add_empty("Tumble", mode="QUATERNION")
    frames = list(range(1, 38))
    for frame in frames:  # a tumble about Y through 90°, where XYZ Euler angles flip
        obj.rotation_quaternion = Quaternion((0.05, 1, 0.05), math.radians(10 * (frame - 1)))
        obj.keyframe_insert("rotation_quaternion", frame=frame)
    select_only([obj])
    expected = [evaluated_quaternion(obj, f) for f in frames]
    bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode="XYZ")
    fcurves = channel_fcurves(obj, "rotation_euler", 3)
    values = np.array([[f.evaluate(frame) for f in fcurves] for frame in frames])
    canonical = np.array([Quaternion(q).to_euler("XYZ") for q in expected])
    assert np.abs(np.diff(canonical, axis=0)).max() > 3.0  # Blender's plain conversion flips
    assert np.abs(np.diff(values, axis=0)).max() < 1.2
    for frame, q in zip(frames, expected, strict=True):
        assert same_rotation(evaluated_quaternion(obj, frame), q, atol=1e-5)


def test_convert_keeps_interpolation_and_other_curves():
    obj = add_empty("Keys", mode="XYZ")
    key_euler_spin(obj)
    obj.keyframe_insert("location", frame=1)
    euler = channel_fcurves(obj, "rotation_euler", 3)
    euler[0].keyframe_points[2].interpolation = "CONSTANT"
    euler[1].keyframe_points[2].interpolation = "CONSTANT"
    euler[2].keyframe_points[2].interpolation = "CONSTANT"
    select_only([obj])
    bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode="QUATERNION")
    fcurves = channel_fcurves(obj, "rotation_quaternion", 4)
    kinds = [k.interpolation for k in sorted(fcurves[0].keyframe_points, key=lambda k: k.co[0])]
    assert kinds[2] == "CONSTANT" and kinds[1] == "BEZIER"
    assert channel_fcurves(obj, "location", 3)[0] is not None


def test_convert_to_the_same_mode_changes_nothing():
    objects = random_scene(8)
    for obj in objects:
        obj.rotation_mode = "ZYX"
    select_only(objects)
    before = snapshot()
    assert bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode="ZYX") == {"CANCELLED"}
    assert snapshot() == before


def test_convert_undo():
    obj = add_empty("Keys", mode="XYZ")
    key_euler_spin(obj)
    select_only([obj])
    assert_undo_restores(
        lambda: bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode="AXIS_ANGLE"),
        "Convert Rotation Mode",
    )


# --- user interface ------------------------------------------------------------------------


def test_panel_menu_and_settings_are_registered():
    assert bpy.types.VIEW3D_PT_cg_quaternion.is_registered
    assert bpy.types.VIEW3D_PT_cg_quaternion.bl_category == "CG Geometry"
    assert bpy.types.VIEW3D_PT_cg_quaternion.poll(bpy.context)
    assert hasattr(bpy.types, "CG_MT_object_quaternion")
    entries = [f.__module__ for f in getattr(bpy.types.VIEW3D_MT_object.draw, "_draw_funcs", ())]
    assert f"{ADDON_MODULE}.addon.ui.quaternion" in entries
    props = bpy.context.scene.cg_geometry.quaternion
    assert tuple(props.axis) == (0.0, 0.0, 1.0) and props.pivot == "MEDIAN_POINT"
    for name in ("rotate_quaternion", "slerp_keyframes", "convert_rotation_mode"):
        assert hasattr(bpy.ops.cg_geometry, name)


def test_panel_settings_are_operator_settings(installed_addon):
    """The panel's buttons copy these settings onto the operators: the names must match."""
    ui = importlib.import_module(f"{installed_addon}.addon.ui.quaternion")
    props = bpy.context.scene.cg_geometry.quaternion
    pairs = [
        (bpy.ops.cg_geometry.rotate_quaternion, (*ui.ROTATE_SETTINGS, "use_quaternion_mode")),
        (bpy.ops.cg_geometry.slerp_keyframes, ui.SLERP_SETTINGS),
    ]
    for operator, names in pairs:
        operator_properties = operator.get_rna_type().properties
        for name in names:
            assert name in operator_properties and hasattr(props, name), name
            assert operator_properties[name].type == props.bl_rna.properties[name].type, name
    props.input_mode, props.axis, props.angle = "AXIS_ANGLE", (0, 1, 0), 0.3
    props.pivot = "INDIVIDUAL_ORIGINS"
    obj = random_scene(1)[0]
    select_only([obj])
    before = world(obj)
    rotate(**{name: getattr(props, name) for name in ui.ROTATE_SETTINGS})
    expected = rotation_about(Quaternion((0, 1, 0), 0.3), before[:3, 3]) @ before
    assert np.allclose(world(obj), expected, atol=2e-5)
