# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Barycentric coordinates of points on triangles and polygons.

- :func:`barycentric_2d` is the textbook 2D formula, from the x and y components only. It
  is kept for teaching and comparison: it divides by zero for every triangle standing
  perpendicular to the XY plane.
- :func:`barycentric` / :func:`barycentric_batch` work for triangles in any
  orientation. Following Ericson (*Real-Time Collision Detection*, §3.4) the weights are
  ratios of signed areas, never the dot-product (Gram matrix) form that squares the
  conditioning of sliver triangles. Ericson measures the areas in the coordinate plane
  that the normal ``m = (b - a) × (c - a)`` is most aligned with; here they are measured
  along ``m`` itself, ``β = (p - a)·(e₂ × m) / |m|²``, ``γ = (p - a)·(m × e₁) / |m|²``,
  which is Ericson's ratio with all three projections weighted by ``m_k²`` (the dominant
  one dominates): as robust, free of the per-triangle axis branch, and it yields the
  weights of the *orthogonal* projection of ``p`` onto the plane directly, because
  moving ``p`` along ``m`` does not change the areas.
- :func:`polygon_weights` / :func:`polygon_weights_batch` are mean value coordinates
  for n-gons (Floater, CAGD 2003; Hormann & Floater, ACM TOG 2006) with signed angles,
  so they are defined for non-convex polygons too, equal the triangle weights for
  ``n = 3`` and are exact on vertices and edges. A non-planar polygon is projected onto
  its best-fit plane in Newell's sense (the plane of Blender's face normal).
- :func:`face_weights` evaluates a whole mesh's worth of faces (an indexed, ragged
  polygon array) at once, grouped by face size; :func:`triangulation_colors` colors the
  corners of triangulated faces red, green and blue so each triangle shows its weights.

Tolerances:

- A triangle has zero area when its corners coincide (each within
  :data:`.tolerances.ZERO_LENGTH` of their centroid, the rule of every fit) or when
  ``|m| <= DEGENERATE_RTOL · ℓ²`` (``ℓ`` its longest edge): the sine of its smallest
  angle is below about ``1e-12``. A polygon likewise, with ``m`` its Newell area vector
  (for a triangle the same ``m``).
- A point is inside a triangle when every weight is ``>= -tol`` (``INSIDE_TOLERANCE``
  unless given): a weight is the signed distance to the opposite edge divided by the
  triangle's height there, so ``tol`` is a fraction of the height. Inside a polygon means
  a non-zero winding number of the projected point, or a distance to the boundary of at
  most ``tol`` times the longest edge (mean value weights can be negative inside a
  non-convex polygon, so their signs cannot decide it).
"""

from typing import NamedTuple

import numpy as np

from ._arrays import require_finite
from .errors import DegenerateGeometryError, InsufficientInputError
from .tolerances import points_coincide

INSIDE_TOLERANCE = 1e-9
DEGENERATE_RTOL = 1e-12
# A point is on a corner (its weight is exactly 1) when it is within a rounding error of
# it, relative to the farthest corner; on an edge (linear interpolation of its ends) when
# the sine of the angle the edge subtends at the point is within a few rounding errors of 0.
_EPS = np.finfo(np.float64).eps
_EDGE_SINE = 8.0 * _EPS


class BarycentricWeights(NamedTuple):
    """Weights of points on triangles or polygons, with the points' relation to the plane.

    ``weights``: ``(..., k)`` float64, summing to 1 (``k = 3`` for triangles);
    ``distance``: ``(...,)`` signed distance of the point to the plane, positive on the
    side the normal points to (counter-clockwise corners seen from there);
    ``projected``: ``(..., 3)`` the point projected orthogonally onto the plane;
    ``inside``: ``(...,)`` bool, see the module notes for the tolerance;
    ``valid``: ``(...,)`` bool, False for a zero-area triangle or polygon (whose other
    fields are NaN and False). The strict functions raise instead, so there it is all True.
    """

    weights: np.ndarray
    distance: np.ndarray
    projected: np.ndarray
    inside: np.ndarray
    valid: np.ndarray


def _vectors(values, name: str, width: int = 3) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.ndim == 0 or array.shape[-1] != width:
        raise ValueError(f"{name} must have shape ({width},) or (N, {width}), not {array.shape}")
    require_finite(array, name)
    return array


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Dot products over the last axis of 3-vectors (written out: faster than einsum)."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1] + u[..., 2] * v[..., 2]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Cross products over the last axis of 3-vectors."""
    return np.stack(
        (
            u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1],
            u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2],
            u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0],
        ),
        axis=-1,
    )


