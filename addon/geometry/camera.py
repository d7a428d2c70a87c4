# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Primary camera rays the way Blender's camera defines them, and image passes of their hits.

The view plane follows Blender's ``BKE_camera_params_compute_viewplane``
(``source/blender/blenkernel/intern/camera.cc``): the sensor size is the sensor width
unless the fit is vertical; the fit is horizontal when ``AUTO`` and the image is at least
as wide as it is tall (pixel aspect included); then, with ``winx``/``winy`` the render
size in pixels and ``ycor = aspect_y / aspect_x``,

- ``viewfac = winx`` (horizontal fit) or ``ycor · winy`` (vertical fit),
- ``pixsize = sensor / lens / viewfac`` (perspective, on the plane at distance 1) or
  ``ortho_scale / viewfac`` (orthographic),
- the plane spans ``x ∈ ±winx/2 + shift_x · viewfac`` and
  ``y ∈ ±ycor · winy/2 + shift_y · viewfac``, times ``pixsize``.

A pixel's ray goes through its centre. Perspective rays start at the camera and pass
through ``(x, y, -1)`` in camera space; orthographic rays start at ``(x, y, 0)`` and run
along ``-z``. Directions are unit length, so ``t`` is the distance from the camera (its
plane, for orthographic) in world units, and the clipping distances (planes
perpendicular to the view axis, as in Blender) become per-ray bounds on ``t``. The
camera's world matrix loses its scale first, as Cycles does.

Pixels are ordered like Blender image pixels: rows from the bottom, left to right.
"""

from dataclasses import dataclass

import numpy as np

from ._arrays import require_finite
from .errors import DegenerateGeometryError
from .kernel import dot3

SENSOR_FITS = ("AUTO", "HORIZONTAL", "VERTICAL")
PASSES = ("DEPTH", "NORMAL", "INDEX", "LAMBERT", "SHADOW", "AMBIENT_OCCLUSION")
# Passes whose pixels are shaded by occlusion rays (``shade_pass``'s ``light``).
LIGHT_PASSES = ("SHADOW", "AMBIENT_OCCLUSION")

_GOLDEN_RATIO_CONJUGATE = 0.6180339887498949
# Where in its pixel a pixel's ray passes by default.
CENTRE = (0.5, 0.5)


@dataclass(frozen=True)
class CameraParameters:
    """What a camera ray needs of a Blender camera and the render settings.

    ``matrix`` is the camera's ``(4, 4)`` world matrix; ``resolution`` the render size
    in pixels after the resolution percentage (see :func:`render_size`); lengths are in
    Blender units except ``lens`` and the sensor, in millimetres.
    """

    matrix: np.ndarray
    resolution: tuple[int, int]
    orthographic: bool = False
    lens: float = 50.0
    ortho_scale: float = 6.0
    sensor_width: float = 36.0
    sensor_height: float = 24.0
    sensor_fit: str = "AUTO"
    shift: tuple[float, float] = (0.0, 0.0)
    pixel_aspect: tuple[float, float] = (1.0, 1.0)
    clip: tuple[float, float] = (0.1, 1000.0)


@dataclass(frozen=True)
class CameraRays:
    """One ray per pixel: ``origins`` ``(3,)`` (perspective) or ``(N, 3)``, unit
    ``directions`` ``(N, 3)``, the clipping bounds ``t_min``/``t_max`` ``(N,)``, and the
    image ``width`` × ``height`` (``N = width · height``, rows from the bottom)."""

    origins: np.ndarray
    directions: np.ndarray
    t_min: np.ndarray
    t_max: np.ndarray
    width: int
    height: int


def render_size(resolution_x: int, resolution_y: int, percentage: int) -> tuple[int, int]:
    """The rendered image size: Blender's ``resolution · percentage / 100``, rounded down.

    Parameters
    ----------
    resolution_x, resolution_y : int
        The scene's render resolution in pixels.
    percentage : int
        The resolution percentage.

    Returns
    -------
    tuple of int
        ``(width, height)`` in pixels.
    """
    return (int(resolution_x) * int(percentage)) // 100, (
        int(resolution_y) * int(percentage)
    ) // 100


def _validate(camera: CameraParameters) -> None:
    width, height = camera.resolution
    if width < 1 or height < 1:
        raise DegenerateGeometryError(
            "the render size is {width} × {height} pixels; it needs at least one pixel",
            width=width,
            height=height,
        )
    if camera.sensor_fit not in SENSOR_FITS:
        raise ValueError(f"sensor_fit must be one of {SENSOR_FITS}, not {camera.sensor_fit!r}")
    values = (
        camera.lens,
        camera.ortho_scale,
        camera.sensor_width,
        camera.sensor_height,
        *camera.pixel_aspect,
    )
    require_finite(np.array([*values, *camera.shift, *camera.clip]), "camera settings")
    if min(values) <= 0.0:
        raise DegenerateGeometryError(
            "the camera's lens, sensor, orthographic scale and pixel aspect must be positive"
        )
    if not 0.0 <= camera.clip[0] < camera.clip[1]:
        raise DegenerateGeometryError(
            "the camera clips from {start} to {end}; give 0 <= clip start < clip end",
            start=camera.clip[0],
            end=camera.clip[1],
        )


def view_plane(camera: CameraParameters) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` of the view plane in camera space (see the module).

    Parameters
    ----------
    camera : CameraParameters
        The camera and render settings.

    Returns
    -------
    tuple of float
        ``(x_min, x_max, y_min, y_max)``. For a perspective camera the plane lies at
        distance 1 in front of the camera; for an orthographic one it is the camera's own
        plane.

    Raises
    ------
    DegenerateGeometryError
        For a render size below one pixel, a non-positive lens, sensor, orthographic scale
        or pixel aspect, or clipping that is not ``0 <= start < end``.
    NonFiniteInputError
        For NaN or infinity in the settings.
    ValueError
        For an unknown ``sensor_fit``.
    """
    _validate(camera)
    width, height = camera.resolution
    aspect_x, aspect_y = camera.pixel_aspect
    y_correction = aspect_y / aspect_x
    horizontal = camera.sensor_fit == "HORIZONTAL" or (
        camera.sensor_fit == "AUTO" and aspect_x * width >= aspect_y * height
    )
    view_factor = width if horizontal else y_correction * height
    if camera.orthographic:
        size = camera.ortho_scale
    else:
        sensor = camera.sensor_height if camera.sensor_fit == "VERTICAL" else camera.sensor_width
        size = sensor / camera.lens
    pixel = size / view_factor
    dx, dy = camera.shift[0] * view_factor, camera.shift[1] * view_factor
    return (
        (-0.5 * width + dx) * pixel,
        (0.5 * width + dx) * pixel,
        (-0.5 * y_correction * height + dy) * pixel,
        (0.5 * y_correction * height + dy) * pixel,
    )


