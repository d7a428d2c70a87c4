/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * cg_geometry.h: the C entry points of CG Geometry's native ray casting backend.
 *
 * Plain C11 functions over caller-owned arrays, loaded from Python with ctypes (no
 * Python C-API). Every function is thread-safe: there is no global state; a BVH is
 * immutable once built and may be traversed from any number of threads at once.
 *
 * Conventions
 * - All reals are IEEE-754 binary64 (double), arrays C-contiguous: a point array of n
 *   points is n * 3 doubles (x, y, z per point).
 * - A ray is X(t) = o + t d; t in units of d as given (d need not be unit, d != 0).
 *   A hit counts when t_min[i] <= t <= t_max[i] (both inclusive).
 * - Results: t (inf on a miss) and index (int64 into the elements, -1 on a miss); among
 *   elements hit at the same t the lowest index wins.
 * - The arithmetic of a ray/sphere pair and a ray/quadric pair is the same sequence of
 *   binary64 operations as the numpy reference (addon/geometry/kernel.py and
 *   quadrics.py), so results are bit-identical to it. Build WITHOUT fused multiply-add
 *   contraction and without fast-math: -ffp-contract=off, no -ffast-math, no -Ofast.
 * - threads <= 0 means one thread per processor; rays are split in blocks over them
 *   (a thread that cannot be started leaves its blocks to the others).
 * - Inputs are validated by the caller (finite values, non-zero directions, positive
 *   radii); the functions check only sizes and pointers.
 *
 * Return codes: CG_OK (0) or a negative CG_ERR_* value; on an error nothing useful is
 * written to the outputs.
 */
#ifndef CG_GEOMETRY_H
#define CG_GEOMETRY_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32)
#define CG_API __declspec(dllexport)
#else
#define CG_API __attribute__((visibility("default")))
#endif

/* Bumped on every change of a signature or of the meaning of an argument. */
#define CG_ABI_VERSION 1

#define CG_OK 0
#define CG_ERR_SIZE (-1)    /* a negative count, or a count beyond what the arrays can hold */
#define CG_ERR_NULL (-2)    /* a required pointer is NULL */
#define CG_ERR_MEMORY (-3)  /* allocation failed */
#define CG_ERR_ISA (-4)     /* the CPU (or this library) lacks the instruction set asked for */
#define CG_ERR_UNSUITED (-5) /* the rays do not suit the method asked for (nothing written) */

/* The ABI version the library was built with (CG_ABI_VERSION). */
CG_API int32_t cg_abi_version(void);

/* Processors available to the process (at least 1). */
CG_API int32_t cg_processor_count(void);

/* --- instruction sets ------------------------------------------------------------- */

/* The kernels' instruction-set variants, all in one library: the baseline (x86-64 SSE2,
 * arm64 NEON) everywhere; on x86-64 also AVX2 (8-wide BVH traversal) and AVX-512 (the
 * same traversal compiled for AVX-512). AVX2 is chosen on first use where CPUID and the
 * operating system's saved register state (XGETBV) allow it, else the baseline;
 * AVX-512 runs only when selected. Every variant gives the same bits. */
#define CG_ISA_BASELINE 0
#define CG_ISA_AVX2 1
#define CG_ISA_AVX512 2

/* CPU features as CPUID and XGETBV report them (x86-64; 0 elsewhere): bits CG_CPU_*. */
#define CG_CPU_SSE2 (1 << 0)
#define CG_CPU_AVX (1 << 1)        /* AVX, with YMM state enabled by the system */
#define CG_CPU_AVX2 (1 << 2)
#define CG_CPU_BMI2 (1 << 3)
#define CG_CPU_AVX512F (1 << 4)    /* with ZMM and opmask state enabled by the system */
#define CG_CPU_AVX512VL (1 << 5)
#define CG_CPU_AVX512BW (1 << 6)
#define CG_CPU_AVX512DQ (1 << 7)
#define CG_CPU_POPCNT (1 << 8)
CG_API int32_t cg_cpu_features(void);

/* Whether `isa` can run here (1) or not (0): the library holds it and the CPU has
 * every feature it needs (CG_ISA_BASELINE always can). */
CG_API int32_t cg_isa_supported(int32_t isa);

/* Run every later call on `isa` (for the whole process): CG_OK, CG_ERR_ISA when it
 * cannot run here (nothing changes), CG_ERR_SIZE for an unknown value. Not to be
 * called while other threads are inside the library. */
