"""Helpers that panels' draw() calls, tested directly (draw() itself never runs here).

- The Quaternion panel's rotation readout of the active object: a NaN rotation channel
  (RNA clamps infinity, not NaN) used to raise inside draw() and cut the panel off after
  the object's name.
- The Analytic Render panel's camera line: a scene camera that is no camera object, or
  a panoramic camera, used to be shown as ready to render.
"""

import importlib
import math

import bpy
import pytest
from mathutils import Euler

from helpers import ADDON_MODULE


def ui_module(name: str):
    return importlib.import_module(f"{ADDON_MODULE}.addon.ui.{name}")


def add_object(name: str, data=None):
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


@pytest.mark.parametrize(
    ("mode", "channel", "value"),
    [
        ("XYZ", "rotation_euler", (math.nan, 0.0, 0.0)),
        ("ZYX", "rotation_euler", (0.0, 0.0, math.nan)),
        ("AXIS_ANGLE", "rotation_axis_angle", (math.nan, 0.0, 0.0, 1.0)),
        ("QUATERNION", "rotation_quaternion", (math.nan, 0.0, 0.0, 0.0)),
    ],
)
def test_rotation_readout_of_a_non_finite_rotation_is_none(mode, channel, value):
    obj = add_object("Broken")
    obj.rotation_mode = mode
    setattr(obj, channel, value)
    assert ui_module("quaternion").rotation_readout(obj) is None


def test_rotation_readout_matches_mathutils():
    obj = add_object("Turned")
    obj.rotation_mode = "YXZ"
    obj.rotation_euler = (0.3, -1.1, 2.0)
    q, axis, angle = ui_module("quaternion").rotation_readout(obj)
    expected = Euler((0.3, -1.1, 2.0), "YXZ").to_quaternion()
    expected_axis, expected_angle = expected.to_axis_angle()
    assert q == pytest.approx(tuple(expected), abs=1e-6)
    assert axis == pytest.approx(tuple(expected_axis), abs=1e-6)
    assert angle == pytest.approx(expected_angle, abs=1e-6)


def test_camera_status_without_a_camera():
    icon, text = ui_module("render").camera_status(bpy.context)
    assert icon == "ERROR" and "The scene has no camera" in text


def test_camera_status_of_a_scene_camera_that_is_no_camera():
    bpy.context.scene.camera = add_object("Not a Camera")
    icon, text = ui_module("render").camera_status(bpy.context)
    assert icon == "ERROR" and '"Not a Camera" is not a camera object' in text


def test_camera_status_of_a_panoramic_camera():
    data = bpy.data.cameras.new("Pano")
    data.type = "PANO"
    bpy.context.scene.camera = add_object("Pano", data)
    icon, text = ui_module("render").camera_status(bpy.context)
    assert icon == "ERROR" and "panoramic" in text


def test_camera_status_gives_the_rendered_size():
    bpy.context.scene.camera = add_object("Cam", bpy.data.cameras.new("Cam"))
    render = bpy.context.scene.render
    render.resolution_x, render.resolution_y, render.resolution_percentage = 1001, 333, 33
    assert ui_module("render").camera_status(bpy.context) == ("CAMERA_DATA", "Cam, 330 × 109")
