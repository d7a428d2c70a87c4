# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Quadric surfaces: construction, transformation and exact ray intersection.

Their polygon meshes (for display) are made by :mod:`.quadric_mesh`.

A quadric is the zero set of ``f(X) = Xᵀ Q X`` with ``Q`` a symmetric 4×4 matrix and
``X = (x, y, z, 1)`` homogeneous. Each shape is built in canonical position (centre,
apex or vertex at the origin, axis along local Z) and placed in the world by an affine
matrix ``M`` (local → world); its world-space matrix is ``M⁻ᵀ Q M⁻¹``.

The canonical forms are written so that ``f < 0`` is the shape's inside (the solid of a
closed shape; the side around the axis for open ones): the gradient ``∇f = 2 (Q X)_xyz``
is then the OUTWARD normal.

=========================  =================================  ===================
shape                      canonical equation                 parameters
=========================  =================================  ===================
sphere                     x² + y² + z² = r²                  radius r
ellipsoid                  (x/a)² + (y/b)² + (z/c)² = 1       semi-axes a, b, c
cylinder                   (x/a)² + (y/b)² = 1                radius a = b
cone (apex at the origin)  (x/a)² + (y/b)² = z²               radius at unit height
paraboloid (elliptic)      (x/a)² + (y/b)² = z                radii at unit height
hyperboloid of one sheet   (x/a)² + (y/b)² - (z/c)² = 1       a, b, c
hyperboloid of two sheets  (z/c)² - (x/a)² - (y/b)² = 1       a, b, c
=========================  =================================  ===================

