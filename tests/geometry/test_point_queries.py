# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Point queries (addon.geometry.point_queries) against 50-digit references and brute force.

Distances of spheres and axis-aligned ellipsoids are checked against mpmath at 50 digits
(4 ulp), near the surface on both sides, at the centre, on the axes and coordinate
planes, deep inside and far away; the accelerated search against every pair; numpy and
native bit for bit; and the bad input.
"""

import ctypes
import functools
import itertools

import mpmath
import numpy as np
import pytest

from addon.geometry import native, set_backend
from addon.geometry.errors import (
    DegenerateGeometryError,
    InsufficientInputError,
    NonFiniteInputError,
)
from addon.geometry.point_queries import (
    EllipsoidFrames,
    UnsupportedSurfaceError,
    closest_points,
    closest_points_spheres,
    ellipsoid_pairs,
    sphere_pairs,
)
from addon.geometry.quadrics import (
    QuadricGroup,
    cone,
    cylinder,
    ellipsoid,
    hyperboloid_one_sheet,
    hyperboloid_two_sheets,
    paraboloid,
    sphere,
)
from addon.geometry.ray_scene import RayScene, SceneClosedError
from addon.geometry.surfaces import EllipsoidGroup, SceneSurfaces, SphereGroup

mpmath.mp.dps = 50
ULPS = 4
FIELDS = ("distance", "point", "normal", "group", "index", "owner", "element", "inside")


@pytest.fixture(params=["numpy", "native"])
def each_backend(request):
    """numpy and native: the point queries have one native code path on every
    instruction set (the 4-wide tree), so the ISA variants of the rays' fixture would
    repeat the same test."""
    if request.param == "native" and native.load() is None:
        pytest.fail(f"the native library is not built: {native.load_error()} (run make native)")
    previous = set_backend(request.param)
    yield request.param
    set_backend(previous)


def ulps_off(value, reference) -> float:
    """How many ulps of the reference ``value`` is from it."""
    reference_float = float(reference)
    scale = np.spacing(abs(reference_float)) if reference_float else np.finfo(float).tiny
    return float(abs(mpmath.mpf(float(value)) - reference) / mpmath.mpf(scale))


def sphere_reference(point, center, radius):
    offset = [
        mpmath.mpf(float(p)) - mpmath.mpf(float(c)) for p, c in zip(point, center, strict=True)
    ]
    return mpmath.sqrt(sum(v * v for v in offset)) - mpmath.mpf(float(radius))


def ellipsoid_reference(axes, y):
    """The distance from ``y`` to the ellipsoid of semi-axes ``axes`` at the origin: the
    smallest over every critical point of the distance on the surface (Lagrange:
    ``x_k = e_k² y_k / (t + e_k²)``, or ``t = -e_j²`` where ``y_j = 0``)."""
    e = [mpmath.mpf(float(a)) for a in axes]
    y = [mpmath.mpf(float(v)) for v in y]
    candidates = []
    nonzero = [k for k in range(3) if y[k] != 0]
    if nonzero:

        def level(t):
            return sum((e[k] * y[k] / (t + e[k] ** 2)) ** 2 for k in nonzero) - 1

        low, high = -min(e[k] ** 2 for k in nonzero), mpmath.mpf(1)
        while level(high) > 0:
            high *= 2
        for _ in range(220):  # F decreases on (low, inf): its largest root, to 2^-200
            middle = (low + high) / 2
            low, high = (middle, high) if level(middle) > 0 else (low, middle)
        t = (low + high) / 2
        candidates.append([e[k] ** 2 * y[k] / (t + e[k] ** 2) for k in range(3)])
    for j in (k for k in range(3) if y[k] == 0):
        x = [mpmath.mpf(0)] * 3
        if any(y[k] != 0 and e[k] == e[j] for k in range(3) if k != j):
            continue
        for k in (k for k in range(3) if k != j and y[k] != 0):
            x[k] = e[k] ** 2 * y[k] / (e[k] ** 2 - e[j] ** 2)
        rest = 1 - sum((x[k] / e[k]) ** 2 for k in range(3) if k != j)
        if rest >= 0:
            x[j] = e[j] * mpmath.sqrt(rest)
            candidates.append(x)
    for k in range(3):  # the vertices, critical when y is on their axis
        if all(y[i] == 0 for i in range(3) if i != k):
            candidates.append([e[i] if i == k else mpmath.mpf(0) for i in range(3)])
    return min(mpmath.sqrt(sum((x[k] - y[k]) ** 2 for k in range(3))) for x in candidates)


def on_backend(name, function, *arguments, **keywords):
    previous = set_backend(name)
    try:
        return function(*arguments, **keywords)
    finally:
        set_backend(previous)


def assert_same_bits(a, b):
    for field in FIELDS:
        x, y = np.asarray(getattr(a, field)), np.asarray(getattr(b, field))
        if x.dtype == np.float64:
            x, y = x.view(np.int64), y.view(np.int64)
        assert np.array_equal(x, y), (field, np.flatnonzero((x != y).reshape(len(x), -1).any(1)))


def unit_vectors(rng, count):
    vectors = rng.normal(size=(count, 3))
    return vectors / np.linalg.norm(vectors, axis=1)[:, np.newaxis]


def diagonal_ellipsoid(axes, center=(0.0, 0.0, 0.0)):
    matrix = np.diag([*axes, 1.0])
    matrix[:3, 3] = center
    return SceneSurfaces(ellipsoids=EllipsoidGroup(matrix[np.newaxis]))


# --- spheres against 50 digits -----------------------------------------------------------


@pytest.mark.parametrize(
    ("center", "radius"),
    [((0.0, 0.0, 0.0), 1.0), ((1e3, -2e3, 5e2), 0.75), ((3.5, 1e-3, -7.0), 1e4)],
)
def test_sphere_distances_are_within_4_ulp_of_50_digits(each_backend, center, radius):
    rng = np.random.default_rng(11)
    directions = unit_vectors(rng, 40)
    center = np.array(center)
    shells = [1.0 - 1e-13, 1.0 + 1e-13, 1.0 - 1e-9, 1.0 + 1e-7, 0.5, 1e-3, 3.0, 1e6]
    points = np.concatenate([center + radius * s * directions for s in shells])
    result = closest_points_spheres(points, center, radius)
    worst = max(
        ulps_off(d, sphere_reference(p, center, radius))
        for d, p in zip(result.distance, points, strict=True)
    )
    assert worst <= ULPS
    assert np.array_equal(result.inside, (result.distance < 0).astype(np.int64))


def test_the_centre_of_a_sphere_is_minus_the_radius_along_z(each_backend):
    result = closest_points_spheres([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], 0.5)
    assert result.distance == -0.5
    assert np.array_equal(result.point, [1.0, 2.0, 3.5])
    assert np.array_equal(result.normal, [0.0, 0.0, 1.0])
    assert result.inside == 1


def test_points_on_a_sphere_are_at_distance_zero(each_backend):
    # (3, 4, 0) / 5 scaled by 10 lies exactly on the sphere of radius 10
    result = closest_points_spheres([[6.0, 8.0, 0.0], [0.0, 0.0, -10.0]], [0.0, 0.0, 0.0], 10.0)
    assert np.array_equal(result.distance, [0.0, 0.0])
    assert np.array_equal(result.inside, [0, 0])
    assert np.array_equal(result.normal, [[0.6, 0.8, 0.0], [0.0, 0.0, -1.0]])


# --- ellipsoids against 50 digits --------------------------------------------------------

AXES = [(3.0, 2.0, 1.0), (2.0, 2.0, 0.5), (2.5, 1.0, 1.0), (1.0, 1.0, 1.0), (1e3, 7.0, 1e-2)]


def ellipsoid_cases(axes, rng):
    """Points of every kind around the ellipsoid ``axes`` at the origin."""
    axes = np.asarray(axes)
    directions = unit_vectors(rng, 12)
    surface = directions * axes
    normals = surface / axes**2
    normals /= np.linalg.norm(normals, axis=1)[:, np.newaxis]
    size = axes.max()
    near = [surface + offset * size * normals for offset in (-1e-13, 1e-13, -1e-8, 1e-6)]
    on_axes = []
    for k in range(3):
        for factor in (0.25, 0.999, 1.001, 2.0, 10.0):
            point = np.zeros(3)
            point[k] = axes[k] * factor * (-1) ** k
            on_axes.append(point)
    planes = []
    for k in range(3):
        vectors = unit_vectors(rng, 8)
        vectors[:, k] = 0.0
        vectors /= np.linalg.norm(vectors, axis=1)[:, np.newaxis]
        planes.append(vectors * axes * rng.uniform(0.05, 2.0, (8, 1)))
    inside = surface * rng.uniform(0.0, 1.0, (12, 1))
    far = surface * rng.uniform(5.0, 1e6, (12, 1))
    return np.concatenate([*near, np.zeros((1, 3)), on_axes, *planes, inside, far])


@functools.cache
def ellipsoid_references(axes):
    """The cases of ``axes`` and their 50-digit distances (shared by both backends)."""
    points = ellipsoid_cases(axes, np.random.default_rng(5))
    return points, [ellipsoid_reference(axes, point) for point in points]


@pytest.mark.parametrize("axes", AXES)
def test_ellipsoid_distances_are_within_4_ulp_of_50_digits(each_backend, axes):
    points, references = ellipsoid_references(axes)
    result = closest_points(points, diagonal_ellipsoid(axes))
    errors = [
        ulps_off(abs(d), reference)
        for d, reference in zip(result.distance, references, strict=True)
    ]
    assert max(errors) <= ULPS, points[int(np.argmax(errors))]


def test_ellipsoid_signs_points_and_normals(each_backend):
    rng = np.random.default_rng(8)
    matrices = np.zeros((4, 4, 4))
    matrices[:, 3, 3] = 1.0
    matrices[:, :3, :3] = rng.normal(size=(4, 3, 3))
    matrices[:, :3, 3] = rng.uniform(-3, 3, (4, 3))
    surfaces = SceneSurfaces(ellipsoids=EllipsoidGroup(matrices))
    points = rng.uniform(-4, 4, (400, 3))
    result = closest_points(points, surfaces)
    inverse = np.linalg.inv(matrices[result.index, :3, :3])
    local = np.einsum("kij,kj->ki", inverse, result.point - matrices[result.index, :3, 3])
    assert np.allclose(np.linalg.norm(local, axis=1), 1.0, atol=1e-12)
    offset = points - result.point
    assert np.allclose(np.linalg.norm(offset, axis=1), np.abs(result.distance), atol=1e-12)
    assert np.allclose(np.linalg.norm(result.normal, axis=1), 1.0)
    assert np.allclose(np.cross(offset, result.normal), 0.0, atol=1e-11)
    # the normal points out: along p - x outside, against it inside
    along = np.einsum("ij,ij->i", offset, result.normal)
    assert np.all(along * result.distance >= -1e-12)
    assert np.array_equal(result.distance < 0, result.inside > 0)


def test_inside_counts_every_closed_surface(each_backend):
    spheres = SphereGroup([[0, 0, 0], [0.5, 0, 0], [5, 5, 5]], [1.0, 1.0, 1.0])
    ellipsoids = EllipsoidGroup(np.diag([2.0, 1.0, 1.0, 1.0])[np.newaxis])
    surfaces = SceneSurfaces(spheres=spheres, ellipsoids=ellipsoids)
    result = closest_points([[0.25, 0, 0], [1.8, 0, 0], [5, 5, 5.5], [9, 9, 9]], surfaces)
    assert np.array_equal(result.inside, [3, 1, 1, 0])
    assert np.array_equal(result.group, [0, 1, 0, 0])
    assert result.distance[0] < 0 and result.distance[3] > 0


# --- the accelerated search against every pair ----------------------------------------


def brute_force(points, surfaces):
    """The nearest element of each point over every pair of every group (the tie rules:
    the earlier group, then the lowest index), with the pair functions of the core."""
    best = np.full(len(points), np.inf)
    group = np.full(len(points), -1)
    index = np.full(len(points), -1)
    inside = np.zeros(len(points), dtype=np.int64)
    for position, element in enumerate(surfaces.groups):
        if not len(element):
            continue
        if isinstance(element, SphereGroup):
            distance, _, _, holds = sphere_pairs(
                points[:, None, :], element.centers[None], element.radii[None]
            )
        else:
            frames = EllipsoidFrames.from_matrices(element.matrices)
            rows, ids = np.divmod(np.arange(len(points) * len(frames)), len(frames))
            distance, _, _, holds = ellipsoid_pairs(
                points[rows], frames.rotation[ids], frames.center[ids], frames.axes[ids]
            )
            distance, holds = distance.reshape(len(points), -1), holds.reshape(len(points), -1)
        inside += holds.sum(axis=1)
        nearest = np.argmin(np.abs(distance), axis=1)  # the first (lowest) of equal ones
        value = np.abs(distance[np.arange(len(points)), nearest])
        closer = value < best
        best[closer], group[closer], index[closer] = value[closer], position, nearest[closer]
    return best, group, index, inside


@pytest.mark.parametrize(("points", "spheres", "spread"), [(1500, 2000, 25.0), (500, 40, 4.0)])
def test_the_search_finds_the_brute_force_nearest(each_backend, points, spheres, spread):
    rng = np.random.default_rng(points + spheres)
    centers = rng.uniform(-spread, spread, (spheres, 3))
    radii = rng.uniform(0.05, 1.5, spheres)
    centers[1::7] = centers[::7][: len(centers[1::7])]  # duplicates: ties to the lowest index
    radii[1::7] = radii[::7][: len(radii[1::7])]
    matrices = np.tile(np.eye(4), (3, 1, 1))
    matrices[:, :3, :3] = rng.normal(size=(3, 3, 3))
    matrices[:, :3, 3] = rng.uniform(-spread, spread, (3, 3))
    surfaces = SceneSurfaces(
        spheres=SphereGroup(centers, radii), ellipsoids=EllipsoidGroup(matrices)
    )
    query = rng.uniform(-spread - 2, spread + 2, (points, 3))
    query[: spheres // 7] = centers[: spheres // 7][: len(query)]  # sphere centres
    result = closest_points(query, surfaces)
    best, group, index, inside = brute_force(query, surfaces)
    assert np.array_equal(np.abs(result.distance), best)
    assert np.array_equal(result.group, group)
    assert np.array_equal(result.index, index)
    assert np.array_equal(result.inside, inside)
    duplicate = (result.group == 0) & (result.index % 7 == 1)
    assert not duplicate.any()


def test_ties_between_groups_go_to_the_earlier_group(each_backend):
    sphere_group = SphereGroup([[0.0, 0.0, 0.0]], [1.0])
    same = EllipsoidGroup(np.eye(4)[np.newaxis])
    result = closest_points([[0.0, 0.0, 3.0]], SceneSurfaces(spheres=sphere_group, ellipsoids=same))
    assert result.group[0] == 0 and result.distance[0] == 2.0 and result.inside[0] == 0


# --- numpy and native bit for bit ----------------------------------------------------------


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_numpy_and_native_give_the_same_bits(seed):
    rng = np.random.default_rng(seed)
    count = int(rng.integers(2000, 6000))
    centers = rng.uniform(-20, 20, (count, 3)) * rng.uniform(0.01, 1.0)
    radii = rng.uniform(0.01, 2.0, count)
    matrices = np.tile(np.eye(4), (4, 1, 1))
    matrices[:, :3, :3] = rng.normal(size=(4, 3, 3))
    matrices[0, :3, :3] = np.diag([3.0, 2.0, 1.0])  # axis-aligned: axes, planes, centre
    matrices[:, :3, 3] = rng.uniform(-10, 10, (4, 3))
    quadrics = QuadricGroup([ellipsoid(1.0, 2.0, 0.5).transformed(np.diag([2.0, 1, 1, 1]))])
    surfaces = SceneSurfaces(
        spheres=SphereGroup(centers, radii),
        ellipsoids=EllipsoidGroup(matrices),
        extra=(quadrics,),
    )
    points = np.concatenate(
        [
            rng.uniform(-25, 25, (3000, 3)),
            centers[:50],
            centers[:50] + radii[:50, None] * unit_vectors(rng, 50),
            matrices[:, :3, 3],
            matrices[0, :3, 3] + np.array([[3.0, 0, 0], [0, 1.5, 0], [0, 0, 0.5], [1, 1, 0]]),
        ]
    )
    reference = on_backend("numpy", closest_points, points, surfaces)
    for threads in (1, 2):
        assert_same_bits(reference, on_backend("native", closest_points, points, surfaces, threads))


# --- surfaces, shapes and bad input -------------------------------------------------------


def test_sphere_and_ellipsoid_quadrics_are_ellipsoids(each_backend):
    points = np.random.default_rng(4).uniform(-3, 3, (200, 3))
    as_quadrics = SceneSurfaces(extra=(QuadricGroup([sphere(1.5), ellipsoid(2.0, 1.0, 0.5)]),))
    matrices = np.array([np.diag([1.5, 1.5, 1.5, 1.0]), np.diag([2.0, 1.0, 0.5, 1.0])])
    as_ellipsoids = SceneSurfaces(ellipsoids=EllipsoidGroup(matrices))
    a, b = closest_points(points, as_quadrics), closest_points(points, as_ellipsoids)
    for field in ("distance", "point", "normal", "index", "inside"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field
    assert np.all(a.group == 2) and np.all(b.group == 1)


def test_a_single_point_gives_scalars(each_backend):
    result = closest_points_spheres(
        [0.0, 0.0, 5.0], [[0.0, 0.0, 0.0], [0.0, 0.0, 10.0]], [1.0, 2.0]
    )
    assert result.distance.shape == () and result.point.shape == (3,)
    assert (result.index, result.distance) == (1, 3.0)


def test_no_points_give_empty_results(each_backend):
    result = closest_points_spheres(np.zeros((0, 3)), [0.0, 0.0, 0.0], 1.0)
    assert result.distance.shape == (0,) and result.point.shape == (0, 3)


@pytest.mark.parametrize(
    ("make", "error", "match"),
    [
        (
            lambda: closest_points_spheres([[np.nan, 0, 0]], [0, 0, 0], 1.0),
            NonFiniteInputError,
            "non-finite",
        ),
        (
            lambda: closest_points_spheres([[np.inf, 0, 0]], [0, 0, 0], 1.0),
            NonFiniteInputError,
            "non-finite",
        ),
        (
            lambda: closest_points([[0, 0, 0]], SceneSurfaces()),
            InsufficientInputError,
            "no surface",
        ),
        (
            lambda: closest_points_spheres([[0, 0, 0]], [0, 0, 0], 0.0),
            DegenerateGeometryError,
            "radius",
        ),
        (
            lambda: closest_points(
                [[0, 0, 0]], SceneSurfaces(ellipsoids=EllipsoidGroup(np.diag([1.0, 0, 1, 1])[None]))
            ),
            DegenerateGeometryError,
            "singular",
        ),
        (
            lambda: closest_points(
                [[0, 0, 0]],
                SceneSurfaces(
                    extra=(QuadricGroup([hyperboloid_one_sheet(1.0, 1.0, 2.0, (-1.0, 1.0))]),)
                ),
            ),
            UnsupportedSurfaceError,
            "clipped spheres, ellipsoids and hyperboloids",
        ),
        (
            lambda: closest_points(
                [[0, 0, 0]],
                SceneSurfaces(
                    extra=(QuadricGroup([cylinder(1.0).transformed(np.diag([2.0, 1, 1, 1]))]),)
                ),
            ),
            UnsupportedSurfaceError,
            "quadrics of revolution only: quadric 0 is elliptic",
        ),
        (
            lambda: closest_points(
                [[0, 0, 0]], SceneSurfaces(extra=(QuadricGroup([sphere(1.0, (-0.5, 0.5))]),))
            ),
            UnsupportedSurfaceError,
            "clipped spheres, ellipsoids and hyperboloids",
        ),
    ],
)
def test_bad_input_is_a_clear_error(each_backend, make, error, match):
    with pytest.raises(error, match=match):
        make()


def test_c_entry_points_check_sizes_and_pointers():
    library = native.load()
    null = ctypes.POINTER(ctypes.c_double)()
    no_index = ctypes.POINTER(ctypes.c_int64)()
    no_inside = ctypes.POINTER(ctypes.c_int32)()
    outputs = (null, null, null, no_index, no_inside)
    assert library.cg_bvh_closest(None, 1, null, *outputs, 1) == -2
    assert library.cg_ellipsoids_closest(1, null, 0, null, *outputs, 1) == -1
    assert library.cg_ellipsoids_closest(-1, null, 1, null, *outputs, 1) == -1
    assert library.cg_ellipsoids_closest(1, null, 1, null, *outputs, 1) == -2


def test_a_ray_scene_answers_point_queries_with_the_same_bits(each_backend):
    rng = np.random.default_rng(21)
    matrices = np.tile(np.eye(4), (2, 1, 1))
    matrices[:, :3, :3] = rng.normal(size=(2, 3, 3))
    surfaces = SceneSurfaces(
        spheres=SphereGroup(rng.uniform(-9, 9, (600, 3)), rng.uniform(0.1, 1.0, 600)),
        ellipsoids=EllipsoidGroup(matrices),
    )
    points = rng.uniform(-10, 10, (800, 3))
    expected = closest_points(points, surfaces)
    with RayScene(surfaces) as scene:
        assert_same_bits(scene.closest_points(points), expected)
        assert np.array_equal(scene.signed_distance(points), expected.distance)
        assert np.array_equal(scene.contains(points), expected.inside > 0)
        assert scene.contains(surfaces.spheres.centers[0]) is True
    with pytest.raises(SceneClosedError, match="closed"):
        scene.closest_points(points)


# --- cylinders -----------------------------------------------------------------------------

# A cylinder whose axis is world x (a scaled permutation: exact), centre (1.5, -0.5, 0.25).
CYLINDER_MATRIX = np.array([[0, 0, 2.0, 1.5], [2.0, 0, 0, -0.5], [0, 2.0, 0, 0.25], [0, 0, 0, 1.0]])


def cylinder_reference(point, clip):
    """Distance from ``point`` to the cylinder of radius 1.5 about the line y = -0.5,
    z = 0.25 (``clip``: its x range from the centre, or None), at 50 digits."""
    x, y, z = (mpmath.mpf(float(v)) for v in point)
    along, radial = x - mpmath.mpf(1.5), mpmath.sqrt((y + 0.5) ** 2 + (z - 0.25) ** 2) - 1.5
    if clip is None:
        return abs(radial)
    nearest = min(max(along, mpmath.mpf(clip[0])), mpmath.mpf(clip[1]))
    return mpmath.sqrt(radial**2 + (along - nearest) ** 2)


@pytest.mark.parametrize("height", [None, (-1.0, 0.5)])
def test_cylinder_distances_are_within_4_ulp_of_50_digits(each_backend, height):
    rng = np.random.default_rng(12)
    surfaces = SceneSurfaces(
        extra=(QuadricGroup([cylinder(0.75, height).transformed(CYLINDER_MATRIX)]),)
    )
    axis_points = np.array([[x, -0.5, 0.25] for x in (-3.0, 0.0, 1.5, 2.25, 4.0)])
    near = np.array([[x, -0.5 + 1.5 * (1 + e), 0.25] for x in (0.0, 1.0) for e in (1e-12, -1e-9)])
    points = np.concatenate([rng.uniform(-4, 4, (120, 3)), axis_points, near])
    result = closest_points(points, surfaces)
    clip = None if height is None else (2 * height[0], 2 * height[1])
    worst = max(
        ulps_off(d, cylinder_reference(p, clip))
        for d, p in zip(result.distance, points, strict=True)
    )
    assert worst <= ULPS
    assert not result.inside.any() and np.all(result.distance >= 0)  # an open surface
    local = np.linalg.solve(CYLINDER_MATRIX, np.c_[result.point, np.ones(len(points))].T)
    assert np.allclose(np.hypot(local[0], local[1]), 0.75, atol=1e-14)
    assert np.allclose(np.linalg.norm(result.normal, axis=1), 1.0)
    assert np.allclose(result.normal[:, 0], 0.0, atol=1e-15)  # perpendicular to the axis


def test_quadric_groups_mix_ellipsoids_and_cylinders_by_index(each_backend):
    tube = cylinder(0.5).transformed(CYLINDER_MATRIX)  # radius 1 about y = -0.5, z = 0.25
    ball = sphere(0.5).transformed(np.diag([1.0, 1, 1, 1]))
    surfaces = SceneSurfaces(extra=(QuadricGroup([ball, tube]),))
    result = closest_points([[0.0, 0.0, 0.1], [5.0, -0.5, 3.0]], surfaces)
    assert result.index.tolist() == [0, 1]
    assert result.distance.tolist() == [-0.4, 1.75]
    assert result.inside.tolist() == [1, 0]


def cone_reference(point, slope, clip):
    """Distance from ``point`` to the double cone of ``slope`` about the line y = -0.5,
    z = 0.25 with its apex at x = 1.5 (``clip``: its x range from the apex, or None), at
    50 digits: the nearer nappe's ray, the projection clamped to the clip range."""
    x, y, z = (mpmath.mpf(float(v)) for v in point)
    w, rho = x - mpmath.mpf(1.5), mpmath.sqrt((y + 0.5) ** 2 + (z - 0.25) ** 2)
    a = mpmath.mpf(slope)
    length = mpmath.sqrt(1 + a * a)
    low, high = (-mpmath.inf, mpmath.inf) if clip is None else map(mpmath.mpf, clip)
    best = mpmath.inf
    for sign, (t_low, t_high) in ((1, (max(low, 0), high)), (-1, (-min(high, 0), -low))):
        if t_low > t_high:
            continue
        t = min(max((a * rho + sign * w) / length, t_low * length), t_high * length)
        best = min(best, mpmath.sqrt((rho - t * a / length) ** 2 + (w - sign * t / length) ** 2))
    return best


