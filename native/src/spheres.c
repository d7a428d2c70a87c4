/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * spheres.c: every ray against every sphere (nearest hit and any hit), and the points
 * and normals of chosen hits, with the arithmetic of addon/geometry/kernel.py.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "cg_geometry.h"
#include "parallel.h"
#include "sphere_pair.h"

int32_t cg_abi_version(void) { return CG_ABI_VERSION; }

int32_t cg_processor_count(void) { return cg_processors(); }

typedef struct {
    const double *origins, *directions, *t_min, *t_max, *centers, *radii;
    int64_t m;
    double *t_out;
    int64_t *index_out;
    uint8_t *occluded_out;
} brute_job;

/* Spheres whose per-sphere terms (f = o - C, the exact c) a block keeps for rays that
 * share their origin with the ray before (camera rays): the terms are then computed
 * once per origin instead of once per pair. */
#define CACHED_SPHERES 8

static void nearest_block(void *context, int64_t begin, int64_t end) {
    const brute_job *job = context;
    double f[CACHED_SPHERES][3], c[CACHED_SPHERES];
    const double *cached_origin = NULL;
    for (int64_t i = begin; i < end; ++i) {
        const double *o = job->origins + 3 * i, *d = job->directions + 3 * i;
        double best_t = INFINITY;
        int64_t best_index = -1;
        if (job->m <= CACHED_SPHERES) {
            if (!cached_origin || o[0] != cached_origin[0] || o[1] != cached_origin[1] ||
                o[2] != cached_origin[2]) {
                for (int64_t j = 0; j < job->m; ++j)
                    c[j] = cg_offset_and_c(o, job->centers + 3 * j, job->radii[j], f[j]);
                cached_origin = o;
            }
            double a = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
            for (int64_t j = 0; j < job->m; ++j) {
                if (!cg_may_hit(f[j], d, a, job->radii[j])) continue;
                double t = cg_pair_hit_t_offset(f[j], c[j], d, job->radii[j], job->t_min[i],
                                                job->t_max[i]);
                if (t < best_t) {
                    best_t = t;
                    best_index = j;
                }
            }
        } else {
            for (int64_t j = 0; j < job->m; ++j) {
                double t = cg_pair_hit_t(o, d, job->centers + 3 * j, job->radii[j],
                                         job->t_min[i], job->t_max[i]);
                if (t < best_t) { /* ascending j: the first of equal t is the lowest index */
                    best_t = t;
                    best_index = j;
                }
            }
        }
        job->t_out[i] = best_t;
        job->index_out[i] = best_index;
    }
}

static void occluded_block(void *context, int64_t begin, int64_t end) {
    const brute_job *job = context;
    for (int64_t i = begin; i < end; ++i) {
        const double *o = job->origins + 3 * i, *d = job->directions + 3 * i;
        uint8_t occluded = 0;
        for (int64_t j = 0; j < job->m && !occluded; ++j)
            occluded = cg_pair_hit_t(o, d, job->centers + 3 * j, job->radii[j], job->t_min[i],
                                     job->t_max[i]) < INFINITY;
        job->occluded_out[i] = occluded;
    }
}

static int32_t check_rays(int64_t n, const double *origins, const double *directions,
                          const double *t_min, const double *t_max) {
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (n > 0 && (!origins || !directions || !t_min || !t_max)) return CG_ERR_NULL;
    return CG_OK;
}

static int32_t check_spheres(int64_t m, const double *centers, const double *radii) {
    if (m < 0 || m > INT64_MAX / 3) return CG_ERR_SIZE;
    if (m > 0 && (!centers || !radii)) return CG_ERR_NULL;
    return CG_OK;
}

int32_t cg_spheres_nearest_brute(int64_t n, const double *origins, const double *directions,
                                 const double *t_min, const double *t_max, int64_t m,
                                 const double *centers, const double *radii, double *t_out,
                                 int64_t *index_out, int32_t threads) {
    int32_t status = check_rays(n, origins, directions, t_min, t_max);
    if (status == CG_OK) status = check_spheres(m, centers, radii);
    if (status != CG_OK) return status;
    if (n > 0 && (!t_out || !index_out)) return CG_ERR_NULL;
    brute_job job = {origins, directions, t_min, t_max, centers, radii, m, t_out, index_out,
                     NULL};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, nearest_block, &job);
    return CG_OK;
}

int32_t cg_spheres_occluded_brute(int64_t n, const double *origins, const double *directions,
                                  const double *t_min, const double *t_max, int64_t m,
                                  const double *centers, const double *radii,
                                  uint8_t *occluded_out, int32_t threads) {
    int32_t status = check_rays(n, origins, directions, t_min, t_max);
    if (status == CG_OK) status = check_spheres(m, centers, radii);
    if (status != CG_OK) return status;
    if (n > 0 && !occluded_out) return CG_ERR_NULL;
    brute_job job = {origins, directions, t_min, t_max, centers, radii, m, NULL, NULL,
                     occluded_out};
    cg_parallel_for(n, CG_RAYS_PER_BLOCK, threads, occluded_block, &job);
    return CG_OK;
}

typedef struct {
    const double *origins, *directions, *t, *centers;
    const int64_t *index;
    double *point_out, *normal_out;
} geometry_job;

static void geometry_block(void *context, int64_t begin, int64_t end) {
    const geometry_job *job = context;
    for (int64_t i = begin; i < end; ++i)
        cg_hit_geometry(job->origins + 3 * i, job->directions + 3 * i, job->t[i],
                        job->index[i], job->centers, job->point_out + 3 * i,
                        job->normal_out + 3 * i);
}

int32_t cg_spheres_hit_geometry(int64_t n, const double *origins, const double *directions,
                                const double *t, const int64_t *index, int64_t m,
                                const double *centers, double *point_out, double *normal_out,
                                int32_t threads) {
    if (n < 0 || n > INT64_MAX / 3 || m < 0 || m > INT64_MAX / 3) return CG_ERR_SIZE;
    if (n > 0 && (!origins || !directions || !t || !index || !point_out || !normal_out))
        return CG_ERR_NULL;
    for (int64_t i = 0; i < n; ++i)
        if (index[i] >= m) return CG_ERR_SIZE;
    if (m > 0 && !centers) return CG_ERR_NULL;
    geometry_job job = {origins, directions, t, centers, index, point_out, normal_out};
    cg_parallel_for(n, 4 * CG_RAYS_PER_BLOCK, threads, geometry_block, &job);
    return CG_OK;
}
