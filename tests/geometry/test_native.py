# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The native backend against the numpy reference: the same bits, on every kind of scene.

Each scene is cast on numpy and natively (one thread and two), and ``t``, ``index``,
``point`` and ``normal`` are compared as bit patterns (``-0.0`` differs from ``0.0``, NaN
rows must be NaN on both). Scenes: random ones drawn by hypothesis, the benchmark's,
rays starting inside spheres, grazing rays, huge and tiny spheres together, a shared
origin (camera rays), 100,000-sphere clouds, quadrics. Then the any-hit kernels, backend
selection, the library search and fallback, and the checks before a native call.
"""

import ctypes
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from isa_helpers import on_isa

from addon.geometry import (
    BackendUnavailableError,
    RayScene,
    backend,
    backend_status,
    camera,
    canonical_quadric,
    intersect_rays_quadrics,
    intersect_rays_spheres,
    native,
    set_backend,
)
from addon.geometry.quadrics import SHAPES

ROOT = Path(__file__).resolve().parents[2]

FIELDS = ("t", "index", "point", "normal")


def bits(array):
    array = np.asarray(array)
    return array.view(np.int64) if array.dtype == np.float64 else array


def cast(function, *arguments, name, **keywords):
    previous = set_backend(name)
    try:
        return function(*arguments, **keywords)
    finally:
        set_backend(previous)


def assert_same_bits(function, *arguments, **keywords):
    """``function`` on numpy and natively (1 and 2 threads, every instruction set this
    CPU can run) gives the same bits; returns the numpy result."""
    reference = cast(function, *arguments, name="numpy", **keywords)
    for isa in native.supported_isas():
        for threads in (1, 2):
            result = on_isa(
                isa, cast, function, *arguments, name="native", threads=threads, **keywords
            )
            for field in FIELDS:
                expected, got = bits(getattr(reference, field)), bits(getattr(result, field))
                rows = (expected != got).reshape(len(expected), -1).any(axis=1)
                assert not rows.any(), (field, isa, threads, np.flatnonzero(rows)[:5])
    return reference


def random_rays(rng, count, spread=12.0):
    return rng.uniform(-spread, spread, (count, 3)), rng.normal(size=(count, 3))


def test_benchmark_scenes_are_bit_identical():
    rng = np.random.default_rng(20240607)
    o, d = random_rays(rng, 20000, 10.0)
    scenes = [
        (np.zeros((1, 3)), np.array([8.0])),
        (rng.uniform(-10, 10, (1000, 3)), rng.uniform(0.1, 0.6, 1000)),
    ]
    params = camera.CameraParameters(
        matrix=np.array([[1, 0, 0, 0], [0, 0, -1, -30], [0, 1, 0, 0], [0, 0, 0, 1.0]]),
        resolution=(96, 96),
        lens=49.0,
        clip=(0.0, 1e9),
    )
    rays = camera.camera_rays(params)
    for centers, radii in scenes:
        hits = assert_same_bits(intersect_rays_spheres, o, d, centers, radii)
        assert hits.hit.sum() > 1000
        hits = assert_same_bits(
            intersect_rays_spheres, rays.origins, rays.directions, centers, radii
        )
        assert hits.hit.sum() > 1000


@given(
    seed=st.integers(0, 2**32 - 1),
    rays=st.integers(1, 300),
    spheres=st.integers(1, 400),
    scale=st.sampled_from([2e-5, 1.0, 1e6]),
    t_min=st.sampled_from([0.0, -np.inf, 0.5]),
)
def test_random_scenes_are_bit_identical(seed, rays, spheres, scale, t_min):
    rng = np.random.default_rng(seed)
    centers = rng.normal(size=(spheres, 3)) * 5 * scale
    radii = rng.uniform(0.05, 3.0, spheres) * scale
    o, d = random_rays(rng, rays, 8 * scale)
    t_max = rng.uniform(1, 50, rays) * scale
    assert_same_bits(intersect_rays_spheres, o, d, centers, radii, t_min, t_max)


def test_rays_inside_spheres_and_grazing_rays():
    rng = np.random.default_rng(5)
    centers = rng.uniform(-5, 5, (300, 3))
    radii = rng.uniform(0.2, 1.5, 300)
    inside = centers[rng.integers(0, 300, 4000)] + rng.normal(size=(4000, 3)) * 0.05
    d = rng.normal(size=(4000, 3))
    hits = assert_same_bits(intersect_rays_spheres, inside, d, centers, radii)
    assert hits.hit.all()
    # Grazing: lines at distance r (1 ± 1e-15) from the centre.
    k = rng.integers(0, 300, 4000)
    d = rng.normal(size=(4000, 3))
    side = np.cross(d, rng.normal(size=(4000, 3)))
    side /= np.linalg.norm(side, axis=1)[:, None]
    factor = 1.0 + rng.choice([-1e-15, 0.0, 1e-15], 4000)
    o = centers[k] + side * (radii[k] * factor)[:, None] - 20 * d
    assert_same_bits(intersect_rays_spheres, o, d, centers, radii)


def test_huge_and_tiny_spheres_together():
    rng = np.random.default_rng(9)
    centers = np.vstack(
        [rng.uniform(-1, 1, (500, 3)), [[0, 0, 1e9]], rng.uniform(-1e3, 1e3, (500, 3))]
    )
    # The smallest radii the rule for zero lengths leaves (just above 1e-6), beside 1e9.
    radii = np.concatenate([rng.uniform(1.01e-6, 1e-5, 500), [9.9e8], rng.uniform(1e-3, 10, 500)])
    o, d = random_rays(rng, 5000, 2.0)
    d[::2] = centers[rng.integers(0, 500, 2500)] - o[::2]  # aimed at tiny spheres
    hits = assert_same_bits(intersect_rays_spheres, o, d, centers, radii)
    assert np.any(hits.index[::2] < 500) and np.any(hits.index == 500)


def test_shared_origin_camera_rays_on_a_cloud():
    rng = np.random.default_rng(13)
    centers = rng.uniform(-10, 10, (100_000, 3))
    radii = rng.uniform(0.01, 0.06, 100_000)
    origin = np.array([0.0, -30.0, 0.0])
    d = centers[rng.integers(0, 100_000, 20000)] - origin + rng.normal(size=(20000, 3)) * 0.02
    hits = assert_same_bits(intersect_rays_spheres, origin, d, centers, radii)
    assert hits.hit.mean() > 0.3
    o, d = random_rays(rng, 20000, 10.0)
    assert_same_bits(intersect_rays_spheres, o, d, centers, radii)


def assert_projected_bits(origin, d, centers, radii, t_min=0.0, t_max=np.inf):
    """The projection of rays from ``origin`` (``SphereBVH.nearest_projected``, 1 and 2
    threads) and ``intersect_rays_spheres`` natively give numpy's bits; returns numpy's
    hits."""
    reference = assert_same_bits(intersect_rays_spheres, origin, d, centers, radii, t_min, t_max)
    low, high = (np.ascontiguousarray(np.broadcast_to(v, len(d)), float) for v in (t_min, t_max))
    bvh = native.SphereBVH(centers, radii, 1)
    try:
        for threads in (1, 2):
            projected = bvh.nearest_projected(origin, np.ascontiguousarray(d), low, high, threads)
            assert projected is not None, "the rays should suit the projection"
            np.testing.assert_array_equal(bits(projected[0]), bits(reference.t))
            np.testing.assert_array_equal(projected[1], reference.index)
    finally:
        bvh.close()
    return reference


def look_from(position, forward):
    """A camera world matrix at ``position`` looking along ``forward`` (up: +Z)."""
    forward = np.asarray(forward, float) / np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1], matrix[:3, 2] = right, np.cross(right, forward), -forward
    matrix[:3, 3] = position
    return matrix


def test_projected_camera_rays_are_bit_identical():
    """Camera rays of large scenes are projected (shared_origin.c) instead of traced: the
    same bits from outside a cloud, from inside it (spheres beside and behind the
    camera, one holding it, spheres across the plane through it), with per-ray
    intervals, a wide field of view and many rays of one direction."""
    rng = np.random.default_rng(29)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.15, 20_000)
    outside = camera.CameraParameters(
        matrix=look_from([7.0, -31.0, 4.0], [-0.2, 1.0, -0.13]),
        resolution=(120, 90),
        lens=30.0,
        clip=(0.0, 1e9),
    )
    rays = camera.camera_rays(outside)
    # and rays that graze spheres: lines at about r (1 - 1e-5) and r (1 + 1e-5) from C
    k = rng.integers(0, 20_000, 3000)
    towards = centers[k] - rays.origins
    side = np.cross(towards, rng.normal(size=(3000, 3)))
    side /= np.linalg.norm(side, axis=1)[:, None]
    factor = 1.0 + rng.choice([-1e-5, 1e-5], 3000)
    grazing = towards + side * (radii[k] * factor)[:, None]
    d = np.vstack([rays.directions, grazing])
    hits = assert_projected_bits(rays.origins, d, centers, radii)
    assert 0.3 < hits.hit.mean() < 0.99 and 0.2 < hits.hit[-3000:].mean() < 0.95
    # inside: a sphere around the camera, spheres across its image plane and behind it
    origin = np.array([0.5, -0.25, 0.125])
    forward = np.array([0.3, 1.0, 0.2])
    side = np.cross(forward, [0.0, 0.0, 1.0])
    beside = origin + np.outer(np.linspace(-5, 5, 40), side)  # across the image plane
    extra = np.vstack([origin + np.array([0.1, 0.0, 0.0]), beside, origin - 3 * forward])
    inner_centers = np.vstack([centers, extra])
    inner_radii = np.concatenate([radii, [0.5], np.full(40, 0.3), [1.0]])
    inside = camera.CameraParameters(
        matrix=look_from(origin, forward), resolution=(100, 80), lens=12.0, clip=(0.0, 1e9)
    )
    d = camera.camera_rays(inside).directions
    t_min = rng.uniform(0.0, 2.0, len(d)) * (rng.random(len(d)) < 0.5)
    t_max = np.where(rng.random(len(d)) < 0.3, rng.uniform(0.2, 8.0, len(d)), np.inf)
    hits = assert_projected_bits(origin, d, inner_centers, inner_radii, t_min, t_max)
    assert np.any(hits.index == 20_000) and np.any(hits.index > 20_000)
    # one direction for thousands of rays (more than a tile holds), beside a wide fan
    axis = np.array([0.0, 1.0, 0.0])
    fan = rng.normal(size=(3000, 3)) * [1.0, 0.0, 1.0]
    fan = axis + fan / np.linalg.norm(fan, axis=1)[:, None] * rng.uniform(0, 15, (3000, 1))
    d = np.vstack([np.tile(axis + np.array([0.001, 0.0, 0.002]), (6000, 1)), fan])
    hits = assert_projected_bits(np.array([0.0, -12.0, 0.0]), d, centers, radii)
    assert hits.hit[:6000].all() or not hits.hit[:6000].any()


def test_projected_rays_of_a_scene_with_one_interval_for_every_ray():
    """A RayScene query with a scalar interval (one pair of bounds for every ray) of
    camera rays over a large scene is projected with that pair: numpy's bits."""
    rng = np.random.default_rng(41)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.15, 20_000)
    origin = np.array([1.0, -25.0, 0.5])
    d = rng.normal(size=(8000, 3)) * 0.2 + [0.0, 1.0, 0.0]
    reference = cast(intersect_rays_spheres, origin, d, centers, radii, 12.0, 30.0, name="numpy")
    assert 0.1 < reference.hit.mean() < 0.9
    scene = RayScene.from_spheres(centers, radii)
    try:
        for threads in (1, 2):
            hits = scene.intersect(np.broadcast_to(origin, d.shape), d, 12.0, 30.0, threads=threads)
            np.testing.assert_array_equal(bits(hits.t), bits(reference.t))
            np.testing.assert_array_equal(bits(hits.normal), bits(reference.normal))
    finally:
        scene.close()