@pytest.mark.parametrize("height", [None, (-1.0, 0.5), (0.25, 1.0)])
def test_cone_distances_are_within_4_ulp_of_50_digits(each_backend, height):
    rng = np.random.default_rng(13)
    slope = 0.75
    surfaces = SceneSurfaces(
        extra=(QuadricGroup([cone(slope, height).transformed(CYLINDER_MATRIX)]),)
    )
    # on the upper nappe at w = 2 (radius 1.5), a hair off it; the apex; the axis
    near = np.array([[3.5, -0.5 + 1.5 * (1 + e), 0.25] for e in (1e-12, -1e-12, 1e-8, -1e-6)])
    special = np.array([[1.5, -0.5, 0.25], [1.5, 3.0, 0.25], [-1.0, -0.5, 0.25]])
    points = np.concatenate([rng.uniform(-4, 4, (120, 3)), near, special])
    result = closest_points(points, surfaces)
    clip = None if height is None else (2 * height[0], 2 * height[1])
    worst = max(
        ulps_off(d, cone_reference(p, slope, clip))
        for d, p in zip(result.distance, points, strict=True)
    )
    assert worst <= ULPS
    assert not result.inside.any() and np.all(result.distance >= 0)
    local = np.linalg.solve(CYLINDER_MATRIX, np.c_[result.point, np.ones(len(points))].T)
    assert np.allclose(np.hypot(local[0], local[1]), slope * np.abs(local[2]), atol=1e-14)
    assert np.allclose(np.linalg.norm(result.normal, axis=1), 1.0)


