/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * packet_kernel.h: the packet queries of packets.h through the 8-wide tree with 256-bit
 * vectors (the occlusion of up to eight rays, the nearest hits of up to 32 camera rays
 * from one origin), written once and compiled per x86-64 variant:
 * packets_avx2.c and packets_avx512.c include it inside a `#pragma clang attribute`
 * giving every function here its target, PACKET_VARIANT naming the entry point.
 *
 * One traversal serves the packet. At each node a test of the whole packet against the
 * node's eight boxes (lanes: children) drops the children no ray of the packet can
 * reach; each child left is then tested against every ray still open (lanes: rays),
 * with each ray's own slab test, the same arithmetic as the single-ray traversal
 * (bvh8_kernel.h: the origin widened by the pads and rounded outward, the boxes padded
 * by CG_NODE8_PAD; see bvh.h), so a ray goes down exactly where its own traversal
 * would. A leaf's spheres are culled for the open rays four at a time in float64 lanes
 * with the scalar cull's operations (cg_may_hit), and the exact pair arithmetic
 * (cg_pair_hit_t) runs on the survivors. A ray that hits leaves the packet; the packet
 * ends when every ray has hit or no node is left. An any-hit answer does not depend on
 * the order of the visits, so each ray's answer is cg_bvh_trace_any's, bit for bit.
 *
 * The packet's own test: rays sharing one direction (shadow rays towards a sun) pass it
 * through the boxes grown by the origins' bounding box (the slab test of the nearest
 * and farthest origin per plane: since subtraction and multiplication round
 * monotonically, its entry is at or below each ray's computed entry and its exit at or
 * above); rays of their own directions over finite intervals (ambient occlusion) pass
 * it through the boxes that overlap the bounding box of their segments, computed in
 * float64 and widened by far more than its rounding, then rounded outward.
 *
 * Camera rays from one origin (nearest hits) share the origin's widening, so a node's
 * slab parameters (plane - origin) are every ray's; the packet's test multiplies them
 * by the least and greatest 1/d of the packet per axis (every ray's directions have
 * the same signs), whose products bound each ray's computed one. Inner children go on
 * with the packet's rays, nearest entry first; a leaf is tested per ray with slab8's
 * arithmetic, and its spheres with the origin's per-sphere terms (bvh.h's cg_offset:
 * the cull of cg_may_hit_bound, then cg_pair_hit_t_offset's roots) four rays at a time
 * in float64 lanes. Each ray's limit shrinks to its best hit as in the single-ray
 * traversal (boxes entered beyond it are dropped), and hits merge with cg_merge_hit
 * (nearest t, then the lower index), so the result does not depend on the order.
 */
#ifndef PACKET_VARIANT
#error "packet_kernel.h is compiled through packets_avx2.c or packets_avx512.c"
#endif

#define PACKET_INLINE inline __attribute__((always_inline))

#include "pair_lanes.h"

/* Deepest 8-wide path times seven waiting siblings (bvh8_kernel.h's bound). */
#define PACKET_STACK_MAX (7 * (CG_BVH_WIDTH - 1) * CG_DEPTH_MAX + 16)

typedef struct {
    unsigned all; /* the rays in use */
    const double *o[CG_PACKET_RAYS], *d[CG_PACKET_RAYS];
    double t_min[CG_PACKET_RAYS], t_max[CG_PACKET_RAYS];
    /* each ray's slab set-up (lanes: rays; unused lanes repeat ray 0) */
    __m256 near_origin[3], far_origin[3], inverse[3], negative[3], t_low, t_limit;
    /* each ray's origin, direction and |d|^2 for the leaves' cull, four rays a vector */
    __m256d ox[2], oy[2], oz[2], dx[2], dy[2], dz[2], a[2], t_min4[2], t_max4[2];
    /* the packet's test: shared direction (planes and grown origins), or segment box */
    int shared;
    int near_plane[3], far_plane[3];
    __m256 packet_near[3], packet_far[3], packet_inverse[3], packet_low, packet_limit;
    __m256 segment_lo[3], segment_hi[3];
} packet8;

static PACKET_INLINE float lanes_max(__m256 x) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    m = _mm_max_ss(m, _mm_shuffle_ps(m, m, 1));
    return _mm_cvtss_f32(m);
}

static PACKET_INLINE float lanes_min(__m256 x) {
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
    return _mm_cvtss_f32(m);
}

/* Four doubles (of rays 4g..4g+3) as one vector. */
static PACKET_INLINE __m256d lanes4(const double *v) { return _mm256_loadu_pd(v); }