def test_projection_declines_rays_it_does_not_suit():
    """Rays with a t_min below 0, rays more than 87 degrees apart and cameras inside many
    spheres are not projected (nothing is written), and are traced: the same bits."""
    rng = np.random.default_rng(31)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.15, 20_000)
    origin = np.array([0.0, -20.0, 0.0])
    d = rng.normal(size=(4000, 3)) * 0.05 + [0.0, 1.0, 0.0]
    zero, endless = np.zeros(len(d)), np.full(len(d), np.inf)
    wide = d.copy()
    wide[0] = [0.0, -0.2, 1.0]  # 101 degrees from the rest
    crowded_centers = np.vstack([centers, origin + rng.normal(size=(100, 3)) * 0.01])
    crowded_radii = np.concatenate([radii, np.full(100, 0.5)])  # each holds the origin
    cases = [
        (centers, radii, d, np.where(np.arange(len(d)) == 7, -1.0, 0.0)),
        (centers, radii, wide, zero),
        (crowded_centers, crowded_radii, d, zero),
    ]
    for case_centers, case_radii, directions, t_min in cases:
        bvh = native.SphereBVH(case_centers, case_radii, 1)
        try:
            assert bvh.nearest_projected(origin, directions, t_min, endless) is None
        finally:
            bvh.close()
        assert_same_bits(
            intersect_rays_spheres, origin, directions, case_centers, case_radii, t_min, endless
        )


