/* SPDX-License-Identifier: MIT */
/* Two points at a time for the FNS inner loop and the optimal correction: GCC/Clang vector
   extensions (SSE2 on x86-64, NEON on AArch64, generic code elsewhere), one lane of plain double
   on other compilers. Arithmetic operators work on both; the macros cover what differs. */
#ifndef TVG_SIMD_H
#define TVG_SIMD_H

#include <math.h>

#if defined(__GNUC__) || defined(__clang__)
#  define TVG__INLINE static inline __attribute__((always_inline))
#  define TVG__LANES 2
typedef double tvg__vec __attribute__((vector_size(16)));
typedef long long tvg__mask __attribute__((vector_size(16)));
static inline tvg__vec tvg__vset(double a, double b)
{
    const tvg__vec r = {a, b};
    return r;
}
#  define TVG__VDUP(a) tvg__vset((a), (a))
#  define TVG__LANE(v, i) ((v)[i])
#  define TVG__ANY(m) (((m)[0] | (m)[1]) != 0)
#  define TVG__ALL(m) (((m)[0] & (m)[1]) != 0)
#  define TVG__NOT(m) (~(m))
#  define TVG__MASK_SET(m, i) ((m)[i] = -1)
/* Lanes where a > b fails (NaN included). */
#  define TVG__NOT_GT(a, b) (((a) > (b)) == 0)
/* a where the mask m is set, else +0. */
#  define TVG__SELECT(m, a) ((tvg__vec)((tvg__mask)(a) & (m)))
static inline tvg__vec tvg__vabs(tvg__vec x)
{
    const tvg__mask sign = {(long long)0x7fffffffffffffffULL, (long long)0x7fffffffffffffffULL};
    return (tvg__vec)((tvg__mask)x & sign);
}
#else
#  define TVG__INLINE static inline
#  define TVG__LANES 1
typedef double tvg__vec;
typedef int tvg__mask;
#  define tvg__vset(a, b) (a)
#  define TVG__VDUP(a) (a)
#  define TVG__LANE(v, i) (v)
#  define TVG__ANY(m) ((m) != 0)
#  define TVG__ALL(m) ((m) != 0)
#  define TVG__NOT(m) (!(m))
#  define TVG__MASK_SET(m, i) ((m) = 1)
#  define TVG__NOT_GT(a, b) (!((a) > (b)))
#  define tvg__vabs(x) fabs(x)
#  define TVG__SELECT(m, a) ((m) ? (a) : 0.0)
#endif

#endif /* TVG_SIMD_H */
