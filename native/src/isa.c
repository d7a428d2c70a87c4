/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * isa.c: the CPU's features from CPUID and XGETBV, and the instruction set the kernels
 * run on. The AVX2 and AVX-512 variants are compiled into the same library with
 * per-function target attributes (bvh8_avx2.c, bvh8_avx512.c); nothing outside them
 * runs their instructions, so a CPU without them never meets one. (Zig's runtime has no
 * __builtin_cpu_supports; <cpuid.h> works on every x86-64 target.)
 */
#include "isa.h"

#include <stdatomic.h>

#if CG_HAVE_X86_VARIANTS
#include <cpuid.h>

/* XCR0, the register state the operating system saves (so may be used). */
static uint64_t saved_state(void) {
    uint32_t low, high;
    __asm__ volatile("xgetbv" : "=a"(low), "=d"(high) : "c"(0));
    return (uint64_t)high << 32 | low;
}

static int32_t detect(void) {
    unsigned a, b, c, d;
    int32_t features = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return 0;
    if (d & (1u << 26)) features |= CG_CPU_SSE2;
    if (c & (1u << 23)) features |= CG_CPU_POPCNT;
    int osxsave = (c >> 27) & 1, avx = (c >> 28) & 1;
    uint64_t state = osxsave ? saved_state() : 0;
    int ymm = (state & 0x6) == 0x6;     /* XMM and YMM */
    int zmm = (state & 0xE6) == 0xE6;   /* and opmask, ZMM_Hi256, Hi16_ZMM */
    if (avx && ymm) features |= CG_CPU_AVX;
    if (__get_cpuid_count(7, 0, &a, &b, &c, &d)) {
        if ((features & CG_CPU_AVX) && (b & (1u << 5))) features |= CG_CPU_AVX2;
        if (b & (1u << 8)) features |= CG_CPU_BMI2;
        if ((features & CG_CPU_AVX) && zmm && (b & (1u << 16))) {
            features |= CG_CPU_AVX512F;
            if (b & (1u << 31)) features |= CG_CPU_AVX512VL;
            if (b & (1u << 30)) features |= CG_CPU_AVX512BW;
            if (b & (1u << 17)) features |= CG_CPU_AVX512DQ;
        }
    }
    return features;
}
#else
static int32_t detect(void) { return 0; }
#endif

/* Features each ISA needs. */
#define NEEDS_AVX2 (CG_CPU_AVX | CG_CPU_AVX2 | CG_CPU_BMI2 | CG_CPU_POPCNT)
#define NEEDS_AVX512 (NEEDS_AVX2 | CG_CPU_AVX512F | CG_CPU_AVX512VL | CG_CPU_AVX512BW | CG_CPU_AVX512DQ)

static _Atomic int32_t features_seen = -1, isa_in_use = -1;

int32_t cg_cpu_features(void) {
    int32_t features = atomic_load_explicit(&features_seen, memory_order_relaxed);
    if (features < 0) {
        features = detect();
        atomic_store_explicit(&features_seen, features, memory_order_relaxed);
    }
    return features;
}

int32_t cg_isa_supported(int32_t isa) {
    int32_t features = cg_cpu_features();
    switch (isa) {
    case CG_ISA_BASELINE: return 1;
    case CG_ISA_AVX2: return CG_HAVE_X86_VARIANTS && (features & NEEDS_AVX2) == NEEDS_AVX2;
    case CG_ISA_AVX512: return CG_HAVE_X86_VARIANTS && (features & NEEDS_AVX512) == NEEDS_AVX512;
    default: return 0;
    }
}

/* The default: AVX2 wherever it runs. The AVX-512 build of the same traversal measured
 * no faster on an AMD EPYC (Zen 5) with AVX-512 (bench/README.md), so it runs only when
 * asked for (CG_GEOMETRY_ISA=avx512, for tests and benchmarks). */
static int32_t default_isa(void) {
    return cg_isa_supported(CG_ISA_AVX2) ? CG_ISA_AVX2 : CG_ISA_BASELINE;
}

int32_t cg_isa_current(void) {
    int32_t isa = atomic_load_explicit(&isa_in_use, memory_order_relaxed);
    if (isa < 0) {
        isa = default_isa();
        atomic_store_explicit(&isa_in_use, isa, memory_order_relaxed);
    }
    return isa;
}

int32_t cg_isa_select(int32_t isa) {
    if (isa < CG_ISA_BASELINE || isa > CG_ISA_AVX512) return CG_ERR_SIZE;
    if (!cg_isa_supported(isa)) return CG_ERR_ISA;
    atomic_store_explicit(&isa_in_use, isa, memory_order_relaxed);
    return CG_OK;
}

int32_t cg_isa_active(void) { return cg_isa_current(); }