/* The set-up of rays [0, count): per ray what ray8_setup (bvh8_kernel.h) computes, in
 * the same operations, with the rays in the lanes. */
static PACKET_INLINE void packet_setup(packet8 *p, int count, const double *origins,
                                       const double *directions, int shared,
                                       const double *t_min, const double *t_max) {
    double o[3][CG_PACKET_RAYS], d[3][CG_PACKET_RAYS], low[CG_PACKET_RAYS], high[CG_PACKET_RAYS];
    p->all = (1u << count) - 1u;
    p->shared = shared;
    for (int i = 0; i < CG_PACKET_RAYS; ++i) {
        int r = i < count ? i : 0;
        p->o[i] = origins + 3 * r;
        p->d[i] = directions + 3 * r;
        p->t_min[i] = t_min[r];
        p->t_max[i] = t_max[r];
        for (int k = 0; k < 3; ++k) {
            o[k][i] = origins[3 * r + k];
            d[k][i] = directions[3 * r + k];
        }
        low[i] = t_min[r];
        high[i] = t_max[r];
    }
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    __m128 above_f[3][2], below_f[3][2], inverse_f[3][2];
    for (int g = 0; g < 2; ++g) {
        __m256d origin[3], largest;
        for (int k = 0; k < 3; ++k) origin[k] = lanes4(o[k] + 4 * g);
        largest = _mm256_max_pd(_mm256_max_pd(_mm256_and_pd(origin[0], magnitude),
                                              _mm256_and_pd(origin[1], magnitude)),
                                _mm256_and_pd(origin[2], magnitude));
        __m256d pad = _mm256_mul_pd(_mm256_set1_pd(CG_BOX_PAD + CG_NODE8_PAD), largest);
        for (int k = 0; k < 3; ++k) {
            __m256d direction = lanes4(d[k] + 4 * g);
            __m256d above = at_or_above4(_mm256_add_pd(origin[k], pad));
            __m256d below = at_or_below4(_mm256_sub_pd(origin[k], pad));
            above_f[k][g] = _mm256_cvtpd_ps(above);
            below_f[k][g] = _mm256_cvtpd_ps(below);
            inverse_f[k][g] = _mm256_cvtpd_ps(_mm256_div_pd(_mm256_set1_pd(1.0), direction));
            if (k == 0) {
                p->ox[g] = origin[0];
                p->dx[g] = direction;
            } else if (k == 1) {
                p->oy[g] = origin[1];
                p->dy[g] = direction;
            } else {
                p->oz[g] = origin[2];
                p->dz[g] = direction;
            }
        }
        p->t_min4[g] = lanes4(low + 4 * g);
        p->t_max4[g] = lanes4(high + 4 * g);
        p->a[g] = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(p->dx[g], p->dx[g]),
                                              _mm256_mul_pd(p->dy[g], p->dy[g])),
                                _mm256_mul_pd(p->dz[g], p->dz[g]));
    }
    float lows[CG_PACKET_RAYS], limits[CG_PACKET_RAYS];
    for (int i = 0; i < CG_PACKET_RAYS; ++i) {
        lows[i] = float_at_or_below(low[i]);
        limits[i] = float_at_or_above(high[i]);
    }
    p->t_low = _mm256_loadu_ps(lows);
    p->t_limit = _mm256_loadu_ps(limits);
    for (int k = 0; k < 3; ++k) {
        __m256 above = _mm256_set_m128(above_f[k][1], above_f[k][0]);
        __m256 below = _mm256_set_m128(below_f[k][1], below_f[k][0]);
        __m256 inverse = _mm256_set_m128(inverse_f[k][1], inverse_f[k][0]);
        __m256 negative = _mm256_castsi256_ps(_mm256_srai_epi32(_mm256_castps_si256(inverse), 31));
        p->inverse[k] = inverse;
        p->negative[k] = negative;
        p->near_origin[k] = _mm256_blendv_ps(above, below, negative);
        p->far_origin[k] = _mm256_blendv_ps(below, above, negative);
        if (shared) { /* every lane has ray 0's direction: its planes, the grown origins */
            int is_negative = _mm256_movemask_ps(negative) & 1;
            p->near_plane[k] = k + 3 * is_negative;
            p->far_plane[k] = k + 3 - 3 * is_negative;
            float near = is_negative ? lanes_min(p->near_origin[k]) : lanes_max(p->near_origin[k]);
            float far = is_negative ? lanes_max(p->far_origin[k]) : lanes_min(p->far_origin[k]);
            p->packet_near[k] = _mm256_set1_ps(near);
            p->packet_far[k] = _mm256_set1_ps(far);
            p->packet_inverse[k] = _mm256_set1_ps(_mm256_cvtss_f32(inverse));
        }
    }
    if (shared) {
        p->packet_low = _mm256_set1_ps(lanes_min(p->t_low));
        p->packet_limit = _mm256_set1_ps(lanes_max(p->t_limit));
        return;
    }
    /* the segments' box: o + t d for t in [t_min, t_max], its corners widened by 2^-20 of
     * their magnitude and 1e-30 (the two roundings of o + t d are 2^-52 of it) */
    for (int k = 0; k < 3; ++k) {
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < CG_PACKET_RAYS; ++i) {
            double start = o[k][i] + low[i] * d[k][i], end = o[k][i] + high[i] * d[k][i];
            double margin = (fabs(start) + fabs(end)) * 9.5367431640625e-07 + 1e-30;
            lo = fmin(lo, fmin(start, end) - margin);
            hi = fmax(hi, fmax(start, end) + margin);
        }
        p->segment_lo[k] = _mm256_set1_ps(round_down(lo));
        p->segment_hi[k] = _mm256_set1_ps(round_up(hi));
    }
}

