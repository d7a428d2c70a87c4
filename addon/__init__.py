# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Registration of the add-on's Blender-side modules, in dependency order.

This module never imports ``bpy`` at module level, so ``import addon.geometry`` works in
plain Python. The Blender-side modules are imported inside ``register()``; each one
provides its own ``register()`` and ``unregister()``.
"""

import importlib

# Registered in this order, unregistered in reverse: the interface translations, property
# groups, then operators, then the user interface that refers to both.
MODULE_NAMES = (
    "translations",
    "props",
    "ops.line_fit",
    "ops.fit",
    "ops.ray_cast",
    "ops.mesh_rays",
    "ops.closest_points",
    "ops.quadric",
    "ops.quaternion",
    "ops.barycentric",
    "ops.render",
    "engine",
    "ui.line_fit",
    "ui.ray_cast",
    "ui.mesh_rays",
    "ui.closest_points",
    "ui.quadric",
    "ui.quaternion",
    "ui.barycentric",
    "ui.render",
    "ui.menus",
)


def _modules():
    return [importlib.import_module(f".{name}", __name__) for name in MODULE_NAMES]


def register():
    registered = []
    try:
        for module in _modules():
            module.register()
            registered.append(module)
    except Exception:
        for module in reversed(registered):
            module.unregister()
        raise


def unregister():
    for module in reversed(_modules()):
        module.unregister()
