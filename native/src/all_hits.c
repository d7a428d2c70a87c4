/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * all_hits.c: every root of every sphere along each ray within [t_min, t_max], sorted
 * by t (ties: the lower sphere index first, a sphere's entry before its exit), as
 * addon/geometry/queries.py's all_hits_prepared lists them, bit for bit.
 *
 * Two passes so that the caller allocates exactly what the result needs: the count pass
 * writes each ray's number of hits (at most max_hits), the caller turns the counts into
 * offsets, and the fill pass lists the hits again and writes them at those offsets,
 * checking that each ray's count is still the one the offsets give. Brute force runs
 * every pair; with a BVH only the spheres of the leaves the ray meets are tried (the
 * padded boxes hold both roots of every sphere, see bvh.h).
 */
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>

#include "bvh.h"
#include "cg_geometry.h"
#include "parallel.h"
#include "sphere_pair.h"

typedef struct {
    double t;
    int64_t index;
    uint8_t entering;
} hit;

/* The hits of one ray: counted only, or collected in a buffer that grows as needed. */
typedef struct {
    const cg_bvh *bvh;
    const double *o, *d;
    double t_min, t_max;
    int counting;
    hit *hits;
    int64_t count, capacity;
    int failed;
} ray_hits;

static void add_hit(ray_hits *ray, double t, int64_t index, uint8_t entering) {
    if (!ray->counting && ray->count == ray->capacity) {
        int64_t capacity = ray->capacity ? 2 * ray->capacity : 64;
        hit *grown = realloc(ray->hits, sizeof(hit) * (size_t)capacity);
        if (!grown) {
            ray->failed = 1;
            return;
        }
        ray->hits = grown;
        ray->capacity = capacity;
    }
    if (!ray->counting) ray->hits[ray->count] = (hit){t, index, entering};
    ray->count += 1;
}

/* Both roots of one pair, those within the ray's interval (numpy's mask
 * delta >= 0 & t >= t_min & t <= t_max, for t_near and for t_far). */
static void add_pair(ray_hits *ray, const double *center, double radius, int64_t index) {
    double f[3], t_near, t_far;
    double c = cg_offset_and_c(ray->o, center, radius, f);
    double delta = cg_pair_roots_offset(f, c, ray->d, radius, &t_near, &t_far);
    if (!(delta >= 0.0)) return;
    if (t_near >= ray->t_min && t_near <= ray->t_max) add_hit(ray, t_near, index, 1);
    if (t_far >= ray->t_min && t_far <= ray->t_max) add_hit(ray, t_far, index, 0);
}

static int visit_leaf(void *context, int64_t first, int64_t count) {
    ray_hits *ray = context;
    for (int64_t s = first; s < first + count; ++s)
        add_pair(ray, ray->bvh->spheres[s].center, ray->bvh->spheres[s].radius,
                 ray->bvh->index[s]);
    return ray->failed;
}

/* Order of numpy's lexsort((~entering, index, t)): t, then index, then entry first. */
static int compare_hits(const void *x, const void *y) {
    const hit *a = x, *b = y;
    if (a->t != b->t) return a->t < b->t ? -1 : 1; /* never NaN: NaN fails the interval */
    if (a->index != b->index) return a->index < b->index ? -1 : 1;
    return (int)b->entering - (int)a->entering;
}

typedef struct {
    const cg_bvh *bvh;
    const double *origins, *directions, *t_min, *t_max, *centers, *radii;
    int64_t m, max_hits;
    const int64_t *offsets; /* NULL in the count pass */
    int64_t *counts_out;
    double *t_out;
    int64_t *index_out;
    uint8_t *entering_out;
    _Atomic int32_t status;
} all_hits_job;

static void hits_block(void *context, int64_t begin, int64_t end) {
    all_hits_job *job = context;
    ray_hits ray = {job->bvh, NULL, NULL, 0.0, 0.0, job->offsets == NULL, NULL, 0, 0, 0};
    int32_t status = CG_OK;
    for (int64_t i = begin; i < end && status == CG_OK; ++i) {
        ray.o = job->origins + 3 * i;
        ray.d = job->directions + 3 * i;
        ray.t_min = job->t_min[i];
        ray.t_max = job->t_max[i];
        ray.count = 0;
        if (job->bvh)
            cg_bvh_visit(job->bvh, ray.o, ray.d, ray.t_min, ray.t_max, visit_leaf, &ray);
        else
            for (int64_t j = 0; j < job->m; ++j)
                add_pair(&ray, job->centers + 3 * j, job->radii[j], j);
        int64_t kept = job->max_hits >= 0 && ray.count > job->max_hits ? job->max_hits : ray.count;
        if (ray.failed) {
            status = CG_ERR_MEMORY;
        } else if (ray.counting) {
            job->counts_out[i] = kept;
        } else if (job->offsets[i + 1] - job->offsets[i] != kept) {
            status = CG_ERR_SIZE; /* the offsets are not those of the count pass */
        } else {
            qsort(ray.hits, (size_t)ray.count, sizeof(hit), compare_hits);
            for (int64_t h = 0, at = job->offsets[i]; h < kept; ++h, ++at) {
                job->t_out[at] = ray.hits[h].t;
                job->index_out[at] = ray.hits[h].index;
                job->entering_out[at] = ray.hits[h].entering;
            }
        }
    }
    if (status != CG_OK) job->status = status;
    free(ray.hits);
}

static int32_t check_input(const cg_bvh *bvh, int64_t n, const double *origins,
                           const double *directions, const double *t_min, const double *t_max,
                           int64_t m, const double *centers, const double *radii) {
    if (n < 0 || n > INT64_MAX / 3 - 1) return CG_ERR_SIZE;
    if (n > 0 && (!origins || !directions || !t_min || !t_max)) return CG_ERR_NULL;
    if (bvh) return CG_OK;
    if (m < 0 || m > INT64_MAX / 3) return CG_ERR_SIZE;
    if (m > 0 && (!centers || !radii)) return CG_ERR_NULL;
    return CG_OK;
}

static int32_t run(all_hits_job *job, int64_t n, int32_t threads) {
    atomic_init(&job->status, CG_OK);
    cg_parallel_for(n, CG_RAYS_PER_BLOCK / 4, threads, hits_block, job);
    return atomic_load(&job->status);
}

int32_t cg_spheres_all_hits_count(const cg_bvh *bvh, int64_t n, const double *origins,
                                  const double *directions, const double *t_min,
                                  const double *t_max, int64_t m, const double *centers,
                                  const double *radii, int64_t max_hits, int64_t *counts_out,
                                  int32_t threads) {
    int32_t status = check_input(bvh, n, origins, directions, t_min, t_max, m, centers, radii);
    if (status != CG_OK) return status;
    if (n > 0 && !counts_out) return CG_ERR_NULL;
    all_hits_job job = {.bvh = bvh, .origins = origins, .directions = directions,
                        .t_min = t_min, .t_max = t_max, .centers = centers, .radii = radii,
                        .m = m, .max_hits = max_hits, .counts_out = counts_out,
                        .status = CG_OK};
    return run(&job, n, threads);
}

int32_t cg_spheres_all_hits_fill(const cg_bvh *bvh, int64_t n, const double *origins,
                                 const double *directions, const double *t_min,
                                 const double *t_max, int64_t m, const double *centers,
                                 const double *radii, int64_t max_hits, const int64_t *offsets,
                                 int64_t capacity, double *t_out, int64_t *index_out,
                                 uint8_t *entering_out, int32_t threads) {
    int32_t status = check_input(bvh, n, origins, directions, t_min, t_max, m, centers, radii);
    if (status != CG_OK) return status;
    if (!offsets) return CG_ERR_NULL;
    if (offsets[0] != 0 || capacity < 0) return CG_ERR_SIZE;
    for (int64_t i = 0; i < n; ++i)
        if (offsets[i + 1] < offsets[i]) return CG_ERR_SIZE;
    if (offsets[n] > capacity) return CG_ERR_SIZE;
    if (offsets[n] > 0 && (!t_out || !index_out || !entering_out)) return CG_ERR_NULL;
    all_hits_job job = {.bvh = bvh, .origins = origins, .directions = directions,
                        .t_min = t_min, .t_max = t_max, .centers = centers, .radii = radii,
                        .m = m, .max_hits = max_hits, .offsets = offsets, .t_out = t_out,
                        .index_out = index_out, .entering_out = entering_out,
                        .status = CG_OK};
    return run(&job, n, threads);
}
