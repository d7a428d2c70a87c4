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
 *
 * cg_render_frame goes further for the render engine: each tile of pixels casts every
 * antialiasing sample through the same stages, sums their Combined shading and writes
 * the float32 passes, with the arithmetic of scene/render.py's numpy frame steps and
 * scene/frames.py's passes (geometry/shading.py, camera.camera_depth, hit_positions).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bvh.h"
#include "cg_geometry.h"
#include "packets.h"
#include "parallel.h"
#include "sphere_pair.h"

#define BLOCK 128 /* pixels a thread takes at once (11 KiB of arrays on its stack) */
#define CG_PI 3.141592653589793 /* numpy.pi */

/* The camera of a render: its pixel centres' x (width) and y (rows), rigid frame
 * (rotation row-major, then location) and clipping. */
typedef struct {
    int64_t width;
    const double *x, *y, *frame;
    int32_t orthographic;
    double clip_start, clip_end;
} render_camera;

typedef struct {
    const cg_bvh *bvh;
    const cg_offset *offsets; /* the camera origin's per-sphere terms; NULL: orthographic */
    const double *centers;
    render_camera camera;
    int64_t begin;
    /* lights */
    int64_t light_count;
    const double *lights;
    /* outputs, pixel begin first */
    double *t_out, *normal_out, *point_out, *light_out;
    int64_t *index_out;
    float *image_out;
} render_job;

/* A block's own arrays. */
typedef struct {
    double origins[3 * BLOCK], directions[3 * BLOCK], t_min[BLOCK], t_max[BLOCK];
    double point[3 * BLOCK];
    double length[BLOCK]; /* a perspective ray's |(x, y, -1)| (camera.camera_depth's) */
} block_arrays;

/* Pixels of a block: each one's index in image order (rows from the bottom, left to
 * right) and its column and row. */
typedef struct {
    int64_t index[BLOCK];
    int32_t column[BLOCK], row[BLOCK];
} pixel_run;

/* camera_rays: the rays of pixels[count]. */
static void camera_rays(const render_camera *camera, const pixel_run *pixels, int64_t count,
                        block_arrays *a) {
    const double *r = camera->frame, *location = camera->frame + 9;
    for (int64_t i = 0; i < count; ++i) {
        double x = camera->x[pixels->column[i]], y = camera->y[pixels->row[i]];
        double *o = a->origins + 3 * i, *d = a->directions + 3 * i;
        if (camera->orthographic) {
            for (int k = 0; k < 3; ++k) {
                o[k] = (location[k] + x * r[3 * k]) + y * r[3 * k + 1];
                d[k] = -r[3 * k + 2];
            }
            a->t_min[i] = camera->clip_start;
            a->t_max[i] = camera->clip_end;
            continue;
        }
        double length = sqrt((x * x + y * y) + 1.0);
        a->length[i] = length;
        double local[3] = {x / length, y / length, -1.0 / length};
        for (int k = 0; k < 3; ++k) {
            o[k] = location[k];
            d[k] = (local[0] * r[3 * k] + local[1] * r[3 * k + 1]) + local[2] * r[3 * k + 2];
        }
        a->t_min[i] = camera->clip_start * length;
        a->t_max[i] = camera->clip_end * length;
    }
}

/* Nearest hits found before the pixels are cast (camera_hits): per pixel from `begin`;
 * and, where shadow is not NULL, the sun shadow rays of those hits answered before too
 * (sun_shadows): shadow[l * stride + pixel - begin] for light l, 0 free, 1 occluded,
 * 2 not answered (traced as the block's own). */
typedef struct {
    const double *t;
    const int64_t *index;
    int64_t begin;
    uint8_t *shadow;
    int64_t stride;
} known_hits;

