# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""geometry.pixels: the native render of sphere scenes against the reference pipeline
(camera_rays, cast_scene, direct_light on numpy), bit for bit: t, normals, owners,
elements and the Shadow pass's light, for perspective and orthographic cameras, suns and
point lights, runs of pixels that split the image anywhere, clipping, point clouds
joined after sphere Empties (ties to the earlier group), 100,000-sphere clouds; then the
scenes the native render leaves to the reference way, and bad calls.
"""

import ctypes

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from addon.geometry import (
    CameraParameters,
    EllipsoidGroup,
    SceneSurfaces,
    SphereGroup,
    native,
    set_backend,
)
from addon.geometry.camera import CENTRE, camera_rays, shade_pass
from addon.geometry.lighting import Light
from addon.geometry.pixels import PixelCaster, SphereBVHBuild, sphere_scene
from addon.geometry.surfaces import cast_scene
from addon.scene.point_clouds import PointCloudSpheres

LOOK_DOWN_Y = np.array([[1, 0, 0, 0.3], [0, 0, -1, -30], [0, 1, 0, 0.2], [0, 0, 0, 1.0]])
SUN = Light("SUN", np.array([0.3, -0.5, 0.8]), np.array([1.0, 0.9, 0.8]), 3.0)
LAMP = Light("POINT", np.array([2.0, -8.0, 6.0]), np.array([0.5, 0.7, 1.0]), 900.0)


def bits(array):
    array = np.asarray(array)
    return array.view(np.int64) if array.dtype == np.float64 else array


def cast(name, camera, surfaces, lights, begin, end):
    previous = set_backend(name)
    try:
        caster = PixelCaster(camera, surfaces, lights, image=True, threads=2)
        return caster.native, caster.cast(begin, end)
    finally:
        set_backend(previous)


def assert_same_pixels(camera, surfaces, lights=None, runs=None):
    """Native and numpy give the same bits on every run of pixels; returns numpy's hits."""
    count = camera.resolution[0] * camera.resolution[1]
    runs = runs or [(0, count)]
    reference = []
    for begin, end in runs:
        used_native, got = cast("native", camera, surfaces, lights, begin, end)
        assert used_native
        _, expected = cast("numpy", camera, surfaces, lights, begin, end)
        for field in ("t", "normal", "owner", "element", "point_group", "light"):
            want, have = getattr(expected, field), getattr(got, field)
            assert (want is None) == (have is None), field
            if want is not None:
                assert np.array_equal(bits(want), bits(have)), (field, begin, end)
        assert expected.image is None and got.image is not None
        # the pass as shade_pass shows it: Shadow with lights, Lambert without
        render_pass, light = ("LAMBERT", None) if lights is None else ("SHADOW", expected.light)
        directions = camera_rays(camera).directions[begin:end]
        shown = shade_pass(
            render_pass, expected.t, expected.normal, directions, None, end - begin, 1, light
        )
        assert np.array_equal(shown.reshape(-1, 4).view(np.int32), got.image.view(np.int32))
        reference.append(expected)
    return reference


def cloud(rng, count, spread=10.0, radius=(0.1, 0.6)):
    return SphereGroup(rng.uniform(-spread, spread, (count, 3)), rng.uniform(*radius, count))


@settings(deadline=None, max_examples=25)
@given(
    seed=st.integers(0, 2**32 - 1),
    spheres=st.integers(1, 300),
    orthographic=st.booleans(),
    lights=st.sampled_from([None, [SUN], [LAMP], [SUN, LAMP]]),
    size=st.tuples(st.integers(1, 40), st.integers(1, 40)),
)
def test_random_scenes_are_bit_identical(seed, spheres, orthographic, lights, size):
    rng = np.random.default_rng(seed)
    camera = CameraParameters(
        LOOK_DOWN_Y, size, orthographic=orthographic, ortho_scale=25.0, lens=30.0, clip=(0.5, 60)
    )
    surfaces = SceneSurfaces(spheres=cloud(rng, spheres))
    count = size[0] * size[1]
    cut = int(rng.integers(0, count + 1))
    assert_same_pixels(camera, surfaces, lights, [(0, count), (0, cut), (cut, count)])


