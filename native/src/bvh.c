/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh.c: a 4-wide BVH over spheres, built top-down with SAH splits (binned, or an exact
 * sweep for small ranges; each node takes the two-level split of its range into up to
 * four clusters), traversed front to back.
 *
 * Exactness: a node is entered when the ray's slab interval with a child box meets
 * [t_min, min(t_max, best t)]; leaves run the exact pair arithmetic of sphere_pair.h on
 * their spheres and merge with the tie rule of the brute force (lower index on equal
 * t). The boxes are padded (CG_BOX_PAD relative to the sphere's coordinates) and
 * rounded outward to float32, and the ray's origin is widened by the same relative pad
 * on the near and far planes, so the rounding of the slab test and of the exact kernel
 * (a few ulps of |o| + |C| + r) can never move a reported hit out of a box.
 */
#include "bvh.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh8.h"
#include "slab.h"
#include "isa.h"
#include "parallel.h"
#include "ray_order.h"
#include "sphere_pair.h"

#define CG_INLINE inline __attribute__((always_inline))
#define CG_BINS 16
/* Ranges of at most this many spheres are split by a sweep over every boundary of their
 * centres in order, not by bins. */
#define CG_SWEEP_MAX 16
/* Below this depth of the build, SAH splits; deeper, object medians halve every range
 * at each level, so no tree is deeper than CG_SAH_DEPTH + 29 < CG_DEPTH_MAX. */
#define CG_SAH_DEPTH 48

/* --- build --------------------------------------------------------------------------- */

/* Ranges of more than this many spheres are binned on every thread (blocks of
 * CG_BIN_BLOCK); ranges of at most CG_TASK_SPHERES below a larger one are subtrees built
 * on their own, one per thread at a time. Both are fixed, so the tree never depends on
 * the thread count: binning gives the same bins in any order (minima, maxima, counts),
 * and each subtree is the one the recursion would make, joined in a fixed order. */
#define CG_TASK_SPHERES (1 << 16)
#define CG_BIN_BLOCK (1 << 14)
/* Trees of at most CG_TASK_SPHERES spheres split every range down to single spheres
 * (the 8-wide collapse and the 4-wide merge make leaves of the small parts) on the best
 * of the three axes, binned or swept; trees of at most CG_FINE_SPHERES do the same but
 * try the other axes only in the sweep (on 100,000 spheres 95 % of the finest tree's
 * fewer sphere tests, for half its extra build time); larger trees (a million builds
 * in about 0.4 s of the 0.5 s allowed) split down to 4, along the widest axis. */
#define CG_FINE_SPHERES (1 << 17)

typedef struct {
    double lo[3], hi[3];
} box3;

/* A sphere as the build moves it: centre, padded radius (its box is the centre plus
 * and minus it), original index; 40 bytes. The build permutes these in place (so every
 * pass reads memory in order). */
typedef struct {
    double center[3], reach;
    uint32_t id;
} prim;

/* What a range of prims spans: the union of their boxes and the box of their centres. */
typedef struct {
    box3 box, centers;
} bounds;

/* A subtree built on its own: the prims [begin, end) at `depth` with their bounds, the
 * slot of the top tree's node that points to it, and the nodes it made. */
typedef struct {
    int64_t begin, end, parent;
    int32_t depth, slot;
    bounds extent;
    cg_node *nodes;
    int64_t node_count;
    int32_t max_depth;
    int failed, buffer; /* buffer: where its prims are (0 prims, 1 scratch) */
} subtree;

typedef struct {
    /* prims: where the leaves' prims end up; scratch: as many more. A partition writes a
     * range from one to the other (no copy back), so a range's prims are in one or the
     * other (its buffer); a leaf's are copied to prims if they are in scratch. */
    prim *prims, *scratch;
    cg_node *nodes;
    int64_t node_count, node_capacity;
    int32_t depth, threads;
    int failed;
    /* how finely the tree is split (see CG_FINE_SPHERES): ranges of at most leaf_target
     * spheres become leaves; the sweep and the bins try every axis or the widest only */
    int leaf_target, swept_axes, binned_axes;
    /* the top tree's subtrees (NULL inside a subtree, and for small builds) */
    subtree *subtrees;
    int64_t subtree_count, subtree_capacity;
} builder;

static CG_INLINE prim *buffer_of(const builder *b, int buffer) {
    return buffer ? b->scratch : b->prims;
}

static CG_INLINE double min2(double a, double b) { return b < a ? b : a; }
static CG_INLINE double max2(double a, double b) { return b > a ? b : a; }

static void box_empty(box3 *box) {
    for (int k = 0; k < 3; ++k) {
        box->lo[k] = INFINITY;
        box->hi[k] = -INFINITY;
    }
}

static CG_INLINE void box_add(box3 *box, const box3 *other) {
    for (int k = 0; k < 3; ++k) {
        box->lo[k] = min2(box->lo[k], other->lo[k]);
        box->hi[k] = max2(box->hi[k], other->hi[k]);
    }
}

static void bounds_empty(bounds *b) {
    box_empty(&b->box);
    box_empty(&b->centers);
}

static CG_INLINE void bounds_add_prim(bounds *b, const prim *p) {
    for (int k = 0; k < 3; ++k) {
        double c = p->center[k];
        b->box.lo[k] = min2(b->box.lo[k], c - p->reach);
        b->box.hi[k] = max2(b->box.hi[k], c + p->reach);
        b->centers.lo[k] = min2(b->centers.lo[k], c);
        b->centers.hi[k] = max2(b->centers.hi[k], c);
    }
}

static CG_INLINE void bounds_add(bounds *b, const bounds *other) {
    box_add(&b->box, &other->box);
    box_add(&b->centers, &other->centers);
}

/* The bounds of the prims [begin, end). */
static void range_bounds(const prim *prims, int64_t begin, int64_t end, bounds *out) {
    bounds_empty(out);
    for (int64_t i = begin; i < end; ++i) bounds_add_prim(out, &prims[i]);
}

static void swap_prims(prim *a, prim *b) {
    prim swap = *a;
    *a = *b;
    *b = swap;
}

/* Object median along the widest centroid axis (deep ranges only; rare). */
static int64_t median_split(prim *prims, int64_t begin, int64_t end, int axis) {
    int64_t mid = begin + (end - begin) / 2;
    /* selection by repeated partition around a pivot (Hoare's quickselect) */
    int64_t lo = begin, hi = end - 1;
    while (lo < hi) {
        double pivot = prims[lo + (hi - lo) / 2].center[axis];
        int64_t i = lo, j = hi;
        while (i <= j) {
            while (prims[i].center[axis] < pivot) ++i;
            while (prims[j].center[axis] > pivot) --j;
            if (i <= j) {
                swap_prims(&prims[i], &prims[j]);
                ++i;
                --j;
            }
        }
        if (mid <= j) hi = j;
        else if (mid >= i) lo = i;
        else break;
    }
    return mid;
}

/* The bins of a split, on each axis binned: per bin the count of the prims whose centre
 * falls in it along that axis (bin = (centre - low) * scale, clamped to the last) and
 * what they span, packed as 12 maxima (CG_PACKED: the box's -lo and hi, the centres'
 * -lo and hi), so that adding a prim is 12 maxima in a row (SIMD). */
#define CG_PACKED 12
typedef struct {
    double span[CG_BINS][CG_PACKED];
    int64_t count[CG_BINS];
} axis_bins;

typedef struct {
    axis_bins axis[3];
} bins;

/* The axes binned (bit k: axis k), their lows and scales. */
typedef struct {
    unsigned mask;
    double low[3], scale[3];
} binning_axes;

typedef struct {
    const prim *prims;
    int64_t begin;
    const binning_axes *axes;
    bins *blocks; /* one set per block of CG_BIN_BLOCK prims */
} binning;

static CG_INLINE int bin_of(const prim *p, int axis, double low, double scale) {
    int bin = (int)((p->center[axis] - low) * scale);
    return bin < CG_BINS ? bin : CG_BINS - 1;
}

static void bins_empty(bins *out, const binning_axes *axes) {
    for (int a = 0; a < 3; ++a)
        for (int i = 0; i < CG_BINS && (axes->mask >> a & 1); ++i) {
            for (int k = 0; k < CG_PACKED; ++k) out->axis[a].span[i][k] = -INFINITY;
            out->axis[a].count[i] = 0;
        }
}

static CG_INLINE void span_add(double *span, const double *other) {
    for (int k = 0; k < CG_PACKED; ++k) span[k] = max2(span[k], other[k]);
}

/* bin_prims for the axes `mask` (a constant where it is inlined: one loop per mask) */
static CG_INLINE void bin_prims_on(const prim *prims, int64_t begin, int64_t end,
                                   const binning_axes *axes, unsigned mask, bins *out) {
    for (int64_t i = begin; i < end; ++i) {
        const prim *p = &prims[i];
        double packed[CG_PACKED];
        for (int k = 0; k < 3; ++k) {
            packed[k] = p->reach - p->center[k]; /* -(centre - reach), exactly */
            packed[k + 3] = p->center[k] + p->reach;
            packed[k + 6] = -p->center[k];
            packed[k + 9] = p->center[k];
        }
        for (int a = 0; a < 3; ++a) {
            if (!(mask >> a & 1)) continue;
            int bin = bin_of(p, a, axes->low[a], axes->scale[a]);
            out->axis[a].count[bin] += 1;
            span_add(out->axis[a].span[bin], packed);
        }
    }
}

static void bin_prims(const prim *prims, int64_t begin, int64_t end, const binning_axes *axes,
                      bins *out) {
    bins_empty(out, axes);
    switch (axes->mask) {
    case 1: bin_prims_on(prims, begin, end, axes, 1, out); break;
    case 2: bin_prims_on(prims, begin, end, axes, 2, out); break;
    case 4: bin_prims_on(prims, begin, end, axes, 4, out); break;
    case 7: bin_prims_on(prims, begin, end, axes, 7, out); break;
    default: bin_prims_on(prims, begin, end, axes, axes->mask, out); break;
    }
}

static void bin_block(void *context, int64_t begin, int64_t end) {
    binning *work = context;
    bin_prims(work->prims, work->begin + begin, work->begin + end, work->axes,
              &work->blocks[begin / CG_BIN_BLOCK]);
}

/* The bins of [begin, end) on `axes`: on every thread for large ranges (the same bins,
 * merged in block order; the blocks' bins are returned, for the partition, to be
 * freed), else in one pass (NULL returned). */
static bins *bin_range(const builder *b, const prim *prims, int64_t begin, int64_t end,
                       const binning_axes *axes, bins *out) {
    int64_t count = end - begin, blocks = (count + CG_BIN_BLOCK - 1) / CG_BIN_BLOCK;
    binning work = {prims, begin, axes, NULL};
    if (b->threads != 1 && count > CG_TASK_SPHERES)
        work.blocks = malloc(sizeof(bins) * (size_t)blocks);
    if (!work.blocks) { /* one thread (or no memory for the blocks: the same bins) */
        bin_prims(prims, begin, end, axes, out);
        return NULL;
    }
    cg_parallel_for(count, CG_BIN_BLOCK, b->threads, bin_block, &work);
    *out = work.blocks[0];
    for (int64_t k = 1; k < blocks; ++k)
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < CG_BINS && (axes->mask >> a & 1); ++i) {
                out->axis[a].count[i] += work.blocks[k].axis[a].count[i];
                span_add(out->axis[a].span[i], work.blocks[k].axis[a].span[i]);
            }
    return work.blocks;
}