/* The children of `node` that some ray of the packet may reach (the packet's test). */
static PACKET_INLINE unsigned packet_children(const cg_node8 *node, const packet8 *p) {
    if (p->shared) { /* bvh8_kernel.h's slab8 with the grown origins */
        __m256 entry = _mm256_set1_ps(-INFINITY), exit = _mm256_set1_ps(INFINITY);
        for (int k = 0; k < 3; ++k) {
            __m256 near = _mm256_sub_ps(_mm256_load_ps(node->box[p->near_plane[k]]), p->packet_near[k]);
            __m256 far = _mm256_sub_ps(_mm256_load_ps(node->box[p->far_plane[k]]), p->packet_far[k]);
            entry = _mm256_max_ps(_mm256_mul_ps(near, p->packet_inverse[k]), entry);
            exit = _mm256_min_ps(_mm256_mul_ps(far, p->packet_inverse[k]), exit);
        }
        entry = _mm256_sub_ps(_mm256_max_ps(entry, p->packet_low),
                              _mm256_set1_ps(2.0f * SLAB_ABSOLUTE));
        exit = _mm256_min_ps(exit, p->packet_limit);
        return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OQ));
    }
    __m256 overlap = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    for (int k = 0; k < 3; ++k) {
        overlap = _mm256_and_ps(overlap, _mm256_cmp_ps(_mm256_load_ps(node->box[k]),
                                                       p->segment_hi[k], _CMP_LE_OQ));
        overlap = _mm256_and_ps(overlap, _mm256_cmp_ps(_mm256_load_ps(node->box[k + 3]),
                                                       p->segment_lo[k], _CMP_GE_OQ));
    }
    return (unsigned)_mm256_movemask_ps(overlap);
}

/* The rays whose own slab test of child c of `node` passes (lanes: rays): slab8's
 * arithmetic for that child, each ray's planes chosen by the sign of its 1/d. */
static PACKET_INLINE unsigned rays_meeting(const cg_node8 *node, int c, const packet8 *p) {
    __m256 entry = _mm256_set1_ps(-INFINITY), exit = _mm256_set1_ps(INFINITY);
    for (int k = 0; k < 3; ++k) {
        __m256 lo = _mm256_broadcast_ss(&node->box[k][c]);
        __m256 hi = _mm256_broadcast_ss(&node->box[k + 3][c]);
        __m256 near = _mm256_sub_ps(_mm256_blendv_ps(lo, hi, p->negative[k]), p->near_origin[k]);
        __m256 far = _mm256_sub_ps(_mm256_blendv_ps(hi, lo, p->negative[k]), p->far_origin[k]);
        entry = _mm256_max_ps(_mm256_mul_ps(near, p->inverse[k]), entry);
        exit = _mm256_min_ps(_mm256_mul_ps(far, p->inverse[k]), exit);
    }
    entry = _mm256_sub_ps(_mm256_max_ps(entry, p->t_low), _mm256_set1_ps(2.0f * SLAB_ABSOLUTE));
    exit = _mm256_min_ps(exit, p->t_limit);
    return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OQ));
}

