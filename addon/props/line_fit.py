"""Properties of the least-squares line fit (method, plane and the last result)."""

import bpy


class CGGeometryLineFitProps(bpy.types.PropertyGroup):
    """Properties of the least-squares line fit (method, plane and the last result)."""


CLASSES = (CGGeometryLineFitProps,)
