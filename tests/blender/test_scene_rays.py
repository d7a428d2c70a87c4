# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""api.ray_scene: the scene's analytic surfaces built once, in real Blender.

A sphere Empty, a stretched one (an ellipsoid), a quadric and a point cloud: the built
scene's hits are bit for bit the core's ``cast_scene`` over the same surfaces and name
the same objects as ``api.cast_ray``; it is a copy (moving an object afterwards does not
move it), it pickles (the point cloud's points as the core's PointGroup), and a scene
without surfaces is the operator's error.
"""

import importlib
import pickle

import bpy
import hostile_scenes
import numpy as np
import pytest

from helpers import ADDON_MODULE, view3d_context


def api():
    return importlib.import_module(f"{ADDON_MODULE}.addon.api")


def core():
    return importlib.import_module(f"{ADDON_MODULE}.addon.geometry")


def build_scene():
    with view3d_context():
        bpy.ops.cg_geometry.add_analytic_sphere(radius=1.0, location=(0, 0, 5))
        bpy.ops.cg_geometry.add_analytic_sphere(radius=1.0, location=(5, 0, 0))
        bpy.context.active_object.scale = (2.0, 1.0, 0.5)  # an ellipsoid
        bpy.ops.cg_geometry.add_quadric(shape="CYLINDER", radius=0.5, location=(0, 5, 0))
    hostile_scenes.point_cloud("Cloud", points=((0, 0, -5), (0, 0.5, -5)), radius=0.3)
    bpy.context.view_layer.update()


def fan_of_rays(count=400):
    rng = np.random.default_rng(5)
    directions = rng.normal(size=(count, 3))
    directions[:4] = [(0, 0, 1), (1, 0, 0), (0, 1, 0), (0, 0, -1)]  # one at each object
    return np.zeros((count, 3)), directions


def test_the_built_scene_casts_as_the_core_and_cast_ray_do():
    build_scene()
    built = api().ray_scene(bpy.context)
    names = [obj.name for obj in built.objects]
    assert sorted(names) == ["Analytic Sphere", "Analytic Sphere.001", "Cloud", "Quadric"]
    origins, directions = fan_of_rays()
    hits = built.scene.intersect(origins, directions)
    surfaces, _ = importlib.import_module(f"{ADDON_MODULE}.addon.scene.surfaces").scene_surfaces(
        bpy.context
    )
    expected = core().cast_scene(surfaces, origins, directions)
    for name in ("t", "index", "point", "normal", "group", "owner", "element"):
        assert getattr(hits, name).tobytes() == getattr(expected, name).tobytes(), name
    kinds = {built.scene.surfaces.groups[g].kind for g in hits.group[:4]}
    assert kinds == {"sphere", "ellipsoid", "quadric", "point"}
    for ray in range(4):
        one = api().cast_ray(bpy.context, origin=(0, 0, 0), direction=tuple(directions[ray]))
        assert one.target.name == names[hits.owner[ray]]
        assert float(one.hits.t) == hits.t[ray]
    built.scene.close()


def test_the_built_scene_is_a_copy_and_pickles():
    build_scene()
    built = api().ray_scene(bpy.context)
    origins, directions = fan_of_rays()
    before = built.scene.intersect(origins, directions)
    bpy.data.objects["Analytic Sphere"].location = (0, 0, 50)
    bpy.context.view_layer.update()
    after = built.scene.intersect(origins, directions)
    assert after.t.tobytes() == before.t.tobytes()
    assert float(api().cast_ray(bpy.context, origin=(0, 0, 0), direction=(0, 0, 1)).hits.t) == 49
    loaded = pickle.loads(pickle.dumps(built.scene))
    assert type(loaded.surfaces.extra[1]).__name__ == "PointGroup"
    again = loaded.intersect(origins, directions)
    for name in ("t", "index", "normal", "owner", "element"):
        assert getattr(again, name).tobytes() == getattr(before, name).tobytes(), name


def test_a_scene_without_surfaces_is_the_operator_s_error():
    with pytest.raises(api().USER_ERRORS, match="No visible sphere Empty or quadric"):
        api().ray_scene(bpy.context)
    build_scene()
    hostile_scenes.select([])
    with pytest.raises(api().USER_ERRORS, match="No selected sphere Empty"):
        api().ray_scene(bpy.context, selected_only=True)