def test_large_scenes_project_batches_of_rays_a_sixteenth_of_their_spheres():
    """cg_bvh_projects: rays from one origin are projected over 16,384 spheres or more
    when there are at least a sixteenth as many rays, else traced."""
    rng = np.random.default_rng(37)
    library = native.load()
    for count, rays, projects in [(16_383, 10**6, 0), (16_384, 1024, 1), (16_384, 1023, 0)]:
        bvh = native.SphereBVH(rng.uniform(-10, 10, (count, 3)), np.full(count, 0.1), 1)
        try:
            assert library.cg_bvh_projects(bvh._handle, rays) == projects, (count, rays)
        finally:
            bvh.close()
    assert library.cg_bvh_projects(None, 10**6) == 0


def assert_parallel_bits(origins, direction, centers, radii, t_min, t_max):
    """Rays of the one ``direction`` (sun shadow rays) projected along it
    (``SphereBVH.occluded_parallel``, 1 and 2 threads) give numpy's any hit, and so does
    the tree's any-hit query on every instruction set; returns numpy's answer."""
    origins = np.ascontiguousarray(origins, float)
    d = np.ascontiguousarray(np.broadcast_to(direction, origins.shape), float)
    low, high = (np.ascontiguousarray(np.broadcast_to(v, len(d)), float) for v in (t_min, t_max))
    reference = cast(
        intersect_rays_spheres, origins, d, centers, radii, low, high, name="numpy"
    ).hit
    bvh = native.SphereBVH(centers, radii, 1)
    try:
        for isa in native.supported_isas():
            traced = on_isa(isa, bvh.occluded, origins, d, low, high, threads=2)
            np.testing.assert_array_equal(traced, reference, err_msg=isa)
        for threads in (1, 2):
            projected = bvh.occluded_parallel(
                origins, np.asarray(direction, float), low, high, threads
            )
            assert projected is not None, "the rays should suit the projection"
            rows = np.flatnonzero(projected != reference)
            assert rows.size == 0, (threads, rows[:5], reference[rows[:5]])
    finally:
        bvh.close()
    return reference


def surface_points(rng, centers, radii, count, towards):
    """``count`` points on the surfaces of random spheres, each on the half facing
    ``towards`` (the shadow rays' origins), and surface_t_min's t_min for each."""
    k = rng.integers(0, len(centers), count)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    n *= np.sign(n @ towards)[:, None]
    points = centers[k] + n * radii[k][:, None]
    return points, 1e-9 * (1.0 + np.abs(points).max(axis=1))


def test_parallel_shadow_rays_are_bit_identical():
    """Sun shadow rays (one direction, origins on the visible surfaces) projected along
    the sun instead of traced: numpy's any hit from surface points in a cloud, suns along
    the axes and oblique, origins outside the cloud, rays grazing spheres at
    r (1 -+ 1e-5), origins on surfaces with t_min = 0, per-ray t_max limits and negative
    t_min (hits behind the origin count)."""
    rng = np.random.default_rng(43)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.15, 20_000)
    oblique = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    for sun in (oblique, [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, 1e-3, -1.0]):
        sun = np.asarray(sun, float)
        points, t_min = surface_points(rng, centers, radii, 6000, sun)
        hit = assert_parallel_bits(points, sun, centers, radii, t_min, np.inf)
        assert 0.2 < hit.mean() < 0.95, (sun, hit.mean())
    # from outside: a plane of origins below the cloud towards it and away from it
    grid = rng.uniform(-12, 12, (5000, 2))
    below = np.column_stack([grid, np.full(5000, -15.0)])
    up = np.array([0.0, 0.0, 1.0])
    assert 0.2 < assert_parallel_bits(below, up, centers, radii, 0.0, np.inf).mean() < 0.99
    assert not assert_parallel_bits(below, -up, centers, radii, 0.0, np.inf).any()
    # grazing: lines at r (1 - 1e-5) and r (1 + 1e-5) from a centre, from before it
    k = rng.integers(0, 20_000, 4000)
    side = np.cross(oblique, rng.normal(size=(4000, 3)))
    side /= np.linalg.norm(side, axis=1)[:, None]
    factor = 1.0 + rng.choice([-1e-5, 1e-5], 4000)
    grazing = centers[k] + side * (radii[k] * factor)[:, None] - 0.5 * oblique
    hit = assert_parallel_bits(grazing, oblique, centers, radii, 0.0, 0.5)
    assert 0.3 < hit.mean() < 0.7  # about the lines inside, at t <= 0.5
    # origins on the surfaces with t_min = 0 (their own sphere may count), t_max limits
    # and negative t_min (behind the origin)
    points, _ = surface_points(rng, centers, radii, 6000, oblique)
    t_min = np.where(rng.random(6000) < 0.3, -rng.uniform(0.0, 5.0, 6000), 0.0)
    t_max = np.where(rng.random(6000) < 0.5, rng.uniform(0.0, 3.0, 6000), np.inf)
    assert_parallel_bits(points, -oblique, centers, radii, t_min, t_max)


