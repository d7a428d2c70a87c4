/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * isa.h: which instruction set the kernels run on (chosen once from CPUID, or forced by
 * cg_isa_select), for the C files that pick a variant (the public side is in
 * cg_geometry.h).
 */
#ifndef CG_ISA_H
#define CG_ISA_H

#include <stdint.h>

#include "cg_geometry.h"

/* Whether this library holds the x86-64 AVX2 / AVX-512 variants (x86-64 builds only). */
#if defined(__x86_64__) || defined(_M_X64)
#define CG_HAVE_X86_VARIANTS 1
#else
#define CG_HAVE_X86_VARIANTS 0
#endif

/* The ISA the kernels run on now (CG_ISA_*): AVX2 where the CPU has it, else the
 * baseline, until cg_isa_select forces another. */
int32_t cg_isa_current(void);

#endif
