/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers */

/* Embree 3 baseline for bench/bench_rays.py: analytic spheres through rtcIntersect1 and
 * rtcIntersect16; and for bench/bench_point_queries.py: the nearest sphere surface of
 * points through rtcPointQuery with a sphere callback.
 *
 * Compiled at benchmark time (gcc -O2 -shared) and called through ctypes, so the loop
 * over rays runs in C and the benchmark measures Embree, not ctypes. A device is made
 * per thread count ("threads=N", used by the build); tracing splits the rays over N
 * POSIX threads, each calling rtcIntersect1 (or rtcIntersect16 on packets of 16, or
 * rtcOccluded1).
 */
#include <embree3/rtcore.h>
#include <math.h>
#include <stdbool.h>
#include <pthread.h>
#include <stddef.h>
#include <stdio.h>

#define MAX_DEVICES 64
static RTCDevice devices[MAX_DEVICES];

/* Build a scene of `count` spheres, each (x, y, z, radius) in `spheres`, on a device
 * with `threads` threads; NULL on error. */
RTCScene shim_build(const float *spheres, unsigned int count, unsigned int threads)
{
    if (threads < 1 || threads >= MAX_DEVICES)
        return NULL;
    if (devices[threads] == NULL) {
        char config[32];
        snprintf(config, sizeof config, "threads=%u", threads);
        devices[threads] = rtcNewDevice(config);
    }
    RTCDevice device = devices[threads];
    if (device == NULL)
        return NULL;
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    float *vertices = (float *)rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), count);
    for (size_t i = 0; i < 4 * (size_t)count; ++i)
        vertices[i] = spheres[i];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    return scene;
}

typedef struct {
    RTCScene scene;
    const float *origins, *directions;
    size_t begin, end;
    float *t;
    int *index;
    unsigned char *occluded;
} job;

static void trace1(job *work)
{
    struct RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t i = work->begin; i < work->end; ++i) {
        struct RTCRayHit rayhit;
        rayhit.ray.org_x = work->origins[3 * i];
        rayhit.ray.org_y = work->origins[3 * i + 1];
        rayhit.ray.org_z = work->origins[3 * i + 2];
        rayhit.ray.dir_x = work->directions[3 * i];
        rayhit.ray.dir_y = work->directions[3 * i + 1];
        rayhit.ray.dir_z = work->directions[3 * i + 2];
        rayhit.ray.tnear = 0.0f;
        rayhit.ray.tfar = INFINITY;
        rayhit.ray.time = 0.0f;
        rayhit.ray.mask = 0xFFFFFFFFu;
        rayhit.ray.id = (unsigned int)i;
        rayhit.ray.flags = 0;
        rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(work->scene, &context, &rayhit);
        int hit = rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        work->t[i] = hit ? rayhit.ray.tfar : INFINITY;
        work->index[i] = hit ? (int)rayhit.hit.primID : -1;
    }
}

static void trace16(job *work)
{
    struct RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    struct RTCRayHit16 packet __attribute__((aligned(64)));
    int valid[16] __attribute__((aligned(64)));
    for (size_t start = work->begin; start < work->end; start += 16) {
        for (int k = 0; k < 16; ++k) {
            size_t i = start + k < work->end ? start + k : work->end - 1;
            valid[k] = start + k < work->end ? -1 : 0;
            packet.ray.org_x[k] = work->origins[3 * i];
            packet.ray.org_y[k] = work->origins[3 * i + 1];
            packet.ray.org_z[k] = work->origins[3 * i + 2];
            packet.ray.dir_x[k] = work->directions[3 * i];
            packet.ray.dir_y[k] = work->directions[3 * i + 1];
            packet.ray.dir_z[k] = work->directions[3 * i + 2];
            packet.ray.tnear[k] = 0.0f;
            packet.ray.tfar[k] = INFINITY;
            packet.ray.time[k] = 0.0f;
            packet.ray.mask[k] = 0xFFFFFFFFu;
            packet.ray.id[k] = (unsigned int)i;
            packet.ray.flags[k] = 0;
            packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, work->scene, &context, &packet);
        for (int k = 0; k < 16 && start + k < work->end; ++k) {
            int hit = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            work->t[start + k] = hit ? packet.ray.tfar[k] : INFINITY;
            work->index[start + k] = hit ? (int)packet.hit.primID[k] : -1;
        }
    }
}