/* The bounds of a packed span. */
static void span_bounds(const double *span, bounds *out) {
    for (int k = 0; k < 3; ++k) {
        out->box.lo[k] = -span[k];
        out->box.hi[k] = span[k + 3];
        out->centers.lo[k] = -span[k + 6];
        out->centers.hi[k] = span[k + 9];
    }
}

/* The partition of a split: prims whose bin is at most `best` go left, in order from
 * the range's start, the others from its end backward, into the other buffer without a
 * branch per prim. Large ranges go in blocks on every thread: a
 * block knows from its bins where its prims go, so the order is the one-pass order. */
typedef struct {
    const prim *prims; /* the range's first prim */
    prim *out;         /* its place in the other buffer */
    int64_t count;
    int axis, best;
    double low, scale;
    int64_t *lefts_before; /* per block: prims of the earlier blocks that go left (NULL:
                            * one pass) */
} partition;

/* Partition the range's prims [begin, end), the first going to `low` (and the first
 * that goes right to count - 1 - (begin - low)); returns the next left position. */
static int64_t partition_prims(const partition *work, int64_t begin, int64_t end, int64_t low) {
    int64_t high = work->count - 1 - (begin - low);
    for (int64_t k = begin; k < end; ++k) {
        int64_t goes_left = bin_of(&work->prims[k], work->axis, work->low, work->scale) <= work->best;
        int64_t at = goes_left ? low : high;
        work->out[at] = work->prims[k];
        low += goes_left;
        high -= 1 - goes_left;
    }
    return low;
}

static void partition_block(void *context, int64_t begin, int64_t end) {
    const partition *work = context;
    partition_prims(work, begin, end, work->lefts_before[begin / CG_BIN_BLOCK]);
}

/* Partition [begin, end) of buffer `from` into the other around bin `best` (blocks:
 * bin_range's, or NULL); returns the first index of the right part. */
static int64_t partition_range(const builder *b, int from, int64_t begin, int64_t end,
                               int axis, double low, double scale, int best,
                               const bins *blocks) {
    int64_t count = end - begin, block_count = (count + CG_BIN_BLOCK - 1) / CG_BIN_BLOCK;
    partition work = {&buffer_of(b, from)[begin], &buffer_of(b, !from)[begin], count, axis,
                      best, low, scale, NULL};
    if (blocks) work.lefts_before = malloc(sizeof(int64_t) * (size_t)block_count);
    if (!work.lefts_before) /* one pass (or no memory for the counts: the same order) */
        return begin + partition_prims(&work, 0, count, 0);
    int64_t lefts = 0;
    for (int64_t k = 0; k < block_count; ++k) {
        work.lefts_before[k] = lefts;
        for (int i = 0; i <= best; ++i) lefts += blocks[k].axis[axis].count[i];
    }
    cg_parallel_for(count, CG_BIN_BLOCK, b->threads, partition_block, &work);
    free(work.lefts_before);
    return begin + lefts;
}

/* The SAH cost of a split: each part's box surface times its prims. */
static double split_cost(double left_area, int64_t left, double right_area, int64_t right) {
    return left_area * (double)left + right_area * (double)right;
}

/* Half the surface of a packed span's box (0 if empty). */
static double span_area(const double *span) {
    double x = span[3] + span[0], y = span[4] + span[1], z = span[5] + span[2];
    if (!(x >= 0.0)) return 0.0; /* empty */
    return x * y + y * z + z * x;
}

/* The best boundary of one axis's bins (-1: none) and its cost in *cost_out. */
static int best_bin(const axis_bins *binned, double *cost_out) {
    double right_area[CG_BINS], acc[CG_PACKED];
    int64_t right_count[CG_BINS];
    for (int k = 0; k < CG_PACKED; ++k) acc[k] = -INFINITY;
    int64_t count = 0;
    for (int i = CG_BINS - 1; i > 0; --i) {
        span_add(acc, binned->span[i]);
        count += binned->count[i];
        right_area[i] = span_area(acc);
        right_count[i] = count;
    }
    for (int k = 0; k < CG_PACKED; ++k) acc[k] = -INFINITY;
    count = 0;
    *cost_out = INFINITY;
    int best = -1;
    for (int i = 0; i < CG_BINS - 1; ++i) {
        span_add(acc, binned->span[i]);
        count += binned->count[i];
        if (count == 0 || right_count[i + 1] == 0) continue;
        double cost = split_cost(span_area(acc), count, right_area[i + 1], right_count[i + 1]);
        if (cost < *cost_out) {
            *cost_out = cost;
            best = i;
        }
    }
    return best;
}

/* The order of the prims p[0..n) by their centres along axis, into order[0..n): an
 * insertion sort of indices (n is small), stable. */
static void sort_order(const prim *p, int n, int axis, uint8_t *order) {
    for (int i = 0; i < n; ++i) {
        uint8_t x = (uint8_t)i;
        double key = p[i].center[axis];
        int j = i;
        for (; j > 0 && p[order[j - 1]].center[axis] > key; --j) order[j] = order[j - 1];
        order[j] = x;
    }
}

/* The best boundary of the prims p[0..n) (2 <= n <= CG_SWEEP_MAX, their boxes packed as
 * spans) taken in `order`: the size of the left part, its cost in *cost_out. */
static int sweep_best(double (*spans)[6], const uint8_t *order, int n, double *cost_out) {
    double right_area[CG_SWEEP_MAX], acc[6];
    for (int k = 0; k < 6; ++k) acc[k] = -INFINITY;
    for (int i = n - 1; i > 0; --i) {
        for (int k = 0; k < 6; ++k) acc[k] = max2(acc[k], spans[order[i]][k]);
        right_area[i] = span_area(acc);
    }
    for (int k = 0; k < 6; ++k) acc[k] = -INFINITY;
    *cost_out = INFINITY;
    int best = 1;
    for (int i = 1; i < n; ++i) {
        for (int k = 0; k < 6; ++k) acc[k] = max2(acc[k], spans[order[i - 1]][k]);
        double cost = split_cost(span_area(acc), i, right_area[i], n - i);
        if (cost < *cost_out) {
            *cost_out = cost;
            best = i;
        }
    }
    return best;
}

/* A small range split at the best boundary of its centres sorted along `axis` (or along
 * the best of every axis): the exact SAH split, for less work than binning. The order
 * is found on indices, the prims moved once. Returns the first index of the right part. */
static int64_t sweep_split(const builder *b, prim *prims, int64_t begin, int64_t end,
                           int axis) {
    prim *p = &prims[begin];
    int n = (int)(end - begin);
    if (n == 2) return begin + 1; /* in either order: the same two parts */
    double spans[CG_SWEEP_MAX][6]; /* the boxes' -lo and hi, as the bins pack them */
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            spans[i][k] = p[i].reach - p[i].center[k];
            spans[i][k + 3] = p[i].center[k] + p[i].reach;
        }
    uint8_t order[CG_SWEEP_MAX], best_order[CG_SWEEP_MAX];
    sort_order(p, n, axis, best_order);
    double best_cost;
    int best = sweep_best(spans, best_order, n, &best_cost);
    for (int other = 0; other < 3 && b->swept_axes; ++other) {
        if (other == axis) continue;
        sort_order(p, n, other, order);
        double cost;
        int at = sweep_best(spans, order, n, &cost);
        if (cost < best_cost) {
            best_cost = cost;
            best = at;
            memcpy(best_order, order, sizeof order);
        }
    }
    prim sorted[CG_SWEEP_MAX];
    for (int i = 0; i < n; ++i) sorted[i] = p[best_order[i]];
    memcpy(p, sorted, sizeof(prim) * (size_t)n);
    return begin + best;
}

/* Split [begin, end) of buffer *buffer (its bounds in *whole) in two by SAH over sphere
 * centres (binned, or swept for small ranges); returns the first index of the right
 * part, the parts' bounds, and in *buffer the parts' buffer (a partition moves them to
 * the other one). */
