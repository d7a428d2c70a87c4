# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Scene-level ray casting: the nearest hit over several kinds of analytic surfaces.

A scene is a :class:`SceneSurfaces`: a tuple of *surface groups*, one per kind. Each
group holds K elements of one kind with, per element, the ``owner`` (an index the caller
chooses, e.g. into its list of Blender objects) and the ``element`` within that owner
(0 for a sphere Empty, the point index for a point cloud). :func:`cast_scene` asks every
group for its nearest hits and keeps the nearest over all of them, as
:class:`SceneHits` (a :class:`~.rays.RayHits` plus ``group``, ``owner``, ``element``).

Built-in groups:

- :class:`SphereGroup`: spheres ``|X - C| = r`` through :func:`.spheres.intersect_rays_spheres`
  (and so through whatever acceleration that function dispatches to).
- :class:`EllipsoidGroup`: unit spheres under an affine world matrix ``M`` (a sphere
  Empty that is rotated, parented or non-uniformly scaled). The ray is mapped into the
  local frame, ``o' = A⁻¹(o - T)``, ``d' = A⁻¹ d`` (``A`` the linear part, ``T`` the
  translation), and intersected with the unit sphere: ``t`` is the same in both frames,
  so it stays in world units of the direction. The normal goes back through the
  inverse transpose, ``n = A⁻ᵀ n'``, renormalised.

Extension points (for point clouds and quadrics):

- More spheres (a point cloud: one sphere per point): build one :class:`SphereGroup`
  with :meth:`SphereGroup.join` of the Empties' spheres and the clouds' spheres,
  ``owner`` = the object, ``element`` = the point index.
- A new kind is any object with the :class:`SurfaceGroup` protocol: ``kind`` (a short
  name for reports), ``owner`` and ``element`` ``(K,)`` int64 arrays, ``__len__``,
  ``intersect(origins, directions, t_min, t_max, threads=None) -> RayHits`` (validated
  ``(N, 3)`` and ``(N,)`` float64 arrays in, the native backend's thread count; ``index``
  into the group out) and
  ``line_roots(index, origin, direction) -> SphereRoots`` (the classification of the
  whole line against element ``index``: miss, tangent or secant), and optionally
  ``hits_at(origins, directions, t, index, threads=None) -> RayHits`` (points and normals
  of given hits, for :meth:`.ray_scene.RayScene.all_hits`; without it the group's own
  nearest hit at exactly ``t`` is used). Pass it in ``SceneSurfaces(extra=(...))``.
- Points of point clouds: a :class:`PointGroup` (a :class:`SphereGroup` of ``kind``
  ``"point"``).

