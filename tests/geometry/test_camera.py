# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Camera rays and image passes: Blender's view plane by hand, pixel centres, bad input.

The expected view planes are worked out by hand from the sensor, lens and resolution
(the formulas of Blender's ``BKE_camera_params_compute_viewplane``); the Blender tests
check the same rays against Blender's own ``world_to_camera_view``.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from addon.geometry import (
    CameraParameters,
    DegenerateGeometryError,
    NonFiniteInputError,
    camera_rays,
    render_size,
    shade_pass,
)
from addon.geometry.camera import false_colors, pixel_samples, rigid_part, view_plane

IDENTITY = np.eye(4)


def params(**values):
    values.setdefault("matrix", IDENTITY)
    values.setdefault("resolution", (1920, 1080))
    return CameraParameters(**values)


# --- the view plane ----------------------------------------------------------------------


def test_default_camera_fits_the_sensor_width_to_a_landscape_image():
    x_min, x_max, y_min, y_max = view_plane(params())
    assert (x_min, x_max) == pytest.approx((-0.36, 0.36))  # 36 mm / 50 mm / 2
    assert (y_min, y_max) == pytest.approx((-0.36 * 1080 / 1920, 0.36 * 1080 / 1920))


def test_auto_fit_on_a_portrait_image_puts_the_sensor_width_across_the_height():
    _x_min, x_max, y_min, y_max = view_plane(params(resolution=(1080, 1920)))
    assert (y_min, y_max) == pytest.approx((-0.36, 0.36))
    assert x_max == pytest.approx(0.36 * 1080 / 1920)


def test_vertical_fit_uses_the_sensor_height():
    _x_min, x_max, y_min, y_max = view_plane(params(sensor_fit="VERTICAL", sensor_height=24.0))
    assert (y_min, y_max) == pytest.approx((-0.24, 0.24))
    assert x_max == pytest.approx(0.24 * 1920 / 1080)


def test_horizontal_fit_on_a_portrait_image_keeps_the_width():
    _x_min, x_max, *_ = view_plane(params(resolution=(1080, 1920), sensor_fit="HORIZONTAL"))
    assert x_max == pytest.approx(0.36)


def test_shift_moves_the_plane_by_a_fraction_of_the_fitted_side():
    x_min, x_max, _y_min, y_max = view_plane(params(shift=(0.25, -0.1)))
    width = 0.72
    assert (x_min, x_max) == pytest.approx((-0.36 + 0.25 * width, 0.36 + 0.25 * width))
    assert y_max == pytest.approx(0.36 * 1080 / 1920 - 0.1 * width)


def test_pixel_aspect_stretches_the_plane_vertically():
    _x_min, x_max, y_min, y_max = view_plane(params(resolution=(100, 100), pixel_aspect=(1, 2)))
    # 100 × 200 "square" units are taller than wide: a vertical fit with the width sensor.
    assert (y_min, y_max) == pytest.approx((-0.36, 0.36))
    assert x_max == pytest.approx(0.18)


def test_orthographic_plane_is_the_ortho_scale():
    x_min, x_max, _y_min, y_max = view_plane(params(orthographic=True, ortho_scale=6.0))
    assert (x_min, x_max) == pytest.approx((-3.0, 3.0))
    assert y_max == pytest.approx(3.0 * 1080 / 1920)


def test_render_size_applies_the_percentage_like_blender():
    assert render_size(1920, 1080, 50) == (960, 540)
    assert render_size(1001, 333, 33) == (330, 109)


# --- rays --------------------------------------------------------------------------------


def test_perspective_rays_pass_through_pixel_centres_rows_from_the_bottom():
    rays = camera_rays(params(resolution=(4, 2), lens=36.0))  # plane ±0.5 × ±0.25
    assert rays.origins.shape == (3,)
    assert rays.directions.shape == (8, 3)
    np.testing.assert_allclose(np.linalg.norm(rays.directions, axis=1), 1.0, rtol=1e-15)
    plane = rays.directions / -rays.directions[:, 2:3]
    expected_x = np.tile([-0.375, -0.125, 0.125, 0.375], 2)
    expected_y = np.repeat([-0.125, 0.125], 4)
    np.testing.assert_allclose(plane[:, 0], expected_x, atol=1e-15)
    np.testing.assert_allclose(plane[:, 1], expected_y, atol=1e-15)


def test_perspective_clipping_is_a_plane_depth():
    rays = camera_rays(params(resolution=(16, 9), clip=(0.5, 20.0)))
    depth_near = -(rays.directions * rays.t_min[:, np.newaxis])[:, 2]
    depth_far = -(rays.directions * rays.t_max[:, np.newaxis])[:, 2]
    np.testing.assert_allclose(depth_near, 0.5, rtol=1e-14)
    np.testing.assert_allclose(depth_far, 20.0, rtol=1e-14)