def rigid_part(matrix) -> np.ndarray:
    """The world matrix without scale: unit rotation columns, same translation.

    Parameters
    ----------
    matrix : array_like, shape (4, 4)
        A camera-to-world matrix.

    Returns
    -------
    numpy.ndarray, shape (4, 4)
        The matrix with each of its first three columns scaled to unit length.

    Raises
    ------
    DegenerateGeometryError
        On a zero scale.
    NonFiniteInputError
        For NaN or infinity in the matrix.
    """
    matrix = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    require_finite(matrix, "camera matrix")
    lengths = np.linalg.norm(matrix[:3, :3], axis=0)
    if np.any(lengths == 0.0):
        raise DegenerateGeometryError("the camera has a zero scale; give every axis a scale")
    rigid = matrix.copy()
    rigid[:3, :3] /= lengths
    return rigid


@dataclass(frozen=True)
class PixelGrid:
    """What every camera ray is made of: the pixel centres ``x`` ``(width,)`` and ``y``
    ``(height,)`` on the view plane, the rigid camera's ``rotation`` ``(3, 3)`` and
    ``location`` ``(3,)``, whether it is ``orthographic``, and its ``clip`` distances."""

    x: np.ndarray
    y: np.ndarray
    rotation: np.ndarray
    location: np.ndarray
    orthographic: bool
    clip: tuple[float, float]


def full_window(camera: CameraParameters) -> tuple[int, int, int, int]:
    """``(x, y, width, height)``: the window of every pixel of ``camera``'s image."""
    return (0, 0, *camera.resolution)


def pixel_grid(camera: CameraParameters, jitter=CENTRE, window: tuple | None = None) -> PixelGrid:
    """The :class:`PixelGrid` of ``camera``; raises as :func:`camera_rays`.

    ``jitter`` ``(jx, jy)`` in ``[0, 1)`` is where in every pixel the rays pass
    (``(0.5, 0.5)``: the centre); ``window`` ``(x, y, width, height)`` the rectangle of
    pixels cast (default the whole image; a border render casts part of it).
    """
    x_min, x_max, y_min, y_max = view_plane(camera)
    width, height = camera.resolution
    left, bottom, columns, rows = full_window(camera) if window is None else window
    if not (left >= 0 and bottom >= 0 and columns >= 1 and rows >= 1):
        raise ValueError(f"the window {window} has no pixel")
    if left + columns > width or bottom + rows > height:
        raise ValueError(f"the window {window} reaches outside the {width} × {height} image")
    jx, jy = (float(v) for v in jitter)
    x = x_min + (np.arange(left, left + columns) + jx) * ((x_max - x_min) / width)
    y = y_min + (np.arange(bottom, bottom + rows) + jy) * ((y_max - y_min) / height)
    rigid = rigid_part(camera.matrix)
    clip = (float(camera.clip[0]), float(camera.clip[1]))
    return PixelGrid(x, y, rigid[:3, :3].copy(), rigid[:3, 3].copy(), camera.orthographic, clip)