def test_parallel_rays_alone_grazing_a_sphere():
    """One shadow ray at a time (its grid a single point, so a sphere's inflated disc is
    all that lists it), each grazing a sphere at r (1 -+ 1e-9) and r (1 -+ 1e-13) from
    its centre along an axis of the projection plane, suns along an axis and oblique:
    numpy's any hit."""
    rng = np.random.default_rng(53)
    centers = rng.uniform(-10, 10, (3000, 3))
    radii = rng.uniform(0.05, 2.0, 3000)
    bvh = native.SphereBVH(centers, radii, 1)
    try:
        for sun in ([0.0, 0.0, 1.0], [0.6, -0.48, 0.64]):
            sun = np.asarray(sun, float)
            k = rng.integers(0, 3000, 240)
            # along the projection plane's axes u, v (shared_origin.c's frame), where a
            # disc's bounding box is tight
            e = np.eye(3)[np.argmin(np.abs(sun))]
            u = np.cross(sun, e) / np.linalg.norm(np.cross(sun, e))
            axes = np.array([u, -u, np.cross(sun, u), -np.cross(sun, u)])
            side = axes[rng.integers(0, 4, 240)]
            factor = 1.0 + np.tile([-1e-9, 1e-9, -1e-13, 1e-13], 60)
            origins = centers[k] + side * (radii[k] * factor)[:, None] - 3.0 * sun
            d = np.ascontiguousarray(np.broadcast_to(sun, origins.shape))
            zero, endless = np.zeros(240), np.full(240, np.inf)
            reference = cast(
                intersect_rays_spheres, origins, d, centers, radii, zero, endless, name="numpy"
            ).hit
            assert reference[factor < 1].all()
            for i in range(240):
                one = origins[i : i + 1].copy()
                got = bvh.occluded_parallel(one, sun, zero[:1], endless[:1], 1)
                assert got[0] == reference[i], (sun, i, factor[i])
    finally:
        bvh.close()


def test_parallel_projection_declines_rays_it_does_not_suit():
    """A zero or non-finite direction, an origin that is not finite or more than 16
    spheres that are not finite: nothing written (None), the tree's query stands."""
    rng = np.random.default_rng(47)
    centers = rng.uniform(-10, 10, (2000, 3))
    radii = np.full(2000, 0.1)
    origins = rng.uniform(-10, 10, (500, 3))
    zero, endless = np.zeros(500), np.full(500, np.inf)
    bvh = native.SphereBVH(centers, radii, 1)
    try:
        for direction in ([0.0, 0.0, 0.0], [np.nan, 0.0, 1.0], [np.inf, 0.0, 0.0]):
            assert bvh.occluded_parallel(origins, np.array(direction), zero, endless) is None
        bad = origins.copy()
        bad[7, 1] = np.nan
        assert bvh.occluded_parallel(bad, np.array([0.0, 0.0, 1.0]), zero, endless) is None
    finally:
        bvh.close()


def test_ray_packets_and_sorted_batches_keep_every_hit():
    """Camera rays go down the BVH four at a time, and batches on large BVHs are traced in
    a sorted order: neither may change a bit, with per-ray intervals, directions with
    zero components and packets whose rays differ in sign."""
    rng = np.random.default_rng(17)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.12, 20_000)
    origin = np.array([0.3, -30.0, -0.2])
    u, v = np.meshgrid(np.linspace(-0.4, 0.4, 101), np.linspace(-0.4, 0.4, 81))
    d = np.column_stack((u.ravel(), np.ones(u.size), v.ravel()))
    d[::7, 0] = 0.0  # exactly axis-parallel in x, amid rays of either sign
    t_min = rng.uniform(0.0, 25.0, len(d)) * (rng.random(len(d)) < 0.3)
    t_max = np.where(rng.random(len(d)) < 0.3, rng.uniform(20.0, 40.0, len(d)), np.inf)
    hits = assert_same_bits(intersect_rays_spheres, origin, d, centers, radii, t_min, t_max)
    assert 0.2 < hits.hit.mean() < 0.95
    o, d = random_rays(rng, 12000, 10.0)
    t_max = rng.uniform(0.0, 6.0, 12000)
    nearest = cast(intersect_rays_spheres, o, d, centers, radii, 0.0, t_max, name="numpy")
    for threads in (1, 2):
        occluded = native.occluded_rays_spheres(
            o, d, centers, radii, np.zeros(12000), t_max, threads
        )
        np.testing.assert_array_equal(occluded, nearest.hit)
    assert 100 < nearest.hit.sum() < 11900


def build_scenes():
    """Sphere sets for the threaded build: 200,000 spheres (beyond the size where
    subtrees are built on their own and large ranges are binned on every thread), a
    clustered cloud of 120,000 whose centres repeat (ranges that cannot be split by
    centre, object medians; split down to single spheres, every axis swept), 1,000 spheres (built in one piece, every axis tried for each split) and
    1,000 spheres on a grid, whose small ranges are split by sorting centres that share
    coordinates."""
    rng = np.random.default_rng(23)
    yield rng.uniform(-10, 10, (200_000, 3)), rng.uniform(0.01, 0.05, 200_000)
    seeds = rng.normal(size=(300, 3)) * 4
    centers = seeds[rng.integers(0, 300, 120_000)]
    centers[::3] += rng.normal(size=(40_000, 3)) * 1e-3
    yield centers, rng.uniform(0.02, 0.3, 120_000)
    yield rng.uniform(-10, 10, (1000, 3)), rng.uniform(0.1, 0.6, 1000)
    grid = np.stack(np.meshgrid(*[np.arange(-9.0, 10.0, 2.0)] * 3), axis=-1).reshape(-1, 3)
    yield grid[rng.permutation(1000)], rng.uniform(0.2, 0.9, 1000)


