/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * packets_avx2.c: the packet occlusion query (packet_kernel.h) compiled for AVX2 (no
 * FMA: contraction is off anyway). Only cg_packets_for (packets.h) hands it out, and only
 * when the CPU has AVX2 (isa.c). Empty on arm64.
 */
#include "packets.h"

#if CG_HAVE_X86_VARIANTS
#include <immintrin.h>

#include "slab.h"

#define PACKET_VARIANT cg_packets_avx2
#pragma clang attribute push(__attribute__((target("avx,avx2,bmi,bmi2,popcnt,lzcnt"))), apply_to = function)
#include "packet_kernel.h"
#pragma clang attribute pop
#endif
