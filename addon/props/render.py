"""Properties of the analytic surface render (pass, output image)."""

import bpy


class CGGeometryRenderProps(bpy.types.PropertyGroup):
    """Properties of the analytic surface render (pass, output image)."""


CLASSES = (CGGeometryRenderProps,)
