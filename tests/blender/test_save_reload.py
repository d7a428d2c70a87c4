# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Save and reload: settings, last results and result objects survive the file.

- Every property of ``scene.cg_geometry`` and ``object.cg_geometry`` (found from RNA,
  so a new setting is covered without editing this file) is set to a value other than
  its default, the file is saved and opened again, and every value is back.
- A scene where every data-changing operator has run (real results: ray and hit
  objects, fitted line, keys, color attributes, quadric meshes, render image) reopens
  with exactly the same ``snapshot()``.
- Opening such a file with the add-on disabled (its properties are then plain ID
  properties Blender keeps without knowing them), even saving it again, then enabling
  the add-on loses nothing.
"""

import addon_utils
import bpy
import pytest
from hostile_scenes import edit_all, mesh_object, quadric_empty, select, sphere_empty
from scene_state import differences, snapshot

from helpers import ADDON_MODULE, view3d_context

# --- every property set to something else than its default ---------------------------------


def _other_value(struct, prop):
    """A valid value of ``prop`` unlike its default (None when there is no other)."""
    if prop.type == "BOOLEAN":
        return [not d for d in prop.default_array] if prop.is_array else not prop.default
    if prop.type == "INT":
        value = prop.default + 1 if prop.default < prop.hard_max else prop.default - 1
        return [value] * prop.array_length if prop.is_array else value
    if prop.type == "FLOAT":
        low, high = prop.hard_min, prop.hard_max
        values = prop.default_array if prop.is_array else [prop.default]
        shifted = [v + 0.375 if v + 0.375 <= high else max(low, v - 0.375) for v in values]
        if prop.is_array:
            # Rotations are normalised by some readers: a unit (w, x, y, z) stays unit.
            return shifted if prop.subtype != "QUATERNION" else [0.5, 0.5, 0.5, 0.5]
        return shifted[0]
    if prop.type == "ENUM":
        items = [item.identifier for item in prop.enum_items]
        others = [item for item in items if item != prop.default]
        return others[-1] if others else None
    if prop.type == "STRING":
        return f"saved {prop.identifier}"
    if prop.type == "POINTER" and prop.fixed_type.identifier == "Object":
        return bpy.data.objects["Target"]
    raise AssertionError(f"no other value for {struct}.{prop.identifier} ({prop.type})")


def set_every_property(struct, depth=0):
    """Give every property of a property group (nested groups, collections) a new value."""
    for prop in struct.bl_rna.properties:
        if prop.identifier == "rna_type" or (prop.is_readonly and prop.type != "POINTER"):
            continue
        value = getattr(struct, prop.identifier)
        if prop.type == "POINTER" and isinstance(value, bpy.types.PropertyGroup):
            set_every_property(value, depth + 1)
        elif prop.type == "COLLECTION":
            for _ in range(2):
                set_every_property(value.add(), depth + 1)
        else:
            other = _other_value(struct, prop)
            if other is not None:
                setattr(struct, prop.identifier, other)


def reopen(path) -> None:
    """Save to ``path`` and open it again (the window and its 3D View stay)."""
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False)
    bpy.ops.wm.open_mainfile(filepath=str(path), load_ui=False)


def settings_scene():
    target = bpy.data.objects.new("Target", None)
    bpy.context.scene.collection.objects.link(target)
    quadric = quadric_empty()
    set_every_property(bpy.context.scene.cg_geometry)
    set_every_property(quadric.cg_geometry)
    bpy.context.view_layer.update()
    return quadric


def _leaves(values, path=""):
    """``(path, value)`` of every leaf of nested dicts and lists."""
    if isinstance(values, dict):
        for key, value in values.items():
            yield from _leaves(value, f"{path}.{key}")
    elif isinstance(values, list):
        for index, value in enumerate(values):
            yield from _leaves(value, f"{path}[{index}]")
    else:
        yield path, values


def test_every_setting_and_result_property_survives_save_and_open(tmp_path):
    quadric = settings_scene()
    before = snapshot()
    defaults = dict(_leaves(_fresh_scene_values()))
    unchanged = [
        path for path, value in _leaves(before["scene_cg_geometry"]) if defaults.get(path) == value
    ]
    assert not unchanged, "set_every_property left these at their default"
    assert before["objects"][quadric.name]["cg_geometry"]["quadric"]["enabled"]
    reopen(tmp_path / "settings.blend")
    assert not differences(before, snapshot())


def _fresh_scene_values() -> dict:
    """``scene.cg_geometry`` of a new scene: every default."""
    scene = bpy.data.scenes.new("Defaults")
    try:
        return snapshot_values(scene.cg_geometry)
    finally:
        bpy.data.scenes.remove(scene)


def snapshot_values(group) -> dict:
    from scene_state import _nan_safe, _rna_values

    return _nan_safe(_rna_values(group))


# --- real results of every operator ----------------------------------------------------------

CAST = {"origin": (0, 0, 0), "direction": (0, 0, -1)}


def results_scene():
    """Run every data-changing operator once, leaving its results in the scene."""
    mesh = mesh_object()
    sphere_empty()
    quadric_empty(shape="CONE")
    keyed = bpy.data.objects.new("Keyed", None)
    bpy.context.scene.collection.objects.link(keyed)
    bpy.context.view_layer.update()
    with view3d_context():
        bpy.ops.cg_geometry.add_analytic_sphere(radius=0.5, location=(3, 3, 0))
        bpy.ops.cg_geometry.add_quadric(shape="HYPERBOLOID_ONE_SHEET", location=(-4, 0, 0))
        bpy.ops.cg_geometry.cast_ray(**CAST)
        select([mesh])
        bpy.ops.cg_geometry.cast_rays_from_mesh(
            along="FIXED", direction=(0, 0, -1), selected_only=False
        )
        bpy.ops.cg_geometry.closest_points_from_mesh(domain="FACE")
        select([mesh, bpy.data.objects["Sphere"], bpy.data.objects["Quadric"]])
        bpy.ops.cg_geometry.fit_line(residual_edges=True)
        bpy.ops.cg_geometry.fit_plane()
        bpy.ops.cg_geometry.fit_circle(robust=True)
        bpy.ops.cg_geometry.rotate_quaternion(pivot="CURSOR")
        bpy.ops.cg_geometry.quadric_to_mesh(segments=8, rings=3)
        select([mesh, keyed, bpy.data.objects["Sphere"], bpy.data.objects["Quadric"]])
        keyed.location = (2, 1, 3)  # four origins not in a plane
        bpy.ops.cg_geometry.fit_sphere()
        select([keyed])
        bpy.ops.cg_geometry.slerp_keyframes(target="QUATERNION", target_quaternion=(0, 0, 1, 0))
        bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode="YXZ")
        edit_all([mesh])
        bpy.ops.cg_geometry.barycentric_colors()
        bpy.ops.cg_geometry.barycentric_weights(source="POINT", point=(0.5, 0.5, 1))
        bpy.ops.cg_geometry.interpolate_at_point(attribute="weight")
        bpy.ops.object.mode_set(mode="OBJECT")
        if hasattr(bpy.ops.cg_geometry, "render_surfaces"):
            camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
            bpy.context.scene.collection.objects.link(camera)
            camera.location = (0, 0, 20)
            bpy.context.scene.camera = camera
            bpy.context.scene.render.resolution_x = bpy.context.scene.render.resolution_y = 32
            bpy.ops.cg_geometry.render_surfaces()
    bpy.context.view_layer.update()


def test_results_of_every_operator_reopen_intact(tmp_path):
    results_scene()
    before = snapshot()
    assert len(before["objects"]) >= 10 and before["actions"] and before["images"]
    reopen(tmp_path / "results.blend")
    assert not differences(before, snapshot())
    # The reopened scene casts as before: the same ray gives the same stored result.
    with view3d_context():
        assert bpy.ops.cg_geometry.cast_ray(**CAST) == {"FINISHED"}
    assert snapshot()["scene_cg_geometry"]["ray"] == before["scene_cg_geometry"]["ray"]


# --- opened with the add-on disabled -------------------------------------------------------------


def _enable():
    addon_utils.enable(ADDON_MODULE, default_set=True)
    assert hasattr(bpy.types.Scene, "cg_geometry")


def stored_properties(id_block):
    """The ID properties holding registered properties' values: apart from the user's
    custom properties since Blender 5.0 (``bl_system_properties_get``), among them in 4.5."""
    system_properties = getattr(id_block, "bl_system_properties_get", None)
    return system_properties() if system_properties else id_block


@pytest.mark.parametrize("save_while_disabled", [False, True])
def test_a_file_opened_without_the_add_on_keeps_everything(tmp_path, save_while_disabled):
    settings_scene()
    results_scene()
    before = snapshot()
    path = tmp_path / "made_with_addon.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False)
    addon_utils.disable(ADDON_MODULE, default_set=True)
    try:
        assert not hasattr(bpy.types.Scene, "cg_geometry")
        bpy.ops.wm.open_mainfile(filepath=str(path), load_ui=False)
        assert "cg_geometry" in stored_properties(bpy.context.scene)
        if save_while_disabled:
            reopen(tmp_path / "saved_without_addon.blend")
    finally:
        _enable()
    assert not differences(before, snapshot())