def test_a_full_render_with_shadows_and_a_point_cloud_joined_after_the_spheres():
    rng = np.random.default_rng(4)
    spheres = cloud(rng, 1000)
    points = PointCloudSpheres(
        rng.uniform(-8, 8, (5000, 3)),
        rng.uniform(0.05, 0.2, 5000),
        owner=np.full(5000, 1000),
        element=np.arange(5000),
    )
    # one point exactly on a sphere Empty: the tie goes to the Empty (the earlier group)
    twin = PointCloudSpheres(spheres.centers[:1], spheres.radii[:1], owner=[1001], element=[0])
    surfaces = SceneSurfaces(spheres=spheres, extra=(points, twin))
    camera = CameraParameters(LOOK_DOWN_Y, (400, 200), lens=28.0, clip=(0.1, 1000.0))
    (hits,) = assert_same_pixels(camera, surfaces, [SUN, LAMP])
    hit = hits.owner >= 0
    assert 0.3 < hit.mean() < 0.99 and hits.point_group.any() and (~hits.point_group[hit]).any()
    assert 1001 not in hits.owner
    lit = hits.light[hit].sum(axis=1) > 0
    assert 0.1 < lit.mean() < 0.95  # shadows and light
    # runs of pixels split anywhere (the interactive render's steps, native chunks)
    assert_same_pixels(camera, surfaces, [SUN], [(0, 1), (1, 65537), (65537, 80000)])


def test_clouds_of_100k_spheres():
    rng = np.random.default_rng(8)
    surfaces = SceneSurfaces(spheres=cloud(rng, 100_000, radius=(0.01, 0.08)))
    camera = CameraParameters(LOOK_DOWN_Y, (96, 80), lens=35.0, clip=(0.0, 1e9))
    (hits,) = assert_same_pixels(camera, surfaces, [SUN])
    assert (hits.owner >= 0).mean() > 0.5


def test_scenes_with_other_surfaces_take_the_reference_way():
    ellipsoid = EllipsoidGroup(np.diag([1.0, 2.0, 1.0, 1.0])[np.newaxis])
    spheres = SphereGroup([[0.0, 0.0, 0.0]], [1.0])
    assert sphere_scene(SceneSurfaces(spheres=spheres, ellipsoids=ellipsoid)) is None
    assert sphere_scene(SceneSurfaces()) is None
    joined, points = sphere_scene(SceneSurfaces(spheres=spheres))
    assert len(joined) == 1 and points.tolist() == [False]
    camera = CameraParameters(LOOK_DOWN_Y, (8, 8))
    previous = set_backend("native")
    try:
        assert not PixelCaster(camera, SceneSurfaces(spheres=spheres, ellipsoids=ellipsoid)).native
        caster = PixelCaster(camera, SceneSurfaces(spheres=spheres))
        assert caster.native and caster.cast(0, 64).point is None
    finally:
        set_backend(previous)


