/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * ray_order.c: rays sorted by a 21-bit Morton code of origin and direction, with a
 * two-pass radix sort (11 + 10 bits). The code is only a heuristic for locality; any
 * rounding in it changes the order of the work, not the results.
 */
#include "ray_order.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KEY_BITS 21
#define LOW_BITS 11
/* Bits per axis of the origin in the key (the direction has the rest of the 7). Rays
 * whose directions agree walk the same nodes however far apart they start: on 2^20
 * incoherent rays 2 bits measured 5-22 % faster than 4 on 100,000 spheres (four
 * interleaved runs, nearest and occluded) and 34-36 % on a million (1 or 3 bits: 4-5 %
 * slower than 2 on 100,000). */
#define ORIGIN_BITS 2

/* The low 7 bits of x spread to every third bit (bit b to bit 3b). */
static uint32_t spread(uint32_t x) {
    x &= 0x7Fu;
    x = (x | x << 8) & 0x0000F00Fu;
    x = (x | x << 4) & 0x000C30C3u;
    x = (x | x << 2) & 0x00249249u;
    return x;
}

/* x quantised to [0, 2^bits) by (x - low) * scale, clamped. */
static uint32_t quantise(double x, double low, double scale, int bits) {
    double q = (x - low) * scale, top = (double)((1u << bits) - 1);
    return (uint32_t)(q < 0.0 ? 0.0 : q > top ? top : q);
}

static uint32_t morton(const double *values, const double *low, const double *scale,
                       int bits) {
    return spread(quantise(values[0], low[0], scale[0], bits)) |
           spread(quantise(values[1], low[1], scale[1], bits)) << 1 |
           spread(quantise(values[2], low[2], scale[2], bits)) << 2;
}

/* One stable counting-sort pass of (keys, order) by the bits [shift, shift + width). */
static void radix_pass(int64_t n, const uint32_t *keys, const int32_t *order, uint32_t *keys_out,
                       int32_t *order_out, int shift, int width, int64_t *counts) {
    int64_t buckets = (int64_t)1 << width;
    uint32_t mask = (uint32_t)buckets - 1;
    memset(counts, 0, sizeof(int64_t) * (size_t)buckets);
    for (int64_t i = 0; i < n; ++i) ++counts[keys[i] >> shift & mask];
    int64_t start = 0;
    for (int64_t b = 0; b < buckets; ++b) {
        int64_t count = counts[b];
        counts[b] = start;
        start += count;
    }
    for (int64_t i = 0; i < n; ++i) {
        int64_t at = counts[keys[i] >> shift & mask]++;
        keys_out[at] = keys[i];
        order_out[at] = order[i];
    }
}

int32_t *cg_ray_order(int64_t n, const double *origins, const double *directions,
                      int shared_origin) {
    if (n < CG_ORDER_MIN_RAYS || n > INT32_MAX) return NULL;
    int origin_bits = shared_origin ? 0 : ORIGIN_BITS, direction_bits = KEY_BITS / 3 - origin_bits;
    double low[3] = {INFINITY, INFINITY, INFINITY}, high[3] = {-INFINITY, -INFINITY, -INFINITY};
    if (origin_bits)
        for (int64_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) {
                low[k] = fmin(low[k], origins[3 * i + k]);
                high[k] = fmax(high[k], origins[3 * i + k]);
            }
    double origin_scale[3], unit_low[3] = {-1.0, -1.0, -1.0}, unit_scale[3];
    for (int k = 0; k < 3; ++k) {
        double extent = high[k] - low[k];
        origin_scale[k] = extent > 0.0 && isfinite(extent) ? (1 << origin_bits) / extent : 0.0;
        unit_scale[k] = (1 << direction_bits) / 2.0;
    }
    uint32_t *keys = malloc(sizeof(uint32_t) * 2 * (size_t)n);
    int32_t *order = malloc(sizeof(int32_t) * 2 * (size_t)n);
    int64_t *counts = malloc(sizeof(int64_t) << LOW_BITS);
    if (!keys || !order || !counts) {
        free(keys);
        free(order);
        free(counts);
        return NULL;
    }
    for (int64_t i = 0; i < n; ++i) {
        /* the direction scaled onto the cube [-1, 1]^3 (a cube map, no square root) */
        const double *d = directions + 3 * i;
        double scale = 1.0 / fmax(fmax(fabs(d[0]), fabs(d[1])), fabs(d[2]));
        double unit[3] = {d[0] * scale, d[1] * scale, d[2] * scale};
        uint32_t key = morton(unit, unit_low, unit_scale, direction_bits);
        if (origin_bits)
            key |= morton(origins + 3 * i, low, origin_scale, origin_bits) << (3 * direction_bits);
        keys[i] = key;
        order[i] = (int32_t)i;
    }
    radix_pass(n, keys, order, keys + n, order + n, 0, LOW_BITS, counts);
    radix_pass(n, keys + n, order + n, keys, order, LOW_BITS, KEY_BITS - LOW_BITS, counts);
    free(keys);
    free(counts);
    int32_t *shrunk = realloc(order, sizeof(int32_t) * (size_t)n);
    return shrunk ? shrunk : order;
}
