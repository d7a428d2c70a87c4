# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The API differences between Blender releases (``addon.scene.compat``), on both sides.

``make test`` runs this module on Blender 4.5 LTS and on 5.3, so each spelling runs
against the real API it is written for; the older spelling is also forced on the newer
Blender, where both must give the same curves. The rotation keys Convert Rotation Mode
writes are compared with curves committed in ``data/converted_rotation_curves.json``, so
every supported release is seen to write the same animation.

    CG_GEOMETRY_WRITE_CURVES=1 python -m pytest tests/blender/test_compat.py

rewrites that file from the running Blender (review the diff: it is the expectation).
"""

import importlib
import json
import math
import os
import pathlib
import re
import warnings

import bpy
import numpy as np
import OpenEXR
import pytest
from bpy_extras import anim_utils
from mathutils import Quaternion

GROUP = "Object Transforms"
CURVES_FILE = pathlib.Path(__file__).parent / "data" / "converted_rotation_curves.json"


@pytest.fixture
def compat(installed_addon):
    return importlib.import_module(f"{installed_addon}.addon.scene.compat")


def add_empty(name: str, mode: str = "XYZ"):
    obj = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = mode
    return obj


def channelbag(obj):
    animation = obj.animation_data
    return anim_utils.action_get_channelbag_for_slot(animation.action, animation.action_slot)


def keyed_bag():
    """The channelbag of an Empty with location keys (Blender puts them in its group)."""
    obj = add_empty("Keyed")
    obj.keyframe_insert("location", frame=1, group=GROUP)
    return channelbag(obj)


def fcurve_new_accepts_group_name(bag) -> bool:
    try:
        bag.fcurves.new("scale", index=0, group_name=GROUP)
    except TypeError:
        return False
    return True


def test_the_group_name_feature_is_detected_as_blender_has_it(compat):
    bag = keyed_bag()
    assert compat.FCURVE_NEW_TAKES_GROUP is fcurve_new_accepts_group_name(bag)
    assert compat.FCURVE_NEW_TAKES_GROUP is (bpy.app.version >= (5, 0, 0))


def spellings(compat) -> list[bool]:
    """The spellings of ``new_fcurve`` this Blender can run: the older one always."""
    return [True, False] if compat.FCURVE_NEW_TAKES_GROUP else [False]


@pytest.mark.parametrize("group", [GROUP, "Custom Group"])
def test_new_fcurve_goes_to_its_group_in_every_spelling(compat, monkeypatch, group):
    for takes_group in spellings(compat):
        bpy.ops.wm.read_homefile(use_empty=True)
        monkeypatch.setattr(compat, "FCURVE_NEW_TAKES_GROUP", takes_group)
        bag = keyed_bag()
        fcurve = compat.new_fcurve(bag, "rotation_quaternion", 2, group)
        assert (fcurve.data_path, fcurve.array_index) == ("rotation_quaternion", 2)
        assert fcurve.group.name == group
        assert bag.fcurves.find("rotation_quaternion", index=2) == fcurve
        assert sorted(g.name for g in bag.groups) == sorted({GROUP, group})  # found, not doubled
        channels = [(c.data_path, c.array_index) for c in bag.groups[group].channels]
        assert ("rotation_quaternion", 2) in channels
        assert len(bag.fcurves) == 4


def test_new_fcurve_refuses_a_curve_that_exists_in_every_spelling(compat, monkeypatch):
    for takes_group in spellings(compat):
        bpy.ops.wm.read_homefile(use_empty=True)
        monkeypatch.setattr(compat, "FCURVE_NEW_TAKES_GROUP", takes_group)
        bag = keyed_bag()
        with pytest.raises(RuntimeError, match="already exists"):
            compat.new_fcurve(bag, "location", 0, GROUP)
        assert len(bag.fcurves) == 3


# --- the same animation on every release ---------------------------------------------------


def key_spin(obj):
    """Euler keys every 10 frames (two whole turns about Z, a tilt about X), one constant."""
    obj.delta_rotation_euler = (0.2, -0.1, 0.3)
    for index, frame in enumerate(range(1, 82, 10)):
        obj.rotation_euler = (math.radians(20 * math.sin(index)), 0.0, math.radians(90 * index))
        obj.keyframe_insert("rotation_euler", frame=frame, group=GROUP)
    for fcurve in channelbag(obj).fcurves:
        fcurve.keyframe_points[3].interpolation = "CONSTANT"


def key_tumble(obj):
    """Quaternion keys through the XYZ Euler flip at 90° about Y."""
    obj.delta_rotation_quaternion = Quaternion((1, 0, 0), 0.5)
    for frame in range(1, 38, 4):
        obj.rotation_quaternion = Quaternion((0.05, 1, 0.05), math.radians(10 * (frame - 1)))
        obj.keyframe_insert("rotation_quaternion", frame=frame, group=GROUP)


CASES = {
    "spin XYZ to QUATERNION": ("XYZ", key_spin, "QUATERNION"),
    "spin XYZ to AXIS_ANGLE": ("XYZ", key_spin, "AXIS_ANGLE"),
    "spin XYZ to ZXY": ("XYZ", key_spin, "ZXY"),
    "tumble QUATERNION to XYZ": ("QUATERNION", key_tumble, "XYZ"),
}


def converted_curves(case: str) -> list[dict]:
    """Every curve of the object after the conversion: path, index, group and its keys
    (frame, value, both handles, interpolation), in the channelbag's order."""
    mode, key, target = CASES[case]
    obj = add_empty("Animated", mode)
    key(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    assert bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode=target) == {"FINISHED"}
    curves = []
    for fcurve in channelbag(obj).fcurves:
        points = sorted(fcurve.keyframe_points, key=lambda point: point.co[0])
        curves.append(
            {
                "path": fcurve.data_path,
                "index": fcurve.array_index,
                "group": fcurve.group.name if fcurve.group else None,
                "keys": [[*p.co, *p.handle_left, *p.handle_right, p.interpolation] for p in points],
            }
        )
    return curves


