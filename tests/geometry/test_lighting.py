# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""geometry.lighting: hard shadows and ambient occlusion against closed-form answers.

- Direct light: a small sphere above the top of a huge one, a sun overhead: the shadow
  is the disc under the small sphere; lit points get ``strength · cos θ · color``; a
  point light gives ``P / (4π d²) · cos θ``.
- Ambient occlusion: a sphere of radius R at distance D straight along the normal
  occludes ``(R / D)²`` of the cosine-weighted hemisphere (the cap of half-angle α,
  sin α = R/D: ``(1/π) ∫ cos θ dω = sin² α``).
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from addon.geometry import SceneSurfaces, SphereGroup, native
from addon.geometry.backend import set_backend
from addon.geometry.errors import DegenerateGeometryError, NonFiniteInputError
from addon.geometry.lighting import (
    Light,
    ambient_occlusion,
    cosine_directions,
    direct_light,
    orthonormal_basis,
    uniforms,
)
from addon.geometry.surfaces import PointGroup

unit = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(
    lambda v: np.linalg.norm(v) > 1e-3
)

GROUND = SphereGroup([[0.0, 0.0, -1000.0], [0.0, 0.0, 3.0]], [1000.0, 1.0])
SCENE = SceneSurfaces(spheres=GROUND)


def ground_points(xs):
    """Points on the top of the ground sphere near the origin, with their normals."""
    xs = np.asarray(xs, dtype=np.float64)
    centre = np.array([0.0, 0.0, -1000.0])
    directions = np.column_stack((xs, np.zeros_like(xs), np.full_like(xs, 1000.0)))
    normals = directions / np.linalg.norm(directions, axis=1)[:, None]
    return centre + 1000.0 * normals, normals


@given(unit)
def test_the_basis_is_orthonormal_and_right_handed(vector):
    n = np.array([vector]) / np.linalg.norm(vector)
    t, b = orthonormal_basis(n)
    frame = np.stack([t[0], b[0], n[0]])
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0, abs=1e-12)


def test_cosine_weighted_directions_have_the_right_distribution():
    normals = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, -0.8]])
    directions = cosine_directions(normals, uniforms(np.arange(2), 40_000, seed=1))
    np.testing.assert_allclose(np.linalg.norm(directions, axis=2), 1.0, atol=1e-12)
    cosines = np.einsum("nsk,nk->ns", directions, normals)
    assert np.all(cosines >= 0.0)
    # E[cos θ] = (1/π) ∫ cos² θ dω = 2/3 and E[cos² θ] = 1/2 for a cosine-weighted hemisphere.
    np.testing.assert_allclose(cosines.mean(axis=1), 2 / 3, atol=0.006)
    np.testing.assert_allclose((cosines**2).mean(axis=1), 1 / 2, atol=0.006)


def test_sun_shadow_of_a_sphere_is_the_disc_below_it():
    points, normals = ground_points([0.0, 0.5, 0.99, 1.01, 2.0, 30.0])
    sun = Light("SUN", np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.5, 0.25]), 3.0)
    color = direct_light(SCENE, points, normals, [sun])
    np.testing.assert_array_equal(color[:3], 0.0)
    cosine = normals[3:, 2]
    np.testing.assert_allclose(color[3:], 3.0 * cosine[:, None] * [1.0, 0.5, 0.25], rtol=1e-12)


def test_a_point_light_falls_off_with_the_square_of_the_distance():
    points, normals = ground_points([5.0, 8.0])
    light = Light("POINT", np.array([5.0, 0.0, 4.0]), np.ones(3), 100.0)
    color = direct_light(SCENE, points, normals, [light])
    for row in range(2):
        offset = light.vector - points[row]
        distance = np.linalg.norm(offset)
        expected = 100.0 / (4 * np.pi * distance**2) * (normals[row] @ offset / distance)
        assert color[row, 0] == pytest.approx(expected, rel=1e-12)
    # The blocker between: a light behind the small sphere, seen from under it.
    behind = Light("POINT", np.array([0.0, 0.0, 10.0]), np.ones(3), 100.0)
    shadowed = direct_light(SCENE, *ground_points([0.0]), [behind])
    np.testing.assert_array_equal(shadowed, 0.0)
    # A light between the point and the blocker is not blocked by what lies beyond it.
    between = Light("POINT", np.array([0.0, 0.0, 1.0]), np.ones(3), 100.0)
    assert direct_light(SCENE, *ground_points([0.0]), [between])[0, 0] == pytest.approx(
        100.0 / (4 * np.pi)
    )


def test_lights_add_up_and_surfaces_facing_away_are_dark():
    points, normals = ground_points([5.0])
    up = Light("SUN", np.array([0.0, 0.0, 1.0]), np.ones(3), 1.0)
    below = Light("SUN", np.array([0.0, 0.0, -1.0]), np.ones(3), 5.0)
    np.testing.assert_allclose(
        direct_light(SCENE, points, normals, [up, below]),
        direct_light(SCENE, points, normals, [up]),
    )
    assert direct_light(SCENE, points, normals, [below])[0, 0] == 0.0


