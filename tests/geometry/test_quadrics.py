# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quadric surfaces: constructors, transforms, ray intersection against an mpmath
reference, the special cases (linear case, clipping, apex, rays on the surface),
hypothesis properties, tessellation and bad input."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from addon.geometry import (
    DegenerateGeometryError,
    NonFiniteInputError,
    Quadric,
    RayHits,
    canonical_quadric,
    cone,
    cylinder,
    ellipsoid,
    hyperboloid_one_sheet,
    hyperboloid_two_sheets,
    intersect_rays_quadrics,
    intersect_rays_spheres,
    paraboloid,
    sphere,
    tessellate_quadric,
    transform_quadric,
)
from addon.geometry import quadrics as quadrics_module

# Every test here runs on the numpy and on the native backend (tests/geometry/conftest.py).
pytestmark = pytest.mark.usefixtures("each_backend")

EPS = np.finfo(np.float64).eps
SHAPES = quadrics_module.SHAPES
mpmath.mp.dps = 50


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def rotation(axis, angle):
    """A 4×4 rotation about ``axis`` (Rodrigues), hand-written, not from the module."""
    x, y, z = unit(axis)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    matrix = np.eye(4)
    matrix[:3, :3] = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    return matrix


def placement(translation=(0, 0, 0), scale=(1, 1, 1), axis=(1, 0, 0), angle=0.0):
    """T · R · S as a 4×4 matrix."""
    matrix = rotation(axis, angle) @ np.diag([*scale, 1.0])
    matrix[:3, 3] = translation
    return matrix


# --- independent reference: the quadratic in the local frame at 50 digits ------------


def reference_roots(quadric, origin, direction):
    """``(a, β, c, Δ, real roots ascending)`` of the ray against ``quadric``, in mpmath.

    The local frame comes from the exact inverse of the float ``to_world`` matrix, so
    the reference solves exactly the problem the kernel was given.
    """
    inverse = mpmath.matrix([[mpmath.mpf(float(v)) for v in row] for row in quadric.to_world]) ** -1
    form = mpmath.matrix([[mpmath.mpf(float(v)) for v in row] for row in quadric.form])
    o = inverse * mpmath.matrix([*(mpmath.mpf(float(v)) for v in origin), 1])
    d = inverse * mpmath.matrix([*(mpmath.mpf(float(v)) for v in direction), 0])
    a = (d.T * form * d)[0]
    beta = (o.T * form * d)[0]
    c = (o.T * form * o)[0]
    delta = beta * beta - a * c
    if a == 0:
        roots = () if beta == 0 else (-c / (2 * beta),)
    elif delta < 0:
        roots = ()
    else:
        root = mpmath.sqrt(delta)
        roots = tuple(sorted(((-beta - root) / a, (-beta + root) / a)))
    return a, beta, c, delta, roots, o, d


def reference_nearest(quadric, origin, direction, t_min=0.0, t_max=math.inf, margin=0.0):
    """The nearest valid root, or None; ``margin`` > 0 rejects ambiguous cases via assume."""
    a, beta, c, delta, roots, o, d = reference_roots(quadric, origin, direction)
    if margin:
        size = abs(beta) ** 2 + abs(a * c)
        assume(size == 0 or abs(delta) > margin * size)  # not within rounding of tangency
        if quadric.shape == "CONE":
            # The apex is singular (a double root at t = 0 whatever the direction): from
            # within the rounding of the kernel's float local frame of it, that rounding
            # decides between a tangent miss and a hit.
            apex = max(abs(float(v)) for v in o[:3])
            assume(apex > margin * (1.0 + float(np.abs(origin).max())))
    valid = []
    for t in roots:
        z = o[2] + t * d[2]
        if margin:
            assume(min(abs(t - t_min), abs(t - t_max)) > margin * (1 + abs(t)))
            if quadric.z_range is not None:
                assume(min(abs(z - bound) for bound in quadric.z_range) > margin * (1 + abs(z)))
        inside = quadric.z_range is None or quadric.z_range[0] <= z <= quadric.z_range[1]
        if t_min <= t <= t_max and inside:
            valid.append(t)
    return min(valid) if valid else None


def local_size(quadric, origin, direction, t):
    """``max(|o_local|, |t d_local|, 1)``: the scale of the rounding in the local frame."""
    local_o = quadric.to_local(np.asarray(origin, dtype=np.float64))
    local_d = np.asarray(direction, dtype=np.float64) @ quadric.from_world[:3, :3].T
    return max(np.abs(local_o).max(), abs(t) * np.abs(local_d).max(), 1.0)


