/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * shade.c: a render of spheres in one call: camera rays, their nearest hits, the hit
 * normals and, for the Shadow pass, Lambert shading by sun and point lights with hard
 * shadows from occlusion rays and its display image, with the arithmetic of
 * addon/geometry/camera.py (camera_rays, shade_pass), kernel.py (the hits) and
 * lighting.py (direct_light), bit for bit.
 *
 * The threads take the pixels in blocks of BLOCK, and each block goes through every
 * stage at once in arrays of its own, small enough to stay in cache: its rays (here),
 * their nearest hits (cg_bvh_nearest_run, with the camera's per-sphere terms computed
 * once), points and normals (cg_hit_geometry), then for each light the shadow rays of
 * the hits facing it, their occlusion (cg_bvh_trace_any) and their light; then the
 * image. So the whole render is one pass over the threads.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "bvh.h"
#include "cg_geometry.h"
#include "parallel.h"
#include "sphere_pair.h"

#define BLOCK 128 /* pixels a thread takes at once (11 KiB of arrays on its stack) */
#define CG_PI 3.141592653589793 /* numpy.pi */

typedef struct {
    const cg_bvh *bvh;
    const cg_offset *offsets; /* the camera origin's per-sphere terms; NULL: orthographic */
    const double *centers;
    /* camera */
    int64_t width, begin;
    const double *x, *y, *camera;
    int32_t orthographic;
    double clip_start, clip_end;
    /* lights */
    int64_t light_count;
    const double *lights;
    /* outputs, pixel begin first */
    double *t_out, *normal_out, *light_out;
    int64_t *index_out;
    float *image_out;
} render_job;

/* A block's own arrays. */
typedef struct {
    double origins[3 * BLOCK], directions[3 * BLOCK], t_min[BLOCK], t_max[BLOCK];
    double point[3 * BLOCK];
} block_arrays;

/* camera_rays: the rays of pixels first .. first + count (rows from the bottom, left to
 * right). */
static void camera_rays(const render_job *job, int64_t first, int64_t count, block_arrays *a) {
    const double *r = job->camera, *location = job->camera + 9;
    for (int64_t i = 0; i < count; ++i) {
        int64_t pixel = first + i;
        double x = job->x[pixel % job->width], y = job->y[pixel / job->width];
        double *o = a->origins + 3 * i, *d = a->directions + 3 * i;
        if (job->orthographic) {
            for (int k = 0; k < 3; ++k) {
                o[k] = (location[k] + x * r[3 * k]) + y * r[3 * k + 1];
                d[k] = -r[3 * k + 2];
            }
            a->t_min[i] = job->clip_start;
            a->t_max[i] = job->clip_end;
            continue;
        }
        double length = sqrt((x * x + y * y) + 1.0);
        double local[3] = {x / length, y / length, -1.0 / length};
        for (int k = 0; k < 3; ++k) {
            o[k] = location[k];
            d[k] = (local[0] * r[3 * k] + local[1] * r[3 * k + 1]) + local[2] * r[3 * k + 2];
        }
        a->t_min[i] = job->clip_start * length;
        a->t_max[i] = job->clip_end * length;
    }
}

/* direct_light, one light, one hit: color += (cos · E) · light color when the hit faces
 * the light and its shadow ray towards it is free. */
static void add_light(const cg_bvh *bvh, const double *light, const double *p,
                      const double *n, double *color) {
    double towards[3], reach = INFINITY, irradiance = light[7];
    if (light[0] == 0.0) { /* sun: the unit vector towards it */
        for (int k = 0; k < 3; ++k) towards[k] = light[1 + k];
    } else { /* point light at light[1..3]: P / (4 pi d^2) */
        double offset[3] = {light[1] - p[0], light[2] - p[1], light[3] - p[2]};
        reach = sqrt((offset[0] * offset[0] + offset[1] * offset[1]) + offset[2] * offset[2]);
        for (int k = 0; k < 3; ++k) towards[k] = offset[k] / reach;
        irradiance = light[7] / ((4.0 * CG_PI) * (reach * reach));
    }
    double size = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
    double t_min = 1e-9 * (1.0 + size); /* lighting.surface_t_min */
    double cosine = (n[0] * towards[0] + n[1] * towards[1]) + n[2] * towards[2];
    if (!(cosine > 0.0 && reach > t_min)) return;
    if (cg_bvh_trace_any(bvh, p, towards, t_min, nextafter(reach, 0.0))) return;
    double weight = cosine * irradiance;
    for (int k = 0; k < 3; ++k) color[k] = color[k] + weight * light[4 + k];
}