def test_the_bvh_is_the_same_tree_whatever_the_build_threads():
    """Built on 1, 2, 3 and 8 threads, the BVH has the same bytes (digest and size) and
    gives numpy's nearest hits, bit for bit, on every instruction set this CPU runs."""
    rng = np.random.default_rng(29)
    o, d = random_rays(rng, 3000, 12.0)
    t_min, t_max = np.zeros(3000), np.full(3000, np.inf)
    for centers, radii in build_scenes():
        reference = cast(intersect_rays_spheres, o, d, centers, radii, name="numpy")
        assert 100 < reference.hit.sum() < 2900
        bvhs = [native.SphereBVH(centers, radii, threads) for threads in (1, 2, 3, 8)]
        try:
            assert len({bvh.digest for bvh in bvhs}) == 1
            assert len({bvh.bytes for bvh in bvhs}) == 1
            for isa in native.supported_isas():
                for bvh in bvhs:
                    t, index = on_isa(isa, bvh.nearest, o, d, t_min, t_max, threads=2)
                    np.testing.assert_array_equal(bits(t), bits(reference.t), err_msg=isa)
                    np.testing.assert_array_equal(index, reference.index, err_msg=isa)
                    occluded = on_isa(isa, bvh.occluded, o, d, t_min, t_max, threads=1)
                    np.testing.assert_array_equal(occluded.astype(bool), reference.hit)
        finally:
            for bvh in bvhs:
                bvh.close()


def test_small_clusters_made_leaves_keep_every_hit():
    """Clusters of 1 to 11 spheres far apart: a subtree of at most eight spheres becomes
    one leaf of the 4-wide tree (which the baseline ISA, the camera packets, occlusion
    and the point queries walk), a larger one stays a node. Rays aimed at the spheres,
    random ones and camera rays from one origin give numpy's bits on every ISA; the
    occlusion is numpy's hit within the interval."""
    rng = np.random.default_rng(37)
    sizes = rng.integers(1, 12, 250)
    seeds = np.repeat(rng.uniform(-20, 20, (250, 3)), sizes, axis=0)
    centers = seeds + rng.normal(size=(len(seeds), 3)) * 0.3
    radii = rng.uniform(0.05, 0.4, len(seeds))
    o, d = random_rays(rng, 6000, 22.0)
    d[:3000] = centers[rng.integers(0, len(centers), 3000)] - o[:3000]
    hits = assert_same_bits(intersect_rays_spheres, o, d, centers, radii)
    assert hits.hit[:3000].mean() > 0.9 and 0 < hits.hit[3000:].sum() < 3000
    origin = np.array([0.0, -60.0, 0.0])
    aim = centers[rng.integers(0, len(centers), 4000)] - origin
    hits = assert_same_bits(
        intersect_rays_spheres, origin, aim + rng.normal(size=aim.shape) * 0.2, centers, radii
    )
    assert 0.3 < hits.hit.mean() < 1.0
    t_max = rng.uniform(0.0, 30.0, 6000)
    nearest = cast(intersect_rays_spheres, o, d, centers, radii, 0.0, t_max, name="numpy")
    for isa in native.supported_isas():
        occluded = on_isa(
            isa, native.occluded_rays_spheres, o, d, centers, radii, np.zeros(6000), t_max, 1
        )
        np.testing.assert_array_equal(occluded, nearest.hit, err_msg=isa)
    assert 100 < nearest.hit.sum() < 5900


@pytest.mark.parametrize(
    "count, low, high", [(1000, 0.1, 0.6), (100_000, 0.01, 0.06), (300_000, 0.007, 0.04)]
)
def test_the_structure_takes_at_most_64_bytes_a_sphere(count, low, high):
    """The BVH of the benchmark's random spheres (issue 22's target: at most 64 bytes a
    sphere: both trees, the spheres in BVH order, the index map); the 4-wide tree as
    built, before its small children become leaves, takes 73, 70 and 76."""
    rng = np.random.default_rng(count)
    bvh = native.SphereBVH(rng.uniform(-10, 10, (count, 3)), rng.uniform(low, high, count))
    try:
        assert 32 * count < bvh.bytes <= 64 * count
    finally:
        bvh.close()


def test_the_digest_tells_trees_apart():
    """A digest that cannot differ would prove nothing: one radius changed, or the
    spheres given in another order, give another digest; a closed BVH gives 0."""
    rng = np.random.default_rng(31)
    centers, radii = rng.uniform(-10, 10, (5000, 3)), rng.uniform(0.1, 0.6, 5000)
    changed = radii.copy()
    changed[1234] = np.nextafter(changed[1234], 1.0)
    swapped = np.ascontiguousarray(centers[::-1]), np.ascontiguousarray(radii[::-1])
    bvhs = [native.SphereBVH(*scene) for scene in ((centers, radii), (centers, changed), swapped)]
    assert len({bvh.digest for bvh in bvhs}) == 3
    for bvh in bvhs:
        bvh.close()
    assert bvhs[0].digest == 0


@pytest.mark.parametrize("threads", [0, -1, 1.5, True, "2", np.float64(2.0)])
def test_bad_build_threads_are_refused_before_building(threads, monkeypatch):
    calls = []
    library = native.load()
    monkeypatch.setattr(library, "cg_bvh_build_threads", lambda *a: calls.append(a))
    with pytest.raises(ValueError, match="threads must be a positive integer or None"):
        native.SphereBVH(np.zeros((1, 3)), np.ones(1), threads=threads)
    assert calls == []


def test_duplicate_spheres_tie_to_the_lowest_index():
    centers = np.tile([[0.0, 0.0, 5.0], [0.0, 0.0, 9.0]], (40, 1))
    radii = np.ones(80)
    o = np.zeros((500, 3))
    d = np.random.default_rng(1).normal(size=(500, 3)) * 0.05 + [0, 0, 1]
    hits = assert_same_bits(intersect_rays_spheres, o, d, centers, radii)
    assert set(hits.index[hits.hit]) == {0}


