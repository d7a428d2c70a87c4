/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh.c: a 4-wide BVH over spheres, built top-down with binned SAH (each node takes the
 * two-level split of its range into up to four clusters), traversed front to back.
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

#include "parallel.h"
#include "sphere_pair.h"

#define CG_INLINE inline __attribute__((always_inline))
#define CG_BINS 16
/* Ranges of at most this many spheres become leaves. */
#ifndef CG_LEAF_TARGET
#define CG_LEAF_TARGET 4
#endif
/* Below this depth of the build, SAH splits; deeper, object medians halve every range
 * at each level, so no tree is deeper than CG_SAH_DEPTH + 29 < CG_DEPTH_MAX. */
#define CG_SAH_DEPTH 48

/* --- float32 rounding outward ------------------------------------------------------ */

/* The float next to f toward -inf / +inf (f finite or infinite, not NaN), without libm. */
static inline float float_below(float f) {
    if (f == -INFINITY) return f;
    if (f == 0.0f) return -1.4e-45f;
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    bits = f > 0.0f ? bits - 1 : bits + 1;
    memcpy(&f, &bits, sizeof bits);
    return f;
}

static inline float float_above(float f) { return -float_below(-f); }

static inline float round_down(double x) {
    if (x != x) return -INFINITY;
    if (x > FLT_MAX) return FLT_MAX;
    if (x < -FLT_MAX) return -INFINITY;
    float f = (float)x;
    return (double)f > x ? float_below(f) : f;
}

static inline float round_up(double x) {
    if (x != x) return INFINITY;
    if (x > FLT_MAX) return INFINITY;
    if (x < -FLT_MAX) return -FLT_MAX;
    float f = (float)x;
    return (double)f < x ? float_above(f) : f;
}

/* --- build --------------------------------------------------------------------------- */

typedef struct {
    double lo[3], hi[3];
} box3;

/* A sphere as the build moves it: centre, radius, padded box, original index. The
 * build permutes these in place (so every pass reads memory in order). */
typedef struct {
    double center[3], radius;
    box3 box;
    uint32_t id;
} prim;

typedef struct {
    prim *prims;
    cg_node *nodes;
    int64_t node_count, node_capacity;
    int32_t depth;
    int failed;
} builder;

static void box_empty(box3 *box) {
    for (int k = 0; k < 3; ++k) {
        box->lo[k] = INFINITY;
        box->hi[k] = -INFINITY;
    }
}

static void box_add_sphere(box3 *box, const double *center, double radius) {
    for (int k = 0; k < 3; ++k) {
        double lo = center[k] - radius, hi = center[k] + radius;
        if (lo < box->lo[k]) box->lo[k] = lo;
        if (hi > box->hi[k]) box->hi[k] = hi;
    }
}

static void box_add(box3 *box, const box3 *other) {
    for (int k = 0; k < 3; ++k) {
        if (other->lo[k] < box->lo[k]) box->lo[k] = other->lo[k];
        if (other->hi[k] > box->hi[k]) box->hi[k] = other->hi[k];
    }
}

static double box_area(const box3 *box) {
    double x = box->hi[0] - box->lo[0], y = box->hi[1] - box->lo[1], z = box->hi[2] - box->lo[2];
    if (!(x >= 0.0)) return 0.0; /* empty */
    return x * y + y * z + z * x;
}

static void swap_prims(prim *a, prim *b) {
    prim swap = *a;
    *a = *b;
    *b = swap;
}

