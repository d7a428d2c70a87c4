/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * shade.c: a render of spheres in one call: camera rays, their nearest hits, the hit
 * normals and, for the Shadow pass, Lambert shading by sun and point lights with hard
 * shadows from occlusion rays and its display image, with the arithmetic of
 * addon/geometry/camera.py (camera_rays, shade_pass), kernel.py (the hits) and
 * lighting.py (direct_light), bit for bit.
 *
 * The pixels are done in chunks; each stage of a chunk runs on every thread: the rays
 * (here), the nearest hits (cg_bvh_nearest), points and normals
 * (cg_spheres_hit_geometry), the shadow rays of each light (here), their occlusion
 * (cg_bvh_occluded), the sum of the lights and the image (here). A pixel whose shadow ray need not be
 * cast gets an empty interval (t_min 1 > t_max 0), which no traversal enters.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "cg_geometry.h"
#include "parallel.h"
#include "sphere_pair.h"

#define CHUNK (1 << 16)
#define CG_PI 3.141592653589793 /* numpy.pi */

/* Per-chunk arrays (CHUNK entries each). */
typedef struct {
    double *origins, *directions, *t_min, *t_max, *point;
    double *shadow_origins, *shadow_directions, *shadow_min, *shadow_max, *weight;
    uint8_t *lit, *occluded;
} chunk_arrays;

typedef struct {
    /* camera */
    int64_t width, first;
    const double *x, *y, *camera;
    int32_t orthographic;
    double clip_start, clip_end;
    /* lights */
    const double *light;
    chunk_arrays a;
    const double *normal, *t;
    const int64_t *index;
    double *light_out;
    float *image_out;
} render_job;

/* camera_rays: the ray of pixel first + i (rows from the bottom, left to right). */
static void rays_block(void *context, int64_t begin, int64_t end) {
    const render_job *job = context;
    const double *r = job->camera, *location = job->camera + 9;
    for (int64_t i = begin; i < end; ++i) {
        int64_t pixel = job->first + i;
        double x = job->x[pixel % job->width], y = job->y[pixel / job->width];
        double *o = job->a.origins + 3 * i, *d = job->a.directions + 3 * i;
        if (job->orthographic) {
            for (int k = 0; k < 3; ++k) {
                o[k] = (location[k] + x * r[3 * k]) + y * r[3 * k + 1];
                d[k] = -r[3 * k + 2];
            }
            job->a.t_min[i] = job->clip_start;
            job->a.t_max[i] = job->clip_end;
            continue;
        }
        double length = sqrt((x * x + y * y) + 1.0);
        double local[3] = {x / length, y / length, -1.0 / length};
        for (int k = 0; k < 3; ++k) {
            o[k] = location[k];
            d[k] = (local[0] * r[3 * k] + local[1] * r[3 * k + 1]) + local[2] * r[3 * k + 2];
        }
        job->a.t_min[i] = job->clip_start * length;
        job->a.t_max[i] = job->clip_end * length;
    }
}

/* direct_light, one light: the shadow ray of each hit facing it, and its weight
 * cos · E (0 where no ray is cast). */
static void shadow_rays_block(void *context, int64_t begin, int64_t end) {
    const render_job *job = context;
    const double *light = job->light;
    const chunk_arrays *a = &job->a;
    for (int64_t i = begin; i < end; ++i) {
        const double *p = a->point + 3 * i, *n = job->normal + 3 * i;
        double *o = a->shadow_origins + 3 * i, *towards = a->shadow_directions + 3 * i;
        double reach = INFINITY, irradiance = light[7];
        a->lit[i] = 0;
        if (job->index[i] >= 0) {
            if (light[0] == 0.0) { /* sun: the unit vector towards it */
                for (int k = 0; k < 3; ++k) towards[k] = light[1 + k];
            } else { /* point light at light[1..3]: P / (4 pi d^2) */
                double offset[3] = {light[1] - p[0], light[2] - p[1], light[3] - p[2]};
                reach = sqrt((offset[0] * offset[0] + offset[1] * offset[1]) +
                             offset[2] * offset[2]);
                for (int k = 0; k < 3; ++k) towards[k] = offset[k] / reach;
                irradiance = light[7] / ((4.0 * CG_PI) * (reach * reach));
            }
            double size = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
            double t_min = 1e-9 * (1.0 + size); /* lighting.surface_t_min */
            double cosine = (n[0] * towards[0] + n[1] * towards[1]) + n[2] * towards[2];
            if (cosine > 0.0 && reach > t_min) {
                for (int k = 0; k < 3; ++k) o[k] = p[k];
                a->shadow_min[i] = t_min;
                a->shadow_max[i] = nextafter(reach, 0.0);
                a->weight[i] = cosine * irradiance;
                a->lit[i] = 1;
            }
        }
        if (!a->lit[i]) { /* no ray: an empty interval from a harmless origin */
            for (int k = 0; k < 3; ++k) {
                o[k] = 0.0;
                towards[k] = k == 2 ? 1.0 : 0.0;
            }
            a->shadow_min[i] = 1.0;
            a->shadow_max[i] = 0.0;
        }
    }
}

/* color += (cos · E) · light color where the shadow ray is free. */
static void add_light_block(void *context, int64_t begin, int64_t end) {
    const render_job *job = context;
    const double *color = job->light + 4;
    for (int64_t i = begin; i < end; ++i) {
        if (!job->a.lit[i] || job->a.occluded[i]) continue;
        for (int k = 0; k < 3; ++k)
            job->light_out[3 * i + k] = job->light_out[3 * i + k] + job->a.weight[i] * color[k];
    }
}