def barycentric_2d(x, a, b, c) -> np.ndarray:
    """The textbook 2D weights ``(α, β, γ)`` of ``x`` in triangle ``abc``, from x and y only.

    ``den = (By - Cy)(Ax - Cx) + (Cx - Bx)(Ay - Cy)``,
    ``α = ((By - Cy)(Xx - Cx) + (Cx - Bx)(Xy - Cy)) / den``,
    ``β = ((Cy - Ay)(Xx - Cx) + (Ax - Cx)(Xy - Cy)) / den``, ``γ = 1 - α - β``.

    Parameters
    ----------
    x : array_like, shape (2,), (3,), (N, 2) or (N, 3)
        The query point(s); a z component is ignored.
    a, b, c : array_like, shape (2,), (3,), (N, 2) or (N, 3)
        The triangle's corners; all four inputs broadcast against each other.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(α, β, γ)`` per point, float64, summing to 1.

    Raises
    ------
    DegenerateGeometryError
        Where ``den`` is zero: a triangle collinear in XY, which includes every triangle
        perpendicular to the XY plane.
    NonFiniteInputError
        For NaN or infinity in any input.
    ValueError
        For an input without 2 or 3 components.
    """
    arrays = []
    for value, name in ((x, "x"), (a, "a"), (b, "b"), (c, "c")):
        array = np.asarray(value, dtype=np.float64)
        if array.ndim == 0 or array.shape[-1] not in (2, 3):
            raise ValueError(f"{name} must have 2 or 3 components, not shape {array.shape}")
        require_finite(array, name)
        arrays.append(array[..., :2])
    (xx, xy), (ax, ay), (bx, by), (cx, cy) = (np.moveaxis(v, -1, 0) for v in arrays)
    den = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
    if np.any(den == 0.0):
        raise DegenerateGeometryError(
            "The 2D barycentric formula divides by zero: the triangle's projection onto "
            "the XY plane is a line (use the 3D weights for triangles in any orientation)"
        )
    alpha = ((by - cy) * (xx - cx) + (cx - bx) * (xy - cy)) / den
    beta = ((cy - ay) * (xx - cx) + (ax - cx) * (xy - cy)) / den
    return np.stack(np.broadcast_arrays(alpha, beta, 1.0 - alpha - beta), axis=-1)


def barycentric_batch(points, a, b, c, tol: float = INSIDE_TOLERANCE) -> BarycentricWeights:
    """Weights of ``points`` on triangles ``abc`` in 3D; zero-area triangles marked invalid.

    The point is projected orthogonally onto each triangle's plane; see the module notes
    for the formula (Ericson's ratio of signed areas) and the tolerances.

    Parameters
    ----------
    points : array_like, shape (3,) or (N, 3)
        The query points.
    a, b, c : array_like, shape (3,) or (N, 3)
        The corners, counter-clockwise seen from the side the normal points to. All four
        inputs broadcast against each other (many points on one triangle, one point on many
        triangles, or pairwise).
    tol : float, optional
        How far outside a point may be and still count as inside, as a fraction of the
        triangle's height over the edge it is outside of.

    Returns
    -------
    BarycentricWeights
        ``weights`` of shape ``(..., 3)`` = ``(α, β, γ)``; rows of zero-area triangles have
        ``valid`` False, NaN weights and ``inside`` False.

    Raises
    ------
    NonFiniteInputError
        For NaN or infinity in any input.
    ValueError
        For inputs that are not 3-vectors or do not broadcast.
    """
    p, a, b, c = np.broadcast_arrays(
        *(_vectors(v, n) for v, n in ((points, "points"), (a, "a"), (b, "b"), (c, "c")))
    )
    e1, e2, d = b - a, c - a, p - a
    m = _cross(e1, e2)
    mm = _dot(m, m)
    longest = np.maximum(np.maximum(_dot(e1, e1), _dot(e2, e2)), _dot(c - b, c - b))
    corners = np.stack((a, b, c), axis=-2)
    coincident = points_coincide(corners - corners.mean(axis=-2, keepdims=True))
    valid = (np.sqrt(mm) > DEGENERATE_RTOL * longest) & ~coincident
    with np.errstate(divide="ignore", invalid="ignore"):
        inverse = np.where(valid, 1.0 / mm, np.nan)
        beta = _dot(d, _cross(e2, m)) * inverse
        gamma = _dot(d, _cross(m, e1)) * inverse
        unit = m * np.sqrt(inverse)[..., np.newaxis]
    weights = np.stack((1.0 - beta - gamma, beta, gamma), axis=-1)
    distance = _dot(d, unit)
    projected = p - distance[..., np.newaxis] * unit
    inside = valid & np.all(weights >= -tol, axis=-1)
    return BarycentricWeights(weights, distance, projected, inside, valid)


