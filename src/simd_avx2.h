/* SPDX-License-Identifier: MIT */
/* Four lanes of double with AVX2 for the kernels (correction, FNS, homography scoring): the names of
   simd.h redefined for 256-bit vectors. Included by src/avx2_begin.h only, inside a region compiled for
   AVX2 and only where TVG__AVX2_BUILD (src/avx2.h). Never FMA: see correction_kernel.h. */
#ifndef TVG_SIMD_AVX2_H
#  define TVG_SIMD_AVX2_H

#  include <immintrin.h>

typedef double tvg__vec4 __attribute__((vector_size(32)));
typedef long long tvg__mask4 __attribute__((vector_size(32)));

#endif /* TVG_SIMD_AVX2_H */

#undef tvg__vec
#undef tvg__mask
#undef TVG__LANES
#undef TVG__VDUP
#undef TVG__LANE
#undef TVG__MASK_SET
#undef TVG__NOT
#undef TVG__SELECT
#undef TVG__NOT_GT
#undef TVG__LT
#undef TVG__EQ
#undef TVG__BLEND
#undef TVG__MASK_ALL
#undef TVG__MASK_ANY
#undef TVG__GATHER
#define tvg__vec tvg__vec4
#define tvg__mask tvg__mask4
#define TVG__LANES 4
#define TVG__VDUP(a) ((tvg__vec4){(a), (a), (a), (a)})
#define TVG__LANE(v, i) ((v)[i])
#define TVG__MASK_SET(m, i) ((m)[i] = -1)
#define TVG__NOT(m) (~(m))
#define TVG__SELECT(m, a) ((tvg__vec4)_mm256_and_pd((__m256d)(m), (a)))
#define TVG__NOT_GT(a, b) ((tvg__mask4)_mm256_cmp_pd((__m256d)(a), (__m256d)(b), _CMP_NGT_UQ))
#define TVG__LT(a, b) ((tvg__mask4)_mm256_cmp_pd((a), (b), _CMP_LT_OQ))
#define TVG__EQ(a, b) ((tvg__mask4)_mm256_cmp_pd((a), (b), _CMP_EQ_OQ))
#define TVG__BLEND(m, a, b) ((tvg__vec4)_mm256_blendv_pd((b), (a), (__m256d)(m)))
#define TVG__MASK_ALL(m) (_mm256_movemask_pd((__m256d)(m)) == 15)
#define TVG__MASK_ANY(m) (_mm256_movemask_pd((__m256d)(m)) != 0)
#define TVG__GATHER(p, a, k)                                                                       \
  ((tvg__vec4){(p)[2 * (a)[0] + (k)], (p)[2 * (a)[1] + (k)], (p)[2 * (a)[2] + (k)],                \
               (p)[2 * (a)[3] + (k)]})
#undef TVG__LEAVE_AVX
#define TVG__LEAVE_AVX() _mm256_zeroupper()
