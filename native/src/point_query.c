/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * point_query.c: the nearest surface of query points: spheres through the 4-wide BVH of
 * bvh.h (branch and bound on the boxes' distance, nearest box first), ellipsoids one by
 * one behind a distance bound, with the arithmetic of addon/geometry/point_queries.py
 * (sphere_pairs, ellipsoid_pairs), operation for operation. Compile with
 * -ffp-contract=off.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "bvh.h"
#include "cg_geometry.h"
#include "parallel.h"
#include "sphere_pair.h"

/* Relative slack of every bound (PREFILTER_SLACK in point_queries.py): a box or bound is
 * skipped only when it is farther than the best distance by more than this. */
#define SLACK 1e-12
/* Relative slack of the float32 node test (its rounding is below 2^-20). */
#define NODE_SLACK 1e-5
/* Eberly's longest bisection (MAX_BISECTIONS). */
#define MAX_BISECTIONS 1074
/* Newton steps polishing the bisected root (NEWTON_STEPS). */
#define NEWTON_STEPS 2
/* A point tries its predecessor's nearest sphere first when the two are closer than
 * this many times (squared) the predecessor's distance: neighbours (a mesh's vertices)
 * share their nearest sphere, random points do not. */
#define SEED_REACH 4.0
/* Points per block of the thread pool. */
#define POINTS_PER_BLOCK 256

/* --- spheres ------------------------------------------------------------------------- */

/* sphere_pairs for one pair: the signed distance, and (when point is not NULL) the
 * closest point and outward normal; *inside = c < 0. */
static void sphere_pair(const double *p, const double *center, double r, double *distance,
                        int *inside, double *point, double *normal) {
    double f[3];
    double c = cg_offset_and_c(p, center, r, f);
    double length = sqrt((f[0] * f[0] + f[1] * f[1]) + f[2] * f[2]);
    double d = c / (length + r);
    *distance = d;
    *inside = c < 0.0;
    if (!point) return;
    for (int k = 0; k < 3; ++k) normal[k] = length == 0.0 ? (k == 2 ? 1.0 : 0.0) : f[k] / length;
    int near = fabs(d) <= r;
    for (int k = 0; k < 3; ++k)
        point[k] = near ? p[k] - d * normal[k] : center[k] + r * normal[k];
}

/* A node's four children at once (GCC/Clang vector extensions, SSE or NEON). */
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));

static inline v4f v4f_load(const float *p) {
    v4f value;
    memcpy(&value, p, sizeof value);
    return value;
}

static inline v4f v4f_splat(float x) { return (v4f){x, x, x, x}; }

/* x where take, else y (take: lanes of all ones or zeros) */
static inline v4f v4f_select(v4i take, v4f x, v4f y) {
    return (v4f)((take & (v4i)x) | (~take & (v4i)y));
}

/* The float nearest to x that is >= x (<= x): p rounded so the gaps stay lower bounds. */
static inline float float_up(double x) {
    float f = (float)x; /* moved by at least one ulp when it rounded down (no libm call) */
    return (double)f < x ? f + (fabsf(f) * 0x1p-23f + 0x1p-126f) : f;
}

static inline float float_down(double x) {
    float f = (float)x;
    return (double)f > x ? f - (fabsf(f) * 0x1p-23f + 0x1p-126f) : f;
}

/* A query point as the node test takes it: rounded up and down to float32. */
typedef struct {
    v4f up[3], down[3];
} box_query;

static inline void box_query_setup(const double *p, box_query *query) {
    for (int k = 0; k < 3; ++k) {
        query->up[k] = v4f_splat(float_up(p[k]));
        query->down[k] = v4f_splat(float_down(p[k]));
    }
}

/* The squared distances from the point to the four children's boxes (0 inside), in
 * float32: each gap is below the true one but for its rounding (a few 2^-24), so the
 * bound, less NODE_SLACK, is a lower bound of the true squared distance. */
