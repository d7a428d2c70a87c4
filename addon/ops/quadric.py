"""Operators for quadric surfaces: ``cg_geometry.add_quadric`` and ``cg_geometry.quadric_to_mesh``.

``add_quadric`` adds an Empty carrying the quadric's settings (shape, parameters,
height range; Adjust Last Operation edits them) with its wire preview. ``quadric_to_mesh``
makes a real mesh with faces of each selected quadric's displayed part, placed where the
Empty is, so it renders, exports and can be edited like any mesh.
"""

import bpy
import numpy as np
from bpy_extras.object_utils import AddObjectHelper
from mathutils import Matrix

from ..props.quadric import draw_parameters, parameter_annotations
from ..scene.arrays import matrix_array
from ..scene.collections import add_empty, editable_collections
from ..scene.quadrics import (
    is_quadric,
    local_quadric,
    named_errors,
    polygon_mesh,
    surface_mesh,
)
from .common import (
    poll_object_mode,
    poll_require,
    report,
    reports_errors,
    require_finite_properties,
)

# A world matrix further than this from location · rotation · scale (per entry) is sheared.
SHEAR_TOLERANCE = 1e-6
# The settings copied from the operator to the new Empty (the preview flag goes last).
PARAMETERS = tuple(parameter_annotations())


class CG_OT_add_quadric(AddObjectHelper, bpy.types.Operator):
    """Add an analytic quadric surface: an Empty whose shape is exact for ray casting and rendering"""

    bl_idname = "cg_geometry.add_quadric"
    bl_label = "Quadric"
    bl_options = {"REGISTER", "UNDO"}

    __annotations__ = {**parameter_annotations()}

    @classmethod
    def poll(cls, context):
        return poll_object_mode(cls, context)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        draw_parameters(layout, self)
        layout.separator()
        layout.prop(self, "align")
        layout.prop(self, "location")
        layout.prop(self, "rotation")

    @reports_errors
    def execute(self, context):
        require_finite_properties(self, *PARAMETERS, "location", "rotation")
        surface_mesh(self, 3, 1)  # raises on parameters without a surface: nothing added yet
        obj = add_empty(context, "Quadric", operator=self)
        obj.empty_display_type = "PLAIN_AXES"
        obj.empty_display_size = 0.25
        settings = obj.cg_geometry.quadric
        for name in PARAMETERS:
            setattr(settings, name, getattr(self, name))
        settings.enabled = True  # builds the preview once
        return {"FINISHED"}


class CG_OT_quadric_to_mesh(bpy.types.Operator):
    """Make a mesh with faces of each selected quadric (its displayed height range), where the quadric is"""

    bl_idname = "cg_geometry.quadric_to_mesh"
    bl_label = "Quadric to Mesh"
    bl_options = {"REGISTER", "UNDO"}

    segments: bpy.props.IntProperty(
        name="Segments", description="Vertices around the axis", default=64, min=3, max=1024
    )
    rings: bpy.props.IntProperty(
        name="Rings",
        description="Bands along the axis (per connected piece)",
        default=32,
        min=1,
        max=1024,
    )
    smooth: bpy.props.BoolProperty(name="Shade Smooth", default=True)

    @classmethod
    def poll(cls, context):
        return poll_object_mode(cls, context) and poll_require(
            cls,
            any(is_quadric(obj) for obj in context.selected_objects),
            "Select a quadric Empty (Add › CG Geometry › Quadric)",
        )

    @reports_errors
    def execute(self, context):
        quadrics = [obj for obj in context.selected_objects if is_quadric(obj)]
        depsgraph = context.evaluated_depsgraph_get()
        built = []
        for obj in quadrics:  # compute every mesh first: a bad one cancels before any is made
            with named_errors(obj):
                settings = obj.cg_geometry.quadric
                matrix = obj.evaluated_get(depsgraph).matrix_world
                local_quadric(settings).transformed(matrix_array(matrix))  # checks the transform
                built.append(
                    (obj, Matrix(matrix), surface_mesh(settings, self.segments, self.rings))
                )
        # A quadric from a library goes to the nearest collection that can take objects.
        targets = [
            editable_collections(context.view_layer, obj.users_collection) for obj, *_ in built
        ]

        for obj in context.selected_objects:
            obj.select_set(False)
        for (obj, matrix, mesh), collections in zip(built, targets, strict=True):
            name = f"{obj.name} Mesh"
            result = bpy.data.objects.new(name, polygon_mesh(name, mesh, self.smooth))
            _place(result, matrix)
            for collection in collections:
                collection.objects.link(result)
            result.select_set(True)
            context.view_layer.objects.active = result
        report(self, "INFO", "Made {count} mesh(es) from quadrics", count=len(built))
        return {"FINISHED"}


def _place(obj, matrix: Matrix) -> None:
    """Give the unparented ``obj`` the world matrix ``matrix``, shear included.

    An object's own transform (location, rotation, scale) cannot shear, so setting a
    sheared ``matrix_world`` (a quadric rotated under a non-uniformly scaled parent) keeps
    only its nearest location, rotation and scale; the rest goes into the vertices.
    """
    obj.matrix_world = matrix
    shear = obj.matrix_basis.inverted() @ matrix
    if np.abs(matrix_array(shear) - np.eye(4)).max() > SHEAR_TOLERANCE:
        obj.data.transform(shear)


register, unregister = bpy.utils.register_classes_factory(
    (CG_OT_add_quadric, CG_OT_quadric_to_mesh)
)