A :class:`.ray_scene.RayScene` is a :class:`SceneSurfaces` built once for many queries;
:func:`cast_scene` is one built for a single call.
"""

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from . import native
from ._arrays import real_array, require_finite
from .affine import non_affine, singular_transforms
from .errors import DegenerateGeometryError
from .kernel import pair_hit_t
from .rays import (
    PAIRS_PER_BLOCK,
    RayHits,
    SphereRoots,
    nearest_in_blocks,
    prepare_interval,
    prepare_rays,
    require_magnitudes,
)
from .spheres import intersect_prepared, prepare_spheres, sphere_hit_geometry, sphere_roots
from .tolerances import ZERO_LENGTH

# A linear part counts as a scaled rotation (the matrix maps the unit sphere to a sphere)
# when AᵀA equals s² I to within this many rounding errors of s².
SCALED_ROTATION_TOLERANCE = 8.0 * np.finfo(np.float64).eps

_ORIGIN = np.zeros(3)


class SurfaceGroup(Protocol):
    """What :func:`cast_scene` needs of a kind of surface (see the module docstring)."""

    kind: str
    owner: np.ndarray
    element: np.ndarray

    def __len__(self) -> int: ...

    def intersect(self, origins, directions, t_min, t_max, threads=None) -> RayHits: ...

    def line_roots(self, index: int, origin, direction) -> SphereRoots: ...


def _index_array(values, count: int, name: str) -> np.ndarray:
    """``values`` as a ``(count,)`` int64 array; ``None`` means ``arange(count)``."""
    if values is None:
        return np.arange(count, dtype=np.int64)
    array = np.asarray(values, dtype=np.int64).reshape(-1)
    if array.shape != (count,):
        raise ValueError(f"{name} must have one entry per element ({count}), not {array.shape}")
    return array


@dataclass(frozen=True, eq=False)
class SphereGroup:
    """Spheres: ``centers (K, 3)``, ``radii (K,)``, ``owner (K,)``, ``element (K,)``.

    ``owner`` defaults to ``arange(K)`` and ``element`` to zeros. Raises like
    :func:`.spheres.intersect_rays_spheres` on a radius ``<= 0`` or non-finite values.
    """

    centers: np.ndarray
    radii: np.ndarray
    owner: np.ndarray = None
    element: np.ndarray = None
    kind: str = field(default="sphere", init=False)

    def __post_init__(self):
        centers, radii = prepare_spheres(
            np.reshape(self.centers, (-1, 3)), np.reshape(self.radii, -1)
        )
        count = len(radii)
        object.__setattr__(self, "centers", centers)
        object.__setattr__(self, "radii", radii)
        object.__setattr__(self, "owner", _index_array(self.owner, count, "owner"))
        element = np.zeros(count, dtype=np.int64) if self.element is None else self.element
        object.__setattr__(self, "element", _index_array(element, count, "element"))

    def __len__(self) -> int:
        return len(self.radii)

    @classmethod
    def join(cls, *groups: "SphereGroup") -> "SphereGroup":
        """One group of all spheres of ``groups``, in order (owners and elements kept)."""
        return cls(
            centers=np.concatenate([g.centers for g in groups]).reshape(-1, 3),
            radii=np.concatenate([g.radii for g in groups]),
            owner=np.concatenate([g.owner for g in groups]),
            element=np.concatenate([g.element for g in groups]),
        )

    def intersect(self, origins, directions, t_min, t_max, threads=None) -> RayHits:
        return intersect_prepared(
            origins, directions, self.centers, self.radii, t_min, t_max, threads
        )

    def hits_at(self, origins, directions, t, index, threads=None) -> RayHits:
        return sphere_hit_geometry(origins, directions, self.centers, t, index, threads)

    def line_roots(self, index: int, origin, direction) -> SphereRoots:
        return sphere_roots(origin, direction, self.centers[index], self.radii[index])


@dataclass(frozen=True, eq=False)
class PointGroup(SphereGroup):
    """The points of point clouds as spheres (``kind`` ``"point"``): ``owner`` the
    cloud, ``element`` the point's index in it."""

    kind: str = field(default="point", init=False)


