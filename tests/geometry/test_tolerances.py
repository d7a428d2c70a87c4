# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The one rule for "zero": coincident points, zero-length vectors, zero quaternions.

The oracle is the rule's definition evaluated in 50-digit arithmetic (mpmath): points
coincide when each lies within ``ZERO_LENGTH`` of their centroid; a vector is zero when
its length is at most ``ZERO_LENGTH``. Cases within a relative 1e-9 of the threshold,
where the float64 rounding of the centroid decides, are left out.
"""

import mpmath
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from addon.geometry import (
    ZERO_LENGTH,
    DegenerateGeometryError,
    barycentric,
    fit_circle,
    fit_line_2d,
    fit_line_3d,
    fit_plane,
    fit_sphere,
    intersect_rays_spheres,
    polygon_weights,
    quat_from_axis_angle,
    quat_inverse,
    quat_normalize,
)

mpmath.mp.dps = 50
# Each fit with the fewest points it takes.
FITS = {"line": fit_line_3d, "plane": fit_plane, "circle": fit_circle, "sphere": fit_sphere}
FEWEST = {"line": 2, "plane": 3, "circle": 3, "sphere": 4}
BAND = 1e-9  # relative: closer to the threshold than this, rounding decides


def largest_distance_to_centroid(points) -> mpmath.mpf:
    rows = [[mpmath.mpf(float(v)) for v in row] for row in np.asarray(points)]
    centroid = [mpmath.fsum(column) / len(rows) for column in zip(*rows, strict=True)]
    return max(
        mpmath.sqrt(mpmath.fsum((v - c) ** 2 for v, c in zip(row, centroid, strict=True)))
        for row in rows
    )


def coincide_by_definition(points) -> bool:
    distance = largest_distance_to_centroid(points)
    assume(abs(distance - ZERO_LENGTH) > BAND * ZERO_LENGTH)
    return distance <= ZERO_LENGTH


def fails_as_coincident(fit, points) -> bool:
    try:
        fit(points)
    except DegenerateGeometryError as error:
        return "coincide" in str(error)
    return False


def test_the_threshold_is_blenders_smallest_merge_distance():
    # bpy.ops.mesh.remove_doubles(threshold=...) and dissolve_degenerate: hard minimum 1e-6
    assert ZERO_LENGTH == 1e-6


@pytest.mark.parametrize("shape", FITS)
def test_points_a_float32_apart_coincide_for_every_fit(shape):
    # The smallest normal float32 apart: distinct numbers, one point for any Blender tool.
    tiny = float(np.finfo(np.float32).tiny)
    points = [[0.0, 0.0, 0.0], [0.0, 0.0, tiny], [tiny, 0.0, 0.0], [0.0, tiny, tiny]]
    with pytest.raises(DegenerateGeometryError, match="coincide"):
        FITS[shape](points)


@pytest.mark.parametrize("offset", [0.0, 1e8, -3e5])
def test_line_just_beyond_the_threshold_is_fitted_far_from_the_origin(offset):
    # Two points 2.2e-6 apart: each 1.1e-6 from the centroid, so not coincident.
    points = np.array([[offset, 0.0, 0.0], [offset, 0.0, 2.2e-6]])
    assert largest_distance_to_centroid(points) > ZERO_LENGTH
    fit = fit_line_3d(points)
    np.testing.assert_allclose(fit.direction, [0.0, 0.0, 1.0], atol=1e-9)
    with pytest.raises(DegenerateGeometryError, match="coincide"):
        fit_line_3d(np.array([[offset, 0.0, 0.0], [offset, 0.0, 1.8e-6]]))


@given(
    count=st.integers(2, 7),
    offset=st.sampled_from([0.0, 1.0, -250.0, 1e8]),
    exponent=st.floats(-8.0, -4.5),
    seed=st.integers(0, 2**32 - 1),
)
def test_fits_refuse_exactly_the_sets_that_coincide_by_definition(count, offset, exponent, seed):
    rng = np.random.default_rng(seed)
    points = offset + rng.normal(size=(count, 3)) * 10.0**exponent
    coincident = coincide_by_definition(points)
    for shape, fit in FITS.items():
        if count >= FEWEST[shape]:
            assert fails_as_coincident(fit, points) == coincident, shape
    if not coincident:
        assert fit_line_3d(points).count == count  # two distinct points make a line


def test_vertical_line_in_y_of_x_uses_the_same_rule():
    with pytest.raises(DegenerateGeometryError, match="vertical"):
        fit_line_2d([3.0, 3.0 + 1e-6, 3.0 + 1.5e-6], [0.0, 1.0, 2.0])  # each within 1e-6
    fit = fit_line_2d([3.0, 3.0 + 2.5e-6], [0.0, 1.0])
    assert fit.slope == pytest.approx(1.0 / 2.5e-6, rel=1e-6)


@pytest.mark.parametrize(
    ("scale", "valid"), [(1e-7, False), (3.5e-7, False), (3.6e-7, True), (1.0, True)]
)
def test_triangles_and_polygons_of_coincident_corners_have_zero_area(scale, valid):
    # A right triangle with legs 3 and 4 times the scale: the farthest corner is
    # √(1 + (8/3)²) = 2.848 times the scale from the centroid.
    corners = np.array([[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [0.0, 4.0, 2.0]]) * [scale, scale, 1]
    farthest = float(largest_distance_to_centroid(corners))
    assert (farthest > ZERO_LENGTH) == valid
    point = corners.mean(axis=0)
    if valid:
        np.testing.assert_allclose(barycentric(point, *corners).weights, [1 / 3] * 3)
        np.testing.assert_allclose(polygon_weights(point, corners).weights, [1 / 3] * 3)
    else:
        with pytest.raises(DegenerateGeometryError, match="zero area"):
            barycentric(point, *corners)
        with pytest.raises(DegenerateGeometryError, match="zero area"):
            polygon_weights(point, corners)


@pytest.mark.parametrize(
    "vector", [[0.0, 0.0, ZERO_LENGTH], [6e-7, 8e-7 * (1 - 1e-9), 0.0], [1e-300, 0, 0]]
)
def test_vectors_no_longer_than_the_threshold_are_zero(vector):
    assert mpmath.norm([mpmath.mpf(v) for v in vector]) <= ZERO_LENGTH
    with pytest.raises(DegenerateGeometryError, match="zero length"):
        intersect_rays_spheres([0.0, 0.0, 0.0], vector, [0.0, 0.0, 5.0], 1.0)
    with pytest.raises(DegenerateGeometryError, match="zero length"):
        quat_from_axis_angle(vector, 1.0)
    with pytest.raises(DegenerateGeometryError, match="zero quaternion"):
        quat_normalize([*vector, 0.0])
    with pytest.raises(DegenerateGeometryError, match="zero quaternion"):
        quat_inverse([0.0, *vector])


def test_vectors_just_longer_than_the_threshold_are_used():
    vector = [0.0, 0.0, 1.01 * ZERO_LENGTH]
    assert intersect_rays_spheres([0, 0, 0], vector, [0, 0, 5], 1.0).t == pytest.approx(
        4.0 / vector[2], rel=1e-15
    )
    np.testing.assert_allclose(quat_normalize([0.0, *vector]), [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(
        quat_from_axis_angle(vector, np.pi), [0.0, 0.0, 0.0, 1.0], atol=1e-15
    )
