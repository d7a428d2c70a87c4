"""Operators for barycentric weights on the selected faces of meshes in Edit Mode.

- ``cg_geometry.barycentric_weights``: the weights of a query point (the 3D cursor, or a
  given point; world space) on every selected face of every mesh in Edit Mode, the point
  projected onto each face's plane. Zero-area faces are reported and skipped. The last
  result goes to ``scene.cg_geometry.barycentric`` for the panel and the overlay.
- ``cg_geometry.barycentric_colors``: the face-corner color attribute "barycentric", each
  triangle of the selected faces (as Blender triangulates them) with one red, one green
  and one blue corner, so the renderers show the weights interpolated across the face.
- ``cg_geometry.interpolate_at_point``: the weights on the active face applied to an
  attribute (UV map, color, float or vector; point, corner or face domain).
"""

from typing import NamedTuple

import bpy
import numpy as np

from ..geometry import DegenerateGeometryError, face_weights
from ..props.barycentric import COLOR_TYPE_ITEMS, MAX_CORNERS, MAX_ROWS, SOURCE_ITEMS
from ..scene.arrays import attribute_array
from ..scene.errors import SceneInputError
from ..scene.faces import (
    check_color_attribute,
    corner_color_indices,
    edit_mesh_objects,
    face_attribute,
    face_offsets,
    object_mode,
    read_selected_faces,
    show_color_attributes,
    synced_copy,
    write_corner_colors,
)
from ..ui.barycentric import update_overlay
from .common import poll_edit_mesh, report, reports_errors, require_finite_properties

COLOR_ATTRIBUTE = "barycentric"
# Corner color per color index 0, 1, 2: red, green, blue (opaque).
RGB = ((1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1))
# Blender stores float32 coordinates: a point snapped onto an edge is off it by about
# 1e-7 of the face's size, so it should still count as inside.
DEFAULT_TOLERANCE = 1e-6


class QueryPointProperties:
    """Operator properties choosing the query point."""

    source: bpy.props.EnumProperty(name="Query Point", items=SOURCE_ITEMS, default="CURSOR")
    point: bpy.props.FloatVectorProperty(
        name="Point", description="World-space query point", size=3, subtype="XYZ", unit="LENGTH"
    )
    tolerance: bpy.props.FloatProperty(
        name="Inside Tolerance",
        description="How far outside a face a point may be and still count as inside it, as a "
        "fraction of the face's height (triangles) or longest edge (polygons)",
        default=DEFAULT_TOLERANCE,
        min=0.0,
        max=0.1,
        precision=7,
    )

    def query_point(self, context) -> np.ndarray:
        """The query point (world space); raises for a non-finite point or tolerance."""
        require_finite_properties(self, "point", "tolerance")
        location = context.scene.cursor.location if self.source == "CURSOR" else self.point
        return np.array(tuple(location), dtype=np.float64)

    def draw_query(self, layout) -> None:
        layout.use_property_split = True
        layout.prop(self, "source")
        if self.source == "POINT":
            layout.prop(self, "point")
        layout.prop(self, "tolerance")


class Weights(NamedTuple):
    """Weights of the query point on the selected faces of all meshes in Edit Mode.

    ``meshes``/``results`` per mesh; a face is addressed by ``(mesh index, row)``.
    ``order`` lists the first faces with weights (enough for the panel's table): those
    containing the projected point first, then by distance to their plane; ``count`` is
    the number of faces with weights. ``active`` is the mesh's active face when it is
    selected and has weights (``active_is_mesh_active``), else the first in ``order``.
    """

    meshes: list
    results: list
    order: list
    count: int
    active: tuple
    active_is_mesh_active: bool
    degenerate: int
    inside: int