Ray intersection (see :func:`intersect_rays_quadrics`) works in each shape's local
frame: the ray ``o + t d`` maps to ``M⁻¹o + t M⁻¹d`` (the linear part only for ``d``),
so ``t`` is the same in both frames and the coordinates are centred on the shape.
Substituting gives ``a t² + 2β t + c = 0`` with (pbrt-v3, ``src/shapes/*.cpp``;
references.md, "Quadrics")::

    a = Dᵀ Q D,   β = Oᵀ Q D,   c = Oᵀ Q O,    O = (o, 1), D = (d, 0).

The roots use the stable q-form of Ray Tracing Gems ch. 7 (Haines et al. 2019):
``q = -(β + sign(β) √Δ)``, ``t₁ = q / a``, ``t₂ = c / q``, with the discriminant
``Δ = β² - a c`` evaluated at the ray's point nearest the parabola's vertex
(``t₀ = -β/a``) where that point is closer to the shape than the origin: Δ is invariant
under a shift of ``t``, and at the vertex it is ``-a f(o + t₀ d)``, free of the
cancellation of ``β² - a c`` for far-away origins. ``a ≈ 0`` (a ray parallel to a
cylinder's axis or to a cone's generator) is the linear case: the q-form's ``t₂ = c/q``
is then exactly ``-c / (2β)`` and ``t₁`` is discarded.
"""

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import native
from ._arrays import require_finite
from .affine import non_affine, singular_transforms
from .backend import backend
from .errors import DegenerateGeometryError, NonFiniteInputError
from .rays import (
    PAIRS_PER_BLOCK,
    TANGENT_TOLERANCE,
    RayHits,
    SphereRoots,
    nearest_in_blocks,
    prepare_interval,
    prepare_rays,
    require_magnitudes,
)
from .tolerances import ZERO_LENGTH, is_zero_length

# |a| below this many rounding errors of its own computation counts as zero (linear case).
LINEAR_TOLERANCE = 16.0 * np.finfo(np.float64).eps
# A gradient this many rounding errors from zero means a singular point of the surface
# (a cone's apex), where the normal has no direction.
SINGULAR_POINT_TOLERANCE = 64.0 * np.finfo(np.float64).eps

SHAPES = (
    "SPHERE",
    "ELLIPSOID",
    "CYLINDER",
    "CONE",
    "PARABOLOID",
    "HYPERBOLOID_ONE_SHEET",
    "HYPERBOLOID_TWO_SHEETS",
)
CLOSED_SHAPES = frozenset({"SPHERE", "ELLIPSOID"})


def transform_quadric(form, matrix) -> np.ndarray:
    """The quadric ``form`` (4×4) moved by the affine ``matrix`` (4×4): ``M⁻ᵀ Q M⁻¹``.

    A point ``X`` on the original surface maps to ``M X`` on the new one:
    ``(M X)ᵀ M⁻ᵀ Q M⁻¹ (M X) = Xᵀ Q X = 0``. Raises :class:`DegenerateGeometryError`
    for a non-invertible ``matrix``.
    """
    form = _symmetric_form(form)
    inverse = _affine_inverse(_affine_matrix(matrix, "matrix"))
    world = inverse.T @ form @ inverse
    return 0.5 * (world + world.T)


@dataclass(frozen=True, eq=False)
class Quadric:
    """A quadric surface: its canonical ``form`` (4×4 symmetric), placed by ``to_world``.

    ``to_world`` is the affine local → world matrix (4×4); ``z_range`` optionally
    clips the surface to ``z_min ≤ z ≤ z_max`` in the local frame (``None``: unclipped).
    ``shape`` names the canonical shape (one of :data:`SHAPES`, or ``"GENERAL"``) and
    ``semi_axes`` its parameters ``(a, b, c)``; they are used for tessellation only.
    Construction validates everything (see the module's constructors).
    """

    form: np.ndarray
    to_world: np.ndarray
    z_range: tuple[float, float] | None = None
    shape: str = "GENERAL"
    semi_axes: tuple[float, float, float] = (1.0, 1.0, 1.0)

    def __post_init__(self):
        form = _symmetric_form(self.form)
        to_world = _affine_matrix(self.to_world, "the quadric's transform")
        object.__setattr__(self, "form", form)
        object.__setattr__(self, "to_world", to_world)
        object.__setattr__(self, "from_world", _affine_inverse(to_world))
        if self.z_range is not None:
            object.__setattr__(self, "z_range", _height_range(self.z_range))
        for array in (self.form, self.to_world, self.from_world):
            array.flags.writeable = False

    @property
    def world_form(self) -> np.ndarray:
        """The world-space matrix ``M⁻ᵀ Q M⁻¹`` (4×4)."""
        world = self.from_world.T @ self.form @ self.from_world
        return 0.5 * (world + world.T)

    @property
    def closed(self) -> bool:
        """True for the bounded shapes (sphere, ellipsoid), whose normal is outward."""
        return self.shape in CLOSED_SHAPES

    def transformed(self, matrix) -> "Quadric":
        """This quadric moved by the affine ``matrix`` (applied after its own transform)."""
        to_world = _affine_matrix(matrix, "matrix") @ self.to_world
        return Quadric(self.form, to_world, self.z_range, self.shape, self.semi_axes)

    def clipped(self, z_min: float, z_max: float) -> "Quadric":
        """This quadric clipped to ``z_min ≤ z ≤ z_max`` in its local frame."""
        return Quadric(self.form, self.to_world, (z_min, z_max), self.shape, self.semi_axes)

    def to_local(self, points) -> np.ndarray:
        """World ``points (N, 3)`` in the quadric's local frame."""
        points = np.asarray(points, dtype=np.float64)
        return points @ self.from_world[:3, :3].T + self.from_world[:3, 3]

    def evaluate(self, points) -> np.ndarray:
        """The implicit function ``f`` at world ``points (3,)`` or ``(N, 3)``: 0 on the surface."""
        local = self.to_local(points)
        homogeneous = np.concatenate([local, np.ones_like(local[..., :1])], axis=-1)
        return np.einsum("...i,ij,...j->...", homogeneous, self.form, homogeneous)

    def gradient(self, points) -> np.ndarray:
        """``∇f`` at world ``points`` (world coordinates, unnormalised, outward)."""
        local = self.to_local(points)
        local_gradient = 2.0 * (local @ self.form[:3, :3] + self.form[:3, 3])
        return local_gradient @ self.from_world[:3, :3]


# --- constructors ------------------------------------------------------------------------


def sphere(radius: float = 1.0, z_range=None) -> Quadric:
    """A sphere of ``radius`` centred at the origin: x² + y² + z² = r²."""
    radius = _positive(radius, "radius")
    return _diagonal("SPHERE", (radius, radius, radius), (1, 1, 1, -1), z_range)


def ellipsoid(a: float, b: float, c: float, z_range=None) -> Quadric:
    """An ellipsoid with semi-axes ``a, b, c`` along x, y, z: (x/a)² + (y/b)² + (z/c)² = 1."""
    axes = _semi_axes(a, b, c)
    return _diagonal("ELLIPSOID", axes, (1, 1, 1, -1), z_range)


def cylinder(radius: float = 1.0, z_range=None) -> Quadric:
    """An infinite cylinder of ``radius`` around the z axis (clip it with ``z_range``)."""
    radius = _positive(radius, "radius")
    return _diagonal("CYLINDER", (radius, radius, 1.0), (1, 1, 0, -1), z_range)


def cone(radius: float = 1.0, z_range=None) -> Quadric:
    """A double cone with its apex at the origin and ``radius`` at unit height: x² + y² = (r z)²."""
    radius = _positive(radius, "radius")
    return _diagonal("CONE", (radius, radius, 1.0), (1, 1, -1, 0), z_range)


def paraboloid(a: float = 1.0, b: float | None = None, z_range=None) -> Quadric:
    """An elliptic paraboloid opening up +z, radii ``a, b`` at unit height: (x/a)² + (y/b)² = z."""
    a = _positive(a, "a")
    b = a if b is None else _positive(b, "b")
    form = np.diag([1.0 / a**2, 1.0 / b**2, 0.0, 0.0])
    form[2, 3] = form[3, 2] = -0.5
    return Quadric(form, np.eye(4), z_range, "PARABOLOID", (a, b, 1.0))


def hyperboloid_one_sheet(a: float, b: float, c: float, z_range=None) -> Quadric:
    """A hyperboloid of one sheet around z: (x/a)² + (y/b)² - (z/c)² = 1."""
    axes = _semi_axes(a, b, c)
    return _diagonal("HYPERBOLOID_ONE_SHEET", axes, (1, 1, -1, -1), z_range)


def hyperboloid_two_sheets(a: float, b: float, c: float, z_range=None) -> Quadric:
    """A hyperboloid of two sheets with vertices at z = ±c: (z/c)² - (x/a)² - (y/b)² = 1."""
    axes = _semi_axes(a, b, c)
    return _diagonal("HYPERBOLOID_TWO_SHEETS", axes, (1, 1, -1, 1), z_range)


def canonical_quadric(shape: str, semi_axes, z_range=None, matrix=None) -> Quadric:
    """The quadric ``shape`` (one of :data:`SHAPES`) from the parameters ``(a, b, c)``.

    The sphere, cylinder and cone use ``a`` as their radius (a non-uniform ``matrix``
    makes them elliptic); the paraboloid uses ``a, b``; the others all three.
    ``matrix`` (4×4, optional) places the shape in the world.
    """
    a, b, c = (float(value) for value in semi_axes)
    builders = {
        "SPHERE": lambda: sphere(a, z_range),
        "ELLIPSOID": lambda: ellipsoid(a, b, c, z_range),
        "CYLINDER": lambda: cylinder(a, z_range),
        "CONE": lambda: cone(a, z_range),
        "PARABOLOID": lambda: paraboloid(a, b, z_range),
        "HYPERBOLOID_ONE_SHEET": lambda: hyperboloid_one_sheet(a, b, c, z_range),
        "HYPERBOLOID_TWO_SHEETS": lambda: hyperboloid_two_sheets(a, b, c, z_range),
    }
    if shape not in builders:
        raise ValueError(f"shape must be one of {SHAPES}, not {shape!r}")
    quadric = builders[shape]()
    return quadric if matrix is None else quadric.transformed(matrix)


def _diagonal(shape, axes, signs, z_range) -> Quadric:
    """``Σ signᵢ (xᵢ / axisᵢ)² + sign₃ = 0``; a zero sign drops the term."""
    scales = np.array([1.0 / axes[0] ** 2, 1.0 / axes[1] ** 2, 1.0 / axes[2] ** 2, 1.0])
    return Quadric(
        np.diag(np.asarray(signs, dtype=np.float64) * scales),
        np.eye(4),
        z_range,
        shape,
        tuple(axes),
    )


# --- ray intersection --------------------------------------------------------------------


def intersect_rays_quadrics(
    origins, directions, quadrics, t_min=0.0, t_max=np.inf, threads=None
) -> RayHits:
    """Nearest hit of each ray ``o + t d`` with any of ``quadrics``, ``t_min ≤ t ≤ t_max``.

    ``origins``, ``directions``: ``(3,)`` or ``(N, 3)`` (broadcast; directions need not be
    unit, ``t`` is in their units). ``quadrics``: a :class:`Quadric` or a sequence of them.
    ``t_min``/``t_max``: scalars or ``(N,)``; both bounds are inclusive. A single ray
    (``(3,)`` input) gives scalar ``t``/``index`` and ``(3,)`` point/normal. ``threads``:
    threads of the native backend (default every core); the roots are the same bits on
    both backends (:mod:`.backend`).

    Returns :class:`RayHits`: ``t`` (inf on a miss), ``index`` (which quadric, -1 on a
    miss), ``point``, and ``normal`` the unit gradient (outward; at a singular point such
    as a cone's apex, where the gradient vanishes, it faces the ray: ``-d/|d|``). Rays
    lying entirely in the surface (along a cylinder's ruling) count as misses. On a tie
    the lower quadric index wins. A clipped part is not hit: when the nearer root lies
    outside ``z_range`` the farther one is tried.

    A ray starting on the surface has a root at ``t ≈ 0`` (inside rounding): pass a small
    positive ``t_min`` to skip it; the far root is unaffected by ``c ≈ 0``.
    """
    origins, directions, single = prepare_rays(origins, directions)
    quadrics = _quadric_list(quadrics)
    threads = native.thread_count(threads)
    count = len(origins)
    t_low, t_high = prepare_interval(t_min, t_max, count)
    if not quadrics:
        hits = RayHits.miss(count)
        return hits.single() if single else hits
    packed = _pack(quadrics)
    if backend() == "native":
        best_t, best_index = native.nearest_quadric_hits(
            origins, directions, _native_layout(packed), t_low, t_high, threads
        )
    else:

        def pair_t(rays, elements):
            block = _Packed(*(field[elements] for field in packed))
            return _pair_t(origins[rays], directions[rays], block, t_low[rays], t_high[rays]).T

        best_t, best_index = nearest_in_blocks(count, len(quadrics), pair_t, PAIRS_PER_BLOCK)
    hits = _hits(origins, directions, packed, best_t, best_index)
    return hits.single() if single else hits


class _Packed(NamedTuple):
    """A block of K quadrics as stacked arrays with a unit axis after K, so that each
    entry broadcasts against ``(N,)`` ray coordinates to ``(K, N)``."""

    linear: np.ndarray  # (K, 1, 3, 3): the linear part of the world → local map
    offset: np.ndarray  # (K, 1, 3): its translation
    quadratic: np.ndarray  # (K, 1, 3, 3): Q's upper-left block Q₃
    linear_term: np.ndarray  # (K, 1, 3): Q's last column, xyz (q)
    constant: np.ndarray  # (K, 1): Q[3, 3]
    z_low: np.ndarray  # (K, 1): clip range (±inf when unclipped)
    z_high: np.ndarray
    abs_quadratic: np.ndarray  # (K, 1, 3, 3): |Q₃|, for the rounding bound of a
    scale: np.ndarray  # (K, 1): max |Q₃|, for the singular-point tolerance


def _native_layout(packed: _Packed) -> np.ndarray:
    """``(K, 36)`` float64: the quadrics as the native kernel reads them (the layout of
    ``CG_QUADRIC_DOUBLES`` in ``native/include/cg_geometry.h``)."""
    count = len(packed.constant)
    fields = (
        packed.linear,
        packed.offset,
        packed.quadratic,
        packed.linear_term,
        packed.constant,
        packed.z_low,
        packed.z_high,
        packed.abs_quadratic,
    )
    return np.ascontiguousarray(np.hstack([field.reshape(count, -1) for field in fields]))


def _pack(quadrics) -> _Packed:
    inverse = np.stack([q.from_world for q in quadrics])[:, None]
    forms = np.stack([q.form for q in quadrics])[:, None]
    ranges = np.array([q.z_range if q.z_range is not None else (-np.inf, np.inf) for q in quadrics])
    return _Packed(
        linear=inverse[..., :3, :3],
        offset=inverse[..., :3, 3],
        quadratic=forms[..., :3, :3],
        linear_term=forms[..., :3, 3],
        constant=forms[..., 3, 3],
        z_low=ranges[:, :1],
        z_high=ranges[:, 1:],
        abs_quadratic=np.abs(forms[..., :3, :3]),
        scale=np.abs(forms[..., :3, :3]).max(axis=(-2, -1)),
    )


# The kernels below hold vectors as lists of three coordinate arrays (structure of arrays)
# and apply 3×3 maps by explicit sums: elementwise arithmetic gives every ray the same
# bits whatever its block (a batched matmul does not), and runs faster than einsum.


def _apply(matrices, vectors, offset=None) -> list:
    """``M v (+ offset)`` with ``matrices (..., 3, 3)`` broadcast against the coordinates."""
    return [
        matrices[..., i, 0] * vectors[0]
        + matrices[..., i, 1] * vectors[1]
        + matrices[..., i, 2] * vectors[2]
        + (0.0 if offset is None else offset[..., i])
        for i in range(3)
    ]


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _along(origin, t, direction) -> list:
    return [origin[i] + t * direction[i] for i in range(3)]


def _implicit(points, packed, half_gradient):
    """``f = pᵀQ₃p + 2 qᵀp + q₀`` at local ``points`` given ``Q₃p + q``."""
    linear_term = [packed.linear_term[..., i] for i in range(3)]
    return _dot(points, half_gradient) + _dot(points, linear_term) + packed.constant


def _half_gradient(points, packed) -> list:
    """``Q₃ p + q`` (half the gradient) at local ``points``."""
    return _apply(packed.quadratic, points, packed.linear_term)


class _Roots(NamedTuple):
    """Both roots of each quadric × ray pair ``(K, N)`` and what they came from."""

    local_o: list  # 3 × (K, N): the ray in each quadric's local frame
    local_d: list
    a: np.ndarray  # the coefficients of a t² + 2β t + c (a = 0: the linear case)
    beta: np.ndarray
    c: np.ndarray
    discriminant: np.ndarray  # Δ = β² - a c
    far: np.ndarray  # q / a (NaN in the linear case or when Δ < 0)
    near: np.ndarray  # c / q (NaN when Δ < 0 or the ray lies in the surface)

    def in_clip(self, t, packed) -> np.ndarray:
        """Whether the points at ``t`` lie within each quadric's height range."""
        z = self.local_o[2] + t * self.local_d[2]
        return (z >= packed.z_low) & (z <= packed.z_high)


def _roots(origins, directions, packed) -> _Roots:
    """The roots of every pair of ``origins``/``directions (N, 3)`` and ``packed`` quadrics."""
    local_o = _apply(packed.linear, origins.T, packed.offset)
    local_d = _apply(packed.linear, directions.T)
    half_grad_o = _half_gradient(local_o, packed)
    a = _dot(local_d, _apply(packed.quadratic, local_d))
    beta = _dot(local_d, half_grad_o)
    c = _implicit(local_o, packed, half_grad_o)
    # Below the rounding error of its own sum, |d|ᵀ|Q₃||d| ε (Higham, Accuracy and
    # Stability, §3.1), a is zero: the linear case.
    abs_d = [np.abs(x) for x in local_d]
    linear = np.abs(a) <= LINEAR_TOLERANCE * _dot(abs_d, _apply(packed.abs_quadratic, abs_d))
    a = np.where(linear, 0.0, a)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        discriminant = _discriminant(local_o, local_d, packed, a, beta)
        root = np.sqrt(np.where(discriminant >= 0.0, discriminant, np.nan))
        q = -(beta + np.copysign(root, beta))
        far = np.where(linear, np.nan, q / a)
        near = np.where(q != 0.0, c / q, np.where(linear, np.nan, 0.0))
    return _Roots(local_o, local_d, a, beta, c, discriminant, far, near)


def _pair_t(origins, directions, packed, t_low, t_high):
    """The nearest valid root of each quadric × ray pair: ``(K, N)``, inf where none."""
    roots = _roots(origins, directions, packed)
    t_best = np.full(roots.a.shape, np.inf)
    with np.errstate(invalid="ignore"):
        for t in (roots.far, roots.near):
            valid = np.isfinite(t) & (t >= t_low) & (t <= t_high) & roots.in_clip(t, packed)
            t_best = np.where(valid & (t < t_best), t, t_best)
    return t_best


def _discriminant(local_o, local_d, packed, a, beta):
    """``Δ = β² - a c``, evaluated at the ray's vertex point when that is nearer the shape."""
    shift = np.where(a != 0.0, -beta / a, 0.0)
    vertex = _along(local_o, shift, local_d)
    nearer = (_dot(vertex, vertex) < _dot(local_o, local_o)) & np.isfinite(shift)
    start = _along(local_o, np.where(nearer, shift, 0.0), local_d)
    half_grad = _half_gradient(start, packed)
    beta_s = _dot(local_d, half_grad)
    return beta_s * beta_s - a * _implicit(start, packed, half_grad)


def _hits(origins, directions, packed, t, index) -> RayHits:
    """Points and unit normals of the winning hits."""
    point = np.full(origins.shape, np.nan)
    normal = np.full(origins.shape, np.nan)
    hit = index >= 0
    if np.any(hit):
        k = index[hit]
        o, d, th = origins[hit], directions[hit], t[hit]
        point[hit] = o + th[:, None] * d
        linear = packed.linear[k, 0]
        local_o = _apply(linear, o.T, packed.offset[k, 0])
        local_d = _apply(linear, d.T)
        local_p = _along(local_o, th, local_d)
        half_grad = _apply(packed.quadratic[k, 0], local_p, packed.linear_term[k, 0])
        world = np.stack(_apply(linear.transpose(0, 2, 1), half_grad), axis=1)  # A⁻ᵀ ∇f
        # A gradient within rounding of zero (a cone's apex) has no direction.
        size = np.maximum(
            np.abs(np.stack(local_o, axis=1)).max(axis=1),
            np.abs(th[:, None] * np.stack(local_d, axis=1)).max(axis=1),
        )
        noise = (
            SINGULAR_POINT_TOLERANCE
            * packed.scale[k, 0]
            * np.maximum(size, np.finfo(np.float64).tiny)
        )
        singular = np.abs(np.stack(half_grad, axis=1)).max(axis=1) <= noise
        length = np.linalg.norm(world, axis=1)
        facing = -d / np.linalg.norm(d, axis=1)[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            unit = world / length[:, None]
        normal[hit] = np.where((singular | (length == 0.0))[:, None], facing, unit)
    return RayHits(t=t, index=index.astype(np.int64), point=point, normal=normal)


def quadric_line_roots(quadric: Quadric, origin, direction) -> SphereRoots:
    """The classification of the whole line ``o + t d`` against ``quadric``.

    ``kind`` is ``"miss"``, ``"tangent"`` (Δ = 0 within :data:`TANGENT_TOLERANCE` of
    ``β² + |a c|``: one root) or ``"secant"`` (two roots, or one in the linear case);
    ``t`` holds the roots ascending, negative ones included, that lie within the
    quadric's height range. A line lying in the surface is a miss.
    """
    origins, directions, _single = prepare_rays(origin, direction)
    packed = _pack([quadric])
    roots = _roots(origins[:1], directions[:1], packed)
    a, beta, c = float(roots.a[0, 0]), float(roots.beta[0, 0]), float(roots.c[0, 0])
    delta = float(roots.discriminant[0, 0])
    if a != 0.0 and abs(delta) <= TANGENT_TOLERANCE * (beta * beta + abs(a * c)):
        kind, candidates = "tangent", [-beta / a]
    else:
        candidates = [float(t) for t in (roots.near[0, 0], roots.far[0, 0]) if np.isfinite(t)]
        kind = "secant" if candidates else "miss"
    inside = [t for t in candidates if roots.in_clip(np.array([[t]]), packed)[0, 0]]
    if not inside:
        return SphereRoots("miss", ())
    return SphereRoots(kind, tuple(sorted(inside)))


@dataclass(frozen=True, eq=False)
class QuadricGroup:
    """Quadrics as a surface group of :func:`.surfaces.cast_scene` (its ``SurfaceGroup``
    protocol): ``quadrics`` with per-element ``owner`` (default ``arange(K)``) and
    ``element`` (default zeros) ``(K,)`` int64 arrays."""

    quadrics: tuple
    owner: np.ndarray = None
    element: np.ndarray = None
    kind: str = field(default="quadric", init=False)

    def __post_init__(self):
        quadrics = tuple(_quadric_list(self.quadrics))
        count = len(quadrics)
        owner = np.arange(count) if self.owner is None else self.owner
        element = np.zeros(count) if self.element is None else self.element
        object.__setattr__(self, "quadrics", quadrics)
        for name, values in (("owner", owner), ("element", element)):
            array = np.asarray(values, dtype=np.int64).reshape(-1)
            if array.shape != (count,):
                raise ValueError(f"{name} must have one entry per quadric ({count})")
            object.__setattr__(self, name, array)

    def __len__(self) -> int:
        return len(self.quadrics)

    def intersect(self, origins, directions, t_min, t_max, threads=None) -> RayHits:
        return intersect_rays_quadrics(origins, directions, self.quadrics, t_min, t_max, threads)

    def hits_at(self, origins, directions, t, index, threads=None) -> RayHits:
        """Points and unit normals of the hits ``(t, index)`` of validated ``(N, 3)`` rays
        (as :func:`intersect_rays_quadrics` gives them; NaN rows where ``index`` is -1)."""
        if not len(self):
            return RayHits.miss(len(origins))
        return _hits(origins, directions, _pack(self.quadrics), t, index)

    def line_roots(self, index: int, origin, direction) -> SphereRoots:
        return quadric_line_roots(self.quadrics[index], origin, direction)


# --- validation --------------------------------------------------------------------------


def _positive(value, name: str) -> float:
    """A size: finite, longer than ``ZERO_LENGTH`` and at most ``LARGEST_MAGNITUDE``."""
    value = float(value)
    if not np.isfinite(value):
        raise NonFiniteInputError("{name} is not a finite number", name=name)
    if is_zero_length(value):
        raise DegenerateGeometryError(
            "{name} must be positive (greater than 1e-06), not {value}", name=name, value=value
        )
    require_magnitudes(np.array(value), name)
    return value


def _semi_axes(a, b, c) -> tuple[float, float, float]:
    return (_positive(a, "semi-axis a"), _positive(b, "semi-axis b"), _positive(c, "semi-axis c"))


def _height_range(z_range) -> tuple[float, float]:
    z_min, z_max = (float(v) for v in z_range)
    require_finite(np.array([z_min, z_max]), "the height range")
    if not z_max - z_min > ZERO_LENGTH:
        raise DegenerateGeometryError(
            "the height range is empty: z min ({z_min}) must be below z max ({z_max}) by "
            "more than 1e-06",
            z_min=z_min,
            z_max=z_max,
        )
    return (z_min, z_max)


def _symmetric_form(form) -> np.ndarray:
    form = np.array(form, dtype=np.float64)
    if form.shape != (4, 4):
        raise ValueError(f"a quadric's matrix must be 4×4, not {form.shape}")
    require_finite(form, "the quadric's matrix")
    if not np.allclose(form, form.T, rtol=1e-12, atol=0.0):
        raise ValueError("a quadric's matrix must be symmetric")
    if not np.any(form[:3, :]):
        raise DegenerateGeometryError(
            "the quadric's matrix describes no surface (no x, y, z terms)"
        )
    return 0.5 * (form + form.T)


def _affine_matrix(matrix, name: str) -> np.ndarray:
    matrix = np.array(matrix, dtype=np.float64)
    if matrix.shape != (4, 4):
        raise ValueError(f"{name} must be 4×4, not {matrix.shape}")
    require_finite(matrix, name)
    if non_affine(matrix)[0]:
        raise DegenerateGeometryError("{name} must be affine (last row 0, 0, 0, 1)", name=name)
    return matrix


def _affine_inverse(matrix: np.ndarray) -> np.ndarray:
    if singular_transforms(matrix)[0]:
        raise DegenerateGeometryError(
            "the quadric's transform is not invertible (a zero or near-zero scale)"
        )
    linear_inverse = np.linalg.inv(matrix[:3, :3])
    inverse = np.eye(4)
    inverse[:3, :3] = linear_inverse
    inverse[:3, 3] = -linear_inverse @ matrix[:3, 3]
    return inverse


def _quadric_list(quadrics) -> list[Quadric]:
    quadrics = [quadrics] if isinstance(quadrics, Quadric) else list(quadrics)
    if not all(isinstance(q, Quadric) for q in quadrics):
        raise TypeError("quadrics must be Quadric objects")
    return quadrics


__all__ = [
    "CLOSED_SHAPES",
    "SHAPES",
    "Quadric",
    "QuadricGroup",
    "canonical_quadric",
    "cone",
    "cylinder",
    "ellipsoid",
    "hyperboloid_one_sheet",
    "hyperboloid_two_sheets",
    "intersect_rays_quadrics",
    "paraboloid",
    "quadric_line_roots",
    "sphere",
    "transform_quadric",
]
