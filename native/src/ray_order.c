/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * ray_order.c: rays sorted by a 21-bit Morton code of origin and direction, with a
 * two-pass radix sort (11 + 10 bits), on every thread. The code is only a heuristic for
 * locality; any rounding in it changes the order of the work, not the results.
 *
 * Threads: the keys and the origins' bounds are computed in blocks, and each radix pass
 * counts its buckets per block, then scatters each block from where the earlier blocks'
 * rays of each bucket end. A stable sort has one answer, so the order is the same for
 * any thread count and any block size.
 */
#include "ray_order.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "parallel.h"

#define ORDER_INLINE inline __attribute__((always_inline))

#define KEY_BITS 21
#define LOW_BITS 11
#define HIGH_BITS (KEY_BITS - LOW_BITS)
/* Bits per axis of the origin in the key (the direction has the rest of the 7). Rays
 * whose directions agree walk the same nodes however far apart they start: on 2^20
 * incoherent rays 2 bits measured 5-22 % faster than 4 on 100,000 spheres (four
 * interleaved runs, nearest and occluded) and 34-36 % on a million (1 or 3 bits: 4-5 %
 * slower than 2 on 100,000). */
#define ORIGIN_BITS 2
/* Rays per block of the passes (more for larger batches, so there are at most
 * MAX_BLOCKS blocks of bucket counts). */
#define MIN_BLOCK (1 << 16)
#define MAX_BLOCKS 32

/* The low 7 bits of x spread to every third bit (bit b to bit 3b). */
static ORDER_INLINE uint32_t spread(uint32_t x) {
    x &= 0x7Fu;
    x = (x | x << 8) & 0x0000F00Fu;
    x = (x | x << 4) & 0x000C30C3u;
    x = (x | x << 2) & 0x00249249u;
    return x;
}

/* x quantised to [0, 2^bits) by (x - low) * scale, clamped. */
static ORDER_INLINE uint32_t quantise(double x, double low, double scale, int bits) {
    double q = (x - low) * scale, top = (double)((1u << bits) - 1);
    return (uint32_t)(q < 0.0 ? 0.0 : q > top ? top : q);
}

static ORDER_INLINE uint32_t morton(const double *values, const double *low, const double *scale,
                       int bits) {
    return spread(quantise(values[0], low[0], scale[0], bits)) |
           spread(quantise(values[1], low[1], scale[1], bits)) << 1 |
           spread(quantise(values[2], low[2], scale[2], bits)) << 2;
}

typedef struct {
    int64_t n, block;
    const double *origins, *directions;
    int origin_bits, direction_bits;
    double *box;           /* per block: the origins' lows and highs (6 values) */
    double low[3], origin_scale[3], unit_scale[3];
    uint32_t *keys[2];     /* the keys, and the keys of the other side of a pass */
    int32_t *order[2];
    int64_t *counts;       /* per block, 1 << LOW_BITS buckets */
    int from, shift, width; /* the pass: reads side `from`, bits [shift, shift + width) */
} sorting;

static void bounds_block(void *context, int64_t begin, int64_t end) {
    sorting *work = context;
    double *box = work->box + 6 * (begin / work->block);
    for (int k = 0; k < 3; ++k) {
        box[k] = INFINITY;
        box[k + 3] = -INFINITY;
    }
    for (int64_t i = begin; i < end; ++i)
        for (int k = 0; k < 3; ++k) {
            box[k] = fmin(box[k], work->origins[3 * i + k]);
            box[k + 3] = fmax(box[k + 3], work->origins[3 * i + k]);
        }
}

static void keys_block(void *context, int64_t begin, int64_t end) {
    const sorting *work = context;
    const double unit_low[3] = {-1.0, -1.0, -1.0};
    const double *origins = work->origins, *directions = work->directions;
    double low[3], origin_scale[3], unit_scale[3];
    memcpy(low, work->low, sizeof low);
    memcpy(origin_scale, work->origin_scale, sizeof origin_scale);
    memcpy(unit_scale, work->unit_scale, sizeof unit_scale);
    int origin_bits = work->origin_bits, direction_bits = work->direction_bits;
    uint32_t *keys = work->keys[0];
    int32_t *order = work->order[0];
    int64_t *counts = work->counts + (begin / work->block << LOW_BITS);
    memset(counts, 0, sizeof(int64_t) << LOW_BITS);
    for (int64_t i = begin; i < end; ++i) {
        /* the direction scaled onto the cube [-1, 1]^3 (a cube map, no square root) */
        const double *d = directions + 3 * i;
        double scale = 1.0 / fmax(fmax(fabs(d[0]), fabs(d[1])), fabs(d[2]));
        double unit[3] = {d[0] * scale, d[1] * scale, d[2] * scale};
        uint32_t key = morton(unit, unit_low, unit_scale, direction_bits);
        if (origin_bits)
            key |= morton(origins + 3 * i, low, origin_scale, origin_bits) << (3 * direction_bits);
        keys[i] = key;
        order[i] = (int32_t)i;
        ++counts[key & ((1u << LOW_BITS) - 1)];
    }
}

