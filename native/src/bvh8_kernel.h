/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh8_kernel.h: single-ray traversals of the 8-wide tree (cg_node8) with 256-bit
 * vectors, written once and compiled per x86-64 variant: bvh8_avx2.c and bvh8_avx512.c
 * include it inside a `#pragma clang attribute` that gives every function here their
 * target, with BVH8_VARIANT naming the kernels' table (cg_bvh8_avx2, cg_bvh8_avx512).
 *
 * The design follows the published single-ray wide-BVH work, re-derived here (no code
 * copied): all eight slab tests of a node in one pass over eight float32 lanes (Áfra,
 * "Faster Incoherent Ray Traversal Using 8-Wide AVX Instructions", 2013), and the
 * order of the hit children computed without data-dependent branches, in the spirit of
 * Fuetterling, Lojewski, Pfreundt and Ebert ("Accelerated Single Ray Tracing for Wide
 * Vector Units", HPG 2017): each child's entry t becomes a sortable 32-bit key with its
 * slot in the low 3 bits, the least key (three min steps over the lanes) names the
 * child visited next, and the other hit children go onto the stack with their keys in
 * one permute and one store each, their order from a table of the 256 masks. A full
 * bitonic sort of the eight keys, pushing them far to near, measured 3-4 % slower than
 * this nearest-first order (the keys still drop every waiting child beyond the nearest
 * hit). Occlusion and every-hit queries keep no keys: any order serves them. On trees
 * of up to half a million spheres, hit children that are leaves are tested in the
 * node's own step, so only inner children are stacked. Leaves cull four spheres at
 * once in float64 lanes with the scalar cull's operations in the scalar order (so the
 * same spheres survive), then, where one survives, run the exact pair arithmetic of
 * sphere_pair.h in the same four lanes, each lane every operation of the scalar
 * sequence and its branches as selections (no call, no loop over the survivors; 1-2 %
 * faster than the scalar arithmetic per survivor): the results are those of the 4-wide
 * traversal and of numpy, bit for bit.
 *
 * A run of rays (nearest_run8, occluded_run8) keeps RAYS_IN_FLIGHT of them walking at
 * once on one thread (walk8): each round first tests the nodes of all the walks (node
 * load, slab test, order of the children: no data-dependent branch), then acts on each
 * (its leaves, the push, the pop), so the core overlaps the rays' dependency chains and
 * a mispredicted branch of one ray does not throw away the others' node tests; a ray
 * that finishes hands its slot to the run's next ray. There every hit child goes onto
 * the stack, the nearest last, and the pop takes it: no branch on how many children
 * were hit (with the jump to a single hit child, the most mispredicted branches of the
 * one-ray loop). A ray walking alone (traverse8: single rays, shared-origin terms,
 * visits) keeps that loop, which goes straight to the nearest child: without other
 * rays' work the pop's wait for the push costs more (30 % on single rays). Each ray
 * runs exactly its own operations: the results are those of one ray at a time.
 *
 * Exactness of the slab test as in bvh.c, with the widening moved out of the loop: the
 * boxes are the 4-wide tree's (padded, rounded outward) padded again by CG_NODE8_PAD
 * (bvh.h), the ray's origin is widened by as much more and rounded away from each
 * plane, which covers the three roundings of each slab parameter, so entries and exits
 * need no widening per node, only 2 SLAB_ABSOLUTE (slab.h) for underflow. An empty slot
 * (+inf lows, -inf highs) gives entry +inf and exit -inf for every finite origin and
 * every direction, so it never passes.
 */
#ifndef BVH8_VARIANT
#error "bvh8_kernel.h is compiled through bvh8_avx2.c or bvh8_avx512.c"
#endif

#define KERNEL_INLINE inline __attribute__((always_inline))

#include "pair_lanes.h"

typedef struct {
    int near_plane[3], far_plane[3];
    __m256 near_origin[3], far_origin[3], inverse[3];
} ray8;

/* Trees over fewer spheres test the hit leaves of a node in the node's step, and do not
 * prefetch: measured faster on 1,000 and 100,000 spheres (occlusion 13 % at 100,000),
 * 2-3 % slower on a million, whose leaves wait on the stack, prefetched. */
#define LEAVES_AT_ONCE_MAX (1 << 19)

/* Deepest 8-wide path times seven waiting siblings, plus the eight lanes one push
 * stores. Each 8-wide level goes down at least one of the build's binary splits
 * (bvh8_build.c), of which a 4-wide level has three, so the 4-wide tree's depth bound
 * times three bounds the 8-wide depth. */
#define STACK8_MAX (7 * (CG_BVH_WIDTH - 1) * CG_DEPTH_MAX + 16)

enum { MODE_NEAREST, MODE_ANY, MODE_VISIT };

/* cg_slab_setup (slab.h) in the lanes of one vector, x, y, z (lane 3 idle): 1/d rounded
 * to float (beyond the float range it becomes infinite), the origin widened by the pad
 * and CG_NODE8_PAD of its largest coordinate toward each plane and rounded outward as
 * float_at_or_above / float_at_or_below do, the near plane chosen by the sign of 1/d. */
