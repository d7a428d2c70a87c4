"""CG Geometry extension entry point: registration lives in the ``addon`` package."""

from .addon import register, unregister

__all__ = ["register", "unregister"]