def barycentric(points, a, b, c, tol: float = INSIDE_TOLERANCE) -> BarycentricWeights:
    """Like :func:`barycentric_batch`, but a zero-area triangle raises.

    Parameters
    ----------
    points : array_like, shape (3,) or (N, 3)
        The query points.
    a, b, c : array_like, shape (3,) or (N, 3)
        The corners; all four inputs broadcast against each other.
    tol : float, optional
        The inside tolerance, as in :func:`barycentric_batch`.

    Returns
    -------
    BarycentricWeights
        ``weights`` of shape ``(..., 3)``; ``valid`` is all True.

    Raises
    ------
    DegenerateGeometryError
        For a zero-area triangle (never silent 1/3 weights).
    NonFiniteInputError
        For NaN or infinity in any input.
    ValueError
        For inputs that are not 3-vectors or do not broadcast.
    """
    result = barycentric_batch(points, a, b, c, tol)
    _require_valid(result.valid, "triangle")
    return result


def _require_valid(valid: np.ndarray, kind: str) -> None:
    if np.all(valid):
        return
    if valid.ndim == 0:
        raise DegenerateGeometryError(
            "The {kind} has zero area (its corners are collinear or coincide)", kind=kind
        )
    raise DegenerateGeometryError(
        "{count} of {total} {kind}s have zero area (their corners are collinear or coincide)",
        count=int(np.count_nonzero(~valid)),
        total=valid.size,
        kind=kind,
    )


def _polygon_planes(polygons: np.ndarray):
    """Planes of polygons ``(R, n, 3)``: centroid, in-plane basis ``u``, ``v``, normal, validity.

    The plane passes through the centroid of the corners, with Newell's normal, the unit
    area vector ``Σ (vᵢ - c) × (vᵢ₊₁ - c)`` (Newell's method, see Tampieri, Graphics
    Gems III): the polygon's own plane when it is planar, else the plane on which its
    projection has the largest area, and the normal Blender gives the face. The corners
    run counter-clockwise around it. ``longest`` is the squared longest edge.
    """
    centroid = polygons.mean(axis=1)
    centred = polygons - centroid[:, np.newaxis]
    following = np.roll(centred, -1, axis=1)
    newell = _cross(centred, following).sum(axis=1)
    area = np.sqrt(_dot(newell, newell))
    edges = following - centred
    longest = _dot(edges, edges).max(axis=1)
    valid = (area > DEGENERATE_RTOL * longest) & ~points_coincide(centred)
    with np.errstate(divide="ignore", invalid="ignore"):
        normal = newell / area[:, np.newaxis]
    # u: perpendicular to the normal and to the axis it is least aligned with.
    helper = np.zeros_like(normal)
    helper[np.arange(len(normal)), np.argmin(np.abs(normal), axis=1)] = 1.0
    u = _cross(helper, normal)
    with np.errstate(divide="ignore", invalid="ignore"):
        u /= np.sqrt(_dot(u, u))[:, np.newaxis]
    return centroid, u, _cross(normal, u), normal, longest, valid