/* Whether cg_pair_hit_t(o, d, C, r, t_min, t_max) < inf for four rays (lanes) and one
 * sphere: cg_offset_and_c and cg_pair_roots_offset operation for operation (IEEE
 * vector operations round as the scalar ones; sqrt and division are exact-rounded
 * too). A NaN t_q or t_c makes both of the scalar roots NaN (cg_np_min2/max2), so
 * no hit; otherwise the roots are {t_q, t_c} in some order, and the scalar test hits
 * when either is within [t_min, t_max]. Returns the mask of the lanes that hit. */
static PACKET_INLINE unsigned pair_hits4(const packet8 *p, int g, const cg_sphere *sphere) {
    __m256d o[3] = {p->ox[g], p->oy[g], p->oz[g]}, d[3] = {p->dx[g], p->dy[g], p->dz[g]};
    __m256d center[3], radius = _mm256_set1_pd(sphere->radius), f[3], t_q, t_c;
    for (int axis = 0; axis < 3; ++axis) center[axis] = _mm256_set1_pd(sphere->center[axis]);
    __m256d c = offset_and_c4(o, center, radius, f);
    __m256d delta = roots4(f, c, d, p->a[g], radius, &t_q, &t_c);
    __m256d zero = _mm256_setzero_pd();
    __m256d numbers = _mm256_and_pd(_mm256_cmp_pd(t_q, t_q, _CMP_ORD_Q),
                                    _mm256_cmp_pd(t_c, t_c, _CMP_ORD_Q));
    __m256d q_in = _mm256_and_pd(_mm256_cmp_pd(t_q, p->t_min4[g], _CMP_GE_OQ),
                                 _mm256_cmp_pd(t_q, p->t_max4[g], _CMP_LE_OQ));
    __m256d c_in = _mm256_and_pd(_mm256_cmp_pd(t_c, p->t_min4[g], _CMP_GE_OQ),
                                 _mm256_cmp_pd(t_c, p->t_max4[g], _CMP_LE_OQ));
    __m256d hit = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(delta, zero, _CMP_GE_OQ), numbers),
                                _mm256_or_pd(q_in, c_in));
    return (unsigned)_mm256_movemask_pd(hit);
}

/* The rays of `rays` that hit one of the leaf's spheres [first, first + count): the cull
 * of cg_may_hit for four rays at once (pair_lanes.h's may_hit4 with rays in the lanes
 * instead of spheres), then cg_pair_hit_t on the survivors. */
static PACKET_INLINE unsigned leaf_rays(const cg_bvh *bvh, const packet8 *p, int64_t first,
                                        int64_t count, unsigned rays) {
    unsigned hit = 0;
    CG_PROFILE_ADD(cg_profile_pairs, count * __builtin_popcount(rays));
    for (int64_t s = first; s < first + count && rays; ++s) {
        const cg_sphere *sphere = &bvh->spheres[s];
        __m256d x = _mm256_set1_pd(sphere->center[0]), y = _mm256_set1_pd(sphere->center[1]);
        __m256d z = _mm256_set1_pd(sphere->center[2]), r = _mm256_set1_pd(sphere->radius);
        for (int g = 0; g < 2; ++g) {
            unsigned lanes = rays >> (4 * g) & 0xFu;
            if (!lanes) continue;
            __m256d o[3] = {p->ox[g], p->oy[g], p->oz[g]}, d[3] = {p->dx[g], p->dy[g], p->dz[g]};
            unsigned keep = may_hit4(x, y, z, r, o, d, p->a[g]) & lanes;
            if (!keep) continue;
            unsigned hits = (pair_hits4(p, g, sphere) & keep) << (4 * g);
            hit |= hits;
            rays &= ~hits;
        }
    }
    return hit;
}

static unsigned occluded_packet(const cg_bvh *bvh, int count, const double *origins,
                                const double *directions, int shared_direction,
                                const double *t_min, const double *t_max) {
    packet8 p;
    packet_setup(&p, count, origins, directions, shared_direction, t_min, t_max);
    uint32_t stack_node[PACKET_STACK_MAX];
    uint8_t stack_rays[PACKET_STACK_MAX];
    int64_t top = 0;
    uint32_t node = 0; /* the root is an inner node */
    unsigned open = p.all, done = 0;
    for (;;) {
        const cg_node8 *inner = &bvh->nodes8[node];
        CG_PROFILE_ADD(cg_profile_nodes, 1);
        unsigned children = packet_children(inner, &p);
        for (; children; children &= children - 1) {
            int c = __builtin_ctz(children);
            unsigned rays = rays_meeting(inner, c, &p) & open & ~done;
            if (!rays) continue;
            uint32_t child = inner->child[c];
            if (child & CG_LEAF) {
                done |= leaf_rays(bvh, &p, (child & ~CG_LEAF) >> 3, (child & 7) + 1, rays);
                if (done == p.all) return done;
            } else {
                stack_node[top] = child;
                stack_rays[top++] = (uint8_t)rays;
            }
        }
        for (;;) {
            if (top == 0) return done;
            --top;
            open = stack_rays[top] & ~done;
            if (open) break;
        }
        node = stack_node[top];
    }
}

