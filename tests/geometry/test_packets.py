# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The native render's packets (``native/src/packets.h``): camera rays from one origin go
through the BVH 32 at a time, a sun's shadow rays and the ambient occlusion rays eight
at a time. On every instruction set this machine runs, against the reference pipeline
on numpy, bit for bit: suns along an axis (1/d infinite on two axes) and oblique ones,
shadow rays grazing a sphere to within rounding, origins on the surface of other
spheres (touching and overlapping spheres), a camera on a sphere's surface and inside
one, camera rays along the axes (zero components of either sign), packets of one to
eight rays (image sizes and sample counts that leave partial packets), runs of pixels
with no hit at all.
"""

import numpy as np
import pytest

from addon.geometry import CameraParameters, SceneSurfaces, SphereGroup, native, set_backend
from addon.geometry.lighting import Light, ambient_occlusion
from addon.geometry.pixels import PixelCaster

LOOK_DOWN = np.eye(4)  # above the origin, looking down -z
LOOK_DOWN[2, 3] = 20.0
ANGLE = 0.6  # tilted about x: looking down and along +y
TILTED = np.array(
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, np.cos(ANGLE), -np.sin(ANGLE), -12.0],
        [0.0, np.sin(ANGLE), np.cos(ANGLE), 16.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
SUNS = {
    "up": np.array([0.0, 0.0, 1.0]),
    "along x": np.array([1.0, 0.0, 0.0]),
    "oblique": np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8]),
    "low": np.array([-0.7, -0.7, 0.14]) / np.linalg.norm([-0.7, -0.7, 0.14]),
}


def sun(towards):
    return Light("SUN", np.asarray(towards), np.array([1.0, 0.9, 0.8]), 3.0)


def each_isa():
    """Every instruction set of the library this CPU runs (the packets run on AVX2 and
    AVX-512; the baseline traces each ray alone: all three must agree)."""
    if native.load() is None:
        pytest.fail(f"the native library is not built: {native.load_error()} (run make native)")
    for isa in native.supported_isas():
        previous = native.set_isa(isa)
        try:
            yield isa
        finally:
            native.set_isa(previous)


def hits(backend, camera, surfaces, lights, begin=0, end=None):
    previous = set_backend(backend)
    try:
        caster = PixelCaster(camera, surfaces, lights, threads=2)
        assert caster.native == (backend == "native")
        return caster.cast(begin, caster.count if end is None else end)
    finally:
        set_backend(previous)


def assert_same_light(camera, surfaces, lights, begin=0, end=None):
    """The hits and light of every pixel natively (each ISA) have numpy's bits; returns
    numpy's hits."""
    expected = hits("numpy", camera, surfaces, lights, begin, end)
    for isa in each_isa():
        got = hits("native", camera, surfaces, lights, begin, end)
        np.testing.assert_array_equal(got.owner, expected.owner, err_msg=isa)
        for field in ("t", "normal", "light"):
            if getattr(expected, field) is not None:
                np.testing.assert_array_equal(
                    getattr(got, field).view(np.int64),
                    getattr(expected, field).view(np.int64),
                    err_msg=f"{isa} {field}",
                )
    return expected


@pytest.mark.parametrize("towards", SUNS.values(), ids=SUNS.keys())
def test_sun_shadows_in_packets_have_the_reference_bits(towards):
    rng = np.random.default_rng(11)
    # dense enough that spheres touch and overlap (shadow rays start inside others)
    spheres = SphereGroup(rng.uniform(-6, 6, (400, 3)), rng.uniform(0.3, 1.2, 400))
    for orthographic in (False, True):
        camera = CameraParameters(
            TILTED, (61, 37), orthographic=orthographic, ortho_scale=14.0, lens=30.0
        )
        expected = assert_same_light(camera, SceneSurfaces(spheres=spheres), [sun(towards)])
        hit = expected.owner >= 0
        lit = expected.light[hit].sum(axis=1) > 0
        assert hit.mean() > 0.5 and 0.1 < lit.mean() < 0.9  # light and shadow both


def test_shadow_rays_grazing_a_sphere_to_within_rounding():
    """An orthographic camera looking down casts vertical rays, so the points it hits on
    the ground sphere keep the pixel centres' x and y exactly; a sun straight up sends
    their shadow rays up along the same lines, and a small sphere above is placed
    tangent to one column of them (to the rounding of its centre), with its neighbours
    on either side just inside and just outside; behind the camera, so it sees the ground
    only."""
    camera = CameraParameters(LOOK_DOWN, (48, 9), orthographic=True, ortho_scale=4.0)
    ground = SphereGroup(np.array([[0.0, 0.0, -100.0]]), np.array([100.0]))
    grid = PixelCaster(camera, SceneSurfaces(spheres=ground)).grid()
    radius = 0.5
    blockers = []
    for column in (5, 17, 30, 41):
        # tangent to the column's line x = grid.x[column] at y = 0 (from the +x side)
        blockers.append([grid.x[column] + radius, 0.0, 25.0 + column])
    spheres = SphereGroup(
        np.vstack([ground.centers, blockers]),
        np.concatenate([ground.radii, np.full(len(blockers), radius)]),
    )
    expected = assert_same_light(camera, SceneSurfaces(spheres=spheres), [sun(SUNS["up"])])
    assert (expected.owner == 0).all()  # every pixel sees the ground
    shadowed = (expected.light.sum(axis=1) == 0).reshape(9, 48)
    assert shadowed.any() and not shadowed.all()