def compute_weights(context, point: np.ndarray, tolerance: float) -> Weights:
    """Weights of ``point`` on every selected face; raises if there is none to compute."""
    meshes = [read_selected_faces(obj) for obj in edit_mesh_objects(context)]
    meshes = [mesh for mesh in meshes if len(mesh.faces)]
    if not meshes:
        raise SceneInputError("No face is selected; select faces in Edit Mode first")
    results = [
        face_weights(point, m.positions, m.corner_vertices, m.starts, m.sizes, tolerance)
        for m in meshes
    ]
    mesh_index = np.concatenate([np.full(len(m.faces), i) for i, m in enumerate(meshes)])
    row = np.concatenate([np.arange(len(m.faces)) for m in meshes])
    valid = np.concatenate([r.valid for r in results])
    inside = np.concatenate([r.inside for r in results])
    distance = np.concatenate([r.distance for r in results])
    if not valid.any():
        raise DegenerateGeometryError(
            "All {count} selected face(s) have zero area, so no weights exist; "
            "select faces with area",
            count=len(valid),
        )
    candidates = np.flatnonzero(valid)
    ranked = candidates[np.lexsort((np.abs(distance[candidates]), ~inside[candidates]))]
    shown = ranked[: MAX_ROWS + 1]
    order = list(zip(mesh_index[shown].tolist(), row[shown].tolist(), strict=True))
    active, is_mesh_active = order[0], False
    first = meshes[0]
    if first.obj == context.view_layer.objects.active and first.active_face >= 0:
        active_row = int(np.searchsorted(first.faces, first.active_face))
        if results[0].valid[active_row]:
            active, is_mesh_active = (0, active_row), True
    return Weights(
        meshes,
        results,
        order,
        len(candidates),
        active,
        is_mesh_active,
        degenerate=int(np.count_nonzero(~valid)),
        inside=int(np.count_nonzero(inside)),
    )


def face_corner_weights(weights: Weights, face: tuple) -> np.ndarray:
    """The weights ``(n,)`` of the corners of ``face`` (a ``(mesh index, row)`` pair)."""
    mesh, row = face
    result = weights.results[mesh]
    offset = result.offsets[row]
    return result.weights[offset : offset + weights.meshes[mesh].sizes[row]]


def _store_face(item, weights: Weights, face: tuple) -> None:
    mesh_index, row = face
    mesh, result = weights.meshes[mesh_index], weights.results[mesh_index]
    start, size = int(mesh.starts[row]), int(mesh.sizes[row])
    item.object_name = mesh.obj.name
    item.face = int(mesh.faces[row])
    item.corner_count = size
    item.inside = bool(result.inside[row])
    item.distance = float(result.distance[row])
    item.projected = result.projected[row]
    item.corners.clear()
    shown = min(size, MAX_CORNERS)
    vertices = mesh.corner_vertices[start : start + shown].tolist()
    for vertex, weight in zip(vertices, face_corner_weights(weights, face)[:shown], strict=True):
        corner = item.corners.add()
        corner.vertex = vertex
        corner.weight = float(weight)
        corner.position = mesh.positions[vertex]


def store_weights(props, point: np.ndarray, weights: Weights) -> None:
    """Write the last weights to ``scene.cg_geometry.barycentric``."""
    props.has_result = True
    props.query_point = point
    props.face_count = weights.count
    props.inside_count = weights.inside
    props.degenerate_count = weights.degenerate
    props.active_is_mesh_active = weights.active_is_mesh_active
    _store_face(props.active, weights, weights.active)
    props.faces.clear()
    others = (face for face in weights.order if face != weights.active)
    for _, face in zip(range(MAX_ROWS), others, strict=False):
        _store_face(props.faces.add(), weights, face)


def report_weights(operator, weights: Weights) -> None:
    report(
        operator,
        "INFO",
        "Weights on {count} face(s); {inside} contain the projected point",
        count=weights.count,
        inside=weights.inside,
    )
    report_skipped(operator, weights)


def report_skipped(operator, weights: Weights) -> None:
    if weights.degenerate:
        report(
            operator,
            "WARNING",
            "Skipped {count} selected face(s) with zero area",
            count=weights.degenerate,
        )


class CG_OT_barycentric_weights(QueryPointProperties, bpy.types.Operator):
    """Barycentric weights of the 3D cursor (or a point) on every selected face, the point projected onto each face"""

    bl_idname = "cg_geometry.barycentric_weights"
    bl_label = "Barycentric Weights"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return poll_edit_mesh(cls, context)

    def draw(self, context):
        self.draw_query(self.layout)

    @reports_errors
    def execute(self, context):
        point = self.query_point(context)
        weights = compute_weights(context, point, self.tolerance)
        store_weights(context.scene.cg_geometry.barycentric, point, weights)
        update_overlay(context)
        report_weights(self, weights)
        return {"FINISHED"}