@pytest.mark.parametrize("orthographic", [False, True])
def test_the_reference_ways_steps_make_the_rays_of_their_rows_only(monkeypatch, orthographic):
    """A frame of several samples cast in steps the reference way (an ellipsoid in the
    scene): each step makes the camera rays of its own rows, not of the whole window
    (the viewport's steps stay small), and every pixel is the same bits as when its
    sample is cast over the whole window at once; a window (a border) included."""
    from addon.geometry import pixels

    made = []

    def counted(camera, jitter=CENTRE, window=None):
        rays = camera_rays(camera, jitter, window)
        made.append(len(rays.t_min))
        return rays

    monkeypatch.setattr(pixels, "camera_rays", counted)
    ellipsoid = EllipsoidGroup(np.diag([3.0, 1.0, 2.0, 1.0])[np.newaxis])
    surfaces = SceneSurfaces(spheres=cloud(np.random.default_rng(3), 200), ellipsoids=ellipsoid)
    camera = CameraParameters(
        LOOK_DOWN_Y, (70, 40), orthographic=orthographic, ortho_scale=25.0, lens=30.0
    )
    window = (5, 3, 60, 33)
    jitters = [CENTRE, (0.2, 0.7), (0.9, 0.1)]
    whole = [
        PixelCaster(camera, surfaces, [SUN], window=window).cast(0, 60 * 33, j) for j in jitters
    ]
    made.clear()
    caster = PixelCaster(camera, surfaces, [SUN], window=window)
    assert not caster.native
    steps = [(0, 1), (1, 130), (130, 131), (131, 1200), (1200, 60 * 33)]
    for begin, end in steps:
        for jitter, expected in zip(jitters, whole, strict=True):
            got = caster.cast(begin, end, jitter)
            for field in ("t", "normal", "owner", "element", "point_group", "light"):
                want = getattr(expected, field)[begin:end]
                assert np.array_equal(bits(want), bits(getattr(got, field))), (field, begin)
    rows = [-(-end // 60) - begin // 60 for begin, end in steps]
    assert made == [60 * count for count in rows for _ in jitters]


def test_the_native_hit_points_are_the_reference_ways():
    """Asked for the hit points (the occlusion passes), the native render gives
    ``o + t d`` with the reference way's bits (NaN on a miss), 1 and 2 threads."""
    rng = np.random.default_rng(8)
    spheres = SphereGroup(rng.uniform(-3, 3, (60, 3)), rng.uniform(0.1, 0.8, 60))
    camera = CameraParameters(LOOK_DOWN_Y, (40, 30))
    surfaces = SceneSurfaces(spheres=spheres)
    rays = camera_rays(camera)
    previous = set_backend("numpy")
    try:
        expected = cast_scene(surfaces, rays.origins, rays.directions, rays.t_min, rays.t_max)
    finally:
        set_backend(previous)
    previous = set_backend("native")
    try:
        for threads in (1, 2):
            caster = PixelCaster(camera, surfaces, points=True, threads=threads)
            assert caster.native
            got = caster.cast(0, 1200)
            assert np.isfinite(got.point).any() and np.isnan(got.point).any()
            np.testing.assert_array_equal(got.point.view(np.int64), expected.point.view(np.int64))
    finally:
        set_backend(previous)


def test_bad_calls_are_refused():
    previous = set_backend("native")
    try:
        camera = CameraParameters(LOOK_DOWN_Y, (8, 8))
        caster = PixelCaster(camera, SceneSurfaces(spheres=SphereGroup([[0, 0, 0]], [1.0])))
        with pytest.raises(ValueError, match="not within the image"):
            caster.cast(0, 65)
        with pytest.raises(ValueError, match="not within the image"):
            caster.cast(5, 4)
        with pytest.raises(TypeError, match="lights must be"):
            caster.bvh.render(
                caster._spheres.centers, caster._rays_for(CENTRE), 0, 4, np.zeros((1, 7))
            )
        with pytest.raises(TypeError, match="centers must be"):
            caster.bvh.render(np.zeros((2, 3)), caster._rays_for(CENTRE), 0, 4)
    finally:
        set_backend(previous)
    with pytest.raises(Exception, match="at least one sun or point light"):
        PixelCaster(camera, SceneSurfaces(spheres=SphereGroup([[0, 0, 0]], [1.0])), [])
    assert native.RENDER_LIGHT_DOUBLES == 8


def test_the_c_render_checks_sizes_and_pointers():
    library = native.load()
    bvh = native.SphereBVH(np.zeros((1, 3)), np.ones(1))
    double = ctypes.POINTER(ctypes.c_double)
    p = lambda a: a.ctypes.data_as(double)  # noqa: E731
    x, y, centers = np.zeros(4), np.zeros(2), np.zeros((1, 3))
    frame = np.concatenate([np.eye(3).ravel(), np.zeros(3)])  # at the origin, looking down -z
    t, normal, light = np.empty(8), np.empty((8, 3)), np.empty((8, 3))
    index = np.empty(8, dtype=np.int64)
    lights = np.array([[0.0, 0, 0, 1, 1, 1, 1, 1.0]])
    outputs = (p(t), index.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)), p(normal))

    def call(
        m=1, width=4, height=2, begin=0, end=8, light_count=0, light_out=None, terms=None, **null
    ):
        arrays = {"centers": p(centers), "x": p(x), "y": p(y), "camera": p(frame)}
        arrays.update({name: double() for name in null})
        return library.cg_render_spheres(
            bvh._handle, m, arrays["centers"], width, height, arrays["x"], arrays["y"],
            arrays["camera"], 0, 0.1, 100.0, begin, end, light_count, p(lights),
            *outputs, None, light_out, None, terms, 1,
        )  # fmt: skip

    assert call() == 0 and (index == 0).all() and np.allclose(t, 1.0)  # inside the sphere
    assert call(m=2) == -1  # not the BVH's sphere count
    assert call(end=9) == -1 and call(begin=5, end=4) == -1 and call(begin=-1) == -1
    assert call(width=0) == -1 and call(light_count=-1) == -1
    assert call(centers=True) == -2 and call(camera=True) == -2
    assert call(light_count=1) == -2  # lights without light_out
    assert call(light_count=1, light_out=p(light)) == 0
    # camera terms: this BVH's and the camera's location, bit for bit, or refused
    location = np.ascontiguousarray(frame[9:])
    terms = library.cg_camera_terms_new(bvh._handle, p(location), 1)
    other = native.SphereBVH(np.zeros((1, 3)), np.ones(1))
    foreign = library.cg_camera_terms_new(other._handle, p(location), 1)
    elsewhere = library.cg_camera_terms_new(bvh._handle, p(np.array([0.0, 0.0, -0.0])), 1)
    assert terms and foreign and elsewhere
    t[:] = 0.0
    assert call(terms=terms) == 0 and (index == 0).all() and np.allclose(t, 1.0)
    assert call(terms=foreign) == -1  # another BVH's
    assert call(terms=elsewhere) == -1  # -0.0 is another location to the pair arithmetic
    assert library.cg_camera_terms_new(None, p(location), 1) is None
    assert library.cg_camera_terms_new(bvh._handle, None, 1) is None
    for made in (terms, foreign, elsewhere):
        library.cg_camera_terms_free(made)
    library.cg_camera_terms_free(None)
    other.close()
    bvh.close()