static int64_t split_range(builder *b, int *buffer, int64_t begin, int64_t end, int32_t depth,
                           const bounds *whole, bounds *left, bounds *right) {
    prim *prims = buffer_of(b, *buffer);
    const double *cmin = whole->centers.lo, *cmax = whole->centers.hi;
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (cmax[k] - cmin[k] > cmax[axis] - cmin[axis]) axis = k;
    double extent = cmax[axis] - cmin[axis];
    int64_t mid = -1;
    if (!(extent > 0.0) || !isfinite(extent)) mid = begin + (end - begin) / 2;
    else if (depth >= CG_SAH_DEPTH) mid = median_split(prims, begin, end, axis);
    else if (end - begin <= CG_SWEEP_MAX) mid = sweep_split(b, prims, begin, end, axis);
    if (mid >= 0) {
        range_bounds(prims, begin, mid, left);
        range_bounds(prims, mid, end, right);
        return mid;
    }
    /* the widest axis, or every axis with an extent (fine trees), in one pass */
    binning_axes axes = {0, {0}, {0}};
    for (int k = 0; k < 3; ++k) {
        double axis_extent = cmax[k] - cmin[k];
        if (k != axis && (!b->binned_axes || !(axis_extent > 0.0) || !isfinite(axis_extent)))
            continue;
        axes.mask |= 1u << k;
        axes.low[k] = cmin[k];
        axes.scale[k] = CG_BINS / axis_extent * (1.0 - 1e-9);
    }
    bins binned;
    bins *blocks = bin_range(b, prims, begin, end, &axes, &binned);
    double best_cost;
    int best = best_bin(&binned.axis[axis], &best_cost);
    for (int other = 0; other < 3; ++other) { /* the other axes' bins */
        double cost;
        if (other == axis || !(axes.mask >> other & 1)) continue;
        int at = best_bin(&binned.axis[other], &cost);
        if (at >= 0 && cost < best_cost) {
            best = at;
            best_cost = cost;
            axis = other;
        }
    }
    if (best < 0) {
        free(blocks);
        mid = median_split(prims, begin, end, axis);
        range_bounds(prims, begin, mid, left);
        range_bounds(prims, mid, end, right);
        return mid;
    }
    int64_t i = partition_range(b, *buffer, begin, end, axis, axes.low[axis], axes.scale[axis],
                                best, blocks);
    *buffer = !*buffer;
    free(blocks);
    double left_span[CG_PACKED], right_span[CG_PACKED];
    for (int k = 0; k < CG_PACKED; ++k) left_span[k] = right_span[k] = -INFINITY;
    for (int k = 0; k < CG_BINS; ++k)
        span_add(k <= best ? left_span : right_span, binned.axis[axis].span[k]);
    span_bounds(left_span, left);
    span_bounds(right_span, right);
    return i;
}

static int64_t new_node(builder *b) {
    if (b->node_count == b->node_capacity) {
        int64_t capacity = b->node_capacity ? 2 * b->node_capacity : 64;
        cg_node *nodes = realloc(b->nodes, sizeof(cg_node) * (size_t)capacity);
        if (!nodes) {
            b->failed = 1;
            return -1;
        }
        b->nodes = nodes;
        b->node_capacity = capacity;
    }
    memset(&b->nodes[b->node_count], 0, sizeof(cg_node)); /* no stray bytes */
    return b->node_count++;
}

/* Record the prims [begin, end) as a subtree that node `parent`'s `slot` points to. */
static int add_subtree(builder *b, int buffer, int64_t begin, int64_t end, int32_t depth,
                       const bounds *extent, int64_t parent, int slot) {
    if (b->subtree_count == b->subtree_capacity) {
        int64_t capacity = b->subtree_capacity ? 2 * b->subtree_capacity : 64;
        subtree *subtrees = realloc(b->subtrees, sizeof(subtree) * (size_t)capacity);
        if (!subtrees) return -1;
        b->subtrees = subtrees;
        b->subtree_capacity = capacity;
    }
    subtree *s = &b->subtrees[b->subtree_count++];
    memset(s, 0, sizeof *s);
    s->begin = begin;
    s->end = end;
    s->depth = depth;
    s->buffer = buffer;
    s->extent = *extent;
    s->parent = parent;
    s->slot = slot;
    return 0;
}

static void set_child_box(cg_node *node, int slot, const box3 *box) {
    for (int k = 0; k < 3; ++k) {
        node->box[k][slot] = round_down(box->lo[k]);
        node->box[k + 3][slot] = round_up(box->hi[k]);
    }
}

/* The node of the prims [begin, end) of buffer `buffer`, and its children. */
static int64_t build_node(builder *b, int buffer, int64_t begin, int64_t end, int32_t depth,
                          const bounds *whole) {
    if (depth + 1 > b->depth) b->depth = depth + 1;
    int64_t leaf_target = b->leaf_target;
    int64_t starts[CG_BVH_WIDTH + 1] = {begin, end};
    bounds parts[CG_BVH_WIDTH] = {*whole};
    /* rank[i]: when the boundary starts[i] was made (0 first), for the 8-wide collapse */
    uint8_t rank[CG_BVH_WIDTH + 1] = {0};
    int buffers[CG_BVH_WIDTH] = {buffer};
    int clusters = 1;
    while (clusters < CG_BVH_WIDTH) {
        int widest = -1;
        for (int i = 0; i < clusters; ++i) {
            int64_t size = starts[i + 1] - starts[i];
            if (size > leaf_target && (widest < 0 || size > starts[widest + 1] - starts[widest]))
                widest = i;
        }
        if (widest < 0) break;
        bounds left, right;
        int part_buffer = buffers[widest];
        int64_t mid = split_range(b, &part_buffer, starts[widest], starts[widest + 1], depth,
                                  &parts[widest], &left, &right);
        memmove(&starts[widest + 2], &starts[widest + 1], sizeof(int64_t) * (size_t)(clusters - widest));
        memmove(&rank[widest + 2], &rank[widest + 1], (size_t)(clusters - widest));
        memmove(&parts[widest + 2], &parts[widest + 1], sizeof(bounds) * (size_t)(clusters - widest - 1));
        memmove(&buffers[widest + 2], &buffers[widest + 1], sizeof(int) * (size_t)(clusters - widest - 1));
        starts[widest + 1] = mid;
        rank[widest + 1] = (uint8_t)(clusters - 1);
        parts[widest] = left;
        parts[widest + 1] = right;
        buffers[widest] = buffers[widest + 1] = part_buffer;
        ++clusters;
    }
    int64_t index = new_node(b);
    if (index < 0) return -1;
    for (int slot = 0; slot < CG_BVH_WIDTH; ++slot) {
        b->nodes[index].child[slot] = CG_EMPTY;
        if (slot) b->nodes[index].split_rank[slot - 1] = slot < clusters ? rank[slot] : 0;
        for (int k = 0; k < 3; ++k) {
            b->nodes[index].box[k][slot] = INFINITY;
            b->nodes[index].box[k + 3][slot] = -INFINITY;
        }
    }
    for (int slot = 0; slot < clusters; ++slot) {
        int64_t first = starts[slot], last = starts[slot + 1];
        uint32_t child = 0; /* a subtree's slot is set when the subtrees are joined */
        if (last - first <= CG_LEAF_MAX && (last - first <= leaf_target || clusters == 1)) {
            child = CG_LEAF | (uint32_t)(first << 3) | (uint32_t)(last - first - 1);
            if (buffers[slot])
                memcpy(&b->prims[first], &b->scratch[first], sizeof(prim) * (size_t)(last - first));
        } else if (b->subtrees && last - first <= CG_TASK_SPHERES) {
            if (add_subtree(b, buffers[slot], first, last, depth + 1, &parts[slot], index, slot) < 0)
                return -1;
        } else {
            int64_t inner = build_node(b, buffers[slot], first, last, depth + 1, &parts[slot]);
            if (inner < 0) return -1;
            child = (uint32_t)inner;
        }
        set_child_box(&b->nodes[index], slot, &parts[slot].box);
        b->nodes[index].child[slot] = child;
        b->nodes[index].used |= 1u << slot;
    }
    return index;
}

typedef struct {
    const builder *top; /* the top tree's builder: arrays and choices */
    subtree *subtrees;
    const int64_t *order; /* the subtrees, largest first */
} subtree_work;

static void build_subtrees(void *context, int64_t begin, int64_t end) {
    subtree_work *work = context;
    for (int64_t k = begin; k < end; ++k) {
        subtree *s = &work->subtrees[work->order[k]];
        builder b = {.prims = work->top->prims, .scratch = work->top->scratch, .threads = 1,
                     .leaf_target = work->top->leaf_target,
                     .swept_axes = work->top->swept_axes,
                     .binned_axes = work->top->binned_axes};
        s->failed = build_node(&b, s->buffer, s->begin, s->end, s->depth, &s->extent) < 0 || b.failed;
        s->nodes = b.nodes;
        s->node_count = b.node_count;
        s->max_depth = b.depth;
    }
}

/* Whether subtree x goes before subtree y in the building order: larger first, then in
 * the order recorded (the order only balances the threads' load). */
static int builds_before(const subtree *subtrees, int64_t x, int64_t y) {
    int64_t size_x = subtrees[x].end - subtrees[x].begin, size_y = subtrees[y].end - subtrees[y].begin;
    return size_x != size_y ? size_x > size_y : x < y;
}

/* Build the top tree's subtrees (on b->threads, largest first) and append their nodes
 * to the top tree's, in the order they were recorded: returns 0, or -1 out of memory. */
