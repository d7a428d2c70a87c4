# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Frames of an animation: the bulk scene read, and Persistent Data's reused depsgraph.

The engine reads the evaluated Empties' world matrices in bulk
(``scene.view.DepsgraphView.unit_sphere_matrices``): checked bit for bit against the
per-object read (``evaluated_get(...).matrix_world``, what an operator reads) on
parented, rotated, sheared and keyed Empties beside objects that are not spheres. With
the render setting Persistent Data, Blender keeps the render depsgraph from one frame
to the next: a colour, a pass index or an Empty changed between two frames shows up in
the second frame's passes (nothing of the first frame's scene is kept).
"""

import bpy
import numpy as np
from engine_scenes import (
    add_camera,
    add_sphere,
    addon_module,
    enable_passes,
    grey_world,
    read_exr,
    render_exr,
)


def per_object_matrices(depsgraph, objects) -> np.ndarray:
    """The reference: each Empty's evaluated world matrix (``mathutils``) times its size."""
    rows = []
    for obj in objects:
        evaluated = obj.evaluated_get(depsgraph)
        matrix = np.array([tuple(row) for row in evaluated.matrix_world], dtype=np.float64)
        matrix[:3, :3] *= evaluated.empty_display_size
        rows.append(matrix)
    return np.array(rows)


def test_bulk_world_matrices_are_the_per_object_ones_bit_for_bit():
    add_camera()
    parent = add_sphere("Parent", (1.0, 2.0, 3.0), 0.3)
    parent.rotation_euler = (0.3, -1.1, 2.0)
    parent.scale = (1.0, 2.5, 0.7)
    child = add_sphere("Child", (0.4, -0.2, 0.9), 0.61)
    child.parent = parent
    child.rotation_euler = (1.0, 0.2, -0.4)
    keyed = add_sphere("Keyed", (-3.0, 0.0, 0.0), 1.7)
    for frame, x in ((1, -3.0), (9, 5.0)):
        keyed.location.x = x
        keyed.keyframe_insert("location", index=0, frame=frame)
    plain = bpy.data.objects.new("Plain", None)  # an Empty that is no sphere
    bpy.context.scene.collection.objects.link(plain)
    hidden = add_sphere("Hidden", (0.0, 0.0, 0.0), 1.0)
    hidden.hide_viewport = True  # not in the viewport depsgraph
    view_module = addon_module("scene.view")
    surfaces = addon_module("scene.surfaces")
    scene = bpy.context.scene
    frames = []
    for frame in (1, 4):
        scene.frame_set(frame)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        view = view_module.DepsgraphView(depsgraph)
        objects = surfaces.sphere_empties(view)
        assert {obj.name for obj in objects} == {"Parent", "Child", "Keyed"}
        ours = surfaces.unit_sphere_matrices(view, objects[::-1])  # any order, any subset
        reference = per_object_matrices(depsgraph, objects[::-1])
        assert ours.dtype == np.float64
        np.testing.assert_array_equal(ours.view(np.uint64), reference.view(np.uint64))
        frames.append({obj.name: matrix for obj, matrix in zip(objects[::-1], ours, strict=True)})
    # the frame counts: the keyed Empty moved along x, the others stayed
    assert -3.0 < frames[1]["Keyed"][0, 3] < 5.0 and frames[0]["Keyed"][0, 3] == -3.0
    np.testing.assert_array_equal(frames[0]["Child"], frames[1]["Child"])
    np.testing.assert_allclose(frames[0]["Keyed"][:3, :3], 1.7 * np.eye(3), rtol=1e-7)


def test_persistent_data_frames_show_what_changed_between_them(tmp_path):
    add_camera(size=(48, 32))
    scene = bpy.context.scene
    scene.render.use_persistent_data = True
    grey_world((1.0, 1.0, 1.0))
    left = add_sphere("Left", (-2.0, 0.0, 0.0), 1.2, pass_index=1)
    left.color = (0.2, 0.5, 0.9, 1.0)
    enable_passes()
    scene.cg_geometry.render.samples = 1

    def frame(name):
        render_exr(tmp_path / name)
        passes = read_exr(tmp_path / name)
        return passes["IndexOB"][..., 0], passes["Combined"][..., :3]

    index, rgb = frame("first.exr")
    assert (index == 1).sum() > 20 and not (index == 2).any()
    np.testing.assert_allclose(
        rgb[index == 1], np.broadcast_to((0.2, 0.5, 0.9), rgb[index == 1].shape), rtol=1e-6
    )
    # between the frames: a colour, a pass index, a move and a new sphere
    left.color = (0.9, 0.3, 0.1, 1.0)
    left.pass_index = 3
    left.location.x = -3.0
    add_sphere("Right", (2.5, 0.0, 0.0), 1.0, pass_index=2)
    index, rgb = frame("second.exr")
    assert not (index == 1).any()
    assert (index == 3).sum() > 20 and (index == 2).sum() > 20
    np.testing.assert_allclose(
        rgb[index == 3], np.broadcast_to((0.9, 0.3, 0.1), rgb[index == 3].shape), rtol=1e-6
    )
    np.testing.assert_allclose(rgb[index == 2], np.full(rgb[index == 2].shape, 0.8), rtol=1e-6)
    # the moved sphere: its pixels' mean column moved left
    columns = np.nonzero(index == 3)[1]
    assert columns.mean() < index.shape[1] / 2 - 3