/* The known shadow state of pixel i of a block for light l: 2 (trace it) without one. */
static int known_shadow(const known_hits *known, const pixel_run *pixels, int64_t l,
                        int64_t i) {
    if (!known || !known->shadow) return 2;
    return known->shadow[l * known->stride + pixels->index[i] - known->begin];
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

/* A sun's light on the hits of a block (add_light's arithmetic for each): a hit whose
 * shadow ray is known (known_shadow, light l) takes that answer; the other shadow rays
 * of the hits facing it go towards it in packets (packets.h, all sharing its direction)
 * where there are packets, else each alone, as does a hit whose point is not finite. */
static void add_sun(const cg_bvh *bvh, const cg_packet_kernels *packets, const double *light,
                    int64_t l, int64_t count, const int64_t *index, const double *points,
                    const double *normals, const known_hits *known, const pixel_run *pixel_of,
                    double *colors) {
    double origins[3 * CG_PACKET_RAYS], directions[3 * CG_PACKET_RAYS];
    double t_min[CG_PACKET_RAYS], t_max[CG_PACKET_RAYS], weight[CG_PACKET_RAYS];
    int64_t pixel[CG_PACKET_RAYS];
    int rays = 0;
    for (int64_t i = 0; i <= count; ++i) {
        if (i < count) {
            if (index[i] < 0) continue;
            const double *p = points + 3 * i, *n = normals + 3 * i;
            if (!(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]))) {
                add_light(bvh, light, p, n, colors + 3 * i);
                continue;
            }
            double size = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
            double cosine = (n[0] * light[1] + n[1] * light[2]) + n[2] * light[3];
            if (!(cosine > 0.0)) continue;
            int state = known_shadow(known, pixel_of, l, i);
            if (state < 2 || !packets) {
                if (state == 2) {
                    add_light(bvh, light, p, n, colors + 3 * i);
                } else if (state == 0) {
                    double *color = colors + 3 * i, w = cosine * light[7];
                    for (int k = 0; k < 3; ++k) color[k] = color[k] + w * light[4 + k];
                }
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                origins[3 * rays + k] = p[k];
                directions[3 * rays + k] = light[1 + k];
            }
            t_min[rays] = 1e-9 * (1.0 + size); /* lighting.surface_t_min */
            t_max[rays] = DBL_MAX; /* add_light's nextafter(inf, 0) */
            weight[rays] = cosine * light[7];
            pixel[rays++] = i;
            if (rays < CG_PACKET_RAYS) continue;
        }
        if (!rays) continue;
        unsigned occluded = packets->occluded(bvh, rays, origins, directions, 1, t_min, t_max);
        for (int r = 0; r < rays; ++r) {
            if (occluded >> r & 1) continue;
            double *color = colors + 3 * pixel[r];
            for (int k = 0; k < 3; ++k) color[k] = color[k] + weight[r] * light[4 + k];
        }
        rays = 0;
    }
}

/* direct_light of the hits of a block (index >= 0) into colors[3 * count]: each light in
 * turn, so every hit sums its lights in their order, as add_light does; known (or NULL)
 * and pixels: the shadow rays answered before (known_shadow). */
