/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * slab.h: what every BVH traversal (4-wide in bvh.c, 8-wide in bvh8_kernel.h) shares:
 * float32 rounding outward, a ray's slab set-up in float32 with the widening that keeps
 * the slab test conservative, and the exact test of one sphere of a leaf.
 */
#ifndef CG_SLAB_H
#define CG_SLAB_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "bvh.h"
#include "sphere_pair.h"

/* Float32 rounding outward. */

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

/* A slab parameter computed in float32 is (plane - origin) * (1/d) with three roundings
 * (the subtraction, 1/d, the product; 1/d rounded twice, to double then to float, costs
 * 2^-53 more): within a factor (1 +- 2^-24)^3 of the exact one. A child's entry is the
 * largest of its three computed entries, e_j say; it is moved down by SLAB_WIDEN |e_j|
 * (2^-21 = 8 * 2^-24, more than those three roundings and the two of the widening
 * itself) and by SLAB_ABSOLUTE (results that underflow), so it stays at or below the
 * exact entry E_j of that axis, hence below max_k E_k, the box's exact entry. Exits
 * alike, upward. An axis whose parameter is NaN (0 * inf: a ray on a slab's plane) is
 * left out, which only widens the interval. */
#define SLAB_WIDEN 4.76837158203125e-07f /* 2^-21 */
#define SLAB_ABSOLUTE 1e-30f

/* x rounded to a float at or above x (x finite): x moved up by 2^-23 |x| and 1e-38 in
 * double before the conversion, which rounds to nearest, so by at most 2^-24 of the
 * result; without branches (the direction of the rounding is random for ray data). */
static inline float float_at_or_above(double x) {
    return (float)fmax(x + fabs(x) * 1.1920928955078125e-07 + 1e-38, -FLT_MAX);
}

static inline float float_at_or_below(double x) {
    return (float)fmin(x - fabs(x) * 1.1920928955078125e-07 - 1e-38, FLT_MAX);
}

/* 1/x as a float (infinite beyond the float range); its rounding is covered by
 * SLAB_WIDEN. */
static inline float float_inverse(double x) {
    double inverse = 1.0 / x;
    return (float)(fabs(inverse) > FLT_MAX ? copysign(INFINITY, inverse) : inverse);
}

/* A ray's slab set-up, in float32: per axis the near and far plane rows of a node's
 * boxes (an index into box[6]), the origin coordinate to subtract from each (widened by
 * the pad toward each plane, then rounded to float away from the box), and 1/d rounded
 * to float. */
typedef struct {
    int near_plane[3], far_plane[3];
    float near_origin[3], far_origin[3], inverse[3];
} cg_slab_ray;

static inline void cg_slab_setup(const double *o, const double *d, cg_slab_ray *ray) {
    double size = fmax(fmax(fabs(o[0]), fabs(o[1])), fabs(o[2]));
    double pad = CG_BOX_PAD * size;
    for (int k = 0; k < 3; ++k) {
        double inverse = 1.0 / d[k];
        ray->inverse[k] = float_inverse(d[k]);
        /* d >= 0: the near plane is lo, and t = (lo - o) / d is smallest for the largest
         * o, so the near plane takes o + pad rounded up; d < 0 the other way round (an
         * index, not a branch: the signs of ray directions are unpredictable) */
        int negative = signbit(inverse) != 0;
        float origin[2] = {float_at_or_above(o[k] + pad), float_at_or_below(o[k] - pad)};
        ray->near_plane[k] = k + 3 * negative;
        ray->far_plane[k] = k + 3 - 3 * negative;
        ray->near_origin[k] = origin[negative];
        ray->far_origin[k] = origin[1 - negative];
    }
}

/* The exact t of ray (o, d) with sphere s of a leaf (BVH order), or +inf: the cull of
 * cg_may_hit, then the pair arithmetic; offsets: NULL, or the terms of the origin every
 * ray shares. a = |d|^2 as cg_pair_roots_offset computes it. */
static inline double cg_leaf_t(const cg_bvh *bvh, int64_t s, const double *o, const double *d,
                               double a, double t_min, double t_max, const cg_offset *offsets) {
    const cg_sphere *sphere = &bvh->spheres[s];
    if (offsets) {
        const cg_offset *offset = &offsets[s];
        if (!cg_may_hit_bound(offset->f, d, a, offset->bound)) return INFINITY;
        return cg_pair_hit_t_offset(offset->f, offset->c, d, offset->radius, t_min, t_max);
    }
    double f[3] = {o[0] - sphere->center[0], o[1] - sphere->center[1], o[2] - sphere->center[2]};
    if (!cg_may_hit(f, d, a, sphere->radius)) return INFINITY;
    return cg_pair_hit_t(o, d, sphere->center, sphere->radius, t_min, t_max);
}

#endif
