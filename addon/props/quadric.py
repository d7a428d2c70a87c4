"""Properties of an analytic quadric surface carried by an Empty (shape and parameters)."""

import bpy


class CGGeometryQuadricProps(bpy.types.PropertyGroup):
    """Properties of an analytic quadric surface carried by an Empty (shape and parameters)."""


CLASSES = (CGGeometryQuadricProps,)