static KERNEL_INLINE void ray8_setup(const double *o, const double *d, ray8 *ray) {
    __m256d origin = _mm256_setr_pd(o[0], o[1], o[2], 0.0);
    __m256d direction = _mm256_setr_pd(d[0], d[1], d[2], 1.0);
    __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    __m256d size = _mm256_and_pd(origin, magnitude);
    double largest = fmax(fmax(size[0], size[1]), size[2]);
    __m256d pad = _mm256_set1_pd((CG_BOX_PAD + CG_NODE8_PAD) * largest);
    __m256d inverse = _mm256_div_pd(_mm256_set1_pd(1.0), direction);
    __m256d above = at_or_above4(_mm256_add_pd(origin, pad));
    __m256d below = at_or_below4(_mm256_sub_pd(origin, pad));
    __m128 inverse_f = _mm256_cvtpd_ps(inverse);
    __m128 above_f = _mm256_cvtpd_ps(above), below_f = _mm256_cvtpd_ps(below);
    __m128 negative = _mm_castsi128_ps(_mm_srai_epi32(_mm_castps_si128(inverse_f), 31));
    __m128 near = _mm_blendv_ps(above_f, below_f, negative);
    __m128 far = _mm_blendv_ps(below_f, above_f, negative);
    unsigned signs = (unsigned)_mm_movemask_ps(inverse_f);
    float near_lanes[4], far_lanes[4], inverse_lanes[4];
    _mm_storeu_ps(near_lanes, near);
    _mm_storeu_ps(far_lanes, far);
    _mm_storeu_ps(inverse_lanes, inverse_f);
    for (int k = 0; k < 3; ++k) {
        int is_negative = signs >> k & 1;
        ray->near_plane[k] = k + 3 * is_negative;
        ray->far_plane[k] = k + 3 - 3 * is_negative;
        ray->near_origin[k] = _mm256_set1_ps(near_lanes[k]);
        ray->far_origin[k] = _mm256_set1_ps(far_lanes[k]);
        ray->inverse[k] = _mm256_set1_ps(inverse_lanes[k]);
    }
}

/* The signed-integer image of a float that orders as the float does. */
static KERNEL_INLINE __m256i sortable(__m256 t) {
    __m256i bits = _mm256_castps_si256(t);
    return _mm256_xor_si256(bits, _mm256_and_si256(_mm256_srai_epi32(bits, 31),
                                                   _mm256_set1_epi32(0x7FFFFFFF)));
}

static KERNEL_INLINE int32_t sortable_one(float t) {
    int32_t bits;
    memcpy(&bits, &t, sizeof bits);
    return bits ^ ((bits >> 31) & 0x7FFFFFFF);
}

/* The slab test of a node's eight boxes: each child's entry t (clipped to t_min, less
 * 2 SLAB_ABSOLUTE) in *entry_out, the lanes whose interval meets [t_min, t_limit] in
 * *meets_out (all bits set) and their mask as the result. No widening of the entries
 * and exits: the node's padded boxes and the ray's padded origin cover the roundings
 * (CG_NODE8_PAD, bvh.h); what underflows is covered by the 2 SLAB_ABSOLUTE. maxps/minps
 * keep their second operand where the first is NaN, so a NaN parameter (0 * inf) never
 * culls. */
static KERNEL_INLINE unsigned slab8(const cg_node8 *node, const ray8 *ray, __m256 t_min,
                                    __m256 t_limit, __m256 *entry_out, __m256 *meets_out) {
    __m256 entry = _mm256_set1_ps(-INFINITY), exit = _mm256_set1_ps(INFINITY);
    for (int k = 0; k < 3; ++k) {
        __m256 near = _mm256_sub_ps(_mm256_load_ps(node->box[ray->near_plane[k]]),
                                    ray->near_origin[k]);
        __m256 far = _mm256_sub_ps(_mm256_load_ps(node->box[ray->far_plane[k]]),
                                   ray->far_origin[k]);
        entry = _mm256_max_ps(_mm256_mul_ps(near, ray->inverse[k]), entry);
        exit = _mm256_min_ps(_mm256_mul_ps(far, ray->inverse[k]), exit);
    }
    entry = _mm256_sub_ps(_mm256_max_ps(entry, t_min), _mm256_set1_ps(2.0f * SLAB_ABSOLUTE));
    exit = _mm256_min_ps(exit, t_limit);
    *entry_out = entry;
    *meets_out = _mm256_cmp_ps(entry, exit, _CMP_LE_OQ);
    return (unsigned)_mm256_movemask_ps(*meets_out);
}

/* The slot of the least of eight keys (the slot is in each key's low 3 bits): the
 * minimum over the lanes in three steps, no branch. */
static KERNEL_INLINE int nearest_slot(__m256i keys) {
    __m256i least = _mm256_min_epi32(keys, _mm256_shuffle_epi32(keys, _MM_SHUFFLE(2, 3, 0, 1)));
    least = _mm256_min_epi32(least, _mm256_shuffle_epi32(least, _MM_SHUFFLE(1, 0, 3, 2)));
    least = _mm256_min_epi32(least, _mm256_permute2x128_si256(least, least, 1));
    return _mm256_cvtsi256_si32(least) & 7;
}

/* The slots set in an 8-bit mask, in ascending order, 3 bits each (the k-th set slot
 * at bits 3k..3k+2): a table of the 256 masks, made by the preprocessor. */
#define POP8(x)                                                                              \
    (((x) & 1) + ((x) >> 1 & 1) + ((x) >> 2 & 1) + ((x) >> 3 & 1) + ((x) >> 4 & 1) +        \
     ((x) >> 5 & 1) + ((x) >> 6 & 1) + ((x) >> 7 & 1))
#define PACK_SLOT(m, b) (((m) >> (b) & 1) ? (uint32_t)(b) << (3 * POP8((m) & ((1u << (b)) - 1))) : 0u)
#define PACK(m)                                                                              \
    (PACK_SLOT(m, 0) | PACK_SLOT(m, 1) | PACK_SLOT(m, 2) | PACK_SLOT(m, 3) | PACK_SLOT(m, 4) | \
     PACK_SLOT(m, 5) | PACK_SLOT(m, 6) | PACK_SLOT(m, 7))
#define PACK8(m)                                                                             \
    PACK(m), PACK(m + 1), PACK(m + 2), PACK(m + 3), PACK(m + 4), PACK(m + 5), PACK(m + 6),    \
        PACK(m + 7)
