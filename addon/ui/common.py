# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Shared pieces of the user interface: the sidebar tab every panel lives in, the order
of its panels, the box of a tool's last result, and the name/value rows and number
formatting the panels show results with."""

from ..translations import contexts

SIDEBAR_CATEGORY = "CG Geometry"

# ``bl_order`` of the tab's panels, in the order of the workflow: cast rays and render
# the analytic surfaces, shape the surfaces, then the mesh and rotation tools, fitting
# last. Gaps leave room for panels in between.
ORDER_RAY_CASTING = 0
ORDER_MESH_RAYS = 5
ORDER_CLOSEST_POINTS = 7
ORDER_RENDER = 10
ORDER_QUADRIC = 20
ORDER_BARYCENTRIC = 30
ORDER_QUATERNION = 40
ORDER_FIT = 50

# Share of a vector row's width taken by its name; the components split the rest.
VECTOR_NAME_FACTOR = 0.3


class CGSidebarPanel:
    """Mixin for the panels of the "CG Geometry" tab in the 3D View sidebar."""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = SIDEBAR_CATEGORY


def value_row(
    layout,
    name: str,
    value: str,
    icon: str = "NONE",
    translate_value: bool = False,
    text_ctxt: str = "",
):
    """A row with a translatable ``name`` (in ``text_ctxt``) and a ``value`` (numbers
    are not translated)."""
    row = layout.row()
    row.label(text=name, icon=icon, text_ctxt=text_ctxt)
    row.label(text=value, translate=translate_value)


def result_box(layout, title: str, props):
    """The box of a tool's last result: ``title``, the object it ran on and the domain
    it wrote (``props.object_name``, ``props.result_domain``); the caller adds its rows."""
    box = layout.box()
    box.label(text=title, icon="INFO")
    row = box.row()
    row.label(text="Object")
    row.label(text=props.object_name, translate=False)
    row = box.row()
    row.label(text="Domain", text_ctxt=contexts.ADDON)
    row.prop(props, "result_domain", text="", emboss=False)
    return box


def vector_row(layout, name: str, values, digits: int = 4, text_ctxt: str = ""):
    """A row with a translatable ``name`` and each component of ``values`` in a column
    of its own (``digits`` significant digits), so that every component stays readable
    at the sidebar's default width."""
    split = layout.split(factor=VECTOR_NAME_FACTOR)
    split.label(text=name, text_ctxt=text_ctxt)
    row = split.row(align=True)
    for value in values:
        row.label(text=f"{value:.{digits}g}", translate=False)


def format_vector(values) -> str:
    """``(x, y, z)`` with four significant digits per component."""
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"