/* --- nearest hits of camera rays from one origin ------------------------------------- */

#define CAMERA_OCTETS (CG_CAMERA_PACKET / 8) /* the rays as float32 lanes */
#define CAMERA_QUADS (CG_CAMERA_PACKET / 4)  /* the rays as float64 lanes */

typedef struct {
    uint32_t all;
    int near_plane[3], far_plane[3];
    /* the origin as ray8_setup widens it (every ray's), and the packet's 1/d interval */
    __m256 near_origin[3], far_origin[3], inverse_low[3], inverse_high[3];
    /* each ray's 1/d, t_min rounded down and limit rounded up (lanes: rays) */
    __m256 inverse[CAMERA_OCTETS][3], t_low[CAMERA_OCTETS], limit_up[CAMERA_OCTETS];
    float low_min;
    double limit[CG_CAMERA_PACKET];
    __m256d d[CAMERA_QUADS][3], a[CAMERA_QUADS], t_min4[CAMERA_QUADS], t_max4[CAMERA_QUADS];
} camera_packet;

/* A child met by some rays of the packet: the rays, the least entry among them. */
typedef struct {
    uint32_t node, rays;
    float key;
} camera_entry;

static PACKET_INLINE void camera_setup(camera_packet *p, int count, const double *o,
                                       const double *directions, const double *t_min,
                                       const double *t_max, const double *best_t) {
    double d[3][CG_CAMERA_PACKET], low[CG_CAMERA_PACKET], high[CG_CAMERA_PACKET];
    p->all = count == 32 ? 0xFFFFFFFFu : (1u << count) - 1u;
    for (int i = 0; i < CG_CAMERA_PACKET; ++i) {
        int r = i < count ? i : 0;
        for (int k = 0; k < 3; ++k) d[k][i] = directions[3 * r + k];
        low[i] = t_min[r];
        high[i] = t_max[r];
        p->limit[i] = best_t[r];
    }
    /* the origin: ray8_setup's operations */
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    __m256d origin = _mm256_setr_pd(o[0], o[1], o[2], 0.0);
    __m256d size = _mm256_and_pd(origin, magnitude);
    double largest = fmax(fmax(size[0], size[1]), size[2]);
    __m256d pad = _mm256_set1_pd((CG_BOX_PAD + CG_NODE8_PAD) * largest);
    __m256d above = at_or_above4(_mm256_add_pd(origin, pad));
    __m256d below = at_or_below4(_mm256_sub_pd(origin, pad));
    float above_f[4], below_f[4];
    _mm_storeu_ps(above_f, _mm256_cvtpd_ps(above));
    _mm_storeu_ps(below_f, _mm256_cvtpd_ps(below));
    float inverse[3][CG_CAMERA_PACKET];
    for (int q = 0; q < CAMERA_QUADS; ++q)
        for (int k = 0; k < 3; ++k) {
            __m256d direction = _mm256_loadu_pd(d[k] + 4 * q);
            p->d[q][k] = direction;
            _mm_storeu_ps(inverse[k] + 4 * q,
                          _mm256_cvtpd_ps(_mm256_div_pd(_mm256_set1_pd(1.0), direction)));
        }
    for (int k = 0; k < 3; ++k) {
        int negative = signbit(inverse[k][0]) != 0; /* every ray's (packet_signs) */
        p->near_plane[k] = k + 3 * negative;
        p->far_plane[k] = k + 3 - 3 * negative;
        p->near_origin[k] = _mm256_set1_ps(negative ? below_f[k] : above_f[k]);
        p->far_origin[k] = _mm256_set1_ps(negative ? above_f[k] : below_f[k]);
        __m256 lo = _mm256_loadu_ps(inverse[k]), hi = lo;
        for (int g = 1; g < CAMERA_OCTETS; ++g) {
            lo = _mm256_min_ps(lo, _mm256_loadu_ps(inverse[k] + 8 * g));
            hi = _mm256_max_ps(hi, _mm256_loadu_ps(inverse[k] + 8 * g));
        }
        p->inverse_low[k] = _mm256_set1_ps(lanes_min(lo));
        p->inverse_high[k] = _mm256_set1_ps(lanes_max(hi));
    }
    /* t_min rounded down and the limit rounded up as float_at_or_below / _above (slab.h)
     * do, four rays at a time: x -+ |x| 2^-23 -+ 1e-38, clamped to the float range (the
     * vector min and max keep the bound where x is NaN, as fmin and fmax do) */
    float lows[CG_CAMERA_PACKET], limits[CG_CAMERA_PACKET];
    for (int q = 0; q < CAMERA_QUADS; ++q) {
        __m256d low4 = _mm256_loadu_pd(low + 4 * q), high4 = _mm256_loadu_pd(high + 4 * q);
        __m256d best4 = _mm256_loadu_pd(p->limit + 4 * q); /* best_t, then the limit */
        __m256d limit4 = _mm256_blendv_pd(high4, best4, _mm256_cmp_pd(best4, high4, _CMP_LT_OQ));
        _mm256_storeu_pd(p->limit + 4 * q, limit4);
        p->t_min4[q] = low4;
        p->t_max4[q] = high4;
        _mm_storeu_ps(lows + 4 * q, _mm256_cvtpd_ps(at_or_below4(low4)));
        _mm_storeu_ps(limits + 4 * q, _mm256_cvtpd_ps(at_or_above4(limit4)));
    }
    __m256 low_min = _mm256_loadu_ps(lows);
    for (int g = 0; g < CAMERA_OCTETS; ++g) {
        for (int k = 0; k < 3; ++k) p->inverse[g][k] = _mm256_loadu_ps(inverse[k] + 8 * g);
        p->t_low[g] = _mm256_loadu_ps(lows + 8 * g);
        p->limit_up[g] = _mm256_loadu_ps(limits + 8 * g);
        low_min = _mm256_min_ps(low_min, p->t_low[g]);
    }
    p->low_min = lanes_min(low_min);
    for (int q = 0; q < CAMERA_QUADS; ++q) {
        __m256d *v = p->d[q];
        p->a[q] = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(v[0], v[0]), _mm256_mul_pd(v[1], v[1])),
                                _mm256_mul_pd(v[2], v[2]));
    }
}