#define PACK64(m) PACK8(m), PACK8(m + 8), PACK8(m + 16), PACK8(m + 24), PACK8(m + 32),        \
                  PACK8(m + 40), PACK8(m + 48), PACK8(m + 56)
static const uint32_t set_slots[256] = {PACK64(0u), PACK64(64u), PACK64(128u), PACK64(192u)};

/* Four spheres of a leaf from `first` (the array has slack past its end) as lanes:
 * centre x, y, z and radius. */
static KERNEL_INLINE void load_spheres4(const cg_sphere *spheres, __m256d *x, __m256d *y,
                                        __m256d *z, __m256d *r) {
    __m256d s0 = _mm256_loadu_pd(&spheres[0].center[0]);
    __m256d s1 = _mm256_loadu_pd(&spheres[1].center[0]);
    __m256d s2 = _mm256_loadu_pd(&spheres[2].center[0]);
    __m256d s3 = _mm256_loadu_pd(&spheres[3].center[0]);
    __m256d xz01 = _mm256_unpacklo_pd(s0, s1), yr01 = _mm256_unpackhi_pd(s0, s1);
    __m256d xz23 = _mm256_unpacklo_pd(s2, s3), yr23 = _mm256_unpackhi_pd(s2, s3);
    *x = _mm256_permute2f128_pd(xz01, xz23, 0x20);
    *z = _mm256_permute2f128_pd(xz01, xz23, 0x31);
    *y = _mm256_permute2f128_pd(yr01, yr23, 0x20);
    *r = _mm256_permute2f128_pd(yr01, yr23, 0x31);
}

typedef struct {
    const cg_bvh *bvh;
    const double *o, *d;
    double a, t_min, t_max;
    const cg_offset *offsets;
    double *best_t;
    int64_t *best_index;
    __m256d o_lanes[3], d_lanes[3], a_lanes;
} leaf_ray;

/* `x` where `use` is set, else `y` (lane by lane). */
static KERNEL_INLINE __m256d pick4(__m256d use, __m256d x, __m256d y) {
    return _mm256_blendv_pd(y, x, use);
}

/* cg_pair_hit_t (sphere_pair.h) for four spheres (x, y, z, r lanes) and one ray, every
 * operation of the scalar sequence in each lane, the branches as selections: the nearest
 * t in [t_min, t_max] per lane, or +inf. */
static KERNEL_INLINE __m256d pair_hit_t4(const leaf_ray *ray, __m256d x, __m256d y, __m256d z,
                                         __m256d r) {
    const __m256d zero = _mm256_setzero_pd();
    __m256d center[3] = {x, y, z}, f[3], t_q, t_c;
    __m256d c = offset_and_c4(ray->o_lanes, center, r, f);
    __m256d delta = roots4(f, c, ray->d_lanes, ray->a_lanes, r, &t_q, &t_c);
    /* cg_np_min2 / cg_np_max2: a NaN in t_q wins, then one in t_c */
    __m256d nan_q = _mm256_cmp_pd(t_q, t_q, _CMP_UNORD_Q);
    __m256d nan_c = _mm256_cmp_pd(t_c, t_c, _CMP_UNORD_Q);
    __m256d t_near = pick4(_mm256_cmp_pd(t_q, t_c, _CMP_LE_OQ), t_q, t_c);
    __m256d t_far = pick4(_mm256_cmp_pd(t_q, t_c, _CMP_GE_OQ), t_q, t_c);
    t_near = pick4(nan_q, t_q, pick4(nan_c, t_c, t_near));
    t_far = pick4(nan_q, t_q, pick4(nan_c, t_c, t_far));
    /* pair_hit_t: the near root if in [t_min, t_max], else the far one, else +inf */
    __m256d t_min = _mm256_set1_pd(ray->t_min), t_max = _mm256_set1_pd(ray->t_max);
    __m256d near_in = _mm256_and_pd(_mm256_cmp_pd(t_near, t_min, _CMP_GE_OQ),
                                    _mm256_cmp_pd(t_near, t_max, _CMP_LE_OQ));
    __m256d far_in = _mm256_and_pd(_mm256_cmp_pd(t_far, t_min, _CMP_GE_OQ),
                                   _mm256_cmp_pd(t_far, t_max, _CMP_LE_OQ));
    __m256d none = _mm256_set1_pd(INFINITY);
    __m256d t = pick4(near_in, t_near, pick4(far_in, t_far, none));
    return pick4(_mm256_cmp_pd(delta, zero, _CMP_GE_OQ), t, none);
}

/* Starts loading a child: the four cache lines of a node, or a leaf's first spheres. */
static KERNEL_INLINE void prefetch8(const cg_bvh *bvh, uint32_t child) {
    if (child & CG_LEAF) {
        _mm_prefetch((const char *)&bvh->spheres[(child & ~CG_LEAF) >> 3], _MM_HINT_T0);
        return;
    }
    const char *node = (const char *)&bvh->nodes8[child];
    for (int line = 0; line < 4; ++line) _mm_prefetch(node + 64 * line, _MM_HINT_T0);
}


/* A leaf's spheres [first, first + count) for a nearest (MODE_NEAREST) or any hit
 * (MODE_ANY): merges hits into the best; returns 1 when an any-hit query has its hit. */
