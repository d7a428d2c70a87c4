/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh8.h: the 8-wide tree over a cg_bvh's leaves (cg_node8, in bvh.h) and its
 * single-ray traversals, one set per x86-64 variant (bvh8_kernel.h compiled for AVX2 in
 * bvh8_avx2.c and for AVX-512 in bvh8_avx512.c). bvh.c calls them through
 * cg_bvh8_kernels() when the ISA in use has them.
 */
#ifndef CG_BVH8_H
#define CG_BVH8_H

#include "bvh.h"

/* Collapse bvh's 4-wide tree into bvh->nodes8: CG_OK or CG_ERR_MEMORY. */
int32_t cg_bvh8_build(cg_bvh *bvh);

/* One variant's traversals, with the meaning of cg_bvh_trace_nearest, cg_bvh_trace_any
 * and cg_bvh_visit (bvh.h). */
typedef struct {
    void (*nearest)(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                    double t_max, const cg_offset *offsets, double *best_t,
                    int64_t *best_index);
    int (*any)(const cg_bvh *bvh, const double *o, const double *d, double t_min,
               double t_max);
    void (*visit)(const cg_bvh *bvh, const double *o, const double *d, double t_min,
                  double t_max, cg_leaf_fn visit, void *context);
    /* Nearest hits of `count` rays, as cg_bvh_nearest_run without shared-origin terms. */
    void (*nearest_run)(const cg_bvh *bvh, int64_t count, const double *origins,
                        const double *directions, const double *t_min, const double *t_max,
                        double *t_out, int64_t *index_out);
    /* Any hit of the rays [begin, end), each taken through order[] unless it is NULL. */
    void (*occluded_run)(const cg_bvh *bvh, int64_t begin, int64_t end, const int32_t *order,
                         const double *origins, const double *directions, const double *t_min,
                         const double *t_max, uint8_t *occluded_out);
    /* cg_write_details of the rays [begin, end), four at a time. */
    void (*details)(const cg_hit_details *details, int64_t begin, int64_t end,
                    const double *origins, const double *directions, const double *t,
                    const int64_t *index);
} cg_bvh8_kernels;

/* The traversals of the ISA in use for bvh, or NULL (baseline ISA, or no 8-wide tree). */
const cg_bvh8_kernels *cg_bvh8_for(const cg_bvh *bvh);

#if defined(__x86_64__) || defined(_M_X64)
extern const cg_bvh8_kernels cg_bvh8_avx2, cg_bvh8_avx512;
#endif

#endif