static inline v4f box_distances2(const cg_node *node, const box_query *query) {
    v4f total = v4f_splat(0.0f), zero = v4f_splat(0.0f);
    for (int k = 0; k < 3; ++k) {
        v4f below = v4f_load(node->box[k]) - query->up[k];
        v4f above = query->down[k] - v4f_load(node->box[3 + k]);
        v4f gap = v4f_select(below > above, below, above);
        gap = v4f_select(gap > zero, gap, zero);
        total += gap * gap;
    }
    return total;
}

/* The float32 bound a box's squared distance must not exceed to be visited, for the best
 * |distance| so far: widened by NODE_SLACK for the float32 rounding of the test. */
static inline float limit2(double best) {
    double widened = best * (1.0 + SLACK);
    return float_up(widened * widened * (1.0 + NODE_SLACK));
}

/* Spheres a query keeps as candidates before the exact arithmetic decides among them. */
#define CANDIDATES 8

typedef struct {
    double lower; /* a lower bound of the sphere's exact |distance| */
    int64_t slot; /* its position in BVH order */
} candidate;

/* One query's search state: an upper bound of the nearest exact |distance|, the spheres
 * that may still be nearest (their lower bound does not exceed it), and the count of the
 * spheres that hold the point among the leaves visited. */
typedef struct {
    double upper;
    candidate kept[CANDIDATES];
    int count;
    int32_t inside;
} sphere_search;

/* The exact |distance| of sphere slot s, and the original index it breaks ties with. */
static inline double exact_distance(const cg_bvh *bvh, int64_t s, const double *p) {
    double d;
    int inside;
    sphere_pair(p, bvh->spheres[s].center, bvh->spheres[s].radius, &d, &inside, NULL, NULL);
    return fabs(d);
}

/* The candidates whose lower bound exceeds the upper bound are dropped; when the list is
 * still full, the exact arithmetic settles it to its nearest sphere. */
static void compact(const cg_bvh *bvh, const double *p, sphere_search *search) {
    int kept = 0;
    for (int i = 0; i < search->count; ++i)
        if (search->kept[i].lower <= search->upper) search->kept[kept++] = search->kept[i];
    search->count = kept;
    if (kept < CANDIDATES) return;
    candidate best = {INFINITY, -1};
    for (int i = 0; i < kept; ++i) {
        int64_t s = search->kept[i].slot;
        double d = exact_distance(bvh, s, p);
        if (d < best.lower || (d == best.lower && bvh->index[s] < bvh->index[best.slot]))
            best = (candidate){d, s};
    }
    search->kept[0] = best;
    search->count = 1;
    search->upper = best.lower < search->upper ? best.lower : search->upper;
}

/* Sphere s against p. The plain |p - C| bounds the exact distance within SLACK (many
 * times its rounding), so only spheres that may be nearest are kept; a sphere that may
 * hold p is counted when the plain |p - C|^2 or, near its surface, the exact c < 0 says so. */
static inline void try_sphere(const cg_bvh *bvh, int64_t s, const double *p,
                              sphere_search *search, int count_inside) {
    const double *center = bvh->spheres[s].center, r = bvh->spheres[s].radius;
    double f[3];
    for (int k = 0; k < 3; ++k) f[k] = p[k] - center[k];
    double ff = (f[0] * f[0] + f[1] * f[1]) + f[2] * f[2], rr = r * r;
    if (count_inside && ff < rr * (1.0 + SLACK)) {
        if (ff < rr * (1.0 - SLACK)) ++search->inside;
        else search->inside += cg_offset_and_c(p, center, r, f) < 0.0;
    }
    double reach = search->upper * (1.0 + SLACK), far = r + reach, deep = r - reach;
    if (ff > far * far * (1.0 + SLACK) || (deep > 0.0 && ff < deep * deep * (1.0 - SLACK)))
        return;
    double length = sqrt(ff), plain = fabs(length - r), slack = SLACK * (length + r);
    if (plain - slack > search->upper) return;
    if (plain + slack < search->upper) search->upper = plain + slack;
    if (search->count == CANDIDATES) compact(bvh, p, search);
    search->kept[search->count++] = (candidate){plain - slack, s};
}