def pixel_samples(samples: int, seed: int = 0) -> np.ndarray:
    """Where in a pixel each of ``samples`` antialiasing samples passes, ``(S, 2)``.

    The samples are stratified in both axes (N-rooks, Shirley's "multi-jittered"
    sampling without the 2D strata): sample ``s`` lies in column stratum ``c(s)`` and in
    row stratum ``π(c(s))`` of a random permutation ``π``, uniformly jittered within
    both; the numbers come from numpy's PCG64 seeded with ``seed``, so a render is the
    same every time. The first sample passes through the pixel centre, so the passes
    taken at the centre (Depth, Normal, …) share its hits: it is the sample of stratum
    ``k = ⌊S / 2⌋`` in both axes (``π(k) = k``), the one stratum whose cell holds the
    centre, placed there (its cell's corner for even ``S``, its middle for odd ``S``)
    instead of jittered. One sample is the centre alone.

    Parameters
    ----------
    samples : int
        At least 1.
    seed : int
        The random numbers' seed.

    Returns
    -------
    numpy.ndarray, shape (samples, 2)
        ``(jx, jy)`` in ``[0, 1)`` per sample, ``(0.5, 0.5)`` first.
    """
    samples = int(samples)
    if samples < 1:
        raise ValueError(f"samples must be at least 1, not {samples}")
    if samples == 1:
        return np.array([CENTRE])
    generator = np.random.Generator(np.random.PCG64(seed))
    rows = generator.permutation(samples)
    jitter = generator.random((samples, 2))
    middle = samples // 2
    swap = int(np.flatnonzero(rows == middle)[0])  # π(middle) = middle
    rows[swap], rows[middle] = rows[middle], middle
    jitter[middle] = 0.5 * samples - middle  # (middle + jitter) / S = 1/2 exactly
    columns = np.roll(np.arange(samples), -middle)  # the centre's stratum first
    strata = np.column_stack((columns, rows[columns]))
    return (strata + jitter[columns]) / samples


def camera_rays(camera: CameraParameters, jitter=CENTRE, window=None) -> CameraRays:
    """One ray through each pixel centre (see the module docstring for the model).

    Parameters
    ----------
    camera : CameraParameters
        The camera's ``(4, 4)`` world matrix and the render settings.
    jitter, window : optional
        Where in each pixel the rays pass and which pixels (see :func:`pixel_grid`);
        the width and height of the rays are the window's.

    Returns
    -------
    CameraRays
        ``origins`` of shape ``(3,)`` (perspective: the camera) or ``(N, 3)``
        (orthographic), unit ``directions`` ``(N, 3)``, clipping bounds ``t_min`` and
        ``t_max`` ``(N,)``, ``N = width · height``, rows from the bottom.

    Raises
    ------
    DegenerateGeometryError
        For settings without a view plane (see :func:`view_plane`) or a zero scale.
    NonFiniteInputError
        For NaN or infinity in the matrix or the settings.

    Rotations are written out per component, ``(a_0 r_k0 + a_1 r_k1) + a_2 r_k2``, the
    order the native render (``cg_render_spheres``) repeats.
    """
    grid = pixel_grid(camera, jitter, window)
    x, y, rotation, location = grid.x, grid.y, grid.rotation, grid.location
    width, height = len(x), len(y)
    count = width * height
    start, end = grid.clip
    if grid.orthographic:
        plane_x = np.tile(x, height)
        plane_y = np.repeat(y, width)
        origins = np.empty((count, 3))
        for k in range(3):
            origins[:, k] = (location[k] + plane_x * rotation[k, 0]) + plane_y * rotation[k, 1]
        directions = np.broadcast_to(-rotation[:, 2], (count, 3)).copy()
        return CameraRays(
            origins, directions, np.full(count, start), np.full(count, end), width, height
        )
    # (x, y, -1) / |(x, y, -1)| per pixel, turned into the world per component.
    length = np.sqrt((x * x)[np.newaxis, :] + (y * y)[:, np.newaxis] + 1.0)
    local_x = (x / length).reshape(count)
    local_y = (y[:, np.newaxis] / length).reshape(count)
    local_z = (-1.0 / length).reshape(count)
    directions = np.empty((count, 3))
    for k in range(3):
        directions[:, k] = (local_x * rotation[k, 0] + local_y * rotation[k, 1]) + (
            local_z * rotation[k, 2]
        )
    length = length.reshape(count)
    return CameraRays(location.copy(), directions, start * length, end * length, width, height)