def paraboloid_reference(point, k, clip):
    """Distance from ``point`` to the paraboloid ``w = ρ² / k`` about the line y = -0.5,
    z = 0.25 with its vertex at x = 1.5 (``clip``: its x range, or None), at 50 digits:
    the smallest over the ends of the range and every root of the cubic, found on a
    fine grid and bisected."""
    x, y, z = (mpmath.mpf(float(v)) for v in point)
    w0, r0 = x - mpmath.mpf(1.5), mpmath.sqrt((y + 0.5) ** 2 + (z - 0.25) ** 2)
    k = mpmath.mpf(k)
    low, high = (0, mpmath.inf) if clip is None else (max(mpmath.mpf(clip[0]), 0), clip[1])
    r_low, r_high = mpmath.sqrt(k * low), mpmath.sqrt(k * high)
    top = min(r_high, max(r0, mpmath.sqrt(k * max(w0, 0))) + 1)

    def slope(r):
        return 2 * r**3 / k**2 + r * (1 - 2 * w0 / k) - r0

    candidates = [r_low, top]
    grid = [r_low + (top - r_low) * i / 200 for i in range(201)]
    for a, b in itertools.pairwise(grid):
        if slope(a) * slope(b) <= 0:
            for _ in range(180):
                middle = (a + b) / 2
                a, b = (a, middle) if slope(a) * slope(middle) <= 0 else (middle, b)
            candidates.append((a + b) / 2)
    return min(mpmath.sqrt((r - r0) ** 2 + (r * r / k - w0) ** 2) for r in candidates)


