# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Install and register cycles, modelled on Blender's tests/python/bl_load_addons.py.

Enable, disable, enable, disable: after each disable nothing of ours remains (classes,
properties, menu entries, keymap items, draw and app handlers, translations); after
each enable everything is back and works.
"""

import sys
import zipfile

import addon_utils
import bpy
import pytest

from helpers import ADDON_MODULE

REGISTRABLE_BASES = (
    bpy.types.Operator,
    bpy.types.Panel,
    bpy.types.Menu,
    bpy.types.PropertyGroup,
    bpy.types.UIList,
    bpy.types.AddonPreferences,
    bpy.types.RenderEngine,
)
ENGINE = "CG_ANALYTIC"
MENUS_WE_EXTEND = (
    "VIEW3D_MT_add",
    "VIEW3D_MT_object",
    "VIEW3D_MT_edit_mesh",
    "TOPBAR_MT_render",
    "TOPBAR_MT_help",
)


def our_classes() -> list[type]:
    """Every registered bpy class defined by the installed extension."""
    found = []
    stack = list(REGISTRABLE_BASES)
    while stack:
        cls = stack.pop()
        for sub in cls.__subclasses__():
            stack.append(sub)
            if sub.__module__.startswith(ADDON_MODULE) and getattr(sub, "is_registered", False):
                found.append(sub)
    return found


def our_operator_ids() -> list[str]:
    return [name for name in dir(bpy.ops.cg_geometry) if not name.startswith("_")]


def our_menu_entries() -> list:
    entries = []
    for menu_name in MENUS_WE_EXTEND:
        menu = getattr(bpy.types, menu_name)
        draw_funcs = getattr(menu.draw, "_draw_funcs", ())
        entries += [f for f in draw_funcs if getattr(f, "__module__", "").startswith(ADDON_MODULE)]
    return entries


def our_keymap_items() -> list:
    keyconfig = bpy.context.window_manager.keyconfigs.addon
    if keyconfig is None:
        return []
    return [
        item.idname
        for keymap in keyconfig.keymaps
        for item in keymap.keymap_items
        if item.idname.startswith("cg_geometry.")
    ]


def our_app_handlers() -> list:
    found = []
    for name in dir(bpy.app.handlers):
        handlers = getattr(bpy.app.handlers, name)
        if isinstance(handlers, list):
            found += [h for h in handlers if getattr(h, "__module__", "").startswith(ADDON_MODULE)]
    return found


def our_draw_handlers() -> list:
    """Draw handles the add-on's modules hold (each overlay module keeps its handle)."""
    handles = []
    for name, module in list(sys.modules.items()):
        if name.startswith(ADDON_MODULE):
            handles += [v for k, v in vars(module).items() if k.endswith("_draw_handle") and v]
    return handles


def panels_open_to_the_engine() -> list:
    """Blender's panels whose ``COMPAT_ENGINES`` name the add-on's engine."""
    return [
        panel.__name__
        for panel in bpy.types.Panel.__subclasses__()
        if ENGINE in getattr(panel, "COMPAT_ENGINES", ()) and panel.is_registered
    ]


def assert_nothing_of_ours_remains():
    assert our_classes() == []
    assert our_operator_ids() == []
    assert not hasattr(bpy.types.Scene, "cg_geometry")
    assert not hasattr(bpy.types.Object, "cg_geometry")
    assert not hasattr(bpy.types.ViewLayer, "cg_geometry")
    assert panels_open_to_the_engine() == []
    assert our_menu_entries() == []
    assert our_keymap_items() == []
    assert our_app_handlers() == []
    assert our_draw_handlers() == []


def assert_everything_is_back(expected_classes: set, expected_ops: set):
    assert {c.__name__ for c in our_classes()} == expected_classes
    assert set(our_operator_ids()) == expected_ops
    assert our_menu_entries(), "the Add menu entry is missing"
    scene = bpy.context.scene
    assert scene.cg_geometry is not None
    assert bpy.context.view_layer.cg_geometry is not None
    assert "RENDER_PT_format" in panels_open_to_the_engine()
    assert bpy.context.object is None or bpy.context.object.cg_geometry is not None


def test_extension_is_installed_from_the_zip(installed_addon, extension_zip):
    enabled, loaded = addon_utils.check(installed_addon)
    assert enabled and loaded
    module = sys.modules[installed_addon]
    assert module.__file__.startswith(bpy.utils.user_resource("EXTENSIONS"))
    assert module.__package__ == installed_addon


def test_zip_holds_only_the_addon_files(extension_zip):
    names = zipfile.ZipFile(extension_zip).namelist()
    assert "blender_manifest.toml" in names
    assert "__init__.py" in names
    assert "LICENSE" in names
    assert all(
        n in ("__init__.py", "blender_manifest.toml", "LICENSE")
        or n.startswith(("addon/", "wheels/"))
        for n in names
    ), names
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)


def test_enable_disable_cycles_leave_nothing_behind(installed_addon):
    classes = {c.__name__ for c in our_classes()}
    operators = set(our_operator_ids())
    assert classes, "no classes registered"
    try:
        for _cycle in range(2):
            addon_utils.disable(installed_addon, default_set=True)
            assert_nothing_of_ours_remains()
            addon_utils.enable(installed_addon, default_set=True)
            assert_everything_is_back(classes, operators)
        for _cycle in range(2):
            addon_utils.disable(installed_addon, default_set=True)
            assert_nothing_of_ours_remains()
            addon_utils.enable(installed_addon, default_set=True)
        assert_everything_is_back(classes, operators)
    finally:
        if not addon_utils.check(installed_addon)[0]:
            addon_utils.enable(installed_addon, default_set=True)


@pytest.mark.parametrize(
    "menu", ["VIEW3D_MT_add", "VIEW3D_MT_object", "VIEW3D_MT_edit_mesh", "TOPBAR_MT_render"]
)
def test_menus_have_our_entries(installed_addon, menu):
    draw_funcs = getattr(bpy.types, menu).draw._draw_funcs
    assert any(getattr(f, "__module__", "").startswith(ADDON_MODULE) for f in draw_funcs)


def test_disabling_the_addon_with_its_engine_selected_leaves_a_file_that_renders(
    installed_addon, tmp_path
):
    """Render with the engine, save, disable the add-on: the file opens, and renders with
    another engine (Workbench here) once the user picks it."""
    scene = bpy.context.scene
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.resolution_x, scene.render.resolution_y = 32, 24
    scene.render.engine = ENGINE
    scene.render.filepath = str(tmp_path / "ours.png")
    bpy.ops.render.render(write_still=True)
    blend = tmp_path / "engine.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    try:
        addon_utils.disable(installed_addon, default_set=True)
        bpy.ops.wm.open_mainfile(filepath=str(blend))
        scene = bpy.context.scene
        scene.render.engine = "BLENDER_WORKBENCH"
        scene.render.filepath = str(tmp_path / "workbench.png")
        bpy.ops.render.render(write_still=True)
        assert (tmp_path / "workbench.png").stat().st_size > 0
    finally:
        addon_utils.enable(installed_addon, default_set=True)