/* shade_pass as float32 RGBA, alpha = hit, RGB zero on misses: "SHADOW" (with lights)
 * clip(light / pi, 0, 1); "LAMBERT" (without) max(-n.d, 0) in every channel. */
static void shade_pixel(double t, const double *n, const double *d, const double *light,
                        float *pixel) {
    int hit = isfinite(t);
    double lambert = cg_np_maximum(-((n[0] * d[0] + n[1] * d[1]) + n[2] * d[2]), 0.0);
    for (int k = 0; k < 3; ++k) {
        double value = lambert;
        if (light) {
            value = light[k] / CG_PI;
            value = value < 0.0 ? 0.0 : value > 1.0 ? 1.0 : value;
        }
        pixel[k] = hit ? (float)value : 0.0f;
    }
    pixel[3] = hit ? 1.0f : 0.0f;
}

/* Pixels begin + [start, end) of the render, BLOCK at a time, every stage. */
static void render_block(void *context, int64_t start, int64_t end) {
    const render_job *job = context;
    block_arrays a;
    for (int64_t at = start; at < end; at += BLOCK) {
        int64_t count = end - at < BLOCK ? end - at : BLOCK;
        double *t = job->t_out + at, *normal = job->normal_out + 3 * at;
        int64_t *index = job->index_out + at;
        camera_rays(job, job->begin + at, count, &a);
        cg_bvh_nearest_run(job->bvh, job->offsets, count, a.origins, a.directions, a.t_min,
                           a.t_max, t, index);
        for (int64_t i = 0; i < count; ++i)
            cg_hit_geometry(a.origins + 3 * i, a.directions + 3 * i, t[i], index[i],
                            job->centers, a.point + 3 * i, normal + 3 * i);
        double *light = job->light_out ? job->light_out + 3 * at : NULL;
        if (light)
            for (int64_t i = 0; i < count; ++i) {
                double *color = light + 3 * i;
                color[0] = color[1] = color[2] = 0.0;
                if (index[i] < 0) continue;
                for (int64_t l = 0; l < job->light_count; ++l)
                    add_light(job->bvh, job->lights + 8 * l, a.point + 3 * i, normal + 3 * i,
                              color);
            }
        if (job->image_out)
            for (int64_t i = 0; i < count; ++i)
                shade_pixel(t[i], normal + 3 * i, a.directions + 3 * i,
                            light ? light + 3 * i : NULL, job->image_out + 4 * (at + i));
    }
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
    if (end == begin) return CG_OK;
    cg_offset *offsets = NULL;
    if (!orthographic) { /* every ray starts at the camera's location */
        offsets = malloc(sizeof(cg_offset) * (size_t)m);
        if (!offsets) return CG_ERR_MEMORY;
        cg_bvh_offsets(bvh, camera + 9, offsets, threads);
    }
    render_job job = {.bvh = bvh,
                      .offsets = offsets,
                      .centers = centers,
                      .width = width,
                      .begin = begin,
                      .x = x,
                      .y = y,
                      .camera = camera,
                      .orthographic = orthographic,
                      .clip_start = clip_start,
                      .clip_end = clip_end,
                      .light_count = light_count,
                      .lights = lights,
                      .t_out = t_out,
                      .normal_out = normal_out,
                      .light_out = light_count > 0 ? light_out : NULL,
                      .index_out = index_out,
                      .image_out = image_out};
    cg_parallel_for(end - begin, BLOCK, threads, render_block, &job);
    free(offsets);
    return CG_OK;
}