static KERNEL_INLINE int leaf8(const leaf_ray *ray, int64_t first, int64_t count, int mode) {
    const cg_bvh *bvh = ray->bvh;
    if (ray->offsets) { /* shared-origin terms, per sphere */
        for (int64_t s = first; s < first + count; ++s) {
            double t = cg_leaf_t(bvh, s, ray->o, ray->d, ray->a, ray->t_min, ray->t_max,
                                 ray->offsets);
            if (t < INFINITY) {
                if (mode == MODE_ANY) return 1;
                cg_merge_hit(t, bvh->index[s], ray->best_t, ray->best_index);
            }
        }
        return 0;
    }
    CG_PROFILE_ADD(cg_profile_pairs, count);
    for (int64_t group = first; group < first + count; group += 4) {
        int64_t left = first + count - group;
        unsigned lanes = left >= 4 ? 0xFu : (1u << left) - 1u;
        __m256d x, y, z, r;
        load_spheres4(&bvh->spheres[group], &x, &y, &z, &r);
        unsigned keep = may_hit4(x, y, z, r, ray->o_lanes, ray->d_lanes, ray->a_lanes) & lanes;
        if (!keep) continue;
        /* the exact arithmetic of the four lanes at once; the lanes the cull dropped (and
         * the slack past the leaf) are not read */
        __m256d t = pair_hit_t4(ray, x, y, z, r);
        unsigned hits = (unsigned)_mm256_movemask_pd(
                            _mm256_cmp_pd(t, _mm256_set1_pd(INFINITY), _CMP_LT_OQ)) &
                        keep;
        if (mode == MODE_ANY) {
            if (hits) return 1;
            continue;
        }
        double lane_t[4];
        _mm256_storeu_pd(lane_t, t);
        for (; hits; hits &= hits - 1) {
            int lane = __builtin_ctz(hits);
            cg_merge_hit(lane_t[lane], bvh->index[group + lane], ray->best_t, ray->best_index);
        }
    }
    return 0;
}

/* The leaf `child` (a tree's child word: first sphere and count) tested for a nearest or
 * any hit (1 when an any-hit query has its hit), or visited (the visit's stop value);
 * else 0. */
static KERNEL_INLINE int hit_leaf(const leaf_ray *leaf, uint32_t child, cg_leaf_fn visit,
                                  void *context, int mode) {
    int64_t first = (child & ~CG_LEAF) >> 3, count = (child & 7) + 1;
    if (mode == MODE_VISIT) return visit(context, first, count);
    return leaf8(leaf, first, count, mode);
}

/* hit_leaf for the leaves of `inner` in the mask `leaves`, in slot order, until one
 * stops the query. */
static KERNEL_INLINE int hit_leaves(const leaf_ray *leaf, const cg_node8 *inner,
                                    unsigned leaves, cg_leaf_fn visit, void *context,
                                    int mode) {
    for (; leaves; leaves &= leaves - 1) {
        int stop = hit_leaf(leaf, inner->child[__builtin_ctz(leaves)], visit, context, mode);
        if (stop) return stop;
    }
    return 0;
}

/* The keys of a node's children for the nearest-hit order: each child's entry t as a
 * sortable key with its slot in the low 3 bits; misses and the leaves tested at once
 * (their slots have the sign bit; `leaves_lanes` is all set where leaves are tested at
 * once) get the largest key. */
static KERNEL_INLINE __m256i child_keys(__m256 entry, __m256 meets, __m256i children,
                                        __m256 leaves_lanes) {
    __m256i keys = _mm256_or_si256(_mm256_andnot_si256(_mm256_set1_epi32(7), sortable(entry)),
                                   _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    __m256 tested = _mm256_and_ps(_mm256_castsi256_ps(children), leaves_lanes);
    __m256 not_inner =
        _mm256_or_ps(_mm256_xor_ps(meets, _mm256_castsi256_ps(_mm256_set1_epi32(-1))), tested);
    return _mm256_castps_si256(_mm256_blendv_ps(
        _mm256_castsi256_ps(keys), _mm256_castsi256_ps(_mm256_set1_epi32(INT32_MAX)), not_inner));
}

/* A permutation of eight lanes from slots packed 3 bits each (set_slots). */
static KERNEL_INLINE __m256i slot_order(uint32_t packed) {
    return _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32((int)packed),
                                              _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21)),
                            _mm256_set1_epi32(7));
}

/* One ray's traversal in progress: its ray in both forms, its limit (the best t found,
 * for a nearest hit, as a float rounded up and as a stack key), its stack and the node
 * it visits next. A run keeps several in flight (RAYS_IN_FLIGHT). */
typedef struct {
    ray8 ray;
    leaf_ray leaf;
    __m256 t_low, limit_lanes;
    double limit;
    int32_t limit_key;
    uint32_t node;
    int64_t top;
    int32_t stack_key[STACK8_MAX];
    uint32_t stack_node[STACK8_MAX];
} walk8;

/* How a tree is walked, the same for each of its rays. */
typedef struct {
    const cg_bvh *bvh;
    unsigned leaves_now;
    __m256 leaves_lanes;
    cg_leaf_fn visit;
    void *context;
} tree8;

static KERNEL_INLINE tree8 tree8_setup(const cg_bvh *bvh, cg_leaf_fn visit, void *context) {
    tree8 tree = {bvh, bvh->sphere_count < LEAVES_AT_ONCE_MAX ? 0xFFu : 0u,
                  _mm256_setzero_ps(), visit, context};
    tree.leaves_lanes = _mm256_castsi256_ps(_mm256_set1_epi32(tree.leaves_now ? -1 : 0));
    return tree;
}

/* The limit lowered to the best t found, where a leaf found a nearer hit. */
static KERNEL_INLINE void lower_limit(walk8 *walk) {
    if (*walk->leaf.best_t < walk->limit) {
        walk->limit = *walk->leaf.best_t;
        float limit_up = round_up(walk->limit);
        walk->limit_lanes = _mm256_set1_ps(limit_up);
        walk->limit_key = sortable_one(limit_up) | 7;
    }
}