/* The largest limit of the rays `rays` (rounded up), for the packet's test. */
static PACKET_INLINE float camera_limit(const camera_packet *p, uint32_t rays) {
    __m256 largest = _mm256_set1_ps(-INFINITY);
    for (int g = 0; g < CAMERA_OCTETS; ++g) {
        __m256i bits = _mm256_set1_epi32((int)(rays >> (8 * g) & 0xFFu));
        __m256i lane = _mm256_and_si256(bits, _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128));
        __m256 open = _mm256_castsi256_ps(_mm256_cmpgt_epi32(lane, _mm256_setzero_si256()));
        largest = _mm256_max_ps(_mm256_blendv_ps(_mm256_set1_ps(-INFINITY), p->limit_up[g], open),
                                largest);
    }
    return lanes_max(largest);
}

/* A leaf's spheres [first, first + count) for the rays `rays`: cg_leaf_t with the
 * origin's terms (the cull of cg_may_hit_bound, then cg_pair_hit_t_offset) four rays
 * at once, each hit merged into its ray's best, whose limit then shrinks. */
static PACKET_INLINE void camera_leaf(const cg_bvh *bvh, const cg_offset *offsets,
                                      camera_packet *p, int64_t first, int64_t count,
                                      uint32_t rays, double *best_t, int64_t *best_index) {
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    const __m256d infinity = _mm256_set1_pd(INFINITY);
    CG_PROFILE_ADD(cg_profile_pairs, count * __builtin_popcount(rays));
    uint32_t changed = 0;
    for (int64_t s = first; s < first + count; ++s) {
        const cg_offset *offset = &offsets[s];
        __m256d f[3] = {_mm256_set1_pd(offset->f[0]), _mm256_set1_pd(offset->f[1]),
                        _mm256_set1_pd(offset->f[2])};
        __m256d bound = _mm256_set1_pd(offset->bound);
        int finite = isfinite(offset->bound);
        for (int q = 0; q < CAMERA_QUADS; ++q) {
            unsigned lanes = rays >> (4 * q) & 0xFu;
            if (!lanes) continue;
            const __m256d *d = p->d[q];
            __m256d b = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f[0], d[0]), _mm256_mul_pd(f[1], d[1])),
                                      _mm256_mul_pd(f[2], d[2]));
            unsigned keep = lanes;
            if (finite)
                keep &= ~(unsigned)_mm256_movemask_pd(
                    _mm256_cmp_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(p->a[q], bound), _CMP_LT_OQ));
            if (!keep) continue;
            __m256d t_q, t_c;
            __m256d delta = roots4(f, _mm256_set1_pd(offset->c), d, p->a[q],
                                   _mm256_set1_pd(offset->radius), &t_q, &t_c);
            /* cg_pair_hit_t_offset: the roots ordered as cg_np_min2/max2 (x <= y ? x : y,
             * x >= y ? x : y), the nearer within [t_min, t_max], else the farther */
            __m256d t_near = _mm256_blendv_pd(t_c, t_q, _mm256_cmp_pd(t_q, t_c, _CMP_LE_OQ));
            __m256d t_far = _mm256_blendv_pd(t_c, t_q, _mm256_cmp_pd(t_q, t_c, _CMP_GE_OQ));
            __m256d near_in = _mm256_and_pd(_mm256_cmp_pd(t_near, p->t_min4[q], _CMP_GE_OQ),
                                            _mm256_cmp_pd(t_near, p->t_max4[q], _CMP_LE_OQ));
            __m256d far_in = _mm256_and_pd(_mm256_cmp_pd(t_far, p->t_min4[q], _CMP_GE_OQ),
                                           _mm256_cmp_pd(t_far, p->t_max4[q], _CMP_LE_OQ));
            __m256d t = _mm256_blendv_pd(_mm256_blendv_pd(infinity, t_far, far_in), t_near, near_in);
            __m256d numbers = _mm256_and_pd(_mm256_cmp_pd(t_q, t_q, _CMP_ORD_Q),
                                            _mm256_cmp_pd(t_c, t_c, _CMP_ORD_Q));
            __m256d valid = _mm256_and_pd(_mm256_cmp_pd(delta, _mm256_setzero_pd(), _CMP_GE_OQ), numbers);
            t = _mm256_blendv_pd(infinity, t, valid);
            unsigned found = keep & (unsigned)_mm256_movemask_pd(
                                        _mm256_cmp_pd(_mm256_and_pd(t, magnitude), infinity, _CMP_LT_OQ));
            if (!found) continue;
            double ts[4];
            _mm256_storeu_pd(ts, t);
            for (; found; found &= found - 1) {
                int lane = __builtin_ctz(found), r = 4 * q + lane;
                cg_merge_hit(ts[lane], bvh->index[s], &best_t[r], &best_index[r]);
                changed |= 1u << r;
            }
        }
    }
    for (; changed; changed &= changed - 1) {
        int r = __builtin_ctz(changed);
        if (best_t[r] < p->limit[r]) {
            p->limit[r] = best_t[r];
            p->limit_up[r / 8][r % 8] = round_up(p->limit[r]);
        }
    }
}