class CG_OT_interpolate_at_point(QueryPointProperties, bpy.types.Operator):
    """Interpolate an attribute (UV map, color, float or vector) at the query point on the active face with its barycentric weights"""

    bl_idname = "cg_geometry.interpolate_at_point"
    bl_label = "Interpolate at Point"
    bl_options = {"REGISTER", "UNDO"}

    attribute: bpy.props.StringProperty(
        name="Attribute", description="Name of the attribute to interpolate"
    )

    @classmethod
    def poll(cls, context):
        return poll_edit_mesh(cls, context)

    def draw(self, context):
        self.layout.prop(self, "attribute")
        self.draw_query(self.layout)

    @reports_errors
    def execute(self, context):
        if not self.attribute:
            raise SceneInputError("Choose the attribute to interpolate")
        point = self.query_point(context)
        weights = compute_weights(context, point, self.tolerance)
        mesh_index, row = weights.active
        mesh = weights.meshes[mesh_index]
        face = int(mesh.faces[row])
        with synced_copy(mesh.obj) as copy:
            values = face_attribute(copy, self.attribute, face)
        if values.domain == "FACE":
            value = values.values[0]
        else:
            value = face_corner_weights(weights, weights.active) @ values.values
        inside = bool(weights.results[mesh_index].inside[row])

        props = context.scene.cg_geometry.barycentric
        store_weights(props, point, weights)
        props.has_value = True
        props.value_attribute = self.attribute
        props.value_domain = values.domain
        props.value_type = values.data_type
        props.value_size = len(value)
        props.value = np.pad(value, (0, 4 - len(value)))
        props.value_object = mesh.obj.name
        props.value_face = face
        props.value_inside = inside
        update_overlay(context)
        report(
            self,
            "INFO",
            "'{attribute}' at the query point on face {face} of '{object}': {value}",
            attribute=self.attribute,
            face=face,
            object=mesh.obj.name,
            value="(" + ", ".join(f"{v:.6g}" for v in value) + ")",
        )
        report_skipped(self, weights)
        if not inside and values.domain != "FACE":
            report(
                self,
                "WARNING",
                "The query point projects outside the face, so the value is extrapolated",
            )
        return {"FINISHED"}


class CG_OT_barycentric_colors(bpy.types.Operator):
    """Color the corners of each triangle of the selected faces red, green and blue (attribute "barycentric"), so the shading shows the barycentric weights"""

    bl_idname = "cg_geometry.barycentric_colors"
    bl_label = "Barycentric Colors"
    bl_options = {"REGISTER", "UNDO"}

    data_type: bpy.props.EnumProperty(name="Color Type", items=COLOR_TYPE_ITEMS)
    show_in_viewport: bpy.props.BoolProperty(
        name="Show in Viewport",
        description="Switch the 3D Views to Solid shading colored by the attribute",
        default=True,
    )

    @classmethod
    def poll(cls, context):
        return poll_edit_mesh(cls, context)

    @reports_errors
    def execute(self, context):
        objects = [obj for obj in edit_mesh_objects(context) if obj.data.total_face_sel]
        if not objects:
            raise SceneInputError("No face is selected; select faces in Edit Mode first")
        for obj in objects:
            check_color_attribute(obj.data, COLOR_ATTRIBUTE)
        faces = triangles = 0
        with object_mode(context):
            plans = []
            for obj in objects:
                mesh = obj.data
                selected = np.flatnonzero(attribute_array(mesh, ".select_poly")[:, 0])
                starts, sizes = face_offsets(mesh)
                starts, sizes = starts[selected], sizes[selected]
                plans.append((mesh, corner_color_indices(mesh, selected, starts, sizes)))
                faces += len(selected)
                triangles += int(sizes.sum()) - 2 * len(selected)
            # Everything is computed: from here on the meshes change.
            for mesh, colors in plans:
                write_corner_colors(mesh, COLOR_ATTRIBUTE, self.data_type, RGB, colors)
        if self.show_in_viewport:
            show_color_attributes(context.screen)
        report(
            self,
            "INFO",
            "Colored {faces} face(s), {triangles} triangle(s), on {meshes} mesh(es)",
            faces=faces,
            triangles=triangles,
            meshes=len(objects),
        )
        return {"FINISHED"}


CLASSES = (CG_OT_barycentric_weights, CG_OT_interpolate_at_point, CG_OT_barycentric_colors)
register, unregister = bpy.utils.register_classes_factory(CLASSES)
