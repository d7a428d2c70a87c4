/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * pair_lanes.h: the scalar arithmetic that both 256-bit kernels (bvh8_kernel.h for
 * single rays, packet_kernel.h for packets) run in four float64 lanes, operation for
 * operation as sphere_pair.h and slab.h run it on one value, so every lane rounds as the
 * scalar code does: the error-free transforms, cg_offset_and_c, the roots of
 * cg_pair_roots_offset, the cull of cg_may_hit, and slab.h's outward rounding. Included by
 * those headers inside their `#pragma clang attribute`, so each variant's file compiles
 * these for its own target.
 */
#ifndef CG_PAIR_LANES_H
#define CG_PAIR_LANES_H

#define LANES_INLINE inline __attribute__((always_inline))

/* cg_two_sum (sphere_pair.h): a + b rounded, and its rounding error in *error. */
static LANES_INLINE __m256d two_sum4(__m256d a, __m256d b, __m256d *error) {
    __m256d total = _mm256_add_pd(a, b);
    __m256d b_virtual = _mm256_sub_pd(total, a);
    *error = _mm256_add_pd(_mm256_sub_pd(a, _mm256_sub_pd(total, b_virtual)),
                           _mm256_sub_pd(b, b_virtual));
    return total;
}

/* cg_two_square (sphere_pair.h): a a rounded, and its rounding error in *error. */
static LANES_INLINE __m256d two_square4(__m256d a, __m256d *error) {
    __m256d product = _mm256_mul_pd(a, a);
    __m256d scaled = _mm256_mul_pd(_mm256_set1_pd(CG_SPLITTER), a);
    __m256d high = _mm256_sub_pd(scaled, _mm256_sub_pd(scaled, a));
    __m256d low = _mm256_sub_pd(a, high);
    __m256d twice_high = _mm256_mul_pd(_mm256_set1_pd(2.0), high);
    *error = _mm256_add_pd(_mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(high, high), product),
                                         _mm256_mul_pd(twice_high, low)),
                           _mm256_mul_pd(low, low));
    return product;
}

/* cg_offset_and_c (sphere_pair.h): f = o - C rounded into f[], and the returned
 * c = |o - C|^2 - r^2 with its error terms, for origins o, centres C and radii r. */
static LANES_INLINE __m256d offset_and_c4(const __m256d *o, const __m256d *center, __m256d r,
                                          __m256d *f) {
    const __m256d sign = _mm256_set1_pd(-0.0);
    __m256d squares[3], errors[3];
    for (int axis = 0; axis < 3; ++axis) {
        __m256d h_low, error;
        __m256d h = two_sum4(o[axis], _mm256_xor_pd(center[axis], sign), &h_low);
        squares[axis] = two_square4(h, &error);
        f[axis] = h;
        __m256d twice_h = _mm256_mul_pd(_mm256_set1_pd(2.0), h);
        errors[axis] = _mm256_add_pd(error, _mm256_mul_pd(_mm256_add_pd(twice_h, h_low), h_low));
    }
    __m256d r_error, error_0, error_1, error_2;
    __m256d r_square = two_square4(r, &r_error);
    __m256d total = two_sum4(squares[0], squares[1], &error_0);
    total = two_sum4(total, squares[2], &error_1);
    total = two_sum4(total, _mm256_xor_pd(r_square, sign), &error_2);
    __m256d corrections = _mm256_add_pd(
        _mm256_add_pd(_mm256_add_pd(error_0, error_1), _mm256_sub_pd(error_2, r_error)),
        _mm256_add_pd(_mm256_add_pd(errors[0], errors[1]), errors[2]));
    return _mm256_add_pd(total, corrections);
}

/* cg_pair_roots_offset (sphere_pair.h) on the offsets f, c, directions d, |d|^2 a and
 * radii r: returns delta, and writes t_q = q / a and t_c (c / q, or t_q where q is 0),
 * the two roots before cg_np_min2 / cg_np_max2 order them. */