def test_rays_follow_the_camera_matrix_without_its_scale():
    angle = math.radians(30.0)
    rotation = np.array(
        [[1, 0, 0], [0, math.cos(angle), -math.sin(angle)], [0, math.sin(angle), math.cos(angle)]]
    )
    matrix = np.eye(4)
    matrix[:3, :3] = rotation @ np.diag([2.0, 3.0, 0.5])
    matrix[:3, 3] = (1.0, -2.0, 3.0)
    rays = camera_rays(params(matrix=matrix, resolution=(3, 3)))
    np.testing.assert_allclose(rays.origins, (1.0, -2.0, 3.0))
    centre = rays.directions[4]
    np.testing.assert_allclose(centre, -rotation[:, 2], atol=1e-15)
    np.testing.assert_allclose(rigid_part(matrix)[:3, :3], rotation, atol=1e-15)


def test_orthographic_rays_are_parallel_from_the_camera_plane():
    rays = camera_rays(params(resolution=(4, 2), orthographic=True, ortho_scale=8.0))
    np.testing.assert_array_equal(rays.directions, np.tile([0.0, 0.0, -1.0], (8, 1)))
    np.testing.assert_allclose(rays.origins[:, 0], np.tile([-3.0, -1.0, 1.0, 3.0], 2))
    np.testing.assert_allclose(rays.origins[:, 1], np.repeat([-1.0, 1.0], 4))
    np.testing.assert_array_equal(rays.origins[:, 2], 0.0)
    np.testing.assert_array_equal(rays.t_min, 0.1)


@given(
    width=st.integers(1, 40),
    height=st.integers(1, 40),
    lens=st.floats(5.0, 300.0),
    shift=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
    fit=st.sampled_from(["AUTO", "HORIZONTAL", "VERTICAL"]),
)
def test_every_ray_reprojects_to_its_pixel_centre(width, height, lens, shift, fit):
    camera = params(resolution=(width, height), lens=lens, shift=shift, sensor_fit=fit)
    rays = camera_rays(camera)
    x_min, x_max, y_min, y_max = view_plane(camera)
    plane = rays.directions / -rays.directions[:, 2:3]
    column = (plane[:, 0] - x_min) / (x_max - x_min) * width
    row = (plane[:, 1] - y_min) / (y_max - y_min) * height
    np.testing.assert_allclose(column, np.tile(np.arange(width) + 0.5, height), atol=1e-9)
    np.testing.assert_allclose(row, np.repeat(np.arange(height) + 0.5, width), atol=1e-9)


@given(st.integers(1, 64), st.integers(0, 2**32))
def test_pixel_samples_are_n_rooks_with_the_centre_first(samples, seed):
    """Every column and every row stratum of the pixel holds one sample, in [0, 1), and
    the first sample is the centre exactly (the data passes share its hits)."""
    jitter = pixel_samples(samples, seed)
    assert jitter.shape == (samples, 2)
    assert jitter[0].tolist() == [0.5, 0.5]
    assert np.all((jitter >= 0.0) & (jitter < 1.0))
    for axis in range(2):
        strata = np.floor(jitter[:, axis] * samples).astype(int)
        assert sorted(strata) == list(range(samples))
    np.testing.assert_array_equal(pixel_samples(samples, seed), jitter)  # reproducible


def test_pixel_samples_other_than_the_centre_are_jittered():
    jitter = pixel_samples(16)
    offsets = jitter * 16 - np.floor(jitter * 16)  # where in its stratum each sample lies
    assert len(np.unique(offsets[1:].round(6))) == 30  # no two alike, none forced
    with pytest.raises(ValueError, match="at least 1"):
        pixel_samples(0)


@pytest.mark.parametrize(
    ("values", "error"),
    [
        ({"resolution": (0, 10)}, DegenerateGeometryError),
        ({"lens": 0.0}, DegenerateGeometryError),
        ({"ortho_scale": -1.0, "orthographic": True}, DegenerateGeometryError),
        ({"clip": (5.0, 1.0)}, DegenerateGeometryError),
        ({"shift": (math.nan, 0.0)}, NonFiniteInputError),
        ({"matrix": np.full((4, 4), math.nan)}, NonFiniteInputError),
        ({"matrix": np.diag([1.0, 0.0, 1.0, 1.0])}, DegenerateGeometryError),
    ],
)
def test_bad_cameras_raise_domain_errors(values, error):
    with pytest.raises(error):
        camera_rays(params(**values))