/* shade_pass as float32 RGBA, alpha = hit, RGB zero on misses: "SHADOW" (with lights)
 * clip(light / pi, 0, 1); "LAMBERT" (without) max(-n.d, 0) in every channel. */
static void image_block(void *context, int64_t begin, int64_t end) {
    const render_job *job = context;
    for (int64_t i = begin; i < end; ++i) {
        float *pixel = job->image_out + 4 * i;
        int hit = isfinite(job->t[i]);
        const double *n = job->normal + 3 * i, *d = job->a.directions + 3 * i;
        double lambert = cg_np_maximum(-((n[0] * d[0] + n[1] * d[1]) + n[2] * d[2]), 0.0);
        for (int k = 0; k < 3; ++k) {
            double value = lambert;
            if (job->light_out) {
                value = job->light_out[3 * i + k] / CG_PI;
                value = value < 0.0 ? 0.0 : value > 1.0 ? 1.0 : value;
            }
            pixel[k] = hit ? (float)value : 0.0f;
        }
        pixel[3] = hit ? 1.0f : 0.0f;
    }
}

static void free_chunk(chunk_arrays *a) {
    double *arrays[] = {a->origins,           a->directions, a->t_min,      a->t_max,
                        a->point,             a->shadow_origins,         a->shadow_directions,
                        a->shadow_min,        a->shadow_max, a->weight};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; ++i) free(arrays[i]);
    free(a->lit);
    free(a->occluded);
}

static int allocate_chunk(chunk_arrays *a, int with_light) {
    size_t n = CHUNK, triple = 3 * sizeof(double) * n, single = sizeof(double) * n;
    a->origins = malloc(triple);
    a->directions = malloc(triple);
    a->t_min = malloc(single);
    a->t_max = malloc(single);
    a->point = malloc(triple);
    if (with_light) {
        a->shadow_origins = malloc(triple);
        a->shadow_directions = malloc(triple);
        a->shadow_min = malloc(single);
        a->shadow_max = malloc(single);
        a->weight = malloc(single);
        a->lit = malloc(n);
        a->occluded = malloc(n);
    }
    return a->origins && a->directions && a->t_min && a->t_max && a->point &&
           (!with_light || (a->shadow_origins && a->shadow_directions && a->shadow_min &&
                            a->shadow_max && a->weight && a->lit && a->occluded));
}

int32_t cg_render_spheres(const cg_bvh *bvh, int64_t m, const double *centers, int64_t width,
                          int64_t height, const double *x, const double *y,
                          const double *camera, int32_t orthographic, double clip_start,
                          double clip_end, int64_t begin, int64_t end, int64_t light_count,
                          const double *lights, double *t_out, int64_t *index_out,
                          double *normal_out, double *light_out, float *image_out,
                          int32_t threads) {
    if (!bvh || !centers || !x || !y || !camera) return CG_ERR_NULL;
    if (m != cg_bvh_sphere_count(bvh) || width < 1 || height < 1 || width > INT64_MAX / height ||
        begin < 0 || begin > end || end > width * height || light_count < 0 ||
        light_count > INT64_MAX / 8)
        return CG_ERR_SIZE;
    if (end > begin && (!t_out || !index_out || !normal_out)) return CG_ERR_NULL;
    if (light_count > 0 && (!lights || (end > begin && !light_out))) return CG_ERR_NULL;
    chunk_arrays a = {0};
    if (!allocate_chunk(&a, light_count > 0)) {
        free_chunk(&a);
        return CG_ERR_MEMORY;
    }
    int32_t status = CG_OK;
    render_job job = {width, 0, x, y, camera, orthographic, clip_start, clip_end, NULL, a,
                      NULL, NULL, NULL, NULL, NULL};
    for (int64_t first = begin; first < end && status == CG_OK; first += CHUNK) {
        int64_t count = end - first < CHUNK ? end - first : CHUNK, at = first - begin;
        double *t = t_out + at, *normal = normal_out + 3 * at;
        int64_t *index = index_out + at;
        job.first = first;
        cg_parallel_for(count, CG_RAYS_PER_BLOCK, threads, rays_block, &job);
        status = cg_bvh_nearest(bvh, count, a.origins, a.directions, a.t_min, a.t_max,
                                !orthographic, t, index, threads);
        if (status == CG_OK)
            status = cg_spheres_hit_geometry(count, a.origins, a.directions, t, index, m,
                                             centers, a.point, normal, threads);
        if (status != CG_OK) break;
        job.normal = normal;
        job.t = t;
        job.index = index;
        job.light_out = light_count > 0 ? light_out + 3 * at : NULL;
        job.image_out = image_out ? image_out + 4 * at : NULL;
        if (job.light_out)
            for (int64_t i = 0; i < 3 * count; ++i) job.light_out[i] = 0.0;
        for (int64_t l = 0; l < light_count && status == CG_OK; ++l) {
            job.light = lights + 8 * l;
            cg_parallel_for(count, CG_RAYS_PER_BLOCK, threads, shadow_rays_block, &job);
            status = cg_bvh_occluded(bvh, count, a.shadow_origins, a.shadow_directions,
                                     a.shadow_min, a.shadow_max, a.occluded, threads);
            if (status == CG_OK)
                cg_parallel_for(count, CG_RAYS_PER_BLOCK, threads, add_light_block, &job);
        }
        if (job.image_out && status == CG_OK)
            cg_parallel_for(count, CG_RAYS_PER_BLOCK, threads, image_block, &job);
    }
    free_chunk(&a);
    return status;
}
