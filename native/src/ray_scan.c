/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * ray_scan.c: one pass over an array of rows (x, y, z) for the checks of ray input
 * (addon/geometry/rays.py, prepare_rays): the largest magnitude, NaN when any value is
 * NaN, as numpy's max(max, -min) gives it, and the smallest squared row length, summed
 * in the order numpy's einsum("ij,ij->i") sums a row of three, (x x + z z) + y y (numpy
 * 1.26 and 2.5 alike), so the zero-length check decides as it does on numpy.
 *
 * Large arrays are scanned in blocks over the threads; a maximum, a minimum and a count
 * do not depend on the order they are taken in, so the answer is the one-pass answer.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "cg_geometry.h"
#include "parallel.h"

/* Rows per block of a threaded scan (more for larger arrays: at most MAX_BLOCKS). */
#define MIN_BLOCK (1 << 16)
#define MAX_BLOCKS 64

typedef struct {
    double largest, shortest;
    int64_t nan;
} scan;

/* The scan of rows [begin, end). */
static scan scan_rows(const double *rows, int64_t begin, int64_t end) {
    /* four running maxima and minima, so the loop keeps several values in flight; a NaN
     * never wins a comparison, so it is counted aside */
    double largest[4] = {0.0, 0.0, 0.0, 0.0};
    double shortest[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    int64_t nan = 0, row = begin;
    for (; row + 4 <= end; row += 4)
        for (int k = 0; k < 4; ++k) {
            const double *v = rows + 3 * (row + k);
            double x = fabs(v[0]), y = fabs(v[1]), z = fabs(v[2]);
            double top = x > y ? x : y;
            top = z > top ? z : top;
            largest[k] = top > largest[k] ? top : largest[k];
            nan += (x != x) | (y != y) | (z != z);
            double squared = (v[0] * v[0] + v[2] * v[2]) + v[1] * v[1];
            shortest[k] = squared < shortest[k] ? squared : shortest[k];
        }
    for (; row < end; ++row) {
        const double *v = rows + 3 * row;
        for (int axis = 0; axis < 3; ++axis) {
            double x = fabs(v[axis]);
            largest[0] = x > largest[0] ? x : largest[0];
            nan += x != x;
        }
        double squared = (v[0] * v[0] + v[2] * v[2]) + v[1] * v[1];
        shortest[0] = squared < shortest[0] ? squared : shortest[0];
    }
    for (int k = 1; k < 4; ++k) {
        largest[0] = largest[k] > largest[0] ? largest[k] : largest[0];
        shortest[0] = shortest[k] < shortest[0] ? shortest[k] : shortest[0];
    }
    return (scan){largest[0], shortest[0], nan};
}

typedef struct {
    const double *rows;
    int64_t block;
    scan *blocks; /* one per block */
} scan_job;

static void scan_block(void *context, int64_t begin, int64_t end) {
    const scan_job *job = context;
    job->blocks[begin / job->block] = scan_rows(job->rows, begin, end);
}

int32_t cg_rows_scan(int64_t n, const double *rows, double *largest_out,
                     double *shortest_out, int32_t threads) {
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (!largest_out || !shortest_out || (n > 0 && !rows)) return CG_ERR_NULL;
    scan_job job = {rows, (n + MAX_BLOCKS - 1) / MAX_BLOCKS, NULL};
    if (job.block < MIN_BLOCK) job.block = MIN_BLOCK;
    int64_t blocks = (n + job.block - 1) / job.block;
    if (threads != 1 && blocks > 1) job.blocks = malloc(sizeof(scan) * (size_t)blocks);
    scan whole;
    if (job.blocks) {
        cg_parallel_for(n, job.block, threads, scan_block, &job);
        whole = job.blocks[0];
        for (int64_t k = 1; k < blocks; ++k) {
            scan part = job.blocks[k];
            whole.largest = part.largest > whole.largest ? part.largest : whole.largest;
            whole.shortest = part.shortest < whole.shortest ? part.shortest : whole.shortest;
            whole.nan += part.nan;
        }
        free(job.blocks);
    } else { /* one thread, one block (or no memory for the blocks: the same answer) */
        whole = scan_rows(rows, 0, n);
    }
    *largest_out = whole.nan ? NAN : whole.largest;
    *shortest_out = whole.nan ? NAN : whole.shortest;
    return CG_OK;
}
