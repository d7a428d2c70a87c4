"""Properties of quaternion rotation (settings)."""

import bpy


class CGGeometryQuaternionProps(bpy.types.PropertyGroup):
    """Properties of quaternion rotation (settings)."""


CLASSES = (CGGeometryQuaternionProps,)