def _mean_value_weights(sx: np.ndarray, sy: np.ndarray):
    """Mean value weights from ``s = vᵢ - x`` in 2D (components ``(R, n)``); winding, boundary.

    Hormann & Floater (2006), with signed angles αᵢ at x between sᵢ and sᵢ₊₁:
    ``wᵢ = (tan(αᵢ₋₁/2) + tan(αᵢ/2)) / rᵢ``, normalised. ``tan(α/2)`` is evaluated as
    ``2A / (r r' + D)`` when ``D >= 0`` and as ``(r r' - D) / 2A`` otherwise (``2A = r r' sin α``,
    ``D = r r' cos α``), so neither form cancels. A point on a vertex gets that vertex's
    unit weight, a point on an edge the linear interpolation of its end points (within
    rounding, see ``_EPS`` and ``_EDGE_SINE``). Also returns the winding number of the
    polygon around x and x's distance to the boundary.
    """
    rows, n = sx.shape
    # Mean value coordinates are scale invariant: scaling by the farthest corner keeps
    # the products below from underflowing for points extremely close to a corner.
    scale = np.hypot(sx, sy).max(axis=1, keepdims=True)
    scale[scale == 0.0] = 1.0
    sx, sy = sx / scale, sy / scale
    nx, ny = np.roll(sx, -1, axis=1), np.roll(sy, -1, axis=1)
    r = np.hypot(sx, sy)
    rr = r * np.roll(r, -1, axis=1)
    area2 = sx * ny - sy * nx
    dot = sx * nx + sy * ny
    on_vertex = r <= _EPS
    on_edge = (dot < 0.0) & (np.abs(area2) <= _EDGE_SINE * rr)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # corner rows: below
        tan_half = np.where(dot >= 0.0, area2 / (rr + dot), (rr - dot) / area2)
        w = (np.roll(tan_half, 1, axis=1) + tan_half) / r
        weights = w / w.sum(axis=1, keepdims=True)
    vertex_rows = on_vertex.any(axis=1)
    edge_rows = on_edge.any(axis=1) & ~vertex_rows
    index = np.arange(rows)
    if vertex_rows.any():
        hit = np.argmax(on_vertex, axis=1)[vertex_rows]
        weights[vertex_rows] = 0.0
        weights[index[vertex_rows], hit] = 1.0
    if edge_rows.any():
        hit = np.argmax(on_edge, axis=1)[edge_rows]
        ends = (hit + 1) % n
        r0, r1 = r[edge_rows, hit], r[edge_rows, ends]
        weights[edge_rows] = 0.0
        weights[index[edge_rows], hit] = r1 / (r0 + r1)
        weights[index[edge_rows], ends] = r0 / (r0 + r1)
    winding = np.arctan2(area2, dot).sum(axis=1) / (2.0 * np.pi)
    ex, ey = nx - sx, ny - sy
    t = np.clip(-(sx * ex + sy * ey) / np.maximum(ex * ex + ey * ey, 1e-300), 0.0, 1.0)
    boundary = np.hypot(sx + t * ex, sy + t * ey).min(axis=1) * scale[:, 0]
    finite = np.all(np.isfinite(weights), axis=1)
    return weights, winding, boundary, finite


