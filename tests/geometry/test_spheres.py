# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Ray / sphere intersection: exact values, an mpmath reference on hard cases, properties."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from addon.geometry import (
    ZERO_LENGTH,
    DegenerateGeometryError,
    NonFiniteInputError,
    RayHits,
    intersect_rays_spheres,
    kernel,
    sphere_roots,
)

# Every test here runs on the numpy and on the native backend (tests/geometry/conftest.py).
pytestmark = pytest.mark.usefixtures("each_backend")

EPS = np.finfo(np.float64).eps
mpmath.mp.dps = 50


# --- independent reference: the textbook quadratic at 50 significant digits ----------


def reference_roots(origin, direction, center, radius):
    """``(Δ/a, roots ascending)`` of the line against the sphere, from the float inputs exactly."""
    o = [mpmath.mpf(float(x)) for x in origin]
    d = [mpmath.mpf(float(x)) for x in direction]
    c = [mpmath.mpf(float(x)) for x in center]
    r = mpmath.mpf(float(radius))
    f = [o[i] - c[i] for i in range(3)]
    a = sum(x * x for x in d)
    b_half = -sum(f[i] * d[i] for i in range(3))
    cc = sum(x * x for x in f) - r * r
    disc = b_half * b_half - a * cc
    if disc < 0:
        return disc / a, ()
    root = mpmath.sqrt(disc)
    return disc / a, ((b_half - root) / a, (b_half + root) / a)


def reference_nearest(origin, direction, center, radius, t_min=0.0, t_max=math.inf):
    _, roots = reference_roots(origin, direction, center, radius)
    inside = [t for t in roots if t_min <= t <= t_max]
    return min(inside) if inside else None


def error_bound(origin, direction, center, radius):
    """Backward-stable error bound of a computed t: a few ulps of |f| plus the grazing term.

    Δ is known to E = 16 ε r (r + |f|); a root moves by at most min(√E, E/√Δ) / |d|.
    """
    f = float(np.linalg.norm(np.subtract(origin, center)))
    a_sqrt = float(np.linalg.norm(direction))
    big_e = 16 * EPS * radius * (radius + f)
    delta, _ = reference_roots(origin, direction, center, radius)
    delta = max(float(delta), 0.0)
    grazing = min(math.sqrt(big_e), big_e / math.sqrt(delta)) if delta > 0 else math.sqrt(big_e)
    return (8 * EPS * f + 2 * grazing) / a_sqrt


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


# --- basic behaviour -----------------------------------------------------------------


def test_single_ray_single_sphere_front_hit():
    hits = intersect_rays_spheres([0, 0, 0], [0, 0, 1], [0, 0, 5], 1.0)
    assert hits.t == 4.0
    assert hits.index == 0
    assert bool(hits.hit)
    np.testing.assert_array_equal(hits.point, [0, 0, 4])
    np.testing.assert_array_equal(hits.normal, [0, 0, -1])


def test_non_unit_direction_measures_t_in_its_units():
    hits = intersect_rays_spheres([0, 0, 0], [0, 0, 4], [0, 0, 5], 1.0)
    assert hits.t == 1.0
    np.testing.assert_array_equal(hits.point, [0, 0, 4])


def test_ray_starting_inside_hits_far_side_with_outward_normal():
    hits = intersect_rays_spheres([0, 0, 5], [1, 0, 0], [0, 0, 5], 2.0)
    assert hits.t == 2.0
    np.testing.assert_array_equal(hits.point, [2, 0, 5])
    np.testing.assert_array_equal(hits.normal, [1, 0, 0])


def test_sphere_behind_the_ray_is_missed():
    hits = intersect_rays_spheres([0, 0, 0], [0, 0, -1], [0, 0, 5], 1.0)
    assert hits.t == math.inf
    assert hits.index == -1
    assert not hits.hit
    assert np.all(np.isnan(hits.point)) and np.all(np.isnan(hits.normal))