/* The nearest sphere among the candidates left (the lower original index on a tie). */
static int64_t nearest_candidate(const cg_bvh *bvh, const double *p, const sphere_search *search) {
    int left = 0;
    int64_t slot = -1;
    for (int i = 0; i < search->count; ++i)
        if (search->kept[i].lower <= search->upper) {
            ++left;
            slot = search->kept[i].slot;
        }
    if (left == 1) return slot; /* the only one: no exact distance needed to choose it */
    double best = INFINITY;
    slot = -1;
    for (int i = 0; i < search->count; ++i) {
        int64_t s = search->kept[i].slot;
        if (search->kept[i].lower > search->upper) continue;
        double d = exact_distance(bvh, s, p);
        if (slot < 0 || d < best || (d == best && bvh->index[s] < bvh->index[slot])) {
            best = d;
            slot = s;
        }
    }
    return slot;
}

/* Starts loading what a child will need (its node, or its leaf's spheres): the children
 * of a node are found together and visited soon after, so their loads overlap. */
static inline void prefetch_child(const cg_bvh *bvh, uint32_t child) {
    if (child & CG_LEAF) {
        const cg_sphere *first = &bvh->spheres[(child & ~CG_LEAF) >> 3];
        __builtin_prefetch(first);
        __builtin_prefetch((const char *)first + 64);
    } else {
        __builtin_prefetch(&bvh->nodes[child]);
        __builtin_prefetch((const char *)&bvh->nodes[child] + 64);
    }
}

/* The children of a node whose box may hold a nearer sphere, ordered by their bound
 * (nearest last); returns how many. */
static inline int near_children(const cg_node *node, const box_query *query, float limit,
                                float *bounds, int *order) {
    v4f distances = box_distances2(node, query);
    memcpy(bounds, &distances, sizeof distances);
    int kept = 0;
    for (int c = 0; c < CG_BVH_WIDTH; ++c) {
        if (!(node->used >> c & 1) || bounds[c] > limit) continue;
        int at = kept++; /* insertion sort */
        while (at > 0 && bounds[order[at - 1]] < bounds[c]) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = c;
    }
    return kept;
}

/* Every sphere that may be nearest to p, through the BVH nearest box first (branch and
 * bound: a box farther than the upper bound is skipped), and the spheres that hold p:
 * every leaf whose box holds p is visited (its bound is zero). */
static void search_spheres(const cg_bvh *bvh, const double *p, sphere_search *search) {
    struct {
        uint32_t child;
        float bound2;
    } stack[CG_STACK_MAX];
    box_query query;
    box_query_setup(p, &query);
    int64_t top = 0;
    uint32_t child = 0; /* the node visited next, and its box's bound */
    float bound2 = 0.0f, limit = limit2(search->upper);
    for (;;) {
        if (child & CG_LEAF) {
            int64_t first = (child & ~CG_LEAF) >> 3, count = (child & 7) + 1;
            for (int64_t s = first; s < first + count; ++s)
                try_sphere(bvh, s, p, search, bound2 == 0.0f);
            limit = limit2(search->upper);
        } else {
            float bounds[CG_BVH_WIDTH];
            int order[CG_BVH_WIDTH];
            const cg_node *node = &bvh->nodes[child];
            int kept = near_children(node, &query, limit, bounds, order);
            for (int i = 0; i < kept; ++i) prefetch_child(bvh, node->child[order[i]]);
            for (int i = 0; i + 1 < kept; ++i) {
                stack[top].child = node->child[order[i]];
                stack[top++].bound2 = bounds[order[i]];
            }
            if (kept) { /* the nearest child next, without the stack */
                child = node->child[order[kept - 1]];
                bound2 = bounds[order[kept - 1]];
                continue;
            }
        }
        do { /* the nearest waiting child still within the bound */
            if (top == 0) return;
            --top;
            child = stack[top].child;
            bound2 = stack[top].bound2;
        } while (bound2 > limit);
    }
}

