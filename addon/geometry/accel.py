# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Acceleration for many rays against many spheres, in pure numpy, exact to the last bit.

Each ray's nearest sphere is found in two stages, both vectorised over all rays at once
(the only Python loops run over grid steps and blocks of rays, never over rays or
spheres):

1. Candidate pairs (ray, sphere) that can possibly hit, from one of

   - :class:`SphereGrid`, a uniform grid over the spheres' bounding boxes, walked by all
     rays together with the 3D-DDA of Amanatides and Woo ("A Fast Voxel Traversal
     Algorithm for Ray Tracing", Eurographics 1987): cell by cell in order along each
     ray, a ray stops as soon as its nearest hit lies before the exit of its cell;
   - :class:`AngularGrid`, for rays that share an origin (camera rays): a grid in the
     view's angular domain. Directions are mapped to the plane ``z = 1`` of a frame
     around their mean direction (the gnomonic projection), and each sphere covers the
     cells of the bounding box of its silhouette there, bounded by its tangent lines
     (Mara and McGuire, "2D Polyhedral Bounds of a Clipped, Perspective-Projected 3D
     Sphere", JCGT 2013);
   - every pair, when there are few spheres.

2. A conservative cull with the textbook discriminant ``b'² - a c`` and a margin a million
   times its rounding error, then the exact kernel :func:`.kernel.pair_hit_t` on the
   pairs that pass, nearest candidates first (a pair whose lowest possible ``t`` is past
   the nearest hit found is dropped). That is the arithmetic of the brute-force kernel,
   so ``t`` and ``index`` are bit-identical to brute force, ties included (the lowest
   sphere index among hits at the same ``t``).

Why a grid rather than a BVH: numpy pays per array element and per call, not per
branch. A breadth-first BVH descent tests every (ray, node) pair down to the leaves
before any hit is known, so it cannot retire a ray at its first hit, and over 1,000
random spheres a ray meets an estimated 40 boxes of a binary BVH on the way; the DDA
walk visits cells in ray order (about 11 cells and 6 candidate spheres per incoherent
ray in the benchmark's 1,000-sphere scene, measured) and retires a ray at its first hit.

Limits: a uniform grid adapts badly to a few spheres far from all the others (most
spheres then share a few cells: correct, but slower); spheres that reach the plane of a
shared ray origin go with every ray of that origin.
"""

from functools import cached_property

import numpy as np

from .kernel import nearest_hits_brute_force, offset_and_c, pair_hit_t
from .rays import PAIRS_PER_BLOCK

# Below this many ray/sphere pairs, plain brute force is as fast as any structure.
BRUTE_FORCE_PAIRS = 1 << 15
# At most this many spheres are tested against every ray without a structure (after the
# cheap cull, which makes a pair cost a few nanoseconds).
ALL_PAIRS_SPHERES = 8
# Grid cells per sphere (Cleary and Wyvill's rule of thumb: a few cells per object).
CELLS_PER_SPHERE = 3.0
# The grid never has more cells than this, nor more than this many references.
MAX_CELLS = 1 << 24
MAX_REFERENCES = 1 << 26
# Rays walked through the grid together (a block's arrays stay in the CPU cache).
RAYS_PER_BLOCK = 1 << 15
# A pair is culled only when the textbook discriminant is below -CULL_MARGIN · a(|f|² + r²):
# its rounding error, and that of the exact kernel's Δ, are below 32 ε · a(|f|² + r²).
CULL_MARGIN = 1e-10
# Relative slack of the cull by t (the exact roots lie in t_centre ± r/|d| up to rounding,
# which for grazing rays grows like the square root of ε: 1e-6 covers it many times).
T_SLACK = 1e-6
# Angular grid: rays per cell, and the widest half-angle around the mean direction.
RAYS_PER_ANGULAR_CELL = 16
MIN_COS_FROM_MEAN = 0.2

_EPS = np.finfo(np.float64).eps
_NO_INDEX = np.iinfo(np.int64).max


class _Rays:
    """A block of validated rays as the stages need them.

    ``axes`` are contiguous ``(3, N)`` copies of origins and directions (gathers from them
    are several times faster than from columns of ``(N, 3)`` arrays; the origins' copy is
    made on first use, rays sharing an origin never need it), ``a = d·d``, the interval,
    and ``best_t``/``best_index``: views of the caller's result arrays.
    """

    def __init__(self, origins, directions, t_min, t_max, best_t, best_index):
        self.origins, self.directions = origins, directions
        self.direction_axes = np.ascontiguousarray(directions.T)
        self.t_min, self.t_max = t_min, t_max
        self.best_t, self.best_index = best_t, best_index
        dx, dy, dz = self.direction_axes
        self.a = dx * dx + dy * dy + dz * dz

    def __len__(self):
        return len(self.a)

    @cached_property
    def origin_axes(self):
        return np.ascontiguousarray(self.origins.T)


class _Spheres:
    """Validated spheres with per-axis centre arrays and squared radii."""

    def __init__(self, centers, radii):
        self.centers, self.radii = centers, radii
        self.center_axes = np.ascontiguousarray(centers.T)
        self.radii_squared = radii * radii

    def __len__(self):
        return len(self.radii)


def nearest_sphere_hits(origins, directions, centers, radii, t_min, t_max, grid=None):
    """Each ray's nearest sphere: ``(t, index)``, bit-identical to brute force.

    Inputs are validated arrays as for :func:`.kernel.nearest_hits_brute_force`:
    ``(N, 3)`` origins and directions, ``(M, 3)`` centres, ``(M,)`` radii, ``(N,)``
    bounds. Returns ``t`` ``(N,)`` (``inf`` on a miss) and ``index`` ``(N,)`` int64
    (``-1`` on a miss; the lowest index among spheres hit at the same ``t``).

    Few pairs go to brute force, few spheres to every pair, rays sharing an origin to
    :class:`AngularGrid` and everything else (and any block of rays the angular grid
    does not cover) to :class:`SphereGrid` (``grid``, built over exactly these spheres
    ahead, or here when first needed); rays are processed in blocks of
    :data:`RAYS_PER_BLOCK`.
    """
    ray_count, sphere_count = len(origins), len(centers)
    if ray_count * sphere_count <= BRUTE_FORCE_PAIRS:
        return nearest_hits_brute_force(origins, directions, centers, radii, t_min, t_max)
    spheres = _Spheres(centers, radii)
    best_t = np.full(ray_count, np.inf)
    best_index = np.full(ray_count, -1, dtype=np.int64)
    shared = _SharedOrigin(origins[0], spheres) if _shares_origin(origins, t_min) else None
    searches = []
    if sphere_count <= ALL_PAIRS_SPHERES:
        searches.append(lambda rays, spheres: _search_all_pairs(rays, spheres, shared))
    elif shared is not None:
        searches.append(AngularGrid(origins[0], directions, spheres, shared).search)
    for block in _blocks(ray_count, RAYS_PER_BLOCK):
        rays = _Rays(
            origins[block],
            directions[block],
            t_min[block],
            t_max[block],
            best_t[block],
            best_index[block],
        )
        if not any(search(rays, spheres) for search in searches):
            grid = grid or SphereGrid(centers, radii)
            grid.search(rays, spheres)
    return best_t, best_index


def _blocks(count: int, size: int):
    """Consecutive slices of ``range(count)`` of at most ``size`` elements."""
    return (slice(start, min(start + size, count)) for start in range(0, count, size))


def _shares_origin(origins, t_min) -> bool:
    """Whether every ray starts at the same point and only looks forward (``t_min >= 0``)."""
    return bool(np.all(origins == origins[0]) and np.all(t_min >= 0.0))


def _search_all_pairs(rays: _Rays, spheres: _Spheres, shared=None) -> bool:
    """Every ray of the block against every sphere (through the cull)."""
    count = len(spheres)
    for block in _blocks(len(rays), max(1, PAIRS_PER_BLOCK // count)):
        ray_ids = np.repeat(np.arange(block.start, block.stop), count)
        sphere_ids = np.tile(np.arange(count), block.stop - block.start)
        _resolve_pairs(rays, spheres, ray_ids, sphere_ids, shared)
    return True


# --- stage 2: cull, exact kernel, nearest per ray ---------------------------------------


class _SharedOrigin:
    """Per-sphere terms for rays that share the origin ``o``: the offsets ``f = o - C``
    (rounded, ``(3, M)``), the cull's bounds (see :func:`_cull_bounds`) and the exact
    kernel's ``c = |o - C|² - r²``."""

    def __init__(self, origin, spheres: _Spheres):
        self.origin = origin
        high, self.c = offset_and_c(origin, spheres.centers, spheres.radii)
        self.offset_axes = np.array(high)
        offset_squares = np.sum(self.offset_axes * self.offset_axes, axis=0)
        self.cull_bounds = _cull_bounds(offset_squares, spheres.radii_squared)

    def offset(self, sphere_ids):
        """The kernel's ``(f, c)`` of the spheres ``sphere_ids`` (see :func:`.kernel.pair_roots`)."""
        return [np.take(axis, sphere_ids) for axis in self.offset_axes], np.take(self.c, sphere_ids)


def _resolve_pairs(rays, spheres, ray_ids, sphere_ids, shared: _SharedOrigin | None = None):
    """Test candidate pairs and merge each ray's nearest hit into the block's best.

    The pairs (``ray_ids`` into the block, in any order) are culled conservatively in
    blocks (a culled pair cannot give the exact kernel a hit that beats the current
    best); the survivors go through the exact kernel in two rounds.
    """
    kept = [
        survivors
        for block in _blocks(len(ray_ids), PAIRS_PER_BLOCK)
        if (survivors := _cull(rays, spheres, ray_ids[block], sphere_ids[block], shared))
        is not None
    ]
    if kept:
        ray_ids, sphere_ids, lower = (np.concatenate(parts) for parts in zip(*kept, strict=True))
        if np.any(ray_ids[1:] < ray_ids[:-1]):
            order = np.argsort(ray_ids, kind="stable")
            ray_ids, sphere_ids, lower = ray_ids[order], sphere_ids[order], lower[order]
        _exact_in_rounds(rays, spheres, ray_ids, sphere_ids, lower, shared)


def _cull_bounds(ff, rr):
    """``|f|² - r² - CULL_MARGIN (|f|² + r²)``: the cull keeps a pair when ``b'² >= a`` times it
    (the textbook discriminant ``b'² - a(|f|² - r²)`` is at least ``-CULL_MARGIN a(|f|² + r²)``)."""
    return (ff - rr) - CULL_MARGIN * (ff + rr)


def _cull(rays, spheres, ray_ids, sphere_ids, shared):
    """The pairs whose ray may hit the sphere within ``[t_min, min(t_max, best)]``, or None.

    A pair survives when its line passes within the sphere up to :data:`CULL_MARGIN` and
    the interval ``t_centre ± r/|d|`` (where any hit must lie) meets the ray's interval,
    widened by :data:`T_SLACK`. Returns the surviving ``(ray_ids, sphere_ids)`` and a
    lower bound of each one's exact ``t``.
    """
    if shared is None:
        o, c = rays.origin_axes, spheres.center_axes
        fx, fy, fz = (np.take(o[k], ray_ids) - np.take(c[k], sphere_ids) for k in range(3))
        bound = _cull_bounds(
            fx * fx + fy * fy + fz * fz, np.take(spheres.radii_squared, sphere_ids)
        )
    else:
        fx, fy, fz = (np.take(shared.offset_axes[k], sphere_ids) for k in range(3))
        bound = np.take(shared.cull_bounds, sphere_ids)
    dx, dy, dz = (np.take(rays.direction_axes[k], ray_ids) for k in range(3))
    b = fx * dx + fy * dy + fz * dz
    a = np.take(rays.a, ray_ids)
    kept = np.flatnonzero(b * b >= a * bound)
    if not kept.size:
        return None
    ray_ids, sphere_ids, a = ray_ids[kept], sphere_ids[kept], a[kept]
    centre_t = -b[kept] / a
    half = np.sqrt(np.take(spheres.radii_squared, sphere_ids) / a)
    slack = T_SLACK * (np.abs(centre_t) + half)
    lower = centre_t - half - slack
    limit = np.minimum(np.take(rays.t_max, ray_ids), np.take(rays.best_t, ray_ids))
    in_range = (centre_t + half + slack >= np.take(rays.t_min, ray_ids)) & (lower <= limit)
    kept = np.flatnonzero(in_range)
    if not kept.size:
        return None
    return ray_ids[kept], sphere_ids[kept], lower[kept]


def _segment_starts(ray_ids):
    """Where each run of equal values starts in the non-decreasing ``ray_ids``."""
    return np.flatnonzero(np.concatenate(([True], ray_ids[1:] != ray_ids[:-1])))


def _exact_in_rounds(rays, spheres, ray_ids, sphere_ids, lower, shared):
    """The exact kernel on surviving pairs (grouped by ray), nearest candidates first.

    Round one takes each ray's pairs with the smallest lower bound; round two only the
    pairs whose lower bound does not exceed the nearest hit found so far (a pair with a
    larger bound cannot win, not even a tie).
    """
    starts = _segment_starts(ray_ids)
    if len(starts) == len(ray_ids):  # one candidate per ray: nothing to order
        _merge_exact(rays, spheres, ray_ids, sphere_ids, shared)
        return
    smallest = np.minimum.reduceat(lower, starts)
    first = lower == np.repeat(smallest, np.diff(np.append(starts, len(lower))))
    chosen = np.flatnonzero(first)
    _merge_exact(rays, spheres, ray_ids[chosen], sphere_ids[chosen], shared)
    rest = np.flatnonzero(~first & (lower <= np.take(rays.best_t, ray_ids)))
    if rest.size:
        _merge_exact(rays, spheres, ray_ids[rest], sphere_ids[rest], shared)


def _gather_rows(axes, ids):
    """The rows ``ids`` of the ``(N, 3)`` array whose per-axis ``(3, N)`` copy is ``axes``.

    Returned as the transpose of a ``(3, P)`` array: the exact kernel's per-axis sums run
    over contiguous memory this way, and its values (so its bits) are those of the rows.
    """
    return np.take(axes, ids, axis=1).T


def _merge_exact(rays, spheres, ray_ids, sphere_ids, shared):
    """Exact ``t`` of the pairs (grouped by ray), merged into the best hit of each ray."""
    t = pair_hit_t(
        _gather_rows(rays.origin_axes, ray_ids) if shared is None else shared.origin,
        _gather_rows(rays.direction_axes, ray_ids),
        _gather_rows(spheres.center_axes, sphere_ids),
        np.take(spheres.radii, sphere_ids),
        np.take(rays.t_min, ray_ids),
        np.take(rays.t_max, ray_ids),
        None if shared is None else shared.offset(sphere_ids),
    )
    starts = _segment_starts(ray_ids)
    nearest_t = np.minimum.reduceat(t, starts)
    tied = t == np.repeat(nearest_t, np.diff(np.append(starts, len(t))))
    nearest_index = np.minimum.reduceat(np.where(tied, sphere_ids, _NO_INDEX), starts)
    rays_hit = ray_ids[starts]
    current_t, current_index = rays.best_t[rays_hit], rays.best_index[rays_hit]
    better = (nearest_t < current_t) | (
        (nearest_t == current_t) & (nearest_t < np.inf) & (nearest_index < current_index)
    )
    rays.best_t[rays_hit[better]] = nearest_t[better]
    rays.best_index[rays_hit[better]] = nearest_index[better]


# --- stage 1a: a uniform grid walked with 3D-DDA -----------------------------------------


class SphereGrid:
    """A uniform grid over sphere bounding boxes; each cell lists the spheres meeting it.

    Built in a few vectorised passes: each sphere's box gives a box of cells, the
    (cell, sphere) references are sorted by cell, and ``starts`` delimits each cell's run
    in ``members``. Boxes are padded by far more than the rounding of the cell
    arithmetic (``1e-7`` of a cell), so every point of a sphere lies in a cell that lists
    it, and a cell that a ray only grazes within rounding error of an edge can be left
    out: the spheres meeting it near there are listed by the neighbours the ray does
    cross.

    Each reference also records on which of its cell's six sides the sphere's box goes
    on (``neighbours``: bit ``2k`` for the lower neighbour along axis ``k``, ``2k + 1``
    for the upper): a ray that steps into the cell from such a neighbour has tested that
    sphere already and skips it (mailboxing without a mailbox).
    """

    def __init__(self, centers, radii, cells_per_sphere: float | None = None):
        lower = np.min(centers - radii[:, np.newaxis], axis=0)
        upper = np.max(centers + radii[:, np.newaxis], axis=0)
        extent = upper - lower
        magnitude = float(np.max(np.abs(np.concatenate((lower, upper)))))
        cells = min((cells_per_sphere or CELLS_PER_SPHERE) * len(radii), MAX_CELLS)
        while True:
            side = (np.prod(extent) / cells) ** (1.0 / 3.0)
            shape = np.clip(np.ceil(extent / side), 1, 1 << 10).astype(np.int64)
            cell_size = extent / shape
            pad = 1e-7 * cell_size + 16.0 * _EPS * magnitude
            first = self.cell_of(centers - radii[:, np.newaxis] - pad, lower, cell_size, shape)
            last = self.cell_of(centers + radii[:, np.newaxis] + pad, lower, cell_size, shape)
            spans = last - first + 1
            per_sphere = np.prod(spans, axis=1)
            if per_sphere.sum() <= MAX_REFERENCES or cells <= len(radii) / 64:
                break
            cells /= 8.0
        self.lower, self.cell_size, self.shape = lower, cell_size, shape
        self.upper = lower + cell_size * shape
        self.strides = np.array([1, shape[0], shape[0] * shape[1]], dtype=np.int64)
        sphere = np.repeat(np.arange(len(radii), dtype=np.int64), per_sphere)
        local = np.arange(len(sphere)) - np.repeat(np.cumsum(per_sphere) - per_sphere, per_sphere)
        span_x, span_y = spans[sphere, 0], spans[sphere, 1]
        offset = np.stack(
            (local % span_x, (local // span_x) % span_y, local // (span_x * span_y)), axis=1
        )
        cell = (first[sphere] + offset) @ self.strides
        neighbours = np.zeros(len(sphere), dtype=np.int64)
        for k in range(3):
            neighbours |= (offset[:, k] > 0).astype(np.int64) << (2 * k)
            neighbours |= (offset[:, k] < spans[sphere, k] - 1).astype(np.int64) << (2 * k + 1)
        order = np.argsort(cell, kind="stable")
        self.members, self.neighbours = sphere[order], neighbours[order]
        counts = np.bincount(cell, minlength=int(np.prod(shape)))
        # Empty margins on both sides: linear indices up to one step past the box on
        # every axis land in them.
        self.margin = int(self.strides[2] + self.strides[1] + 1)
        self.padded_counts = np.pad(counts, self.margin)
        self.padded_occupied = self.padded_counts > 0
        self.padded_starts = np.pad(np.cumsum(counts) - counts, self.margin)

    @staticmethod
    def cell_of(points, lower, cell_size, shape):
        """Integer cell coordinates ``(P, 3)`` of points, clamped to the grid."""
        return np.clip(np.floor((points - lower) / cell_size), 0, shape - 1).astype(np.int64)

    def _entry(self, rays: _Rays):
        """Clip the rays to the grid box and ``[t_min, t_max]``: ``(ids, start, length)``."""
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = 1.0 / rays.directions
            near = (self.lower - rays.origins) * inverse
            far = (self.upper - rays.origins) * inverse
        # fmax/fmin skip the NaN of 0 · inf (a ray parallel to a slab, on its plane).
        start = np.maximum(np.fmax.reduce(np.fmin(near, far), axis=1), rays.t_min)
        end = np.minimum(np.fmin.reduce(np.fmax(near, far), axis=1), rays.t_max)
        inside = np.flatnonzero(start <= end)
        return inside, start[inside], (end - start)[inside]

    def search(self, rays: _Rays, spheres: _Spheres) -> bool:
        """Walk the block's rays through the grid, cell by cell, merging exact hits.

        Amanatides and Woo's traversal for all rays at once. Per ray: parameters
        measured from the entry point (so their rounding is that of the grid), the next
        boundary parameter per axis (infinity on an axis the ray does not move along)
        and its increment, and the linear cell index, offset into the padded counts,
        whose empty margins absorb the up to three steps a ray can take past the box
        through rounding. A ray is done once its nearest hit lies before its cell's exit, or
        its cell's exit is the end of its segment; done rays are compacted in batches.
        """
        ray_ids, start, length = self._entry(rays)
        if not ray_ids.size:
            return True
        d = rays.directions[ray_ids]
        entry = rays.origins[ray_ids] + start[:, np.newaxis] * d
        cell = self.cell_of(entry, self.lower, self.cell_size, self.shape)
        forward = d > 0.0
        moving = d != 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            t_next = np.where(
                moving, (self.lower + (cell + forward) * self.cell_size - entry) / d, np.inf
            )
            t_step = np.where(moving, self.cell_size / np.abs(d), np.inf)
        count = len(ray_ids)
        zeros = np.zeros(count)
        # Rows: start, length, next boundary parameter (3) and a spare, its increment (3)
        # and a zero. The rows 2-5 and 6-9 are each one contiguous (4, n) block, so a
        # ray's step is a gather at ``axis · n + column`` (axis 3, the spare and the
        # zero, for rays that are done: they stand still).
        reals = np.ascontiguousarray(np.vstack((start, length, t_next.T, zeros, t_step.T, zeros)))
        zeros = np.zeros(count, dtype=np.int64)
        # Rows: ray, linear cell, cell steps (3) and a zero, side entered through (3) and
        # a zero, last entered.
        integers = np.ascontiguousarray(
            np.vstack(
                (
                    ray_ids,
                    cell @ self.strides + self.margin,
                    (np.where(forward, 1, -1) * self.strides).T,
                    zeros,
                    (np.where(forward, 1, 2) << np.array([0, 2, 4])).T,
                    zeros,
                    zeros,
                )
            )
        )
        live = np.ones(count, dtype=bool)
        columns = np.arange(count)
        while True:
            start, length, tx, ty, tz = reals[:5]
            ray_ids, linear, entered = integers[0], integers[1], integers[10]
            occupied = np.flatnonzero(np.take(self.padded_occupied, linear) & live)
            if occupied.size:
                self._test_cells(
                    rays, spheres, ray_ids[occupied], linear[occupied], entered[occupied]
                )
            exit_t = np.minimum(np.minimum(tx, ty), tz)
            live &= (rays.best_t[ray_ids] > start + exit_t) & (exit_t < length)
            alive = np.count_nonzero(live)
            if alive < 0.75 * len(live):
                if not alive:
                    return True
                kept = np.flatnonzero(live)
                reals, integers = np.take(reals, kept, axis=1), np.take(integers, kept, axis=1)
                live = live[kept]
                start, length, tx, ty, tz = reals[:5]
                ray_ids, linear, entered = integers[0], integers[1], integers[10]
                exit_t = exit_t[kept]
                columns = np.arange(alive)
            # The axis whose boundary comes first (x before y before z on ties). The row
            # blocks are views as long as the arrays are C-contiguous (np.take keeps them so).
            axis = np.where(tx == exit_t, 0, np.where(ty == exit_t, 1, 2))
            chosen = np.where(live, axis, 3) * len(live) + columns
            linear += np.take(integers[2:6].reshape(-1), chosen)
            np.take(integers[6:10].reshape(-1), chosen, out=entered)
            boundaries = reals[2:6].reshape(-1)
            np.put(boundaries, chosen, np.take(boundaries, chosen) + np.take(reals[6:10], chosen))

    def _test_cells(self, rays, spheres, ray_ids, linear, entered):
        """Test rays against their cells' spheres, except those of the cell they came from."""
        counts = np.take(self.padded_counts, linear)
        base = np.take(self.padded_starts, linear) - (np.cumsum(counts) - counts)
        owner = np.repeat(np.arange(len(counts)), counts)
        slots = np.take(base, owner) + np.arange(len(owner))
        fresh = np.flatnonzero((np.take(self.neighbours, slots) & np.take(entered, owner)) == 0)
        if fresh.size:
            pair_rays = np.take(ray_ids, np.take(owner, fresh))
            _resolve_pairs(rays, spheres, pair_rays, np.take(self.members, np.take(slots, fresh)))


# --- stage 1b: rays sharing an origin, a grid in the angular domain ----------------------


def _frame(axis):
    """Two unit vectors completing the unit ``axis`` to a right-handed orthonormal frame."""
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    first = np.cross(axis, helper)
    first /= np.linalg.norm(first)
    return first, np.cross(axis, first)


def _silhouette_bounds(x, z, r):
    """Bounds of ``x/z`` over a disc of centre ``(x, z)`` and radius ``r < z`` (tangent lines).

    ``(x z ∓ r L) / (z² - r²)`` with ``L = sqrt(x² + z² - r²)`` (Mara and McGuire 2013).
    """
    tangent = r * np.sqrt(x * x + z * z - r * r)
    denominator = z * z - r * r
    return (x * z - tangent) / denominator, (x * z + tangent) / denominator


class AngularGrid:
    """Spheres binned by their image seen from a shared ray origin.

    Frame ``(e1, e2, w)`` around the mean ray direction ``w``: a direction ``d`` maps to
    ``(u, v) = (d·e1, d·e2) / d·w`` and a point ``X`` seen from the origin to
    ``(X·e1, X·e2) / X·w``, so a ray can only hit a sphere where its ``(u, v)`` lies in
    the sphere's image. A grid over the rays' ``(u, v)`` range (about
    :data:`RAYS_PER_ANGULAR_CELL` rays per cell) lists, per cell, the spheres wholly in
    front of the origin (``z > r``) whose padded image bounding box meets it; spheres
    wholly behind (``z < -r``) are never hit (``t >= 0``); the few that reach the
    origin's plane go with every ray. Cells are clamped to the grid on both sides, so
    rays and images outside its range still meet in the edge cells.

    The grid's range and ``w`` come from a sample of the directions; a block of rays
    with a direction more than ``arccos(MIN_COS_FROM_MEAN)`` from ``w`` is left to the
    spatial grid.
    """

    def __init__(self, origin, directions, spheres: _Spheres, shared: _SharedOrigin | None = None):
        sample = directions[:: max(1, len(directions) // (1 << 16))]
        mean = np.sum(sample / np.linalg.norm(sample, axis=1)[:, np.newaxis], axis=0)
        self.w = mean / max(float(np.linalg.norm(mean)), 1e-300)
        self.e1, self.e2 = _frame(self.w)
        self.shared = shared or _SharedOrigin(origin, spheres)
        depth = sample @ self.w
        usable = depth > 0.0
        u = (sample[usable] @ self.e1) / depth[usable]
        v = (sample[usable] @ self.e2) / depth[usable]
        self.u_low, self.v_low = (float(u.min()), float(v.min())) if u.size else (0.0, 0.0)
        u_range = max(float(u.max()) - self.u_low, 1e-12) if u.size else 1.0
        v_range = max(float(v.max()) - self.v_low, 1e-12) if v.size else 1.0
        cells = max(1, len(directions) // RAYS_PER_ANGULAR_CELL)
        self.columns = int(np.clip(np.round(np.sqrt(cells * u_range / v_range)), 1, 1 << 12))
        self.rows = int(np.clip(np.round(cells / self.columns), 1, 1 << 12))
        self.u_size, self.v_size = u_range / self.columns, v_range / self.rows
        self._bin_spheres(origin, spheres)

    def _column(self, u):
        return np.clip(np.floor((u - self.u_low) / self.u_size), 0, self.columns - 1).astype(
            np.int64
        )

    def _row(self, v):
        return np.clip(np.floor((v - self.v_low) / self.v_size), 0, self.rows - 1).astype(np.int64)

    def _bin_spheres(self, origin, spheres):
        relative = spheres.centers - origin
        x, y, z = relative @ self.e1, relative @ self.e2, relative @ self.w
        r = spheres.radii
        clear = 64.0 * _EPS * (np.abs(relative).sum(axis=1) + r)
        front = np.flatnonzero(z - r > clear)
        self.everywhere = np.flatnonzero((z - r <= clear) & (z + r >= -clear))
        u_bounds = _silhouette_bounds(x[front], z[front], r[front])
        v_bounds = _silhouette_bounds(y[front], z[front], r[front])
        u_pad = 1e-9 * (np.abs(u_bounds[0]) + np.abs(u_bounds[1])) + 1e-6 * self.u_size
        v_pad = 1e-9 * (np.abs(v_bounds[0]) + np.abs(v_bounds[1])) + 1e-6 * self.v_size
        first_column = self._column(u_bounds[0] - u_pad)
        last_column = self._column(u_bounds[1] + u_pad)
        first_row = self._row(v_bounds[0] - v_pad)
        last_row = self._row(v_bounds[1] + v_pad)
        width = last_column - first_column + 1
        per_sphere = width * (last_row - first_row + 1)
        owner = np.repeat(np.arange(len(front)), per_sphere)
        local = np.arange(len(owner)) - np.repeat(np.cumsum(per_sphere) - per_sphere, per_sphere)
        cell = (first_column[owner] + local % width[owner]) + self.columns * (
            first_row[owner] + local // width[owner]
        )
        order = np.argsort(cell, kind="stable")
        self.members = front[owner[order]]
        self.counts = np.bincount(cell, minlength=self.columns * self.rows)
        self.starts = np.concatenate(([0], np.cumsum(self.counts)))

    def search(self, rays: _Rays, spheres: _Spheres) -> bool:
        """Test the block's rays against the spheres of their cells; False if not covered."""
        dx, dy, dz = rays.direction_axes
        depth = dx * self.w[0] + dy * self.w[1] + dz * self.w[2]
        if np.any(depth * depth < MIN_COS_FROM_MEAN**2 * rays.a) or np.any(depth <= 0.0):
            return False
        u = (dx * self.e1[0] + dy * self.e1[1] + dz * self.e1[2]) / depth
        v = (dx * self.e2[0] + dy * self.e2[1] + dz * self.e2[2]) / depth
        cell = self._column(u) + self.columns * self._row(v)
        per_ray = self.counts[cell]
        occupied = np.flatnonzero(per_ray)
        if occupied.size:
            per_ray = per_ray[occupied]
            base = self.starts[cell[occupied]] - (np.cumsum(per_ray) - per_ray)
            slots = np.repeat(base, per_ray) + np.arange(int(per_ray.sum()))
            ray_ids = np.repeat(occupied, per_ray)
            _resolve_pairs(rays, spheres, ray_ids, self.members[slots], self.shared)
        if self.everywhere.size:
            count = len(self.everywhere)
            ray_ids = np.repeat(np.arange(len(rays)), count)
            sphere_ids = np.tile(self.everywhere, len(rays))
            _resolve_pairs(rays, spheres, ray_ids, sphere_ids, self.shared)
        return True