def _numbers(curve: dict) -> np.ndarray:
    return np.array([key[:6] for key in curve["keys"]], dtype=np.float64)


def _labels(curves: list[dict]) -> list:
    return [(c["path"], c["index"], c["group"], [key[6] for key in c["keys"]]) for c in curves]


@pytest.fixture(scope="module")
def committed_curves():
    if os.environ.get("CG_GEOMETRY_WRITE_CURVES"):
        return None
    return json.loads(CURVES_FILE.read_text(encoding="utf-8"))


def write_curves(recorded: dict) -> None:
    """The recorded curves as JSON, one key per line."""
    text = json.dumps(recorded, indent=1, sort_keys=True)
    text = re.sub(r"\[\s+([^\[\]{}]*?)\s+\]", lambda m: f"[{' '.join(m.group(1).split())}]", text)
    CURVES_FILE.parent.mkdir(exist_ok=True)
    CURVES_FILE.write_text(text + "\n", encoding="utf-8")


@pytest.mark.parametrize("case", CASES)
def test_convert_rotation_mode_writes_the_committed_curves(
    case, committed_curves, compat, monkeypatch
):
    if committed_curves is None:  # CG_GEOMETRY_WRITE_CURVES: record this Blender's curves
        recorded = json.loads(CURVES_FILE.read_text()) if CURVES_FILE.exists() else {}
        recorded[case] = converted_curves(case)
        write_curves(recorded)
        pytest.skip(f"recorded {case} on Blender {bpy.app.version_string}")
    expected = committed_curves[case]
    for takes_group in spellings(compat):
        bpy.ops.wm.read_homefile(use_empty=True)
        monkeypatch.setattr(compat, "FCURVE_NEW_TAKES_GROUP", takes_group)
        curves = converted_curves(case)
        assert _labels(curves) == _labels(expected)
        for got, want in zip(curves, expected, strict=True):
            # Keys and handles are float32 in Blender: equal to float32 rounding.
            np.testing.assert_allclose(_numbers(got), _numbers(want), rtol=2e-7, atol=2e-7)