typedef struct {
    const cg_bvh *bvh;
    const double *points;
    double *distance_out, *point_out, *normal_out;
    int64_t *index_out;
    int32_t *inside_out;
} sphere_job;

static void sphere_block(void *context, int64_t begin, int64_t end) {
    const sphere_job *job = context;
    const cg_bvh *bvh = job->bvh;
    int64_t previous = -1; /* the sphere nearest to the point before, and how near */
    double previous_distance = INFINITY;
    for (int64_t i = begin; i < end; ++i) {
        const double *p = job->points + 3 * i;
        sphere_search search = {.upper = INFINITY, .count = 0, .inside = 0};
        if (previous >= 0) { /* a neighbour's sphere (mesh vertices come in order) */
            const double *q = p - 3;
            double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
            if ((dx * dx + dy * dy) + dz * dz <= SEED_REACH * previous_distance * previous_distance)
                try_sphere(bvh, previous, p, &search, 0);
        }
        search_spheres(bvh, p, &search);
        int64_t slot = nearest_candidate(bvh, p, &search);
        int inside;
        sphere_pair(p, bvh->spheres[slot].center, bvh->spheres[slot].radius,
                    job->distance_out + i, &inside, job->point_out + 3 * i,
                    job->normal_out + 3 * i);
        previous = slot;
        previous_distance = fabs(job->distance_out[i]);
        job->index_out[i] = bvh->index[slot];
        job->inside_out[i] = search.inside;
    }
}

int32_t cg_bvh_closest(const cg_bvh *bvh, int64_t n, const double *points, double *distance_out,
                       double *point_out, double *normal_out, int64_t *index_out,
                       int32_t *inside_out, int32_t threads) {
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (!bvh) return CG_ERR_NULL;
    if (n > 0 && (!points || !distance_out || !point_out || !normal_out || !index_out ||
                  !inside_out))
        return CG_ERR_NULL;
    sphere_job job = {.bvh = bvh,
                      .points = points,
                      .distance_out = distance_out,
                      .point_out = point_out,
                      .normal_out = normal_out,
                      .index_out = index_out,
                      .inside_out = inside_out};
    cg_parallel_for(n, POINTS_PER_BLOCK, threads, sphere_block, &job);
    return CG_OK;
}

/* --- ellipsoids (Eberly) --------------------------------------------------------------- */

/* _split and _two_product: a * b = product + *error exactly (Dekker) */
static inline void split(double a, double *high, double *low) {
    double scaled = CG_SPLITTER * a;
    *high = scaled - (scaled - a);
    *low = a - *high;
}

static inline double two_product(double a, double b, double *error) {
    double product = a * b, a_high, a_low, b_high, b_low;
    split(a, &a_high, &a_low);
    split(b, &b_high, &b_low);
    *error = ((a_high * b_high - product) + a_high * b_low + a_low * b_high) + a_low * b_low;
    return product;
}

/* _shifted: t + e^2 in two doubles for t = t + t_low */
static inline double shifted(double t, double t_low, double e, double *low) {
    double square_low, sum_low;
    double square = cg_two_square(e, &square_low);
    double high = cg_two_sum(t, square, &sum_low);
    return cg_two_sum(high, sum_low + (t_low + square_low), low);
}

