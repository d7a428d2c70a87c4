/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * ray_scan.c: one pass over an array of rows (x, y, z) for the checks of ray input
 * (addon/geometry/rays.py, prepare_rays): the largest magnitude, NaN when any value is
 * NaN, as numpy's max(max, -min) gives it, and the smallest squared row length, summed
 * in the order numpy's einsum("ij,ij->i") sums a row of three, (x x + z z) + y y (numpy
 * 1.26 and 2.5 alike), so the zero-length check decides as it does on numpy.
 */
#include <math.h>
#include <stdint.h>

#include "cg_geometry.h"

int32_t cg_rows_scan(int64_t n, const double *rows, double *largest_out,
                     double *shortest_out) {
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (!largest_out || !shortest_out || (n > 0 && !rows)) return CG_ERR_NULL;
    /* four running maxima and minima, so the loop keeps several values in flight; a NaN
     * never wins a comparison, so it is counted aside */
    double largest[4] = {0.0, 0.0, 0.0, 0.0};
    double shortest[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    int64_t nan = 0, row = 0;
    for (; row + 4 <= n; row += 4)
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
    for (; row < n; ++row) {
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
    *largest_out = nan ? NAN : largest[0];
    *shortest_out = nan ? NAN : shortest[0];
    return CG_OK;
}
