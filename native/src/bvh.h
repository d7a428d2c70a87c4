/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh.h: the 4-wide sphere BVH's layout and its per-ray traversals, for reuse by other
 * C files of the library (the public entry points are in cg_geometry.h).
 *
 * Nodes hold the boxes of their four children as float32, rounded outward after a
 * relative pad (CG_BOX_PAD) far above the rounding of any slab test or of the exact
 * pair arithmetic, so no box ever culls a pair that the exact kernel would report.
 */
#ifndef CG_BVH_H
#define CG_BVH_H

#include <stdint.h>

#include "cg_geometry.h"

#define CG_BVH_WIDTH 4
/* Child slot encoding: an inner node's index, or CG_LEAF | first << 3 | (count - 1). */
#define CG_LEAF 0x80000000u
#define CG_EMPTY 0xFFFFFFFFu
#define CG_LEAF_MAX 8
/* Relative pad of sphere boxes and of ray origins (2^-30, about 1e-9). */
#define CG_BOX_PAD 9.313225746154785e-10
/* The deepest tree the build makes (it fails beyond), and the traversal stack that
 * depth needs (three siblings waiting per level, plus the node popped). */
#define CG_DEPTH_MAX 80
#define CG_STACK_MAX (3 * CG_DEPTH_MAX + 4)

/* A node: boxes, children and the mask of the slots in use, padded to 128 bytes so that
 * aligned nodes take exactly two cache lines. */
#define CG_NODE_ALIGN 64
typedef struct {
    /* box[plane][child]: planes lo x, lo y, lo z, hi x, hi y, hi z */
    float box[6][CG_BVH_WIDTH];
    uint32_t child[CG_BVH_WIDTH];
    uint32_t used; /* bit c set when child[c] is not CG_EMPTY (slots 0, 1, ... in use) */
    /* The build's binary splits that made the children: split_rank[c] is when the
     * boundary between slots c and c + 1 was split (0 first), so the earliest boundary
     * of a run of slots splits it in two; the 8-wide collapse follows these splits. */
    uint8_t split_rank[CG_BVH_WIDTH - 1];
    uint8_t unused[9];
} cg_node;
_Static_assert(sizeof(cg_node) == 128, "a 4-wide node is two cache lines");

/* An 8-wide node (the AVX2 and AVX-512 traversals, bvh8.h): the same float32 boxes,
 * rounded outward, of up to eight children, made by collapsing the 4-wide tree along
 * the build's binary splits (bvh8_build.c);
 * empty slots hold CG_EMPTY and an empty box (+inf lows, -inf highs), which no ray
 * meets. 224 bytes, each plane row 32-byte aligned. */
#define CG_BVH8_WIDTH 8
/* The 8-wide boxes are the 4-wide ones moved out by CG_NODE8_PAD (2^-21) of each plane's
 * magnitude, and the 8-wide traversal widens the ray's origin by CG_NODE8_PAD of its
 * largest coordinate beyond the 4-wide pad. A slab parameter (P - O) (1/d) computed in
 * float32 carries three roundings (the subtraction, 1/d, the product; 1/d rounded
 * twice costs 2^-53 more), a relative error below 3.0001 * 2^-24, which moves the plane
 * it stands for by at most that much of |P - O| <= |P| + |O|; the two pads, 8 * 2^-24 of
 * |P| and of |O|, move it outward by more, so the computed entry (exit) of the padded
 * box is at or below (above) the exact one of the 4-wide box, and no per-node widening
 * is needed (bvh8_kernel.h). */
#define CG_NODE8_PAD 4.76837158203125e-07
#define CG_NODE8_ALIGN 32
typedef struct {
    /* box[plane][child]: planes lo x, lo y, lo z, hi x, hi y, hi z */
    float box[6][CG_BVH8_WIDTH];
    uint32_t child[CG_BVH8_WIDTH];
} cg_node8;

/* A sphere in BVH order. The array holds CG_SPHERE_SLACK zeroed spheres past the last,
 * so four spheres can always be loaded at once. */
typedef struct {
    double center[3], radius;
} cg_sphere;
#define CG_SPHERE_SLACK 3

struct cg_bvh {
    cg_node *nodes; /* aligned to CG_NODE_ALIGN within node_memory */
    void *node_memory;
    cg_sphere *spheres;
    int32_t *index; /* original index of each sphere in BVH order */
    int64_t node_count, sphere_count;
    int32_t depth; /* nodes on the longest root-to-leaf path */
    /* the 8-wide tree over the same leaves (NULL where no 8-wide traversal can run) */
    cg_node8 *nodes8; /* aligned to CG_NODE8_ALIGN within node8_memory */
    void *node8_memory;
    int64_t node8_count;
};

/* Per-sphere terms of the pair arithmetic for rays sharing one origin o, in BVH order:
 * f = o - C rounded and c = |o - C|^2 - r^2 (offset_and_c), the cull's bound
 * (cg_cull_bound) and the radius, 6 doubles per sphere. */
typedef struct {
    double f[3], c, bound, radius;
} cg_offset;

