/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * ray_order.h: an order of a batch of rays in which neighbours start near each other
 * and point the same way, so consecutive traversals of a BVH touch the same nodes and
 * spheres (they stay in cache). Only the order of the work changes, never a result.
 */
#ifndef CG_RAY_ORDER_H
#define CG_RAY_ORDER_H

#include <stdint.h>

/* Batches smaller than this are traced in the order given. */
#define CG_ORDER_MIN_RAYS 4096
/* BVHs over fewer spheres stay in cache in any order: their rays are not sorted. */
#define CG_ORDER_MIN_SPHERES 16384

/* A permutation of [0, n) (malloc'ed; the caller frees it), rays sorted by a Morton code
 * of the origin (2 bits per axis, in the batch's bounding box) and of the direction on the cube
 * [-1, 1]^3 (5 bits per axis; 7 when shared_origin, as every origin is the same). NULL when n is
 * below CG_ORDER_MIN_RAYS or memory is short: then the given order is used. Made on
 * `threads` threads (0: every core); the order is the same for any count. */
int32_t *cg_ray_order(int64_t n, const double *origins, const double *directions,
                      int shared_origin, int32_t threads);

#endif