static void nearest_packet(const cg_bvh *bvh, const cg_offset *offsets, int count,
                           const double *o, const double *directions, const double *t_min,
                           const double *t_max, double *best_t, int64_t *best_index) {
    camera_packet p;
    camera_setup(&p, count, o, directions, t_min, t_max, best_t);
    camera_entry stack[PACKET_STACK_MAX];
    int64_t top = 0;
    camera_entry at = {0, p.all, -INFINITY}; /* the root is an inner node */
    const __m256 nan_bits = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    for (;;) {
        const cg_node8 *inner = &bvh->nodes8[at.node];
        CG_PROFILE_ADD(cg_profile_nodes, 1);
        /* the packet's test: every ray's entry (exit) is at or above (below) the one of
         * the least (greatest) product with the packet's 1/d interval, products rounding
         * monotonically; a NaN product leaves its axis out, as in slab8 */
        __m256 near[3], far[3];
        __m256 entry = _mm256_set1_ps(-INFINITY), exit = _mm256_set1_ps(INFINITY);
        for (int k = 0; k < 3; ++k) {
            near[k] = _mm256_sub_ps(_mm256_load_ps(inner->box[p.near_plane[k]]), p.near_origin[k]);
            far[k] = _mm256_sub_ps(_mm256_load_ps(inner->box[p.far_plane[k]]), p.far_origin[k]);
            __m256 x = _mm256_mul_ps(near[k], p.inverse_low[k]);
            __m256 y = _mm256_mul_ps(near[k], p.inverse_high[k]);
            __m256 low = _mm256_or_ps(_mm256_min_ps(x, y), _mm256_and_ps(nan_bits, _mm256_cmp_ps(x, y, _CMP_UNORD_Q)));
            entry = _mm256_max_ps(low, entry);
            x = _mm256_mul_ps(far[k], p.inverse_low[k]);
            y = _mm256_mul_ps(far[k], p.inverse_high[k]);
            __m256 high = _mm256_or_ps(_mm256_max_ps(x, y), _mm256_and_ps(nan_bits, _mm256_cmp_ps(x, y, _CMP_UNORD_Q)));
            exit = _mm256_min_ps(high, exit);
        }
        entry = _mm256_sub_ps(_mm256_max_ps(entry, _mm256_set1_ps(p.low_min)),
                              _mm256_set1_ps(2.0f * SLAB_ABSOLUTE));
        exit = _mm256_min_ps(exit, _mm256_set1_ps(camera_limit(&p, at.rays)));
        unsigned children = (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OQ));
        float near_c[3][8];
        for (int k = 0; k < 3; ++k) _mm256_storeu_ps(near_c[k], near[k]);
        float far_c[3][8];
        for (int k = 0; k < 3; ++k) _mm256_storeu_ps(far_c[k], far[k]);
        /* an inner child left goes on with the packet's rays and entry (its own children
         * are tested the same way); a leaf left is tested per ray (slab8's arithmetic,
         * lanes: rays), only the rays that meet it testing its spheres (measured 2-3 %
         * faster than testing inner children per ray too) */
        camera_entry hit[CG_BVH8_WIDTH];
        int hits = 0;
        float entry_c[8];
        _mm256_storeu_ps(entry_c, entry);
        for (; children; children &= children - 1) {
            int c = __builtin_ctz(children);
            if (!(inner->child[c] & CG_LEAF)) {
                camera_entry entry_i = {inner->child[c], at.rays, entry_c[c]};
                int h = hits++;
                while (h > 0 && hit[h - 1].key > entry_i.key) {
                    hit[h] = hit[h - 1];
                    --h;
                }
                hit[h] = entry_i;
                continue;
            }
            uint32_t rays = 0;
            __m256 least = _mm256_set1_ps(INFINITY);
            for (int g = 0; g < CAMERA_OCTETS; ++g) {
                if (!(at.rays >> (8 * g) & 0xFFu)) continue;
                __m256 ray_entry = _mm256_set1_ps(-INFINITY), ray_exit = _mm256_set1_ps(INFINITY);
                for (int k = 0; k < 3; ++k) {
                    ray_entry = _mm256_max_ps(_mm256_mul_ps(_mm256_set1_ps(near_c[k][c]), p.inverse[g][k]), ray_entry);
                    ray_exit = _mm256_min_ps(_mm256_mul_ps(_mm256_set1_ps(far_c[k][c]), p.inverse[g][k]), ray_exit);
                }
                ray_entry = _mm256_sub_ps(_mm256_max_ps(ray_entry, p.t_low[g]),
                                          _mm256_set1_ps(2.0f * SLAB_ABSOLUTE));
                ray_exit = _mm256_min_ps(ray_exit, p.limit_up[g]);
                __m256 meets = _mm256_cmp_ps(ray_entry, ray_exit, _CMP_LE_OQ);
                uint32_t lanes = (uint32_t)_mm256_movemask_ps(meets) & (at.rays >> (8 * g) & 0xFFu);
                rays |= lanes << (8 * g);
                least = _mm256_min_ps(_mm256_blendv_ps(_mm256_set1_ps(INFINITY), ray_entry, meets), least);
            }
            if (!rays) continue;
            camera_entry entry_c = {inner->child[c], rays, lanes_min(least)};
            int h = hits++; /* in order of the key, nearest first */
            while (h > 0 && hit[h - 1].key > entry_c.key) {
                hit[h] = hit[h - 1];
                --h;
            }
            hit[h] = entry_c;
        }
        /* leaves now, nearest first; the inner children onto the stack, farthest first */
        int inner_hits = 0;
        for (int h = 0; h < hits; ++h) {
            if (hit[h].node & CG_LEAF) {
                uint32_t child = hit[h].node;
                camera_leaf(bvh, offsets, &p, (child & ~CG_LEAF) >> 3, (child & 7) + 1,
                            hit[h].rays, best_t, best_index);
            } else {
                hit[inner_hits++] = hit[h];
            }
        }
        for (int h = inner_hits - 1; h >= 0; --h) stack[top++] = hit[h];
        /* the nearest waiting child that some of its rays may still find a hit in */
        for (;;) {
            if (top == 0) return;
            at = stack[--top];
            if (at.key <= camera_limit(&p, at.rays)) break;
        }
    }
}

const cg_packet_kernels PACKET_VARIANT = {occluded_packet, nearest_packet};