static LANES_INLINE __m256d roots4(const __m256d *f, __m256d c, const __m256d *d, __m256d a,
                                   __m256d r, __m256d *t_q_out, __m256d *t_c_out) {
    const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
    __m256d b = _mm256_xor_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f[0], d[0]), _mm256_mul_pd(f[1], d[1])),
                      _mm256_mul_pd(f[2], d[2])),
        sign);
    __m256d ratio = _mm256_div_pd(b, a);
    __m256d px = _mm256_add_pd(f[0], _mm256_mul_pd(ratio, d[0]));
    __m256d py = _mm256_add_pd(f[1], _mm256_mul_pd(ratio, d[1]));
    __m256d pz = _mm256_add_pd(f[2], _mm256_mul_pd(ratio, d[2]));
    __m256d delta = _mm256_sub_pd(
        _mm256_mul_pd(r, r),
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(px, px), _mm256_mul_pd(py, py)),
                      _mm256_mul_pd(pz, pz)));
    __m256d scaled = _mm256_mul_pd(a, delta); /* cg_np_maximum(scaled, 0): NaN stays */
    scaled = _mm256_blendv_pd(zero, scaled, _mm256_cmp_pd(scaled, zero, _CMP_NLT_UQ));
    __m256d root = _mm256_sqrt_pd(scaled);
    __m256d q = _mm256_add_pd(b, _mm256_or_pd(_mm256_andnot_pd(sign, root), _mm256_and_pd(sign, b)));
    __m256d t_q = _mm256_div_pd(q, a);
    *t_q_out = t_q;
    *t_c_out = _mm256_blendv_pd(t_q, _mm256_div_pd(c, q), _mm256_cmp_pd(q, zero, _CMP_NEQ_UQ));
    return delta;
}

/* slab.h's float_at_or_above and float_at_or_below in four lanes, before the float32
 * conversion: x moved away by one float32 step of |x| and by 1e-38, clamped to the float
 * range (a NaN lane gives the clamp's bound, as fmax and fmin do). */
static LANES_INLINE __m256d at_or_above4(__m256d x) {
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    const __m256d step = _mm256_set1_pd(1.1920928955078125e-07), tiny = _mm256_set1_pd(1e-38);
    x = _mm256_add_pd(_mm256_add_pd(x, _mm256_mul_pd(_mm256_and_pd(x, magnitude), step)), tiny);
    return _mm256_max_pd(x, _mm256_set1_pd(-FLT_MAX));
}

static LANES_INLINE __m256d at_or_below4(__m256d x) {
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    const __m256d step = _mm256_set1_pd(1.1920928955078125e-07), tiny = _mm256_set1_pd(1e-38);
    x = _mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(_mm256_and_pd(x, magnitude), step)), tiny);
    return _mm256_min_pd(x, _mm256_set1_pd(FLT_MAX));
}

/* cg_may_hit's cull (sphere_pair.h) in four lanes, spheres (x, y, z, r) or rays (o, d,
 * |d|^2 a) in the lanes: f = o - C, the bound ((f.f) - r^2) - 1e-10 ((f.f) + r^2) and
 * b = f.d in the scalar order; the mask of the lanes kept, all but those where b^2 < a
 * bound with a finite bound. */
static LANES_INLINE unsigned may_hit4(__m256d x, __m256d y, __m256d z, __m256d r,
                                      const __m256d *o, const __m256d *d, __m256d a) {
    __m256d f0 = _mm256_sub_pd(o[0], x), f1 = _mm256_sub_pd(o[1], y), f2 = _mm256_sub_pd(o[2], z);
    __m256d ff = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f0, f0), _mm256_mul_pd(f1, f1)),
                               _mm256_mul_pd(f2, f2));
    __m256d rr = _mm256_mul_pd(r, r);
    __m256d bound = _mm256_sub_pd(_mm256_sub_pd(ff, rr),
                                  _mm256_mul_pd(_mm256_set1_pd(1e-10), _mm256_add_pd(ff, rr)));
    __m256d b = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(f0, d[0]), _mm256_mul_pd(f1, d[1])),
                              _mm256_mul_pd(f2, d[2]));
    __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
    __m256d finite = _mm256_cmp_pd(_mm256_and_pd(bound, magnitude), _mm256_set1_pd(INFINITY),
                                   _CMP_LT_OQ);
    __m256d below = _mm256_cmp_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(a, bound), _CMP_LT_OQ);
    return ~(unsigned)_mm256_movemask_pd(_mm256_and_pd(finite, below)) & 0xFu;
}

#endif
