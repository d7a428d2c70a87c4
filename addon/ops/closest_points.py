# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Operator ``cg_geometry.closest_points_from_mesh``: the nearest analytic surface of the
vertices or face centres of the selected meshes and the points of the selected point
clouds, as the attributes ``cg_distance``, ``cg_closest_point``, ``cg_closest_normal``,
``cg_closest_index``, ``cg_closest_element`` and ``cg_inside`` (see
:mod:`..scene.closest_points`, the script API).
"""

import bpy
from bpy.app.translations import pgettext_tip

from ..props.closest_points import DOMAIN_ITEMS, domain_property
from ..scene.closest_points import KINDS, closest_points_from_objects
from .common import poll_require, report, reports_errors

DOMAIN_NAMES = {identifier: name for identifier, name, _ in DOMAIN_ITEMS}


def store_result(props, result) -> None:
    """Record ``result`` in ``scene.cg_geometry.closest_points`` for the sidebar panel."""
    props.has_result = True
    props.object_name = result.objects[0]
    props.object_count = len(result.objects)
    props.result_domain = result.domain
    props.elements = result.elements
    props.inside = result.inside
    props.nearest = result.nearest
    props.farthest = result.farthest
    props.seconds = result.seconds


class CG_OT_closest_points_from_mesh(bpy.types.Operator):
    """Measure the signed distance from every vertex or face centre of the selected meshes (and every point of the selected point clouds) to the nearest analytic surface, and store it as attributes (cg_distance, cg_closest_point, cg_closest_normal, cg_closest_index, cg_inside)"""

    bl_idname = "cg_geometry.closest_points_from_mesh"
    bl_label = "Closest Points from Mesh"
    bl_options = {"REGISTER", "UNDO"}

    domain: domain_property()

    @classmethod
    def poll(cls, context):
        return poll_require(
            cls, context.mode == "OBJECT", "Switch to Object Mode first"
        ) and poll_require(
            cls,
            any(obj.type in KINDS for obj in context.selected_objects),
            "Select a mesh or a point cloud",
        )

    @reports_errors
    def execute(self, context):
        result = closest_points_from_objects(context, domain=self.domain)
        store_result(context.scene.cg_geometry.closest_points, result)
        report(
            self,
            "INFO",
            "Measured {elements} elements of {count} object(s) ({domain}) in {seconds:.2f} s: "
            "{inside} inside, distances {nearest:.4g} to {farthest:.4g}; see the attributes "
            "cg_distance, cg_closest_point, cg_closest_normal, cg_closest_index, cg_inside",
            elements=result.elements,
            count=len(result.objects),
            domain=pgettext_tip(DOMAIN_NAMES[result.domain]),
            seconds=result.seconds,
            inside=result.inside,
            nearest=result.nearest,
            farthest=result.farthest,
        )
        if result.skipped:
            report(
                self,
                "WARNING",
                "Left out {count} quadric(s) that have no closest points here (elliptic ones, "
                "clipped spheres, ellipsoids and hyperboloids): {names}",
                count=len(result.skipped),
                names=", ".join(result.skipped),
            )
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((CG_OT_closest_points_from_mesh,))
