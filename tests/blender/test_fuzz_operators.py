# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Fuzzing: random scenes through the operators, checked against invariants.

Hypothesis draws scenes (random transforms with parenting, negative and non-uniform
scale, random meshes and selections, random rays and rotations) and each operator's
result is checked against what must hold whatever the scene, computed independently
here in float64 (or with ``mathutils``) and against the pure core:

- ``cast_ray``: the reported hit is on the named surface, its normal is the surface's
  outward normal there, ``t`` is the nearest non-negative root over all surfaces
  (solved here per ellipsoid) and equals the core's ``cast_scene``; a miss has no root;
- ``fit_line``: the line passes through the centroid of the selected world-space
  vertices along their principal axis (SVD here); fewer than two distinct points fail;
- ``rotate_quaternion``: every origin moves to ``p + R (o - p)`` (distances to the
  pivot kept) and, without a skewing parent, the world matrix becomes ``R M``;
- ``slerp_keyframes``: every key is ``mathutils`` slerp of the ends;
- ``convert_rotation_mode``: the world matrices do not move;
- ``barycentric_weights``/``interpolate_at_point``: the weights sum to 1 and reproduce
  the projected query point (also as the interpolated ``position`` attribute);
- ``quadric_to_mesh``: every vertex lies on the quadric, inside its height range;
- ``cast_rays_from_mesh``: every vertex's hit is the nearest root over the surfaces;
- ``closest_points_from_mesh``: every vertex's signed distance is ``|p - c| - r`` to
  the nearest sphere, which it names, and ``cg_inside`` says whether one holds it;
- ``fit_plane``/``fit_circle``/``fit_sphere``: coincident points are refused by the
  rule (``ZERO_LENGTH``), other sets fitted as the core fits them;
- ``make_quaternions_continuous``: every key stays ± itself, in one hemisphere;
- ``barycentric_colors``: every triangle has one red, one green and one blue corner;
- ``add_analytic_sphere``/``add_quadric``: the object holds what was asked, or zero
  sizes and empty height ranges are refused.

*Pick Ray* is modal (it waits for clicks in the viewport, which background Blender
never sends): the GUI tests click it. The operators run on the native backend.

