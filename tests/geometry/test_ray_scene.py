# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""geometry.RayScene: a scene built once, against the one-shot functions and mpmath.

- Every query of a scene of spheres, ellipsoids, quadrics and points gives the bits of
  the one-shot functions (``cast_scene``, ``scene_occluded``, ``scene_all_hits``,
  ``intersect_rays_spheres``, ...), on both backends, and the two backends give the
  same bits; the nearest sphere hits agree with roots at 50 digits (mpmath).
- Four Python threads querying one scene at once, and a pickled and loaded scene, give
  the bits of one thread and of the original.
- A closed scene, arrays of the wrong shape or dtype, NaN: clear errors.
"""

import math
import pickle
import threading
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from multiprocessing import get_context

import mpmath
import numpy as np
import pytest

from addon.geometry import (
    EllipsoidGroup,
    NonFiniteInputError,
    PointGroup,
    QuadricGroup,
    RayScene,
    SceneClosedError,
    SceneHits,
    SceneSurfaces,
    SphereGroup,
    cast_scene,
    cylinder,
    intersect_rays_quadrics,
    intersect_rays_spheres,
    set_backend,
)
from addon.geometry.errors import DegenerateGeometryError, GeometryError
from addon.geometry.queries import (
    all_hits_rays_spheres,
    occluded_rays_spheres,
    scene_all_hits,
    scene_occluded,
)
from addon.geometry.rays import RayHits

pytestmark = pytest.mark.usefixtures("each_backend")

mpmath.mp.dps = 50

HIT_FIELDS = ("t", "index", "point", "normal", "group", "owner", "element")
ALL_HIT_FIELDS = ("offsets", "t", "group", "index", "owner", "element", "entering")


def assert_same_bits(a, b, fields):
    for name in fields:
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        assert x.dtype == y.dtype and x.shape == y.shape, name
        assert x.tobytes() == y.tobytes(), name


def rays(seed: int, count: int, spread: float = 8.0):
    rng = np.random.default_rng(seed)
    origins = rng.uniform(-spread, spread, (count, 3))
    targets = rng.uniform(-4, 4, (count, 3))
    return origins, targets - origins


def sphere_cloud(seed: int, count: int):
    rng = np.random.default_rng(seed)
    return rng.uniform(-5, 5, (count, 3)), rng.uniform(0.2, 0.8, count)


@dataclass(frozen=True, eq=False)
class LocalPoints(SphereGroup):
    """A point-cloud group of a class pickle cannot find (as the Blender side's is,
    without bpy): the scene must keep its points as a core PointGroup."""

    kind: str = field(default="point", init=False)


def mixed_surfaces():
    """Spheres (enough for a BVH), an ellipsoid, a clipped cylinder and a point cloud."""
    centers, radii = sphere_cloud(1, 300)
    stretch = np.diag([2.0, 0.5, 1.0, 1.0])
    stretch[:3, 3] = (1.0, 2.0, -1.0)
    points, point_radii = sphere_cloud(2, 200)
    tube = cylinder(0.7, z_range=(-2, 2)).transformed(np.diag([1.0, 1.0, 1.0, 1.0]))
    return SceneSurfaces(
        spheres=SphereGroup(centers, radii),
        ellipsoids=EllipsoidGroup([stretch], owner=[300]),
        extra=(
            QuadricGroup([tube], owner=[301]),
            LocalPoints(points, point_radii * 0.3, owner=np.full(200, 302), element=np.arange(200)),
        ),
    )


# --- the same bits as the one-shot functions ----------------------------------------------


def test_intersect_and_occluded_give_the_bits_of_the_one_shot_functions(each_backend):
    surfaces = mixed_surfaces()
    scene = RayScene(surfaces)
    origins, directions = rays(3, 3000)
    t_min = np.random.default_rng(4).uniform(0, 0.5, len(origins))
    hits = scene.intersect(origins, directions, t_min, 30.0, threads=2)
    assert_same_bits(hits, cast_scene(surfaces, origins, directions, t_min, 30.0), HIT_FIELDS)
    assert set(np.unique(hits.group)) == {-1, 0, 1, 2, 3}  # every kind is hit somewhere
    occluded = scene.occluded(origins, directions, t_min, 30.0)
    np.testing.assert_array_equal(occluded, hits.index >= 0)
    np.testing.assert_array_equal(
        occluded, scene_occluded(surfaces, origins, directions, t_min, 30.0)
    )


@pytest.mark.parametrize("spheres", [0, 1000, 20_000])
def test_a_scalar_interval_gives_the_bits_of_one_bound_per_ray(spheres, each_backend):
    """Scalar bounds (read natively as one interval for every ray) against the same
    bounds given per ray: every query, on a scene of spheres (1,000: the rays in their
    order; 20,000: in the sorted order of large trees) and on the mixed scene (0)."""
    if spheres:
        rng = np.random.default_rng(spheres)
        centers = rng.uniform(-5, 5, (spheres, 3))
        surfaces = SceneSurfaces(
            spheres=SphereGroup(centers, rng.uniform(0.05, 0.3, spheres) * (1000 / spheres) ** 0.5)
        )
    else:
        surfaces = mixed_surfaces()
    scene = RayScene(surfaces)
    origins, directions = rays(5, 3000)
    low, high = np.full(3000, 0.25), np.full(3000, 6.0)
    for bounds in ((0.25, 6.0), (np.float32(0.25), 6)):
        hits = scene.intersect(origins, directions, *bounds)
        assert_same_bits(hits, scene.intersect(origins, directions, low, high), HIT_FIELDS)
        assert 300 < hits.hit.sum() < 2900
        np.testing.assert_array_equal(scene.occluded(origins, directions, *bounds), hits.hit)
        np.testing.assert_array_equal(
            scene.occluded(origins, directions, *bounds, threads=2), hits.hit
        )
        assert_same_bits(
            scene.all_hits(origins[:300], directions[:300], *bounds, max_hits=4),
            scene.all_hits(origins[:300], directions[:300], low[:300], high[:300], max_hits=4),
            ALL_HIT_FIELDS,
        )
    with pytest.raises(NonFiniteInputError, match="t_max is NaN"):
        scene.occluded(origins, directions, 0.0, np.nan)


def blank_hits(count: int) -> SceneHits:
    """A SceneHits of ``count`` rays filled with values no query gives (1.5, 7)."""
    return SceneHits(
        np.full(count, 1.5), np.full(count, 7), np.full((count, 3), 1.5),
        np.full((count, 3), 1.5), *(np.full(count, 7) for _ in range(3)),
    )  # fmt: skip


@pytest.mark.parametrize("spheres", [0, 3, 1000, 20_000, -1])
def test_intersect_into_out_gives_the_bits_of_new_arrays(spheres, each_backend):
    """``out=`` (a blank SceneHits, then the previous result) is filled in place, keeps
    its arrays and holds the bits of a call without it: on few spheres (3, no BVH), on a
    BVH in the rays' order (1,000) and in the sorted order of large trees (20,000), on the
    mixed scene (0: later groups update the first group's hits) and an empty one (-1)."""
    if spheres > 0:
        centers, radii = sphere_cloud(spheres, spheres)
        surfaces = SceneSurfaces(
            spheres=SphereGroup(centers, radii * (1000 / max(spheres, 1000)) ** 0.5)
        )
    else:
        surfaces = mixed_surfaces() if spheres == 0 else SceneSurfaces()
    scene = RayScene(surfaces)
    out = blank_hits(3000)
    buffers = [id(value) for value in vars(out).values()]
    for seed, bounds in ((6, (0.0, np.inf)), (7, (np.linspace(0, 1, 3000), 9.0))):
        origins, directions = rays(seed, 3000)
        for threads in (1, 2):
            expected = scene.intersect(origins, directions, *bounds, threads=threads)
            got = scene.intersect(origins, directions, *bounds, threads=threads, out=out)
            assert got is out and [id(value) for value in vars(got).values()] == buffers
            assert_same_bits(got, expected, HIT_FIELDS)
    assert bool(0 < out.hit.sum() < 3000) is (spheres >= 0)


def test_a_bad_out_raises_a_clear_error_and_is_left_as_it_was(each_backend):
    scene = RayScene.from_spheres(*sphere_cloud(20, 1000))
    origins, directions = rays(21, 50)
    good = blank_hits(50)

    def changed(field, value):
        return SceneHits(**{**vars(good), field: value})

    read_only = np.full(50, 7)
    read_only.flags.writeable = False
    bad = [
        ((1.0, 2.0), TypeError, "out must be a SceneHits"),
        (RayHits(good.t, good.index, good.point, good.normal), TypeError, "SceneHits"),
        (blank_hits(49), ValueError, r"out.t must be a float64 array of shape \(50,\)"),
        (changed("t", good.t.astype(np.float32)), ValueError, "out.t must be a float64"),
        (changed("owner", None), ValueError, "out.owner must be a int64"),
        (changed("group", good.group.astype(np.int32)), ValueError, "out.group"),
        (changed("point", np.asfortranarray(good.point)), ValueError, "out.point must be C-con"),
        (changed("element", read_only), ValueError, "out.element must be C-contiguous and wr"),
        (changed("element", good.owner), ValueError, "out.owner shares memory with out.eleme"),
        (changed("normal", good.point), ValueError, "out.point shares memory with out.normal"),
        (changed("point", origins), ValueError, "out.point shares memory with the rays"),
    ]
    before = [value.tobytes() for value in vars(good).values()]
    for out, error, match in bad:
        with pytest.raises(error, match=match):
            scene.intersect(origins, directions, out=out)
    assert [value.tobytes() for value in vars(good).values()] == before
    with pytest.raises(ValueError, match="not a single ray"):
        scene.intersect([0, 0, 0], [0, 0, 1], out=blank_hits(1))
    with pytest.raises(NonFiniteInputError):  # bad rays: out is not touched either
        scene.intersect(np.full((50, 3), np.nan), directions, out=good)
    assert [value.tobytes() for value in vars(good).values()] == before
    # the rays themselves stay as they were when out is good
    copy = origins.copy()
    scene.intersect(origins, directions, out=good)
    assert origins.tobytes() == copy.tobytes()


def test_intersect_is_the_nearest_of_each_kind_s_own_function(each_backend):
    """The scene's nearest hit, rebuilt here from each group's own kernel: the least
    ``t`` over the groups, the earlier group on a tie."""
    surfaces = mixed_surfaces()
    origins, directions = rays(31, 2000)
    spheres, ellipsoids, (quadrics, points) = surfaces.spheres, surfaces.ellipsoids, surfaces.extra
    per_group = [
        intersect_rays_spheres(origins, directions, spheres.centers, spheres.radii),
        ellipsoids.intersect(origins, directions, np.zeros(2000), np.full(2000, np.inf)),
        intersect_rays_quadrics(origins, directions, quadrics.quadrics),
        intersect_rays_spheres(origins, directions, points.centers, points.radii),
    ]
    t = np.stack([hits.t for hits in per_group])
    winner = np.argmin(t, axis=0)  # the first group among equal t
    rows = np.arange(2000)
    hits = RayScene(surfaces).intersect(origins, directions)
    hit = np.isfinite(t[winner, rows])
    np.testing.assert_array_equal(hits.group, np.where(hit, winner, -1))
    np.testing.assert_array_equal(hits.t, t[winner, rows])
    index = np.stack([h.index for h in per_group])[winner, rows]
    np.testing.assert_array_equal(hits.index, np.where(hit, index, -1))
    normal = np.stack([h.normal for h in per_group])[winner, rows]
    np.testing.assert_array_equal(hits.normal[hit], normal[hit])
    owner = np.array([spheres.owner[0] * 0 + 300, 301, 302])  # ellipsoid, quadric, points
    expected_owner = np.where(winner == 0, index, owner[np.maximum(winner - 1, 0)])
    np.testing.assert_array_equal(hits.owner, np.where(hit, expected_owner, -1))
    assert np.all(np.bincount(winner[hit], minlength=4) > 0)


def test_sphere_queries_give_the_bits_of_the_sphere_functions(each_backend):
    centers, radii = sphere_cloud(5, 1000)
    scene = RayScene.from_spheres(centers, radii)
    origins, directions = rays(6, 4000)
    hits = scene.intersect(origins, directions)
    assert_same_bits(
        hits, intersect_rays_spheres(origins, directions, centers, radii), HIT_FIELDS[:4]
    )
    np.testing.assert_array_equal(hits.owner, hits.index)
    np.testing.assert_array_equal(
        scene.occluded(origins, directions, t_max=2.0),
        occluded_rays_spheres(origins, directions, centers, radii, t_max=2.0),
    )
    every = scene.all_hits(origins, directions, max_hits=5)
    assert_same_bits(
        every,
        all_hits_rays_spheres(origins, directions, centers, radii, max_hits=5),
        ("offsets", "t", "index", "entering"),
    )


def test_all_hits_of_each_ray_are_the_single_ray_hits_and_start_at_the_nearest(each_backend):
    surfaces = mixed_surfaces()
    scene = RayScene(surfaces)
    origins, directions = rays(7, 60)
    every = scene.all_hits(origins, directions)
    nearest = scene.intersect(origins, directions)
    counts = every.counts()
    assert counts.max() >= 4 and np.any(counts == 0)
    for ray in range(len(origins)):
        one = scene_all_hits(surfaces, origins[ray], directions[ray])
        assert_same_bits(every.of_ray(ray), one, (*ALL_HIT_FIELDS[1:], "point", "normal"))
    first = every.offsets[:-1][counts > 0]
    hit = counts > 0
    np.testing.assert_array_equal(every.t[first], nearest.t[hit])
    np.testing.assert_array_equal(every.group[first], nearest.group[hit])
    np.testing.assert_array_equal(every.owner[first], nearest.owner[hit])
    np.testing.assert_array_equal(every.normal[first], nearest.normal[hit])
    limited = scene.all_hits(origins, directions, max_hits=2)
    np.testing.assert_array_equal(limited.counts(), np.minimum(counts, 2))


def reference_roots(origin, direction, centers, radii):
    """Every root ``t >= 0`` over every sphere, ascending, at 50 digits."""
    o, d = ([mpmath.mpf(float(x)) for x in v] for v in (origin, direction))
    roots = []
    for center, radius in zip(centers, radii, strict=True):
        f = [o[i] - mpmath.mpf(float(center[i])) for i in range(3)]
        a = sum(x * x for x in d)
        b = -sum(f[i] * d[i] for i in range(3))
        disc = b * b - a * (sum(x * x for x in f) - mpmath.mpf(float(radius)) ** 2)
        if disc >= 0:
            roots += [
                t for t in ((b - mpmath.sqrt(disc)) / a, (b + mpmath.sqrt(disc)) / a) if t >= 0
            ]
    return sorted(roots)


def test_sphere_hits_match_50_digit_roots(each_backend):
    centers, radii = sphere_cloud(8, 40)
    scene = RayScene.from_spheres(centers, radii)
    origins, directions = rays(9, 150)
    hits = scene.intersect(origins, directions)
    every = scene.all_hits(origins, directions)
    for ray in range(len(origins)):
        expected = [
            float(t) for t in reference_roots(origins[ray], directions[ray], centers, radii)
        ]
        assert hits.index[ray] == (-1 if not expected else hits.index[ray])
        if expected:
            assert math.isclose(hits.t[ray], expected[0], rel_tol=1e-12, abs_tol=1e-12)
        np.testing.assert_allclose(every.of_ray(ray).t, expected, rtol=1e-12, atol=1e-12)
    assert 20 < np.count_nonzero(hits.index >= 0) < len(origins)


def test_both_backends_give_the_same_bits(each_backend):
    surfaces = mixed_surfaces()
    origins, directions = rays(10, 2000)
    results = {}
    for name in ("native", "numpy"):
        previous = set_backend(name)
        try:
            scene = RayScene(surfaces)
            results[name] = (
                scene.intersect(origins, directions),
                scene.occluded(origins, directions, t_max=3.0),
                scene.all_hits(origins[:200], directions[:200], max_hits=6),
            )
        finally:
            set_backend(previous)
    (near_a, occ_a, all_a), (near_b, occ_b, all_b) = results.values()
    assert_same_bits(near_a, near_b, HIT_FIELDS)
    np.testing.assert_array_equal(occ_a, occ_b)
    assert_same_bits(all_a, all_b, (*ALL_HIT_FIELDS, "point", "normal"))


# --- built once: threads, pickling, memory, closing -----------------------------------------


def test_four_threads_querying_one_scene_give_the_bits_of_one(each_backend):
    scene = RayScene(mixed_surfaces())
    batches = [rays(20 + k, 1500) for k in range(8)]
    expected = [scene.intersect(o, d, threads=1) for o, d in batches]
    expected_occluded = [scene.occluded(o, d, t_max=4.0) for o, d in batches]
    expected_all = [scene.all_hits(o[:100], d[:100]) for o, d in batches]
    results = [None] * len(batches)
    errors = []
    start = threading.Barrier(4)

    def work(worker):
        try:
            start.wait()
            for k in range(worker, len(batches), 4):
                o, d = batches[k]
                results[k] = (
                    scene.intersect(o, d, threads=2),
                    scene.occluded(o, d, t_max=4.0),
                    scene.all_hits(o[:100], d[:100]),
                )
        except Exception as error:  # reported below, in the main thread
            errors.append(error)

    threads = [threading.Thread(target=work, args=(w,)) for w in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors
    for k, (hits, occluded, every) in enumerate(results):
        assert_same_bits(hits, expected[k], HIT_FIELDS)
        np.testing.assert_array_equal(occluded, expected_occluded[k])
        assert_same_bits(every, expected_all[k], (*ALL_HIT_FIELDS, "point", "normal"))


def test_a_pickled_scene_gives_the_same_bits(each_backend):
    scene = RayScene(mixed_surfaces())
    loaded = pickle.loads(pickle.dumps(scene))
    assert loaded.nbytes == scene.nbytes
    assert type(loaded.surfaces.extra[1]) is PointGroup
    quadric = loaded.surfaces.extra[0].quadrics[0]
    arrays = [loaded.surfaces.ellipsoids.matrices, quadric.form, quadric.from_world]
    arrays += [g.owner for g in loaded.surfaces.groups] + [loaded.surfaces.extra[1].centers]
    assert not any(array.flags.writeable for array in arrays)
    origins, directions = rays(30, 2000)
    assert_same_bits(
        loaded.intersect(origins, directions), scene.intersect(origins, directions), HIT_FIELDS
    )
    np.testing.assert_array_equal(
        loaded.occluded(origins, directions, t_max=3.0),
        scene.occluded(origins, directions, t_max=3.0),
    )
    assert_same_bits(
        loaded.all_hits(origins[:100], directions[:100]),
        scene.all_hits(origins[:100], directions[:100]),
        (*ALL_HIT_FIELDS, "point", "normal"),
    )


@pytest.fixture(scope="module")
def worker_process():
    """One worker process, started afresh (spawn: no state inherited from this one)."""
    with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool:
        yield pool


def test_a_scene_sent_to_a_worker_process_gives_the_same_bits(each_backend, worker_process):
    scene = RayScene(mixed_surfaces())
    origins, directions = rays(32, 3000)
    # The bound method pickles the scene; the worker loads it, builds its BVH and casts.
    remote = worker_process.submit(scene.intersect, origins, directions).result(timeout=120)
    assert_same_bits(remote, scene.intersect(origins, directions), HIT_FIELDS)


def test_the_scene_owns_read_only_copies_and_counts_its_bytes(each_backend):
    centers, radii = sphere_cloud(11, 500)
    scene = RayScene.from_spheres(centers, radii)
    origins, directions = rays(12, 500)
    before = scene.intersect(origins, directions)
    centers += 100.0  # the caller's arrays are the caller's
    assert_same_bits(scene.intersect(origins, directions), before, HIT_FIELDS)
    spheres = scene.surfaces.spheres
    for array in (spheres.centers, spheres.radii, spheres.owner, spheres.element):
        assert not array.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0
    arrays = 500 * (3 * 8 + 8 + 8 + 8)  # centres, radii, owner, element
    built = scene._groups[0]
    if each_backend == "native":
        assert built.grid is None and built.bvh.bytes > 0
        assert scene.nbytes == arrays + built.bvh.bytes
    else:
        grid = sum(a.nbytes for a in vars(built.grid).values() if isinstance(a, np.ndarray))
        assert built.bvh is None and grid > 0
        assert scene.nbytes == arrays + grid
    assert len(scene) == 500 and "500 sphere" in repr(scene)
    scene.close()
    assert scene.nbytes == arrays + (0 if built.grid is None else grid)
    assert "closed" in repr(scene)


def test_a_closed_scene_refuses_queries_and_pickling(each_backend):
    with RayScene.from_spheres(*sphere_cloud(13, 50)) as scene:
        origins, directions = rays(14, 10)
        scene.intersect(origins, directions)
    assert scene.closed
    for query in (scene.intersect, scene.occluded, scene.all_hits):
        with pytest.raises(SceneClosedError, match="closed"):
            query(origins, directions)
    with pytest.raises(SceneClosedError, match="pickled"):
        pickle.dumps(scene)
    scene.close()  # twice is fine
    assert isinstance(SceneClosedError("x"), GeometryError)


def test_close_waits_for_the_queries_in_flight(each_backend):
    scene = RayScene.from_spheres(*sphere_cloud(15, 2000))
    origins, directions = rays(16, 50_000)
    expected = scene.occluded(origins[:1000], directions[:1000])
    results = []
    worker = threading.Thread(target=lambda: results.append(scene.occluded(origins, directions)))
    worker.start()
    while not scene._active and worker.is_alive():
        pass
    scene.close()
    worker.join()
    np.testing.assert_array_equal(results[0][:1000], expected)
    with pytest.raises(SceneClosedError):
        scene.occluded(origins[:1], directions[:1])


# --- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("origins", "directions", "error", "match"),
    [
        (np.zeros((4, 2)), np.ones((4, 2)), ValueError, r"shape \(3,\) or \(N, 3\)"),
        (np.zeros((4, 3)), np.ones((5, 3)), ValueError, "do not match"),
        (np.zeros((4, 3)), np.ones((4, 3), dtype=complex), TypeError, "real numbers"),
        (np.zeros((4, 3)).astype(str), np.ones((4, 3)), TypeError, "real numbers"),
        (np.zeros((4, 3), dtype=object), np.ones((4, 3)), TypeError, "real numbers"),
        (np.full((4, 3), np.nan), np.ones((4, 3)), NonFiniteInputError, "non-finite"),
        (np.zeros((4, 3)), np.zeros((4, 3)), DegenerateGeometryError, "zero length"),
    ],
)
def test_bad_rays_raise_clear_errors(origins, directions, error, match, each_backend):
    scene = RayScene.from_spheres(*sphere_cloud(17, 20))
    for query in (scene.intersect, scene.occluded, scene.all_hits):
        with pytest.raises(error, match=match):
            query(origins, directions)


def test_bad_interval_threads_and_max_hits_raise_clear_errors(each_backend):
    scene = RayScene.from_spheres(*sphere_cloud(18, 20))
    origins, directions = rays(19, 4)
    with pytest.raises(NonFiniteInputError, match="t_min is NaN"):
        scene.intersect(origins, directions, t_min=np.nan)
    with pytest.raises(ValueError, match="one value per ray"):
        scene.occluded(origins, directions, t_max=[1.0, 2.0])
    with pytest.raises(TypeError, match="real numbers"):
        scene.intersect(origins, directions, t_max=1j)
    with pytest.raises(ValueError, match="threads"):
        scene.intersect(origins, directions, threads=0)
    with pytest.raises(GeometryError, match="max_hits"):
        scene.all_hits(origins, directions, max_hits=-1)


def test_a_scene_built_on_any_thread_count_holds_the_same_tree(each_backend):
    """The build's threads change neither the structures (their digests, on the native
    backend) nor a bit of the answers."""
    centers, radii = sphere_cloud(41, 3000)
    scenes = [RayScene.from_spheres(centers, radii, threads=threads) for threads in (1, 2, 3)]
    digests = {tuple(g.bvh.digest for g in scene._groups if g.bvh) for scene in scenes}
    assert len(digests) == 1 and len(next(iter(digests))) == (each_backend == "native")
    origins, directions = rays(42, 2000)
    expected = scenes[0].intersect(origins, directions)
    for scene in scenes[1:]:
        assert_same_bits(scene.intersect(origins, directions), expected, HIT_FIELDS)


def test_bad_scenes_raise_clear_errors(each_backend):
    with pytest.raises(TypeError, match="SceneSurfaces"):
        RayScene(np.zeros((3, 3)))
    for threads in (0, -3, 2.0, False):
        with pytest.raises(ValueError, match="threads must be a positive integer"):
            RayScene.from_spheres(np.zeros((2, 3)), 1.0, threads=threads)
    with pytest.raises(DegenerateGeometryError, match="radius"):
        RayScene.from_spheres(np.zeros((2, 3)), [1.0, 0.0])
    with pytest.raises(NonFiniteInputError):
        RayScene.from_spheres([[0.0, np.inf, 0.0]], 1.0)


def test_single_rays_empty_batches_and_empty_scenes(each_backend):
    scene = RayScene.from_spheres([0.0, 0.0, 5.0], 1.0)
    hit = scene.intersect([0, 0, 0], [0, 0, 1])
    assert (hit.t, hit.group, hit.owner) == (4.0, 0, 0)
    assert scene.occluded([0, 0, 0], [0, 0, 1]) is True
    assert scene.all_hits([0, 0, 0], [0, 0, 1]).t.tolist() == [4.0, 6.0]
    empty = scene.intersect(np.zeros((0, 3)), np.ones((0, 3)))
    assert empty.t.shape == (0,) and empty.point.shape == (0, 3)
    nothing = RayScene(SceneSurfaces())
    assert nothing.occluded([0, 0, 0], [0, 0, 1]) is False
    assert nothing.intersect([0, 0, 0], [0, 0, 1]).index == -1
    assert nothing.all_hits(np.zeros((3, 3)), np.ones((3, 3))).offsets.tolist() == [0, 0, 0, 0]