static void block_light(const cg_bvh *bvh, int64_t count, const int64_t *index,
                        const double *points, const double *normals, int64_t light_count,
                        const double *lights, const known_hits *known, const pixel_run *pixels,
                        double *colors) {
    const cg_packet_kernels *packets = cg_packets_for(bvh);
    int answered = known && known->shadow;
    for (int64_t i = 0; i < 3 * count; ++i) colors[i] = 0.0;
    for (int64_t l = 0; l < light_count; ++l) {
        const double *light = lights + 8 * l;
        if ((packets || answered) && light[0] == 0.0) {
            add_sun(bvh, packets, light, l, count, index, points, normals, known, pixels,
                    colors);
            continue;
        }
        for (int64_t i = 0; i < count; ++i)
            if (index[i] >= 0) add_light(bvh, light, points + 3 * i, normals + 3 * i, colors + 3 * i);
    }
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

/* The nearest hits of a block's camera rays (in a): rays from one origin (offsets, the
 * origin's terms, not NULL) in packets of CG_CAMERA_PACKET through the packet query
 * where their directions' signs agree, else each alone (cg_bvh_nearest_run). */
static void nearest_hits(const cg_bvh *bvh, const cg_offset *offsets, int64_t count,
                         const block_arrays *a, double *t, int64_t *index) {
    const cg_packet_kernels *packets = offsets ? cg_packets_for(bvh) : NULL;
    for (int64_t i = 0; i < count; i += CG_CAMERA_PACKET) {
        int rays = count - i < CG_CAMERA_PACKET ? (int)(count - i) : CG_CAMERA_PACKET;
        const double *o = a->origins + 3 * i, *d = a->directions + 3 * i;
        if (!packets || !packet_signs(rays, d)) {
            cg_bvh_nearest_run(bvh, offsets, rays, o, d, a->t_min + i, a->t_max + i, t + i,
                               index + i);
            continue;
        }
        for (int r = 0; r < rays; ++r) {
            t[i + r] = INFINITY;
            index[i + r] = -1;
        }
        packets->nearest(bvh, offsets, rays, o, d, a->t_min + i, a->t_max + i, t + i, index + i);
    }
}

/* The nearest hits of pixels[count] of `camera` (rays in a), their points (a->point) and
 * normals and, with light non-NULL, their light from the lights; known: the hits, or
 * NULL to trace them. */
static void cast_block(const cg_bvh *bvh, const cg_offset *offsets, const double *centers,
                       const render_camera *camera, const pixel_run *pixels, int64_t count,
                       int64_t light_count, const double *lights, block_arrays *a, double *t,
                       int64_t *index, double *normal, double *light, const known_hits *known) {
    camera_rays(camera, pixels, count, a);
    if (known)
        for (int64_t i = 0; i < count; ++i) {
            t[i] = known->t[pixels->index[i] - known->begin];
            index[i] = known->index[pixels->index[i] - known->begin];
        }
    else
        nearest_hits(bvh, offsets, count, a, t, index);
    for (int64_t i = 0; i < count; ++i)
        cg_hit_geometry(a->origins + 3 * i, a->directions + 3 * i, t[i], index[i], centers,
                        a->point + 3 * i, normal + 3 * i);
    if (light)
        block_light(bvh, count, index, a->point, normal, light_count, lights, known, pixels,
                    light);
}

/* Pixels begin + [start, end) of the render, BLOCK at a time, every stage. */
/* The pixels [first, first + count) of an image `width` wide, in image order. */
static void pixel_sequence(int64_t first, int64_t count, int64_t width, pixel_run *pixels) {
    int32_t column = (int32_t)(first % width), row = (int32_t)(first / width);
    for (int64_t i = 0; i < count; ++i) {
        pixels->index[i] = first + i;
        pixels->column[i] = column;
        pixels->row[i] = row;
        if (++column == width) {
            column = 0;
            ++row;
        }
    }
}

static void render_block(void *context, int64_t start, int64_t end) {
    const render_job *job = context;
    block_arrays a;
    pixel_run pixels;
    for (int64_t at = start; at < end; at += BLOCK) {
        int64_t count = end - at < BLOCK ? end - at : BLOCK;
        double *t = job->t_out + at, *normal = job->normal_out + 3 * at;
        int64_t *index = job->index_out + at;
        double *light = job->light_out ? job->light_out + 3 * at : NULL;
        pixel_sequence(job->begin + at, count, job->camera.width, &pixels);
        cast_block(job->bvh, job->offsets, job->centers, &job->camera, &pixels, count,
                   job->light_count, job->lights, &a, t, index, normal, light, NULL);
        if (job->point_out)
            for (int64_t i = 0; i < 3 * count; ++i) job->point_out[3 * at + i] = a.point[i];
        if (job->image_out)
            for (int64_t i = 0; i < count; ++i)
                shade_pixel(t[i], normal + 3 * i, a.directions + 3 * i,
                            light ? light + 3 * i : NULL, job->image_out + 4 * (at + i));
    }
}

struct cg_camera_terms {
    const cg_bvh *bvh;
    double location[3];
    cg_offset *offsets; /* per sphere, in BVH order */
};

cg_camera_terms *cg_camera_terms_new(const cg_bvh *bvh, const double *location,
                                     int32_t threads) {
    if (!bvh || !location) return NULL;
    cg_camera_terms *terms = malloc(sizeof *terms);
    if (!terms) return NULL;
    terms->offsets = malloc(sizeof(cg_offset) * (size_t)cg_bvh_sphere_count(bvh));
    if (!terms->offsets) {
        free(terms);
        return NULL;
    }
    terms->bvh = bvh;
    memcpy(terms->location, location, sizeof terms->location);
    cg_bvh_offsets(bvh, location, terms->offsets, threads);
    return terms;
}

void cg_camera_terms_free(cg_camera_terms *terms) {
    if (!terms) return;
    free(terms->offsets);
    free(terms);
}

/* The camera-origin terms of every sphere for a perspective camera (every ray starts at
 * its location, frame + 9): those of `given`, checked to be this BVH's and location's,
 * else made here (*made: the caller frees them); NULL for an orthographic camera.
 * *status: CG_OK, CG_ERR_SIZE (terms of another BVH or location) or CG_ERR_MEMORY. */
static cg_offset *camera_offsets(const cg_bvh *bvh, int64_t m, const double *frame,
                                 int32_t orthographic, const cg_camera_terms *given,
                                 int32_t threads, int *made, int32_t *status) {
    *made = 0;
    *status = CG_OK;
    if (orthographic) return NULL;
    if (given) {
        if (given->bvh != bvh || memcmp(given->location, frame + 9, sizeof given->location))
            *status = CG_ERR_SIZE;
        return given->offsets;
    }
    cg_offset *offsets = malloc(sizeof(cg_offset) * (size_t)m);
    if (!offsets) {
        *status = CG_ERR_MEMORY;
        return NULL;
    }
    cg_bvh_offsets(bvh, frame + 9, offsets, threads);
    *made = 1;
    return offsets;
}

int32_t cg_render_spheres(const cg_bvh *bvh, int64_t m, const double *centers, int64_t width,
                          int64_t height, const double *x, const double *y,
                          const double *camera, int32_t orthographic, double clip_start,
                          double clip_end, int64_t begin, int64_t end, int64_t light_count,
                          const double *lights, double *t_out, int64_t *index_out,
                          double *normal_out, double *point_out, double *light_out,
                          float *image_out, const cg_camera_terms *terms, int32_t threads) {
    if (!bvh || !centers || !x || !y || !camera) return CG_ERR_NULL;
    if (m != cg_bvh_sphere_count(bvh) || width < 1 || height < 1 || width > INT64_MAX / height ||
        begin < 0 || begin > end || end > width * height || light_count < 0 ||
        light_count > INT64_MAX / 8)
        return CG_ERR_SIZE;
    if (end > begin && (!t_out || !index_out || !normal_out)) return CG_ERR_NULL;
    if (light_count > 0 && (!lights || (end > begin && !light_out))) return CG_ERR_NULL;
    if (end == begin) return CG_OK;
    int made;
    int32_t status;
    cg_offset *offsets =
        camera_offsets(bvh, m, camera, orthographic, terms, threads, &made, &status);
    if (status != CG_OK) return status;
    render_job job = {.bvh = bvh,
                      .offsets = offsets,
                      .centers = centers,
                      .camera = {width, x, y, camera, orthographic, clip_start, clip_end},
                      .begin = begin,
                      .light_count = light_count,
                      .lights = lights,
                      .t_out = t_out,
                      .normal_out = normal_out,
                      .point_out = point_out,
                      .light_out = light_count > 0 ? light_out : NULL,
                      .index_out = index_out,
                      .image_out = image_out};
    cg_parallel_for(end - begin, BLOCK, threads, render_block, &job);
    if (made) free(offsets);
    return CG_OK;
}

/* --- an engine frame: antialiased Combined and the data passes, in float32 ----------- */

typedef struct {
    const cg_bvh *bvh;
    const cg_offset *offsets;
    const double *centers;
    int64_t m;
    render_camera camera; /* x and y: the grid being cast */
    int64_t height, grid_count, begin;
    const double *xs, *ys;
    int64_t light_count;
    const double *lights, *albedo, *world;
    int32_t transparent;
    float *combined, *depth, *normal, *position, *shadow, *tables_out;
    int64_t table_count, table_stride;
    const float *tables;
    const known_hits *known; /* per grid, its camera hits (camera_hits), or NULL */
} frame_job;

/* A tile's pixels (image order) and their hits of one grid. */
typedef struct {
    double t[BLOCK], normal[3 * BLOCK], light[3 * BLOCK], sum[4 * BLOCK];
    int64_t index[BLOCK];
    pixel_run pixels;
} frame_arrays;

/* frames.frame_passes' data passes of the centre's hits of the tile's count pixels. */
static void data_passes(const frame_job *job, const render_camera *camera, int64_t count,
                        const block_arrays *a, const frame_arrays *f) {
    const double *r = camera->frame, *location = camera->frame + 9;
    for (int64_t i = 0; i < count; ++i) {
        int64_t out = f->pixels.index[i] - job->begin;
        int64_t index = f->index[i];
        int hit = index >= 0;
        const double *n = f->normal + 3 * i;
        double x = camera->x[f->pixels.column[i]], y = camera->y[f->pixels.row[i]];
        /* camera.camera_depth: t / |(x, y, -1)| (the ray's length), or t (orthographic);
         * only where the ray hit */
        double depth = f->t[i];
        if (hit && !camera->orthographic) depth = depth / a->length[i];
        if (job->depth) job->depth[out] = hit ? (float)depth : 1e10f;
        if (job->normal)
            for (int k = 0; k < 3; ++k) job->normal[3 * out + k] = hit ? (float)n[k] : 0.0f;
        if (job->position) {
            /* camera.hit_positions: location + s x r0 + s y r1 - depth r2 */
            double scale = camera->orthographic ? 1.0 : depth;
            double sx = scale * x, sy = scale * y;
            for (int k = 0; k < 3; ++k) {
                double p = ((location[k] + sx * r[3 * k]) + sy * r[3 * k + 1]) -
                           depth * r[3 * k + 2];
                job->position[3 * out + k] = hit ? (float)p : 0.0f;
            }
        }
        if (job->shadow)
            for (int k = 0; k < 3; ++k)
                job->shadow[3 * out + k] =
                    job->light_count > 0 ? (float)(f->light[3 * i + k] / CG_PI) : 0.0f;
        int64_t row = hit ? index : job->m;
        for (int64_t table = 0; table < job->table_count; ++table)
            job->tables_out[table * job->table_stride + out] =
                job->tables[table * (job->m + 1) + row];
    }
}

/* shading.shade_combined of one sample, added to f->sum (a surface's albedo times the
 * world's radiance plus its light / pi; a miss shows the world unless transparent). */
static void add_sample(const frame_job *job, int64_t count, frame_arrays *f) {
    for (int64_t i = 0; i < count; ++i) {
        double rgba[4] = {0.0, 0.0, 0.0, 0.0};
        int64_t index = f->index[i];
        if (index >= 0) {
            for (int k = 0; k < 3; ++k) {
                double received = job->world[k];
                if (job->light_count > 0) received = received + f->light[3 * i + k] / CG_PI;
                rgba[k] = job->albedo[3 * index + k] * received;
            }
            rgba[3] = 1.0;
        } else if (!job->transparent) {
            for (int k = 0; k < 3; ++k) rgba[k] = job->world[k];
            rgba[3] = 1.0;
        }
        for (int k = 0; k < 4; ++k) f->sum[4 * i + k] = f->sum[4 * i + k] + rgba[k];
    }
}

/* The frame's pixels go in tiles of TILE_WIDTH x TILE_HEIGHT, each in packets of
 * PACKET_WIDTH x PACKET_HEIGHT (row by row within a packet): the 32 rays of a packet
 * (bvh.c's packets of rays from one origin) pass close together in both directions, so
 * they visit fewer nodes than a run of 32 pixels along a row. */
#define TILE_WIDTH 16
#define TILE_HEIGHT 8
#define PACKET_WIDTH 8
#define PACKET_HEIGHT 4
_Static_assert(TILE_WIDTH * TILE_HEIGHT <= BLOCK, "a tile fits in a block");

/* The pixels of tile `tile` of the rows that [begin, end) spans (those within it), in
 * packet order; returns how many. */
static int64_t tile_pixels(const frame_job *job, int64_t end, int64_t tile, pixel_run *pixels) {
    int64_t width = job->camera.width, columns = (width + TILE_WIDTH - 1) / TILE_WIDTH;
    int64_t left = (tile % columns) * TILE_WIDTH;
    int64_t bottom = job->begin / width + (tile / columns) * TILE_HEIGHT;
    int64_t count = 0;
    for (int py = 0; py < TILE_HEIGHT; py += PACKET_HEIGHT)
        for (int px = 0; px < TILE_WIDTH; px += PACKET_WIDTH)
            for (int y = py; y < py + PACKET_HEIGHT; ++y)
                for (int x = px; x < px + PACKET_WIDTH; ++x) {
                    int64_t pixel = (bottom + y) * width + left + x;
                    if (left + x < width && pixel >= job->begin && pixel < end) {
                        pixels->index[count] = pixel;
                        pixels->column[count] = (int32_t)(left + x);
                        pixels->row[count++] = (int32_t)(bottom + y);
                    }
                }
    return count;
}

/* Tiles [start, end) of the frame (context: the job and the run's end), every grid. */
typedef struct {
    const frame_job *job;
    int64_t end;
} frame_run;

static void frame_tiles(void *context, int64_t start, int64_t end) {
    const frame_run *run = context;
    const frame_job *job = run->job;
    block_arrays a;
    frame_arrays f;
    double *light = job->light_count > 0 ? f.light : NULL;
    int data = job->depth || job->normal || job->position || job->shadow || job->table_count;
    double samples = (double)job->grid_count;
    for (int64_t tile = start; tile < end; ++tile) {
        int64_t count = tile_pixels(job, run->end, tile, &f.pixels);
        for (int64_t i = 0; i < 4 * count; ++i) f.sum[i] = 0.0;
        for (int64_t grid = 0; grid < job->grid_count; ++grid) {
            if (!job->combined && !(grid == 0 && data)) break;
            render_camera camera = job->camera;
            camera.x = job->xs + grid * camera.width;
            camera.y = job->ys + grid * job->height;
            const known_hits *known = job->known ? &job->known[grid] : NULL;
            cast_block(job->bvh, job->offsets, job->centers, &camera, &f.pixels, count,
                       job->light_count, job->lights, &a, f.t, f.index, f.normal, light, known);
            if (grid == 0 && data) data_passes(job, &camera, count, &a, &f);
            if (job->combined) add_sample(job, count, &f);
        }
        if (job->combined)
            for (int64_t i = 0; i < count; ++i)
                for (int k = 0; k < 4; ++k)
                    job->combined[4 * (f.pixels.index[i] - job->begin) + k] =
                        (float)(job->grid_count == 1 ? f.sum[4 * i + k] /* x / 1 is x */
                                                     : f.sum[4 * i + k] / samples);
    }
}

/* The camera rays of pixels [begin, end) of a grid, for camera_hits. */
typedef struct {
    const render_camera *camera;
    int64_t begin;
    double *directions, *t_min, *t_max;
} grid_rays;

static void grid_ray_block(void *context, int64_t start, int64_t end) {
    const grid_rays *job = context;
    block_arrays a;
    pixel_run pixels;
    for (int64_t at = start; at < end; at += BLOCK) {
        int64_t count = end - at < BLOCK ? end - at : BLOCK;
        pixel_sequence(job->begin + at, count, job->camera->width, &pixels);
        camera_rays(job->camera, &pixels, count, &a);
        memcpy(job->directions + 3 * at, a.directions, sizeof(double) * 3 * (size_t)count);
        memcpy(job->t_min + at, a.t_min, sizeof(double) * (size_t)count);
        memcpy(job->t_max + at, a.t_max, sizeof(double) * (size_t)count);
    }
}

/* The sun shadow rays of a grid's camera hits answered at once (cg_parallel_occluded,
 * each sun's rays sharing its direction) where the camera rays are projected (a large
 * scene, pixels enough: cg_projects): per pixel of [begin, end), the hit's point
 * (cg_hit_geometry, as cast_block makes it) and whether it faces each sun (add_sun's
 * tests), then each sun's rays projected along it. */
typedef struct {
    const frame_job *job;
    const known_hits *known;
    const double *directions;
    double *points;
    uint8_t *shadow; /* per light, per pixel: 3 a shadow ray to answer, else 2 */
    int64_t n;
} shadow_rays;

static void shadow_ray_block(void *context, int64_t start, int64_t end) {
    const shadow_rays *job = context;
    const frame_job *frame = job->job;
    const double *location = frame->camera.frame + 9;
    for (int64_t i = start; i < end; ++i) {
        int64_t index = job->known->index[i];
        double *p = job->points + 3 * i, n[3];
        cg_hit_geometry(location, job->directions + 3 * i, job->known->t[i], index,
                        frame->centers, p, n);
        int finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
        for (int64_t l = 0; l < frame->light_count; ++l) {
            const double *light = frame->lights + 8 * l;
            double cosine = (n[0] * light[1] + n[1] * light[2]) + n[2] * light[3];
            job->shadow[l * job->n + i] =
                light[0] == 0.0 && index >= 0 && finite && cosine > 0.0 ? 3 : 2;
        }
    }
}

/* Fills known->shadow (to free) for the grid of camera ray directions[3 * n], or leaves
 * it NULL (then the tiles trace every shadow ray). */
static void sun_shadows(const frame_job *job, known_hits *known, int64_t n,
                        const double *directions, int32_t threads) {
    int suns = 0;
    for (int64_t l = 0; l < job->light_count; ++l) suns += job->lights[8 * l] == 0.0;
    known->shadow = NULL;
    if (!suns || !cg_projects(job->m, n)) return;
    uint8_t *shadow = malloc((size_t)(n * job->light_count));
    double *points = malloc(sizeof(double) * 3 * (size_t)n);
    double *origins = malloc(sizeof(double) * 5 * (size_t)n);
    uint8_t *occluded = malloc((size_t)n);
    if (shadow && points && origins && occluded) {
        shadow_rays rays = {job, known, directions, points, shadow, n};
        cg_parallel_for(n, BLOCK, threads, shadow_ray_block, &rays);
        for (int64_t l = 0; l < job->light_count; ++l) {
            uint8_t *state = shadow + l * n;
            const double *light = job->lights + 8 * l;
            if (light[0] != 0.0) continue;
            double *t_min = origins + 3 * n, *t_max = origins + 4 * n;
            int64_t count = 0;
            for (int64_t i = 0; i < n; ++i) {
                if (state[i] != 3) continue;
                const double *p = points + 3 * i;
                double size = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
                memcpy(origins + 3 * count, p, sizeof(double) * 3);
                t_min[count] = 1e-9 * (1.0 + size); /* lighting.surface_t_min */
                t_max[count++] = DBL_MAX;           /* add_light's nextafter(inf, 0) */
            }
            int answered = count > 0 && cg_parallel_occluded(job->bvh, count, origins, light + 1,
                                                             t_min, t_max, occluded,
                                                             threads) == CG_OK;
            for (int64_t i = 0, r = 0; i < n; ++i)
                if (state[i] == 3) state[i] = answered ? occluded[r++] : 2;
        }
        known->shadow = shadow;
        known->stride = n;
        shadow = NULL;
    }
    free(shadow);
    free(points);
    free(origins);
    free(occluded);
}

/* Frees the camera hits of `grids` grids (camera_hits) and their shadows. */
static void free_known(known_hits *known, int64_t grids) {
    for (int64_t grid = 0; known && grid < grids; ++grid) free(known[grid].shadow);
    free(known);
}

/* The nearest hits of every grid's camera rays of pixels [begin, end), projected
 * (cg_shared_origin_nearest) where a perspective frame of a large scene suits it: an
 * array per grid (*memory: to free), or NULL to trace them tile by tile. */
static known_hits *camera_hits(const frame_job *job, int64_t end, int32_t threads,
                               void **memory) {
    int64_t n = end - job->begin, m = job->m;
    *memory = NULL;
    if (job->camera.orthographic || !cg_projects(m, n)) return NULL;
    known_hits *known = malloc(sizeof(known_hits) * (size_t)job->grid_count);
    double *rays = malloc(sizeof(double) * 5 * (size_t)n);
    char *hits = malloc((sizeof(double) + sizeof(int64_t)) * (size_t)(n * job->grid_count));
    const double *r = job->camera.frame;
    double forward[3] = {-r[2], -r[5], -r[8]};
    int projected = known && rays && hits;
    int64_t grids = 0; /* with their shadows made */
    for (int64_t grid = 0; projected && grid < job->grid_count; ++grid) {
        render_camera camera = job->camera;
        camera.x = job->xs + grid * camera.width;
        camera.y = job->ys + grid * job->height;
        grid_rays made = {&camera, job->begin, rays, rays + 3 * n, rays + 4 * n};
        cg_parallel_for(n, BLOCK, threads, grid_ray_block, &made);
        double *t = (double *)hits + grid * n;
        int64_t *index = (int64_t *)(hits + sizeof(double) * (size_t)(n * job->grid_count)) + grid * n;
        projected = cg_shared_origin_nearest(job->bvh, n, camera.frame + 9, made.directions,
                                             made.t_min, made.t_max, 0, forward, t, index,
                                             threads) == CG_OK;
        known[grid] = (known_hits){t, index, job->begin, NULL, 0};
        if (projected) sun_shadows(job, &known[grid], n, made.directions, threads);
        grids = grid + 1;
    }
    free(rays);
    if (!projected) {
        free_known(known, grids);
        free(hits);
        return NULL;
    }
    *memory = hits;
    return known;
}

int32_t cg_render_frame(const cg_bvh *bvh, int64_t m, const double *centers, int64_t width,
                        int64_t height, int64_t grid_count, const double *xs, const double *ys, const double *camera,
                        int32_t orthographic, double clip_start, double clip_end,
                        int64_t begin, int64_t end, int64_t light_count, const double *lights,
                        const double *albedo, const double *world, int32_t transparent,
                        float *combined_out, float *depth_out, float *normal_out,
                        float *position_out, float *shadow_out, int64_t table_count,
                        const float *tables, float *tables_out, int64_t table_stride,
                        const cg_camera_terms *terms, int32_t threads) {
    if (!bvh || !centers || !xs || !ys || !camera) return CG_ERR_NULL;
    if (m != cg_bvh_sphere_count(bvh) || width < 1 || height < 1 || width > INT64_MAX / height ||
        begin < 0 || begin > end || end > width * height || light_count < 0 ||
        light_count > INT64_MAX / 8 || grid_count < 1 || table_count < 0 ||
        table_stride < end - begin)
        return CG_ERR_SIZE;
    if (light_count > 0 && !lights) return CG_ERR_NULL;
    if (combined_out && (!albedo || !world)) return CG_ERR_NULL;
    if (table_count > 0 && (!tables || !tables_out)) return CG_ERR_NULL;
    if (end == begin) return CG_OK;
    int made = 0;
    int32_t status = CG_OK;
    cg_offset *offsets = NULL;
    if (terms) { /* given terms are checked first, whether the frame needs them or not */
        offsets = camera_offsets(bvh, m, camera, orthographic, terms, threads, &made, &status);
        if (status != CG_OK) return status;
    }
    frame_job job = {.bvh = bvh,
                     .centers = centers,
                     .m = m,
                     .camera = {width, xs, ys, camera, orthographic, clip_start, clip_end},
                     .height = height,
                     .grid_count = grid_count,
                     .begin = begin,
                     .xs = xs,
                     .ys = ys,
                     .light_count = light_count,
                     .lights = lights,
                     .albedo = albedo,
                     .world = world,
                     .transparent = transparent,
                     .combined = combined_out,
                     .depth = depth_out,
                     .normal = normal_out,
                     .position = position_out,
                     .shadow = shadow_out,
                     .tables_out = tables_out,
                     .table_count = table_count,
                     .table_stride = table_stride,
                     .tables = tables};
    int64_t rows = (end - 1) / width - begin / width + 1;
    int64_t tiles = ((width + TILE_WIDTH - 1) / TILE_WIDTH) * ((rows + TILE_HEIGHT - 1) / TILE_HEIGHT);
    frame_run run = {&job, end};
    void *known_memory;
    known_hits *known = camera_hits(&job, end, threads, &known_memory);
    if (!known && !terms) { /* traced: the camera terms are made here */
        offsets = camera_offsets(bvh, m, camera, orthographic, NULL, threads, &made, &status);
        if (status != CG_OK) return status;
    }
    job.offsets = offsets;
    job.known = known;
    cg_parallel_for(tiles, 1, threads, frame_tiles, &run);
    free_known(known, grid_count);
    free(known_memory);
    if (made) free(offsets);
    return CG_OK;
}

/* --- ambient occlusion of surface points over the spheres --------------------------- */

/* lighting.uniforms: SplitMix64's output of `counter` plus the seed's offset, in [0, 1). */
static double splitmix_uniform(uint64_t counter, uint64_t seed_offset) {
    uint64_t z = counter + seed_offset;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53;
}

typedef struct {
    const cg_bvh *bvh;
    const double *points, *normals;
    const int64_t *keys;
    int64_t samples;
    double distance;
    uint64_t seed_offset;
    double *out;
} occlusion_job;

/* The occlusion rays of a block gathered into packets (packets.h): each ray's origin,
 * direction and t_min, and the point it counts for. */
typedef struct {
    const cg_packet_kernels *packets; /* NULL: each ray alone */
    double origins[3 * CG_PACKET_RAYS], directions[3 * CG_PACKET_RAYS];
    double t_min[CG_PACKET_RAYS], t_max[CG_PACKET_RAYS];
    int64_t point[CG_PACKET_RAYS];
    int rays;
} occlusion_rays;

/* Trace the gathered rays, adding each occluded one to its point's count. */
static void flush_occlusion(const cg_bvh *bvh, occlusion_rays *g, int64_t *occluded) {
    if (!g->rays) return;
    unsigned hits =
        g->packets->occluded(bvh, g->rays, g->origins, g->directions, 0, g->t_min, g->t_max);
    for (int r = 0; r < g->rays; ++r) occluded[g->point[r]] += hits >> r & 1;
    g->rays = 0;
}

/* lighting.ambient_occlusion of points [start, end) (at most BLOCK): cosine-weighted
 * directions (Malley's method in Duff et al.'s basis), occlusion rays from t_min up to
 * the distance, eight at a time through the packet query where the distance is finite
 * (consecutive rays start at one point or its neighbours), else one by one. */
static void occlusion_block(void *context, int64_t start, int64_t end) {
    const occlusion_job *job = context;
    occlusion_rays g = {.packets = isfinite(job->distance) ? cg_packets_for(job->bvh) : NULL};
    int64_t occluded[BLOCK] = {0};
    for (int64_t i = start; i < end; ++i) {
        const double *p = job->points + 3 * i, *n = job->normals + 3 * i;
        double size = fmax(fmax(fabs(p[0]), fabs(p[1])), fabs(p[2]));
        double t_min = 1e-9 * (1.0 + size); /* lighting.surface_t_min */
        double sign = n[2] >= 0.0 ? 1.0 : -1.0;
        double a = -1.0 / (sign + n[2]), b = (n[0] * n[1]) * a;
        double tangent[3] = {1.0 + ((sign * n[0]) * n[0]) * a, sign * b, (-sign) * n[0]};
        double bitangent[3] = {b, sign + (n[1] * n[1]) * a, -n[1]};
        int alone = !g.packets || !isfinite(size);
        for (int64_t s = 0; s < job->samples; ++s) {
            uint64_t counter = ((uint64_t)job->keys[i] * (uint64_t)job->samples + (uint64_t)s) * 2u;
            double u0 = splitmix_uniform(counter, job->seed_offset);
            double u1 = splitmix_uniform(counter + 1u, job->seed_offset);
            double radius = sqrt(u0), angle = (2.0 * CG_PI) * u1;
            double height = sqrt(cg_np_maximum(0.0, 1.0 - u0));
            double along = radius * cos(angle), across = radius * sin(angle), d[3];
            for (int k = 0; k < 3; ++k)
                d[k] = (along * tangent[k] + across * bitangent[k]) + height * n[k];
            if (alone || !(isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2]))) {
                occluded[i - start] += cg_bvh_trace_any(job->bvh, p, d, t_min, job->distance);
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                g.origins[3 * g.rays + k] = p[k];
                g.directions[3 * g.rays + k] = d[k];
            }
            g.t_min[g.rays] = t_min;
            g.t_max[g.rays] = job->distance;
            g.point[g.rays++] = i - start;
            if (g.rays == CG_PACKET_RAYS) flush_occlusion(job->bvh, &g, occluded);
        }
    }
    flush_occlusion(job->bvh, &g, occluded);
    for (int64_t i = start; i < end; ++i)
        job->out[i] = 1.0 - (double)occluded[i - start] / (double)job->samples;
}

int32_t cg_bvh_ambient_occlusion(const cg_bvh *bvh, int64_t n, const double *points,
                                 const double *normals, const int64_t *keys, int64_t samples,
                                 double distance, uint64_t seed_offset, double *out,
                                 int32_t threads) {
    if (!bvh || (n > 0 && (!points || !normals || !keys || !out))) return CG_ERR_NULL;
    if (n < 0 || samples < 1) return CG_ERR_SIZE;
    occlusion_job job = {bvh, points, normals, keys, samples, distance, seed_offset, out};
    cg_parallel_for(n, BLOCK, threads, occlusion_block, &job);
    return CG_OK;
}
