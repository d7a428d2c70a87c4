"""Properties of barycentric weights (query point and the last result)."""

import bpy


class CGGeometryBarycentricProps(bpy.types.PropertyGroup):
    """Properties of barycentric weights (query point and the last result)."""


CLASSES = (CGGeometryBarycentricProps,)