static int join_subtrees(builder *b) {
    int64_t n = b->subtree_count, total = b->node_count;
    int64_t *order = malloc(sizeof(int64_t) * (size_t)(n ? n : 1));
    if (!order) return -1;
    for (int64_t k = 0; k < n; ++k) order[k] = k;
    for (int64_t k = 1; k < n; ++k) /* insertion sort: a few hundred subtrees at most */
        for (int64_t j = k; j > 0 && builds_before(b->subtrees, order[j], order[j - 1]); --j) {
            int64_t swap = order[j];
            order[j] = order[j - 1];
            order[j - 1] = swap;
        }
    subtree_work work = {b, b->subtrees, order};
    cg_parallel_for(n, 1, b->threads, build_subtrees, &work);
    free(order);
    int failed = 0;
    for (int64_t k = 0; k < n; ++k) {
        failed |= b->subtrees[k].failed;
        total += b->subtrees[k].node_count;
        if (b->subtrees[k].max_depth > b->depth) b->depth = b->subtrees[k].max_depth;
    }
    cg_node *nodes = failed ? NULL : realloc(b->nodes, sizeof(cg_node) * (size_t)total);
    if (nodes) {
        b->nodes = nodes;
        b->node_capacity = total;
        for (int64_t k = 0; k < n; ++k) {
            const subtree *s = &b->subtrees[k];
            int64_t base = b->node_count;
            b->nodes[s->parent].child[s->slot] = (uint32_t)base;
            for (int64_t i = 0; i < s->node_count; ++i) {
                cg_node *node = &b->nodes[base + i];
                *node = s->nodes[i];
                for (int c = 0; c < CG_BVH_WIDTH; ++c)
                    if (!(node->child[c] & CG_LEAF)) node->child[c] += (uint32_t)base;
            }
            b->node_count += s->node_count;
        }
    }
    for (int64_t k = 0; k < n; ++k) free(b->subtrees[k].nodes);
    return nodes ? 0 : -1;
}

/* Spheres under child slot `child` (a leaf, or inner node), counted up to `limit` (the
 * count stops growing past it); the first of them (BVH order) in *first. */
static int64_t spheres_below(const cg_node *nodes, uint32_t child, int64_t limit,
                             int64_t *first) {
    if (child & CG_LEAF) {
        *first = (child & ~CG_LEAF) >> 3;
        return (child & 7) + 1;
    }
    const cg_node *node = &nodes[child];
    int64_t count = 0, start = 0;
    for (int c = 0; c < CG_BVH_WIDTH && count <= limit; ++c) {
        if (!(node->used >> c & 1)) continue;
        int64_t begin;
        count += spheres_below(nodes, node->child[c], limit - count, &begin);
        if (c == 0) start = begin;
    }
    *first = start;
    return count;
}

/* The 4-wide tree with every inner child of at most CG_LEAF_MAX spheres made one leaf
 * of them (the spheres under a child are consecutive), the nodes kept in their order
 * (parents come before their children). The build splits down to CG_LEAF_TARGET and the
 * 8-wide collapse follows those splits (so it runs first); but as a 4-wide node of two
 * or three small leaves such a child costs a visit and 128 bytes more than one leaf of
 * up to eight. 100,000 random spheres: 18,089 nodes become 7,563 (23.2 bytes a sphere
 * become 9.7); baseline incoherent rays 11 % faster there (3 % on 1,000), point queries
 * 6-12 % faster, camera packets 5 % faster on a million points and 3-4 % slower on
 * 1,000 spheres (bench/README.md). Returns the new node count. */
static int64_t merge_small_children(cg_node *nodes, int64_t count) {
    /* kept[i]: node i's new index, or -1 once no kept node points to it */
    int64_t *kept = malloc(sizeof(int64_t) * (size_t)count);
    if (!kept) return count; /* the tree stays as built: the same hits, only larger */
    for (int64_t i = 0; i < count; ++i) kept[i] = -1;
    kept[0] = 0;
    int64_t next = 0;
    for (int64_t i = 0; i < count; ++i) { /* parents come before their children */
        if (kept[i] < 0) continue;
        kept[i] = next++;
        cg_node *node = &nodes[i];
        for (int c = 0; c < CG_BVH_WIDTH; ++c) {
            uint32_t child = node->child[c];
            if (!(node->used >> c & 1) || (child & CG_LEAF)) continue;
            int64_t first;
            int64_t spheres = spheres_below(nodes, child, CG_LEAF_MAX, &first);
            if (spheres <= CG_LEAF_MAX)
                node->child[c] = CG_LEAF | (uint32_t)(first << 3) | (uint32_t)(spheres - 1);
            else kept[child] = 0; /* kept; numbered when reached */
        }
    }
    for (int64_t i = 0; i < count; ++i) {
        if (kept[i] < 0) continue;
        cg_node *node = &nodes[kept[i]];
        *node = nodes[i];
        for (int c = 0; c < CG_BVH_WIDTH; ++c)
            if ((node->used >> c & 1) && !(node->child[c] & CG_LEAF))
                node->child[c] = (uint32_t)kept[node->child[c]];
    }
    free(kept);
    return next;
}

typedef struct {
    prim *prims;
    const double *centers, *radii;
    bounds *blocks; /* one per block of CG_BIN_BLOCK spheres */
} prim_work;

static void make_prims(void *context, int64_t begin, int64_t end) {
    prim_work *work = context;
    bounds *extent = &work->blocks[begin / CG_BIN_BLOCK];
    bounds_empty(extent);
    for (int64_t i = begin; i < end; ++i) {
        prim *p = &work->prims[i];
        memcpy(p->center, work->centers + 3 * i, sizeof(double) * 3);
        double radius = work->radii[i];
        double size = fmax(fmax(fabs(p->center[0]), fabs(p->center[1])), fabs(p->center[2])) + radius;
        p->reach = radius + CG_BOX_PAD * size;
        p->id = (uint32_t)i;
        bounds_add_prim(extent, p);
    }
}

typedef struct {
    cg_bvh *bvh;
    const prim *prims;
    const double *radii;
} sphere_work;

static void copy_spheres(void *context, int64_t begin, int64_t end) {
    sphere_work *work = context;
    for (int64_t i = begin; i < end; ++i) {
        const prim *p = &work->prims[i];
        memcpy(work->bvh->spheres[i].center, p->center, sizeof(double) * 3);
        work->bvh->spheres[i].radius = work->radii[p->id];
        work->bvh->index[i] = (int32_t)p->id;
    }
}

cg_bvh *cg_bvh_build_threads(int64_t m, const double *centers, const double *radii,
                             int32_t threads) {
    if (m < 1 || m >= (1 << 28) || !centers || !radii) return NULL;
    if (threads <= 0) threads = cg_processors();
    cg_bvh *bvh = calloc(1, sizeof(cg_bvh));
    int64_t blocks = (m + CG_BIN_BLOCK - 1) / CG_BIN_BLOCK;
    builder b = {.prims = malloc(sizeof(prim) * (size_t)m),
                 .scratch = malloc(sizeof(prim) * (size_t)m),
                 .threads = threads,
                 .leaf_target = m <= CG_FINE_SPHERES ? 1 : 4,
                 .swept_axes = m <= CG_FINE_SPHERES,
                 .binned_axes = m <= CG_TASK_SPHERES};
    prim_work prims = {b.prims, centers, radii, malloc(sizeof(bounds) * (size_t)blocks)};
    if (!bvh || !b.prims || !b.scratch || !prims.blocks) goto fail;
    cg_parallel_for(m, CG_BIN_BLOCK, threads, make_prims, &prims);
    bounds whole = prims.blocks[0];
    for (int64_t k = 1; k < blocks; ++k) bounds_add(&whole, &prims.blocks[k]);
    if (m > CG_TASK_SPHERES) { /* subtrees are built on their own */
        b.subtree_capacity = 64;
        if (!(b.subtrees = malloc(sizeof(subtree) * (size_t)b.subtree_capacity))) goto fail;
    }
    if (build_node(&b, 0, 0, m, 0, &whole) < 0 || b.failed) goto fail;
    if (b.subtrees && join_subtrees(&b) < 0) goto fail;
    if (b.depth > CG_DEPTH_MAX) goto fail;
    bvh->spheres = calloc((size_t)m + CG_SPHERE_SLACK, sizeof(cg_sphere));
    bvh->index = malloc(sizeof(int32_t) * (size_t)m);
    if (!bvh->spheres || !bvh->index) goto fail;
    sphere_work spheres = {bvh, b.prims, radii};
    cg_parallel_for(m, CG_BIN_BLOCK, threads, copy_spheres, &spheres);
    bvh->sphere_count = m;
    bvh->depth = b.depth;
    /* the 8-wide tree, wherever an 8-wide traversal can run (whichever ISA is chosen
     * later), collapsed from the 4-wide tree as built; then the 4-wide tree's small
     * children become leaves */
    bvh->nodes = b.nodes;
    bvh->node_count = b.node_count;
    if (cg_isa_supported(CG_ISA_AVX2) && cg_bvh8_build(bvh) != CG_OK) goto fail;
    bvh->node_count = merge_small_children(b.nodes, b.node_count);
    /* the nodes on cache-line boundaries (a node is two lines), in one block of memory
     * allocated with room to align (malloc aligns to 16 bytes only) */
    bvh->node_memory = malloc(sizeof(cg_node) * (size_t)bvh->node_count + CG_NODE_ALIGN);
    if (!bvh->node_memory) goto fail;
    uintptr_t address = (uintptr_t)bvh->node_memory;
    bvh->nodes = (cg_node *)(address + (CG_NODE_ALIGN - address % CG_NODE_ALIGN) % CG_NODE_ALIGN);
    memcpy(bvh->nodes, b.nodes, sizeof(cg_node) * (size_t)bvh->node_count);
    free(b.prims);
    free(b.scratch);
    free(b.nodes);
    free(b.subtrees);
    free(prims.blocks);
    return bvh;
fail:
    free(b.prims);
    free(b.scratch);
    free(b.nodes);
    free(b.subtrees);
    free(prims.blocks);
    if (bvh) {
        free(bvh->node8_memory);
        free(bvh->node_memory);
        free(bvh->spheres);
        free(bvh->index);
        free(bvh);
    }
    return NULL;
}

cg_bvh *cg_bvh_build(int64_t m, const double *centers, const double *radii) {
    return cg_bvh_build_threads(m, centers, radii, 1);
}

void cg_bvh_free(cg_bvh *bvh) {
    if (!bvh) return;
    free(bvh->node8_memory);
    free(bvh->node_memory);
    free(bvh->spheres);
    free(bvh->index);
    free(bvh);
}

