# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Fuzzing the core's ray functions with hostile arrays, on both backends.

Hypothesis builds rays, spheres, ellipsoid matrices and quadrics from values chosen to
break things: NaN and infinity, subnormals, 1e300 and 1e-300, zeros (so zero
directions and radii), in arrays that are non-contiguous, Fortran-ordered, of another
dtype (float32, int64, bool, complex, object), of the wrong shape, or empty; and
scenes large enough for the accelerated paths (the native BVH, the numpy grid). Every
call ends one of two ways on the numpy and the native backend alike:

- both raise the same clear error (a :class:`GeometryError`, ``ValueError`` or
  ``TypeError`` with the same message), or
- both return the same bits in every field (``t``, ``index``, ``point``, ``normal``,
  occlusion flags, every hit).

A crash of the native library would end the test process, which fails the run. Budget:
``helpers.FUZZ_EXAMPLES`` examples per test, like the operator fuzzing.
"""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from addon import geometry
from addon.geometry import GeometryError, native, queries, set_backend
from helpers import FUZZ_EXAMPLES

pytestmark = pytest.mark.fuzz
fuzz_settings = settings(
    max_examples=FUZZ_EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
CLEAR_ERRORS = (GeometryError, ValueError, TypeError)

HOSTILE = [np.nan, np.inf, -np.inf, 0.0, -0.0, 5e-324, -1e-310, 1e-300, 1e300, -1e300]
HOSTILE += [float(np.finfo(np.float64).max), float(np.finfo(np.float32).tiny), 1e-7, 1e154, 1e-154]


def values(plain_low=-4.0, plain_high=4.0):
    """Mostly ordinary floats, now and then a hostile one."""
    plain = st.floats(plain_low, plain_high, allow_nan=False, allow_infinity=False)
    return st.one_of(*[plain] * 8, st.sampled_from(HOSTILE))


@st.composite
def arrays(draw, rows, width, low=-4.0, high=4.0):
    """An ``(rows, width)`` array of hostile values in a hostile layout, dtype or shape."""
    hostile = draw(st.sampled_from([False, False, True]))  # a third have hostile values
    element = values(low, high) if hostile else values(low, high).filter(np.isfinite)
    data = np.array(
        [[draw(element) for _ in range(width)] for _ in range(rows)], dtype=np.float64
    ).reshape(rows, width)
    layout = draw(
        st.sampled_from(
            ["plain"] * 24
            + ["strided", "fortran", "float32", "int64", "bool", "complex", "object", "list"]
            + ["flat", "extra_axis", "narrow", "single"]
        )
    )
    if layout == "strided":
        wide = np.repeat(data, 2, axis=0)
        return wide[::2]
    if layout == "fortran":
        return np.asfortranarray(data)
    if layout in ("float32", "int64", "bool", "complex", "object"):
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return data.astype(layout if layout != "bool" else np.bool_)
    if layout == "list":
        return data.tolist()
    if layout == "flat":
        return data.ravel()
    if layout == "extra_axis":
        return data[:, :, np.newaxis]
    if layout == "narrow":
        return data[:, :-1]
    return data[0] if rows else data  # "single": one row, or the empty array


def scalars_or_rows(count):
    return st.one_of(
        values(0.0, 3.0),
        st.lists(values(0.0, 3.0), min_size=count, max_size=count).map(np.array),
    )


def outcome(call):
    """``("error", type, message)`` or ``("value", result)`` of ``call()`` on the backend."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a RuntimeWarning is no answer either
            return ("value", call())
    except CLEAR_ERRORS as error:
        return ("error", type(error), str(error))


def bits(value):
    """Every array in a result, as bytes with its dtype and shape (NaN payloads too)."""
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, (tuple, list)):
        return tuple(bits(v) for v in value)
    if hasattr(value, "__dataclass_fields__"):
        return tuple((name, bits(getattr(value, name))) for name in value.__dataclass_fields__)
    if hasattr(value, "_fields"):
        return tuple((name, bits(getattr(value, name))) for name in value._fields)
    return bits(np.asarray(value))


def same_on_both_backends(call):
    results = {}
    for name in ("numpy", "native"):
        previous = set_backend(name)
        try:
            results[name] = outcome(call)
        finally:
            set_backend(previous)
    numpy_result, native_result = results["numpy"], results["native"]
    event(f"{numpy_result[0]}: {numpy_result[1].__name__ if numpy_result[0] == 'error' else ''}")
    assert numpy_result[0] == native_result[0], results
    if numpy_result[0] == "error":
        assert numpy_result[1:] == native_result[1:]
        assert numpy_result[2], "an error needs a message"
    else:
        assert bits(numpy_result[1]) == bits(native_result[1])


@pytest.fixture(autouse=True, scope="module")
def native_library():
    if native.load() is None:
        pytest.fail(f"the native library is not built: {native.load_error()} (run make native)")


ray_counts = st.integers(0, 5)
sphere_counts = st.integers(0, 4)