def test_nearest_of_many_spheres_and_lowest_index_on_ties():
    centers = [[0, 0, 10], [0, 0, 5], [0, 0, 5], [3, 0, 2]]
    hits = intersect_rays_spheres([0, 0, 0], [0, 0, 1], centers, [1, 1, 1, 1])
    assert hits.t == 4.0 and hits.index == 1


def test_many_rays_one_sphere_shapes_and_values():
    directions = [[0, 0, 1], [0, 0, -1], [0, 1, 0], [0, 0.6, 0.8]]
    hits = intersect_rays_spheres([0, 0, 0], directions, [0, 0, 5], 3.0)
    assert isinstance(hits, RayHits)
    assert hits.t.shape == (4,) and hits.index.dtype == np.int64
    assert hits.point.shape == (4, 3) and hits.normal.shape == (4, 3)
    np.testing.assert_array_equal(hits.hit, [True, False, False, True])
    assert hits.t[0] == 2.0
    # d = (0, .6, .8): (0.6 t)² + (0.8 t - 5)² = 9 → t² - 8 t + 16 = 0, tangent at t = 4.
    assert hits.t[3] == pytest.approx(4.0, abs=1e-7)


def test_t_min_and_t_max_are_inclusive_and_per_ray():
    origin, direction, center = [0, 0, 0], [0, 0, 1], [0, 0, 5]
    assert intersect_rays_spheres(origin, direction, center, 1, t_min=4.0).t == 4.0
    assert intersect_rays_spheres(origin, direction, center, 1, t_max=4.0).t == 4.0
    assert intersect_rays_spheres(origin, direction, center, 1, t_min=4.5).t == 6.0
    assert not intersect_rays_spheres(origin, direction, center, 1, t_max=3.9).hit
    assert not intersect_rays_spheres(origin, direction, center, 1, t_min=6.5).hit
    hits = intersect_rays_spheres(
        [0, 0, 0], [[0, 0, 1]] * 3, center, 1, t_min=[0, 5, -np.inf], t_max=[np.inf, 7, 3]
    )
    np.testing.assert_array_equal(hits.t, [4.0, 6.0, np.inf])
    # An empty interval hits nothing.
    assert not intersect_rays_spheres(origin, direction, center, 1, t_min=5, t_max=4).hit


def test_negative_t_min_finds_spheres_behind():
    hits = intersect_rays_spheres([0, 0, 0], [0, 0, -1], [0, 0, 5], 1.0, t_min=-np.inf)
    assert hits.t == -6.0


def test_no_spheres_or_no_rays():
    hits = intersect_rays_spheres(np.zeros((3, 3)), [0, 0, 1], np.zeros((0, 3)), np.zeros(0))
    assert not hits.hit.any() and hits.t.shape == (3,)
    hits = intersect_rays_spheres(np.zeros((0, 3)), np.zeros((0, 3)) + 1, [0, 0, 5], 1.0)
    assert hits.t.shape == (0,)


def test_chunked_kernel_is_bit_identical(monkeypatch):
    rng = np.random.default_rng(7)
    origins = rng.normal(size=(50, 3)) * 3
    directions = rng.normal(size=(50, 3))
    centers = rng.normal(size=(40, 3)) * 5
    radii = rng.uniform(0.2, 2.0, size=40)
    whole = intersect_rays_spheres(origins, directions, centers, radii)
    assert whole.hit.sum() > 10
    monkeypatch.setattr(kernel, "PAIRS_PER_BLOCK", 7)
    chunked = intersect_rays_spheres(origins, directions, centers, radii)
    for name in ("t", "index", "point", "normal"):
        np.testing.assert_array_equal(getattr(chunked, name), getattr(whole, name))