int64_t cg_bvh_bytes(const cg_bvh *bvh) {
    if (!bvh) return 0;
    int64_t nodes8 = bvh->nodes8 ? bvh->node8_count * (int64_t)sizeof(cg_node8) + CG_NODE8_ALIGN : 0;
    return (int64_t)sizeof(cg_bvh) + bvh->node_count * (int64_t)sizeof(cg_node) + CG_NODE_ALIGN +
           nodes8 + (bvh->sphere_count + CG_SPHERE_SLACK) * (int64_t)sizeof(cg_sphere) +
           bvh->sphere_count * (int64_t)sizeof(int32_t);
}

int64_t cg_bvh_sphere_count(const cg_bvh *bvh) { return bvh ? bvh->sphere_count : 0; }

static uint64_t fnv1a(uint64_t hash, const void *data, size_t size) {
    const unsigned char *bytes = data;
    for (size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211u;
    return hash;
}

uint64_t cg_bvh_digest(const cg_bvh *bvh) {
    if (!bvh) return 0;
    uint64_t hash = 14695981039346656037u;
    hash = fnv1a(hash, bvh->nodes, sizeof(cg_node) * (size_t)bvh->node_count);
    if (bvh->nodes8) hash = fnv1a(hash, bvh->nodes8, sizeof(cg_node8) * (size_t)bvh->node8_count);
    hash = fnv1a(hash, bvh->spheres, sizeof(cg_sphere) * (size_t)bvh->sphere_count);
    return fnv1a(hash, bvh->index, sizeof(int32_t) * (size_t)bvh->sphere_count);
}

/* --- traversal ----------------------------------------------------------------------- */

#ifdef CG_PROFILE
_Atomic int64_t cg_profile_nodes, cg_profile_pairs;
CG_API void cg_profile_counts(int64_t *nodes, int64_t *pairs) {
    *nodes = cg_profile_nodes;
    *pairs = cg_profile_pairs;
    cg_profile_nodes = cg_profile_pairs = 0;
}
#endif

/* Four floats (one per child of a node) as one vector: GCC/Clang vector extensions,
 * which every target's compiler lowers to its own SIMD registers (SSE2, NEON). */
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));

/* Four doubles (one per ray of a packet); two SSE2 registers, or NEON's. Used within
 * functions only (as arguments they would need AVX's calling convention). */
typedef double v4d __attribute__((vector_size(32)));
typedef int64_t v4l __attribute__((vector_size(32)));

static CG_INLINE v4f v4f_load(const float *p) {
    v4f v;
    memcpy(&v, p, sizeof v);
    return v;
}

static CG_INLINE v4f v4f_splat(float x) { return (v4f){x, x, x, x}; }

/* Lanes of x where `take` is set, else lanes of y. */
static CG_INLINE v4f v4f_select(v4i take, v4f x, v4f y) {
    return (v4f)((take & (v4i)x) | (~take & (v4i)y));
}

/* max(x, y) lane by lane, keeping y where x is NaN (a NaN slab never culls): x > y ? x : y,
 * which is exactly SSE's maxps (and minps for min); elsewhere a compare and a select. */
static CG_INLINE v4f v4f_max_keep(v4f x, v4f y) {
#if defined(__SSE__)
    return __builtin_ia32_maxps(x, y);
#else
    return v4f_select(x > y, x, y);
#endif
}
/* min(x, y) lane by lane, keeping y where x is NaN. */
static CG_INLINE v4f v4f_min_keep(v4f x, v4f y) {
#if defined(__SSE__)
    return __builtin_ia32_minps(x, y);
#else
    return v4f_select(x < y, x, y);
#endif
}

/* Bit c set where lane c of a comparison is true. */
static CG_INLINE unsigned lane_mask(v4i lanes) {
#if defined(__SSE__)
    return (unsigned)__builtin_ia32_movmskps((v4f)lanes);
#else
    return (unsigned)(lanes[0] & 1) | (unsigned)(lanes[1] & 2) | (unsigned)(lanes[2] & 4) |
           (unsigned)(lanes[3] & 8);
#endif
}

/* The ray's slab set-up, in float32: per axis the near and far plane rows of a node's
 * boxes, the origin coordinate to subtract from each (widened by the pad toward each
 * plane, then rounded to float away from the box), and 1/d rounded to float; the
 * numbers in every lane, so a node's test needs no broadcasts. */
typedef struct {
    int near_plane[3], far_plane[3];
    v4f near_origin[3], far_origin[3], inverse[3];
} slab_ray;

static CG_INLINE void slab_setup(const double *o, const double *d, slab_ray *ray) {
    cg_slab_ray scalar;
    cg_slab_setup(o, d, &scalar);
    for (int k = 0; k < 3; ++k) {
        ray->near_plane[k] = scalar.near_plane[k];
        ray->far_plane[k] = scalar.far_plane[k];
        ray->near_origin[k] = v4f_splat(scalar.near_origin[k]);
        ray->far_origin[k] = v4f_splat(scalar.far_origin[k]);
        ray->inverse[k] = v4f_splat(scalar.inverse[k]);
    }
}

/* Moves computed entries down and exits up by SLAB_WIDEN of their size and by
 * SLAB_ABSOLUTE (see above), then clips them to [t_min, t_limit]. |x| is capped at
 * FLT_MAX, so an infinite parameter stays infinite (inf - inf would be NaN). */
static CG_INLINE void slab_widen(v4f *entry, v4f *exit, v4f t_min, v4f t_limit) {
    v4i magnitude = ~(v4i)v4f_splat(-0.0f);
    v4f largest = v4f_splat(FLT_MAX);
    v4f entry_size = v4f_min_keep((v4f)((v4i)*entry & magnitude), largest);
    v4f exit_size = v4f_min_keep((v4f)((v4i)*exit & magnitude), largest);
    *entry = v4f_max_keep((*entry - entry_size * SLAB_WIDEN) - SLAB_ABSOLUTE, t_min);
    *exit = v4f_min_keep((*exit + exit_size * SLAB_WIDEN) + SLAB_ABSOLUTE, t_limit);
}

/* Slab test of a node's four boxes, four lanes at once: the entry t of each child in
 * t_near[] and a bit mask of the children whose interval meets [t_min, t_limit] (float
 * bounds rounded outward). */
static CG_INLINE unsigned slab_test(const cg_node *node, const slab_ray *ray, float t_min,
                                    float t_limit, float *t_near) {
    v4f entry = v4f_splat(-INFINITY), exit = v4f_splat(INFINITY);
    for (int k = 0; k < 3; ++k) {
        v4f near = v4f_load(node->box[ray->near_plane[k]]) - ray->near_origin[k];
        v4f far = v4f_load(node->box[ray->far_plane[k]]) - ray->far_origin[k];
        near *= ray->inverse[k];
        far *= ray->inverse[k];
        entry = v4f_max_keep(near, entry);
        exit = v4f_min_keep(far, exit);
    }
    slab_widen(&entry, &exit, v4f_splat(t_min), v4f_splat(t_limit));
    memcpy(t_near, &entry, sizeof entry);
    /* slots not in use never count, whatever their (empty) boxes give */
    return lane_mask(entry <= exit) & node->used;
}

/* Stack entries and child orders as 64-bit keys: a float t in the high half, mapped to
 * an unsigned integer of the same order (sign bit set for t >= 0, every bit flipped for
 * t < 0), and a child slot value in the low half; so a key compares as its t (then its
 * child), and min/max order children without branches. */
static CG_INLINE uint32_t float_order(float t) {
    uint32_t bits;
    memcpy(&bits, &t, sizeof bits);
    return bits ^ ((uint32_t)((int32_t)bits >> 31) | 0x80000000u);
}

static CG_INLINE uint64_t child_key(float t, uint32_t child) {
    return (uint64_t)float_order(t) << 32 | child;
}

static CG_INLINE void order_pair(uint64_t *a, uint64_t *b) {
    uint64_t low = *a < *b ? *a : *b, high = *a < *b ? *b : *a;
    *a = low;
    *b = high;
}

/* The lowest set bit of a non-zero mask. */
static CG_INLINE int lowest_bit(unsigned mask) { return __builtin_ctz(mask); }

/* Starts loading what a child will need (its node, or its leaf's first shared-origin
 * terms): the children of a node are found together and visited soon after. */
static CG_INLINE void prefetch_child(const cg_bvh *bvh, uint32_t child, const cg_offset *offsets) {
    if (child & CG_LEAF) {
        int64_t first = (child & ~CG_LEAF) >> 3;
        if (offsets) __builtin_prefetch(&offsets[first]);
        else __builtin_prefetch(&bvh->spheres[first]);
    } else {
        __builtin_prefetch(&bvh->nodes[child]);
        __builtin_prefetch((const char *)&bvh->nodes[child] + 64);
    }
}