/* _level_at: F(t) = sum_k (e_k y_k / (t + e_k^2))^2 - 1 in two doubles, rounded once */
static double level_at(double t, double t_low, const double *y, const double *e, int n) {
    double total = -1.0, total_low = 0.0;
    for (int k = 0; k < n; ++k) {
        double denominator_low, numerator_low, product_low, term_low, error;
        double denominator = shifted(t, t_low, e[k], &denominator_low);
        double numerator = two_product(e[k], y[k], &numerator_low);
        double quotient = numerator / denominator;
        double product = two_product(quotient, denominator, &product_low);
        double remainder =
            (((numerator - product) - product_low) + numerator_low) - quotient * denominator_low;
        double quotient_low = remainder / denominator;
        double term = cg_two_square(quotient, &term_low);
        term_low = term_low + 2.0 * quotient * quotient_low;
        total = cg_two_sum(total, term, &error);
        total_low = total_low + (error + term_low);
    }
    return total + total_low;
}

/* _slope_at: F'(t) in float64 */
static double slope_at(double t, double t_low, const double *y, const double *e, int n) {
    double total = 0.0;
    for (int k = 0; k < n; ++k) {
        double ignored;
        double denominator = shifted(t, t_low, e[k], &ignored);
        double quotient = (e[k] * y[k]) / denominator;
        total = total + quotient * quotient / denominator;
    }
    return -2.0 * total;
}

/* _robust_length of n values, all > 0 */
static double robust_length(const double *v, int n) {
    double largest = v[0];
    for (int k = 1; k < n; ++k) largest = cg_np_maximum(largest, v[k]);
    double total = 0.0;
    for (int k = 0; k < n; ++k) {
        double scaled = v[k] / largest;
        total = k == 0 ? scaled * scaled : total + scaled * scaled;
    }
    return largest * sqrt(total);
}

/* _bisect for one root: sum_k (n_k / (s + r_k))^2 = 1 in [s0, s1] */
static double bisect(const double *numerators, const double *ratios, int n, double s0,
                     double s1) {
    double s = 0.0;
    for (int i = 0; i < MAX_BISECTIONS; ++i) {
        s = 0.5 * (s0 + s1);
        if (s == s0 || s == s1) break;
        double total = 0.0;
        for (int k = 0; k < n; ++k) {
            double term = numerators[k] / (s + ratios[k]);
            total = k == 0 ? term * term : total + term * term;
        }
        double g = total - 1.0;
        if (g > 0.0) s0 = s;
        else if (g < 0.0) s1 = s;
        else break;
    }
    return s;
}

/* _general_root over n = 2 or 3 coordinates: every a_k > 0, f descending, level F(0) */
static double general_root(const double *a, const double *f, int n, double level, double *x) {
    if (level == 0.0) {
        for (int k = 0; k < n; ++k) x[k] = a[k];
        return 0.0;
    }
    double last = f[n - 1], ratios[3], z[3], numerators[3], w[3];
    for (int k = 0; k < n; ++k) {
        ratios[k] = k < n - 1 ? (f[k] / last) * (f[k] / last) : 1.0;
        z[k] = a[k] / f[k];
        numerators[k] = k < n - 1 ? ratios[k] * z[k] : z[k];
    }
    double s1 = level < 0.0 ? 0.0 : robust_length(numerators, n) - 1.0;
    double t = bisect(numerators, ratios, n, z[n - 1] - 1.0, s1) * (last * last), t_low = 0.0;
    for (int i = 0; i < NEWTON_STEPS; ++i) {
        double step = level_at(t, t_low, a, f, n) / slope_at(t, t_low, a, f, n);
        double error;
        double moved = cg_two_sum(t, -(isfinite(step) ? step : 0.0), &error);
        t = cg_two_sum(moved, t_low + error, &t_low);
    }
    double total = 0.0;
    for (int k = 0; k < n; ++k) {
        double ignored;
        w[k] = a[k] / shifted(t, t_low, f[k], &ignored);
        x[k] = (f[k] * f[k]) * w[k];
        total = k == 0 ? w[k] * w[k] : total + w[k] * w[k];
    }
    return fabs(t) * sqrt(total);
}

