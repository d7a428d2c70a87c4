/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh8_avx2.c: the 8-wide traversals (bvh8_kernel.h) compiled for AVX2 (with BMI1/2, POPCNT, LZCNT; no FMA: contraction is off anyway). Only
 * cg_bvh8_for (bvh8_build.c) hands them out, and only when the CPU has every feature
 * they need (isa.c), so no other CPU ever runs them. Empty on arm64.
 */
#include "bvh8.h"

#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>

#include "ray_order.h"
#include "slab.h"

#define BVH8_VARIANT cg_bvh8_avx2
#pragma clang attribute push(__attribute__((target("avx,avx2,bmi,bmi2,popcnt,lzcnt"))), apply_to = function)
#include "bvh8_kernel.h"
#pragma clang attribute pop
#endif
