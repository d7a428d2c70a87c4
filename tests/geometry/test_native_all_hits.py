# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The native all-hits kernels against the numpy reference: the same ragged result, bit
for bit (offsets, ``t`` as bit patterns, index, entering), on one thread and two.

Scenes: random ones drawn by hypothesis (scales, intervals, ``max_hits``), rays starting
inside spheres, grazing and tangent rays, duplicate spheres (ties), 100,000-sphere
clouds (the BVH path), and the checks of the wrapper and of the C entry points.
"""

import ctypes

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from addon.geometry import intersect_rays_spheres, native, queries, set_backend
from addon.geometry.errors import GeometryError

FIELDS = ("offsets", "t", "index", "entering")


def bits(array):
    return array.view(np.int64) if array.dtype == np.float64 else array


def assert_same_hits(o, d, centers, radii, t_min=0.0, t_max=np.inf, max_hits=None):
    """numpy and native (1 and 2 threads) give the same bits; returns the numpy result."""
    count = len(o)
    low = np.broadcast_to(np.asarray(t_min, np.float64), count).copy()
    high = np.broadcast_to(np.asarray(t_max, np.float64), count).copy()
    arrays = [np.ascontiguousarray(a, np.float64) for a in (o, d, centers, radii)]
    reference = queries.all_hits_numpy(*arrays, low, high, max_hits)
    for threads in (1, 2):
        result = native.all_hits_rays_spheres(*arrays, low, high, max_hits, threads)
        for field, got in zip(FIELDS, result, strict=True):
            expected = getattr(reference, field)
            assert got.dtype == expected.dtype, field
            assert np.array_equal(bits(got), bits(expected)), (field, threads)
    return reference


def random_rays(rng, count, spread):
    return rng.uniform(-spread, spread, (count, 3)), rng.normal(size=(count, 3))


@settings(deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    rays=st.integers(1, 200),
    spheres=st.integers(0, 300),
    scale=st.sampled_from([1e-6, 1.0, 1e6]),
    t_min=st.sampled_from([0.0, -np.inf, 0.5]),
    max_hits=st.sampled_from([None, 0, 1, 2, 5]),
)
def test_random_scenes_are_bit_identical(seed, rays, spheres, scale, t_min, max_hits):
    rng = np.random.default_rng(seed)
    centers = rng.normal(size=(spheres, 3)) * 5 * scale
    radii = rng.uniform(0.05, 3.0, spheres) * scale
    o, d = random_rays(rng, rays, 8 * scale)
    t_max = rng.uniform(1, 50, rays) * scale
    assert_same_hits(o, d, centers, radii, t_min * scale, t_max, max_hits)


def test_rays_inside_spheres_grazing_and_tangent_rays():
    rng = np.random.default_rng(21)
    centers, radii = rng.uniform(-5, 5, (300, 3)), rng.uniform(0.2, 1.5, 300)
    home = rng.integers(0, 300, 3000)
    inside = centers[home] + rng.normal(size=(3000, 3)) * 0.05
    hits = assert_same_hits(inside, rng.normal(size=(3000, 3)), centers, radii)
    ray = np.repeat(np.arange(3000), hits.counts())
    own = hits.index == home[ray]  # the sphere a ray starts in: left once, never entered
    assert np.bincount(ray[own], minlength=3000).tolist() == [1] * 3000
    assert not hits.entering[own].any()
    k = rng.integers(0, 300, 3000)
    d = rng.normal(size=(3000, 3))
    side = np.cross(d, rng.normal(size=(3000, 3)))
    side /= np.linalg.norm(side, axis=1)[:, None]
    factor = 1.0 + rng.choice([-1e-15, 0.0, 1e-15], 3000)
    o = centers[k] + side * (radii[k] * factor)[:, None] - 20 * d
    for max_hits in (None, 1, 2):
        assert_same_hits(o, d, centers, radii, max_hits=max_hits)
    # exactly tangent: the same t twice, entering then leaving
    tangent = assert_same_hits(np.array([[0.0, 1.0, -5.0]]), [[0.0, 0.0, 1.0]], [[0, 0, 0]], [1.0])
    assert tangent.t.tolist() == [5.0, 5.0] and tangent.entering.tolist() == [True, False]


def test_duplicate_spheres_list_every_copy_by_index():
    centers = np.tile([[0.0, 0.0, 5.0], [0.0, 0.0, 9.0]], (20, 1))
    d = np.random.default_rng(3).normal(size=(300, 3)) * 0.05 + [0, 0, 1]
    hits = assert_same_hits(np.zeros((300, 3)), d, centers, np.ones(40))
    ray = hits.of_ray(0)
    assert ray.index[:20].tolist() == list(range(0, 40, 2))
    assert ray.entering[:20].all() and ray.t[0] == ray.t[19]
    limited = assert_same_hits(np.zeros((300, 3)), d, centers, np.ones(40), max_hits=3)
    assert limited.counts().tolist() == [3] * 300 and limited.index[:3].tolist() == [0, 2, 4]


def test_clouds_of_100k_spheres_go_through_the_bvh():
    rng = np.random.default_rng(17)
    centers, radii = rng.uniform(-10, 10, (100_000, 3)), rng.uniform(0.01, 0.1, 100_000)
    o, d = random_rays(rng, 150, 10.0)
    camera = np.tile([0.0, -30.0, 0.0], (150, 1))
    aimed = centers[rng.integers(0, 100_000, 150)] - camera
    for origins, directions in ((o, d), (camera, aimed)):
        for max_hits in (None, 0, 1, 7):
            hits = assert_same_hits(origins, directions, centers, radii, max_hits=max_hits)
            if max_hits is None:
                assert hits.counts().mean() > 2 and hits.counts().max() >= 8
    nearest = intersect_rays_spheres(camera, aimed, centers, radii)
    hits = assert_same_hits(camera, aimed, centers, radii, 0.0, np.inf, 1)
    assert np.array_equal(bits(hits.t), bits(nearest.t[nearest.hit]))
    assert np.array_equal(hits.index, nearest.index[nearest.hit])


def test_the_public_function_runs_the_native_kernels(monkeypatch):
    calls = []
    kernel = native.all_hits_rays_spheres
    monkeypatch.setattr(native, "all_hits_rays_spheres", lambda *a: calls.append(a) or kernel(*a))
    previous = set_backend("native")
    try:
        hits = queries.all_hits_rays_spheres([0, 0, 0], [0, 0, 1], [[0, 0, 5], [0, 0, 9]], 1.0)
    finally:
        set_backend(previous)
    assert len(calls) == 1 and hits.t.tolist() == [4.0, 6.0, 8.0, 10.0]
    with pytest.raises(GeometryError, match="max_hits is -1"):
        queries.all_hits_rays_spheres([0, 0, 0], [0, 0, 1], [0, 0, 5], 1.0, max_hits=-1)


# --- checks before and inside the native call ------------------------------------------


def test_the_wrapper_refuses_bad_arrays_and_max_hits():
    o, d = np.zeros((4, 3)), np.ones((4, 3))
    centers, radii = np.zeros((2, 3)), np.ones(2)
    t_min, t_max = np.zeros(4), np.full(4, np.inf)
    for arguments in [
        (o.astype(np.float32), d, centers, radii, t_min, t_max),
        (o, d[:3], centers, radii, t_min, t_max),
        (o, d, centers, radii[:1], t_min, t_max),
        (o, d, centers, radii, t_min, t_max[:3]),
    ]:
        with pytest.raises(TypeError, match="C-contiguous"):
            native.all_hits_rays_spheres(*arguments)
    for max_hits in (-1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="max_hits must be"):
            native.all_hits_rays_spheres(o, d, centers, radii, t_min, t_max, max_hits)
    with pytest.raises(ValueError, match="threads must be"):
        native.all_hits_rays_spheres(o, d, centers, radii, t_min, t_max, None, 0)


def _pointer(array):
    kind = {np.float64: ctypes.c_double, np.int64: ctypes.c_int64, np.uint8: ctypes.c_uint8}
    return array.ctypes.data_as(ctypes.POINTER(kind[array.dtype.type]))


def test_c_entry_points_check_sizes_pointers_and_offsets():
    library = native.load()
    o, d = np.zeros((2, 3)), np.array([[0.0, 0, 1], [0, 0, -1]])
    low, high = np.zeros(2), np.full(2, np.inf)
    centers, radii = np.array([[0.0, 0, 5], [0, 0, -9]]), np.ones(2)
    rays = (2, *(_pointer(a) for a in (o, d, low, high)), 2, _pointer(centers), _pointer(radii))
    counts = np.zeros(2, dtype=np.int64)
    null = ctypes.POINTER(ctypes.c_double)()
    count = library.cg_spheres_all_hits_count
    assert count(None, -1, null, null, null, null, 0, null, null, -1, None, 1) == -1
    assert count(None, 1, null, null, null, null, 0, null, null, -1, None, 1) == -2
    assert count(None, *rays[:5], -3, null, null, -1, _pointer(counts), 1) == -1
    assert count(None, *rays, -1, None, 1) == -2
    assert count(None, *rays, -1, _pointer(counts), 1) == 0 and counts.tolist() == [2, 2]

    t, index, entering = np.empty(4), np.empty(4, np.int64), np.empty(4, np.uint8)
    outputs = (_pointer(t), _pointer(index), _pointer(entering), 1)

    def fill(offsets, capacity=4, max_hits=-1):
        offsets = np.array(offsets, dtype=np.int64)
        return library.cg_spheres_all_hits_fill(
            None, *rays, max_hits, _pointer(offsets), capacity, *outputs
        )

    assert fill([0, 2, 4]) == 0
    assert t.tolist() == [4.0, 6.0, 8.0, 10.0] and entering.tolist() == [1, 0, 1, 0]
    assert index.tolist() == [0, 0, 1, 1]
    assert fill([0, 2, 4], capacity=3) == -1  # beyond the arrays
    assert fill([1, 2, 4]) == -1  # not starting at 0
    assert fill([0, 3, 2]) == -1  # decreasing
    assert fill([0, 1, 4]) == -1  # not the counted hits
    assert fill([0, 1, 2], max_hits=1) == 0 and t[:2].tolist() == [4.0, 8.0]
    assert library.cg_spheres_all_hits_fill(None, *rays, -1, None, 4, *outputs) == -2