static KERNEL_INLINE void walk8_start(walk8 *walk, const cg_bvh *bvh, const double *o,
                                      const double *d, double t_min, double t_max,
                                      const cg_offset *offsets, double *best_t,
                                      int64_t *best_index, int mode) {
    ray8_setup(o, d, &walk->ray);
    double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    walk->leaf = (leaf_ray){bvh, o, d, a, t_min, t_max, offsets, best_t, best_index,
                            {_mm256_set1_pd(o[0]), _mm256_set1_pd(o[1]), _mm256_set1_pd(o[2])},
                            {_mm256_set1_pd(d[0]), _mm256_set1_pd(d[1]), _mm256_set1_pd(d[2])},
                            _mm256_set1_pd(a)};
    walk->t_low = _mm256_set1_ps(float_at_or_below(t_min));
    walk->limit = mode == MODE_NEAREST && *best_t < t_max ? *best_t : t_max;
    float limit_up = float_at_or_above(walk->limit);
    walk->limit_lanes = _mm256_set1_ps(limit_up);
    /* a waiting child is dropped when its key, less its slot bits, exceeds the limit's */
    walk->limit_key = sortable_one(limit_up) | 7;
    walk->top = 0;
    walk->node = 0;
}

/* What walk8_act returns while the ray has more to visit. */
#define WALKING (-1)

/* A walk's inner node tested: its hit leaves (on trees up to LEAVES_AT_ONCE_MAX), and
 * its other hit children as they go onto the stack, nearest last, with their keys. */
typedef struct {
    unsigned leaves;
    int count;
    __m256i children, keys;
} node_test;

/* The first half of a step, without a data-dependent branch: the slab test of the
 * walk's node if it is an inner node, and the order of its hit children. A run tests
 * the nodes of all its walks before it takes any branch on a result, so a mispredicted
 * branch of one ray does not throw away the other rays' node loads and slab tests. */
static KERNEL_INLINE void walk8_test(const tree8 *tree, const walk8 *walk, node_test *test,
                                     int mode) {
    uint32_t node = walk->node;
    if (node & CG_LEAF) return;
    const cg_node8 *inner = &tree->bvh->nodes8[node];
    CG_PROFILE_ADD(cg_profile_nodes, 1);
    __m256 entry, meets;
    unsigned mask = slab8(inner, &walk->ray, walk->t_low, walk->limit_lanes, &entry, &meets);
    __m256i children = _mm256_load_si256((const __m256i *)inner->child);
    /* on trees up to LEAVES_AT_ONCE_MAX, the hit leaves are tested at once (their slots
     * have the sign bit set), nearest or not: that spares the stack and the leaf-or-node
     * branch for them. On larger trees the leaves wait on the stack, prefetched, like the
     * rest */
    test->leaves =
        (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(children)) & mask & tree->leaves_now;
    mask &= ~test->leaves;
    /* the other hit children go onto the stack in slot order in one store, the nearest
     * (for a nearest hit; else the last) last, so the pop takes it next: no branch on
     * how many */
    int count = __builtin_popcount(mask);
    uint32_t order_bits = set_slots[mask];
    __m256i keys = _mm256_setzero_si256();
    if (mode == MODE_NEAREST) {
        keys = child_keys(entry, meets, children, tree->leaves_lanes);
        uint32_t next = (uint32_t)nearest_slot(keys);
        /* (no hit child: next is 7, and nothing is pushed) */
        order_bits = set_slots[mask & ~(1u << next)] | (next << 3 * count >> 3);
    }
    __m256i order = slot_order(order_bits);
    test->count = count;
    test->children = _mm256_permutevar8x32_epi32(children, order);
    test->keys = _mm256_permutevar8x32_epi32(keys, order);
}

/* The second half of a step of the traversal behind every query: nearest hit (the
 * limit shrinks to the best t found), any hit (stops at the first), or every leaf the
 * ray's interval meets (visit). It visits the walk's leaf, or the hit leaves of its
 * tested inner node and pushes its other hit children, then pops the next node:
 * WALKING while the ray goes on, else the query's result (1 for an any hit, a visit's
 * stop value, or 0). */
static KERNEL_INLINE int walk8_act(const tree8 *tree, walk8 *walk, const node_test *test,
                                   int mode) {
    const cg_bvh *bvh = tree->bvh;
    uint32_t node = walk->node;
    int64_t top = walk->top;
    if (node & CG_LEAF) {
        int stop = hit_leaf(&walk->leaf, node, tree->visit, tree->context, mode);
        if (stop) return stop;
        if (mode == MODE_NEAREST) lower_limit(walk);
    } else {
        const cg_node8 *inner = &bvh->nodes8[node];
        unsigned leaves = test->leaves;
        if (leaves) {
            int stop = hit_leaves(&walk->leaf, inner, leaves, tree->visit, tree->context, mode);
            if (stop) return stop;
            if (mode == MODE_NEAREST) lower_limit(walk);
        }
        if (mode == MODE_NEAREST)
            _mm256_storeu_si256((__m256i *)(walk->stack_key + top), test->keys);
        _mm256_storeu_si256((__m256i *)(walk->stack_node + top), test->children);
        /* the waiting children load while the next one is visited (on the largest trees
         * only: see LEAVES_AT_ONCE_MAX) */
        if (!tree->leaves_now)
            for (int64_t j = top; j < top + test->count - 1; ++j)
                prefetch8(bvh, walk->stack_node[j]);
        top += test->count;
    }
    /* the nearest waiting child that can still hold a hit within the limit */
    /* (only a nearest-hit query moves its limit: the others keep every child) */
    while (mode == MODE_NEAREST && top > 0 && walk->stack_key[top - 1] > walk->limit_key) --top;
    walk->top = top;
    if (top == 0) return 0;
    walk->node = walk->stack_node[--walk->top];
    return WALKING;
}