static void occluded1(job *work)
{
    struct RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t i = work->begin; i < work->end; ++i) {
        struct RTCRay ray;
        ray.org_x = work->origins[3 * i];
        ray.org_y = work->origins[3 * i + 1];
        ray.org_z = work->origins[3 * i + 2];
        ray.dir_x = work->directions[3 * i];
        ray.dir_y = work->directions[3 * i + 1];
        ray.dir_z = work->directions[3 * i + 2];
        ray.tnear = 0.0f;
        ray.tfar = INFINITY;
        ray.time = 0.0f;
        ray.mask = 0xFFFFFFFFu;
        ray.id = (unsigned int)i;
        ray.flags = 0;
        rtcOccluded1(work->scene, &context, &ray);
        work->occluded[i] = ray.tfar == -INFINITY; /* Embree's mark of an occluded ray */
    }
}

static void *run1(void *argument) { trace1(argument); return NULL; }
static void *run_occluded(void *argument) { occluded1(argument); return NULL; }
static void *run16(void *argument) { trace16(argument); return NULL; }

/* Nearest hit of each ray (origins, directions: count x 3 floats) with tnear = 0,
 * tfar = infinity, on `threads` threads; packet 16 uses rtcIntersect16, else
 * rtcIntersect1. Writes t (infinity on a miss) and the sphere index (-1 on a miss). */
void shim_intersect(RTCScene scene, const float *origins, const float *directions,
                    size_t count, float *t, int *index, unsigned int threads, int packet)
{
    job jobs[MAX_DEVICES];
    pthread_t handles[MAX_DEVICES];
    if (threads < 1 || threads >= MAX_DEVICES)
        threads = 1;
    size_t share = (count + threads - 1) / threads;
    share = (share + 15) / 16 * 16;
    for (unsigned int k = 0; k < threads; ++k) {
        size_t begin = k * share < count ? k * share : count;
        size_t end = begin + share < count ? begin + share : count;
        jobs[k] = (job){scene, origins, directions, begin, end, t, index, NULL};
    }
    for (unsigned int k = 1; k < threads; ++k)
        pthread_create(&handles[k], NULL, packet == 16 ? run16 : run1, &jobs[k]);
    (packet == 16 ? run16 : run1)(&jobs[0]);
    for (unsigned int k = 1; k < threads; ++k)
        pthread_join(handles[k], NULL);
}

/* Whether each ray (tnear = 0, tfar = infinity) hits a sphere, through rtcOccluded1 on
 * `threads` threads: occluded[i] = 1 or 0. */
void shim_occluded(RTCScene scene, const float *origins, const float *directions,
                   size_t count, unsigned char *occluded, unsigned int threads)
{
    job jobs[MAX_DEVICES];
    pthread_t handles[MAX_DEVICES];
    if (threads < 1 || threads >= MAX_DEVICES)
        threads = 1;
    size_t share = (count + threads - 1) / threads;
    for (unsigned int k = 0; k < threads; ++k) {
        size_t begin = k * share < count ? k * share : count;
        size_t end = begin + share < count ? begin + share : count;
        jobs[k] = (job){scene, origins, directions, begin, end, NULL, NULL, occluded};
    }
    for (unsigned int k = 1; k < threads; ++k)
        pthread_create(&handles[k], NULL, run_occluded, &jobs[k]);
    occluded1(&jobs[0]);
    for (unsigned int k = 1; k < threads; ++k)
        pthread_join(handles[k], NULL);
}

void shim_release(RTCScene scene)
{
    rtcReleaseScene(scene);
}

/* --- point queries ------------------------------------------------------------------- */

typedef struct {
    const float *spheres; /* (x, y, z, radius) per sphere, as shim_build took them */
    float best;           /* the smallest |distance| found */
    int index;
} closest_state;