CG_API int32_t cg_isa_select(int32_t isa);

/* The ISA in use (CG_ISA_*). */
CG_API int32_t cg_isa_active(void);

/* --- spheres -------------------------------------------------------------------- */

/* Nearest hit of n rays among m spheres, every ray against every sphere.
 * origins, directions: n*3; t_min, t_max: n; centers: m*3; radii: m.
 * Writes t_out[n] and index_out[n]. */
CG_API int32_t cg_spheres_nearest_brute(int64_t n, const double *origins,
                                        const double *directions, const double *t_min,
                                        const double *t_max, int64_t m,
                                        const double *centers, const double *radii,
                                        double *t_out, int64_t *index_out,
                                        int32_t threads);

/* Any hit (occlusion): occluded_out[i] = 1 when ray i hits some sphere with
 * t_min[i] <= t <= t_max[i] (the same hits as cg_spheres_nearest_brute), else 0. */
CG_API int32_t cg_spheres_occluded_brute(int64_t n, const double *origins,
                                         const double *directions, const double *t_min,
                                         const double *t_max, int64_t m,
                                         const double *centers, const double *radii,
                                         uint8_t *occluded_out, int32_t threads);

/* The checks of n rows (x, y, z) of ray input in one pass: *largest_out the largest
 * magnitude (NaN when a value is NaN, 0 for none), *shortest_out the smallest squared
 * row length (x x + z z) + y y, numpy's einsum order (NaN when a value is NaN, inf for
 * none). Large arrays are scanned on `threads` threads (0: every core), the same answer
 * for any count. */
CG_API int32_t cg_rows_scan(int64_t n, const double *rows, double *largest_out,
                            double *shortest_out, int32_t threads);

/* Points o + t d and unit outward normals of chosen hits (t, index as the nearest-hit
 * functions leave them); NaN rows where index < 0. index values must be < m. */
CG_API int32_t cg_spheres_hit_geometry(int64_t n, const double *origins,
                                       const double *directions, const double *t,
                                       const int64_t *index, int64_t m,
                                       const double *centers, double *point_out,
                                       double *normal_out, int32_t threads);

/* --- a wide bounding volume hierarchy over spheres ---------------------------------- */

/* Opaque: a 4-wide BVH (binned SAH, float32 boxes rounded outward) holding its own
 * copy of the spheres. */
typedef struct cg_bvh cg_bvh;

/* Build over m spheres (m >= 1); NULL when out of memory or m is out of range. */
CG_API cg_bvh *cg_bvh_build(int64_t m, const double *centers, const double *radii);

/* The same BVH built on `threads` threads (<= 0: one per processor); the tree is the
 * same, byte for byte, whatever the thread count (cg_bvh_build is threads = 1). */
CG_API cg_bvh *cg_bvh_build_threads(int64_t m, const double *centers, const double *radii,
                                    int32_t threads);

/* Release a BVH (NULL is allowed). */
CG_API void cg_bvh_free(cg_bvh *bvh);

/* Bytes held by the structure (nodes, reordered spheres, index map). */
CG_API int64_t cg_bvh_bytes(const cg_bvh *bvh);

/* Number of spheres the BVH was built over. */
CG_API int64_t cg_bvh_sphere_count(const cg_bvh *bvh);

/* A 64-bit FNV-1a hash of the structure's bytes (4-wide and 8-wide nodes, the spheres in
 * BVH order, the index map): equal for equal trees (0 for NULL). */
CG_API uint64_t cg_bvh_digest(const cg_bvh *bvh);

/* Nearest hit through the BVH: the same t and index, bit for bit, as
 * cg_spheres_nearest_brute over the spheres the BVH was built from.
 * shared_origin != 0 promises that every ray starts at origins[0..2] (camera rays);
 * with 0 the function checks that itself. Rays from one origin are projected
 * (cg_bvh_nearest_projected) when the BVH holds 16,384 spheres or more and n is at least
 * a sixteenth of them, and the rays suit it; else they take the per-sphere terms of the
 * pair arithmetic once per sphere and go down the tree in packets. */
CG_API int32_t cg_bvh_nearest(const cg_bvh *bvh, int64_t n, const double *origins,
                              const double *directions, const double *t_min,
                              const double *t_max, int32_t shared_origin, double *t_out,
                              int64_t *index_out, int32_t threads);