# --- bad input -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("arguments", "error"),
    [
        (([0, 0, 0], [0, 0, 0], [0, 0, 5], 1.0), DegenerateGeometryError),
        (([0, 0, 0], [0, 0, 1], [0, 0, 5], 0.0), DegenerateGeometryError),
        (([0, 0, 0], [0, 0, 1], [[0, 0, 5], [0, 0, 9]], [1.0, -2.0]), DegenerateGeometryError),
        (([np.nan, 0, 0], [0, 0, 1], [0, 0, 5], 1.0), NonFiniteInputError),
        (([0, 0, 0], [0, np.inf, 1], [0, 0, 5], 1.0), NonFiniteInputError),
        (([0, 0, 0], [0, 0, 1], [0, 0, np.inf], 1.0), NonFiniteInputError),
        (([0, 0, 0], [0, 0, 1], [0, 0, 5], np.nan), NonFiniteInputError),
    ],
)
def test_bad_input_raises_domain_errors(arguments, error):
    with pytest.raises(error):
        intersect_rays_spheres(*arguments)
    with pytest.raises(error):
        sphere_roots(*arguments)


def test_bad_interval_and_shapes():
    with pytest.raises(NonFiniteInputError):
        intersect_rays_spheres([0, 0, 0], [0, 0, 1], [0, 0, 5], 1, t_min=np.nan)
    with pytest.raises(ValueError):
        intersect_rays_spheres(np.zeros((2, 3)), np.ones((3, 3)), [0, 0, 5], 1)
    with pytest.raises(ValueError):
        intersect_rays_spheres([0, 0, 0], [0, 0, 1], np.zeros((2, 3)), [1, 2, 3])
    with pytest.raises(ValueError):
        intersect_rays_spheres([0, 0, 0], [0, 0, 1, 0], [0, 0, 5], 1)


def test_directions_of_zero_length_by_the_rule_or_whose_square_overflows():
    """A direction no longer than ZERO_LENGTH is zero (so its square never underflows)."""
    for short in ([1e-170, 0, 0], [0, 0, -ZERO_LENGTH], [6e-7, 0, 3e-7]):
        with pytest.raises(DegenerateGeometryError, match=r"zero length \(1e-06 or less\)"):
            intersect_rays_spheres([0, 0, 0], short, [5, 0, 0], 1.0)
    longer = np.nextafter(ZERO_LENGTH, 1.0)
    t = intersect_rays_spheres([0, 0, 0], [longer, 0, 0], [5, 0, 0], 1.0).t
    assert t == pytest.approx(4.0 / longer, rel=1e-15)
    with pytest.raises(NonFiniteInputError, match="beyond 1e75"):
        intersect_rays_spheres([0, 0, 0], [1e200, 0, 0], [5, 0, 0], 1.0)
    assert intersect_rays_spheres([0, 0, 0], [2.0**249, 0, 0], [5, 0, 0], 1.0).t == 4 / 2.0**249


def test_zero_radius_message_names_the_sphere():
    with pytest.raises(DegenerateGeometryError, match="sphere 1 has radius 0"):
        intersect_rays_spheres([0, 0, 0], [0, 0, 1], [[0, 0, 5], [0, 0, 9]], [1.0, 0.0])


# --- the line's classification --------------------------------------------------------


def test_sphere_roots_secant_tangent_miss():
    assert sphere_roots([0, 0, 0], [0, 0, 1], [0, 0, 5], 1) == ("secant", (4.0, 6.0))
    assert sphere_roots([1, 0, 0], [0, 0, 1], [0, 0, 5], 1) == ("tangent", (5.0,))
    assert sphere_roots([1.5, 0, 0], [0, 0, 1], [0, 0, 5], 1) == ("miss", ())


def test_sphere_roots_keeps_roots_behind_and_uses_direction_units():
    result = sphere_roots([0, 0, 10], [0, 0, 2], [0, 0, 5], 1)
    assert result.kind == "secant"
    assert result.t == (-3.0, -2.0)


