# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Several rays in flight on one thread: the 8-wide traversal (bvh8_kernel.h) walks the
rays of a run a few at a time, one step of each in turn, a finished ray handing its slot
to the next. Each ray must still get exactly its own answer: numpy's bits for the nearest
hit, numpy's hit within the interval for occlusion, on every instruction set this CPU
runs, whatever its neighbours in the run do.

The rays here finish at very different depths side by side (a ray that misses the root
beside one that crosses the whole scene, one from inside a sphere, empty and zero-length
intervals), in runs of 1, 2, 3, 4, 5, 7 and more rays, with per-ray ``t_min``/``t_max``
and with one interval for all; on trees walked in the rays' order (1,000 spheres), in a
sorted order (20,000), and over 2^19 spheres, where leaves wait on the stack.
"""

import numpy as np
import pytest
from isa_helpers import on_isa

from addon.geometry import RayScene, intersect_rays_spheres, native, set_backend

RUNS = (1, 2, 3, 4, 5, 7, 64, 301)
DUPLICATES = 200  # the last spheres repeat the first: ties go to the lowest index


def bits(array):
    return np.asarray(array).view(np.int64)


def numpy_hits(o, d, centers, radii, t_min, t_max):
    previous = set_backend("numpy")
    try:
        return intersect_rays_spheres(o, d, centers, radii, t_min, t_max)
    finally:
        set_backend(previous)


def spheres(rng, count):
    """``count`` spheres in a 20-unit cube, about as dense whatever the count, the last
    DUPLICATES the same as the first."""
    radius = 0.6 * (1000 / count) ** (1 / 3)
    centers = rng.uniform(-10, 10, (count, 3))
    radii = rng.uniform(0.15, 1.0, count) * radius
    centers[-DUPLICATES:], radii[-DUPLICATES:] = centers[:DUPLICATES], radii[:DUPLICATES]
    return centers, radii


def rays_of_every_depth(rng, centers, count):
    """Rays in turn: a miss far beside the scene, one across the whole scene aimed at a
    far sphere, one from the centre of a duplicated sphere, a random one; their intervals in turn open,
    per-ray, empty (``t_min > t_max``), zero-length at 0, and open again."""
    o = rng.uniform(-10, 10, (count, 3))
    d = rng.normal(size=(count, 3))
    kind = np.arange(count) % 4
    far = kind == 0
    o[far] = o[far] + np.array([60.0, 0.0, 0.0])
    d[far] = np.abs(d[far]) * np.array([1.0, 0.1, 0.1])  # away from the scene
    across = kind == 1
    o[across] = rng.uniform(-1, 1, (across.sum(), 3)) + np.array([-14.0, 0.0, 0.0])
    d[across] = centers[rng.integers(0, len(centers), across.sum())] - o[across]
    inside = kind == 2
    o[inside] = centers[rng.integers(0, DUPLICATES, inside.sum())]
    interval = np.arange(count) // 4 % 5
    t_min, t_max = np.zeros(count), np.full(count, np.inf)
    chosen = interval == 1
    t_min[chosen] = rng.uniform(0.0, 0.5, chosen.sum())
    t_max[chosen] = t_min[chosen] + rng.uniform(0.0, 1.5, chosen.sum())
    chosen = interval == 2
    t_min[chosen], t_max[chosen] = 1.0, 0.5
    t_max[interval == 3] = 0.0
    return o, d, t_min, t_max


@pytest.fixture(scope="module", params=[1000, 20_000, 530_000], ids=lambda n: f"{n}spheres")
def scene(request):
    rng = np.random.default_rng(request.param)
    centers, radii = spheres(rng, request.param)
    o, d, t_min, t_max = rays_of_every_depth(rng, centers, 400 if request.param > 100_000 else 1200)
    reference = numpy_hits(o, d, centers, radii, t_min, t_max)
    bvh = native.SphereBVH(centers, radii, 1)
    yield centers, radii, bvh, (o, d, t_min, t_max), reference
    bvh.close()


def test_the_rays_have_every_depth(scene):
    """Not a trivial batch: the rays beside the scene and the empty or zero-length
    intervals miss, the rays from a centre or aimed at one across the scene with an
    open interval all hit, and some hits are on the duplicated spheres."""
    *_, (_, _, t_min, _), reference = scene
    kind, interval = np.arange(len(t_min)) % 4, np.arange(len(t_min)) // 4 % 5
    assert not reference.hit[kind == 0].any()
    assert not reference.hit[(interval == 2) | (interval == 3)].any()
    assert reference.hit[(kind == 2) & (interval == 0)].all()
    assert reference.hit[(kind == 1) & (interval == 0)].all()
    assert 0.2 < reference.hit.mean() < 0.8
    assert (reference.index[reference.hit] < DUPLICATES).any()


@pytest.mark.parametrize("isa", native.supported_isas())
def test_runs_of_any_length_give_numpy_bits(scene, isa):
    """Runs of 1, 2, 3, ... rays (per-ray intervals: one run per thread), from each start
    in the batch so every kind of ray meets every slot, on one thread and two."""
    *_, bvh, (o, d, t_min, t_max), reference = scene
    for run in RUNS:
        for start in range(0, len(d) - run + 1, max(run, 97)):
            rows = slice(start, start + run)
            for threads in (1, 2):
                t, index = on_isa(
                    isa, bvh.nearest, o[rows], d[rows], t_min[rows], t_max[rows], threads=threads
                )
                np.testing.assert_array_equal(bits(t), bits(reference.t[rows]), err_msg=f"{run}")
                np.testing.assert_array_equal(index, reference.index[rows], err_msg=f"{run}")
                occluded = on_isa(
                    isa, bvh.occluded, o[rows], d[rows], t_min[rows], t_max[rows], threads=threads
                )
                np.testing.assert_array_equal(occluded, reference.hit[rows], err_msg=f"{run}")


@pytest.mark.parametrize("isa", native.supported_isas())
def test_the_ray_scene_gives_numpy_bits_with_either_kind_of_interval(scene, isa):
    """Through RayScene, per-ray intervals and one interval for every ray (runs of
    gathered rays), on the whole batch: nearest hits and occlusion."""
    centers, radii, _, (o, d, t_min, t_max), reference = scene
    ray_scene = RayScene.from_spheres(centers, radii, threads=1)
    hits = on_isa(isa, ray_scene.intersect, o, d, t_min, t_max, threads=1)
    np.testing.assert_array_equal(bits(hits.t), bits(reference.t))
    np.testing.assert_array_equal(hits.index, reference.index)
    occluded = on_isa(isa, ray_scene.occluded, o, d, t_min, t_max, threads=2)
    np.testing.assert_array_equal(occluded, reference.hit)
    one = numpy_hits(o, d, centers, radii, 0.25, 6.0)
    assert 0.1 < one.hit.mean() < 0.9
    for count in (1, 3, len(d)):
        hits = on_isa(isa, ray_scene.intersect, o[:count], d[:count], 0.25, 6.0, threads=1)
        np.testing.assert_array_equal(bits(hits.t), bits(one.t[:count]))
        np.testing.assert_array_equal(hits.index, one.index[:count])
        occluded = on_isa(isa, ray_scene.occluded, o[:count], d[:count], 0.25, 6.0, threads=1)
        np.testing.assert_array_equal(occluded, one.hit[:count])
