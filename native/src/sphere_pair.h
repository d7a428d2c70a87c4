/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * sphere_pair.h: the exact ray/sphere pair arithmetic, the same binary64 operations in
 * the same order as addon/geometry/kernel.py (offset_and_c, pair_roots, pair_hit_t).
 * Every line names the numpy expression it mirrors; compile with -ffp-contract=off.
 */
#ifndef CG_SPHERE_PAIR_H
#define CG_SPHERE_PAIR_H

#include <math.h>

#define CG_SPLITTER 134217729.0 /* 2**27 + 1, Dekker's splitting constant */

/* np.maximum(x, y): NaN in x propagates (numpy's scalar rule). */
static inline double cg_np_maximum(double x, double y) { return (x >= y || x != x) ? x : y; }
/* np.minimum / np.maximum of two values where either may be NaN (NaN propagates). */
static inline double cg_np_min2(double x, double y) {
    if (x != x) return x;
    if (y != y) return y;
    return x <= y ? x : y;
}
static inline double cg_np_max2(double x, double y) {
    if (x != x) return x;
    if (y != y) return y;
    return x >= y ? x : y;
}

/* two_sum(a, b) */
static inline double cg_two_sum(double a, double b, double *error) {
    double total = a + b;
    double b_virtual = total - a;
    *error = (a - (total - b_virtual)) + (b - b_virtual);
    return total;
}

/* two_square(a) */
static inline double cg_two_square(double a, double *error) {
    double product = a * a;
    double scaled = CG_SPLITTER * a;
    double high = scaled - (scaled - a);
    double low = a - high;
    *error = ((high * high - product) + 2.0 * high * low) + low * low;
    return product;
}

/* offset_and_c(o, C, r): f = o - C rounded (written to f[3]) and returns c. */
static inline double cg_offset_and_c(const double *o, const double *center, double r,
                                     double *f) {
    double squares[3], errors[3];
    for (int axis = 0; axis < 3; ++axis) {
        double h_low;
        double h = cg_two_sum(o[axis], -center[axis], &h_low);
        double error;
        double square = cg_two_square(h, &error);
        f[axis] = h;
        squares[axis] = square;
        errors[axis] = error + (2.0 * h + h_low) * h_low;
    }
    double r_error;
    double r_square = cg_two_square(r, &r_error);
    double error_0, error_1, error_2;
    double total = cg_two_sum(squares[0], squares[1], &error_0);
    total = cg_two_sum(total, squares[2], &error_1);
    total = cg_two_sum(total, -r_square, &error_2);
    double corrections =
        ((error_0 + error_1) + (error_2 - r_error)) + ((errors[0] + errors[1]) + errors[2]);
    return total + corrections;
}

/* pair_roots with the offset given: f (o - C rounded) and c; d the direction, r the
 * radius. Writes t_near <= t_far (meaningful where the returned delta is >= 0). */
static inline double cg_pair_roots_offset(const double *f, double c, const double *d, double r,
                                          double *t_near, double *t_far) {
    double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    double b = -((f[0] * d[0] + f[1] * d[1]) + f[2] * d[2]);
    double ratio = b / a;
    double px = f[0] + ratio * d[0];
    double py = f[1] + ratio * d[1];
    double pz = f[2] + ratio * d[2];
    double delta = r * r - ((px * px + py * py) + pz * pz);
    double q = b + copysign(sqrt(cg_np_maximum(a * delta, 0.0)), b);
    double t_q = q / a;
    double t_c = q != 0.0 ? c / q : t_q;
    *t_near = cg_np_min2(t_q, t_c);
    *t_far = cg_np_max2(t_q, t_c);
    return delta;
}

/* pair_hit_t with the offset given (as cg_pair_roots_offset). Returns the nearest t in
 * [t_min, t_max] or +inf. */
static inline double cg_pair_hit_t_offset(const double *f, double c, const double *d,
                                          double r, double t_min, double t_max) {
    double t_near, t_far;
    double delta = cg_pair_roots_offset(f, c, d, r, &t_near, &t_far);
    if (!(delta >= 0.0)) return INFINITY;
    if (t_near >= t_min && t_near <= t_max) return t_near;
    if (t_far >= t_min && t_far <= t_max) return t_far;
    return INFINITY;
}

/* pair_hit_t(o, d, C, r, t_min, t_max) */
static inline double cg_pair_hit_t(const double *o, const double *d, const double *center,
                                   double r, double t_min, double t_max) {
    double f[3];
    double c = cg_offset_and_c(o, center, r, f);
    return cg_pair_hit_t_offset(f, c, d, r, t_min, t_max);
}

/* The textbook discriminant b'^2 - a (|f|^2 - r^2) of a pair (f = o - C, a = |d|^2),
 * compared with a margin of 1e-10 a (|f|^2 + r^2) (a million times the rounding of
 * either it or the exact kernel's Delta): false means the exact kernel cannot report a
 * hit. Non-finite terms never cull. The bound (|f|^2 - r^2) - 1e-10 (|f|^2 + r^2)
 * depends on the sphere and the origin only (cg_cull_bound), the test on d
 * (cg_may_hit_bound). */
static inline double cg_cull_bound(const double *f, double r) {
    double ff = (f[0] * f[0] + f[1] * f[1]) + f[2] * f[2];
    double rr = r * r;
    return (ff - rr) - 1e-10 * (ff + rr);
}

static inline int cg_may_hit_bound(const double *f, const double *d, double a, double bound) {
    double b = (f[0] * d[0] + f[1] * d[1]) + f[2] * d[2];
    return !(b * b < a * bound) || !isfinite(bound);
}

static inline int cg_may_hit(const double *f, const double *d, double a, double r) {
    return cg_may_hit_bound(f, d, a, cg_cull_bound(f, r));
}

/* Merge a pair's t into a ray's best (t, index): nearer wins, the lower index on a tie. */
static inline void cg_merge_hit(double t, int64_t index, double *best_t, int64_t *best_index) {
    if (t < *best_t || (t == *best_t && t < INFINITY && index < *best_index)) {
        *best_t = t;
        *best_index = index;
    }
}

/* hits_from_nearest for one ray: point o + t d and normal ((high + t d) + low) / |.| with
 * high + low = o - C exactly (C = centers[3 * index]); NaN for a miss (index < 0). */
static inline void cg_hit_geometry(const double *o, const double *d, double t, int64_t index,
                                   const double *centers, double *point, double *normal) {
    if (index < 0) {
        for (int axis = 0; axis < 3; ++axis) point[axis] = normal[axis] = NAN;
        return;
    }
    const double *c = centers + 3 * index;
    double outward[3];
    for (int axis = 0; axis < 3; ++axis) {
        double step = t * d[axis];
        double low;
        double high = cg_two_sum(o[axis], -c[axis], &low);
        point[axis] = o[axis] + step;
        outward[axis] = (high + step) + low;
    }
    double length = sqrt((outward[0] * outward[0] + outward[1] * outward[1]) +
                         outward[2] * outward[2]);
    for (int axis = 0; axis < 3; ++axis) normal[axis] = outward[axis] / length;
}

#endif