/* Called for each sphere whose box meets the query ball: |p - C| - r, the ball shrunk to
 * the best distance so far (returning true tells Embree that it changed). */
static bool closest_callback(struct RTCPointQueryFunctionArguments *args)
{
    closest_state *state = args->userPtr;
    const float *sphere = state->spheres + 4 * (size_t)args->primID;
    float dx = args->query->x - sphere[0], dy = args->query->y - sphere[1];
    float dz = args->query->z - sphere[2];
    float distance = fabsf(sqrtf(dx * dx + dy * dy + dz * dz) - sphere[3]);
    if (distance < state->best) {
        state->best = distance;
        state->index = (int)args->primID;
        args->query->radius = distance;
        return true;
    }
    return false;
}

/* Embree's point queries do not visit its built-in sphere primitives: the point-query
 * scene holds the spheres as user geometry, each bounded by its box. */
static void sphere_bounds(const struct RTCBoundsFunctionArguments *args)
{
    const float *sphere = (const float *)args->geometryUserPtr + 4 * (size_t)args->primID;
    args->bounds_o->lower_x = sphere[0] - sphere[3];
    args->bounds_o->lower_y = sphere[1] - sphere[3];
    args->bounds_o->lower_z = sphere[2] - sphere[3];
    args->bounds_o->upper_x = sphere[0] + sphere[3];
    args->bounds_o->upper_y = sphere[1] + sphere[3];
    args->bounds_o->upper_z = sphere[2] + sphere[3];
}

/* A point-query scene of `count` spheres (x, y, z, radius; the array must outlive the
 * scene) on a device with `threads` threads; NULL on error. */
RTCScene shim_build_points(const float *spheres, unsigned int count, unsigned int threads)
{
    RTCScene probe = shim_build(spheres, 1, threads); /* makes the device */
    if (probe == NULL)
        return NULL;
    rtcReleaseScene(probe);
    RTCDevice device = devices[threads];
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, count);
    rtcSetGeometryUserData(geometry, (void *)spheres);
    rtcSetGeometryBoundsFunction(geometry, sphere_bounds, NULL);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    return scene;
}

typedef struct {
    RTCScene scene;
    const float *spheres, *points;
    size_t begin, end;
    float *distance;
    int *index;
} closest_job;

static void *run_closest(void *argument)
{
    closest_job *work = argument;
    struct RTCPointQueryContext context;
    for (size_t i = work->begin; i < work->end; ++i) {
        struct RTCPointQuery query;
        query.x = work->points[3 * i];
        query.y = work->points[3 * i + 1];
        query.z = work->points[3 * i + 2];
        query.time = 0.0f;
        query.radius = INFINITY;
        closest_state state = {work->spheres, INFINITY, -1};
        rtcInitPointQueryContext(&context);
        rtcPointQuery(work->scene, &query, &context, closest_callback, &state);
        work->distance[i] = state.best;
        work->index[i] = state.index;
    }
    return NULL;
}

/* The nearest sphere surface of each point (count x 3 floats) of a scene from
 * shim_build_points over `spheres`, on `threads` threads: the unsigned distance and the sphere's index. */
void shim_closest(RTCScene scene, const float *spheres, const float *points, size_t count,
                  float *distance, int *index, unsigned int threads)
{
    closest_job jobs[MAX_DEVICES];
    pthread_t handles[MAX_DEVICES];
    if (threads < 1 || threads >= MAX_DEVICES)
        threads = 1;
    size_t share = (count + threads - 1) / threads;
    for (unsigned int k = 0; k < threads; ++k) {
        size_t begin = k * share < count ? k * share : count;
        size_t end = begin + share < count ? begin + share : count;
        jobs[k] = (closest_job){scene, spheres, points, begin, end, distance, index};
    }
    for (unsigned int k = 1; k < threads; ++k)
        pthread_create(&handles[k], NULL, run_closest, &jobs[k]);
    run_closest(&jobs[0]);
    for (unsigned int k = 1; k < threads; ++k)
        pthread_join(handles[k], NULL);
}