def test_sphere_roots_tangent_within_rounding_of_an_irrational_tangent():
    # The line x = 1/√2·(1, 1, 0)-offset touches the unit sphere exactly in real numbers;
    # in floats it is a few ulps off, which the documented tolerance absorbs.
    offset = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
    result = sphere_roots(offset - [0, 0, 3], [0, 0, 1], [0, 0, 0], 1.0)
    assert result.kind == "tangent"
    assert result.t[0] == pytest.approx(3.0, rel=1e-15)
    # 1e-7 further out is a clear miss, 1e-7 inside a clear secant.
    assert sphere_roots(offset * (1 + 1e-7) - [0, 0, 3], [0, 0, 1], [0, 0, 0], 1).kind == "miss"
    assert sphere_roots(offset * (1 - 1e-7) - [0, 0, 3], [0, 0, 1], [0, 0, 0], 1).kind == "secant"


# --- hard cases against the mpmath reference -----------------------------------------


def assert_matches_reference(origin, direction, center, radius, rel=None):
    hits = intersect_rays_spheres(origin, direction, center, radius)
    expected = reference_nearest(origin, direction, center, radius)
    assert expected is not None and bool(hits.hit)
    if rel is None:
        tolerance = error_bound(origin, direction, center, radius)
    else:
        tolerance = rel * float(abs(expected))
    assert abs(float(hits.t) - float(expected)) <= tolerance, (float(hits.t), float(expected))
    return hits, expected


@pytest.mark.parametrize("distance", [1e3, 1e6, 1e9, 1e11])
@pytest.mark.parametrize("offset", [0.0, 0.5, 0.99])
def test_small_far_sphere(distance, offset):
    # A unit sphere far away in a generic direction, the ray aimed `offset` radii beside
    # its centre from an origin with non-trivial coordinates.
    origin = np.array([0.3, -0.7, 0.11])
    axis = unit([0.48, 0.6, -0.64])
    side = unit(np.cross(axis, [0.0, 0.0, 1.0]))
    center = origin + distance * axis
    target = center + offset * side
    direction = target - origin
    hits, expected = assert_matches_reference(origin, direction, center, 1.0)
    # The hit point is right relative to the sphere's own size, not only to the distance.
    exact_point = [
        mpmath.mpf(float(o)) + expected * mpmath.mpf(float(d))
        for o, d in zip(origin, direction, strict=True)
    ]
    point_error = max(abs(float(p - q)) for p, q in zip(hits.point, exact_point, strict=True))
    assert point_error <= 64 * EPS * distance


def test_small_far_sphere_defeats_the_textbook_formula():
    # Shows the case above is hard: the textbook discriminant b² - 4ac loses r entirely.
    origin = np.array([0.3, -0.7, 0.11])
    direction = unit([0.48, 0.6, -0.64])
    center = origin + 1e9 * direction + [0.5, 0.0, 0.0]
    f = origin - center
    b = 2 * direction @ f
    c = f @ f - 1.0
    textbook_discriminant = b * b - 4 * (direction @ direction) * c
    assert reference_roots(origin, direction, center, 1.0)[1]  # really a secant
    assert textbook_discriminant <= 0  # and the textbook formula calls it a miss
    assert intersect_rays_spheres(origin, direction, center, 1.0).hit


@pytest.mark.parametrize("radius", [1e3, 1e6, 1e9])
@pytest.mark.parametrize("gap", [1e-6, 1e-3, 1.0])
@pytest.mark.parametrize("inside", [False, True])
def test_hit_close_to_the_origin_on_a_huge_sphere(radius, gap, inside):
    # The near root is computed to a few ulps of itself, not to ulps of the radius.
    center = np.array([123.25, -77.5, 41.0]) * (radius / 1000)
    outward = unit([0.36, -0.48, 0.8])
    depth = -gap if inside else gap
    origin = center + (radius + depth) * outward
    direction = unit(outward * (1 if inside else -1) + [0.2, 0.1, -0.3])
    _, expected = assert_matches_reference(origin, direction, center, radius, rel=16 * EPS)
    assert float(expected) < 10 * gap  # it really is the hit close to the origin