def root_error_bound(quadric, origin, direction, t):
    """First-order bound on the error of a root ``t`` from coefficient rounding.

    Each coefficient is perturbed by ``k ε`` times the sum of the absolute values of its
    terms (coordinates included, which absorbs the rounding of the frame change); a root
    moves by ``(δa t² + 2 δβ |t| + δc) / |p'(t)|`` with ``|p'(t)| = 2 √Δ``.
    """
    *_coefficients, delta, _roots, o, d = reference_roots(quadric, origin, direction)
    form = np.abs(quadric.form)
    abs_o = np.abs(np.array([float(v) for v in o]))
    abs_d = np.abs(np.array([float(v) for v in d]))
    big_a = abs_d @ form @ abs_d
    big_b = abs_d @ form @ abs_o
    big_c = abs_o @ form @ abs_o
    t = abs(float(t))
    slope = 2 * math.sqrt(max(float(delta), 0.0))
    perturbation = 64 * EPS * (big_a * t * t + 2 * big_b * t + big_c)
    if slope == 0.0:
        return math.inf
    return perturbation / slope + 64 * EPS * t


# --- constructors and transforms -----------------------------------------------------

ON_SURFACE = {
    "sphere": (sphere(2.0), [(2, 0, 0), (0, -2, 0), (0, 0, 2), (1, 1, math.sqrt(2))]),
    "ellipsoid": (ellipsoid(1, 2, 3), [(1, 0, 0), (0, 2, 0), (0, 0, -3)]),
    "cylinder": (cylinder(1.5), [(1.5, 0, 7), (0, -1.5, -3)]),
    "cone": (cone(0.5), [(0, 0, 0), (0.5, 0, 1), (0, 1, -2)]),
    "paraboloid": (paraboloid(2, 3), [(0, 0, 0), (2, 0, 1), (0, 3, 1), (4, 0, 4)]),
    "hyperboloid 1": (hyperboloid_one_sheet(1, 2, 3), [(1, 0, 0), (0, 2, 0), (math.sqrt(2), 0, 3)]),
    "hyperboloid 2": (
        hyperboloid_two_sheets(1, 2, 3),
        [(0, 0, 3), (0, 0, -3), (1, 0, 3 * math.sqrt(2))],
    ),
}
INSIDE = {
    "sphere": (1, 0, 0),
    "ellipsoid": (0, 1.9, 0),
    "cylinder": (0, 0, 100),
    "cone": (0, 0, 1),
    "paraboloid": (0, 0, 1),
    "hyperboloid 1": (0, 0, 5),
    "hyperboloid 2": (0, 0, 5),
}


@pytest.mark.parametrize("name", list(ON_SURFACE))
def test_canonical_equations_hand_derived_points(name):
    quadric, points = ON_SURFACE[name]
    np.testing.assert_allclose(quadric.evaluate(np.array(points, dtype=float)), 0.0, atol=1e-15)
    # f < 0 inside, so the gradient (the normal) points outward.
    assert quadric.evaluate(np.array(INSIDE[name], dtype=float)) < 0
    np.testing.assert_array_equal(quadric.form, quadric.form.T)


def test_canonical_quadric_dispatch_matches_named_constructors():
    pairs = [
        ("SPHERE", (2, 9, 9), sphere(2)),
        ("ELLIPSOID", (1, 2, 3), ellipsoid(1, 2, 3)),
        ("CYLINDER", (2, 9, 9), cylinder(2)),
        ("CONE", (0.5, 9, 9), cone(0.5)),
        ("PARABOLOID", (1, 2, 9), paraboloid(1, 2)),
        ("HYPERBOLOID_ONE_SHEET", (1, 2, 3), hyperboloid_one_sheet(1, 2, 3)),
        ("HYPERBOLOID_TWO_SHEETS", (1, 2, 3), hyperboloid_two_sheets(1, 2, 3)),
    ]
    assert [p[0] for p in pairs] == list(SHAPES)
    for shape, axes, expected in pairs:
        built = canonical_quadric(shape, axes)
        np.testing.assert_array_equal(built.form, expected.form)
        assert built.shape == shape
    with pytest.raises(ValueError):
        canonical_quadric("TORUS", (1, 1, 1))