/* Object median along the widest centroid axis (deep ranges only; rare). */
static int64_t median_split(builder *b, int64_t begin, int64_t end, int axis) {
    int64_t mid = begin + (end - begin) / 2;
    /* selection by repeated partition around a pivot (Hoare's quickselect) */
    int64_t lo = begin, hi = end - 1;
    while (lo < hi) {
        double pivot = b->prims[lo + (hi - lo) / 2].center[axis];
        int64_t i = lo, j = hi;
        while (i <= j) {
            while (b->prims[i].center[axis] < pivot) ++i;
            while (b->prims[j].center[axis] > pivot) --j;
            if (i <= j) {
                swap_prims(&b->prims[i], &b->prims[j]);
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

/* Split [begin, end) in two by binned SAH over sphere centres; returns the first index
 * of the right part. */
static int64_t split_range(builder *b, int64_t begin, int64_t end, int32_t depth) {
    double cmin[3] = {INFINITY, INFINITY, INFINITY}, cmax[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int64_t i = begin; i < end; ++i) {
        const double *c = b->prims[i].center;
        for (int k = 0; k < 3; ++k) {
            if (c[k] < cmin[k]) cmin[k] = c[k];
            if (c[k] > cmax[k]) cmax[k] = c[k];
        }
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (cmax[k] - cmin[k] > cmax[axis] - cmin[axis]) axis = k;
    double extent = cmax[axis] - cmin[axis];
    if (!(extent > 0.0) || !isfinite(extent)) return begin + (end - begin) / 2;
    if (depth >= CG_SAH_DEPTH) return median_split(b, begin, end, axis);
    double scale = CG_BINS / extent * (1.0 - 1e-9);
    int64_t counts[CG_BINS] = {0};
    box3 bins[CG_BINS];
    for (int i = 0; i < CG_BINS; ++i) box_empty(&bins[i]);
    for (int64_t i = begin; i < end; ++i) {
        const prim *p = &b->prims[i];
        int bin = (int)((p->center[axis] - cmin[axis]) * scale);
        if (bin >= CG_BINS) bin = CG_BINS - 1;
        if (bin < 0) bin = 0;
        counts[bin] += 1;
        box_add(&bins[bin], &p->box);
    }
    double right_area[CG_BINS];
    int64_t right_count[CG_BINS];
    box3 acc;
    box_empty(&acc);
    int64_t count = 0;
    for (int i = CG_BINS - 1; i > 0; --i) {
        box_add(&acc, &bins[i]);
        count += counts[i];
        right_area[i] = box_area(&acc);
        right_count[i] = count;
    }
    box_empty(&acc);
    count = 0;
    double best_cost = INFINITY;
    int best = -1;
    for (int i = 0; i < CG_BINS - 1; ++i) {
        box_add(&acc, &bins[i]);
        count += counts[i];
        if (count == 0 || right_count[i + 1] == 0) continue;
        double cost = box_area(&acc) * (double)count + right_area[i + 1] * (double)right_count[i + 1];
        if (cost < best_cost) {
            best_cost = cost;
            best = i;
        }
    }
    if (best < 0) return median_split(b, begin, end, axis);
    int64_t i = begin, j = end - 1;
    while (i <= j) {
        int bin = (int)((b->prims[i].center[axis] - cmin[axis]) * scale);
        if (bin >= CG_BINS) bin = CG_BINS - 1;
        if (bin <= best) {
            ++i;
        } else {
            swap_prims(&b->prims[i], &b->prims[j]);
            --j;
        }
    }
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
    return b->node_count++;
}

static void set_child_box(cg_node *node, int slot, const box3 *box) {
    for (int k = 0; k < 3; ++k) {
        node->box[k][slot] = round_down(box->lo[k]);
        node->box[k + 3][slot] = round_up(box->hi[k]);
    }
}

/* The padded box of the spheres [begin, end) in build order. */
static void range_box(const builder *b, int64_t begin, int64_t end, box3 *box) {
    box_empty(box);
    for (int64_t i = begin; i < end; ++i) box_add(box, &b->prims[i].box);
}

static int64_t build_node(builder *b, int64_t begin, int64_t end, int32_t depth) {
    if (depth + 1 > b->depth) b->depth = depth + 1;
    int64_t starts[CG_BVH_WIDTH + 1] = {begin, end};
    int clusters = 1;
    while (clusters < CG_BVH_WIDTH) {
        int widest = -1;
        for (int i = 0; i < clusters; ++i) {
            int64_t size = starts[i + 1] - starts[i];
            if (size > CG_LEAF_TARGET && (widest < 0 || size > starts[widest + 1] - starts[widest]))
                widest = i;
        }
        if (widest < 0) break;
        int64_t mid = split_range(b, starts[widest], starts[widest + 1], depth);
        memmove(&starts[widest + 2], &starts[widest + 1], sizeof(int64_t) * (size_t)(clusters - widest));
        starts[widest + 1] = mid;
        ++clusters;
    }
    int64_t index = new_node(b);
    if (index < 0) return -1;
    for (int slot = 0; slot < CG_BVH_WIDTH; ++slot) {
        b->nodes[index].child[slot] = CG_EMPTY;
        for (int k = 0; k < 3; ++k) {
            b->nodes[index].box[k][slot] = INFINITY;
            b->nodes[index].box[k + 3][slot] = -INFINITY;
        }
    }
    for (int slot = 0; slot < clusters; ++slot) {
        int64_t first = starts[slot], last = starts[slot + 1];
        box3 box;
        range_box(b, first, last, &box);
        uint32_t child;
        if (last - first <= CG_LEAF_MAX && (last - first <= CG_LEAF_TARGET || clusters == 1)) {
            child = CG_LEAF | (uint32_t)(first << 3) | (uint32_t)(last - first - 1);
        } else {
            int64_t inner = build_node(b, first, last, depth + 1);
            if (inner < 0) return -1;
            child = (uint32_t)inner;
        }
        set_child_box(&b->nodes[index], slot, &box);
        b->nodes[index].child[slot] = child;
    }
    return index;
}

cg_bvh *cg_bvh_build(int64_t m, const double *centers, const double *radii) {
    if (m < 1 || m >= (1 << 28) || !centers || !radii) return NULL;
    cg_bvh *bvh = calloc(1, sizeof(cg_bvh));
    builder b = {malloc(sizeof(prim) * (size_t)m), NULL, 0, 0, 0, 0};
    if (!bvh || !b.prims) goto fail;
    for (int64_t i = 0; i < m; ++i) {
        prim *p = &b.prims[i];
        memcpy(p->center, centers + 3 * i, sizeof(double) * 3);
        p->radius = radii[i];
        p->id = (uint32_t)i;
        double size = fmax(fmax(fabs(p->center[0]), fabs(p->center[1])), fabs(p->center[2])) + p->radius;
        box_empty(&p->box);
        box_add_sphere(&p->box, p->center, p->radius + CG_BOX_PAD * size);
    }
    if (build_node(&b, 0, m, 0) < 0 || b.failed || b.depth > CG_DEPTH_MAX) goto fail;
    bvh->spheres = malloc(sizeof(cg_sphere) * (size_t)m);
    bvh->index = malloc(sizeof(int32_t) * (size_t)m);
    if (!bvh->spheres || !bvh->index) goto fail;
    for (int64_t i = 0; i < m; ++i) {
        memcpy(bvh->spheres[i].center, b.prims[i].center, sizeof(double) * 3);
        bvh->spheres[i].radius = b.prims[i].radius;
        bvh->index[i] = (int32_t)b.prims[i].id;
    }
    free(b.prims);
    cg_node *shrunk = realloc(b.nodes, sizeof(cg_node) * (size_t)b.node_count);
    bvh->nodes = shrunk ? shrunk : b.nodes;
    bvh->node_count = b.node_count;
    bvh->sphere_count = m;
    bvh->depth = b.depth;
    return bvh;
fail:
    free(b.prims);
    free(b.nodes);
    if (bvh) {
        free(bvh->spheres);
        free(bvh->index);
        free(bvh);
    }
    return NULL;
}

void cg_bvh_free(cg_bvh *bvh) {
    if (!bvh) return;
    free(bvh->nodes);
    free(bvh->spheres);
    free(bvh->index);
    free(bvh);
}

int64_t cg_bvh_bytes(const cg_bvh *bvh) {
    if (!bvh) return 0;
    return (int64_t)sizeof(cg_bvh) + bvh->node_count * (int64_t)sizeof(cg_node) +
           bvh->sphere_count * (int64_t)(sizeof(cg_sphere) + sizeof(int32_t));
}

int64_t cg_bvh_sphere_count(const cg_bvh *bvh) { return bvh ? bvh->sphere_count : 0; }

/* --- traversal ----------------------------------------------------------------------- */

#ifdef CG_PROFILE
/* Profiling builds only (-DCG_PROFILE): nodes and pairs visited, summed over rays. */
static _Atomic int64_t profile_nodes, profile_pairs;
CG_API void cg_profile_counts(int64_t *nodes, int64_t *pairs) {
    *nodes = profile_nodes;
    *pairs = profile_pairs;
    profile_nodes = profile_pairs = 0;
}
#define PROFILE(counter, amount) (counter += (amount))
#else
#define PROFILE(counter, amount) ((void)0)
#endif

/* The ray's slab set-up, in float32: per axis the near and far plane rows of a node's
 * boxes, the origin coordinate to subtract from each (widened by the pad toward each
 * plane, then rounded to float away from the box), and 1/d rounded to float. */
typedef struct {
    int near_plane[3], far_plane[3];
    float near_origin[3], far_origin[3], inverse[3];
} slab_ray;

/* A slab parameter computed in float32 is (plane - origin) * (1/d) with three roundings
 * (the subtraction, 1/d, the product): within a factor (1 +- 2^-24)^3 of the exact one.
 * Entries are scaled down and exits up by SLAB_WIDEN (> 3 * 2^-24 relative), and moved
 * by SLAB_ABSOLUTE for results that underflow. */
#define SLAB_WIDEN 4.76837158203125e-07f /* 2^-21 */
#define SLAB_ABSOLUTE 1e-30f

static CG_INLINE void slab_setup(const double *o, const double *d, slab_ray *ray) {
    double size = fmax(fmax(fabs(o[0]), fabs(o[1])), fabs(o[2]));
    double pad = CG_BOX_PAD * size;
    for (int k = 0; k < 3; ++k) {
        double inverse = 1.0 / d[k];
        /* the float 1/d carries its own rounding, covered by SLAB_WIDEN */
        ray->inverse[k] = (float)(fabs(inverse) > FLT_MAX ? copysign(INFINITY, inverse) : inverse);
        if (!signbit(inverse)) {
            /* near plane lo: t = (lo - o) / d is smallest for the largest o */
            ray->near_plane[k] = k;
            ray->far_plane[k] = k + 3;
            ray->near_origin[k] = round_up(o[k] + pad);
            ray->far_origin[k] = round_down(o[k] - pad);
        } else {
            ray->near_plane[k] = k + 3;
            ray->far_plane[k] = k;
            ray->near_origin[k] = round_down(o[k] - pad);
            ray->far_origin[k] = round_up(o[k] + pad);
        }
    }
}

/* Slab test of a node's four boxes: the entry t of each child in t_near[] and a bit
 * mask of the children whose interval meets [t_min, t_limit] (float bounds rounded
 * outward). NaN (0 * inf, a ray on a slab's plane) never culls. */
static CG_INLINE unsigned slab_test(const cg_node *node, const slab_ray *ray, float t_min,
                                 float t_limit, float *t_near) {
    float near[CG_BVH_WIDTH], far[CG_BVH_WIDTH];
    for (int c = 0; c < CG_BVH_WIDTH; ++c) {
        near[c] = t_min;
        far[c] = t_limit;
    }
    for (int k = 0; k < 3; ++k) {
        const float *near_plane = node->box[ray->near_plane[k]];
        const float *far_plane = node->box[ray->far_plane[k]];
        float inverse = ray->inverse[k], near_origin = ray->near_origin[k],
              far_origin = ray->far_origin[k];
        for (int c = 0; c < CG_BVH_WIDTH; ++c) {
            float entry = (near_plane[c] - near_origin) * inverse;
            float exit = (far_plane[c] - far_origin) * inverse;
            entry = entry * (entry > 0.0f ? 1.0f - SLAB_WIDEN : 1.0f + SLAB_WIDEN) - SLAB_ABSOLUTE;
            exit = exit * (exit > 0.0f ? 1.0f + SLAB_WIDEN : 1.0f - SLAB_WIDEN) + SLAB_ABSOLUTE;
            near[c] = entry > near[c] ? entry : near[c];
            far[c] = exit < far[c] ? exit : far[c];
        }
    }
    unsigned mask = 0;
    for (int c = 0; c < CG_BVH_WIDTH; ++c) {
        t_near[c] = near[c];
        mask |= (unsigned)(near[c] <= far[c]) << c;
    }
    return mask;
}

/* The textbook discriminant b'^2 - a (|f|^2 - r^2) of a pair, compared with a margin of
 * 1e-10 a (|f|^2 + r^2) (a million times the rounding of either it or the exact
 * kernel's Delta): false means the exact kernel cannot report a hit. Non-finite terms
 * never cull. */
static CG_INLINE int may_hit(const double *f, const double *d, double a, double r) {
    double b = (f[0] * d[0] + f[1] * d[1]) + f[2] * d[2];
    double ff = (f[0] * f[0] + f[1] * f[1]) + f[2] * f[2];
    double rr = r * r;
    double bound = (ff - rr) - 1e-10 * (ff + rr);
    return !(b * b < a * bound) || !isfinite(bound);
}

static CG_INLINE double leaf_t(const cg_bvh *bvh, int64_t s, const double *o, const double *d,
                            double a, double t_min, double t_max, const cg_offset *offsets) {
    const cg_sphere *sphere = &bvh->spheres[s];
    if (offsets) {
        if (!may_hit(offsets[s].f, d, a, sphere->radius)) return INFINITY;
        return cg_pair_hit_t_offset(offsets[s].f, offsets[s].c, d, sphere->radius, t_min, t_max);
    }
    double f[3] = {o[0] - sphere->center[0], o[1] - sphere->center[1], o[2] - sphere->center[2]};
    if (!may_hit(f, d, a, sphere->radius)) return INFINITY;
    return cg_pair_hit_t(o, d, sphere->center, sphere->radius, t_min, t_max);
}

/* The children of a tested node that the ray enters, nearest first: count and order.
 * (Branch-free sorting networks were measured: 10 % faster on incoherent rays, 50 %
 * slower on camera rays, whose branches predict well.) */
static CG_INLINE int sort_hits(unsigned mask, const float *t_near, int *order) {
    int hits = 0;
    for (int c = 0; c < CG_BVH_WIDTH; ++c) {
        if (!(mask >> c & 1)) continue;
        int at = hits++;
        while (at > 0 && t_near[order[at - 1]] > t_near[c]) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = c;
    }
    return hits;
}

void cg_bvh_trace_nearest(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                          double t_max, const cg_offset *offsets, double *best_t,
                          int64_t *best_index) {
    slab_ray ray;
    slab_setup(o, d, &ray);
    double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    float t_low = round_down(t_min);
    struct {
        uint32_t node;
        float t;
    } stack[CG_STACK_MAX];
    int64_t top = 0;
    uint32_t node = 0;
    double limit = *best_t < t_max ? *best_t : t_max;
    float limit_up = round_up(limit);
    for (;;) {
        if (node & CG_LEAF) {
            int64_t first = (node & ~CG_LEAF) >> 3, count = (node & 7) + 1;
            PROFILE(profile_pairs, count);
            for (int64_t s = first; s < first + count; ++s)
                cg_merge_hit(leaf_t(bvh, s, o, d, a, t_min, t_max, offsets), bvh->index[s], best_t,
                             best_index);
            if (*best_t < limit) {
                limit = *best_t;
                limit_up = round_up(limit);
            }
        } else {
            const cg_node *inner = &bvh->nodes[node];
            float t_near[CG_BVH_WIDTH];
            PROFILE(profile_nodes, 1);
            unsigned mask = slab_test(inner, &ray, t_low, limit_up, t_near);
            if (mask) {
                int order[CG_BVH_WIDTH];
                int hits = sort_hits(mask, t_near, order);
                for (int h = hits - 1; h > 0; --h) {
                    stack[top].node = inner->child[order[h]];
                    stack[top++].t = t_near[order[h]];
                }
                node = inner->child[order[0]];
                continue;
            }
        }
        /* the nearest waiting node that can still hold a hit at t <= limit */
        while (top > 0 && stack[top - 1].t > limit) --top;
        if (top == 0) return;
        node = stack[--top].node;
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
        if (leaf_t(ray->bvh, s, ray->o, ray->d, ray->a, ray->t_min, ray->t_max, NULL) < INFINITY)
            return 1;
    return 0;
}

int cg_bvh_trace_any(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                     double t_max) {
    any_ray ray = {bvh, o, d, (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2], t_min, t_max};
    return visit_leaves(bvh, o, d, t_min, t_max, leaf_any, &ray);
}

void cg_bvh_visit(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                  double t_max, cg_leaf_fn visit, void *context) {
    visit_leaves(bvh, o, d, t_min, t_max, visit, context);
}

/* --- entry points -------------------------------------------------------------------- */

typedef struct {
    const cg_bvh *bvh;
    const double *origins, *directions, *t_min, *t_max;
    const cg_offset *offsets;
    double *t_out;
    int64_t *index_out;
    uint8_t *occluded_out;
} trace_job;

static void nearest_block(void *context, int64_t begin, int64_t end) {
    const trace_job *job = context;
    for (int64_t i = begin; i < end; ++i) {
        double best_t = INFINITY;
        int64_t best_index = -1;
        cg_bvh_trace_nearest(job->bvh, job->origins + 3 * i, job->directions + 3 * i,
                             job->t_min[i], job->t_max[i], job->offsets, &best_t, &best_index);
        job->t_out[i] = best_t;
        job->index_out[i] = best_index;
    }
}

static void occluded_block(void *context, int64_t begin, int64_t end) {
    const trace_job *job = context;
    for (int64_t i = begin; i < end; ++i)
        job->occluded_out[i] = (uint8_t)cg_bvh_trace_any(
            job->bvh, job->origins + 3 * i, job->directions + 3 * i, job->t_min[i], job->t_max[i]);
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
        job->offsets[s].c = cg_offset_and_c(job->origin, sphere->center, sphere->radius,
                                            job->offsets[s].f);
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

int32_t cg_bvh_nearest(const cg_bvh *bvh, int64_t n, const double *origins,
                       const double *directions, const double *t_min, const double *t_max,
                       int32_t shared_origin, double *t_out, int64_t *index_out,
                       int32_t threads) {
    int32_t status = check_trace(bvh, n, origins, directions, t_min, t_max, t_out, index_out);
    if (status != CG_OK || n == 0) return status;
    cg_offset *offsets = NULL;
    if (shared_origin) {
        offsets = malloc(sizeof(cg_offset) * (size_t)bvh->sphere_count);
        if (!offsets) return CG_ERR_MEMORY;
        cg_bvh_offsets(bvh, origins, offsets, threads);
    }
    trace_job job = {bvh, origins, directions, t_min, t_max, offsets, t_out, index_out, NULL};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, nearest_block, &job);
    free(offsets);
    return CG_OK;
}

int32_t cg_bvh_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                        const double *directions, const double *t_min, const double *t_max,
                        uint8_t *occluded_out, int32_t threads) {
    int32_t status = check_trace(bvh, n, origins, directions, t_min, t_max, occluded_out,
                                 occluded_out);
    if (status != CG_OK || n == 0) return status;
    trace_job job = {bvh, origins, directions, t_min, t_max, NULL, NULL, NULL, occluded_out};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, occluded_block, &job);
    return CG_OK;
}