/* The traversal behind every query: nearest hit (the limit shrinks to the best t found),
 * any hit (stops at the first), or every leaf the ray's interval meets (visit). */
static KERNEL_INLINE int traverse8(const cg_bvh *bvh, const double *o, const double *d,
                                   double t_min, double t_max, const cg_offset *offsets,
                                   double *best_t, int64_t *best_index, cg_leaf_fn visit,
                                   void *context, int mode) {
    ray8 ray;
    ray8_setup(o, d, &ray);
    double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    leaf_ray leaf = {bvh, o, d, a, t_min, t_max, offsets, best_t, best_index,
                     {_mm256_set1_pd(o[0]), _mm256_set1_pd(o[1]), _mm256_set1_pd(o[2])},
                     {_mm256_set1_pd(d[0]), _mm256_set1_pd(d[1]), _mm256_set1_pd(d[2])},
                     _mm256_set1_pd(a)};
    __m256 t_low = _mm256_set1_ps(float_at_or_below(t_min));
    double limit = mode == MODE_NEAREST && *best_t < t_max ? *best_t : t_max;
    float limit_up = float_at_or_above(limit);
    __m256 limit_lanes = _mm256_set1_ps(limit_up);
    /* a waiting child is dropped when its key, less its slot bits, exceeds the limit's */
    int32_t limit_key = sortable_one(limit_up) | 7;
    int32_t stack_key[STACK8_MAX];
    uint32_t stack_node[STACK8_MAX];
    int64_t top = 0;
    uint32_t node = 0;
    unsigned leaves_now = bvh->sphere_count < LEAVES_AT_ONCE_MAX ? 0xFFu : 0u;
    /* a node with one hit child goes straight to it, except for occlusion on trees that
     * stay in cache, where the branch costs more than the push and pop (4 % on 1,000
     * spheres; 7 % slower on 100,000) */
    int one_child_jumps = mode != MODE_ANY || bvh->sphere_count >= CG_ORDER_MIN_SPHERES;
    const __m256 leaves_lanes = _mm256_castsi256_ps(_mm256_set1_epi32(leaves_now ? -1 : 0));
    for (;;) {
        if (node & CG_LEAF) {
            int stop = hit_leaf(&leaf, node, visit, context, mode);
            if (stop) return stop;
            if (mode == MODE_NEAREST && *best_t < limit) {
                limit = *best_t;
                limit_up = round_up(limit);
                limit_lanes = _mm256_set1_ps(limit_up);
                limit_key = sortable_one(limit_up) | 7;
            }
        } else {
            const cg_node8 *inner = &bvh->nodes8[node];
            CG_PROFILE_ADD(cg_profile_nodes, 1);
            __m256 entry, meets;
            unsigned mask = slab8(inner, &ray, t_low, limit_lanes, &entry, &meets);
            /* on trees up to LEAVES_AT_ONCE_MAX, the hit leaves are tested at once (their
             * slots have the sign bit set), nearest or not: that spares the stack and
             * the leaf-or-node branch for them; the inner children go on as below. On
             * larger trees the leaves wait on the stack, prefetched, like the rest */
            unsigned leaves = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(
                                  _mm256_load_si256((const __m256i *)inner->child))) &
                              mask & leaves_now;
            if (leaves) {
                mask &= ~leaves;
                int stop = hit_leaves(&leaf, inner, leaves, visit, context, mode);
                if (stop) return stop;
                if (mode == MODE_NEAREST && *best_t < limit) {
                    limit = *best_t;
                    limit_up = round_up(limit);
                    limit_lanes = _mm256_set1_ps(limit_up);
                    limit_key = sortable_one(limit_up) | 7;
                }
            }
            if (mask) {
                if (one_child_jumps && !(mask & (mask - 1))) { /* no order, no stack */
                    node = inner->child[__builtin_ctz(mask)];
                    continue;
                }
                /* else: the nearest goes next (for a nearest hit; else the first),
                 * the others onto the stack in slot order, with their keys, in one store
                 * each; no branch on how many */
                __m256i children = _mm256_load_si256((const __m256i *)inner->child);
                int count = __builtin_popcount(mask), next = __builtin_ctz(mask);
                __m256i keys = _mm256_setzero_si256();
                if (mode == MODE_NEAREST) {
                    keys = child_keys(entry, meets, children, leaves_lanes);
                    next = nearest_slot(keys);
                }
                __m256i order = slot_order(set_slots[mask & ~(1u << next)]);
                if (mode == MODE_NEAREST)
                    _mm256_storeu_si256((__m256i *)(stack_key + top),
                                        _mm256_permutevar8x32_epi32(keys, order));
                _mm256_storeu_si256((__m256i *)(stack_node + top),
                                    _mm256_permutevar8x32_epi32(children, order));
                /* the waiting children load while the next one is visited (on the
                 * largest trees only: see LEAVES_AT_ONCE_MAX) */
                if (!leaves_now)
                    for (int64_t j = top; j < top + count - 1; ++j) prefetch8(bvh, stack_node[j]);
                top += count - 1;
                node = inner->child[next];
                continue;
            }
        }
        /* the nearest waiting child that can still hold a hit within the limit */
        /* (only a nearest-hit query moves its limit: the others keep every child) */
        while (mode == MODE_NEAREST && top > 0 && stack_key[top - 1] > limit_key) --top;
        if (top == 0) return 0;
        node = stack_node[--top];
    }
}

static void trace_nearest8(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                           double t_max, const cg_offset *offsets, double *best_t,
                           int64_t *best_index) {
    traverse8(bvh, o, d, t_min, t_max, offsets, best_t, best_index, NULL, NULL, MODE_NEAREST);
}