def test_transform_maps_surface_points_to_surface_points():
    matrix = placement((1, -2, 3), (2, 0.5, 1.5), (1, 2, 3), 0.7)
    quadric, points = ON_SURFACE["hyperboloid 1"]
    world = transform_quadric(quadric.form, matrix)
    moved = np.column_stack([np.array(points, float), np.ones(len(points))]) @ matrix.T
    values = np.einsum("ni,ij,nj->n", moved, world, moved)
    np.testing.assert_allclose(values, 0.0, atol=1e-13)
    placed = quadric.transformed(matrix)
    np.testing.assert_allclose(placed.world_form, world, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(placed.evaluate(moved[:, :3]), 0.0, atol=1e-13)
    # A translated unit sphere's world matrix is (x - C)·(x - C) - 1 written out.
    shifted = transform_quadric(sphere(1).form, placement((1, 2, 3)))
    expected = np.array([[1, 0, 0, -1], [0, 1, 0, -2], [0, 0, 1, -3], [-1, -2, -3, 13.0]])
    np.testing.assert_allclose(shifted, expected, atol=1e-15)


# --- exact hand-derived hits ----------------------------------------------------------


def test_sphere_front_hit_and_outward_normal():
    hits = intersect_rays_quadrics([0, 0, -5], [0, 0, 1], sphere(2.0))
    assert isinstance(hits, RayHits)
    assert hits.t == 3.0 and hits.index == 0 and bool(hits.hit)
    np.testing.assert_array_equal(hits.point, [0, 0, -2])
    np.testing.assert_array_equal(hits.normal, [0, 0, -1])


def test_each_shape_hand_derived_hit():
    # Rays along -x from x = 10 at a fixed height: the hit is the surface's x at that height.
    cases = [
        (ellipsoid(3, 2, 1), (0, 0, 0), 7.0, (1, 0, 0)),
        (cylinder(2), (0, 0, 40), 8.0, (1, 0, 0)),
        (cone(0.5), (0, 0, 4), 8.0, unit([1, 0, -0.5])),  # x = 0.5 · 4
        (paraboloid(2), (0, 0, 4), 6.0, unit([2, 0, -1])),  # x = 2 √4; ∇ = (2x/4, 0, -1)
        (hyperboloid_one_sheet(1, 1, 1), (0, 0, math.sqrt(8)), 7.0, unit([3, 0, -math.sqrt(8)])),
        (hyperboloid_two_sheets(1, 1, 1), (0, 0, math.sqrt(10)), 7.0, unit([3, 0, -math.sqrt(10)])),
    ]
    for quadric, base, t, normal in cases:
        hits = intersect_rays_quadrics(np.add(base, [10, 0, 0]), [-1, 0, 0], quadric)
        assert hits.t == pytest.approx(t, rel=4 * EPS), quadric.shape
        np.testing.assert_allclose(hits.normal, normal, atol=4 * EPS)


def test_non_unit_direction_and_placement_preserve_t():
    quadric = ellipsoid(3, 2, 1)
    origin, direction = np.array([10.0, 0.5, 0.2]), np.array([-2.0, 0.0, 0.0])
    base = intersect_rays_quadrics(origin, direction, quadric)
    matrix = placement((5, -3, 2), (0.5, 2, 3), (1, 1, 0), 1.1)
    moved = intersect_rays_quadrics(
        origin @ matrix[:3, :3].T + matrix[:3, 3],
        direction @ matrix[:3, :3].T,
        quadric.transformed(matrix),
    )
    assert moved.t == pytest.approx(base.t, rel=1e-14)
    np.testing.assert_allclose(
        moved.point, base.point @ matrix[:3, :3].T + matrix[:3, 3], atol=1e-13
    )
    # The normal transforms with the inverse transpose.
    expected = unit(np.linalg.inv(matrix[:3, :3]).T @ base.normal)
    np.testing.assert_allclose(moved.normal, expected, atol=1e-14)


def test_nearest_of_many_quadrics_and_lowest_index_on_ties():
    shapes = [
        sphere(1).transformed(placement((0, 0, 10))),
        cylinder(1, (-1, 1)).transformed(placement((0, 0, 5), axis=(1, 0, 0), angle=math.pi / 2)),
        sphere(1).transformed(placement((0, 0, 5))),
        cone(1, (0, 2)).transformed(placement((0, 0, 9))),
    ]
    hits = intersect_rays_quadrics([0, 0, 0], [0, 0, 1], shapes)
    assert hits.t == pytest.approx(4.0, rel=4 * EPS) and hits.index == 1
    hits = intersect_rays_quadrics([0, 0, 0], [0, 0, 1], shapes[2:] + shapes[:2])
    assert hits.index == 0  # sphere and cylinder touch at t = 4: the lower index wins


def test_t_range_is_inclusive_and_per_ray():
    quadric = sphere(1).transformed(placement((0, 0, 5)))
    origin, direction = [0, 0, 0], [0, 0, 1]
    assert intersect_rays_quadrics(origin, direction, quadric, t_min=4.0).t == 4.0
    assert intersect_rays_quadrics(origin, direction, quadric, t_max=4.0).t == 4.0
    assert intersect_rays_quadrics(origin, direction, quadric, t_min=4.5).t == 6.0
    assert not intersect_rays_quadrics(origin, direction, quadric, t_max=3.9).hit
    hits = intersect_rays_quadrics(
        origin, [[0, 0, 1]] * 3, quadric, t_min=[0, 5, -np.inf], t_max=[np.inf, 7, 3]
    )
    np.testing.assert_array_equal(hits.t, [4.0, 6.0, np.inf])
    assert intersect_rays_quadrics(origin, [0, 0, -1], quadric, t_min=-np.inf).t == -6.0


def test_no_quadrics_and_no_rays():
    hits = intersect_rays_quadrics(np.zeros((3, 3)), [0, 0, 1], [])
    assert not hits.hit.any() and hits.t.shape == (3,)
    hits = intersect_rays_quadrics(np.zeros((0, 3)), np.ones((0, 3)), sphere(1))
    assert hits.t.shape == (0,)


# --- the special cases ------------------------------------------------------------------


def test_ray_parallel_to_cone_generator_is_the_linear_case():
    # (0, -5, -4) + t (0, 1, 1) on y² = z²: (t-5)² = (t-4)² → t = 4.5; a = 0 exactly.
    hits = intersect_rays_quadrics([0, -5, -4], [0, 1, 1], cone(1))
    assert hits.t == 4.5
    np.testing.assert_array_equal(hits.point, [0, -0.5, 0.5])
    np.testing.assert_allclose(hits.normal, unit([0, -1, -1]), atol=EPS)
    # In a rotated, scaled frame a is only zero up to rounding; the result is the same.
    matrix = placement((1, 2, 3), (2, 2, 4), (0.3, 1, 0.2), 0.9)
    origin = np.array([0, -5, -4.0]) @ matrix[:3, :3].T + matrix[:3, 3]
    direction = np.array([0, 1, 1.0]) @ matrix[:3, :3].T
    hits = intersect_rays_quadrics(origin, direction, cone(1).transformed(matrix))
    assert hits.t == pytest.approx(4.5, rel=1e-13)


def test_ray_parallel_to_cylinder_axis():
    assert not intersect_rays_quadrics([0.5, 0, 0], [0, 0, 1], cylinder(1)).hit  # inside
    assert not intersect_rays_quadrics([3, 0, 0], [0, 0, -1], cylinder(1)).hit  # outside
    # Along a ruling: the ray lies in the surface, a documented miss.
    assert not intersect_rays_quadrics([1, 0, 0], [0, 0, 1], cylinder(1)).hit
    # Nearly parallel is not parallel: a = 1e-18 is exact here, and the far hit is found.
    hits = intersect_rays_quadrics([0, 0, 0], [1e-9, 0, 1], cylinder(1))
    assert hits.t == pytest.approx(1e9, rel=1e-15)


def test_clipping_rejects_the_near_root_and_takes_the_far_one():
    clipped = cylinder(1, (0, 1))
    # Horizontal: both roots inside the range, the near one wins.
    assert intersect_rays_quadrics([-5, 0, 0.5], [1, 0, 0], clipped).t == 4.0
    # Descending: the near root (x = -1, z = 1.5) is clipped away, the far one (x = 1) is not.
    hits = intersect_rays_quadrics([-5, 0, 3.5], [1, 0, -0.5], clipped)
    assert hits.t == 6.0
    np.testing.assert_allclose(hits.point, [1, 0, 0.5])
    np.testing.assert_allclose(hits.normal, [1, 0, 0])
    # Both roots clipped: a miss. The clip range is in the local frame.
    assert not intersect_rays_quadrics([-5, 0, 5], [1, 0, 0], clipped).hit
    raised = clipped.transformed(placement((0, 0, 10)))
    assert intersect_rays_quadrics([-5, 0, 10.5], [1, 0, 0], raised).t == 4.0


def test_clipped_closed_shape_and_half_cone():
    cap = sphere(1, (0, 2))  # the upper hemisphere
    band = sphere(1, (0.5, 2))
    assert not intersect_rays_quadrics([-5, 0, 0.25], [1, 0, 0], band).hit
    assert intersect_rays_quadrics([-5, 0, 0.75], [1, 0, 0], band).t == pytest.approx(
        5 - math.sqrt(1 - 0.75**2), rel=4 * EPS
    )
    hits = intersect_rays_quadrics([0, 0, -5], [0, 0, 1], cap)
    assert hits.t == 6.0  # through the open bottom to the top
    upper = cone(1, (0, 10))
    # A horizontal ray at z = -2 would hit the lower nappe, which is clipped away.
    assert not intersect_rays_quadrics([-5, 0, -2], [1, 0, 0], upper).hit
    assert intersect_rays_quadrics([-5, 0, 2], [1, 0, 0], upper).t == 3.0


def test_cone_apex():
    # Along the axis the ray touches the double cone only at its apex.
    hits = intersect_rays_quadrics([0, 0, 5], [0, 0, -1], cone(1))
    assert hits.t == 5.0
    np.testing.assert_array_equal(hits.point, [0, 0, 0])
    np.testing.assert_array_equal(hits.normal, [0, 0, 1])  # gradient 0: faces the ray
    # Crossing through the apex from outside: a double root at the apex.
    hits = intersect_rays_quadrics([-5, 0, 1], [1, 0, -0.2], cone(1))
    assert hits.t == pytest.approx(5.0, abs=1e-7)
    np.testing.assert_allclose(hits.normal, -unit([1, 0, -0.2]), atol=1e-12)


def test_rays_starting_on_the_surface():
    quadric = ellipsoid(2, 1, 1)
    origin, inward = np.array([2.0, 0, 0]), np.array([-1.0, 0, 0])
    assert intersect_rays_quadrics(origin, inward, quadric).t == 0.0
    hits = intersect_rays_quadrics(origin, inward, quadric, t_min=1e-9)
    assert hits.t == 4.0
    np.testing.assert_array_equal(hits.normal, [-1, 0, 0])
    assert not intersect_rays_quadrics(origin, -inward, quadric, t_min=1e-9).hit
    # On a cone's surface, leaving along a non-generator direction into the inside.
    on_cone = np.array([1.0, 0, 1])
    hits = intersect_rays_quadrics(on_cone, [-1, 0, 0], cone(1), t_min=1e-9)
    assert hits.t == 2.0


@pytest.mark.parametrize("distance", [1e3, 1e6, 1e9])
def test_far_origin_keeps_the_chord(distance):
    # A unit sphere seen from far away: β² - a c would lose the chord to cancellation.
    origin = np.array([distance, 0.5, 0.25])
    hits = intersect_rays_quadrics(origin, [-1, 0, 0], sphere(1))
    assert hits.t == pytest.approx(distance - math.sqrt(1 - 0.3125), abs=4 * EPS * distance)
    beta, c = -distance, distance**2 + 0.3125 - 1
    textbook_chord = math.sqrt(max(beta * beta - c, 0.0))
    if distance >= 1e9:
        assert abs(textbook_chord - math.sqrt(0.6875)) > 0.1  # the naive form really fails


def test_sphere_quadrics_agree_with_the_sphere_kernel():
    rng = np.random.default_rng(3)
    centers = rng.normal(size=(6, 3)) * 3
    origins = rng.normal(size=(300, 3)) * 6
    directions = centers[np.arange(300) % 6] + rng.normal(size=(300, 3)) - origins
    radii = rng.uniform(0.3, 2.0, size=6)
    quadrics = [sphere(r).transformed(placement(c)) for c, r in zip(centers, radii, strict=True)]
    ours = intersect_rays_quadrics(origins, directions, quadrics)
    theirs = intersect_rays_spheres(origins, directions, centers, radii)
    assert ours.hit.sum() > 150
    np.testing.assert_array_equal(ours.index, theirs.index)
    hit = theirs.hit
    np.testing.assert_allclose(ours.t[hit], theirs.t[hit], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ours.point[hit], theirs.point[hit], atol=1e-11)
    np.testing.assert_allclose(ours.normal[hit], theirs.normal[hit], atol=1e-11)


def test_chunked_kernel_is_bit_identical(monkeypatch):
    rng = np.random.default_rng(11)
    origins, directions = rng.normal(size=(40, 3)) * 4, rng.normal(size=(40, 3))
    quadrics = [
        canonical_quadric(SHAPES[i % 7], rng.uniform(0.5, 2, 3), (-1, 1.5)).transformed(
            placement(rng.normal(size=3) * 3, rng.uniform(0.5, 2, 3), rng.normal(size=3), i)
        )
        for i in range(23)
    ]
    whole = intersect_rays_quadrics(origins, directions, quadrics)
    assert whole.hit.sum() > 10 and len(set(whole.index[whole.hit])) > 3
    monkeypatch.setattr(quadrics_module, "PAIRS_PER_BLOCK", 7)
    chunked = intersect_rays_quadrics(origins, directions, quadrics)
    for name in ("t", "index", "point", "normal"):
        np.testing.assert_array_equal(getattr(chunked, name), getattr(whole, name))


# --- against the mpmath reference -----------------------------------------------------


def random_quadric(rng, shape, clip):
    axes = rng.uniform(0.3, 3.0, 3)
    # A clip range around the local origin (beyond the vertices of two sheets).
    low_factor = 1.2 if shape == "HYPERBOLOID_TWO_SHEETS" else 0.3
    z_range = (-1, 1) * rng.uniform(low_factor, 3.0, 2) * axes[2] if clip else None
    matrix = placement(
        rng.normal(size=3) * 2, rng.uniform(0.4, 2.5, 3), rng.normal(size=3), rng.uniform(0, 6)
    )
    return canonical_quadric(shape, axes, z_range, matrix)


def rays_at(rng, quadric, count, spread=1.0):
    """Rays from all around aimed at random points near the quadric's origin."""
    origins = rng.normal(size=(count, 3)) * 8
    targets = quadric.to_world[:3, 3] + rng.normal(size=(count, 3)) * spread
    return origins, (targets - origins) * rng.uniform(0.1, 3.0, (count, 1))


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("clip", [False, True])
def test_matches_mpmath_reference(shape, clip):
    rng = np.random.default_rng(SHAPES.index(shape) + 10 * clip)
    quadric = random_quadric(rng, shape, clip)
    origins, directions = rays_at(rng, quadric, 150)
    hits = intersect_rays_quadrics(origins, directions, quadric)
    checked = hit_count = 0
    for i in range(len(origins)):
        a, beta, c, delta, roots, o, d = reference_roots(quadric, origins[i], directions[i])
        if roots and abs(delta) < 1e-8 * (beta**2 + abs(a * c)):
            continue  # within rounding of tangency: either answer is right
        expected = reference_nearest(quadric, origins[i], directions[i])
        near_clip = quadric.z_range is not None and any(
            abs(o[2] + t * d[2] - bound) < 1e-8 for t in roots for bound in quadric.z_range
        )
        if near_clip:
            continue
        checked += 1
        if expected is None:
            assert not hits.hit[i], i
            continue
        hit_count += 1
        assert hits.hit[i], i
        tolerance = root_error_bound(quadric, origins[i], directions[i], expected)
        assert abs(hits.t[i] - float(expected)) <= tolerance, (i, hits.t[i], float(expected))
    assert checked > 120 and hit_count > 20


@pytest.mark.parametrize("shape", SHAPES)
def test_hit_points_satisfy_the_implicit_equation(shape):
    rng = np.random.default_rng(100 + SHAPES.index(shape))
    quadric = random_quadric(rng, shape, clip=False)
    origins, directions = rays_at(rng, quadric, 2000)
    hits = intersect_rays_quadrics(origins, directions, quadric)
    assert hits.hit.sum() > 500
    point = hits.point[hits.hit]
    residual = np.abs(quadric.evaluate(point))
    local = quadric.to_local(point)
    # |f| within rounding of the coordinates: ulps of |p|² |Q| and of |∇f| |p|.
    size = 1 + np.abs(local).max(axis=1) + np.abs(quadric.to_local(origins[hits.hit])).max(axis=1)
    gradient = np.linalg.norm(2 * (local @ quadric.form[:3, :3] + quadric.form[:3, 3]), axis=1)
    bound = 256 * EPS * size * (np.abs(quadric.form).max() * size + gradient)
    assert np.all(residual <= bound)


# --- properties -------------------------------------------------------------------------

coordinate = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vector = st.tuples(coordinate, coordinate, coordinate)
direction_vector = vector.filter(lambda v: math.fsum(x * x for x in v) > 1e-4)
axis_length = st.floats(0.2, 4.0)
scale = st.floats(0.3, 3.0)


@st.composite
def quadric_scenes(draw):
    count = draw(st.integers(1, 3))
    quadrics = []
    for _ in range(count):
        shape = draw(st.sampled_from(SHAPES))
        axes = draw(st.tuples(axis_length, axis_length, axis_length))
        clip = draw(st.one_of(st.none(), st.tuples(st.floats(-4, 0), st.floats(0.1, 4))))
        matrix = placement(
            draw(vector),
            draw(st.tuples(scale, scale, scale)),
            draw(direction_vector),
            draw(st.floats(0, 6.3)),
        )
        quadrics.append(canonical_quadric(shape, axes, clip, matrix))
    rays = draw(st.integers(1, 4))
    origins = np.array(draw(st.lists(vector, min_size=rays, max_size=rays)))
    directions = np.array(draw(st.lists(direction_vector, min_size=rays, max_size=rays)))
    t_min = draw(st.sampled_from([0.0, -np.inf, 0.5]))
    t_max = draw(st.sampled_from([np.inf, 4.0]))
    return quadrics, origins, directions, t_min, t_max


@given(quadric_scenes())
def test_property_hits_on_surface_in_range_unit_gradient_normal(scene):
    quadrics, origins, directions, t_min, t_max = scene
    hits = intersect_rays_quadrics(origins, directions, quadrics, t_min, t_max)
    for i in np.flatnonzero(hits.hit):
        quadric = quadrics[hits.index[i]]
        t, point, normal = hits.t[i], hits.point[i], hits.normal[i]
        assert t_min <= t <= t_max
        np.testing.assert_allclose(point, origins[i] + t * directions[i], rtol=0, atol=0)
        assert abs(np.linalg.norm(normal) - 1) <= 8 * EPS
        local = quadric.to_local(point)
        if quadric.z_range is not None:
            span = 1e-9 * (1 + abs(local[2]))
            assert quadric.z_range[0] - span <= local[2] <= quadric.z_range[1] + span
        gradient = quadric.gradient(point)
        size = local_size(quadric, origins[i], directions[i], t)
        form_size = np.abs(quadric.form).max()
        assert abs(quadric.evaluate(point)) <= 1e-11 * size * (
            form_size * size + np.linalg.norm(gradient)
        )
        if np.linalg.norm(gradient) > 1e-6 * form_size * size:
            assert normal @ unit(gradient) >= 1 - 1e-9


@given(quadric_scenes())
def test_property_nearest_over_quadrics_is_the_minimum_of_each(scene):
    quadrics, origins, directions, t_min, t_max = scene
    together = intersect_rays_quadrics(origins, directions, quadrics, t_min, t_max)
    apart = [intersect_rays_quadrics(origins, directions, q, t_min, t_max) for q in quadrics]
    best = np.min([h.t for h in apart], axis=0)
    np.testing.assert_array_equal(together.t, best)
    for i in np.flatnonzero(together.hit):
        assert apart[together.index[i]].t[i] == together.t[i]
        assert all(h.t[i] > together.t[i] for h in apart[: together.index[i]])


@given(quadric_scenes())
def test_property_matches_reference_nearest_root(scene):
    quadrics, origins, directions, t_min, t_max = scene
    quadric = quadrics[0]
    hits = intersect_rays_quadrics(origins, directions, quadric, t_min, t_max)
    for i in range(len(origins)):
        expected = reference_nearest(quadric, origins[i], directions[i], t_min, t_max, margin=1e-6)
        if expected is None:
            assert not hits.hit[i]
        else:
            assert hits.hit[i]
            size = local_size(quadric, origins[i], directions[i], float(expected))
            assert abs(hits.t[i] - float(expected)) <= 1e-7 * size


@given(quadric_scenes())
def test_property_raising_t_min_past_a_hit_gives_a_later_hit(scene):
    quadrics, origins, directions, _t_min, _t_max = scene
    first = intersect_rays_quadrics(origins, directions, quadrics)
    rows = np.flatnonzero(first.hit)
    assume(len(rows))
    later = intersect_rays_quadrics(
        origins[rows], directions[rows], quadrics, t_min=np.nextafter(first.t[rows], np.inf)
    )
    assert np.all(later.t > first.t[rows])


@given(quadric_scenes())
def test_property_closed_shapes_have_outward_normals(scene):
    quadrics, origins, directions, _t_min, _t_max = scene
    hits = intersect_rays_quadrics(origins, directions, quadrics)
    for i in np.flatnonzero(hits.hit):
        quadric = quadrics[hits.index[i]]
        if quadric.closed:
            centre = quadric.to_world[:3, 3]
            # Outward: moving along the normal leaves the solid (f grows).
            step = 1e-6 * np.linalg.norm(hits.point[i] - centre)
            assert quadric.evaluate(hits.point[i] + step * hits.normal[i]) > quadric.evaluate(
                hits.point[i] - step * hits.normal[i]
            )


# --- tessellation -----------------------------------------------------------------------


@pytest.mark.parametrize("shape", SHAPES)
def test_tessellation_lies_on_the_surface_within_the_range(shape):
    quadric = canonical_quadric(shape, (1.5, 0.75, 2.0), (-2.5, 3.0))
    mesh = tessellate_quadric(quadric, segments=12, rings=6)
    scale = 1 + np.abs(mesh.vertices).max()
    assert np.abs(quadric.evaluate(mesh.vertices)).max() <= 64 * EPS * scale**2
    z = mesh.vertices[:, 2]
    assert z.min() >= -2.5 - 1e-12 and z.max() <= 3.0 + 1e-12
    assert set(np.unique(mesh.sizes)) <= {3, 4}
    assert mesh.starts[-1] + mesh.sizes[-1] == len(mesh.corners)
    assert mesh.corners.max() < len(mesh.vertices) and mesh.edges.max() < len(mesh.vertices)
    # Every polygon has distinct vertices (no collapsed quads at poles or apex).
    for start, size in zip(mesh.starts, mesh.sizes, strict=True):
        face = mesh.corners[start : start + size]
        assert len(set(face)) == size


@pytest.mark.parametrize("shape", SHAPES)
def test_tessellation_faces_point_outward(shape):
    # Each face's winding normal agrees with the gradient (the outward normal) at its centre.
    quadric = canonical_quadric(shape, (1.5, 0.75, 1.0), (-2.5, 3.0))
    mesh = tessellate_quadric(quadric, segments=16, rings=8)
    first = mesh.vertices[mesh.corners[mesh.starts]]
    second = mesh.vertices[mesh.corners[mesh.starts + 1]]
    third = mesh.vertices[mesh.corners[mesh.starts + 2]]
    winding = np.cross(second - first, third - first)
    centre = (first + second + third) / 3
    assert np.all(np.einsum("ij,ij->i", winding, quadric.gradient(centre)) > 0)


def test_tessellation_topology():
    # A full sphere is a closed surface: V - E + F = 2, all edges shared by two faces.
    mesh = tessellate_quadric(sphere(1), segments=16, rings=8)
    assert len(mesh.vertices) == 2 + 7 * 16
    assert len(mesh.vertices) - len(mesh.edges) + len(mesh.sizes) == 2
    np.testing.assert_allclose(mesh.vertices[:, 2].min(), -1) and np.testing.assert_allclose(
        mesh.vertices[:, 2].max(), 1
    )
    # An open cylinder band is an annulus: V - E + F = 0. The cone's two nappes meet at
    # the apex with a pole vertex each.
    band = tessellate_quadric(cylinder(1, (0, 2)), segments=10, rings=4)
    assert (
        len(band.vertices) == 5 * 10 and len(band.vertices) - len(band.edges) + len(band.sizes) == 0
    )
    double = tessellate_quadric(cone(1, (-1, 1)), segments=10, rings=4)
    apex = np.flatnonzero(np.all(double.vertices == 0, axis=1))
    assert len(apex) == 2
    two = tessellate_quadric(hyperboloid_two_sheets(1, 1, 1, (-3, 3)), segments=8, rings=3)
    assert (two.vertices[:, 2] < 0).sum() == (two.vertices[:, 2] > 0).sum() == 1 + 3 * 8


def test_tessellation_bad_input():
    with pytest.raises(DegenerateGeometryError, match="height range"):
        tessellate_quadric(cylinder(1))
    with pytest.raises(DegenerateGeometryError, match="no part of the surface"):
        tessellate_quadric(paraboloid(1, 1, (-2, -1)))
    with pytest.raises(DegenerateGeometryError, match="no part of the surface"):
        tessellate_quadric(hyperboloid_two_sheets(1, 1, 2, (-1, 1)))
    with pytest.raises(DegenerateGeometryError, match="segments"):
        tessellate_quadric(sphere(1), segments=2)
    general = Quadric(np.diag([1.0, 1, 1, -1]), np.eye(4))
    with pytest.raises(DegenerateGeometryError, match="standard"):
        tessellate_quadric(general)


# --- bad input --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("build", "error", "message"),
    [
        (lambda: sphere(0), DegenerateGeometryError, "radius must be positive"),
        (lambda: ellipsoid(1, 0, 1), DegenerateGeometryError, "semi-axis b"),
        (lambda: cylinder(-1), DegenerateGeometryError, "positive"),
        (lambda: cone(np.nan), NonFiniteInputError, "radius"),
        (lambda: hyperboloid_one_sheet(1, 1, np.inf), NonFiniteInputError, "semi-axis c"),
        (lambda: cylinder(1, (1, 1)), DegenerateGeometryError, "height range is empty"),
        (lambda: cone(1, (2, -1)), DegenerateGeometryError, "height range is empty"),
        (lambda: cone(1, (0, np.nan)), NonFiniteInputError, "height range"),
        (
            lambda: sphere(1).transformed(np.diag([1, 0, 1, 1.0])),
            DegenerateGeometryError,
            "not invertible",
        ),
        (
            lambda: sphere(1).transformed(np.diag([1, 1e-14, 1, 1.0])),
            DegenerateGeometryError,
            "not invertible",
        ),
        (lambda: sphere(1).transformed(np.full((4, 4), np.nan)), NonFiniteInputError, "matrix"),
        (lambda: sphere(1).transformed(np.ones((4, 4))), DegenerateGeometryError, "affine"),
        (
            lambda: Quadric(np.diag([0, 0, 0, 1.0]), np.eye(4)),
            DegenerateGeometryError,
            "no surface",
        ),
    ],
)
def test_degenerate_parameters_raise_domain_errors(build, error, message):
    with pytest.raises(error, match=message):
        build()