/* The outputs of cg_bvh_nearest_hits beyond t and index (point_out NULL: none): centers
 * of the spheres in their input order, the labels' tables (owner NULL: no labels). */
typedef struct {
    const double *centers;
    const int64_t *owner, *element;
    int64_t group;
    double *point_out, *normal_out;
    int64_t *group_out, *owner_out, *element_out;
} cg_hit_details;

/* What the nearest hit (t, index) of ray `ray` (o, d) holds besides t and index: its
 * point and normal (cg_hit_geometry) and, with owner set, its labels. */
void cg_write_details(const cg_hit_details *details, int64_t ray, const double *o,
                      const double *d, double t, int64_t index);

/* Profiling builds only (-DCG_PROFILE): inner nodes and sphere pairs visited, summed
 * over rays, by every traversal (read and reset by cg_profile_counts). */
#ifdef CG_PROFILE
extern _Atomic int64_t cg_profile_nodes, cg_profile_pairs;
#define CG_PROFILE_ADD(counter, amount) (counter += (amount))
#else
#define CG_PROFILE_ADD(counter, amount) ((void)0)
/* Any hit of n rays of the one direction d[3] from origins[n*3] (t_min[i], t_max[i] ray
 * i) without the tree: the spheres are projected along d onto a plane and each is
 * tested against the rays whose origins it can shadow (shared_origin.c), occluded_out[i]
 * as cg_bvh_occluded writes it. CG_OK, or CG_ERR_UNSUITED (d zero or not finite, an
 * origin not finite, more than 16 spheres not finite) or CG_ERR_MEMORY with nothing
 * written: then trace the tree. */
int32_t cg_parallel_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                             const double *d, const double *t_min, const double *t_max,
                             uint8_t *occluded_out, int32_t threads);

#endif

/* Nearest hit of one ray; best_t/best_index hold the current best on entry (inf/-1 for
 * none) and the result on return. offsets: NULL, or the shared-origin terms of o. */
void cg_bvh_trace_nearest(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                          double t_max, const cg_offset *offsets, double *best_t,
                          int64_t *best_index);

/* Nearest hits of `count` rays in the order given (camera rays from one origin go in
 * packets where their directions are close), as cg_bvh_nearest without its checks, ray
 * order or threads; offsets: NULL, or the terms of the origin every ray shares. */
void cg_bvh_nearest_run(const cg_bvh *bvh, const cg_offset *offsets, int64_t count,
                        const double *origins, const double *directions, const double *t_min,
                        const double *t_max, double *t_out, int64_t *index_out);

/* Whether one ray hits any sphere with t_min <= t <= t_max. */
int cg_bvh_trace_any(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                     double t_max);

/* Called with the spheres [first, first + count) (BVH order) of a leaf; non-zero stops. */
typedef int (*cg_leaf_fn)(void *context, int64_t first, int64_t count);

/* Visit every leaf whose box the ray meets within [t_min, t_max] (any order): a superset
 * of the leaves holding a sphere point o + t d with t in that interval. */
void cg_bvh_visit(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                  double t_max, cg_leaf_fn visit, void *context);

/* The shared-origin terms of origin o for every sphere (m entries), on `threads`. */
void cg_bvh_offsets(const cg_bvh *bvh, const double *o, cg_offset *offsets, int32_t threads);

/* Whether n rays from one origin go faster projected (cg_shared_origin_nearest) than
 * traced over `spheres`: a large scene (its tree out of cache: 16,384 spheres or more),
 * and rays enough to pay for a pass over its spheres. */
static inline int cg_projects(int64_t spheres, int64_t n) {
    return spheres >= 16384 && 16 * n >= spheres;
}

/* Nearest hits of n rays from the origin o by projecting the spheres onto the rays'
 * directions (shared_origin.c; cg_bvh_nearest_projected without its checks). uniform:
 * t_min[0], t_max[0] bound every ray (else t_min[i], t_max[i] ray i). frame_w: the rays'
 * main direction, or NULL for their mean. Returns CG_OK, or CG_ERR_UNSUITED or
 * CG_ERR_MEMORY with nothing written: then trace the tree. */
int32_t cg_shared_origin_nearest(const cg_bvh *bvh, int64_t n, const double *o,
                                 const double *directions, const double *t_min,
                                 const double *t_max, int uniform, const double *frame_w,
                                 double *t_out, int64_t *index_out, int32_t threads);

/* Any hit of n rays of the one direction d[3] from origins[n*3] (t_min[i], t_max[i] ray
 * i) without the tree: the spheres are projected along d onto a plane and each is
 * tested against the rays whose origins it can shadow (shared_origin.c), occluded_out[i]
 * as cg_bvh_occluded writes it. CG_OK, or CG_ERR_UNSUITED (d zero or not finite, an
 * origin not finite, more than 16 spheres not finite) or CG_ERR_MEMORY with nothing
 * written: then trace the tree. */
int32_t cg_parallel_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                             const double *d, const double *t_min, const double *t_max,
                             uint8_t *occluded_out, int32_t threads);

#endif