def test_the_bvh_built_on_a_worker_thread_casts_the_same_bits():
    """A caster whose BVH is built in the background (the viewport's) and one sharing it
    from another camera cast the same bits as a caster building its own on first use;
    a failed background build raises in the caller's thread."""
    previous = set_backend("native")
    try:
        rng = np.random.default_rng(3)
        spheres = SphereGroup(rng.uniform(-2, 2, (300, 3)), rng.uniform(0.05, 0.3, 300))
        surfaces = SceneSurfaces(spheres=spheres)
        camera = CameraParameters(LOOK_DOWN_Y, (24, 16))
        moved = np.array(LOOK_DOWN_Y, dtype=float)
        moved[:3, 3] += (0.5, -1.0, 0.25)  # another location: other camera terms
        other = CameraParameters(moved, (12, 8))
        background = PixelCaster(camera, surfaces)
        background.build_in_background()
        sharing = PixelCaster(other, surfaces, shares=background)
        own = PixelCaster(camera, surfaces)
        assert not own.ready  # built on the first cast
        pairs = ((background, own), (sharing, PixelCaster(other, surfaces)))
        for _ in range(2):  # the shared BVH's camera terms follow each camera in turn
            for caster, reference in pairs:
                for run in (slice(0, 50), slice(50, caster.count)):
                    got = caster.cast(run.start, run.stop)
                    want = reference.cast(run.start, run.stop)
                    for name in ("t", "normal", "owner", "element"):
                        np.testing.assert_array_equal(getattr(got, name), getattr(want, name))
        assert background.ready and sharing.bvh is background.bvh
        failing = SphereBVHBuild(np.zeros((0, 3)), np.zeros(0))
        failing.start()
        with pytest.raises(ValueError, match="at least one sphere"):
            failing.get()
        assert failing.ready
    finally:
        set_backend(previous)