def test_bad_rays_and_shapes():
    with pytest.raises(DegenerateGeometryError):
        intersect_rays_quadrics([0, 0, 0], [0, 0, 0], sphere(1))
    with pytest.raises(NonFiniteInputError):
        intersect_rays_quadrics([np.nan, 0, 0], [0, 0, 1], sphere(1))
    with pytest.raises(NonFiniteInputError):
        intersect_rays_quadrics([0, 0, 0], [0, 0, 1], sphere(1), t_min=np.nan)
    with pytest.raises(ValueError):
        Quadric(np.arange(16.0).reshape(4, 4), np.eye(4))  # not symmetric
    with pytest.raises(TypeError):
        intersect_rays_quadrics([0, 0, 0], [0, 0, 1], [np.eye(4)])


# --- the surface group of cast_scene and the line's classification ----------------


def test_quadric_line_roots_classify_the_whole_line():
    from addon.geometry.quadrics import quadric_line_roots

    assert quadric_line_roots(sphere(1), [0, 0, -5], [0, 0, 1]) == ("secant", (4.0, 6.0))
    assert quadric_line_roots(sphere(1), [1, 0, -5], [0, 0, 1]) == ("tangent", (5.0,))
    assert quadric_line_roots(sphere(1), [1.5, 0, -5], [0, 0, 1]) == ("miss", ())
    # Negative roots are kept; the linear case has one root; the clip removes roots.
    assert quadric_line_roots(sphere(1), [0, 0, 5], [0, 0, 1]) == ("secant", (-6.0, -4.0))
    assert quadric_line_roots(cone(1), [0, -5, -4], [0, 1, 1]) == ("secant", (4.5,))
    assert quadric_line_roots(cylinder(1, (0, 1)), [-5, 0, 3.5], [1, 0, -0.5]) == (
        "secant",
        (6.0,),
    )
    assert quadric_line_roots(cylinder(1, (0, 1)), [-5, 0, 5], [1, 0, 0]) == ("miss", ())


def test_quadric_group_follows_the_surface_group_protocol():
    from addon.geometry.quadrics import QuadricGroup

    shapes = (sphere(1).transformed(placement((0, 0, 5))), cone(1, (0, 3)))
    group = QuadricGroup(shapes, owner=[7, 9])
    assert group.kind == "quadric" and len(group) == 2
    np.testing.assert_array_equal(group.element, [0, 0])
    origins, directions = np.array([[0, 0, 3.5], [-5, 0, 2]]), np.array([[0, 0, 1.0], [1, 0, 0]])
    hits = group.intersect(origins, directions, np.zeros(2), np.full(2, np.inf))
    np.testing.assert_array_equal(hits.index, [0, 1])
    np.testing.assert_allclose(hits.t, [0.5, 3.0])
    assert group.line_roots(1, origins[1], directions[1]) == ("secant", (3.0, 7.0))
    with pytest.raises(ValueError):
        QuadricGroup(shapes, owner=[1])