# --- image passes of camera-ray hits -----------------------------------------------------


def false_colors(keys: np.ndarray) -> np.ndarray:
    """Distinct, stable colours in ``[0, 1]`` for integer keys.

    Hues step by the golden ratio (consecutive keys get far-apart hues) at full saturation
    and value; the HSV → RGB conversion is the standard hexcone one.

    Parameters
    ----------
    keys : array_like of int, shape (N,)
        What was hit, one key per pixel.

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        RGB per key, float64.
    """
    hue = np.mod(np.asarray(keys, dtype=np.float64) * _GOLDEN_RATIO_CONJUGATE, 1.0) * 6.0
    k = np.mod(np.array([5.0, 3.0, 1.0]) + hue[:, np.newaxis], 6.0)
    return 1.0 - np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0)


def shade_pass(
    render_pass: str, t, normals, directions, keys, width: int, height: int, light=None
) -> np.ndarray:
    """A display image of one pass of camera-ray hits.

    Alpha is 1 on hits and 0 on the background (black). Passes:

    - ``"DEPTH"``: ``1`` at the nearest hit falling linearly to ``0.1`` at the farthest;
    - ``"NORMAL"``: the world normal as colour, ``(n + 1) / 2``;
    - ``"INDEX"``: :func:`false_colors` of ``keys``;
    - ``"LAMBERT"``: ``max(0, -n·d)``, a light at the camera;
    - ``"SHADOW"``: a white diffuse surface lit by ``light`` ``(N, 3)``, the irradiance
      :func:`.lighting.direct_light` gives: ``light / π``, clipped to ``[0, 1]`` (what
      Cycles renders for it, in linear values);
    - ``"AMBIENT_OCCLUSION"``: ``light`` ``(N,)``, the unoccluded fraction, as grey.

    Parameters
    ----------
    render_pass : str
        One of ``PASSES``.
    t : numpy.ndarray, shape (N,)
        Hit distances, ``inf`` where nothing is hit.
    normals : numpy.ndarray, shape (N, 3)
        Unit hit normals.
    directions : numpy.ndarray, shape (N, 3), or None
        Unit ray directions; read by ``"LAMBERT"`` only.
    keys : numpy.ndarray of int, shape (N,), or None
        What was hit; read by ``"INDEX"`` only.
    width, height : int
        The image size, ``N = width · height``.
    light : numpy.ndarray, shape (N, 3) or (N,), optional
        The light passes' shading; read by ``"SHADOW"`` and ``"AMBIENT_OCCLUSION"`` only.

    Returns
    -------
    numpy.ndarray of float32, shape (height, width, 4)
        RGBA, rows from the bottom.

    Raises
    ------
    ValueError
        For an unknown ``render_pass``.
    """
    if render_pass not in PASSES:
        raise ValueError(f"render_pass must be one of {PASSES}, not {render_pass!r}")
    image = np.zeros((len(t), 4), dtype=np.float32)
    hit = np.isfinite(t)
    if render_pass == "INDEX":
        rows = np.flatnonzero(hit)
        image[rows, :3] = false_colors(keys[rows])
    elif hit.any():
        # Evaluated on every pixel (per pixel the same arithmetic as on the hit pixels
        # alone; the background's inf and NaN stay in its own pixels), kept where a ray hit.
        if render_pass == "DEPTH":
            hit_t = t[hit]
            near, far = float(hit_t.min()), float(hit_t.max())
            span = far - near if far > near else 1.0
            color = (1.0 - 0.9 * (t - near) / span)[:, np.newaxis]
        elif render_pass == "NORMAL":
            color = 0.5 * (normals + 1.0)
        elif render_pass == "SHADOW":
            color = np.clip(np.asarray(light) / np.pi, 0.0, 1.0)
        elif render_pass == "AMBIENT_OCCLUSION":
            color = np.asarray(light)[:, np.newaxis]
        else:
            # per component, the order the native render repeats
            color = np.maximum(-dot3(normals.T, directions.T), 0.0)[:, np.newaxis]
        np.copyto(image[:, :3], color, casting="same_kind", where=hit[:, np.newaxis])
    image[:, 3] = hit
    return image.reshape(height, width, 4)


