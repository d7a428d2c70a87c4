"""Shared pieces of the user interface: the sidebar tab every panel lives in."""

SIDEBAR_CATEGORY = "CG Geometry"


class CGSidebarPanel:
    """Mixin for the panels of the "CG Geometry" tab in the 3D View sidebar."""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = SIDEBAR_CATEGORY