/* The nearest hits of n rays from the one origin o[3] without the tree: the spheres are
 * projected onto the rays' directions and each is tested against the rays its
 * projection can touch (see native/src/shared_origin.c), the same bits as
 * cg_bvh_nearest. CG_ERR_UNSUITED, with nothing written, where the rays do not suit
 * it: a t_min below 0 or NaN, a direction more than about 87 degrees from the rays'
 * mean direction, or more than 64 spheres that hold o or reach the rays' cone without
 * lying in front of o. */
CG_API int32_t cg_bvh_nearest_projected(const cg_bvh *bvh, int64_t n, const double *o,
                                        const double *directions, const double *t_min,
                                        const double *t_max, double *t_out,
                                        int64_t *index_out, int32_t threads);

/* 1 where cg_bvh_nearest and cg_render_frame (perspective) project n rays from one
 * origin over this BVH rather than trace them (if the rays suit it), else 0: a
 * perspective frame that projects needs no camera terms (cg_camera_terms_new). */
CG_API int32_t cg_bvh_projects(const cg_bvh *bvh, int64_t n);

/* cg_bvh_nearest with bounds = n pairs t_min[i], t_max[i], or bounds = 1: one pair for
 * every ray; and in the same pass what a scene's hit holds: the point o + t d and
 * unit outward normal of each hit as cg_spheres_hit_geometry writes them (centers: the
 * m spheres the BVH was built from, in their order; NaN rows on a miss), and, when
 * owner and element (m entries each) are not NULL, the labels group_out[i] = group,
 * owner_out[i] = owner[index], element_out[i] = element[index] (-1 each on a miss). */
CG_API int32_t cg_bvh_nearest_hits(const cg_bvh *bvh, int64_t n, const double *origins,
                                   const double *directions, int64_t bounds,
                                   const double *t_min, const double *t_max,
                                   const double *centers,
                                   const int64_t *owner, const int64_t *element,
                                   int64_t group, double *t_out, int64_t *index_out,
                                   double *point_out, double *normal_out, int64_t *group_out,
                                   int64_t *owner_out, int64_t *element_out, int32_t threads);

/* Any hit through the BVH (the traversal stops at the first hit found). */
CG_API int32_t cg_bvh_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                               const double *directions, const double *t_min,
                               const double *t_max, uint8_t *occluded_out,
                               int32_t threads);

/* cg_bvh_occluded with bounds = n pairs t_min[i], t_max[i], or bounds = 1: one pair (the
 * same interval) for every ray. */
CG_API int32_t cg_bvh_occluded_bounds(const cg_bvh *bvh, int64_t n, const double *origins,
                                      const double *directions, int64_t bounds,
                                      const double *t_min, const double *t_max,
                                      uint8_t *occluded_out, int32_t threads);

/* cg_bvh_occluded of n rays that share the one direction d[3] (sun shadow rays), from
 * origins[n*3], without the tree: the spheres are projected along d and each is tested
 * against the rays whose origins its projection can cover (see
 * native/src/shared_origin.c), the same bytes as cg_bvh_occluded. CG_ERR_UNSUITED, with
 * nothing written, where the rays do not suit it: d zero or not finite, an origin not
 * finite, more than 16 spheres not finite. */
CG_API int32_t cg_bvh_occluded_parallel(const cg_bvh *bvh, int64_t n, const double *origins,
                                        const double *d, const double *t_min,
                                        const double *t_max, uint8_t *occluded_out,
                                        int32_t threads);

/* --- every hit along a ray ------------------------------------------------------------- */

/* Every root of every sphere with t_min[i] <= t <= t_max[i], per ray sorted by t (ties:
 * the lower index first, an entry before an exit), in two passes: the count pass writes
 * counts_out[n], each ray's number of hits, at most max_hits (max_hits < 0: all); the
 * caller makes offsets[n + 1] (offsets[0] = 0, offsets[i + 1] = offsets[i] + counts[i])
 * and arrays of offsets[n] <= capacity entries, and the fill pass writes ray i's hits to
 * t_out, index_out (the sphere) and entering_out (1 where the ray enters the sphere, 0
 * where it leaves) at [offsets[i], offsets[i + 1]). A root counts when Delta >= 0 and
 * it lies in the interval, with the pair arithmetic of the nearest-hit kernels.
 * bvh: a BVH over the spheres (then m, centers and radii are not read), or NULL for
 * every pair of m spheres centers[m*3], radii[m]. The fill pass returns CG_ERR_SIZE when
 * offsets are malformed, exceed capacity, or differ from the count pass's counts. */
