"""Properties of ray casting (settings and the last hit)."""

import bpy


class CGGeometryRayProps(bpy.types.PropertyGroup):
    """Properties of ray casting (settings and the last hit)."""


CLASSES = (CGGeometryRayProps,)