/* _ellipse: e0 >= e1 > 0, y0, y1 >= 0; writes x0, x1, returns the distance */
static double ellipse(double e0, double e1, double y0, double y1, double *x0, double *x1) {
    if (y1 > 0.0) {
        if (y0 > 0.0) {
            double a[2] = {y0, y1}, f[2] = {e0, e1}, x[2];
            double distance = general_root(a, f, 2, level_at(0.0, 0.0, a, f, 2), x);
            *x0 = x[0];
            *x1 = x[1];
            return distance;
        }
        *x0 = 0.0;
        *x1 = e1;
        return fabs(y1 - e1);
    }
    double numerator = e0 * y0, denominator = (e0 - e1) * (e0 + e1);
    if (numerator < denominator) {
        double square_low;
        double square = cg_two_square(e1, &square_low);
        double rest = -level_at(-square, -square_low, &y0, &e0, 1); /* 1 - ratio^2 */
        double p1 = e1 * sqrt(rest);
        double gap = (y0 * (e1 * e1)) / denominator;
        *x0 = e0 * (numerator / denominator);
        *x1 = p1;
        return sqrt(gap * gap + p1 * p1);
    }
    *x0 = e0;
    *x1 = 0.0;
    return fabs(y0 - e0);
}

/* _ellipsoid_octant: e descending, y >= 0, g its level; writes x, returns the distance */
static double ellipsoid_octant(const double *e, const double *y, double g, double *x) {
    if (y[2] > 0.0) {
        if (y[1] > 0.0 && y[0] > 0.0) return general_root(y, e, 3, g, x);
        for (int zero = 0; zero < 2; ++zero) {
            int kept = 1 - zero;
            if (y[zero] <= 0.0 && y[kept] > 0.0) {
                x[zero] = 0.0;
                return ellipse(e[kept], e[2], y[kept], y[2], &x[kept], &x[2]);
            }
        }
        x[0] = x[1] = 0.0;
        x[2] = e[2];
        return fabs(y[2] - e[2]);
    }
    double denominators[2] = {(e[0] - e[2]) * (e[0] + e[2]), (e[1] - e[2]) * (e[1] + e[2])};
    double numerators[2] = {e[0] * y[0], e[1] * y[1]};
    if (numerators[0] < denominators[0] && numerators[1] < denominators[1]) {
        double square_low;
        double square = cg_two_square(e[2], &square_low);
        double discriminant = -level_at(-square, -square_low, y, e, 2); /* 1 - sum xde^2 */
        if (discriminant > 0.0) {
            x[0] = e[0] * (numerators[0] / denominators[0]);
            x[1] = e[1] * (numerators[1] / denominators[1]);
            x[2] = e[2] * sqrt(discriminant);
            double squared = e[2] * e[2];
            double dx = (y[0] * squared) / denominators[0], dy = (y[1] * squared) / denominators[1];
            return sqrt((dx * dx + dy * dy) + x[2] * x[2]);
        }
    }
    x[2] = 0.0;
    return ellipse(e[0], e[1], y[0], y[1], &x[0], &x[1]);
}

/* _local: R (p - T) and |p - T| */
static double to_local(const double *frame, const double *p, double *y) {
    const double *rotation = frame, *center = frame + 9;
    double q[3];
    for (int k = 0; k < 3; ++k) q[k] = p[k] - center[k];
    for (int row = 0; row < 3; ++row)
        y[row] = (rotation[3 * row] * q[0] + rotation[3 * row + 1] * q[1]) +
                 rotation[3 * row + 2] * q[2];
    return sqrt((q[0] * q[0] + q[1] * q[1]) + q[2] * q[2]);
}

/* _level: F(0), negative inside */
static double level(const double *y, const double *e) { return level_at(0.0, 0.0, y, e, 3); }