static void trace_nearest4(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                           double t_max, const cg_offset *offsets, double *best_t,
                           int64_t *best_index) {
    slab_ray ray;
    slab_setup(o, d, &ray);
    double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    float t_low = round_down(t_min);
    /* waiting children, nearest on top; an entry whose t exceeds the limit is dropped */
    uint64_t stack[CG_STACK_MAX];
    int64_t top = 0;
    uint32_t node = 0;
    double limit = *best_t < t_max ? *best_t : t_max;
    float limit_up = round_up(limit);
    uint32_t limit_order = float_order(limit_up);
    for (;;) {
        if (node & CG_LEAF) {
            int64_t first = (node & ~CG_LEAF) >> 3, count = (node & 7) + 1;
            CG_PROFILE_ADD(cg_profile_pairs, count);
            for (int64_t s = first; s < first + count; ++s) {
                double t = cg_leaf_t(bvh, s, o, d, a, t_min, t_max, offsets);
                if (t < INFINITY) cg_merge_hit(t, bvh->index[s], best_t, best_index);
            }
            if (*best_t < limit) {
                limit = *best_t;
                limit_up = round_up(limit);
                limit_order = float_order(limit_up);
            }
        } else {
            const cg_node *inner = &bvh->nodes[node];
            float t_near[CG_BVH_WIDTH];
            CG_PROFILE_ADD(cg_profile_nodes, 1);
            unsigned mask = slab_test(inner, &ray, t_low, limit_up, t_near);
            if (mask) {
                int first = lowest_bit(mask);
                mask &= mask - 1;
                if (!mask) { /* one child: no ordering, no stack */
                    node = inner->child[first];
                    continue;
                }
                int second = lowest_bit(mask);
                mask &= mask - 1;
                uint64_t k0 = child_key(t_near[first], inner->child[first]);
                uint64_t k1 = child_key(t_near[second], inner->child[second]);
                prefetch_child(bvh, inner->child[first], offsets);
                prefetch_child(bvh, inner->child[second], offsets);
                if (!mask) {
                    order_pair(&k0, &k1);
                    stack[top++] = k1;
                    node = (uint32_t)k0;
                    continue;
                }
                /* three or four: a sorting network; a missing fourth is the largest key,
                 * which the limit test below always drops */
                int third = lowest_bit(mask);
                mask &= mask - 1;
                uint64_t k2 = child_key(t_near[third], inner->child[third]);
                prefetch_child(bvh, inner->child[third], offsets);
                uint64_t k3 = mask ? child_key(t_near[3], inner->child[3]) : UINT64_MAX;
                order_pair(&k0, &k1);
                order_pair(&k2, &k3);
                order_pair(&k0, &k2);
                order_pair(&k1, &k3);
                order_pair(&k1, &k2);
                stack[top] = k3;
                stack[top + 1] = k2;
                stack[top + 2] = k1;
                top += 3;
                node = (uint32_t)k0;
                continue;
            }
        }
        /* the nearest waiting node that can still hold a hit at t <= limit */
        while (top > 0 && (uint32_t)(stack[top - 1] >> 32) > limit_order) --top;
        if (top == 0) return;
        node = (uint32_t)stack[--top];
    }
}

/* --- packets of rays from one origin ----------------------------------------------- */

/* Camera rays next to each other in the image share the origin and nearly the direction:
 * PACKET of them go down the tree together. With the origin and the direction signs
 * shared, each slab parameter is (plane - origin) * (1/d) with the same first factor
 * for every ray, and the smaller (larger) of that factor times the least and the
 * greatest of their float 1/d is at or below (above) each ray's own product, rounding
 * being monotone; widened as in slab_test, this interval arithmetic gives an entry at
 * or below and an exit at or above every ray's exact one, so one test of a node's four
 * boxes serves the packet. A leaf is then tested for each ray on its own (four lanes of
 * rays at a time), and a ray runs the pair tests of a leaf only when its own test meets
 * the box within its own limit. So every ray visits at least the leaves
 * cg_bvh_trace_nearest visits for it, and gets the same hits bit for bit (the nearest
 * hit and the tie rule do not depend on the order of the work).
 * Packets of 4, 8, 16 and 32 rays were measured (1,000 spheres, 1024 x 1024 camera
 * rays, one thread): 1.2, 2.3, 2.7 and 2.9 times Embree. */
#define GROUPS 8 /* groups of four lanes */
#define PACKET (4 * GROUPS)

typedef struct {
    v4f t[GROUPS]; /* each ray's entry t of the node (+inf: not for this ray) */
    uint32_t node;
} packet_entry;

/* The signs of a direction's components as three bits (the near plane of each axis). */
static CG_INLINE unsigned direction_signs(const double *d) {
    return (unsigned)(signbit(d[0]) != 0) | (unsigned)(signbit(d[1]) != 0) << 1 |
           (unsigned)(signbit(d[2]) != 0) << 2;
}

/* Whether PACKET consecutive directions d[3 * PACKET] suit a packet: the same signs
 * (so the same near planes) and all within about 20 degrees of the first (cos >= 0.94),
 * as neighbouring pixels are; for scattered directions the packet's interval test
 * would let most of the tree through, and the rays go alone. */
static CG_INLINE int packet_is_coherent(const double *d) {
    unsigned signs = direction_signs(d);
    double first = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    for (int r = 1; r < PACKET; ++r) {
        const double *dr = d + 3 * r;
        double dot = (d[0] * dr[0] + d[1] * dr[1]) + d[2] * dr[2];
        double length = (dr[0] * dr[0] + dr[1] * dr[1]) + dr[2] * dr[2];
        if (direction_signs(dr) != signs || !(dot > 0.0 && dot * dot >= 0.8836 * first * length))
            return 0;
    }
    return 1;
}

static CG_INLINE float lane_min(v4f x) {
    float low = x[0] < x[1] ? x[0] : x[1], high = x[2] < x[3] ? x[2] : x[3];
    return low < high ? low : high;
}

static CG_INLINE float lane_max(v4f x) {
    float low = x[0] > x[1] ? x[0] : x[1], high = x[2] > x[3] ? x[2] : x[3];
    return low > high ? low : high;
}

/* Nearest hits of PACKET rays from the origin o that pass packet_is_coherent,
 * d[3 * PACKET]; offsets: the origin's per-sphere terms; best_t/best_index as
 * cg_bvh_trace_nearest, PACKET each. */
static void trace_packet(const cg_bvh *bvh, const double *o, const double *d,
                         const double *t_min, const double *t_max, const cg_offset *offsets,
                         double *best_t, int64_t *best_index) {
    slab_ray ray; /* planes and origin offsets of the first ray, shared by all */
    slab_setup(o, d, &ray);
    /* lanes: ray g * 4 + lane in group g */
    v4f inverse[GROUPS][3], t_low[GROUPS], limit_up[GROUPS];
    v4d dx[GROUPS], dy[GROUPS], dz[GROUPS], a_lanes[GROUPS];
    double limit[PACKET];
    float inverse_low[3] = {INFINITY, INFINITY, INFINITY};
    float inverse_high[3] = {-INFINITY, -INFINITY, -INFINITY};
    float low_min = INFINITY;
    for (int r = 0; r < PACKET; ++r) {
        const double *dr = d + 3 * r;
        int g = r / 4, lane = r % 4;
        for (int k = 0; k < 3; ++k) {
            float inverse_k = float_inverse(dr[k]);
            inverse[g][k][lane] = inverse_k;
            inverse_low[k] = inverse_k < inverse_low[k] ? inverse_k : inverse_low[k];
            inverse_high[k] = inverse_k > inverse_high[k] ? inverse_k : inverse_high[k];
        }
        dx[g][lane] = dr[0];
        dy[g][lane] = dr[1];
        dz[g][lane] = dr[2];
        a_lanes[g][lane] = (dr[0] * dr[0] + dr[1] * dr[1]) + dr[2] * dr[2];
        limit[r] = best_t[r] < t_max[r] ? best_t[r] : t_max[r];
        t_low[g][lane] = round_down(t_min[r]);
        limit_up[g][lane] = round_up(limit[r]);
        low_min = t_low[g][lane] < low_min ? t_low[g][lane] : low_min;
    }
    v4f packet_low = v4f_splat(low_min);
    packet_entry stack[CG_STACK_MAX];
    int64_t top = 0;
    uint32_t node = 0;
    v4f node_t[GROUPS];
    for (int g = 0; g < GROUPS; ++g) node_t[g] = t_low[g];
    for (;;) {
        if (node & CG_LEAF) {
            int64_t first = (node & ~CG_LEAF) >> 3, count = (node & 7) + 1;
            for (int g = 0; g < GROUPS; ++g) {
                unsigned active = lane_mask((v4i)(node_t[g] <= limit_up[g]));
                CG_PROFILE_ADD(cg_profile_pairs, count * __builtin_popcount(active));
                for (int64_t s = first; s < first + count && active; ++s) {
                    const cg_offset *offset = &offsets[s];
                    v4d b = (offset->f[0] * dx[g] + offset->f[1] * dy[g]) + offset->f[2] * dz[g];
                    v4l culled = b * b < a_lanes[g] * offset->bound;
                    unsigned left = ~((unsigned)(culled[0] & 1) | (unsigned)(culled[1] & 2) |
                                      (unsigned)(culled[2] & 4) | (unsigned)(culled[3] & 8)) &
                                    active;
                    for (; left; left &= left - 1) {
                        int r = 4 * g + lowest_bit(left);
                        double t = cg_pair_hit_t_offset(offset->f, offset->c, d + 3 * r,
                                                        offset->radius, t_min[r], t_max[r]);
                        if (t < INFINITY)
                            cg_merge_hit(t, bvh->index[s], &best_t[r], &best_index[r]);
                    }
                }
                for (int lane = 0; lane < 4; ++lane) {
                    int r = 4 * g + lane;
                    if (best_t[r] < limit[r]) {
                        limit[r] = best_t[r];
                        limit_up[g][lane] = round_up(limit[r]);
                    }
                }
            }
        } else {
            const cg_node *inner = &bvh->nodes[node];
            CG_PROFILE_ADD(cg_profile_nodes, 1);
            v4f near[3], far[3];
            v4f entry = v4f_splat(-INFINITY), exit = v4f_splat(INFINITY);
            v4f limit_max = limit_up[0];
            for (int g = 1; g < GROUPS; ++g) limit_max = v4f_max_keep(limit_up[g], limit_max);
            for (int k = 0; k < 3; ++k) {
                near[k] = v4f_load(inner->box[ray.near_plane[k]]) - ray.near_origin[k];
                far[k] = v4f_load(inner->box[ray.far_plane[k]]) - ray.far_origin[k];
                v4f low = v4f_splat(inverse_low[k]), high = v4f_splat(inverse_high[k]);
                entry = v4f_max_keep(v4f_min_keep(near[k] * low, near[k] * high), entry);
                exit = v4f_min_keep(v4f_max_keep(far[k] * low, far[k] * high), exit);
            }
            slab_widen(&entry, &exit, packet_low, v4f_splat(lane_max(limit_max)));
            unsigned mask = lane_mask(entry <= exit) & inner->used;
            v4f child_t[CG_BVH_WIDTH][GROUPS];
            uint64_t keys[CG_BVH_WIDTH] = {UINT64_MAX, UINT64_MAX, UINT64_MAX, UINT64_MAX};
            int hits = 0;
            for (; mask; mask &= mask - 1) {
                int c = lowest_bit(mask);
                float nearest;
                if (inner->child[c] & CG_LEAF) {
                    /* a leaf: each ray's own test (lanes: rays) */
                    unsigned any = 0;
                    v4f least = v4f_splat(INFINITY);
                    for (int g = 0; g < GROUPS; ++g) {
                        v4f ray_entry = v4f_splat(-INFINITY), ray_exit = v4f_splat(INFINITY);
                        for (int k = 0; k < 3; ++k) {
                            ray_entry = v4f_max_keep(v4f_splat(near[k][c]) * inverse[g][k], ray_entry);
                            ray_exit = v4f_min_keep(v4f_splat(far[k][c]) * inverse[g][k], ray_exit);
                        }
                        slab_widen(&ray_entry, &ray_exit, t_low[g], limit_up[g]);
                        v4i meets = ray_entry <= ray_exit;
                        any |= lane_mask(meets);
                        child_t[c][g] = v4f_select(meets, ray_entry, v4f_splat(INFINITY));
                        least = v4f_min_keep(child_t[c][g], least);
                    }
                    if (!any) continue;
                    nearest = lane_min(least);
                } else {
                    for (int g = 0; g < GROUPS; ++g) child_t[c][g] = v4f_splat(entry[c]);
                    nearest = entry[c];
                }
                keys[hits++] = child_key(nearest, (uint32_t)c);
                prefetch_child(bvh, inner->child[c], offsets);
            }
            if (hits) {
                if (hits > 2) { /* a sorting network; missing keys are the largest */
                    order_pair(&keys[0], &keys[1]);
                    order_pair(&keys[2], &keys[3]);
                    order_pair(&keys[0], &keys[2]);
                    order_pair(&keys[1], &keys[3]);
                    order_pair(&keys[1], &keys[2]);
                } else {
                    order_pair(&keys[0], &keys[1]);
                }
                for (int h = hits - 1; h > 0; --h) {
                    uint32_t c = (uint32_t)keys[h];
                    for (int g = 0; g < GROUPS; ++g) stack[top].t[g] = child_t[c][g];
                    stack[top++].node = inner->child[c];
                }
                uint32_t c = (uint32_t)keys[0];
                node = inner->child[c];
                for (int g = 0; g < GROUPS; ++g) node_t[g] = child_t[c][g];
                continue;
            }
        }
        /* the nearest waiting node that some ray can still find a hit in */
        for (;;) {
            if (top == 0) return;
            unsigned open = 0;
            for (int g = 0; g < GROUPS; ++g)
                open |= lane_mask(stack[top - 1].t[g] <= limit_up[g]);
            if (open) break;
            --top;
        }
        --top;
        node = stack[top].node;
        for (int g = 0; g < GROUPS; ++g) node_t[g] = stack[top].t[g];
    }
}