CG_API int32_t cg_spheres_all_hits_count(const cg_bvh *bvh, int64_t n, const double *origins,
                                         const double *directions, const double *t_min,
                                         const double *t_max, int64_t m,
                                         const double *centers, const double *radii,
                                         int64_t max_hits, int64_t *counts_out,
                                         int32_t threads);
CG_API int32_t cg_spheres_all_hits_fill(const cg_bvh *bvh, int64_t n, const double *origins,
                                        const double *directions, const double *t_min,
                                        const double *t_max, int64_t m, const double *centers,
                                        const double *radii, int64_t max_hits,
                                        const int64_t *offsets, int64_t capacity,
                                        double *t_out, int64_t *index_out,
                                        uint8_t *entering_out, int32_t threads);

/* --- point queries ------------------------------------------------------------------ */

/* The nearest sphere surface of n points through the BVH (branch and bound, nearest box
 * first), with the arithmetic of addon/geometry/point_queries.py: distance_out[n] (signed,
 * negative inside), point_out[n*3] and normal_out[n*3] (the closest point and the unit
 * outward normal), index_out[n] (the lowest index among equally near spheres) and
 * inside_out[n] (how many spheres hold the point strictly inside). */
CG_API int32_t cg_bvh_closest(const cg_bvh *bvh, int64_t n, const double *points,
                              double *distance_out, double *point_out, double *normal_out,
                              int64_t *index_out, int32_t *inside_out, int32_t threads);

/* The same over k >= 1 ellipsoids, each CG_ELLIPSOID_DOUBLES doubles: the world -> local
 * rotation (row-major 3x3, rows the principal directions), the centre, the semi-axes in
 * descending order; Eberly's bisected root per pair, pairs behind a distance bound. */
#define CG_ELLIPSOID_DOUBLES 15
CG_API int32_t cg_ellipsoids_closest(int64_t n, const double *points, int64_t k,
                                     const double *frames, double *distance_out,
                                     double *point_out, double *normal_out, int64_t *index_out,
                                     int32_t *inside_out, int32_t threads);

/* --- a render of spheres ------------------------------------------------------------- */

/* A perspective camera's terms of the BVH's spheres: what a render of rays from one
 * location computes first, a pass over all m spheres (for a million spheres about as
 * long as casting 30,000 rays). Made once for many renders from that location (a frame
 * cast in steps, the viewport's frames), they skip that pass. NULL on a NULL argument
 * or a failed allocation. Free with cg_camera_terms_free before the BVH. */
typedef struct cg_camera_terms cg_camera_terms;
CG_API cg_camera_terms *cg_camera_terms_new(const cg_bvh *bvh, const double *location,
                                            int32_t threads);
CG_API void cg_camera_terms_free(cg_camera_terms *terms);

/* Camera rays, nearest hits and, with lights, Lambert shading with hard shadows of the
 * pixels [begin, end) of a width x height image (rows from the bottom), with the
 * arithmetic of camera_rays and lighting.direct_light (addon/geometry/).
 * bvh: built over the m spheres centers[m*3] (the same spheres, for the normals).
 * x[width], y[height]: pixel centres on the view plane; camera[12]: the rigid camera's
 * rotation (row-major 3x3) and location. Perspective rays start at the location through
 * (x, y, -1) normalised; orthographic (orthographic != 0) ones at location + x R e_x +
 * y R e_y along -R e_z; the clip distances bound t along the view axis.
 * lights[light_count*8]: kind (0 sun, 1 point), the sun's unit vector towards it or the
 * point light's position, linear colour (3), strength (a sun's irradiance, a point
 * light's power in W).
 * Writes t_out, index_out (end - begin; inf and -1 on a miss), normal_out ((end - begin)*3,
 * NaN on a miss), unless point_out is NULL point_out ((end - begin)*3, the hit points
 * o + t d, NaN on a miss) and, with lights, light_out ((end - begin)*3, 0 on a miss): the sum over
 * lights of colour * E * cos where the shadow ray towards the light is free, and, unless
 * image_out is NULL, image_out ((end - begin)*4 float32 RGBA, the pass as shown, alpha 1
 * on hits, zero on misses): with lights the Shadow pass, clip(light / pi, 0, 1), without
 * the Lambert pass, max(-n.d, 0).
 * terms: NULL (made here), or cg_camera_terms_new's of this bvh and of the camera's
 * location, bit for bit (CG_ERR_SIZE otherwise); unused for an orthographic camera. */