def test_near_hit_defeats_the_textbook_formula():
    radius, gap = 1e6, 1e-3
    center = np.array([123.25, -77.5, 41.0]) * 1e3
    outward = unit([0.36, -0.48, 0.8])
    origin = center + (radius + gap) * outward
    direction = -outward
    f = origin - center
    a, b, c = direction @ direction, 2 * direction @ f, f @ f - radius * radius
    textbook = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    expected = float(reference_nearest(origin, direction, center, radius))
    assert abs(textbook - expected) > 1e3 * 16 * EPS * expected
    assert float(intersect_rays_spheres(origin, direction, center, radius).t) == pytest.approx(
        expected, rel=16 * EPS
    )


@pytest.mark.parametrize("closeness", [1e-3, 1e-6, 1e-9, 1e-12])
@pytest.mark.parametrize("distance", [3.0, 1e4])
def test_grazing_rays(closeness, distance):
    radius = 2.5
    center = np.array([1.0, 2.0, -3.0])
    axis = unit([0.2, -0.9, 0.4])
    side = unit(np.cross(axis, [1.0, 0.0, 0.0]))
    origin = center - distance * axis + radius * (1 - closeness) * side
    assert_matches_reference(origin, axis * 3.0, center, radius)


def test_grazing_just_outside_misses():
    center, radius = np.zeros(3), 1.0
    side = unit([1.0, 1.0, 0.0])
    origin = side * (1 + 1e-9) - [0, 0, 5]
    assert reference_roots(origin, [0, 0, 1], center, radius)[1] == ()
    assert not intersect_rays_spheres(origin, [0, 0, 1], center, radius).hit
    assert sphere_roots(origin, [0, 0, 1], center, radius).kind == "miss"


@pytest.mark.parametrize("seed", range(8))
def test_sphere_roots_match_reference(seed):
    rng = np.random.default_rng(seed)
    origin, direction = rng.normal(size=3) * 10, rng.normal(size=3)
    center, radius = rng.normal(size=3) * 2, float(rng.uniform(5, 15))
    result = sphere_roots(origin, direction, center, radius)
    _, roots = reference_roots(origin, direction, center, radius)
    assert result.kind == ("secant" if roots else "miss")
    bound = error_bound(origin, direction, center, radius)
    for got, want in zip(result.t, roots, strict=True):
        assert abs(got - float(want)) <= bound


# --- properties ----------------------------------------------------------------------

coordinate = st.floats(-20, 20, allow_nan=False, allow_infinity=False)
vector = st.tuples(coordinate, coordinate, coordinate)
direction_vector = vector.filter(lambda v: math.fsum(x * x for x in v) > 1e-6)
radius_value = st.floats(0.05, 8.0)


@st.composite
def scenes(draw):
    rays = draw(st.integers(1, 4))
    spheres = draw(st.integers(1, 4))
    origins = np.array(draw(st.lists(vector, min_size=rays, max_size=rays)))
    directions = np.array(draw(st.lists(direction_vector, min_size=rays, max_size=rays)))
    centers = np.array(draw(st.lists(vector, min_size=spheres, max_size=spheres)))
    radii = np.array(draw(st.lists(radius_value, min_size=spheres, max_size=spheres)))
    t_min = draw(st.sampled_from([0.0, -np.inf, 0.5]))
    t_max = draw(st.sampled_from([np.inf, 3.0]))
    return origins, directions, centers, radii, t_min, t_max