/* Every leaf whose box the ray meets within [t_min, t_max], until visit returns non-zero;
 * returns that value (0 when every leaf was visited). Inlined with its callback. */
static CG_INLINE int visit_leaves(const cg_bvh *bvh, const double *o, const double *d,
                                  double t_min, double t_max, cg_leaf_fn visit, void *context) {
    slab_ray ray;
    slab_setup(o, d, &ray);
    float t_low = round_down(t_min), t_high = round_up(t_max);
    uint32_t stack[CG_STACK_MAX];
    int64_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
        uint32_t child = stack[--top];
        if (child & CG_LEAF) {
            int stop = visit(context, (child & ~CG_LEAF) >> 3, (child & 7) + 1);
            if (stop) return stop;
            continue;
        }
        const cg_node *node = &bvh->nodes[child];
        float t_near[CG_BVH_WIDTH];
        unsigned mask = slab_test(node, &ray, t_low, t_high, t_near);
        for (int c = 0; c < CG_BVH_WIDTH; ++c)
            if (mask >> c & 1) stack[top++] = node->child[c];
    }
    return 0;
}

typedef struct {
    const cg_bvh *bvh;
    const double *o, *d;
    double a, t_min, t_max;
} any_ray;

static CG_INLINE int leaf_any(void *context, int64_t first, int64_t count) {
    const any_ray *ray = context;
    for (int64_t s = first; s < first + count; ++s)
        if (cg_leaf_t(ray->bvh, s, ray->o, ray->d, ray->a, ray->t_min, ray->t_max, NULL) < INFINITY)
            return 1;
    return 0;
}

static int trace_any4(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                      double t_max) {
    any_ray ray = {bvh, o, d, (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2], t_min, t_max};
    return visit_leaves(bvh, o, d, t_min, t_max, leaf_any, &ray);
}

/* The queries of one ray: the 8-wide traversal of the ISA in use where it has one
 * (bvh8.h), else the 4-wide one above. */
void cg_bvh_trace_nearest(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                          double t_max, const cg_offset *offsets, double *best_t,
                          int64_t *best_index) {
    const cg_bvh8_kernels *wide = cg_bvh8_for(bvh);
    if (wide) wide->nearest(bvh, o, d, t_min, t_max, offsets, best_t, best_index);
    else trace_nearest4(bvh, o, d, t_min, t_max, offsets, best_t, best_index);
}

int cg_bvh_trace_any(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                     double t_max) {
    const cg_bvh8_kernels *wide = cg_bvh8_for(bvh);
    return wide ? wide->any(bvh, o, d, t_min, t_max) : trace_any4(bvh, o, d, t_min, t_max);
}

void cg_bvh_visit(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                  double t_max, cg_leaf_fn visit, void *context) {
    const cg_bvh8_kernels *wide = cg_bvh8_for(bvh);
    if (wide) wide->visit(bvh, o, d, t_min, t_max, visit, context);
    else visit_leaves(bvh, o, d, t_min, t_max, visit, context);
}

/* --- entry points -------------------------------------------------------------------- */

typedef struct {
    const cg_bvh *bvh;
    const double *origins, *directions, *t_min, *t_max;
    const cg_offset *offsets;
    const int32_t *order; /* the order to trace the rays in (cg_ray_order), or NULL */
    int uniform;          /* t_min and t_max hold one value each, every ray's */
    double *t_out;
    int64_t *index_out;
    uint8_t *occluded_out;
    cg_hit_details details; /* what cg_bvh_nearest_hits writes besides t and index */
} trace_job;

void cg_write_details(const cg_hit_details *details, int64_t ray, const double *o,
                          const double *d, double t, int64_t index) {
    cg_hit_geometry(o, d, t, index, details->centers, details->point_out + 3 * ray,
                    details->normal_out + 3 * ray);
    if (!details->owner) return;
    int hit = index >= 0;
    details->group_out[ray] = hit ? details->group : -1;
    details->owner_out[ray] = hit ? details->owner[index] : -1;
    details->element_out[ray] = hit ? details->element[index] : -1;
}

/* Rays a block gathers at once when it traces in cg_ray_order's order: copied into
 * contiguous local arrays (independent loads, fast), traced, the results scattered. */
#define GATHERED_RAYS 128

void cg_bvh_nearest_run(const cg_bvh *bvh, const cg_offset *offsets, int64_t count,
                        const double *origins, const double *directions, const double *t_min,
                        const double *t_max, double *t_out, int64_t *index_out) {
    const cg_bvh8_kernels *wide = cg_bvh8_for(bvh);
    if (wide && !offsets) { /* single rays, the 8-wide traversal inlined in its loop */
        wide->nearest_run(bvh, count, origins, directions, t_min, t_max, t_out, index_out);
        return;
    }
    for (int64_t i = 0; i < count; ++i) {
        if (offsets && i + PACKET <= count) {
            /* rays from one origin: PACKET together when their directions are close */
            const double *d = directions + 3 * i;
            if (packet_is_coherent(d)) {
                for (int r = 0; r < PACKET; ++r) {
                    t_out[i + r] = INFINITY;
                    index_out[i + r] = -1;
                }
                trace_packet(bvh, origins + 3 * i, d, t_min + i, t_max + i, offsets,
                             t_out + i, index_out + i);
                i += PACKET - 1;
                continue;
            }
        }
        double best_t = INFINITY;
        int64_t best_index = -1;
        cg_bvh_trace_nearest(bvh, origins + 3 * i, directions + 3 * i, t_min[i], t_max[i],
                             offsets, &best_t, &best_index);
        t_out[i] = best_t;
        index_out[i] = best_index;
    }
}

/* Bounds of GATHERED_RAYS rays, each the job's one pair (uniform jobs only). */
static void fill_bounds(const trace_job *job, double *low, double *high) {
    for (int i = 0; i < GATHERED_RAYS; ++i) {
        low[i] = job->t_min[0];
        high[i] = job->t_max[0];
    }
}

/* The details of the nearest hits of rays [begin, end), in the given order. */
static void block_details(const trace_job *job, int64_t begin, int64_t end) {
    const cg_bvh8_kernels *wide = cg_bvh8_for(job->bvh);
    if (wide) /* four rays at a time in vector lanes, the same bits */
        wide->details(&job->details, begin, end, job->origins, job->directions, job->t_out,
                      job->index_out);
    else
        for (int64_t i = begin; i < end; ++i)
            cg_write_details(&job->details, i, job->origins + 3 * i, job->directions + 3 * i,
                             job->t_out[i], job->index_out[i]);
}

static void details_block(void *context, int64_t begin, int64_t end) {
    block_details(context, begin, end);
}