@pytest.mark.parametrize("distance", [3.0, 5.0])
def test_ambient_occlusion_of_a_sphere_straight_above(distance):
    """Radius 1 at distance D above a point facing it occludes (1/D)² of the hemisphere."""
    scene = SceneSurfaces(spheres=SphereGroup([[0.0, 0.0, distance]], [1.0]))
    points, normals = np.zeros((4, 3)), np.tile([0.0, 0.0, 1.0], (4, 1))
    visible = ambient_occlusion(scene, points, normals, samples=20_000, seed=3)
    expected = 1.0 - 1.0 / distance**2
    sigma = np.sqrt(expected * (1 - expected) / 20_000)
    np.testing.assert_allclose(visible, expected, atol=4 * sigma)
    # Only what lies within the AO distance occludes.
    near = ambient_occlusion(scene, points, normals, 64, distance=distance - 1.0 - 1e-6)
    np.testing.assert_array_equal(near, 1.0)


def test_uniforms_depend_on_seed_key_and_sample_only():
    u = uniforms(np.array([5, 9, 2**40]), 3, seed=7)
    np.testing.assert_array_equal(u[1], uniforms(np.array([9]), 3, seed=7)[0])
    assert not np.array_equal(u, uniforms(np.array([5, 9, 2**40]), 3, seed=8))
    many = uniforms(np.arange(20_000), 4, seed=0)
    assert many.min() >= 0.0 and many.max() < 1.0
    assert abs(many.mean() - 0.5) < 0.005 and abs(many.var() - 1 / 12) < 0.002
    # Neighbouring keys and samples are uncorrelated.
    flat = many.reshape(-1)
    assert abs(np.corrcoef(flat[:-1], flat[1:])[0, 1]) < 0.01


def test_ambient_occlusion_is_reproducible_by_seed():
    points, normals = ground_points(np.linspace(-2, 2, 50))
    first = ambient_occlusion(SCENE, points, normals, 8, seed=5)
    np.testing.assert_array_equal(first, ambient_occlusion(SCENE, points, normals, 8, seed=5))
    assert not np.array_equal(first, ambient_occlusion(SCENE, points, normals, 8, seed=6))
    # Each point keeps its rays when shaded with others: by key, not by position in a call.
    part = ambient_occlusion(
        SCENE, points[20:30], normals[20:30], 8, seed=5, keys=np.arange(20, 30)
    )
    np.testing.assert_array_equal(part, first[20:30])
    assert np.all((first >= 0) & (first <= 1)) and first.min() < 1.0
    # Far from the small sphere, the ground's own top is not occluded at all.
    far, far_normals = ground_points([40.0])
    assert ambient_occlusion(SCENE, far, far_normals, 64)[0] == 1.0


@pytest.mark.parametrize(("samples", "distance", "seed"), [(1, np.inf, 0), (7, 2.5, 11)])
def test_native_ambient_occlusion_has_the_bits_of_numpys(samples, distance, seed):
    """On the native backend a scene of spheres (here spheres and a point cloud) runs
    ``cg_bvh_ambient_occlusion``: the same fractions, bit for bit, as numpy's random
    numbers, directions and occlusion rays, on every instruction set and thread count."""
    rng = np.random.default_rng(4)
    centres, radii = rng.uniform(-3, 3, (40, 3)), rng.uniform(0.2, 0.9, 40)
    scene = SceneSurfaces(
        spheres=SphereGroup(centres[:30], radii[:30]),
        extra=(PointGroup(centres[30:], radii[30:]),),
    )
    # points on the spheres' surfaces (their normals outward), and grazing ones
    which = rng.integers(0, 40, 3000)
    normals = rng.normal(size=(3000, 3))
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    points = centres[which] + radii[which, None] * normals
    keys = rng.integers(0, 2**40, 3000)
    previous = set_backend("numpy")
    try:
        expected = ambient_occlusion(scene, points, normals, samples, distance, seed, keys)
    finally:
        set_backend(previous)
    assert 0.1 < expected.mean() < 1.0 and len(np.unique(expected)) > 1
    for isa in native.supported_isas():
        before = native.set_isa(isa)
        try:
            got = ambient_occlusion(scene, points, normals, samples, distance, seed, keys)
        finally:
            native.set_isa(before)
        np.testing.assert_array_equal(got.view(np.int64), expected.view(np.int64), err_msg=isa)
    # a BVH built beforehand over the joined spheres (a render's) gives the same bits
    joined = SphereGroup.join(scene.spheres, *scene.extra)
    bvh = native.SphereBVH(joined.centers, joined.radii)
    for _ in range(2):  # the second call: the BVH stays open, the caller's to close
        got = ambient_occlusion(scene, points, normals, samples, distance, seed, keys, bvh=bvh)
        np.testing.assert_array_equal(got.view(np.int64), expected.view(np.int64))
    bvh.close()
    points[5] = np.nan  # bad input: the same error either way
    for backend in ("numpy", "native"):
        previous = set_backend(backend)
        try:
            with pytest.raises(NonFiniteInputError):
                ambient_occlusion(scene, points, normals, samples, distance, seed, keys)
        finally:
            set_backend(previous)


def test_bad_input_is_an_error():
    points, normals = ground_points([0.0])
    with pytest.raises(DegenerateGeometryError, match="at least one sun or point light"):
        direct_light(SCENE, points, normals, [])
    with pytest.raises(DegenerateGeometryError, match="at least 1 sample"):
        ambient_occlusion(SCENE, points, normals, samples=0)
    for distance in (0.0, -1.0, np.nan):
        with pytest.raises(DegenerateGeometryError, match="ambient occlusion distance"):
            ambient_occlusion(SCENE, points, normals, distance=distance)
