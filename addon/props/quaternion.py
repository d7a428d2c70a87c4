# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Properties of quaternion rotation: the panel's settings and the last slerp result.

The factories below define each setting once; the operators use them for their own
properties (the Adjust Last Operation panel) and :class:`CGGeometryQuaternionProps`
for the sidebar panel, whose buttons pass the panel's values to the operators.
"""

import math

import bpy

from ..translations import contexts

INPUT_ITEMS = (
    ("AXIS_ANGLE", "Axis and Angle", "Rotate by an angle about an axis"),
    ("QUATERNION", "Quaternion", "Rotate by a quaternion (w, x, y, z); it is normalised"),
)
ORIENTATION_ITEMS = (
    ("GLOBAL", "Global", "The axis is in world coordinates"),
    ("LOCAL", "Local", "The axis is in each object's own (world-space) axes"),
    ("VIEW", "View", "The axis is in the 3D View's axes (X right, Y up, Z towards you)"),
)
PIVOT_ITEMS = (
    ("INDIVIDUAL_ORIGINS", "Individual Origins", "Each object turns about its own origin"),
    ("MEDIAN_POINT", "Median Point", "About the mean of the selected objects' origins"),
    ("CURSOR", "3D Cursor", "About the 3D cursor"),
    ("ACTIVE_ELEMENT", "Active Object", "About the active object's origin"),
)
TARGET_ITEMS = (
    ("OBJECT", "Object", "End at another object's world orientation"),
    ("QUATERNION", "Quaternion", "End at a given value of the rotation channel (w, x, y, z)"),
)
KEY_ITEMS = (
    (
        "EVERY_FRAME",
        "Every Frame",
        "A key on every frame, computed by slerp: the animation is a true slerp",
    ),
    (
        "ENDS",
        "Two Keys",
        "Keys at the two ends only: Blender then interpolates the four components (not a slerp)",
    ),
)
ROTATION_MODE_ITEMS = (
    ("QUATERNION", "Quaternion (WXYZ)", "No gimbal lock"),
    ("XYZ", "XYZ Euler", "X first, then Y, then Z"),
    ("XZY", "XZY Euler", "X first, then Z, then Y"),
    ("YXZ", "YXZ Euler", "Y first, then X, then Z"),
    ("YZX", "YZX Euler", "Y first, then Z, then X"),
    ("ZXY", "ZXY Euler", "Z first, then X, then Y"),
    ("ZYX", "ZYX Euler", "Z first, then Y, then X"),
    ("AXIS_ANGLE", "Axis Angle", "Angle about an axis (W = angle)"),
)


def input_mode_property():
    return bpy.props.EnumProperty(
        name="Rotation", items=INPUT_ITEMS, default="AXIS_ANGLE", description="How it is given"
    )


def axis_property():
    return bpy.props.FloatVectorProperty(
        name="Axis",
        translation_context=contexts.ADDON,
        size=3,
        subtype="XYZ",
        default=(0.0, 0.0, 1.0),
        description="Rotation axis",
    )


def angle_property():
    return bpy.props.FloatProperty(
        name="Angle", subtype="ANGLE", default=math.radians(90.0), description="Rotation angle"
    )


def quaternion_property(name="Quaternion", description="Rotation as (w, x, y, z)"):
    return bpy.props.FloatVectorProperty(
        name=name, size=4, subtype="QUATERNION", default=(1.0, 0.0, 0.0, 0.0),
        description=description,
    )  # fmt: skip


def orientation_property():
    return bpy.props.EnumProperty(
        name="Orientation", items=ORIENTATION_ITEMS, default="GLOBAL",
        description="Axes the rotation is given in",
    )  # fmt: skip


def pivot_property():
    return bpy.props.EnumProperty(
        name="Pivot", items=PIVOT_ITEMS, default="MEDIAN_POINT",
        description="Point the objects turn about",
    )  # fmt: skip


def use_quaternion_mode_property():
    return bpy.props.BoolProperty(
        name="Quaternion Mode",
        default=False,
        description="Set the rotated objects' rotation mode to Quaternion "
        "(otherwise each keeps its mode)",
    )


def target_property():
    return bpy.props.EnumProperty(
        name="Target", items=TARGET_ITEMS, default="OBJECT", description="Where the motion ends"
    )


def frame_start_property():
    return bpy.props.IntProperty(name="Start", default=1, description="First frame")


def frame_end_property():
    return bpy.props.IntProperty(name="End", default=24, description="Last frame")


INTERPOLATION_ITEMS = (
    (
        "SLERP",
        "Slerp",
        "From the current orientation to the target, along the shortest great arc",
    ),
    (
        "SQUAD",
        "Squad",
        "Through the object's rotation keys between the start and end frames (Shoemake's "
        "spherical quadrangle interpolation: smooth angular velocity at every key)",
    ),
)


def interpolation_property():
    return bpy.props.EnumProperty(
        name="Interpolation", items=INTERPOLATION_ITEMS, default="SLERP",
        description="How to interpolate the orientations",
    )  # fmt: skip


def keys_property():
    return bpy.props.EnumProperty(
        name="Keys", items=KEY_ITEMS, default="EVERY_FRAME", description="Which keys to insert"
    )


def rotation_mode_property():
    return bpy.props.EnumProperty(
        name="Mode", items=ROTATION_MODE_ITEMS, default="QUATERNION",
        description="Rotation mode to convert to",
    )  # fmt: skip


class CGGeometryQuaternionProps(bpy.types.PropertyGroup):
    """Properties of quaternion rotation: the panel's settings and the last slerp result."""

    input_mode: input_mode_property()
    axis: axis_property()
    angle: angle_property()
    quaternion: quaternion_property()
    orientation: orientation_property()
    pivot: pivot_property()
    use_quaternion_mode: use_quaternion_mode_property()

    target: target_property()
    target_object: bpy.props.PointerProperty(
        name="Target Object", type=bpy.types.Object, description="Object whose orientation to reach"
    )
    target_quaternion: quaternion_property("Target", "Final rotation channel value (w, x, y, z)")
    frame_start: frame_start_property()
    frame_end: frame_end_property()
    keys: keys_property()
    interpolation: interpolation_property()

    rotation_mode: rotation_mode_property()

    has_slerp_result: bpy.props.BoolProperty(name="Has Result", default=False)
    slerp_object: bpy.props.StringProperty(name="Object", description="Object last animated")
    slerp_keys: bpy.props.EnumProperty(name="Keys", items=KEY_ITEMS)
    slerp_interpolation: bpy.props.EnumProperty(name="Interpolation", items=INTERPOLATION_ITEMS)
    slerp_deviation: bpy.props.FloatProperty(
        name="Deviation",
        subtype="ANGLE",
        description="Largest angle between Blender's interpolation of the keys and the slerp",
    )
    slerp_deviation_frame: bpy.props.FloatProperty(
        name="At Frame", description="Frame of the largest deviation"
    )


CLASSES = (CGGeometryQuaternionProps,)