def test_the_c_frame_and_ambient_occlusion_check_sizes_and_pointers():
    """``cg_render_frame`` and ``cg_bvh_ambient_occlusion`` refuse sizes out of range
    (-1) and missing arrays (-2) before reading anything; the Python wrappers refuse a
    first sample off the centre and arrays of the wrong shape."""
    library = native.load()
    bvh = native.SphereBVH(np.zeros((1, 3)), np.ones(1))
    double, single = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_float)
    p = lambda a: a.ctypes.data_as(double)  # noqa: E731
    f = lambda a: a.ctypes.data_as(single)  # noqa: E731
    xs, ys, centers = np.zeros(8), np.zeros(4), np.zeros((1, 3))
    frame = np.concatenate([np.eye(3).ravel(), np.zeros(3)])
    albedo, world = np.full((1, 3), 0.5), np.array([0.1, 0.2, 0.3])
    combined, depth = np.zeros((8, 4), np.float32), np.zeros(8, np.float32)
    tables, tables_out = np.array([[7.0, -1.0]], np.float32), np.zeros((1, 8), np.float32)

    def call(grids=1, begin=0, end=8, table_count=1, stride=8, albedo_p=True, tables_p=True):
        return library.cg_render_frame(
            bvh._handle, 1, p(centers), 4, 2, grids, p(xs), p(ys), p(frame), 0, 0.1, 100.0,
            begin, end, 0, None, p(albedo) if albedo_p else None, p(world), 0,
            f(combined), f(depth), None, None, None, table_count,
            f(tables) if tables_p else None, f(tables_out), stride, None, 1,
        )  # fmt: skip

    assert call() == 0 and (tables_out == 7.0).all() and (combined[:, 3] == 1.0).all()
    assert np.allclose(depth, 1.0)  # from inside the unit sphere, straight ahead
    assert call(grids=0) == -1 and call(end=9) == -1 and call(begin=3, end=2) == -1
    assert call(stride=7) == -1 and call(table_count=-1) == -1
    assert call(albedo_p=False) == -2 and call(tables_p=False) == -2
    points, normals = np.zeros((2, 3)), np.tile([0.0, 0.0, 1.0], (2, 1))
    keys, out = np.arange(2, dtype=np.int64), np.empty(2)
    q = keys.ctypes.data_as(ctypes.POINTER(ctypes.c_int64))

    def occlusion(n=2, samples=4, points_p=True):
        return library.cg_bvh_ambient_occlusion(
            bvh._handle, n, p(points) if points_p else None, p(normals), q, samples, 1.0, 0,
            p(out), 1,
        )  # fmt: skip

    assert occlusion() == 0 and (out == 0.0).all()  # inside the sphere: every ray is blocked
    assert occlusion(samples=0) == -1 and occlusion(n=-1) == -1
    assert occlusion(points_p=False) == -2 and occlusion(n=0, points_p=False) == 0
    previous = set_backend("native")
    try:
        caster = PixelCaster(
            CameraParameters(LOOK_DOWN_Y, (4, 2)),
            SceneSurfaces(spheres=SphereGroup([[0, 0, 0]], [1.0])),
        )
        outputs = {"combined": combined}
        with pytest.raises(ValueError, match="pixel centre"):
            caster.frame(0, 8, [(0.25, 0.5)], (albedo, world, False), outputs)
        with pytest.raises(TypeError, match="albedo must be"):
            caster.frame(0, 8, [CENTRE], (np.zeros((2, 3)), world, False), outputs)
        with pytest.raises(TypeError, match="combined must be"):
            caster.frame(0, 8, [CENTRE], (albedo, world, False), {"combined": depth})
        with pytest.raises(ValueError, match="not within the image"):
            caster.frame(0, 9, [CENTRE], (albedo, world, False), outputs)
    finally:
        set_backend(previous)