Budget: ``helpers.FUZZ_EXAMPLES`` examples per test (200 in ``make test``, 2000 in
``make fuzz``, from ``CG_GEOMETRY_FUZZ_EXAMPLES``); the profile is derandomized.
"""

import math
import re
from importlib import import_module

import bpy
import numpy as np
import pytest
from hostile_scenes import (
    add_camera,
    edit_all,
    link,
    mesh_object,
    point_cloud,
    quadric_empty,
    select,
    sphere_empty,
)
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from mathutils import Quaternion, Vector

from helpers import ADDON_MODULE, FUZZ_EXAMPLES, view3d_context

pytestmark = pytest.mark.fuzz
fuzz_settings = settings(
    max_examples=FUZZ_EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def core():
    return import_module(f"{ADDON_MODULE}.addon.geometry")


@pytest.fixture(autouse=True, scope="module")
def on_the_native_backend():
    """The operators are fuzzed as users run them: on the native backend."""
    assert core().backend_status().startswith("native ("), core().backend_status()


# --- strategies -----------------------------------------------------------------------------


def real(low, high):
    """Floats in [low, high] that a float property stores exactly (float32)."""
    return st.floats(float(np.float32(low)), float(np.float32(high)), width=32)


def coordinate(bound=4.0):
    return real(-bound, bound)


def vector(bound=4.0):
    return st.tuples(coordinate(bound), coordinate(bound), coordinate(bound))


def scale_factor():
    """A scale in ±[0.3, 2.5]: negative (mirror) and non-uniform scales are allowed."""
    magnitude = real(0.3, 2.5)
    return st.builds(lambda m, sign: m * sign, magnitude, st.sampled_from((1.0, -1.0)))


def transform():
    return st.fixed_dictionaries(
        {
            "location": vector(),
            "rotation_euler": vector(math.pi),
            "scale": st.tuples(scale_factor(), scale_factor(), scale_factor()),
        }
    )


def placement():
    """An object's own transform and, maybe, a parent's."""
    return st.tuples(transform(), st.none() | transform())


def direction():
    return vector(1.0).filter(lambda d: np.linalg.norm(d) > 0.2)


def place(obj, placed) -> None:
    own, parent = placed
    for name, value in own.items():
        setattr(obj, name, value)
    if parent is not None:
        frame = link(bpy.data.objects.new(f"{obj.name} Parent", None))
        for name, value in parent.items():
            setattr(frame, name, value)
        obj.parent = frame


def fresh_scene():
    """Each example starts from an empty scene (the fixture empties it once per test)."""
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    bpy.ops.wm.read_homefile(use_empty=True)


def world(obj) -> np.ndarray:
    return np.array(obj.matrix_world, dtype=np.float64)


def coincide(points) -> bool:
    """The core's rule, from its definition: every point within ``ZERO_LENGTH`` of the
    centroid. Sets within a relative 1e-6 of the threshold (where the rounding of the
    world transform decides) are left out."""
    largest = np.linalg.norm(points - points.mean(axis=0), axis=1).max()
    zero = core().ZERO_LENGTH
    assume(abs(largest - zero) > 1e-6 * zero)
    return largest <= zero


def f32(values) -> np.ndarray:
    """What a float property stores: the value rounded to float32, as float64."""
    return np.asarray(values, dtype=np.float32).astype(np.float64)


# --- cast_ray -----------------------------------------------------------------------------------


def ellipsoid_roots(matrix, origin, direction):
    """Real roots ``t`` of ``|M⁻¹ (o + t d)| = 1`` and how clearly they are (not) there."""
    inverse = np.linalg.inv(matrix)
    o = inverse[:3, :3] @ origin + inverse[:3, 3]
    d = inverse[:3, :3] @ direction
    a, b, c = d @ d, o @ d, o @ o - 1.0
    disc = b * b - a * c
    margin = abs(disc) / (b * b + abs(a * c))
    if disc < 0.0:
        return (), margin
    root = math.sqrt(disc)
    return ((-b - root) / a, (-b + root) / a), margin


@fuzz_settings
@given(
    spheres=st.lists(st.tuples(placement(), real(0.3, 2.0)), min_size=1, max_size=4),
    origin=vector(6.0),
    ray=direction(),
)
def test_cast_ray_hits_the_nearest_surface_point(spheres, origin, ray):
    fresh_scene()
    objects = []
    for index, (placed, size) in enumerate(spheres):
        obj = sphere_empty(f"Sphere {index}", size=size)
        place(obj, placed)
        objects.append(obj)
    bpy.context.view_layer.update()
    matrices = [world(obj) @ np.diag([obj.empty_display_size] * 3 + [1.0]) for obj in objects]
    o, d = f32(origin), f32(ray)
    nearest, nearest_object = math.inf, None
    for obj, matrix in zip(objects, matrices, strict=True):
        roots, margin = ellipsoid_roots(matrix, o, d)
        assume(margin > 1e-6)  # not within rounding of tangent
        for t in roots:
            assume(abs(t) > 1e-4)  # the origin is not on the surface
            if 0.0 <= t < nearest:
                nearest, nearest_object = t, obj

    with view3d_context():
        assert bpy.ops.cg_geometry.cast_ray(origin=origin, direction=ray) == {"FINISHED"}
    props = bpy.context.scene.cg_geometry.ray
    expected = core().cast_scene(core().SceneSurfaces.from_sphere_matrices(matrices), o, d)
    assert props.hit == (nearest_object is not None) == bool(np.isfinite(expected.t))
    if not props.hit:
        assert "Ray Hit" not in bpy.data.objects
        return
    assert props.t == pytest.approx(nearest, rel=1e-5)
    assert props.t == pytest.approx(float(expected.t), rel=1e-6)
    hit = bpy.data.objects[props.object_name]
    matrix = matrices[objects.index(hit)]
    point = np.array(props.point)
    local = np.linalg.solve(matrix[:3, :3], point - matrix[:3, 3])
    assert np.linalg.norm(local) == pytest.approx(1.0, abs=1e-4)  # on the surface
    outward = np.linalg.solve(matrix[:3, :3].T, local)
    np.testing.assert_allclose(props.normal, outward / np.linalg.norm(outward), atol=1e-4)
    np.testing.assert_allclose(point, o + props.t * d, atol=1e-4 * (1 + props.t))
    ray_object = bpy.data.objects["Ray"]
    end = np.array(ray_object.matrix_world) @ np.append(ray_object.data.vertices[1].co, 1.0)
    np.testing.assert_allclose(end[:3], point, atol=1e-4)


# --- cast_rays_from_mesh ------------------------------------------------------------------------


def float_attribute(mesh, name, dtype=np.float32):
    values = np.empty(len(mesh.attributes[name].data), dtype=dtype)
    mesh.attributes[name].data.foreach_get("value", values)
    return values


@fuzz_settings
@given(
    spheres=st.lists(st.tuples(placement(), real(0.3, 2.0)), min_size=1, max_size=4),
    vertices=st.lists(vector(5.0), min_size=1, max_size=16),
    placed=placement(),
    ray=direction(),
)
def test_rays_from_mesh_find_the_nearest_surface_of_every_vertex(spheres, vertices, placed, ray):
    fresh_scene()
    objects = []
    for index, (sphere_placed, size) in enumerate(spheres):
        obj = sphere_empty(f"Sphere {index}", size=size)
        place(obj, sphere_placed)
        objects.append(obj)
    mesh = mesh_object("Points", vertices=vertices, faces=())
    place(mesh, placed)
    bpy.context.view_layer.update()
    select([mesh])
    assert bpy.ops.cg_geometry.cast_rays_from_mesh(
        along="FIXED", direction=ray, selected_only=False
    ) == {"FINISHED"}
    distance = float_attribute(mesh.data, "cg_hit_distance")
    index = float_attribute(mesh.data, "cg_hit_index", np.int32)
    names = list(mesh.data["cg_hit_objects"])
    matrix = world(mesh)
    origins = f32(vertices) @ matrix[:3, :3].T + matrix[:3, 3]
    unit = f32(ray) / np.linalg.norm(f32(ray))
    matrices = [world(obj) @ np.diag([obj.empty_display_size] * 3 + [1.0]) for obj in objects]
    for row, origin in enumerate(origins):
        nearest, nearest_name, clear = math.inf, None, True
        for obj, sphere in zip(objects, matrices, strict=True):
            roots, margin = ellipsoid_roots(sphere, origin, unit)
            clear &= margin > 1e-6 and all(abs(t) > 1e-4 for t in roots)
            for t in roots:
                if 0.0 <= t < nearest:
                    nearest, nearest_name = t, obj.name
        if not clear:
            continue  # within rounding of a tangent or of the surface: either answer holds
        if nearest_name is None:
            assert distance[row] == -1.0 and index[row] == -1
        else:
            assert distance[row] == pytest.approx(nearest, rel=1e-5, abs=1e-5)
            assert names[index[row]] == nearest_name


# --- closest_points_from_mesh --------------------------------------------------------------------


@fuzz_settings
@given(
    spheres=st.lists(st.tuples(vector(4.0), real(0.3, 2.0)), min_size=1, max_size=5),
    vertices=st.lists(vector(6.0), min_size=1, max_size=16),
    placed=placement(),
)
def test_closest_points_measure_the_nearest_sphere_of_every_vertex(spheres, vertices, placed):
    """Sphere Empties of uniform size: the signed distance is ``|p - c| - r``, solved here."""
    fresh_scene()
    objects = [sphere_empty(f"Sphere {i}", location=c, size=r) for i, (c, r) in enumerate(spheres)]
    mesh = mesh_object("Points", vertices=vertices, faces=())
    place(mesh, placed)
    bpy.context.view_layer.update()
    select([mesh])
    assert bpy.ops.cg_geometry.closest_points_from_mesh() == {"FINISHED"}
    distance = float_attribute(mesh.data, "cg_distance")
    index = float_attribute(mesh.data, "cg_closest_index", np.int32)
    inside = float_attribute(mesh.data, "cg_inside", bool)
    names = list(mesh.data["cg_closest_objects"])
    matrix = world(mesh)
    points = f32(vertices) @ matrix[:3, :3].T + matrix[:3, 3]
    centres = np.array([world(obj)[:3, 3] for obj in objects])
    radii = f32([r for _, r in spheres])
    signed = np.linalg.norm(points[:, None, :] - centres[None], axis=2) - radii
    for row, distances in enumerate(signed):
        order = np.argsort(np.abs(distances))
        assert distance[row] == pytest.approx(distances[order[0]], rel=1e-5, abs=1e-5)
        if len(order) == 1 or abs(distances[order[1]]) - abs(distances[order[0]]) > 1e-5:
            assert names[index[row]] == objects[order[0]].name  # not a near tie
        if np.all(np.abs(distances) > 1e-5):
            assert inside[row] == bool(np.any(distances < 0))


# --- render_surfaces -----------------------------------------------------------------------------


def sphere_roots(centre, radius, origin, direction):
    """Real roots ``t`` of ``|o + t d - c| = r`` and how clearly they (do not) exist."""
    o = origin - centre
    a, b, c = direction @ direction, o @ direction, o @ o - radius * radius
    disc = b * b - a * c
    margin = abs(disc) / (b * b + abs(a * c))
    if disc < 0.0:
        return (), margin
    root = math.sqrt(disc)
    return ((-b - root) / a, (-b + root) / a), margin


@fuzz_settings
@given(
    spheres=st.lists(st.tuples(placement(), real(0.3, 2.0)), max_size=3),
    points=st.lists(st.tuples(vector(3.0), real(0.1, 1.5)), max_size=4),
    cloud_scale=scale_factor(),
    view=direction(),
)
def test_render_pixels_hit_the_nearest_surface(spheres, points, cloud_scale, view):
    assume(spheres or points)
    fresh_scene()
    surfaces = []  # (object name, point index or -1, unit-sphere matrix or (centre, radius))
    for index, (placed, size) in enumerate(spheres):
        obj = sphere_empty(f"Sphere {index}", size=size)
        place(obj, placed)
    if points:
        cloud = point_cloud("Cloud", points=[p for p, _ in points])
        radii = cloud.data.attributes["radius"].data
        radii.foreach_set("value", [r for _, r in points])
        cloud.scale = (cloud_scale,) * 3
    camera = add_camera()
    camera.location = 12.0 * f32(view) / np.linalg.norm(f32(view))
    camera.rotation_euler = Vector(-camera.location).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y = 16, 12
    bpy.context.view_layer.update()
    for obj in bpy.data.objects:
        if obj.type == "EMPTY" and obj.empty_display_type == "SPHERE":
            matrix = world(obj) @ np.diag([obj.empty_display_size] * 3 + [1.0])
            surfaces.append((obj.name, -1, matrix))
    if points:
        matrix = world(cloud)
        radius_scale = abs(np.linalg.det(matrix[:3, :3])) ** (1 / 3)
        for index, (position, radius) in enumerate(points):
            centre = matrix[:3, :3] @ f32(position) + matrix[:3, 3]
            surfaces.append(("Cloud", index, (centre, float(np.float32(radius)) * radius_scale)))

    render = import_module(f"{ADDON_MODULE}.addon.api")
    result = render.render_surfaces(bpy.context, "DEPTH")
    rays = core().camera_rays(
        import_module(f"{ADDON_MODULE}.addon.scene.camera").camera_parameters(bpy.context)
    )
    depth, owner = result.depth.ravel(), result.object_index.ravel()
    element = result.point_index.ravel()
    for pixel in range(len(depth)):
        origin, ray = rays.origins, rays.directions[pixel]
        nearest, clear = (math.inf, None), True
        for name, point, shape in surfaces:
            if point < 0:
                roots, margin = ellipsoid_roots(shape, origin, ray)
            else:
                roots, margin = sphere_roots(*shape, origin, ray)
            clear &= margin > 1e-6
            for t in roots:
                if rays.t_min[pixel] <= t <= rays.t_max[pixel] and t < nearest[0]:
                    nearest = (t, (name, point))
        if not clear:
            continue  # a grazing ray: hit or miss is within rounding
        if nearest[1] is None:
            assert owner[pixel] == -1 and depth[pixel] == math.inf
            continue
        assert depth[pixel] == pytest.approx(nearest[0], rel=1e-9)
        hit = (result.objects[owner[pixel]], int(element[pixel]))
        t_hit = depth[pixel]
        shape = next(shape for name, point, shape in surfaces if (name, point) == hit)
        roots, _ = (
            ellipsoid_roots(shape, origin, ray) if hit[1] < 0 else sphere_roots(*shape, origin, ray)
        )
        assert min(abs(t - t_hit) for t in roots) < 1e-9 * (1 + t_hit)  # on that surface


# --- fit_line -----------------------------------------------------------------------------------


@fuzz_settings
@given(
    vertices=st.lists(vector(3.0), min_size=2, max_size=24),
    selection=st.lists(st.booleans(), min_size=24, max_size=24),
    placed=placement(),
)
# Regression: two distinct float32 values, 1.2e-38 apart, are one point for every Blender
# tool (closer than the smallest Merge by Distance): the fit refuses them as coincident.
@example(
    vertices=[(0.0, 0.0, 0.0), (0.0, 0.0, float(np.finfo(np.float32).tiny))],
    selection=[True] * 24,
    placed=({"location": (0, 0, 0), "rotation_euler": (0, 0, 0), "scale": (1, 1, 1)}, None),
)
# Two points 2.4e-6 apart: beyond the rule, so a line along z.
@example(
    vertices=[(0.0, 0.0, 1.0), (0.0, 0.0, 1.0000024)],
    selection=[True] * 24,
    placed=({"location": (0, 0, 0), "rotation_euler": (0, 0, 0), "scale": (1, 1, 1)}, None),
)
def test_fit_line_passes_through_the_centroid_along_the_principal_axis(vertices, selection, placed):
    fresh_scene()
    obj = mesh_object("Points", vertices=vertices, faces=())
    place(obj, placed)
    bpy.context.view_layer.update()
    chosen = np.array(selection[: len(vertices)])
    local = f32(vertices)[chosen]
    matrix = world(obj)
    points = local @ matrix[:3, :3].T + matrix[:3, 3]
    for vertex, flag in zip(obj.data.vertices, chosen, strict=True):
        vertex.select = bool(flag)
    select([obj])
    bpy.ops.object.mode_set(mode="EDIT")

    if len(points) < 2:
        with pytest.raises(RuntimeError, match="Select at least 2 vertices"):
            bpy.ops.cg_geometry.fit_line()
        return
    if coincide(points):
        with pytest.raises(RuntimeError, match="coincide"):
            bpy.ops.cg_geometry.fit_line()
        return
    centred = points - points.mean(axis=0)
    singular = np.linalg.svd(centred, compute_uv=False)
    assume(singular[0] > 1e-6 and singular[1] < 0.9 * singular[0])  # a defined direction
    assert bpy.ops.cg_geometry.fit_line() == {"FINISHED"}
    props = bpy.context.scene.cg_geometry.line_fit
    point, axis = np.array(props.point), np.array(props.direction)
    assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-6)
    offset = points.mean(axis=0) - point
    scale = 1.0 + np.abs(points).max()
    assert np.linalg.norm(offset - (offset @ axis) * axis) < 1e-5 * scale  # through it
    principal = np.linalg.svd(centred)[2][0]
    assert abs(principal @ axis) == pytest.approx(1.0, abs=1e-5)
    assert props.point_count == len(points)


# --- fit_plane, fit_circle, fit_sphere --------------------------------------------------------

FEWEST_POINTS = {"plane": 3, "circle": 3, "sphere": 4}


def shape_points(shape, count, size, centre, rng):
    """``count`` float32 vertices on a plane, a circle or a sphere of ``size`` (exactly
    representable): sizes from below the rule for coincident points to a few units."""
    if shape == "sphere":
        unit = rng.normal(size=(count, 3))
    else:
        unit = np.column_stack((rng.normal(size=(count, 2)), np.zeros(count)))
        if shape == "plane":
            unit[:, :2] = rng.uniform(-1, 1, (count, 2))
    if shape != "plane":
        unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    return f32(np.asarray(centre) + size * unit)


@fuzz_settings
@given(
    shape=st.sampled_from(sorted(FEWEST_POINTS)),
    count=st.integers(1, 12),
    size=st.sampled_from([1e-8, 3e-7, 6e-7, 2e-6, 1e-3]) | real(0.05, 3.0),
    centre=vector(3.0),
    seed=st.integers(0, 2**16),
    placed=placement(),
)
def test_shape_fits_follow_the_rule_for_coincident_points_and_the_core(
    shape, count, size, centre, seed, placed
):
    fresh_scene()
    local = shape_points(shape, count, size, centre, np.random.default_rng(seed))
    obj = mesh_object("Points", vertices=[tuple(v) for v in local], faces=())
    place(obj, placed)
    bpy.context.view_layer.update()
    matrix = world(obj)
    points = local @ matrix[:3, :3].T + matrix[:3, 3]
    select([obj])
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    operator = getattr(bpy.ops.cg_geometry, f"fit_{shape}")
    if count < FEWEST_POINTS[shape]:
        with pytest.raises(RuntimeError, match=f"Select at least {FEWEST_POINTS[shape]}"):
            operator()
        return
    if coincide(points):
        with pytest.raises(RuntimeError, match="coincide"):
            operator()
        return
    fit = getattr(core(), f"fit_{shape}")
    try:
        expected = fit(points)
    except core().GeometryError as error:  # collinear or coplanar: the same refusal
        with pytest.raises(RuntimeError, match=re.escape(str(error)[:40])):
            operator()
        return
    assert operator() == {"FINISHED"}
    props = bpy.context.scene.cg_geometry.fit
    assert props.result_shape == shape.upper() and props.point_count == count
    reach = 1e-5 * (1.0 + np.abs(points).max())
    if shape == "plane":
        np.testing.assert_allclose(props.centre, points.mean(axis=0), atol=reach)
        assert abs(np.dot(props.normal, expected.normal)) == pytest.approx(1.0, abs=1e-4)
    else:
        # Nearly flat points fit a huge sphere (radius 4e4 from 7 points on a squashed
        # unit sphere): its float32 properties round to 6e-8 of their size.
        reach += 1e-4 * size
        np.testing.assert_allclose(props.centre, expected.centre, rtol=1e-6, atol=reach)
        assert props.radius == pytest.approx(expected.radius, rel=1e-6, abs=reach)


# --- rotate_quaternion ------------------------------------------------------------------------


@fuzz_settings
@given(
    objects=st.lists(placement(), min_size=1, max_size=4),
    axis=direction(),
    angle=real(-2 * math.pi, 2 * math.pi),
    pivot=st.sampled_from(("INDIVIDUAL_ORIGINS", "MEDIAN_POINT", "CURSOR", "ACTIVE_ELEMENT")),
    cursor=vector(),
    mode=st.sampled_from(("QUATERNION", "XYZ", "ZXY", "AXIS_ANGLE")),
)
def test_rotation_moves_origins_rigidly_about_the_pivot(objects, axis, angle, pivot, cursor, mode):
    fresh_scene()
    bpy.context.scene.cursor.location = cursor
    made = []
    for index, placed in enumerate(objects):
        obj = link(bpy.data.objects.new(f"Object {index}", None))
        obj.rotation_mode = mode
        place(obj, placed)
        made.append(obj)
    bpy.context.view_layer.update()
    select(made)
    before = {obj.name: world(obj) for obj in made}
    origins = np.array([m[:3, 3] for m in before.values()])
    centre = {
        "INDIVIDUAL_ORIGINS": None,
        "MEDIAN_POINT": origins.mean(axis=0),
        "CURSOR": f32(cursor),
        "ACTIVE_ELEMENT": origins[0],
    }[pivot]
    rotation = np.array(Quaternion(f32(axis), float(np.float32(angle))).to_matrix())

    with view3d_context():
        bpy.ops.cg_geometry.rotate_quaternion(axis=axis, angle=angle, pivot=pivot)
    bpy.context.view_layer.update()
    for obj in made:
        old, new = before[obj.name], world(obj)
        scale = 1.0 + np.abs(old).max()
        if centre is None:
            np.testing.assert_allclose(new[:3, 3], old[:3, 3], atol=1e-5 * scale)
        else:
            expected = centre + rotation @ (old[:3, 3] - centre)
            np.testing.assert_allclose(new[:3, 3], expected, atol=1e-4 * scale)
            distance = np.linalg.norm(old[:3, 3] - centre)
            assert np.linalg.norm(new[:3, 3] - centre) == pytest.approx(distance, abs=1e-4 * scale)
        if obj.parent is None or _similarity(world(obj.parent)):
            np.testing.assert_allclose(new[:3, :3], rotation @ old[:3, :3], atol=1e-4 * scale)


def _similarity(matrix) -> bool:
    singular = np.linalg.svd(matrix[:3, :3], compute_uv=False)
    return singular[-1] >= singular[0] * (1.0 - 1e-5)


# --- slerp_keyframes and convert_rotation_mode ----------------------------------------------------


def unit_quaternion():
    return st.tuples(*(real(-1, 1),) * 4).filter(lambda q: np.linalg.norm(q) > 0.3)


@fuzz_settings
@given(
    start=unit_quaternion(),
    end=unit_quaternion(),
    frame_start=st.integers(-20, 20),
    length=st.integers(1, 30),
)
def test_slerp_keys_follow_mathutils_slerp(start, end, frame_start, length):
    # Ends 180° apart have two shortest arcs: either is right, so none is checked.
    assume(abs(np.dot(start, end)) > 1e-3 * np.linalg.norm(start) * np.linalg.norm(end))
    fresh_scene()
    obj = link(bpy.data.objects.new("Animated", None))
    obj.rotation_mode = "QUATERNION"
    obj.rotation_quaternion = start
    select([obj])
    frame_end = frame_start + length
    result = bpy.ops.cg_geometry.slerp_keyframes(
        target="QUATERNION", target_quaternion=end, frame_start=frame_start, frame_end=frame_end
    )
    assert result == {"FINISHED"}
    q0 = Quaternion(start).normalized()
    q1 = Quaternion(end).normalized()
    bag = obj.animation_data.action.layers[0].strips[0].channelbags[0]
    curves = [bag.fcurves.find("rotation_quaternion", index=i) for i in range(4)]
    for frame in range(frame_start, frame_end + 1):
        # Shortest path. mathutils' slerp of ends within about 1.6° of each other
        # interpolates linearly without normalising (Blender's interp_qt_qtqt), which
        # shortens the quaternion by up to 2e-5: normalised, it is the rotation.
        expected = q0.slerp(q1, (frame - frame_start) / length).normalized()
        keyed = Quaternion([curve.evaluate(frame) for curve in curves])
        assert abs(keyed.normalized().dot(expected)) == pytest.approx(1.0, abs=1e-5)


@fuzz_settings
@given(
    placed=placement(),
    source=st.sampled_from(("QUATERNION", "XYZ", "YZX", "ZYX", "AXIS_ANGLE")),
    target=st.sampled_from(("QUATERNION", "XYZ", "XZY", "YXZ", "ZXY", "AXIS_ANGLE")),
    delta=vector(math.pi),
)
def test_convert_rotation_mode_keeps_every_world_matrix(placed, source, target, delta):
    assume(source != target)
    fresh_scene()
    obj = link(bpy.data.objects.new("Converted", None))
    place(obj, placed)
    obj.rotation_mode = source  # the Euler values read in the new mode: another orientation
    obj.delta_rotation_euler = delta
    obj.delta_rotation_quaternion = Quaternion(delta, 0.5)
    bpy.context.view_layer.update()
    select([obj])
    before = world(obj)
    assert bpy.ops.cg_geometry.convert_rotation_mode(rotation_mode=target) == {"FINISHED"}
    bpy.context.view_layer.update()
    assert obj.rotation_mode == target
    np.testing.assert_allclose(world(obj), before, atol=1e-5 * (1.0 + np.abs(before).max()))


# --- make_quaternions_continuous ----------------------------------------------------------------


def keyed_rotations(obj, frames):
    scene = bpy.context.scene
    rotations = []
    for frame in frames:
        scene.frame_set(frame)
        rotations.append(np.array(obj.rotation_quaternion))
    return np.array(rotations)


@fuzz_settings
@given(
    rotations=st.lists(unit_quaternion(), min_size=1, max_size=8),
    gaps=st.lists(st.integers(1, 9), min_size=8, max_size=8),
)
def test_continuous_quaternion_keys_keep_every_pose_and_one_hemisphere(rotations, gaps):
    fresh_scene()
    obj = link(bpy.data.objects.new("Spinner", None))
    obj.rotation_mode = "QUATERNION"
    frames = [int(frame) for frame in np.cumsum(gaps[: len(rotations)])]
    for frame, q in zip(frames, rotations, strict=True):
        obj.rotation_quaternion = q
        obj.keyframe_insert("rotation_quaternion", frame=frame)
    select([obj])
    before = keyed_rotations(obj, frames)
    assert bpy.ops.cg_geometry.make_quaternions_continuous() == {"FINISHED"}
    after = keyed_rotations(obj, frames)
    for old, new in zip(before, after, strict=True):  # each key is ± itself: the same pose
        assert np.allclose(new, old, atol=1e-7) or np.allclose(new, -old, atol=1e-7)
    assert np.all(np.sum(after[1:] * after[:-1], axis=1) >= -1e-7)  # one hemisphere
    assert np.array_equal(after[0], before[0])  # the first key sets the hemisphere


# --- barycentric ---------------------------------------------------------------------------------


@fuzz_settings
@given(
    corners=st.tuples(vector(2.0), vector(2.0), vector(2.0)), placed=placement(), query=vector(3.0)
)
def test_barycentric_weights_reproduce_the_projected_point(corners, placed, query):
    fresh_scene()
    obj = mesh_object("Triangle", vertices=corners, faces=((0, 1, 2),))
    place(obj, placed)
    bpy.context.view_layer.update()
    matrix = world(obj)
    triangle = f32(corners) @ matrix[:3, :3].T + matrix[:3, 3]
    normal = np.cross(triangle[1] - triangle[0], triangle[2] - triangle[0])
    longest = max(np.linalg.norm(triangle[i] - triangle[i - 1]) for i in range(3))
    assume(np.linalg.norm(normal) > 0.05 * longest**2)  # well away from zero area
    edit_all([obj])
    with view3d_context():
        bpy.ops.cg_geometry.barycentric_weights(source="POINT", point=query)
        bpy.ops.cg_geometry.interpolate_at_point(source="POINT", point=query, attribute="position")
    props = bpy.context.scene.cg_geometry.barycentric
    weights = np.array([corner.weight for corner in props.active.corners])
    positions = np.array([corner.position for corner in props.active.corners])
    scale = 1.0 + np.abs(triangle).max() + np.abs(weights).max()
    assert weights.sum() == pytest.approx(1.0, abs=1e-5 * scale)
    np.testing.assert_allclose(positions, triangle, atol=1e-5 * scale)
    projected = np.array(props.active.projected)
    np.testing.assert_allclose(weights @ triangle, projected, atol=1e-4 * scale)
    unit = normal / np.linalg.norm(normal)
    offset = f32(query) - projected
    np.testing.assert_allclose(offset, (offset @ unit) * unit, atol=1e-4 * scale)  # a projection
    interpolated = matrix[:3, :3] @ np.array(props.value[:3]) + matrix[:3, 3]
    np.testing.assert_allclose(interpolated, projected, atol=1e-4 * scale)


# --- barycentric_colors -------------------------------------------------------------------------

PRIMARIES = {(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)}


@fuzz_settings
@given(
    polygons=st.lists(
        st.tuples(st.integers(3, 7), real(0.2, 2.0), real(0.0, 0.4), vector(3.0)),
        min_size=1,
        max_size=4,
    ),
    placed=placement(),
    seed=st.integers(0, 2**16),
)
def test_barycentric_colors_give_every_triangle_red_green_and_blue(polygons, placed, seed):
    """Each polygon is convex: a regular n-gon of a random size, its corners pushed
    outwards by up to ``jitter`` of it, at a random offset."""
    fresh_scene()
    rng = np.random.default_rng(seed)
    vertices, faces = [], []
    for corners, size, jitter, offset in polygons:
        angles = np.sort(rng.uniform(0, 2 * np.pi, corners)) if jitter else None
        if angles is None or np.min(np.diff(np.append(angles, angles[0] + 2 * np.pi))) < 0.1:
            angles = np.arange(corners) * 2 * np.pi / corners
        ring = np.column_stack((np.cos(angles), np.sin(angles), np.zeros(corners))) * size
        faces.append(tuple(range(len(vertices), len(vertices) + corners)))
        vertices.extend(map(tuple, ring + offset))
    obj = mesh_object("Polygons", vertices=vertices, faces=faces)
    place(obj, placed)
    bpy.context.view_layer.update()
    edit_all([obj])
    assert bpy.ops.cg_geometry.barycentric_colors(data_type="FLOAT_COLOR") == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh = obj.data
    colors = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    mesh.color_attributes["barycentric"].data.foreach_get("color", colors)
    colors = colors.reshape(-1, 4)[:, :3]
    mesh.calc_loop_triangles()
    for triangle in mesh.loop_triangles:
        assert {tuple(map(float, colors[loop])) for loop in triangle.loops} == PRIMARIES


# --- add_analytic_sphere, add_quadric ----------------------------------------------------------

# The sizes each shape uses: its radius, or some of its semi-axes.
SIZES_USED = {
    "SPHERE": ("radius",),
    "CYLINDER": ("radius",),
    "CONE": ("radius",),
    "ELLIPSOID": ("a", "b", "c"),
    "PARABOLOID": ("a", "b"),
    "HYPERBOLOID_ONE_SHEET": ("a", "b", "c"),
    "HYPERBOLOID_TWO_SHEETS": ("a", "b", "c"),
}
SIZE = st.sampled_from([0.0, 3e-7, 1e-6, 2e-6, 1e-3]) | real(0.01, 5.0)


@fuzz_settings
@given(radius=SIZE, location=vector(50.0), towards=direction())
def test_added_spheres_are_where_asked_and_cast_rays_hit_them(radius, location, towards):
    fresh_scene()
    assert bpy.ops.cg_geometry.add_analytic_sphere(radius=radius, location=location) == {"FINISHED"}
    obj = bpy.context.object
    size = max(f32(radius), f32(1e-4))  # the option's minimum
    assert obj.empty_display_type == "SPHERE" and obj.empty_display_size == f32(size)
    np.testing.assert_array_equal(np.array(obj.location), f32(location))
    # From 3 radii away, towards the centre: the ray enters 2 radii on.
    d = f32(towards)
    origin = f32(location) - 3.0 * size * d / np.linalg.norm(d)
    with view3d_context():
        assert bpy.ops.cg_geometry.cast_ray(origin=origin, direction=d) == {"FINISHED"}
    ray = bpy.context.scene.cg_geometry.ray
    assert ray.hit and ray.object_name == obj.name
    assert ray.t * np.linalg.norm(d) == pytest.approx(2.0 * size, rel=1e-4, abs=1e-5)


def surface_in_range(shape, radius, c, low, high, use_clip) -> bool:
    """Whether any of the surface lies at heights ``low <= z <= high`` (where that is not
    decided by rounding): a sphere within ``|z| <= r``, an ellipsoid ``|z| <= c``, the
    paraboloid at ``z >= 0``, the sheets of the two-sheet hyperboloid at ``|z| >= c``."""
    if shape in ("SPHERE", "ELLIPSOID"):
        if not use_clip:
            return True
        top = radius if shape == "SPHERE" else c
        assume(not np.isclose(low, top) and not np.isclose(high, -top))
        return low < top and high > -top
    if shape == "PARABOLOID":
        assume(not np.isclose(high, 0.0))
        return high > 0.0
    if shape == "HYPERBOLOID_TWO_SHEETS":
        assume(not np.isclose(low, -c) and not np.isclose(high, c))
        return low < -c or high > c
    return True


@fuzz_settings
@given(
    shape=st.sampled_from(sorted(SIZES_USED)),
    radius=SIZE,
    axes=st.tuples(SIZE, SIZE, SIZE),
    use_clip=st.booleans(),
    z_range=st.tuples(real(-3, 3), real(-3, 3)),
)
def test_added_quadrics_hold_their_parameters_or_refuse_zero_sizes(
    shape, radius, axes, use_clip, z_range
):
    fresh_scene()
    options = {"radius": radius, "a": axes[0], "b": axes[1], "c": axes[2]}
    zero = [name for name in SIZES_USED[shape] if f32(options[name]) <= core().ZERO_LENGTH]
    # The height range clips, or shows an open shape; a closed one unclipped ignores it.
    # A range no taller than ZERO_LENGTH is empty, by the rule for zero lengths.
    uses_range = use_clip or shape not in ("SPHERE", "ELLIPSOID")
    empty_range = uses_range and not f32(z_range[1]) - f32(z_range[0]) > core().ZERO_LENGTH
    add = bpy.ops.cg_geometry.add_quadric
    arguments = {"shape": shape, "radius": radius, "semi_axes": axes, "use_clip": use_clip}
    arguments.update(z_min=z_range[0], z_max=z_range[1])
    if zero or empty_range:
        with pytest.raises(RuntimeError, match=r"must be positive|height range is empty"):
            add(**arguments)
        assert not bpy.data.objects  # nothing added
        return
    if not surface_in_range(shape, f32(radius), f32(axes[2]), *f32(z_range), use_clip):
        with pytest.raises(RuntimeError, match="contains no part of the surface"):
            add(**arguments)
        return
    assert add(**arguments) == {"FINISHED"}
    settings_ = bpy.context.object.cg_geometry.quadric
    assert settings_.shape == shape and settings_.use_clip == use_clip
    assert settings_.radius == f32(radius)
    np.testing.assert_array_equal(np.array(settings_.semi_axes), f32(axes))
    assert (settings_.z_min, settings_.z_max) == tuple(f32(z_range))


# --- quadric_to_mesh ----------------------------------------------------------------------------

# Each shape's implicit equation f = 0 as the terms of f, in the quadric's local frame.
TERMS = {
    "SPHERE": lambda x, y, z, r, a, b, c: (x * x, y * y, z * z, -r * r + 0 * x),
    "ELLIPSOID": lambda x, y, z, r, a, b, c: ((x / a) ** 2, (y / b) ** 2, (z / c) ** 2, -1 + 0 * x),
    "CYLINDER": lambda x, y, z, r, a, b, c: (x * x, y * y, -r * r + 0 * x),
    "CONE": lambda x, y, z, r, a, b, c: (x * x, y * y, -((r * z) ** 2)),
    "PARABOLOID": lambda x, y, z, r, a, b, c: ((x / a) ** 2, (y / b) ** 2, -z),
    "HYPERBOLOID_ONE_SHEET": lambda x, y, z, r, a, b, c: (
        (x / a) ** 2,
        (y / b) ** 2,
        -((z / c) ** 2),
        -1 + 0 * x,
    ),
    "HYPERBOLOID_TWO_SHEETS": lambda x, y, z, r, a, b, c: (
        (z / c) ** 2,
        -((x / a) ** 2),
        -((y / b) ** 2),
        -1 + 0 * x,
    ),
}


@fuzz_settings
@given(
    shape=st.sampled_from(sorted(TERMS)),
    radius=real(0.2, 3.0),
    axes=st.tuples(*(real(0.2, 3.0),) * 3),
    z_range=st.tuples(real(-3, 3), real(0.1, 4)),
    placed=placement(),
    segments=st.integers(3, 24),
    rings=st.integers(1, 12),
)
# Regression: a quadric rotated under a non-uniformly scaled parent has a sheared world
# matrix, which an object's transform cannot hold; the mesh lost the shear.
@example(
    shape="CONE",
    radius=1.0,
    axes=(1.0, 1.0, 1.0),
    z_range=(0.0, 1.0),
    placed=(
        {"location": (0, 0, 0), "rotation_euler": (0, 0, 1), "scale": (1, 1, 1)},
        {"location": (0, 0, 0), "rotation_euler": (0, 0, 0), "scale": (1, 2, 1)},
    ),
    segments=3,
    rings=1,
)
def test_quadric_meshes_lie_on_their_surface(shape, radius, axes, z_range, placed, segments, rings):
    fresh_scene()
    obj = quadric_empty(shape=shape)
    settings_ = obj.cg_geometry.quadric
    settings_.radius, settings_.semi_axes = radius, axes
    settings_.z_min, settings_.z_max = z_range[0], z_range[0] + z_range[1]
    place(obj, placed)
    bpy.context.view_layer.update()
    select([obj])
    try:
        bpy.ops.cg_geometry.quadric_to_mesh(segments=segments, rings=rings)
    except RuntimeError as error:  # e.g. a two-sheet hyperboloid out of the height range
        assert str(error).startswith("Error: ") and "Internal error" not in str(error)
        return
    made = bpy.context.active_object
    bpy.context.view_layer.update()
    # Each vertex, through the mesh's world matrix, in the quadric's local frame.
    vertices = np.array([(*v.co, 1.0) for v in made.data.vertices], dtype=np.float64)
    local = (np.linalg.solve(world(obj), world(made) @ vertices.T).T)[:, :3]
    z = local[:, 2]
    size = 1.0 + np.abs(local).max()
    r, (a, b, c) = f32(radius), f32(axes)

    def implicit(points):
        return np.sum(TERMS[shape](*points.T, r, a, b, c), axis=0)

    # Distance to the surface ≈ |f| / |∇f| (central differences are exact on quadrics).
    step = 1e-3
    gradient = np.stack(
        [(implicit(local + step * e) - implicit(local - step * e)) / (2 * step) for e in np.eye(3)]
    )
    distance = np.abs(implicit(local)) / np.maximum(np.linalg.norm(gradient, axis=0), 1e-12)
    assert distance.max() < 2e-5 * size
    closed = shape in {"SPHERE", "ELLIPSOID"}
    if not closed:
        low, high = f32(settings_.z_min), f32(settings_.z_max)
        assert z.min() >= low - 2e-5 * size and z.max() <= high + 2e-5 * size