static int trace_any8(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                      double t_max) {
    double best_t = INFINITY;
    int64_t best_index = -1;
    return traverse8(bvh, o, d, t_min, t_max, NULL, &best_t, &best_index, NULL, NULL, MODE_ANY);
}

static void visit8(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                   double t_max, cg_leaf_fn visit, void *context) {
    traverse8(bvh, o, d, t_min, t_max, NULL, NULL, NULL, visit, context, MODE_VISIT);
}

/* Rays a run walks at once: 3 measured about 30 % faster than 1 (which pays for the
 * push and pop of the nearest child) on 1,000 spheres, nearest and occlusion, and
 * about as fast as 4; 2 in between. */
#define RAYS_IN_FLIGHT 3

/* Starts the walk of ray `at` of a run (order[at] where order is given): a nearest hit
 * starts from none in t_out and index_out; an any hit keeps no best. Returns the ray. */
static KERNEL_INLINE int64_t start_ray(walk8 *walk, const cg_bvh *bvh, int64_t at,
                                       const int32_t *order, const double *origins,
                                       const double *directions, const double *t_min,
                                       const double *t_max, double *t_out, int64_t *index_out,
                                       int mode) {
    int64_t i = order ? order[at] : at;
    double *best_t = NULL;
    int64_t *best_index = NULL;
    if (mode == MODE_NEAREST) {
        best_t = &t_out[i];
        best_index = &index_out[i];
        *best_t = INFINITY;
        *best_index = -1;
    }
    walk8_start(walk, bvh, origins + 3 * i, directions + 3 * i, t_min[i], t_max[i], NULL,
                best_t, best_index, mode);
    return i;
}

/* The rays [begin, end) of a run (through order[] unless it is NULL), RAYS_IN_FLIGHT
 * at a time, one step of each in turn, so the core overlaps their dependency chains
 * (node load, slab test, branch, next load, and a leaf's float64 arithmetic); a ray
 * that finishes gives its slot to the run's next ray. Each ray runs exactly its own
 * operations, so the results are those of one ray at a time: nearest hits into t_out
 * and index_out, or any hits into occluded_out. */
static KERNEL_INLINE void run8(const cg_bvh *bvh, int64_t begin, int64_t end,
                               const int32_t *order, const double *origins,
                               const double *directions, const double *t_min,
                               const double *t_max, double *t_out, int64_t *index_out,
                               uint8_t *occluded_out, int mode) {
    tree8 tree = tree8_setup(bvh, NULL, NULL);
    walk8 storage[RAYS_IN_FLIGHT], *walks[RAYS_IN_FLIGHT];
    int64_t ray_of[RAYS_IN_FLIGHT];
    int live = 0;
    int64_t at = begin;
    for (; live < RAYS_IN_FLIGHT && at < end; ++live, ++at) {
        walks[live] = &storage[live];
        ray_of[live] = start_ray(walks[live], bvh, at, order, origins, directions, t_min,
                                 t_max, t_out, index_out, mode);
    }
    while (live) {
        node_test tests[RAYS_IN_FLIGHT];
        for (int slot = 0; slot < live; ++slot) walk8_test(&tree, walks[slot], &tests[slot], mode);
        for (int slot = 0; slot < live; ++slot) {
            int result = walk8_act(&tree, walks[slot], &tests[slot], mode);
            if (result == WALKING) continue;
            if (mode == MODE_ANY) occluded_out[ray_of[slot]] = (uint8_t)result;
            if (at < end) {
                ray_of[slot] = start_ray(walks[slot], bvh, at++, order, origins, directions,
                                         t_min, t_max, t_out, index_out, mode);
                continue;
            }
            /* no ray left to start: the last walk in flight takes the slot */
            walk8 *done = walks[slot];
            walks[slot] = walks[--live];
            ray_of[slot] = ray_of[live];
            tests[slot] = tests[live];
            walks[live] = done;
            --slot;
        }
    }
}

static void nearest_run8(const cg_bvh *bvh, int64_t count, const double *origins,
                         const double *directions, const double *t_min, const double *t_max,
                         double *t_out, int64_t *index_out) {
    run8(bvh, 0, count, NULL, origins, directions, t_min, t_max, t_out, index_out, NULL,
         MODE_NEAREST);
}

static void occluded_run8(const cg_bvh *bvh, int64_t begin, int64_t end, const int32_t *order,
                          const double *origins, const double *directions, const double *t_min,
                          const double *t_max, uint8_t *occluded_out) {
    run8(bvh, begin, end, order, origins, directions, t_min, t_max, NULL, NULL, occluded_out,
         MODE_ANY);
}

/* Rows 4k..4k+3 of an (n, 3) array (12 doubles from `rows`) as x, y, z lanes, and back. */
static KERNEL_INLINE void load_rows4(const double *rows, __m256d *x, __m256d *y, __m256d *z) {
    __m256d a = _mm256_loadu_pd(rows), b = _mm256_loadu_pd(rows + 4);
    __m256d c = _mm256_loadu_pd(rows + 8); /* x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3 */
    __m256d p = _mm256_blend_pd(a, b, 0xC);             /* x0 y0 x2 y2 */
    __m256d q = _mm256_blend_pd(b, c, 0xC);             /* y1 z1 y3 z3 */
    __m256d r = _mm256_permute2f128_pd(a, c, 0x21);     /* z0 x1 z2 x3 */
    *x = _mm256_blend_pd(p, r, 0xA);
    *y = _mm256_permute_pd(_mm256_blend_pd(p, q, 0x5), 0x5);
    *z = _mm256_blend_pd(r, q, 0xA);
}