@pytest.mark.parametrize("height", [None, (0.25, 1.0)])
def test_paraboloid_distances_agree_with_50_digits(each_backend, height):
    """Within a few ulps of the distance away from the surface; near it, of the
    coordinates (the bisected root is exact, the distance a difference of coordinates)."""
    rng = np.random.default_rng(14)
    quadric = paraboloid(0.75, None, height).transformed(CYLINDER_MATRIX)
    surfaces = SceneSurfaces(extra=(QuadricGroup([quadric]),))
    special = np.array([[1.5, -0.5, 0.25], [3.0, -0.5, 0.25], [1.0, -0.5, 0.25], [2.0, 1, 0.25]])
    points = np.concatenate([rng.uniform(-4, 4, (80, 3)), special])
    result = closest_points(points, surfaces)
    clip = None if height is None else (2 * height[0], 2 * height[1])
    k = 2 * 0.75**2  # a² in world units: the transform scales by 2
    for distance, point in zip(result.distance, points, strict=True):
        reference = paraboloid_reference(point, k, clip)
        assert abs(mpmath.mpf(float(distance)) - reference) <= 8 * np.spacing(
            float(reference)
        ) + 16 * np.spacing(4.0)
    local = np.linalg.solve(CYLINDER_MATRIX, np.c_[result.point, np.ones(len(points))].T)
    assert np.allclose((local[0] ** 2 + local[1] ** 2) / 0.75**2, local[2], atol=1e-14)
    assert not result.inside.any()


