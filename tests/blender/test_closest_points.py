# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""cg_geometry.closest_points_from_mesh and scene.closest_points: attributes against Blender.

Expected distances come from ``mathutils`` (``(p - C).length - r`` in Blender's own
arithmetic), from Blender's ``BVHTree.find_nearest`` on finely tessellated spheres (an
independent search, within the tessellation's error), and from the core on the world
positions Blender reports; the attributes are read back from the data.
"""

import importlib
import math

import bmesh
import bpy
import numpy as np
import pytest
from hostile_scenes import mesh_object, point_cloud, quadric_empty, select, sphere_empty
from mathutils import Matrix, Vector
from mathutils.bvhtree import BVHTree

from helpers import ADDON_MODULE, view3d_override_args

VECTORS = ("cg_closest_point", "cg_closest_normal")


def core():
    return importlib.import_module(f"{ADDON_MODULE}.addon.geometry.point_queries")


def scene_module():
    return importlib.import_module(f"{ADDON_MODULE}.addon.scene.closest_points")


def attribute(data, name):
    attr = data.attributes[name]
    width = 3 if attr.data_type == "FLOAT_VECTOR" else 1
    dtype = {"INT": np.int32, "BOOLEAN": bool}.get(attr.data_type, np.float32)
    values = np.empty(len(attr.data) * width, dtype=dtype)
    attr.data.foreach_get("vector" if width == 3 else "value", values)
    return attr.domain, values.reshape(-1, 3) if width == 3 else values


def grid_mesh(name="Grid", count=12, size=6.0, z=0.3):
    steps = np.linspace(-size / 2, size / 2, count)
    x, y = np.meshgrid(steps, steps)
    vertices = np.column_stack((x.ravel(), y.ravel(), np.full(x.size, z)))
    faces = [
        (r * count + c, r * count + c + 1, (r + 1) * count + c + 1, (r + 1) * count + c)
        for r in range(count - 1)
        for c in range(count - 1)
    ]
    return mesh_object(name, vertices=vertices.tolist(), faces=faces)


def world_vertices(obj):
    return [obj.matrix_world @ v.co for v in obj.data.vertices]


def test_vertices_get_the_signed_distance_to_the_nearest_sphere():
    grid = grid_mesh()
    grid.rotation_euler = (0.3, 0.0, 0.2)
    near = sphere_empty("Near", location=(0.5, 0.5, 0.0), size=1.5)
    far = sphere_empty("Far", location=(-2.0, 1.0, 3.0), size=0.75)
    select([grid])
    bpy.context.view_layer.update()
    assert bpy.ops.cg_geometry.closest_points_from_mesh() == {"FINISHED"}
    data = grid.data
    objects = list(data["cg_closest_objects"])
    _, distance = attribute(data, "cg_distance")
    _, index = attribute(data, "cg_closest_index")
    _, inside = attribute(data, "cg_inside")
    _, point = attribute(data, "cg_closest_point")
    _, normal = attribute(data, "cg_closest_normal")
    spheres = {near.name: near, far.name: far}
    for row, position in enumerate(world_vertices(grid)):
        expected = {
            name: (position - s.matrix_world.translation).length - s.empty_display_size
            for name, s in spheres.items()
        }
        name = min(expected, key=lambda n: abs(expected[n]))
        assert objects[index[row]] == name
        assert distance[row] == pytest.approx(expected[name], abs=1e-5)
        assert inside[row] == any(value < 0 for value in expected.values())
        centre = spheres[name].matrix_world.translation
        outward = (position - centre).normalized()
        expected_point = centre + outward * spheres[name].empty_display_size
        assert list(point[row]) == pytest.approx(list(expected_point), abs=1e-5)
        assert list(normal[row]) == pytest.approx(list(outward), abs=1e-5)
    assert inside.any() and not inside.all()
    props = bpy.context.scene.cg_geometry.closest_points
    assert (props.has_result, props.elements, props.inside) == (True, 144, int(inside.sum()))
    assert props.nearest == pytest.approx(float(distance.min()), abs=1e-6)


def test_the_attributes_are_the_cores_answer_for_the_world_positions():
    grid = grid_mesh(count=9)
    sphere_empty("Ball", location=(1.0, 0.0, 0.0), size=1.0)
    stretched = sphere_empty("Egg", location=(-1.5, 0.5, 0.5), size=1.0)
    stretched.scale = (2.0, 0.5, 1.0)
    stretched.rotation_euler = (0.2, 0.4, 0.6)
    select([grid])
    bpy.context.view_layer.update()
    bpy.ops.cg_geometry.closest_points_from_mesh()
    surfaces, owners = importlib.import_module(
        f"{ADDON_MODULE}.addon.scene.surfaces"
    ).scene_surfaces(bpy.context)
    positions = np.array([tuple(v) for v in world_vertices(grid)])
    result = core().closest_points(positions.astype(np.float32).astype(np.float64), surfaces)
    for name, field in (("cg_distance", "distance"), ("cg_closest_point", "point")):
        _, values = attribute(grid.data, name)
        assert np.allclose(values, getattr(result, field), atol=1e-5), name
    _, index = attribute(grid.data, "cg_closest_index")
    assert [owners[i].name for i in index] == [owners[i].name for i in result.owner]
    assert "Egg" in {owners[i].name for i in index}  # the ellipsoid is nearest somewhere


def tessellated_sphere(centre, radius, segments=192, rings=96):
    mesh = bpy.data.meshes.new("Tessellated")
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=radius)
    bm.to_mesh(mesh)
    bm.free()
    return BVHTree.FromPolygons(
        [Vector(centre) + v.co for v in mesh.vertices], [p.vertices for p in mesh.polygons]
    )


def test_blenders_find_nearest_on_a_fine_tessellation_agrees():
    """Facets lie inside the sphere by at most its sagitta, r (1 - cos(pi / rings))."""
    grid = grid_mesh(count=15, size=5.0, z=0.4)
    centre, radius = (0.2, -0.3, -0.5), 1.25
    sphere_empty("Ball", location=centre, size=radius)
    select([grid])
    bpy.context.view_layer.update()
    bpy.ops.cg_geometry.closest_points_from_mesh()
    _, distance = attribute(grid.data, "cg_distance")
    tree = tessellated_sphere(centre, radius)
    sagitta = radius * (1.0 - math.cos(math.pi / 96))
    for row, position in enumerate(world_vertices(grid)):
        _, _, _, mesh_distance = tree.find_nearest(position)
        if distance[row] > 0:  # outside: the facets are farther, by at most the sagitta
            assert distance[row] - 1e-5 <= mesh_distance <= distance[row] + sagitta + 1e-5
        else:
            assert -distance[row] - sagitta - 1e-5 <= mesh_distance <= -distance[row] + 1e-5


def test_face_centres_and_point_clouds_both_ways():
    grid = grid_mesh(count=5, size=2.0, z=0.0)
    cloud = point_cloud("Cloud", points=((0.0, 0.0, 1.0), (0.5, 0.5, -1.0)), radius=0.25)
    select([grid])
    bpy.ops.cg_geometry.closest_points_from_mesh(domain="FACE")
    domain, distance = attribute(grid.data, "cg_distance")
    _, element = attribute(grid.data, "cg_closest_element")
    assert domain == "FACE" and len(distance) == len(grid.data.polygons) == 16
    centres = [grid.matrix_world @ p.center for p in grid.data.polygons]
    points = [Vector((0.0, 0.0, 1.0)), Vector((0.5, 0.5, -1.0))]
    for row, centre in enumerate(centres):
        expected = [(centre - p).length - 0.25 for p in points]
        assert element[row] == int(np.argmin(expected))
        assert distance[row] == pytest.approx(min(expected), abs=1e-6)
    # a point cloud measured: its own points are no surface to it, the sphere is
    sphere_empty("Ball", location=(0.0, 0.0, 5.0), size=1.0)
    select([cloud])
    bpy.ops.cg_geometry.closest_points_from_mesh()
    domain, distance = attribute(cloud.data, "cg_distance")
    assert domain == "POINT"
    assert distance == pytest.approx([3.0, math.sqrt(0.5 + 36.0) - 1.0], abs=1e-5)
    assert (
        list(cloud.data["cg_closest_objects"])[attribute(cloud.data, "cg_closest_index")[1][0]]
        == "Ball"
    )


def test_undo_and_redo_restore_the_attributes():
    grid = grid_mesh(count=4)
    sphere_empty("Ball", location=(0.0, 0.0, 2.0), size=1.0)
    select([grid])
    bpy.ops.ed.undo_push(message="scene")  # the first step only starts the undo stack
    bpy.ops.ed.undo_push(message="before")
    with bpy.context.temp_override(**view3d_override_args()):
        bpy.ops.cg_geometry.closest_points_from_mesh()
    bpy.ops.ed.undo_push(message="closest points")
    _, before = attribute(bpy.data.objects["Grid"].data, "cg_distance")
    with bpy.context.temp_override(**view3d_override_args()):
        bpy.ops.ed.undo()
    assert "cg_distance" not in bpy.data.objects["Grid"].data.attributes
    with bpy.context.temp_override(**view3d_override_args()):
        bpy.ops.ed.redo()
    _, after = attribute(bpy.data.objects["Grid"].data, "cg_distance")
    assert np.array_equal(before, after)


def test_the_attributes_survive_save_and_reload(tmp_path):
    grid = grid_mesh(count=4)
    sphere_empty("Ball", location=(0.0, 0.0, 2.0), size=1.0)
    select([grid])
    bpy.ops.cg_geometry.closest_points_from_mesh()
    saved = {name: attribute(grid.data, name)[1] for name in scene_module().ATTRIBUTES}
    path = tmp_path / "closest.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    data = bpy.data.objects["Grid"].data
    for name, values in saved.items():
        assert np.array_equal(attribute(data, name)[1], values), name
    assert list(data["cg_closest_objects"]) == ["Ball"]


def test_refusals_leave_the_mesh_alone():
    grid = grid_mesh(count=3)
    select([grid])
    with pytest.raises(RuntimeError, match="No visible sphere Empty or quadric"):
        bpy.ops.cg_geometry.closest_points_from_mesh()
    quadric_empty("Tube", shape="CYLINDER").scale = (1.0, 2.0, 1.0)  # elliptic
    select([grid])
    with pytest.raises(RuntimeError, match="elliptic quadrics"):
        bpy.ops.cg_geometry.closest_points_from_mesh()
    assert "cg_distance" not in grid.data.attributes
    bpy.ops.object.mode_set(mode="EDIT")
    assert not bpy.ops.cg_geometry.closest_points_from_mesh.poll()
    bpy.ops.object.mode_set(mode="OBJECT")
    # the script API refuses an object in Edit Mode by name
    sphere_empty("Ball", location=(0.0, 0.0, 3.0))
    select([grid])
    bpy.ops.object.mode_set(mode="EDIT")
    with pytest.raises(scene_module().SceneInputError, match='"Grid" is in Edit Mode'):
        scene_module().closest_points_from_objects(bpy.context, [grid])
    bpy.ops.object.mode_set(mode="OBJECT")
    assert "cg_distance" not in grid.data.attributes


def test_a_transformed_mesh_is_measured_in_world_space():
    grid = grid_mesh(count=3, size=2.0, z=0.0)
    grid.matrix_world = Matrix.Translation((0.0, 0.0, 10.0)) @ Matrix.Diagonal((2, 2, 2, 1))
    sphere_empty("Ball", location=(0.0, 0.0, 0.0), size=1.0)
    select([grid])
    bpy.context.view_layer.update()
    bpy.ops.cg_geometry.closest_points_from_mesh()
    _, distance = attribute(grid.data, "cg_distance")
    assert distance[4] == pytest.approx(9.0)  # the centre vertex, at (0, 0, 10)