# --- data passes of camera-ray hits, as Cycles defines them ---------------------------------


def camera_depth(grid: PixelGrid, t) -> np.ndarray:
    """``(N,)`` the camera-space depth of hits at distance ``t`` ``(N,)`` along the rays of
    ``grid`` (``N = len(x) · len(y)``, rows from the bottom): Cycles' Z pass, the distance
    of the hit from the camera's plane, not along its ray. A perspective ray through
    ``(x, y, -1)`` reaches depth ``t / |(x, y, -1)|``; an orthographic ray runs along
    the view axis, so its depth is ``t``. ``inf`` stays ``inf`` (a miss)."""
    t = np.asarray(t, dtype=np.float64)
    if grid.orthographic:
        return t.copy()
    length = np.sqrt((grid.x * grid.x)[np.newaxis, :] + (grid.y * grid.y)[:, np.newaxis] + 1.0)
    return t / length.reshape(-1)


def hit_positions(grid: PixelGrid, t) -> np.ndarray:
    """``(N, 3)`` the world points at distance ``t`` ``(N,)`` along the rays of ``grid``:
    ``location + s (x r_0 + y r_1) - z r_2`` with ``z`` the :func:`camera_depth` and
    ``s = z`` (perspective) or 1 (orthographic), ``r_k`` the camera's axes. NaN or
    ``inf`` where ``t`` is ``inf``."""
    depth = camera_depth(grid, t)
    width, height = len(grid.x), len(grid.y)
    plane_x = np.tile(grid.x, height)
    plane_y = np.repeat(grid.y, width)
    scale = 1.0 if grid.orthographic else depth
    with np.errstate(invalid="ignore"):
        return (
            grid.location
            + (scale * plane_x)[:, np.newaxis] * grid.rotation[:, 0]
            + (scale * plane_y)[:, np.newaxis] * grid.rotation[:, 1]
            - depth[:, np.newaxis] * grid.rotation[:, 2]
        )


def camera_from_projection(view_to_world, projection, resolution) -> CameraParameters:
    """The :class:`CameraParameters` of a view given by OpenGL matrices (a 3D View's).

    ``view_to_world`` ``(4, 4)`` is the inverse of the view matrix; ``projection``
    ``(4, 4)`` the window (projection) matrix, perspective or orthographic, with any
    off-centre frustum (a viewport's camera view, zoom and pan); ``resolution`` the
    image size in pixels. On the plane at distance 1 (perspective), ``P₀₀ x - P₀₂ = ±1``
    at the frustum's sides, so the view plane is centred at ``P₀₂ / P₀₀`` with half-width
    ``1 / P₀₀``: a horizontally fitted 36 mm sensor with lens ``18 P₀₀`` and shift
    ``P₀₂ / 2`` (``P₁₂ P₀₀ / (2 P₁₁)`` vertically). Orthographic: scale ``2 / P₀₀``,
    shift ``-P₀₃ / 2`` (``-P₁₃ P₀₀ / (2 P₁₁)``). The clipping distances come from
    ``P₂₂`` and ``P₂₃``; an orthographic near plane behind the eye (a viewport's) moves
    the eye back to it.
    """
    matrix = np.array(view_to_world, dtype=np.float64).reshape(4, 4)
    p = np.asarray(projection, dtype=np.float64).reshape(4, 4)
    orthographic = p[3, 3] == 1.0
    if orthographic:
        near, far = (p[2, 3] + 1.0) / p[2, 2], (p[2, 3] - 1.0) / p[2, 2]
        if near < 0.0:
            matrix[:3, 3] -= near * matrix[:3, 2] / np.linalg.norm(matrix[:3, 2])
            near, far = 0.0, far - near
        shift = (-p[0, 3] / 2.0, -p[1, 3] * p[0, 0] / (2.0 * p[1, 1]))
    else:
        near, far = p[2, 3] / (p[2, 2] - 1.0), p[2, 3] / (p[2, 2] + 1.0)
        shift = (p[0, 2] / 2.0, p[1, 2] * p[0, 0] / (2.0 * p[1, 1]))
    return CameraParameters(
        matrix=matrix,
        resolution=(int(resolution[0]), int(resolution[1])),
        orthographic=bool(orthographic),
        lens=18.0 * p[0, 0],
        ortho_scale=2.0 / p[0, 0],
        sensor_width=36.0,
        sensor_fit="HORIZONTAL",
        shift=shift,
        clip=(float(near), float(far)),
    )
