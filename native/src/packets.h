/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * packets.h: any-hit (occlusion) queries of up to eight rays at once through the 8-wide
 * tree, for the render's shadow and ambient occlusion rays (shade.c): one traversal per
 * packet, compiled per x86-64 variant (packet_kernel.h in packets_avx2.c and
 * packets_avx512.c). The answer of each ray is exactly cg_bvh_trace_any's: the packet
 * only culls, conservatively, and the scalar pair arithmetic of sphere_pair.h decides.
 */
#ifndef CG_PACKETS_H
#define CG_PACKETS_H

#include <stddef.h>
#include <stdint.h>

#include "bvh.h"
#include "isa.h"

#define CG_PACKET_RAYS 8

/* Which of `count` (1..CG_PACKET_RAYS) rays hit a sphere with t_min <= t <= t_max (bit i
 * for ray i): origins and directions [3 * count], every coordinate and t_min finite,
 * t_max not NaN. shared_direction: every direction is bitwise the same (shadow rays
 * towards a sun), else each its own with t_max finite (ambient occlusion rays). */
typedef unsigned (*cg_occluded_packet_fn)(const cg_bvh *bvh, int count, const double *origins,
                                          const double *directions, int shared_direction,
                                          const double *t_min, const double *t_max);

#if CG_HAVE_X86_VARIANTS
extern const cg_occluded_packet_fn cg_occluded_packet_avx2, cg_occluded_packet_avx512;
#endif

/* The packet query of the ISA in use for bvh, or NULL (baseline ISA, or no 8-wide tree:
 * then each ray goes through cg_bvh_trace_any). */
static inline cg_occluded_packet_fn cg_packets_for(const cg_bvh *bvh) {
#if CG_HAVE_X86_VARIANTS
    if (!bvh->nodes8) return NULL;
    switch (cg_isa_current()) {
    case CG_ISA_AVX2: return cg_occluded_packet_avx2;
    case CG_ISA_AVX512: return cg_occluded_packet_avx512;
    default: return NULL;
    }
#else
    (void)bvh;
    return NULL;
#endif
}

#endif