def test_unknown_sensor_fit_is_a_value_error():
    with pytest.raises(ValueError, match="sensor_fit"):
        camera_rays(params(sensor_fit="DIAGONAL"))


# --- passes ------------------------------------------------------------------------------


def hits_of_two_pixels():
    t = np.array([2.0, np.inf, 4.0, 3.0])
    normals = np.array([[0, 0, 1.0], [np.nan] * 3, [0, 0.6, 0.8], [1.0, 0, 0]])
    directions = np.tile([0.0, 0.0, -1.0], (4, 1))
    keys = np.array([0, -1, 1, 2])
    return t, normals, directions, keys


def test_depth_pass_is_bright_near_dark_far_and_black_background():
    image = shade_pass("DEPTH", *hits_of_two_pixels(), 2, 2).reshape(4, 4)
    np.testing.assert_allclose(image[:, 0], [1.0, 0.0, 0.1, 0.55], rtol=1e-6)
    np.testing.assert_array_equal(image[:, 3], [1, 0, 1, 1])


def test_lambert_pass_is_the_cosine_to_the_camera():
    image = shade_pass("LAMBERT", *hits_of_two_pixels(), 2, 2).reshape(4, 4)
    np.testing.assert_allclose(image[:, 1], [1.0, 0.0, 0.8, 0.0], atol=1e-7)


def test_normal_and_index_passes():
    normal = shade_pass("NORMAL", *hits_of_two_pixels(), 2, 2).reshape(4, 4)
    np.testing.assert_allclose(normal[0, :3], [0.5, 0.5, 1.0])
    index = shade_pass("INDEX", *hits_of_two_pixels(), 2, 2).reshape(4, 4)
    assert len({tuple(np.round(index[i, :3], 4)) for i in (0, 2, 3)}) == 3
    np.testing.assert_array_equal(index[1], 0.0)
    with pytest.raises(ValueError, match="render_pass"):
        shade_pass("ALBEDO", *hits_of_two_pixels(), 2, 2)


def test_false_colors_are_saturated_and_distinct_for_neighbouring_keys():
    colors = false_colors(np.arange(50))
    assert np.all((colors >= 0.0) & (colors <= 1.0))
    np.testing.assert_allclose(colors.max(axis=1), 1.0)
    np.testing.assert_allclose(colors.min(axis=1), 0.0, atol=1e-12)
    assert np.min(np.linalg.norm(np.diff(colors, axis=0), axis=1)) > 0.3


@pytest.mark.parametrize("orthographic", [False, True])
def test_camera_from_projection_has_the_frustum_of_its_matrix(orthographic):
    """An off-centre OpenGL frustum (glFrustum / glOrtho, hand-built) gives a view plane
    with its sides, and its clipping planes."""
    from addon.geometry.camera import camera_from_projection, view_plane

    left, right, bottom, top, near, far = -0.3, 0.5, -0.2, 0.25, 0.1, 100.0
    width, height = 160, 90  # (right - left) : (top - bottom) = 16 : 9
    if orthographic:
        projection = np.array(
            [
                [2 / (right - left), 0, 0, -(right + left) / (right - left)],
                [0, 2 / (top - bottom), 0, -(top + bottom) / (top - bottom)],
                [0, 0, -2 / (far - near), -(far + near) / (far - near)],
                [0, 0, 0, 1],
            ]
        )
        expected = (left, right, bottom, top)
    else:
        projection = np.array(
            [
                [2 * near / (right - left), 0, (right + left) / (right - left), 0],
                [0, 2 * near / (top - bottom), (top + bottom) / (top - bottom), 0],
                [0, 0, -(far + near) / (far - near), -2 * far * near / (far - near)],
                [0, 0, -1, 0],
            ]
        )
        expected = (left / near, right / near, bottom / near, top / near)
    camera = camera_from_projection(np.eye(4), projection, (width, height))
    np.testing.assert_allclose(view_plane(camera), expected, rtol=1e-12)
    np.testing.assert_allclose(camera.clip, (near, far), rtol=1e-12)


def test_an_orthographic_view_clipping_behind_its_eye_moves_the_eye_back():
    """A viewport's orthographic view clips from -far/2: the camera moves back to the
    near plane and clips from 0, so the same lines are cast over the same span."""
    from addon.geometry.camera import camera_from_projection

    near, far = -50.0, 50.0
    projection = np.diag([0.5, 0.5, -2 / (far - near), 1.0])
    projection[2, 3] = -(far + near) / (far - near)
    camera = camera_from_projection(np.eye(4), projection, (10, 10))
    np.testing.assert_allclose(camera.matrix[:3, 3], (0.0, 0.0, 50.0))
    np.testing.assert_allclose(camera.clip, (0.0, 100.0))
