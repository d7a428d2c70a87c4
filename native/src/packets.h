/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * packets.h: any-hit (occlusion) queries of up to eight rays at once through the 8-wide
 * tree, for the render's shadow and ambient occlusion rays, and nearest hits of camera
 * rays from one origin (shade.c): one traversal per packet, compiled per x86-64 variant (packet_kernel.h in packets_avx2.c and
 * packets_avx512.c). The answer of each ray is exactly cg_bvh_trace_any's or
 * cg_bvh_trace_nearest's: the packet only culls, conservatively, and the pair arithmetic
 * of sphere_pair.h decides.
 */
#ifndef CG_PACKETS_H
#define CG_PACKETS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "bvh.h"
#include "isa.h"

#define CG_PACKET_RAYS 8

/* Camera rays a nearest-hit packet holds: a tile's packet of 8 x 4 pixels (shade.c). */
#define CG_CAMERA_PACKET 32

typedef struct {
    /* Which of `count` (1..CG_PACKET_RAYS) rays hit a sphere with t_min <= t <= t_max
     * (bit i for ray i): origins and directions [3 * count], every coordinate and t_min
     * finite, t_max not NaN. shared_direction: every direction is bitwise the same
     * (shadow rays towards a sun), else each its own with t_max finite (ambient
     * occlusion rays). */
    unsigned (*occluded)(const cg_bvh *bvh, int count, const double *origins,
                         const double *directions, int shared_direction, const double *t_min,
                         const double *t_max);
    /* The nearest hits of `count` (1..CG_CAMERA_PACKET) rays from the one origin o whose
     * terms are `offsets` (bvh.h), directions [3 * count] all with the signs of the
     * first (packet_signs), finite t_min: best_t and best_index [count] hold the
     * current best on entry (inf and -1 for none) and the result on return, as
     * cg_bvh_trace_nearest's. */
    void (*nearest)(const cg_bvh *bvh, const cg_offset *offsets, int count, const double *o,
                    const double *directions, const double *t_min, const double *t_max,
                    double *best_t, int64_t *best_index);
} cg_packet_kernels;

#if CG_HAVE_X86_VARIANTS
extern const cg_packet_kernels cg_packets_avx2, cg_packets_avx512;
#endif

/* The packet queries of the ISA in use for bvh, or NULL (baseline ISA, or no 8-wide
 * tree: then each ray goes through cg_bvh_trace_any or cg_bvh_trace_nearest). */
static inline const cg_packet_kernels *cg_packets_for(const cg_bvh *bvh) {
#if CG_HAVE_X86_VARIANTS
    if (!bvh->nodes8) return NULL;
    switch (cg_isa_current()) {
    case CG_ISA_AVX2: return &cg_packets_avx2;
    case CG_ISA_AVX512: return &cg_packets_avx512;
    default: return NULL;
    }
#else
    (void)bvh;
    return NULL;
#endif
}

/* Whether the directions [3 * count] have the signs of the first on every axis (signbit,
 * so -0 counts as negative, as the sign of 1/d does). */
static inline int packet_signs(int count, const double *directions) {
    for (int i = 1; i < count; ++i)
        for (int k = 0; k < 3; ++k)
            if ((signbit(directions[3 * i + k]) != 0) != (signbit(directions[k]) != 0)) return 0;
    return 1;
}

#endif