def hyperboloid_reference(point, a, c, two_sheets):
    """Distance from ``point`` to the hyperboloid of revolution of world semi-axes ``a``,
    ``c`` about the line y = -0.5, z = 0.25 centred at x = 1.5, at 40 digits: the
    branch parametrised by ``u`` (one sheet ``(a cosh u, ±c sinh u)``, two sheets
    ``(a sinh u, ±c cosh u)`` in the half-plane), searched on a grid and refined by
    ternary search around the best sample of each half."""
    with mpmath.workdps(40):
        x, y, z = (mpmath.mpf(float(v)) for v in point)
        w, rho = x - mpmath.mpf(1.5), mpmath.sqrt((y + 0.5) ** 2 + (z - 0.25) ** 2)
        best = mpmath.inf
        for sign in (1, -1):

            def gap(u, sign=sign):
                if two_sheets:
                    return (a * mpmath.sinh(u) - rho) ** 2 + (sign * c * mpmath.cosh(u) - w) ** 2
                return (a * mpmath.cosh(u) - rho) ** 2 + (sign * c * mpmath.sinh(u) - w) ** 2

            samples = [mpmath.mpf(i) / 25 for i in range(125)]
            start = min(samples, key=gap)
            low, high = max(start - mpmath.mpf(1) / 25, 0), start + mpmath.mpf(1) / 25
            for _ in range(90):
                one, two = low + (high - low) / 3, high - (high - low) / 3
                low, high = (low, two) if gap(one) < gap(two) else (one, high)
            best = min(best, mpmath.sqrt(gap((low + high) / 2)))
        return best