@dataclass(frozen=True, eq=False)
class EllipsoidGroup:
    """Ellipsoids as unit spheres under affine world matrices ``(K, 4, 4)``.

    ``owner`` defaults to ``arange(K)`` and ``element`` to zeros. Raises
    :class:`NonFiniteInputError` on NaN/infinity and :class:`DegenerateGeometryError`
    on a matrix that is not affine or whose linear part is singular.
    """

    matrices: np.ndarray
    owner: np.ndarray = None
    element: np.ndarray = None
    kind: str = field(default="ellipsoid", init=False)

    def __post_init__(self):
        matrices = validate_affine_matrices(self.matrices)
        count = len(matrices)
        linear = matrices[:, :3, :3]
        object.__setattr__(self, "matrices", matrices)
        object.__setattr__(self, "owner", _index_array(self.owner, count, "owner"))
        element = np.zeros(count, dtype=np.int64) if self.element is None else self.element
        object.__setattr__(self, "element", _index_array(element, count, "element"))
        object.__setattr__(self, "_inverse", np.linalg.inv(linear) if count else linear)

    def __len__(self) -> int:
        return len(self.matrices)

    def to_local(self, origins, directions, elements):
        """The rays in the local frame of ellipsoids ``elements``: ``A⁻¹(o - T)``, ``A⁻¹ d``.

        ``origins``/``directions`` ``(..., 3)`` broadcast against ``elements`` (an index
        array or slice into the group).
        """
        inverse = self._inverse[elements]
        translation = self.matrices[elements, :3, 3]
        local_origins = np.einsum("...ij,...j->...i", inverse, origins - translation)
        local_directions = np.einsum("...ij,...j->...i", inverse, directions)
        return local_origins, local_directions

    def intersect(self, origins, directions, t_min, t_max, threads=None) -> RayHits:
        """Nearest hits in numpy on every backend (``threads`` is not used)."""

        def pair_t(rays, elements):
            local_o, local_d = self.to_local(
                origins[rays, np.newaxis], directions[rays, np.newaxis], elements
            )
            return pair_hit_t(
                local_o, local_d, _ORIGIN, 1.0, t_min[rays, np.newaxis], t_max[rays, np.newaxis]
            )

        t, index = nearest_in_blocks(len(origins), len(self), pair_t, PAIRS_PER_BLOCK)
        return self.hits_at(origins, directions, t, index)

    def hits_at(self, origins, directions, t, index, threads=None) -> RayHits:
        """Points and unit outward normals of the hits ``(t, index)`` (``index`` -1: a
        miss, NaN rows); the normal is ``A⁻ᵀ n'`` of the local unit sphere's ``n'``."""
        hits = RayHits.miss(len(origins))
        rows = np.flatnonzero(index >= 0)
        if rows.size:
            chosen = index[rows]
            local_o, local_d = self.to_local(origins[rows], directions[rows], chosen)
            local_normal = local_o + t[rows, np.newaxis] * local_d
            normal = np.einsum("kji,kj->ki", self._inverse[chosen], local_normal)
            hits.t[rows] = t[rows]
            hits.index[rows] = chosen
            hits.point[rows] = origins[rows] + t[rows, np.newaxis] * directions[rows]
            hits.normal[rows] = normal / np.linalg.norm(normal, axis=1)[:, np.newaxis]
        return hits

    def line_roots(self, index: int, origin, direction) -> SphereRoots:
        local_o, local_d = self.to_local(
            np.asarray(origin, dtype=np.float64), np.asarray(direction, dtype=np.float64), index
        )
        return sphere_roots(local_o, local_d, _ORIGIN, 1.0)


def validate_affine_matrices(matrices) -> np.ndarray:
    """``matrices`` as ``(K, 4, 4)`` float64 affine, invertible transforms.

    Raises :class:`NonFiniteInputError` (also on an entry beyond 1e75), and
    :class:`DegenerateGeometryError` (with the value ``index``) on a bottom row other than
    ``(0, 0, 0, 1)`` or a singular linear part (see :func:`.affine.singular_transforms`),
    one with a semi-axis of zero length (at most ``ZERO_LENGTH``) included.
    """
    matrices = real_array(matrices, "transform matrix").reshape(-1, 4, 4)
    require_finite(matrices, "transform matrix")
    require_magnitudes(matrices, "transform matrix")
    not_affine = np.flatnonzero(non_affine(matrices))
    if not_affine.size:
        raise DegenerateGeometryError(
            "transform {index} is not affine (its bottom row is not 0, 0, 0, 1)",
            index=int(not_affine[0]),
        )
    singular = np.flatnonzero(singular_transforms(matrices, shortest=ZERO_LENGTH))
    if singular.size:
        raise DegenerateGeometryError(
            "transform {index} is singular (a zero scale on some axis); "
            "give every axis a non-zero scale",
            index=int(singular[0]),
        )
    return np.ascontiguousarray(matrices)


def split_sphere_matrices(matrices, owner=None) -> tuple[SphereGroup, EllipsoidGroup]:
    """Unit spheres under world matrices, split into true spheres and ellipsoids.

    A matrix whose linear part ``A`` is a scaled rotation (``AᵀA = s² I`` within
    :data:`SCALED_ROTATION_TOLERANCE`; reflections included) maps the unit sphere to the
    sphere of centre ``T`` and radius ``s``; every other matrix makes an ellipsoid.
    ``owner`` ``(K,)`` (default ``arange(K)``) is kept for both groups.
    """
    matrices = validate_affine_matrices(matrices)
    owner = _index_array(owner, len(matrices), "owner")
    linear = matrices[:, :3, :3]
    gram = np.einsum("kji,kjl->kil", linear, linear)
    columns = np.sqrt(np.einsum("kii->ki", gram))
    scale = np.median(columns, axis=1) if len(matrices) else np.zeros(0)
    deviation = np.max(np.abs(gram - scale[:, None, None] ** 2 * np.eye(3)), axis=(1, 2))
    is_sphere = deviation <= SCALED_ROTATION_TOLERANCE * scale**2
    spheres = SphereGroup(
        centers=matrices[is_sphere, :3, 3], radii=scale[is_sphere], owner=owner[is_sphere]
    )
    ellipsoids = EllipsoidGroup(matrices[~is_sphere], owner=owner[~is_sphere])
    return spheres, ellipsoids