@pytest.mark.parametrize(("width", "height"), [(1, 1), (3, 1), (7, 5), (9, 2), (33, 17)])
def test_partial_packets_and_pixels_without_hits(width, height):
    """Images whose hits do not fill packets of eight, runs that split them anywhere,
    and runs where no pixel hits (the camera's left half looks past every sphere)."""
    rng = np.random.default_rng(width * 100 + height)
    spheres = SphereGroup(rng.uniform(0.5, 6, (60, 3)) * [1, 1, 0.5], rng.uniform(0.3, 1.0, 60))
    camera = CameraParameters(LOOK_DOWN, (width, height), lens=20.0)
    surfaces = SceneSurfaces(spheres=spheres)
    lights = [sun(SUNS["oblique"]), sun(SUNS["low"])]
    count = width * height
    for begin, end in [(0, count), (0, count // 2), (count // 3, count)]:
        assert_same_light(camera, surfaces, lights, begin, end)
    empty = SceneSurfaces(spheres=SphereGroup(np.array([[0.0, 0.0, 50.0]]), np.array([1.0])))
    expected = assert_same_light(camera, empty, lights)
    assert (expected.owner == -1).all() and (expected.light == 0).all()


def test_camera_packets_on_and_inside_spheres_and_along_the_axes():
    """A camera looking straight down an axis with an odd number of columns and rows (the
    middle rays have zero components, of either sign, and the packets across them mix
    signs), from a point on a sphere's surface and from inside a sphere; and one far
    off, whose rays graze the spheres' silhouettes at every size."""
    rng = np.random.default_rng(5)
    centres = rng.uniform(-5, 5, (150, 3)) * [1, 1, 0.3]
    radii = rng.uniform(0.2, 1.5, 150)
    location = LOOK_DOWN[:3, 3]
    cases = {
        "on a surface": (np.add(location, [[1.5, 0.0, 0.0]]), np.array([1.5])),
        "inside": (np.add(location, [[0.2, -0.1, 0.3]]), np.array([2.0])),
        "none": (np.empty((0, 3)), np.empty(0)),
    }
    for size in [(33, 17), (9, 9), (1, 41)]:
        camera = CameraParameters(LOOK_DOWN, size, lens=18.0)
        for extra_centres, extra_radii in cases.values():
            spheres = SphereGroup(
                np.vstack([centres, extra_centres]), np.concatenate([radii, extra_radii])
            )
            assert_same_light(camera, SceneSurfaces(spheres=spheres), [sun(SUNS["oblique"])])
    far = LOOK_DOWN.copy()
    far[2, 3] = 400.0
    camera = CameraParameters(far, (64, 48), lens=600.0)
    expected = assert_same_light(camera, SceneSurfaces(spheres=SphereGroup(centres, radii)), None)
    assert 0.2 < (expected.owner >= 0).mean() < 0.95


@pytest.mark.parametrize("samples", [1, 3, 8, 9])
@pytest.mark.parametrize("distance", [0.05, 2.0, np.inf])
def test_ambient_occlusion_packets_have_the_reference_bits(samples, distance):
    """Points on a sphere where it touches or enters others (their occlusion rays start
    on or inside another sphere), and on free parts of its surface; sample counts that
    fill no whole packet; a short, a long and an infinite distance (rays alone)."""
    rng = np.random.default_rng(samples)
    centres = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, -1.0]])
    radii = np.array([1.0, 1.0, 1.0, 0.5])
    more = rng.uniform(-4, 4, (30, 3))
    scene = SceneSurfaces(
        spheres=SphereGroup(
            np.vstack([centres, more]), np.concatenate([radii, rng.uniform(0.2, 0.8, 30)])
        )
    )
    normals = rng.normal(size=(500, 3))
    normals[:3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]  # at the contacts
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    points = centres[0] + normals  # on the first sphere
    keys = rng.integers(0, 2**40, 500)
    for count in (500, 13, 1):
        previous = set_backend("numpy")
        try:
            expected = ambient_occlusion(
                scene, points[:count], normals[:count], samples, distance, 3, keys[:count]
            )
        finally:
            set_backend(previous)
        for isa in each_isa():
            got = ambient_occlusion(
                scene, points[:count], normals[:count], samples, distance, 3, keys[:count]
            )
            np.testing.assert_array_equal(
                got.view(np.int64), expected.view(np.int64), err_msg=f"{isa} {count}"
            )
        if count == 500:
            assert len(np.unique(expected)) > 1 and expected.min() < 1.0