CG_API int32_t cg_render_spheres(const cg_bvh *bvh, int64_t m, const double *centers,
                                 int64_t width, int64_t height, const double *x,
                                 const double *y, const double *camera, int32_t orthographic,
                                 double clip_start, double clip_end, int64_t begin,
                                 int64_t end, int64_t light_count, const double *lights,
                                 double *t_out, int64_t *index_out, double *normal_out,
                                 double *point_out, double *light_out, float *image_out,
                                 const cg_camera_terms *terms, int32_t threads);

/* An engine frame of the pixels [begin, end), as cg_render_spheres casts them, with the
 * arithmetic of scene/render.py's frame steps, geometry/shading.py and scene/frames.py's
 * passes, all float32 (every output may be NULL; outputs start at pixel begin).
 * xs[grid_count*width], ys[grid_count*height]: the pixel grids of the Combined pass's
 * samples, grid 0's hits (the pixel centre's) also the data passes'. albedo[m*3]: each sphere's linear colour; world[3] the world's
 * radiance; transparent: misses have alpha 0 and no colour.
 * combined_out ((end - begin)*4 RGBA): the mean over the samples of albedo * (world +
 * light / pi) (world alone without lights), alpha 1, on hits; the world (alpha 1) or 0 on
 * misses. From grid 0: depth_out (camera-space depth, 1e10 on a miss), normal_out and
 * position_out ((end - begin)*3, 0 on a miss), shadow_out (light / pi) and, for each of
 * table_count tables[table_count*(m + 1)] (a value per sphere, then a miss's),
 * tables_out[table*table_stride + pixel] = the hit sphere's value. terms: as for
 * cg_render_spheres. */
CG_API int32_t cg_render_frame(const cg_bvh *bvh, int64_t m, const double *centers,
                               int64_t width, int64_t height, int64_t grid_count,
                               const double *xs, const double *ys,
                               const double *camera, int32_t orthographic, double clip_start,
                               double clip_end, int64_t begin, int64_t end,
                               int64_t light_count, const double *lights,
                               const double *albedo, const double *world, int32_t transparent,
                               float *combined_out, float *depth_out, float *normal_out,
                               float *position_out, float *shadow_out, int64_t table_count,
                               const float *tables, float *tables_out, int64_t table_stride,
                               const cg_camera_terms *terms, int32_t threads);

/* lighting.ambient_occlusion of n surface points[n*3] with unit normals[n*3] over the
 * BVH's spheres, bit for bit: the unoccluded fraction of `samples` cosine-weighted rays
 * per point up to `distance` (inf: any), their random numbers SplitMix64 of
 * 2 (keys[i] * samples + sample) + j plus seed_offset (the seed's
 * (seed + 1) * 0x9E3779B97F4A7C15 mod 2^64); cos and sin are the C library's, which
 * numpy's float64 cos and sin call. Writes out[n]. */
CG_API int32_t cg_bvh_ambient_occlusion(const cg_bvh *bvh, int64_t n, const double *points,
                                        const double *normals, const int64_t *keys,
                                        int64_t samples, double distance,
                                        uint64_t seed_offset, double *out, int32_t threads);

/* --- quadrics ------------------------------------------------------------------- */

/* Nearest hit of n rays among k quadrics, every ray against every quadric, with the
 * arithmetic of quadrics.py. Each quadric is CG_QUADRIC_DOUBLES doubles:
 *   [0..8]   linear part of the world -> local map (row-major 3x3)
 *   [9..11]  its translation
 *   [12..20] Q's upper-left 3x3 block (row-major)
 *   [21..23] Q's last column, xyz
 *   [24]     Q[3][3]
 *   [25, 26] clip range z_low, z_high in the local frame (+-inf when unclipped)
 *   [27..35] |Q's upper-left block| (elementwise)
 */
#define CG_QUADRIC_DOUBLES 36
CG_API int32_t cg_quadrics_nearest(int64_t n, const double *origins,
                                   const double *directions, const double *t_min,
                                   const double *t_max, int64_t k, const double *quadrics,
                                   double *t_out, int64_t *index_out, int32_t threads);

#ifdef __cplusplus
}
#endif

#endif