def polygon_weights_batch(points, polygons, tol: float = INSIDE_TOLERANCE) -> BarycentricWeights:
    """Mean value coordinates of ``points`` on polygons; zero-area polygons marked invalid.

    Each polygon and point is projected onto the polygon's best-fit plane in Newell's sense
    (through the centroid, normal along the area vector: the polygon's own plane when it is
    planar, else the plane of largest projected area; Blender's face normal); the weights
    are those of the projected point in the projected polygon. For a non-planar polygon
    ``Σ wᵢ vᵢ`` therefore lies off the plane by ``Σ wᵢ hᵢ`` (``hᵢ`` the corners' heights),
    while ``projected`` is on it.

    Parameters
    ----------
    points : array_like, shape (3,) or (N, 3)
        The query points (one per polygon when both are many).
    polygons : array_like, shape (n, 3) or (F, n, 3)
        One polygon or ``F`` polygons of the same size, corners in order, ``n >= 3``.
    tol : float, optional
        How far outside a point may be and still count as inside, as a fraction of the
        polygon's longest edge.

    Returns
    -------
    BarycentricWeights
        ``weights`` of shape ``(..., n)``; rows of zero-area polygons (or of undefined
        weights, as for some self-intersecting polygons) have ``valid`` False and NaN values.

    Raises
    ------
    InsufficientInputError
        For polygons of fewer than 3 corners.
    NonFiniteInputError
        For NaN or infinity in any input.
    ValueError
        For inputs of the wrong shape.
    """
    polygon_array = _vectors(polygons, "polygon")
    if polygon_array.ndim not in (2, 3):
        raise ValueError(f"polygon must have shape (n, 3) or (F, n, 3), not {polygon_array.shape}")
    if polygon_array.shape[-2] < 3:
        raise InsufficientInputError(
            "A polygon needs at least 3 corners, not {count}", count=polygon_array.shape[-2]
        )
    point_array = _vectors(points, "points")
    if point_array.ndim > 2:
        raise ValueError(f"points must have shape (3,) or (N, 3), not {point_array.shape}")
    single = point_array.ndim == 1 and polygon_array.ndim == 2
    many_polygons = polygon_array.ndim == 3
    polygon_rows = polygon_array if many_polygons else polygon_array[np.newaxis]
    point_rows = np.atleast_2d(point_array)
    centroid, u, v, normal, longest, valid = _polygon_planes(polygon_rows)
    rows = np.broadcast_shapes((len(point_rows),), (len(polygon_rows),))[0]
    if not many_polygons:
        centroid, u, v, normal, longest, valid = (
            np.broadcast_to(x, (rows, *x.shape[1:]))
            for x in (centroid, u, v, normal, longest, valid)
        )
        polygon_rows = np.broadcast_to(polygon_rows, (rows, *polygon_rows.shape[1:]))
    point_rows = np.broadcast_to(point_rows, (rows, 3))
    # Corners relative to the point, in the plane's basis (a corner equal to the point is
    # exactly zero there, so vertices are hit exactly).
    relative = polygon_rows - point_rows[:, np.newaxis]
    weights, winding, boundary, finite = _mean_value_weights(
        _dot(relative, u[:, np.newaxis]), _dot(relative, v[:, np.newaxis])
    )
    valid = valid & finite
    distance = _dot(point_rows - centroid, normal)
    projected = point_rows - distance[:, np.newaxis] * normal
    inside = valid & ((np.abs(winding) > 0.5) | (boundary <= tol * np.sqrt(longest)))
    weights = np.where(valid[:, np.newaxis], weights, np.nan)
    distance = np.where(valid, distance, np.nan)
    projected = np.where(valid[:, np.newaxis], projected, np.nan)
    result = BarycentricWeights(weights, distance, projected, inside, valid)
    return BarycentricWeights(*(x[0] for x in result)) if single else result


def polygon_weights(point, polygon, tol: float = INSIDE_TOLERANCE) -> BarycentricWeights:
    """Like :func:`polygon_weights_batch`, but a zero-area polygon raises.

    Parameters
    ----------
    point : array_like, shape (3,) or (N, 3)
        The query points.
    polygon : array_like, shape (n, 3) or (F, n, 3)
        One polygon or ``F`` polygons of the same size, corners in order.
    tol : float, optional
        The inside tolerance, as in :func:`polygon_weights_batch`.

    Returns
    -------
    BarycentricWeights
        ``weights`` of shape ``(..., n)``; ``valid`` is all True.

    Raises
    ------
    DegenerateGeometryError
        For a polygon whose corners are collinear or coincide (or whose weights are
        undefined, as for some self-intersecting polygons).
    InsufficientInputError
        For fewer than 3 corners.
    NonFiniteInputError
        For NaN or infinity in any input.
    """
    result = polygon_weights_batch(point, polygon, tol)
    _require_valid(np.asarray(result.valid), "polygon")
    return result


class FaceWeights(NamedTuple):
    """Weights of query points on many faces of a mesh (see :func:`face_weights`).

    ``weights``: ``(C,)`` float64, one per corner of the given faces, face after face
    (the corners of face ``i`` are ``weights[offsets[i]:offsets[i] + sizes[i]]``);
    ``offsets``: ``(F,)`` int; ``distance``, ``inside``, ``valid``: ``(F,)``;
    ``projected``: ``(F, 3)``. Zero-area faces have ``valid`` False and NaN values.
    """

    weights: np.ndarray
    offsets: np.ndarray
    distance: np.ndarray
    projected: np.ndarray
    inside: np.ndarray
    valid: np.ndarray