@pytest.mark.parametrize("two_sheets", [False, True])
def test_hyperboloid_distances_agree_with_40_digits(each_backend, two_sheets):
    """To a few ulps of the coordinates (a bisected root, the distance a difference)."""
    rng = np.random.default_rng(15)
    make = hyperboloid_two_sheets if two_sheets else hyperboloid_one_sheet
    surfaces = SceneSurfaces(
        extra=(QuadricGroup([make(0.75, 0.75, 1.25).transformed(CYLINDER_MATRIX)]),)
    )
    special = np.array([[1.5, -0.5, 0.25], [1.5, 3.0, 0.25], [4.0, -0.5, 0.25], [-2.0, -0.5, 0.25]])
    points = np.concatenate([rng.uniform(-4, 4, (30, 3)), special])
    result = closest_points(points, surfaces)
    for distance, point in zip(result.distance, points, strict=True):
        reference = hyperboloid_reference(point, 1.5, 2.5, two_sheets)
        assert abs(mpmath.mpf(float(distance)) - reference) <= 16 * np.spacing(4.0)
    local = np.linalg.solve(CYLINDER_MATRIX, np.c_[result.point, np.ones(len(points))].T)
    level = (local[0] ** 2 + local[1] ** 2) / 0.75**2 - local[2] ** 2 / 1.25**2
    assert np.allclose(level, -1.0 if two_sheets else 1.0, atol=1e-13)
    assert np.allclose(np.linalg.norm(result.normal, axis=1), 1.0) and not result.inside.any()