/* A block's bucket counts for the pass. */
static void count_block(void *context, int64_t begin, int64_t end) {
    sorting *work = context;
    int64_t *counts = work->counts + (begin / work->block << LOW_BITS);
    const uint32_t *keys = work->keys[work->from], mask = (1u << work->width) - 1;
    memset(counts, 0, sizeof(int64_t) << work->width);
    for (int64_t i = begin; i < end; ++i) ++counts[keys[i] >> work->shift & mask];
}

/* A block's rays to their places (its counts were made the starts of its buckets). */
static void scatter_block(void *context, int64_t begin, int64_t end) {
    const sorting *work = context;
    int64_t *at = work->counts + (begin / work->block << LOW_BITS);
    const uint32_t *keys = work->keys[work->from], mask = (1u << work->width) - 1;
    const int32_t *order = work->order[work->from];
    uint32_t *keys_out = work->keys[!work->from];
    int32_t *order_out = work->order[!work->from];
    int shift = work->shift;
    for (int64_t i = begin; i < end; ++i) {
        uint32_t key = keys[i];
        int64_t place = at[key >> shift & mask]++;
        keys_out[place] = key;
        order_out[place] = order[i];
    }
}

/* One stable counting-sort pass by the bits [shift, shift + width), from side `from`
 * to the other; `counted`: the blocks' counts are made already. */
static void radix_pass(sorting *work, int from, int shift, int width, int counted,
                       int32_t threads) {
    work->from = from;
    work->shift = shift;
    work->width = width;
    if (!counted) cg_parallel_for(work->n, work->block, threads, count_block, work);
    int64_t blocks = (work->n + work->block - 1) / work->block, start = 0;
    for (int64_t bucket = 0; bucket < (int64_t)1 << width; ++bucket)
        for (int64_t k = 0; k < blocks; ++k) {
            int64_t *count = &work->counts[(k << LOW_BITS) + bucket], here = *count;
            *count = start;
            start += here;
        }
    cg_parallel_for(work->n, work->block, threads, scatter_block, work);
}

int32_t *cg_ray_order(int64_t n, const double *origins, const double *directions,
                      int shared_origin, int32_t threads) {
    if (n < CG_ORDER_MIN_RAYS || n > INT32_MAX) return NULL;
    sorting work = {.n = n, .origins = origins, .directions = directions};
    work.block = (n + MAX_BLOCKS - 1) / MAX_BLOCKS;
    if (work.block < MIN_BLOCK) work.block = MIN_BLOCK;
    int64_t blocks = (n + work.block - 1) / work.block;
    work.origin_bits = shared_origin ? 0 : ORIGIN_BITS;
    work.direction_bits = KEY_BITS / 3 - work.origin_bits;
    work.box = malloc(sizeof(double) * 6 * (size_t)blocks);
    uint32_t *keys = malloc(sizeof(uint32_t) * 2 * (size_t)n);
    int32_t *order = malloc(sizeof(int32_t) * 2 * (size_t)n);
    work.counts = malloc((sizeof(int64_t) << LOW_BITS) * (size_t)blocks);
    if (!work.box || !keys || !order || !work.counts) {
        free(work.box);
        free(keys);
        free(order);
        free(work.counts);
        return NULL;
    }
    double low[3] = {INFINITY, INFINITY, INFINITY}, high[3] = {-INFINITY, -INFINITY, -INFINITY};
    if (work.origin_bits) {
        cg_parallel_for(n, work.block, threads, bounds_block, &work);
        for (int64_t k = 0; k < blocks; ++k)
            for (int axis = 0; axis < 3; ++axis) {
                low[axis] = fmin(low[axis], work.box[6 * k + axis]);
                high[axis] = fmax(high[axis], work.box[6 * k + axis + 3]);
            }
    }
    for (int k = 0; k < 3; ++k) {
        double extent = high[k] - low[k];
        work.low[k] = low[k];
        work.origin_scale[k] =
            extent > 0.0 && isfinite(extent) ? (1 << work.origin_bits) / extent : 0.0;
        work.unit_scale[k] = (1 << work.direction_bits) / 2.0;
    }
    work.keys[0] = keys;
    work.keys[1] = keys + n;
    work.order[0] = order;
    work.order[1] = order + n;
    cg_parallel_for(n, work.block, threads, keys_block, &work);
    radix_pass(&work, 0, 0, LOW_BITS, 1, threads); /* keys_block counted it */
    radix_pass(&work, 1, LOW_BITS, HIGH_BITS, 0, threads);
    free(work.box);
    free(keys);
    free(work.counts);
    int32_t *shrunk = realloc(order, sizeof(int32_t) * (size_t)n);
    return shrunk ? shrunk : order;
}