def test_multilayer_exr_is_set_with_this_blenders_spelling(compat, tmp_path):
    settings = bpy.context.scene.render.image_settings
    compat.set_multilayer_exr(settings)
    assert compat.is_multilayer_exr(settings)
    assert settings.file_format == "OPEN_EXR_MULTILAYER"
    if compat.HAS_MEDIA_TYPE:
        assert settings.media_type == "MULTI_LAYER_IMAGE"
        settings.media_type = "IMAGE"
        assert not compat.is_multilayer_exr(settings)
    else:
        settings.file_format = "OPEN_EXR"
        assert not compat.is_multilayer_exr(settings)
    compat.set_multilayer_exr(settings)
    compat.set_image_format(settings, "PNG")
    assert settings.file_format == "PNG" and not compat.is_multilayer_exr(settings)


def test_the_built_in_pass_names_are_cycles_own(compat):
    """The names ``pass_name`` gives are those Cycles registers on this Blender."""
    import cycles.engine

    view_layer = bpy.context.view_layer
    view_layer.use_pass_object_index = view_layer.use_pass_ambient_occlusion = True
    view_layer.use_pass_z = view_layer.use_pass_normal = True
    registered = {
        name for name, *_ in cycles.engine.list_render_passes(bpy.context.scene, view_layer)
    }
    names = {compat.pass_name(name) for name in ("IndexOB", "AO", "Depth", "Normal")}
    assert names <= registered, registered


def test_a_world_and_a_material_say_whether_they_render_their_nodes(compat):
    world, material = bpy.data.worlds.new("World"), bpy.data.materials.new("Material")
    for datablock in (world, material):
        if getattr(bpy.types.World.bl_rna.properties["use_nodes"], "is_deprecated", False):
            assert compat.uses_nodes(datablock)
        else:
            datablock.use_nodes = False
            assert not compat.uses_nodes(datablock)
            datablock.use_nodes = True
            assert compat.uses_nodes(datablock)


def test_the_compositor_tree_is_made_without_deprecated_api_and_composites(compat, tmp_path):
    """``new_compositor_tree`` reads no deprecated property (5.3 deprecates
    ``scene.compositing_node_group`` for compositor effects; Python warns on a read) and
    the tree it makes is the one the render goes through: an RGB node into its output
    is what the written frame shows."""
    scene = bpy.context.scene
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        tree, output = compat.new_compositor_tree(scene)
    properties = bpy.types.Scene.bl_rna.properties
    if "compositor_effects" in properties:
        assert compat.COMPOSITOR_EFFECTS
        assert properties["compositing_node_group"].is_deprecated
        assert scene.compositor_effects[-1].node_group == tree
    elif "compositing_node_group" in properties:
        assert compat.COMPOSITING_NODE_GROUP and not compat.COMPOSITOR_EFFECTS
    else:
        assert not compat.COMPOSITING_NODE_GROUP and not compat.COMPOSITOR_EFFECTS
        assert scene.node_tree == tree
    colour = tree.nodes.new("CompositorNodeRGB")
    colour.outputs[0].default_value = (0.25, 0.5, 0.75, 1.0)
    tree.links.new(colour.outputs[0], output.inputs[0])
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x, scene.render.resolution_y = 8, 6
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    compat.set_image_format(scene.render.image_settings, "OPEN_EXR")
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = str(tmp_path / "composited.exr")
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    bpy.ops.render.render(write_still=True)
    with OpenEXR.File(str(tmp_path / "composited.exr"), separate_channels=True) as exr:
        channels = exr.parts[0].channels
        rgb = [np.array(channels[name].pixels) for name in "RGB"]
    for got, want in zip(rgb, (0.25, 0.5, 0.75), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-6)
