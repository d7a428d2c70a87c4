# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""A ray scene built once and queried many times: what ``rtcNewScene`` and
``rtcCommitScene`` are to Embree.

:class:`RayScene` takes the surfaces of a :class:`.surfaces.SceneSurfaces` (spheres,
ellipsoids, quadrics, the points of point clouds, and any other surface group), copies
their arrays into read-only arrays of its own and builds a structure over each group of
spheres once: a BVH on the native backend, a uniform grid on numpy. Its queries take
batches of rays (or points):

- :meth:`RayScene.intersect`: the nearest hit (a :class:`.surfaces.SceneHits`);
- :meth:`RayScene.occluded`: whether anything is hit (Embree's ``rtcOccluded``);
- :meth:`RayScene.all_hits`: every hit, sorted by ``t`` (a :class:`RaggedSceneHits`);
- :meth:`RayScene.closest_points`, :meth:`RayScene.signed_distance` and
  :meth:`RayScene.contains`: the nearest surface of points (:mod:`.point_queries`).

The one-shot functions of the core (:func:`.spheres.intersect_rays_spheres`,
:func:`.queries.occluded_rays_spheres`, :func:`.queries.all_hits_rays_spheres`,
:func:`.surfaces.cast_scene`, :func:`.queries.scene_occluded`,
:func:`.queries.scene_all_hits`) are a scene made for one call: no copy, no structure
built ahead (the native backend then chooses brute force or a BVH of its own per call).
Both ways give the same bits, and so do both backends.

A scene never changes once built, so any number of Python threads may query it at once
(the native calls release the GIL). :meth:`RayScene.close` frees its native structures
after the queries in flight have finished; a query after that raises
:class:`SceneClosedError`. A scene pickles as its surfaces' arrays and builds its native
structures again when it is loaded (in a worker process, say).

The built groups are held in one place, :attr:`RayScene._groups` (a tuple of
:class:`BuiltGroup` in casting order); a new kind of query over the scene is a method
that walks them.
"""

import threading
from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from . import native
from .accel import ALL_PAIRS_SPHERES, SphereGrid
from .backend import backend
from .errors import GeometryError
from .point_queries import PointQuery, closest_points_built
from .quadrics import Quadric, QuadricGroup
from .queries import (
    SceneAllHits,
    _check_max_hits,
    _ragged,
    all_hits_prepared,
    occluded_prepared,
)
from .rays import PAIRS_PER_BLOCK, RayHits, prepare_interval, prepare_rays
from .spheres import intersect_prepared
from .surfaces import EllipsoidGroup, PointGroup, SceneHits, SceneSurfaces, SphereGroup


class SceneClosedError(GeometryError):
    """A :class:`RayScene` was queried (or pickled) after :meth:`RayScene.close`."""


class BuiltGroup(NamedTuple):
    """One surface group of a scene and what was built for it over a group of spheres:
    ``bvh``, a :class:`.native.SphereBVH` (on the native backend), or ``grid``, an
    :class:`.accel.SphereGrid` (on numpy). Both None for other kinds, for few spheres
    and in a one-shot scene."""

    group: object
    bvh: object = None
    grid: object = None


class RaggedSceneHits(NamedTuple):
    """Every hit of N rays over a scene, ragged: ray ``i``'s hits are
    ``offsets[i]:offsets[i + 1]`` of the flat arrays, sorted by ``t`` (ties: the earlier
    group, the lower index, entry before exit).

    ``offsets`` ``(N + 1,)`` int64; per hit ``t`` float64, ``group`` (the group's position
    in :attr:`.surfaces.SceneSurfaces.groups`), ``index`` (within the group), ``owner``
    and ``element`` int64, ``entering`` bool, and ``point`` and unit outward ``normal``
    ``(H, 3)`` float64.
    """

    offsets: np.ndarray
    t: np.ndarray
    group: np.ndarray
    index: np.ndarray
    owner: np.ndarray
    element: np.ndarray
    entering: np.ndarray
    point: np.ndarray | None
    normal: np.ndarray | None

    def counts(self) -> np.ndarray:
        """``(N,)`` int64: the number of hits of each ray."""
        return np.diff(self.offsets)

    def of_ray(self, ray: int) -> SceneAllHits:
        """The hits of ray ``ray`` as a :class:`.queries.SceneAllHits`."""
        rows = slice(self.offsets[ray], self.offsets[ray + 1])
        return SceneAllHits(*(values[rows] for values in self[1:]))


def _owned(group):
    """``group`` with arrays of its own, every one read-only (a point cloud's points as a
    core :class:`.surfaces.PointGroup`, so the scene pickles without ``bpy``); a group of
    another kind is kept as it is."""
    if isinstance(group, SphereGroup):
        kind = PointGroup if group.kind == "point" else SphereGroup
        group = kind(
            *(np.array(a) for a in (group.centers, group.radii, group.owner, group.element))
        )
    elif isinstance(group, EllipsoidGroup):
        group = EllipsoidGroup(*(np.array(a) for a in (group.matrices, group.owner, group.element)))
    elif isinstance(group, QuadricGroup):
        quadrics = [  # made again, so that their arrays are read-only after unpickling too
            Quadric(q.form, q.to_world, q.z_range, q.shape, q.semi_axes) for q in group.quadrics
        ]
        group = QuadricGroup(quadrics, np.array(group.owner), np.array(group.element))
    else:
        return group
    for value in vars(group).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return group


def _built(group, threads=None) -> BuiltGroup:
    """``group`` with its structure for the backend that runs: a native BVH over more
    than ``native.BRUTE_FORCE_SPHERES`` spheres (built on ``threads``), a numpy grid over
    more than ``accel.ALL_PAIRS_SPHERES``; nothing for other kinds."""
    if not isinstance(group, SphereGroup):
        return BuiltGroup(group)
    if backend() == "native":
        if len(group) > native.BRUTE_FORCE_SPHERES:
            return BuiltGroup(group, bvh=native.SphereBVH(group.centers, group.radii, threads))
    elif len(group) > ALL_PAIRS_SPHERES:
        return BuiltGroup(group, grid=SphereGrid(group.centers, group.radii))
    return BuiltGroup(group)


def _nbytes(value, depth: int = 0) -> int:
    """Bytes of the numpy arrays ``value`` holds (itself, its attributes, its tuples'
    items, two levels deep)."""
    if isinstance(value, np.ndarray):
        return value.nbytes
    if depth > 2:
        return 0
    if isinstance(value, (tuple, list)):
        return sum(_nbytes(item, depth + 1) for item in value)
    if hasattr(value, "__dict__"):
        return sum(_nbytes(item, depth + 1) for item in vars(value).values())
    return 0


class RayScene:
    """Analytic surfaces built once for many ray queries (see the module).

    Parameters
    ----------
    surfaces : SceneSurfaces
        The spheres, ellipsoids and ``extra`` groups (quadrics, point clouds, ...). Their
        arrays are copied: changing them afterwards does not change the scene.
    threads : int, optional
        Threads that build the native structures (default every core); the structures
        are the same whatever the count.

    Attributes
    ----------
    surfaces : SceneSurfaces
        The scene's own copy (its arrays are read-only).
    nbytes : int
        Memory held: the surfaces' arrays and the native structures.

    Raises
    ------
    native.NativeError
        When the native library cannot build a structure (memory).
    ValueError
        ``threads`` not a positive integer.

    Notes
    -----
    Structures are built for the backend that runs when the scene is built, per group of
    spheres: a BVH on the native backend (over more than ``native.BRUTE_FORCE_SPHERES``
    spheres), a uniform grid (:class:`.accel.SphereGrid`, over more than
    ``accel.ALL_PAIRS_SPHERES``) on numpy. A scene built on one backend and queried on
    the other still gives the same bits; it builds what that backend needs per call.
    """

    def __init__(self, surfaces: SceneSurfaces, threads=None):
        if not isinstance(surfaces, SceneSurfaces):
            raise TypeError(
                f"RayScene takes a SceneSurfaces (or use RayScene.from_spheres), "
                f"not {type(surfaces).__name__}"
            )
        threads = native.thread_count(threads)
        owned = SceneSurfaces(
            spheres=_owned(surfaces.spheres),
            ellipsoids=_owned(surfaces.ellipsoids),
            extra=tuple(_owned(group) for group in surfaces.extra),
        )
        self._setup(owned, build=True, threads=threads)

    @classmethod
    def from_spheres(cls, centers, radii, owner=None, element=None, threads=None) -> "RayScene":
        """A scene of spheres ``centers (M, 3)`` and ``radii (M,)`` (or a scalar), as
        :class:`.surfaces.SphereGroup` takes them, built on ``threads``. Raises like
        :func:`.spheres.intersect_rays_spheres` on bad spheres."""
        return cls(SceneSurfaces(spheres=SphereGroup(centers, radii, owner, element)), threads)

    @classmethod
    def _transient(cls, surfaces: SceneSurfaces) -> "RayScene":
        """A scene over ``surfaces`` as they are, for one call of a one-shot function: no
        copy, nothing built ahead."""
        scene = cls.__new__(cls)
        scene._setup(surfaces, build=False)
        return scene

    def _setup(self, surfaces: SceneSurfaces, build: bool, threads=None) -> None:
        self._surfaces = surfaces
        self._closed = False
        self._active = 0
        self._idle = threading.Condition()
        built = []
        try:
            for group in surfaces.groups:
                built.append(_built(group, threads) if build else BuiltGroup(group))
        except BaseException:
            for group in built:
                if group.bvh is not None:
                    group.bvh.close()
            raise
        self._groups = tuple(built)

    # --- what it holds ----------------------------------------------------------------

    @property
    def surfaces(self) -> SceneSurfaces:
        """The scene's surfaces (their arrays are read-only)."""
        return self._surfaces

    @property
    def nbytes(self) -> int:
        """Bytes held by the scene: its surfaces' arrays and its structures (the native
        BVHs until :meth:`close` frees them)."""
        arrays = sum(_nbytes(built.group) + _nbytes(built.grid) for built in self._groups)
        if self._closed:
            return arrays
        return arrays + sum(built.bvh.bytes for built in self._groups if built.bvh is not None)

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._closed

    def __len__(self) -> int:
        """The number of surface elements (spheres, ellipsoids, quadrics, points)."""
        return len(self._surfaces)

    def __repr__(self) -> str:
        kinds = ", ".join(f"{len(g.group)} {g.group.kind}" for g in self._groups if len(g.group))
        state = "closed" if self._closed else f"{self.nbytes} bytes"
        return f"<RayScene: {kinds or 'empty'}; {state}>"

    # --- life cycle -------------------------------------------------------------------

    def close(self) -> None:
        """Free the native structures once the queries in flight have finished. Queries
        after this raise :class:`SceneClosedError`; closing twice does nothing."""
        with self._idle:
            self._closed = True
            self._idle.wait_for(lambda: self._active == 0)
            for group in self._groups:
                if group.bvh is not None:
                    group.bvh.close()

    def __enter__(self) -> "RayScene":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def __reduce__(self):
        if self._closed:
            raise SceneClosedError("the ray scene is closed; a closed scene cannot be pickled")
        return (RayScene, (self._surfaces,))

    @contextmanager
    def _open(self):
        """Hold the scene open for one query (:meth:`close` waits for it)."""
        with self._idle:
            if self._closed:
                raise SceneClosedError(
                    "the ray scene is closed; build a new RayScene to cast more rays"
                )
            self._active += 1
        try:
            yield
        finally:
            with self._idle:
                self._active -= 1
                self._idle.notify_all()

    def _rays(self, origins, directions, t_min, t_max, threads):
        """The validated query: ``(origins, directions, t_min, t_max, threads, single)``."""
        threads = native.thread_count(threads)
        origins, directions, single = prepare_rays(origins, directions, threads)
        t_min, t_max = _interval(t_min, t_max, len(origins))
        return origins, directions, t_min, t_max, threads, single

    # --- queries ----------------------------------------------------------------------

    def intersect(
        self, origins, directions, t_min=0.0, t_max=np.inf, threads=None, out=None
    ) -> SceneHits:
        """The nearest hit of each ray with ``t_min <= t <= t_max``.

        Parameters
        ----------
        origins, directions : (N, 3) or (3,) array_like
            Broadcast against each other; any non-zero direction length (``t`` is in its
            units).
        t_min, t_max : scalar or (N,) array_like
            The accepted interval, both ends inclusive.
        threads : int, optional
            Threads of the native backend (default: every core); numpy runs on one.
        out : SceneHits, optional
            Where to write the hits: the result of an earlier call with as many rays (or
            any :class:`.surfaces.SceneHits` whose seven arrays are writable, C-contiguous,
            of this call's dtypes and shapes and share no memory with each other or the
            rays). Its arrays are filled in place and it is returned, so a loop of
            batches reuses one set of buffers, as Embree's callers reuse their ray and hit
            structures; the bits are those of a call without it. Not for a single ray.

        Returns
        -------
        SceneHits
            ``t``, ``index`` (within the group), ``point``, unit outward ``normal``,
            ``group``, ``owner``, ``element``; as :func:`.surfaces.cast_scene` gives them
            (a single ray drops the leading axis). ``out`` itself when given.

        Raises
        ------
        SceneClosedError
            After :meth:`close`.
        TypeError
            Arrays that are not real numbers; ``out`` not a ``SceneHits``.
        ValueError
            Shapes that do not broadcast; ``threads`` not a positive integer; ``out``
            with a single ray, or an array of ``out`` of the wrong dtype or shape, not
            C-contiguous, read-only or sharing memory (``out`` is then left as it was).
        DegenerateGeometryError
            A zero-length direction.
        NonFiniteInputError
            NaN or infinity in the rays, NaN in the interval.
        """
        origins, directions, t_min, t_max, threads, single = self._rays(
            origins, directions, t_min, t_max, threads
        )
        if out is not None:
            _check_out(out, single, (origins, directions, t_min, t_max))
        with self._open():
            hits = self._intersect(origins, directions, t_min, t_max, threads, out=out)
        return hits.single() if single else hits

    def occluded(self, origins, directions, t_min=0.0, t_max=np.inf, threads=None):
        """Whether each ray hits anything with ``t_min <= t <= t_max`` (``rtcOccluded``).

        Arguments and errors as :meth:`intersect`. Returns ``(N,)`` bool (a bool for a
        single ray), True exactly where :meth:`intersect` hits.
        """
        origins, directions, t_min, t_max, threads, single = self._rays(
            origins, directions, t_min, t_max, threads
        )
        with self._open():
            occluded = self._occluded(origins, directions, t_min, t_max, threads)
        return bool(occluded[0]) if single else occluded

    def all_hits(
        self, origins, directions, t_min=0.0, t_max=np.inf, max_hits=None, threads=None
    ) -> RaggedSceneHits:
        """Every hit of each ray with ``t_min <= t <= t_max``, sorted by ``t``.

        Spheres, points and ellipsoids give both roots of every element crossed (a tangent
        ray: the same ``t`` twice, entering then leaving); quadrics their hits one after
        another (hits at exactly the same ``t`` within one quadric group count once), as
        :func:`.queries.scene_all_hits` lists them for one ray.

        Parameters
        ----------
        origins, directions, t_min, t_max, threads
            As for :meth:`intersect` (a single ray is ``N = 1``).
        max_hits : int, optional
            Keep at most this many hits per ray (the nearest); None keeps all.

        Returns
        -------
        RaggedSceneHits
            The first hit of each ray is bit for bit the nearest hit of :meth:`intersect`.

        Raises
        ------
        GeometryError
            ``max_hits`` negative or not a whole number; and as :meth:`intersect`.
        """
        max_hits = _check_max_hits(max_hits)
        origins, directions, t_min, t_max, threads, _ = self._rays(
            origins, directions, t_min, t_max, threads
        )
        with self._open():
            return self._all_hits(origins, directions, t_min, t_max, max_hits, threads)

    def closest_points(self, points, threads=None) -> PointQuery:
        """The nearest surface of each point: signed distance, closest point, normal and
        how many closed surfaces hold it, as :func:`.point_queries.closest_points`
        gives them (the same bits), through the scene's BVHs.

        Raises like :func:`.point_queries.closest_points` (NaN points, a shape the point
        queries do not handle, no surface) and :class:`SceneClosedError`.
        """
        with self._open():
            bvhs = {
                position: built.bvh
                for position, built in enumerate(self._groups)
                if built.bvh is not None and backend() == "native"
            }
            return closest_points_built(points, self._surfaces, threads, bvhs)

    def signed_distance(self, points, threads=None):
        """``(N,)`` float64 (a float for one point): the distance to the nearest surface,
        negative inside it (:meth:`closest_points`' ``distance``)."""
        return self.closest_points(points, threads).distance

    def contains(self, points, threads=None):
        """``(N,)`` bool (a bool for one point): whether a closed surface of the scene
        holds the point strictly inside (Open3D's occupancy)."""
        inside = self.closest_points(points, threads).inside > 0
        return bool(inside) if np.ndim(inside) == 0 else inside

    # --- the queries on validated arrays (the one-shot functions call these) ----------

    def _intersect(
        self, origins, directions, t_min, t_max, threads, labels=True, out=None
    ) -> SceneHits:
        """:meth:`intersect` of ``(N, 3)`` rays and ``(N,)`` bounds validated already;
        ``labels=False`` leaves ``group``, ``owner`` and ``element`` None (a one-shot
        function of one group has no use for them); ``out`` (checked) receives the hits.

        Each group after the first only searches up to the nearest hit found so far; on
        equal ``t`` the earlier group wins."""
        best = None
        for position, built in enumerate(self._groups):
            group = built.group
            if not len(group):
                continue
            if best is None:  # the first group's hits are the best so far, as they are
                best = _first_hits(built, position, origins, directions, t_min, t_max, threads,
                                   labels, out)  # fmt: skip
                continue
            limit = np.minimum(t_max, best.t)
            hits = _group_nearest(built, origins, directions, t_min, limit, threads)
            closer = np.flatnonzero(hits.t < best.t)
            chosen = hits.index[closer]
            for name in ("t", "index", "point", "normal"):
                getattr(best, name)[closer] = getattr(hits, name)[closer]
            if labels:
                best.group[closer] = position
                best.owner[closer] = group.owner[chosen]
                best.element[closer] = group.element[chosen]
        if best is None:
            best = SceneHits.miss(len(origins))
        if out is None or best is out:
            return best
        for name, value in vars(best).items():
            getattr(out, name)[...] = value
        return out

    def _occluded(self, origins, directions, t_min, t_max, threads) -> np.ndarray:
        """:meth:`occluded` of validated arrays: each group sees only the rays no earlier
        group occluded."""
        groups = [built for built in self._groups if len(built.group)]
        if not groups:
            return np.zeros(len(origins), dtype=bool)
        occluded = _group_occluded(groups[0], origins, directions, t_min, t_max, threads)
        rays = np.flatnonzero(~occluded) if len(groups) > 1 else None
        for built in groups[1:]:
            if not rays.size:
                break
            hit = _group_occluded(
                built, origins[rays], directions[rays], t_min[rays], t_max[rays], threads
            )
            occluded[rays[hit]] = True
            rays = rays[~hit]
        return occluded

    def _all_hits(
        self, origins, directions, t_min, t_max, max_hits, threads, details=True
    ) -> RaggedSceneHits:
        """:meth:`all_hits` of validated arrays; ``details=False`` leaves ``owner``,
        ``element``, ``point`` and ``normal`` None (the one-shot sphere query has no use
        for them)."""
        count = len(origins)
        sizes = [len(built.group) for built in self._groups]
        parts = [
            (position, _group_all_hits(built, origins, directions, t_min, t_max, max_hits, threads))
            for position, built in enumerate(self._groups)
            if sizes[position]
        ]
        if len(parts) == 1:  # one group lists its hits in order already
            position, (offsets, t, index, entering) = parts[0]
            group = np.full(len(t), position, dtype=np.int64)
        else:
            # One index over all groups, in group order: sorting by it sorts by group, then
            # by the index within the group.
            starts = np.cumsum([0, *sizes[:-1]], dtype=np.int64)
            joined = [
                (np.repeat(np.arange(count), hits.counts()), hits.t, starts[g] + hits.index,
                 hits.entering)
                for g, hits in parts
            ]  # fmt: skip
            offsets, t, index, entering = _ragged(count, joined, max_hits)
            group = np.searchsorted(starts, index, side="right").astype(np.int64) - 1
            index = index - starts[group]
        if not details:
            return RaggedSceneHits(offsets, t, group, index, None, None, entering, None, None)
        owner, element = np.empty(len(t), dtype=np.int64), np.empty(len(t), dtype=np.int64)
        point, normal = np.empty((len(t), 3)), np.empty((len(t), 3))
        ray = np.repeat(np.arange(count), np.diff(offsets))
        for position, _ in parts:
            rows = slice(None) if len(parts) == 1 else np.flatnonzero(group == position)
            chosen = index[rows]
            surface = self._groups[position].group
            owner[rows] = surface.owner[chosen]
            element[rows] = surface.element[chosen]
            hits = _group_hits_at(
                surface, origins[ray[rows]], directions[ray[rows]], t[rows], chosen, threads
            )
            point[rows] = hits.point
            normal[rows] = hits.normal
        return RaggedSceneHits(offsets, t, group, index, owner, element, entering, point, normal)


def _check_out(out, single: bool, rays) -> None:
    """Refuse an ``out`` that :meth:`RayScene.intersect` cannot fill in place: not a
    :class:`.surfaces.SceneHits`, a single ray, an array of the wrong dtype or shape, not
    C-contiguous, read-only, or sharing memory with another of its arrays or ``rays``."""
    if not isinstance(out, SceneHits):
        raise TypeError(f"out must be a SceneHits (an earlier result), not {type(out).__name__}")
    if single:
        raise ValueError("out is for batches of rays, not a single ray")
    count = len(rays[0])
    arrays = vars(out)
    for name, value in arrays.items():
        dtype = np.float64 if name in ("t", "point", "normal") else np.int64
        shape = (count, 3) if name in ("point", "normal") else (count,)
        if not (isinstance(value, np.ndarray) and value.dtype == dtype and value.shape == shape):
            raise ValueError(f"out.{name} must be a {np.dtype(dtype)} array of shape {shape}")
        if not (value.flags.c_contiguous and value.flags.writeable):
            raise ValueError(f"out.{name} must be C-contiguous and writable")
    others = list(arrays.items())
    for at, (name, value) in enumerate(others):
        shared = [other for other, array in others[at + 1 :] if np.may_share_memory(value, array)]
        if shared or any(np.may_share_memory(value, ray) for ray in rays):
            other = f"out.{shared[0]}" if shared else "the rays"
            raise ValueError(f"out.{name} shares memory with {other}")


def _interval(t_min, t_max, count: int):
    """:func:`.rays.prepare_interval` of a query (the same checks and errors), except that
    two scalars stay one value each, broadcast to the ``count`` rays as read-only views:
    no memory, and the native BVH queries read them as one interval for every ray."""
    if np.ndim(t_min) == 0 and np.ndim(t_max) == 0:
        low, high = prepare_interval(t_min, t_max, 1)
        return np.broadcast_to(low, (count,)), np.broadcast_to(high, (count,))
    return prepare_interval(t_min, t_max, count)


# --- one group ---------------------------------------------------------------------------


def _position_or_miss(index, position: int) -> np.ndarray:
    """``(N,)`` int64: ``position`` where ``index >= 0``, -1 on a miss (in place, several
    times faster than ``np.where`` with scalars on a million rays)."""
    group = (index >= 0).astype(np.int64)
    group *= position + 1
    group -= 1
    return group


def _first_hits(
    built: BuiltGroup, position: int, origins, directions, t_min, t_max, threads, labels: bool,
    out=None,
) -> SceneHits:  # fmt: skip
    """The nearest hits on a scene's first group ``built`` (at ``position``) with their
    labels (``group``, ``owner``, ``element``; None each without ``labels``): on a native
    BVH, hits, points, normals and labels in the traversal's one pass, written into
    ``out``'s arrays when given (``out`` is then returned)."""
    group = built.group
    if built.bvh is not None and backend() == "native":
        found = None
        if labels:
            found = (np.ascontiguousarray(group.owner), np.ascontiguousarray(group.element))
            found += (position,)
        arrays = None if out is None else tuple(vars(out).values())
        t, index, point, normal, *found = built.bvh.nearest_hits(
            origins, directions, t_min, t_max, group.centers, found, threads, arrays
        )
        return out if out is not None else SceneHits(t, index, point, normal, *found)
    hits = _group_nearest(built, origins, directions, t_min, t_max, threads)
    found = {}
    if labels:
        found = {
            "group": _position_or_miss(hits.index, position),
            "owner": np.append(group.owner, -1)[hits.index],
            "element": np.append(group.element, -1)[hits.index],
        }
    return SceneHits(**vars(hits), **found)


def _group_nearest(built: BuiltGroup, origins, directions, t_min, t_max, threads) -> RayHits:
    group = built.group
    if isinstance(group, SphereGroup):
        return intersect_prepared(
            origins, directions, group.centers, group.radii, t_min, t_max, threads, *built[1:]
        )
    return group.intersect(origins, directions, t_min, t_max, threads)


def _group_occluded(built: BuiltGroup, origins, directions, t_min, t_max, threads):
    group = built.group
    if isinstance(group, SphereGroup):
        return occluded_prepared(
            origins, directions, group.centers, group.radii, t_min, t_max, threads, *built[1:]
        )
    return group.intersect(origins, directions, t_min, t_max, threads).index >= 0


def _group_all_hits(built: BuiltGroup, origins, directions, t_min, t_max, max_hits, threads):
    """The :class:`.queries.AllHits` of the rays on one group: sorted by ``t`` within
    each ray, index and entry first on ties."""
    group = built.group
    if isinstance(group, SphereGroup):
        return all_hits_prepared(
            origins, directions, group.centers, group.radii, t_min, t_max, max_hits, threads,
            built.bvh,
        )  # fmt: skip
    if isinstance(group, EllipsoidGroup):
        return _ellipsoid_all_hits(group, origins, directions, t_min, t_max, max_hits, threads)
    return _walk_all_hits(group, origins, directions, t_min, t_max, max_hits, threads)


def _ellipsoid_all_hits(group, origins, directions, t_min, t_max, max_hits, threads):
    """Every ray against every ellipsoid, as rays in each one's local frame against the
    unit sphere (the same ``t``), in blocks of :data:`.rays.PAIRS_PER_BLOCK` pairs."""
    count, elements = len(origins), len(group)
    unit_center, unit_radius = np.zeros((1, 3)), np.ones(1)
    parts = []
    block = max(1, PAIRS_PER_BLOCK // elements)
    for start in range(0, count, block):
        rays = slice(start, min(start + block, count))
        local_o, local_d = group.to_local(
            origins[rays, np.newaxis], directions[rays, np.newaxis], slice(None)
        )
        hits = all_hits_prepared(
            np.ascontiguousarray(local_o.reshape(-1, 3)),
            np.ascontiguousarray(local_d.reshape(-1, 3)),
            unit_center, unit_radius,
            np.repeat(t_min[rays], elements), np.repeat(t_max[rays], elements),
            max_hits, threads,
        )  # fmt: skip
        pair = np.repeat(np.arange(len(hits.offsets) - 1), hits.counts())
        parts.append((start + pair // elements, hits.t, pair % elements, hits.entering))
    return _ragged(count, parts, max_hits)


def _walk_all_hits(group, origins, directions, t_min, t_max, max_hits, threads):
    """Every hit of another kind of group: its nearest hits one after another, each
    search starting just past the previous hit, all rays together."""
    rays = np.arange(len(origins))
    start = t_min
    parts = []
    while rays.size and (max_hits is None or len(parts) < max_hits):
        o, d = origins[rays], directions[rays]
        hits = group.intersect(o, d, start, t_max[rays], threads)
        hit = np.flatnonzero(hits.index >= 0)
        rays, t = rays[hit], hits.t[hit]
        facing = np.einsum("ij,ij->i", hits.normal[hit], d[hit]) < 0.0
        parts.append((rays, t, hits.index[hit], facing))
        start = np.nextafter(t, np.inf)
    return _ragged(len(origins), parts, max_hits)


def _group_hits_at(group, origins, directions, t, index, threads) -> RayHits:
    """Points and normals of the hits ``(t, index)`` on ``group``: its ``hits_at``, or
    for a group without one, its own nearest hit searched at exactly ``t``."""
    if hasattr(group, "hits_at"):
        return group.hits_at(origins, directions, t, index, threads)
    return group.intersect(origins, directions, t, t, threads)


__all__ = ["BuiltGroup", "RaggedSceneHits", "RayScene", "SceneClosedError"]