/* ellipsoid_pairs for one pair, y and g given: signed distance, point, normal (world) */
static double ellipsoid_pair(const double *frame, const double *y, double g, double *point,
                             double *normal) {
    const double *rotation = frame, *center = frame + 9, *e = frame + 12;
    double sign[3], a[3], x[3], gradient[3];
    for (int k = 0; k < 3; ++k) {
        sign[k] = y[k] < 0.0 ? -1.0 : 1.0;
        a[k] = fabs(y[k]);
    }
    double distance = ellipsoid_octant(e, a, g, x);
    for (int k = 0; k < 3; ++k) {
        x[k] = sign[k] * x[k];
        gradient[k] = x[k] / (e[k] * e[k]);
    }
    double length = sqrt((gradient[0] * gradient[0] + gradient[1] * gradient[1]) +
                         gradient[2] * gradient[2]);
    for (int k = 0; k < 3; ++k) gradient[k] = gradient[k] / length;
    if (point) {
        for (int j = 0; j < 3; ++j) {
            point[j] = center[j] + ((rotation[j] * x[0] + rotation[3 + j] * x[1]) +
                                    rotation[6 + j] * x[2]);
            normal[j] = (rotation[j] * gradient[0] + rotation[3 + j] * gradient[1]) +
                        rotation[6 + j] * gradient[2];
        }
    }
    return g < 0.0 ? -distance : distance;
}

typedef struct {
    int64_t k;
    const double *frames, *points;
    double *distance_out, *point_out, *normal_out;
    int64_t *index_out;
    int32_t *inside_out;
} ellipsoid_job;

static void ellipsoid_block(void *context, int64_t begin, int64_t end) {
    const ellipsoid_job *job = context;
    for (int64_t i = begin; i < end; ++i) {
        const double *p = job->points + 3 * i;
        double best = INFINITY;
        int64_t best_index = -1;
        int32_t inside = 0;
        for (int64_t j = 0; j < job->k; ++j) {
            const double *frame = job->frames + CG_ELLIPSOID_DOUBLES * j, *e = frame + 12;
            double y[3];
            double length = to_local(frame, p, y);
            double g = level(y, e);
            inside += g < 0.0;
            double slack = SLACK * (length + e[0]);
            double lower = cg_np_maximum(cg_np_maximum(length - e[0], e[2] - length), 0.0);
            if (lower - slack > best) continue;
            double d = fabs(ellipsoid_pair(frame, y, g, NULL, NULL));
            if (d < best) {
                best = d;
                best_index = j;
            }
        }
        const double *frame = job->frames + CG_ELLIPSOID_DOUBLES * best_index;
        double y[3];
        to_local(frame, p, y);
        job->distance_out[i] = ellipsoid_pair(frame, y, level(y, frame + 12),
                                              job->point_out + 3 * i, job->normal_out + 3 * i);
        job->index_out[i] = best_index;
        job->inside_out[i] = inside;
    }
}

int32_t cg_ellipsoids_closest(int64_t n, const double *points, int64_t k, const double *frames,
                              double *distance_out, double *point_out, double *normal_out,
                              int64_t *index_out, int32_t *inside_out, int32_t threads) {
    if (n < 0 || n > INT64_MAX / 3 || k < 1 || k > INT64_MAX / CG_ELLIPSOID_DOUBLES)
        return CG_ERR_SIZE;
    if (!frames) return CG_ERR_NULL;
    if (n > 0 && (!points || !distance_out || !point_out || !normal_out || !index_out ||
                  !inside_out))
        return CG_ERR_NULL;
    ellipsoid_job job = {.k = k,
                         .frames = frames,
                         .points = points,
                         .distance_out = distance_out,
                         .point_out = point_out,
                         .normal_out = normal_out,
                         .index_out = index_out,
                         .inside_out = inside_out};
    cg_parallel_for(n, POINTS_PER_BLOCK / 4, threads, ellipsoid_block, &job);
    return CG_OK;
}