@given(scenes())
def test_nearest_hit_matches_reference_over_all_spheres(scene):
    origins, directions, centers, radii, t_min, t_max = scene
    hits = intersect_rays_spheres(origins, directions, centers, radii, t_min, t_max)
    for i in range(len(origins)):
        candidates = []
        for j in range(len(centers)):
            delta, roots = reference_roots(origins[i], directions[i], centers[j], radii[j])
            bound = error_bound(origins[i], directions[i], centers[j], radii[j])
            big_e = 16 * EPS * radii[j] * (radii[j] + np.linalg.norm(origins[i] - centers[j]))
            assume(abs(float(delta)) > 2 * big_e)  # not within rounding of tangency
            for root in roots:
                assume(min(abs(float(root) - t_min), abs(float(root) - t_max)) > 2 * bound)
                if t_min <= root <= t_max:
                    candidates.append((float(root), j, bound))
        if not candidates:
            assert hits.index[i] == -1 and hits.t[i] == np.inf
            continue
        best = min(candidates)
        assert abs(hits.t[i] - best[0]) <= best[2]
        assert t_min <= hits.t[i] <= t_max
        # No other sphere is hit closer (reference roots, beyond rounding).
        assert all(root >= hits.t[i] - bound for root, _, bound in candidates)


@given(scenes())
def test_hit_points_lie_on_the_sphere_with_unit_outward_normals(scene):
    origins, directions, centers, radii, t_min, t_max = scene
    hits = intersect_rays_spheres(origins, directions, centers, radii, t_min, t_max)
    rows = np.flatnonzero(hits.hit)
    chosen = hits.index[rows]
    # Rounding of the coordinates: ulps of |o|, |C|, |o - C| and r.
    scale = (
        radii[chosen]
        + np.linalg.norm(origins[rows] - centers[chosen], axis=1)
        + np.linalg.norm(origins[rows], axis=1)
        + np.linalg.norm(centers[chosen], axis=1)
    )
    to_point = hits.point[rows] - centers[chosen]
    radial_error = np.abs(np.linalg.norm(to_point, axis=1) - radii[chosen])
    assert np.all(radial_error <= 64 * EPS * scale)
    np.testing.assert_allclose(np.linalg.norm(hits.normal[rows], axis=1), 1.0, rtol=4 * EPS)
    np.testing.assert_allclose(
        hits.normal[rows], to_point / radii[chosen, np.newaxis], atol=1e-12 * scale.max(initial=1)
    )
    np.testing.assert_array_equal(
        hits.point[rows], origins[rows] + hits.t[rows, np.newaxis] * directions[rows]
    )


@given(scenes(), st.floats(0.01, 100.0))
def test_scaling_the_direction_divides_t(scene, factor):
    origins, directions, centers, radii, _, _ = scene
    hits = intersect_rays_spheres(origins, directions, centers, radii)
    scaled = intersect_rays_spheres(origins, directions * factor, centers, radii)
    np.testing.assert_array_equal(scaled.index, hits.index)
    rows = hits.hit
    np.testing.assert_allclose(scaled.t[rows] * factor, hits.t[rows], rtol=1e-9, atol=1e-9)


def test_pair_kernel_gives_the_same_bits_on_flat_candidate_pairs():
    # An acceleration structure evaluates (ray, sphere) candidate pairs as flat arrays;
    # the per-pair arithmetic must not depend on the array shape.
    rng = np.random.default_rng(3)
    origins, directions = rng.normal(size=(30, 3)) * 4, rng.normal(size=(30, 3))
    centers, radii = rng.normal(size=(20, 3)) * 4, rng.uniform(0.5, 3.0, size=20)
    grid = kernel.pair_hit_t(
        origins[:, None], directions[:, None], centers[None], radii[None], 0.0, np.inf
    )
    ray_of_pair, sphere_of_pair = (index.ravel() for index in np.indices((30, 20)))
    flat = kernel.pair_hit_t(
        origins[ray_of_pair],
        directions[ray_of_pair],
        centers[sphere_of_pair],
        radii[sphere_of_pair],
        0.0,
        np.inf,
    )
    assert np.isfinite(grid).sum() > 10
    np.testing.assert_array_equal(flat, grid.ravel())