@fuzz_settings
@given(data=st.data(), rays=ray_counts, spheres=sphere_counts)
def test_sphere_queries_agree_or_refuse_alike(data, rays, spheres):
    origins = data.draw(arrays(rays, 3, -6.0, 6.0))
    directions = data.draw(arrays(rays, 3, -1.0, 1.0))
    centers = data.draw(arrays(spheres, 3))
    radii = data.draw(st.one_of(values(0.0, 2.0), arrays(spheres, 1, 0.0, 2.0).map(np.ravel)))
    t_min = data.draw(st.one_of(st.just(0.0), scalars_or_rows(rays)))
    t_max = data.draw(st.one_of(st.just(np.inf), scalars_or_rows(rays)))
    arguments = (origins, directions, centers, radii, t_min, t_max)
    same_on_both_backends(lambda: geometry.intersect_rays_spheres(*arguments))
    same_on_both_backends(lambda: queries.occluded_rays_spheres(*arguments))
    same_on_both_backends(lambda: queries.all_hits_rays_spheres(*arguments))


@fuzz_settings
@given(data=st.data(), spheres=st.integers(1, 3))
def test_large_scenes_agree_on_the_accelerated_paths(data, spheres):
    """Enough rays and spheres for the native BVH and the numpy grid, with a few hostile
    spheres (huge, tiny or subnormal radii, far-away centres) among ordinary ones."""
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    count = 20 * spheres + 5
    centers = rng.uniform(-5, 5, (count, 3))
    radii = rng.uniform(0.05, 0.5, count)
    for row in data.draw(st.lists(st.integers(0, count - 1), max_size=3)):
        centers[row, data.draw(st.integers(0, 2))] = data.draw(values())
        radii[row] = data.draw(st.sampled_from([1e-300, 5e-324, 1e300, 1e154, 1e-7, 40.0]))
    origins = rng.uniform(-8, 8, (1200, 3))
    directions = rng.normal(size=(1200, 3))
    arguments = (origins, directions, centers, radii)
    same_on_both_backends(lambda: geometry.intersect_rays_spheres(*arguments))
    same_on_both_backends(lambda: queries.occluded_rays_spheres(*arguments))
    same_on_both_backends(lambda: queries.all_hits_rays_spheres(*arguments, max_hits=4))


@fuzz_settings
@given(data=st.data(), rays=ray_counts, ellipsoids=st.integers(0, 3))
def test_scene_casts_with_ellipsoids_agree_or_refuse_alike(data, rays, ellipsoids):
    matrices = np.tile(np.eye(4), (ellipsoids, 1, 1))
    for matrix in matrices:
        matrix[:3, :] = [[data.draw(values(-3.0, 3.0)) for _ in range(4)] for _ in range(3)]
    origins = data.draw(arrays(rays, 3, -6.0, 6.0))
    directions = data.draw(arrays(rays, 3, -1.0, 1.0))

    def cast():
        surfaces = geometry.SceneSurfaces.from_sphere_matrices(matrices)
        return geometry.cast_scene(surfaces, origins, directions)

    same_on_both_backends(cast)


@fuzz_settings
@given(data=st.data(), rays=ray_counts)
def test_quadric_casts_agree_or_refuse_alike(data, rays):
    shape = data.draw(st.sampled_from(["cylinder", "cone", "paraboloid", "ellipsoid"]))
    size = data.draw(values(0.0, 3.0))
    z_range = sorted((data.draw(values(-3.0, 3.0)), data.draw(values(-3.0, 3.0))))
    origins = data.draw(arrays(rays, 3, -6.0, 6.0))
    directions = data.draw(arrays(rays, 3, -1.0, 1.0))

    def cast():
        if shape == "ellipsoid":
            quadric = geometry.ellipsoid(size, 1.0, 0.5, z_range=z_range)
        else:
            quadric = getattr(geometry, shape)(size, z_range=z_range)
        return geometry.intersect_rays_quadrics(origins, directions, [quadric])

    same_on_both_backends(cast)


@fuzz_settings
@given(data=st.data(), rays=ray_counts, spheres=st.sampled_from([0, 1, 3, 40]))
def test_ray_scenes_agree_with_the_one_shot_functions_or_refuse_alike(data, rays, spheres):
    """A :class:`RayScene` of hostile spheres, queried with hostile rays and points: the
    same error or bits on both backends, and the same bits as the one-shot functions."""
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    centers = data.draw(arrays(spheres, 3)) if spheres < 40 else rng.uniform(-4, 4, (40, 3))
    radii = data.draw(arrays(spheres, 1, 0.0, 2.0).map(np.ravel)) if spheres < 40 else 0.3
    origins = data.draw(arrays(rays, 3, -6.0, 6.0))
    directions = data.draw(arrays(rays, 3, -1.0, 1.0))
    points = data.draw(arrays(rays, 3, -6.0, 6.0))

    def query(method, *arguments):
        def call():
            with geometry.RayScene.from_spheres(centers, radii) as scene:
                return getattr(scene, method)(*arguments)

        return call

    same_on_both_backends(query("intersect", origins, directions))
    same_on_both_backends(query("occluded", origins, directions))
    same_on_both_backends(query("all_hits", origins, directions))
    same_on_both_backends(query("closest_points", points))
    one_shot = outcome(lambda: geometry.intersect_rays_spheres(origins, directions, centers, radii))
    scene = outcome(query("intersect", origins, directions))
    assert one_shot[0] == scene[0]
    if one_shot[0] == "value":
        for field in ("t", "index", "point", "normal"):
            assert bits(getattr(one_shot[1], field)) == bits(getattr(scene[1], field)), field