static void nearest_block(void *context, int64_t begin, int64_t end) {
    const trace_job *job = context;
    double o[3 * GATHERED_RAYS], d[3 * GATHERED_RAYS], low[GATHERED_RAYS], high[GATHERED_RAYS];
    if (job->uniform) fill_bounds(job, low, high);
    if (!job->order) { /* in the given order, GATHERED_RAYS at a time for uniform bounds */
        int64_t step = job->uniform ? GATHERED_RAYS : end - begin;
        for (int64_t start = begin; start < end; start += step) {
            int64_t count = end - start < step ? end - start : step;
            cg_bvh_nearest_run(job->bvh, job->offsets, count, job->origins + 3 * start,
                               job->directions + 3 * start,
                               job->uniform ? low : job->t_min + start,
                               job->uniform ? high : job->t_max + start, job->t_out + start,
                               job->index_out + start);
        }
        if (job->details.point_out) block_details(job, begin, end);
        return;
    }
    double t[GATHERED_RAYS];
    int64_t index[GATHERED_RAYS];
    for (int64_t start = begin; start < end; start += GATHERED_RAYS) {
        int64_t count = end - start < GATHERED_RAYS ? end - start : GATHERED_RAYS;
        const int32_t *rays = job->order + start;
        for (int64_t i = 0; i < count; ++i) {
            int64_t ray = rays[i];
            memcpy(o + 3 * i, job->origins + 3 * ray, sizeof(double) * 3);
            memcpy(d + 3 * i, job->directions + 3 * ray, sizeof(double) * 3);
            if (!job->uniform) {
                low[i] = job->t_min[ray];
                high[i] = job->t_max[ray];
            }
        }
        cg_bvh_nearest_run(job->bvh, job->offsets, count, o, d, low, high, t, index);
        for (int64_t i = 0; i < count; ++i) {
            job->t_out[rays[i]] = t[i];
            job->index_out[rays[i]] = index[i];
        }
    }
}

static void occluded_block(void *context, int64_t begin, int64_t end) {
    const trace_job *job = context;
    const cg_bvh8_kernels *wide = cg_bvh8_for(job->bvh);
    if (wide && !job->uniform) {
        wide->occluded_run(job->bvh, begin, end, job->order, job->origins, job->directions,
                           job->t_min, job->t_max, job->occluded_out);
        return;
    }
    if (wide) { /* uniform bounds: GATHERED_RAYS at a time, gathered in the order given */
        double o[3 * GATHERED_RAYS], d[3 * GATHERED_RAYS], low[GATHERED_RAYS],
            high[GATHERED_RAYS];
        uint8_t hit[GATHERED_RAYS];
        fill_bounds(job, low, high);
        for (int64_t start = begin; start < end; start += GATHERED_RAYS) {
            int64_t count = end - start < GATHERED_RAYS ? end - start : GATHERED_RAYS;
            if (!job->order) {
                wide->occluded_run(job->bvh, 0, count, NULL, job->origins + 3 * start,
                                   job->directions + 3 * start, low, high,
                                   job->occluded_out + start);
                continue;
            }
            const int32_t *rays = job->order + start;
            for (int64_t i = 0; i < count; ++i) {
                memcpy(o + 3 * i, job->origins + 3 * (int64_t)rays[i], sizeof(double) * 3);
                memcpy(d + 3 * i, job->directions + 3 * (int64_t)rays[i], sizeof(double) * 3);
            }
            wide->occluded_run(job->bvh, 0, count, NULL, o, d, low, high, hit);
            for (int64_t i = 0; i < count; ++i) job->occluded_out[rays[i]] = hit[i];
        }
        return;
    }
    for (int64_t at = begin; at < end; ++at) {
        int64_t i = job->order ? job->order[at] : at, bound = job->uniform ? 0 : i;
        job->occluded_out[i] = (uint8_t)cg_bvh_trace_any(job->bvh, job->origins + 3 * i,
                                                         job->directions + 3 * i,
                                                         job->t_min[bound], job->t_max[bound]);
    }
}

typedef struct {
    const cg_bvh *bvh;
    const double *origin;
    cg_offset *offsets;
} offset_job;

static void offset_block(void *context, int64_t begin, int64_t end) {
    const offset_job *job = context;
    for (int64_t s = begin; s < end; ++s) {
        const cg_sphere *sphere = &job->bvh->spheres[s];
        cg_offset *offset = &job->offsets[s];
        offset->c = cg_offset_and_c(job->origin, sphere->center, sphere->radius, offset->f);
        /* a bound that is not finite never culls: stored as -inf, which culls nothing */
        double bound = cg_cull_bound(offset->f, sphere->radius);
        offset->bound = isfinite(bound) ? bound : -INFINITY;
        offset->radius = sphere->radius;
    }
}

void cg_bvh_offsets(const cg_bvh *bvh, const double *o, cg_offset *offsets, int32_t threads) {
    offset_job job = {bvh, o, offsets};
    cg_parallel_for(bvh->sphere_count, 16 * CG_RAYS_PER_BLOCK, threads, offset_block, &job);
}

static int32_t check_trace(const cg_bvh *bvh, int64_t n, const double *origins,
                           const double *directions, const double *t_min, const double *t_max,
                           const void *out_a, const void *out_b) {
    if (!bvh) return CG_ERR_NULL;
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (n > 0 && (!origins || !directions || !t_min || !t_max || !out_a || !out_b))
        return CG_ERR_NULL;
    return CG_OK;
}

/* Whether every ray starts at origins[0..2], bit for bit (-0.0 and 0.0 differ: the pair
 * arithmetic can tell them apart). Stops at the first ray that does not. */
static int same_origins(int64_t n, const double *origins) {
    for (int64_t i = 1; i < n; ++i)
        if (memcmp(origins + 3 * i, origins, sizeof(double) * 3) != 0) return 0;
    return 1;
}

int32_t cg_bvh_projects(const cg_bvh *bvh, int64_t n) {
    return bvh && cg_projects(bvh->sphere_count, n);
}

/* cg_bvh_nearest, writing `details` too when its point_out is not NULL. */
static int32_t nearest(const cg_bvh *bvh, int64_t n, const double *origins,
                       const double *directions, int uniform, const double *t_min,
                       const double *t_max, int32_t shared_origin, double *t_out,
                       int64_t *index_out, cg_hit_details details, int32_t threads) {
    int32_t status = check_trace(bvh, n, origins, directions, t_min, t_max, t_out, index_out);
    if (status != CG_OK || n == 0) return status;
    cg_offset *offsets = NULL;
    if (!shared_origin) shared_origin = same_origins(n, origins);
    if (shared_origin && cg_projects(bvh->sphere_count, n) &&
        cg_shared_origin_nearest(bvh, n, origins, directions, t_min, t_max, uniform, NULL,
                                 t_out, index_out, threads) == CG_OK) {
        trace_job job = {.bvh = bvh, .origins = origins, .directions = directions,
                         .t_out = t_out, .index_out = index_out, .details = details};
        if (details.point_out) cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, details_block, &job);
        return CG_OK;
    }
    if (shared_origin) {
        offsets = malloc(sizeof(cg_offset) * (size_t)bvh->sphere_count);
        if (!offsets) return CG_ERR_MEMORY;
        cg_bvh_offsets(bvh, origins, offsets, threads);
    }
    int32_t *order = bvh->sphere_count >= CG_ORDER_MIN_SPHERES
                         ? cg_ray_order(n, origins, directions, shared_origin, threads)
                         : NULL;
    trace_job job = {bvh,     origins,   directions, t_min, t_max, offsets, order,
                     uniform, t_out, index_out, NULL,  details};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, nearest_block, &job);
    /* Traced in cg_ray_order's order, the details follow in the rays' own order: one
     * streaming pass, where writing them as each ray finishes scatters seven stores per
     * ray over the output arrays. */
    if (order && details.point_out)
        cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, details_block, &job);
    free(order);
    free(offsets);
    return CG_OK;
}

int32_t cg_bvh_nearest(const cg_bvh *bvh, int64_t n, const double *origins,
                       const double *directions, const double *t_min, const double *t_max,
                       int32_t shared_origin, double *t_out, int64_t *index_out,
                       int32_t threads) {
    cg_hit_details none = {0};
    return nearest(bvh, n, origins, directions, 0, t_min, t_max, shared_origin, t_out,
                   index_out, none, threads);
}

int32_t cg_bvh_nearest_hits(const cg_bvh *bvh, int64_t n, const double *origins,
                            const double *directions, int64_t bounds, const double *t_min,
                            const double *t_max, const double *centers, const int64_t *owner,
                            const int64_t *element, int64_t group, double *t_out,
                            int64_t *index_out, double *point_out, double *normal_out,
                            int64_t *group_out, int64_t *owner_out, int64_t *element_out,
                            int32_t threads) {
    if (bounds != n && bounds != 1) return CG_ERR_SIZE;
    if (n > 0 && (!centers || !point_out || !normal_out)) return CG_ERR_NULL;
    if (n > 0 && owner && (!element || !group_out || !owner_out || !element_out))
        return CG_ERR_NULL;
    cg_hit_details details = {centers,   owner,      element,   group,      point_out,
                           normal_out, group_out, owner_out, element_out};
    return nearest(bvh, n, origins, directions, bounds == 1 && n > 1, t_min, t_max, 0, t_out,
                   index_out, details, threads);
}

int32_t cg_bvh_occluded_bounds(const cg_bvh *bvh, int64_t n, const double *origins,
                               const double *directions, int64_t bounds, const double *t_min,
                               const double *t_max, uint8_t *occluded_out, int32_t threads) {
    int32_t status = check_trace(bvh, n, origins, directions, t_min, t_max, occluded_out,
                                 occluded_out);
    if (status != CG_OK || n == 0) return status;
    if (bounds != n && bounds != 1) return CG_ERR_SIZE;
    int32_t *order = bvh->sphere_count >= CG_ORDER_MIN_SPHERES
                         ? cg_ray_order(n, origins, directions, 0, threads)
                         : NULL;
    trace_job job = {bvh, origins, directions, t_min, t_max, NULL, order, bounds == 1 && n > 1,
                     NULL, NULL, occluded_out, {0}};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, occluded_block, &job);
    free(order);
    return CG_OK;
}

int32_t cg_bvh_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                        const double *directions, const double *t_min, const double *t_max,
                        uint8_t *occluded_out, int32_t threads) {
    return cg_bvh_occluded_bounds(bvh, n, origins, directions, n, t_min, t_max, occluded_out,
                                  threads);
}
