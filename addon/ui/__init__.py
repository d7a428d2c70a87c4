"""Sidebar panels in the "CG Geometry" tab, menu entries and the viewport overlays."""