def test_quadrics_are_bit_identical():
    rng = np.random.default_rng(21)
    quadrics = []
    for i in range(40):
        matrix = np.eye(4)
        matrix[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * rng.uniform(0.5, 2, 3)
        matrix[:3, 3] = rng.normal(size=3) * 4
        quadrics.append(canonical_quadric(SHAPES[i % 7], rng.uniform(0.5, 2, 3), (-1, 1.5), matrix))
    o, d = random_rays(rng, 3000, 8.0)
    d[:100] = [0.0, 0.0, 1.0]  # axis-parallel rays
    hits = assert_same_bits(intersect_rays_quadrics, o, d, quadrics)
    assert hits.hit.sum() > 300 and len(set(hits.index[hits.hit])) > 20


@pytest.mark.parametrize("spheres", [1000, 20_000])
def test_nearest_hits_write_points_normals_and_labels_in_the_traversal_pass(spheres):
    """``SphereBVH.nearest_hits`` (what a RayScene's first group casts) gives the bits of
    ``nearest``, then ``sphere_hit_geometry`` and the labels looked up in numpy, on every
    instruction set (AVX2 and AVX-512 write them four rays at a time), in the given ray
    order (1,000 spheres) and in the sorted order of large trees (20,000), on 1 and 2
    threads."""
    rng = np.random.default_rng(41)
    centers = rng.uniform(-10, 10, (spheres, 3))
    radii = rng.uniform(0.1, 0.6, spheres) * (1000 / spheres) ** 0.5
    owner, element = rng.integers(-5, 10**12, spheres), rng.integers(0, 9, spheres)
    count = 9003  # the last block's rays not a multiple of the four vector lanes
    o, d = random_rays(rng, count, 10.0)
    d[-3:] = centers[:3] - o[-3:]  # the last rays, beyond the lanes, hit
    t_min = np.where(rng.random(count) < 0.2, rng.uniform(0, 5, count), 0.0)
    t_max = np.where(rng.random(count) < 0.3, rng.uniform(0, 8, count), np.inf)
    t_min[-3:], t_max[-3:] = 0.0, np.inf
    bvh = native.SphereBVH(centers, radii, 1)
    try:
        for isa in native.supported_isas():
            t, index = on_isa(isa, bvh.nearest, o, d, t_min, t_max, threads=1)
            point, normal = native.sphere_hit_geometry(o, d, centers, t, index, 1)
            hit = index >= 0
            expected = (
                t, index, point, normal, np.where(hit, 7, -1),
                np.where(hit, owner[index], -1), np.where(hit, element[index], -1),
            )  # fmt: skip
            assert 1000 < hit.sum() < 8000 and hit[-3:].all()
            for threads in (1, 2):
                got = on_isa(
                    isa, bvh.nearest_hits, o, d, t_min, t_max, centers, (owner, element, 7),
                    threads,
                )  # fmt: skip
                names = (*FIELDS, "group", "owner", "element")
                for name, want, value in zip(names, expected, got, strict=True):
                    assert value.dtype == want.dtype, name
                    assert bits(value).tobytes() == bits(want).tobytes(), (name, isa, threads)
                bare = on_isa(isa, bvh.nearest_hits, o, d, t_min, t_max, centers, None, threads)
                assert bare[4:] == (None, None, None)
                for value, want in zip(bare[:4], expected[:4], strict=True):
                    assert bits(value).tobytes() == bits(want).tobytes(), (isa, threads)
        with pytest.raises(TypeError, match="centers"):
            bvh.nearest_hits(o, d, t_min, t_max, centers[:-1])
        with pytest.raises(TypeError, match="owner"):
            bvh.nearest_hits(o, d, t_min, t_max, centers, (owner.astype(np.int32), element, 0))
    finally:
        bvh.close()


def test_large_batches_sorted_on_any_thread_count_give_the_bits_of_small_ones():
    """A batch of 140,001 rays on a large tree is sorted (``cg_ray_order``) in blocks on
    every thread, then traced in blocks over the threads: on 1, 2, 3 and 7 threads (more
    than the sort's blocks) nearest hits, their points, normals and labels, and
    occlusion are bit for bit those of batches of 4,000 rays, which are traced in the
    order given, and the same on every instruction set."""
    rng = np.random.default_rng(47)
    centers = rng.uniform(-10, 10, (20_000, 3))
    radii = rng.uniform(0.02, 0.12, 20_000)
    owner, element = rng.integers(0, 10**9, 20_000), rng.integers(0, 9, 20_000)
    count = 140_001
    o, d = random_rays(rng, count, 10.0)
    t_min, t_max = np.zeros(count), np.where(rng.random(count) < 0.5, 6.0, np.inf)
    labels = (owner, element, 3)
    bvh = native.SphereBVH(centers, radii, 2)
    try:
        parts = [
            (
                *bvh.nearest_hits(o[s], d[s], t_min[s], t_max[s], centers, labels, 1),
                bvh.occluded(o[s], d[s], t_min[s], t_max[s], 1),
            )
            for s in (slice(at, at + 4000) for at in range(0, count, 4000))
        ]
        expected = [np.concatenate(arrays) for arrays in zip(*parts, strict=True)]
        assert 0.1 < (expected[1] >= 0).mean() < 0.9
        for isa in native.supported_isas():
            for threads in (1, 2, 3, 7):
                got = (
                    *on_isa(isa, bvh.nearest_hits, o, d, t_min, t_max, centers, labels, threads),
                    on_isa(isa, bvh.occluded, o, d, t_min, t_max, threads=threads),
                )
                for at, (want, value) in enumerate(zip(expected, got, strict=True)):
                    assert bits(value).tobytes() == bits(want).tobytes(), (at, isa, threads)
    finally:
        bvh.close()


def test_the_row_scan_gives_numpy_s_largest_magnitude_and_shortest_row():
    """``native.rows_scan``, the one pass of ray validation, against numpy's
    ``max(max, -min)`` and ``einsum``: row by row (so the order of the three squares is
    numpy's on every row), over arrays with a tail of 1-3 rows, with squares that
    underflow, NaN, infinities, one row and none, and arrays scanned in blocks over
    several threads; None for what it cannot read."""
    from addon.geometry.tolerances import largest_magnitude

    def reference(rows):
        squared = np.einsum("ij,ij->i", rows, rows)
        return largest_magnitude(rows), float(np.min(squared, initial=np.inf))

    def same(a, b):  # equal values, NaN where numpy has NaN (0.0 for an empty array)
        return np.array_equal(a, b, equal_nan=True)

    rng = np.random.default_rng(43)
    rows = rng.normal(size=(2000, 3)) * rng.choice([1e-170, 1e-3, 1.0, 1e70], (2000, 1))
    differ = 0
    for row in rows:
        one = row[np.newaxis]
        assert same(native.rows_scan(one), reference(one)), row
        x, y, z = row
        differ += ((x * x + y * y) + z * z) != ((x * x + z * z) + y * y)
    assert differ > 100  # the order of the squares matters on these rows
    for count in (0, 1, 5, 6, 7, 1001, 4096):
        assert same(native.rows_scan(rows[:count]), reference(rows[:count])), count
    for value in (np.nan, np.inf, -np.inf):
        for at in (0, 1502, 5999):
            bad = rows.copy()
            bad.flat[at] = value
            got = native.rows_scan(bad)
            assert same(got, reference(bad)), (value, at)
            assert np.isnan(got[0]) if np.isnan(value) else got[0] == np.inf
    assert native.rows_scan(np.asfortranarray(rows)) is None
    assert native.rows_scan(np.ones((4, 3), dtype=np.float32)) is None
    # arrays of several blocks, scanned on 1, 2, 3 and 7 threads (more than the blocks)
    large = rng.normal(size=(200_001, 3))
    large[123_457] = (1e-200, 0.0, 3e-201)  # the shortest row, in the second block
    large[199_999, 2] = -7e60  # the largest magnitude, in the last block
    assert same(native.rows_scan(large), reference(large))
    for threads in (2, 3, 7):
        assert same(native.rows_scan(large, threads), reference(large)), threads
        for value in (np.nan, np.inf):
            bad = large.copy()
            bad[150_000, 1] = value
            assert same(native.rows_scan(bad, threads), reference(bad)), (value, threads)


# --- any hit --------------------------------------------------------------------------


@pytest.mark.parametrize("spheres", [3, 2000])
def test_occlusion_is_a_nearest_hit_within_the_interval(spheres):
    rng = np.random.default_rng(spheres)
    centers = rng.uniform(-10, 10, (spheres, 3))
    radii = rng.uniform(0.1, 2.0, spheres) * (3.0 if spheres < 10 else 1.0)
    o, d = random_rays(rng, 30000, 10.0)
    t_min, t_max = np.zeros(30000), rng.uniform(0.0, 20.0, 30000)
    nearest = cast(intersect_rays_spheres, o, d, centers, radii, t_min, t_max, name="numpy")
    for threads in (1, 2):
        occluded = native.occluded_rays_spheres(o, d, centers, radii, t_min, t_max, threads)
        np.testing.assert_array_equal(occluded, nearest.hit)
    assert 100 < nearest.hit.sum() < 29900


# --- backend selection and the library search ------------------------------------------


def test_set_backend_returns_the_previous_one():
    start = backend()
    assert set_backend("numpy") == start
    assert backend() == "numpy" and backend_status() == "numpy"
    assert set_backend("native") == "numpy"
    status = f"native ({native.platform_tag()}, {native.isa()})"
    assert backend() == "native" and backend_status() == status
    set_backend(start)
    with pytest.raises(ValueError, match="backend must be one of"):
        set_backend("embree")
    assert backend() == start


def run_python(code, **environment):
    env = {k: v for k, v in os.environ.items() if not k.startswith("CG_GEOMETRY_")}
    env.update(environment, PYTHONPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT
    )


def test_native_is_the_default_and_the_environment_chooses():
    code = "import addon.geometry as g; print(g.backend())"
    assert run_python(code).stdout.strip() == "native"
    assert run_python(code, CG_GEOMETRY_BACKEND="numpy").stdout.strip() == "numpy"
    assert run_python(code, CG_GEOMETRY_BACKEND="native").stdout.strip() == "native"


@pytest.mark.parametrize("library", ["missing.so", "not_a_library.so"])
def test_a_library_that_does_not_load_falls_back_to_numpy(tmp_path, library):
    path = tmp_path / library
    if library == "not_a_library.so":
        path.write_text("not a shared library")
    code = (
        "import numpy as np, addon.geometry as g\n"
        "print(g.backend()); print(g.backend_status())\n"
        "print(g.intersect_rays_spheres([0, 0, 0], [0, 0, 1], [0, 0, 5], 1.0).t)\n"
    )
    done = run_python(code, CG_GEOMETRY_NATIVE_LIB=str(path))
    assert done.returncode == 0 and not done.stderr, done.stderr
    name, status, t = done.stdout.strip().splitlines()
    assert name == "numpy" and t == "4.0"
    assert status == f"numpy (no native library for {native.platform_tag()})"
    code = "import addon.geometry as g; g.set_backend('native')"
    done = run_python(code, CG_GEOMETRY_NATIVE_LIB=str(path))
    assert "BackendUnavailableError" in done.stderr
    assert f"not available on {native.platform_tag()}" in done.stderr and str(path) in done.stderr
    done = run_python(
        "import addon.geometry as g; g.backend()",
        CG_GEOMETRY_NATIVE_LIB=str(path),
        CG_GEOMETRY_BACKEND="native",
    )
    assert "BackendUnavailableError" in done.stderr


def cpu_flags() -> set[str]:
    """The CPU's flags as Linux reports them (an independent reading of CPUID)."""
    info = Path("/proc/cpuinfo")
    if not info.exists():
        pytest.skip("needs /proc/cpuinfo (Linux)")
    return set(
        next(line for line in info.read_text().splitlines() if line.startswith("flags")).split()
    )


def test_avx2_runs_where_the_cpu_has_it_and_the_environment_forces_another():
    if native.platform_tag() != "linux-x64":
        pytest.skip("the variants are x86-64; this test reads /proc/cpuinfo")
    flags = cpu_flags()
    can = ["baseline"]
    if {"avx", "avx2", "bmi2", "popcnt"} <= flags:
        can.append("avx2")
        if {"avx512f", "avx512vl", "avx512bw", "avx512dq"} <= flags:
            can.append("avx512")
    assert native.supported_isas() == tuple(can)
    code = "import addon.geometry as g; print(g.native.isa()); print(g.backend_status())"
    default = "avx2" if "avx2" in can else "baseline"  # AVX-512 only when asked for
    assert run_python(code).stdout.split("\n")[0] == default
    for isa in can:
        done = run_python(code, CG_GEOMETRY_ISA=isa)
        assert done.stdout.splitlines() == [isa, f"native ({native.platform_tag()}, {isa})"]
    done = run_python(
        "import addon.geometry as g; print(g.backend_status())", CG_GEOMETRY_ISA="sse9"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == (
        "numpy (CG_GEOMETRY_ISA=sse9: the instruction set must be one of baseline, avx2, "
        "avx512, not 'sse9')"
    )


def test_set_isa_refuses_unknown_names_and_gives_the_previous_one():
    start = native.isa()
    with pytest.raises(ValueError, match="must be one of baseline, avx2, avx512"):
        native.set_isa("avx1024")
    assert native.set_isa("baseline") == start
    assert native.isa() == "baseline"
    assert native.set_isa(start) == "baseline"


class LibraryWithoutVariants:
    """The real library seen without its ISA entry points, as a library built before
    the variants (ABI 1 as well) is loaded."""

    def __init__(self, library):
        self._library = library

    def __getattr__(self, name):
        if not name.startswith("cg_") or name.startswith(("cg_isa_", "cg_cpu_")):
            raise AttributeError(name)
        return getattr(self._library, name)


def test_a_library_without_the_variants_runs_baseline_and_says_so(monkeypatch):
    old = LibraryWithoutVariants(native.load())
    native._bind_isa(old)
    monkeypatch.setattr(native, "_loaded", lambda: (old, None))
    assert native.isa() == "baseline" and native.supported_isas() == ("baseline",)
    previous = set_backend("native")
    try:
        status = f"native ({native.platform_tag()}, baseline: this library has no ISA variants)"
        assert backend_status() == status
    finally:
        set_backend(previous)
    assert native.set_isa("baseline") == "baseline"
    with pytest.raises(native.NativeError, match="has no avx2 variant"):
        native.set_isa("avx2")


def test_unavailable_native_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(native, "load", lambda: None)
    monkeypatch.setattr(native, "load_error", lambda: "no native library for plan9-x64 (...)")
    with pytest.raises(BackendUnavailableError, match="not available on"):
        set_backend("native")


# --- checks before and inside the native call ------------------------------------------


def test_wrappers_refuse_arrays_of_the_wrong_kind():
    o, d = np.zeros((4, 3)), np.ones((4, 3))
    centers, radii = np.zeros((2, 3)), np.ones(2)
    t_min, t_max = np.zeros(4), np.full(4, np.inf)
    bad = [
        (o.astype(np.float32), d, centers, radii, t_min, t_max),
        (np.asfortranarray(np.zeros((4, 3))), d, centers, radii, t_min, t_max),
        (o, d[:3], centers, radii, t_min, t_max),
        (o, d, centers, radii[:1], t_min, t_max),
        (o, d, centers, radii, t_min[:2], t_max),
        (o, d, centers.ravel(), radii, t_min, t_max),
    ]
    for arguments in bad:
        with pytest.raises(TypeError, match="C-contiguous"):
            native.nearest_sphere_hits(*arguments)
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        native.nearest_sphere_hits(o, d, centers, radii, t_min, t_max, threads=0)
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        intersect_rays_spheres(o, d, centers, radii, threads=-2)
    with pytest.raises(TypeError, match="C-contiguous"):
        native.sphere_hit_geometry(o, d, centers, t_min, np.zeros(4, dtype=np.int32))


def test_c_entry_points_check_sizes_and_pointers():
    library = native.load()
    null = ctypes.POINTER(ctypes.c_double)()
    assert library.cg_abi_version() == native.ABI_VERSION
    assert library.cg_processor_count() >= 1
    brute = library.cg_spheres_nearest_brute
    assert brute(-1, null, null, null, null, 0, null, null, null, None, 1) == -1
    assert brute(1, null, null, null, null, 0, null, null, null, None, 1) == -2
    assert library.cg_bvh_build_threads(0, null, null, 1) is None
    assert library.cg_bvh_build_threads(1, null, null, 2) is None
    assert library.cg_quadrics_nearest(2, null, null, null, null, -5, null, null, None, 1) == -1
    value = ctypes.c_double()
    assert library.cg_rows_scan(-1, null, ctypes.byref(value), ctypes.byref(value), 2) == -1
    assert library.cg_rows_scan(1, null, ctypes.byref(value), ctypes.byref(value), 2) == -2
    assert library.cg_rows_scan(0, null, ctypes.byref(value), None, 1) == -2
    one = np.zeros((1, 3))
    t, index = np.array([1.0]), np.array([7], dtype=np.int64)  # index beyond the spheres
    point = np.empty((1, 3))
    p = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    status = library.cg_spheres_hit_geometry(
        1,
        p(one),
        p(one),
        p(t),
        index.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)),
        1,
        p(one),
        p(point),
        p(point),
        1,
    )
    assert status == -1
    bvh = native.SphereBVH(one, np.ones(1), 1)
    try:
        rays = [p(one), p(one), 1, p(t), p(t)]
        out = [p(t), index.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)), p(point), p(point)]
        hits = library.cg_bvh_nearest_hits
        assert hits(bvh._handle, 1, *rays, null, None, None, 0, *out, None, None, None, 1) == -2
        labels = [index.ctypes.data_as(ctypes.POINTER(ctypes.c_int64))] * 2
        assert hits(bvh._handle, 1, *rays, p(one), *labels, 0, *out, None, None, None, 1) == -2
        assert hits(bvh._handle, -1, *rays, p(one), None, None, 0, *out, None, None, None, 1) == -1
        two_pairs = [p(one), p(one), 2, p(t), p(t)]  # neither one pair nor one per ray
        assert (
            hits(bvh._handle, 1, *two_pairs, p(one), None, None, 0, *out, None, None, None, 1) == -1
        )
        hit = np.empty(1, dtype=np.uint8).ctypes.data_as(ctypes.POINTER(ctypes.c_uint8))
        assert library.cg_bvh_occluded_bounds(bvh._handle, 1, *two_pairs, hit, 1) == -1
    finally:
        bvh.close()