# The empty groups of a scene without spheres or ellipsoids (shared: nothing can change them).
_NO_SPHERES = SphereGroup(np.zeros((0, 3)), [])
_NO_ELLIPSOIDS = EllipsoidGroup(np.zeros((0, 4, 4)))


@dataclass(frozen=True, eq=False)
class SceneSurfaces:
    """All analytic surfaces of a scene: spheres, ellipsoids and any ``extra`` groups."""

    spheres: SphereGroup = field(default_factory=lambda: _NO_SPHERES)
    ellipsoids: EllipsoidGroup = field(default_factory=lambda: _NO_ELLIPSOIDS)
    extra: tuple = ()

    @property
    def groups(self) -> tuple:
        """Every group in casting order: spheres, ellipsoids, then ``extra``."""
        return (self.spheres, self.ellipsoids, *self.extra)

    def __len__(self) -> int:
        return sum(len(group) for group in self.groups)

    @classmethod
    def from_sphere_matrices(cls, matrices, owner=None, extra=()) -> "SceneSurfaces":
        """Surfaces of unit spheres under world matrices (see :func:`split_sphere_matrices`)."""
        spheres, ellipsoids = split_sphere_matrices(matrices, owner)
        return cls(spheres=spheres, ellipsoids=ellipsoids, extra=tuple(extra))


@dataclass(frozen=True, eq=False)
class SceneHits(RayHits):
    """:class:`RayHits` over a :class:`SceneSurfaces`, with where each hit came from.

    ``index`` is the element's index within its group; ``group`` ``(N,)`` is the group's
    position in :attr:`SceneSurfaces.groups`; ``owner`` and ``element`` ``(N,)`` are
    that group's entries. All three are ``-1`` on a miss.
    """

    group: np.ndarray = None
    owner: np.ndarray = None
    element: np.ndarray = None

    @classmethod
    def miss(cls, count: int) -> "SceneHits":
        base = RayHits.miss(count)
        missing = np.full(count, -1, dtype=np.int64)
        return cls(**vars(base), group=missing, owner=missing.copy(), element=missing.copy())


def cast_scene(
    surfaces: SceneSurfaces, origins, directions, t_min=0.0, t_max=np.inf, threads=None
) -> SceneHits:
    """Nearest hit of each ray over every surface of ``surfaces``, ``t_min <= t <= t_max``.

    Rays as in :func:`.spheres.intersect_rays_spheres` (``(3,)`` or ``(N, 3)``, any
    non-zero direction length, ``t`` in units of it). Each group after the first only
    searches up to the nearest hit found so far; on equal ``t`` the earlier group wins.
    For a single ray the fields drop the leading axis. ``threads``: threads of the native
    backend (default every core, ``os.cpu_count()``).
    """
    from .ray_scene import RayScene

    origins, directions, single = prepare_rays(origins, directions)
    t_min, t_max = prepare_interval(t_min, t_max, len(origins))
    hits = RayScene._transient(surfaces)._intersect(
        origins, directions, t_min, t_max, native.thread_count(threads)
    )
    return hits.single() if single else hits


def hit_line_roots(surfaces: SceneSurfaces, hits: SceneHits, origin, direction):
    """The classification (miss, tangent, secant) of one ray's line against the element it hit.

    ``hits`` is a single-ray :class:`SceneHits` for ``origin``/``direction``. Returns
    the :class:`SphereRoots` of that element (for an ellipsoid: of its unit sphere in
    local coordinates, with the same ``t``), or ``None`` on a miss.
    """
    if int(hits.group) < 0:
        return None
    return surfaces.groups[int(hits.group)].line_roots(int(hits.index), origin, direction)