def face_weights(
    points, positions, corner_vertices, face_starts, face_sizes, tol: float = INSIDE_TOLERANCE
) -> FaceWeights:
    """Weights of ``points`` on faces given as a ragged, indexed polygon array.

    Triangles use :func:`barycentric_batch`, larger faces :func:`polygon_weights_batch`,
    vectorised per face size.

    Parameters
    ----------
    points : array_like, shape (3,) or (F, 3)
        One query point for all faces, or one per face.
    positions : array_like, shape (V, 3)
        Vertex positions.
    corner_vertices : array_like of int, shape (L,)
        The vertex of each corner.
    face_starts, face_sizes : array_like of int, shape (F,)
        Face ``i`` has corners ``face_starts[i] .. face_starts[i] + face_sizes[i] - 1``
        (Blender's ``loop_start``/``loop_total``).
    tol : float, optional
        The inside tolerance, as in :func:`barycentric_batch` and
        :func:`polygon_weights_batch`.

    Returns
    -------
    FaceWeights
        ``weights`` of shape ``(sum(face_sizes),)``, face after face; zero-area faces have
        ``valid`` False and NaN values.

    Raises
    ------
    InsufficientInputError
        For a face of fewer than 3 corners.
    NonFiniteInputError
        For NaN or infinity in ``positions`` or ``points``.
    """
    positions = _vectors(positions, "positions")
    starts = np.asarray(face_starts, dtype=np.int64)
    sizes = np.asarray(face_sizes, dtype=np.int64)
    corner_vertices = np.asarray(corner_vertices, dtype=np.int64)
    count = len(starts)
    point_rows = np.broadcast_to(_vectors(points, "points"), (count, 3))
    if count and sizes.min() < 3:
        raise InsufficientInputError(
            "A polygon needs at least 3 corners, not {count}", count=int(sizes.min())
        )
    offsets = np.zeros(count, dtype=np.int64)
    np.cumsum(sizes[:-1], out=offsets[1:])
    weights = np.empty(int(sizes.sum()))
    distance = np.empty(count)
    projected = np.empty((count, 3))
    inside = np.empty(count, dtype=bool)
    valid = np.empty(count, dtype=bool)
    for size in np.unique(sizes):
        faces = np.flatnonzero(sizes == size)
        ring = np.arange(size)
        corners = positions[corner_vertices[starts[faces, np.newaxis] + ring]]
        if size == 3:
            result = barycentric_batch(
                point_rows[faces], corners[:, 0], corners[:, 1], corners[:, 2], tol
            )
        else:
            result = polygon_weights_batch(point_rows[faces], corners, tol)
        weights[offsets[faces, np.newaxis] + ring] = result.weights
        distance[faces] = result.distance
        projected[faces] = result.projected
        inside[faces] = result.inside
        valid[faces] = result.valid
    return FaceWeights(weights, offsets, distance, projected, inside, valid)


def triangulation_colors(triangles, faces, corner_count: int) -> np.ndarray:
    """Color index 0, 1 or 2 per corner, so every triangle has one corner of each color.

    The triangulation of a polygon is a tree of triangles joined by diagonals, so such a
    coloring exists and is unique up to a permutation: the first triangle of each face gets
    0, 1, 2 in corner order and each triangle sharing two colored corners gets the third
    color for its remaining one, vectorised over all faces.

    Parameters
    ----------
    triangles : array_like of int, shape (T, 3)
        Corner indices of the triangulations of some faces.
    faces : array_like of int, shape (T,)
        The face each triangle belongs to.
    corner_count : int
        The number of corners of the mesh.

    Returns
    -------
    numpy.ndarray of int8, shape (corner_count,)
        The color of each corner, ``-1`` for corners in no triangle.

    Raises
    ------
    DegenerateGeometryError
        If some triangles cannot be colored (not the triangulation of a polygon).
    """
    triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    colors = np.full(corner_count, -1, dtype=np.int8)
    _, first_triangles = np.unique(np.asarray(faces), return_index=True)
    colors[triangles[first_triangles]] = np.array([0, 1, 2], dtype=np.int8)
    pending = np.setdiff1d(np.arange(len(triangles)), first_triangles, assume_unique=True)
    while pending.size:
        corner_colors = colors[triangles[pending]]
        known = corner_colors >= 0
        known_count = known.sum(axis=1)
        ready = known_count == 2
        if not ready.any():
            break
        rows = pending[ready]
        missing = np.argmin(known[ready], axis=1)
        third = 3 - np.where(known[ready], corner_colors[ready], 0).sum(axis=1)
        colors[triangles[rows, missing]] = third
        pending = pending[known_count < 2]
    bad = np.any(np.sort(colors[triangles], axis=1) != np.arange(3), axis=1)
    if bad.any():
        raise DegenerateGeometryError(
            "{count} triangle(s) cannot get one red, one green and one blue corner",
            count=int(np.count_nonzero(bad)),
        )
    return colors