static KERNEL_INLINE void store_rows4(double *rows, __m256d x, __m256d y, __m256d z) {
    __m256d swapped = _mm256_permute_pd(y, 0x5);       /* y1 y0 y3 y2 */
    __m256d r = _mm256_blend_pd(x, z, 0x5);             /* z0 x1 z2 x3 */
    __m256d p = _mm256_blend_pd(x, swapped, 0xA);       /* x0 y0 x2 y2 */
    __m256d q = _mm256_blend_pd(swapped, z, 0xA);       /* y1 z1 y3 z3 */
    _mm256_storeu_pd(rows, _mm256_permute2f128_pd(p, r, 0x20));
    _mm256_storeu_pd(rows + 4, _mm256_permute2f128_pd(q, p, 0x30));
    _mm256_storeu_pd(rows + 8, _mm256_permute2f128_pd(r, q, 0x31));
}

/* The centres of spheres lane[0..3] as x, y, z lanes: each row's three values by a
 * masked load (nothing read past the row), transposed. */
static KERNEL_INLINE void load_centers4(const double *centers, const int64_t *lane,
                                        __m256d *c) {
    const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
    __m256d s0 = _mm256_maskload_pd(centers + 3 * lane[0], xyz);
    __m256d s1 = _mm256_maskload_pd(centers + 3 * lane[1], xyz);
    __m256d s2 = _mm256_maskload_pd(centers + 3 * lane[2], xyz);
    __m256d s3 = _mm256_maskload_pd(centers + 3 * lane[3], xyz);
    __m256d xz01 = _mm256_unpacklo_pd(s0, s1), y01 = _mm256_unpackhi_pd(s0, s1);
    __m256d xz23 = _mm256_unpacklo_pd(s2, s3), y23 = _mm256_unpackhi_pd(s2, s3);
    c[0] = _mm256_permute2f128_pd(xz01, xz23, 0x20);
    c[1] = _mm256_permute2f128_pd(y01, y23, 0x20);
    c[2] = _mm256_permute2f128_pd(xz01, xz23, 0x31);
}

/* labels[lane[k]] in lane k where `hit`, else -1. */
static KERNEL_INLINE __m256i labels4(const int64_t *labels, const int64_t *lane, __m256i hit) {
    __m256i found = _mm256_setr_epi64x(labels[lane[0]], labels[lane[1]], labels[lane[2]],
                                       labels[lane[3]]);
    return _mm256_blendv_epi8(_mm256_set1_epi64x(-1), found, hit);
}

/* cg_write_details (bvh.c, cg_hit_geometry of sphere_pair.h) for four rays at a time in
 * float64 lanes, the same operations in the same order; misses are NaN rows and -1
 * labels (their lanes compute with sphere 0, then are replaced). The centres and labels
 * are loaded lane by lane: four masked row loads and a transpose, and four scalar loads,
 * took 30 % less time in this pass than five gathers on AMD EPYC (perf samples, 1,000
 * spheres, 2^20 rays). The last count % 4 rays go one by one. */
static void details8(const cg_hit_details *details, int64_t begin, int64_t end,
                     const double *origins, const double *directions, const double *t,
                     const int64_t *index) {
    const __m256d sign = _mm256_set1_pd(-0.0), nan = _mm256_set1_pd(NAN);
    const __m256i none = _mm256_set1_epi64x(-1);
    int64_t i = begin;
    for (; i + 4 <= end; i += 4) {
        __m256d o[3], d[3], c[3], point[3], outward[3];
        load_rows4(origins + 3 * i, &o[0], &o[1], &o[2]);
        load_rows4(directions + 3 * i, &d[0], &d[1], &d[2]);
        __m256d ray_t = _mm256_loadu_pd(t + i);
        __m256i chosen = _mm256_loadu_si256((const __m256i *)(index + i));
        __m256i hit = _mm256_cmpgt_epi64(chosen, none);
        int64_t lane[4]; /* the spheres hit; sphere 0 for a miss (its lanes become NaN) */
        _mm256_storeu_si256((__m256i *)lane, _mm256_and_si256(chosen, hit));
        load_centers4(details->centers, lane, c);
        for (int axis = 0; axis < 3; ++axis) {
            __m256d step = _mm256_mul_pd(ray_t, d[axis]);
            __m256d low;
            __m256d high = two_sum4(o[axis], _mm256_xor_pd(c[axis], sign), &low);
            point[axis] = _mm256_add_pd(o[axis], step);
            outward[axis] = _mm256_add_pd(_mm256_add_pd(high, step), low);
        }
        __m256d length = _mm256_sqrt_pd(_mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(outward[0], outward[0]),
                          _mm256_mul_pd(outward[1], outward[1])),
            _mm256_mul_pd(outward[2], outward[2])));
        __m256d hit_lanes = _mm256_castsi256_pd(hit), normal[3];
        for (int axis = 0; axis < 3; ++axis) {
            point[axis] = pick4(hit_lanes, point[axis], nan);
            normal[axis] = pick4(hit_lanes, _mm256_div_pd(outward[axis], length), nan);
        }
        store_rows4(details->point_out + 3 * i, point[0], point[1], point[2]);
        store_rows4(details->normal_out + 3 * i, normal[0], normal[1], normal[2]);
        if (!details->owner) continue;
        __m256i group = _mm256_blendv_epi8(none, _mm256_set1_epi64x(details->group), hit);
        _mm256_storeu_si256((__m256i *)(details->group_out + i), group);
        _mm256_storeu_si256((__m256i *)(details->owner_out + i),
                            labels4(details->owner, lane, hit));
        _mm256_storeu_si256((__m256i *)(details->element_out + i),
                            labels4(details->element, lane, hit));
    }
    for (; i < end; ++i)
        cg_write_details(details, i, origins + 3 * i, directions + 3 * i, t[i], index[i]);
}

const cg_bvh8_kernels BVH8_VARIANT = {trace_nearest8, trace_any8, visit8, nearest_run8,
                                      occluded_run8, details8};
