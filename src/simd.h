/* SPDX-License-Identifier: MIT */
/* Two points at a time for the FNS inner loop and the optimal correction: GCC/Clang vector
   extensions (SSE2 on x86-64, NEON on AArch64, generic code elsewhere), one lane of plain double
   on other compilers, or where compiled with -DTVG_NO_VECTOR (which also implies TVG_NO_AVX2, see
   avx2.h): make onelane-check builds the library so, to test that path under GCC too. Arithmetic
   operators work on both; the macros cover what differs. */
#ifndef TVG_SIMD_H
#define TVG_SIMD_H

#include <math.h>

#if (defined(__GNUC__) || defined(__clang__)) && !defined(TVG_NO_VECTOR)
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
/* The vector of p[2 a[i] + k] over the lanes i (points' x for k = 0, y for 1). */
#  define TVG__GATHER(p, a, k) tvg__vset((p)[2 * (a)[0] + (k)], (p)[2 * (a)[1] + (k)])
#  define TVG__LANE(v, i) ((v)[i])
#  define TVG__ANY(m) (((m)[0] | (m)[1]) != 0)
#  define TVG__ALL(m) (((m)[0] & (m)[1]) != 0)
#  define TVG__NOT(m) (~(m))
#  define TVG__MASK_SET(m, i) ((m)[i] = -1)
/* a where the mask m is set, else +0. */
#  define TVG__SELECT(m, a) ((tvg__vec)((tvg__mask)(a) & (m)))
static inline tvg__vec tvg__vabs(tvg__vec x)
{
    const tvg__mask sign = {(long long)0x7fffffffffffffffULL, (long long)0x7fffffffffffffffULL};
    return (tvg__vec)((tvg__mask)x & sign);
}
/* Lane masks of comparisons, for code that combines them with & and |. GCC (12) treats the result
   of a vector comparison as a vector of booleans and, without SSE4.1's blend, converts it to
   the integer mask and applies it lane by lane in general-purpose registers; the SSE2 compare
   instructions give the mask directly. */
#  if defined(__SSE2__)
#    include <emmintrin.h>
/* Lanes where a > b fails (NaN included). */
#    define TVG__NOT_GT(a, b) ((tvg__mask)_mm_cmpngt_pd((a), (b)))
#    define TVG__LT(a, b) ((tvg__mask)_mm_cmplt_pd((a), (b)))
#    define TVG__LE(a, b) ((tvg__mask)_mm_cmple_pd((a), (b)))
#    define TVG__EQ(a, b) ((tvg__mask)_mm_cmpeq_pd((a), (b)))
#    define TVG__MASK_ALL(m) (_mm_movemask_pd((__m128d)(m)) == 3)
#    define TVG__MASK_ANY(m) (_mm_movemask_pd((__m128d)(m)) != 0)
/* a where the mask m is set, else b. */
#    define TVG__BLEND(m, a, b)                                                                    \
      ((tvg__vec)_mm_or_pd(_mm_and_pd((__m128d)(m), (a)), _mm_andnot_pd((__m128d)(m), (b))))
#  else
#    define TVG__NOT_GT(a, b) (((a) > (b)) == 0)
#    define TVG__LT(a, b) ((tvg__mask)((a) < (b)))
#    define TVG__LE(a, b) ((tvg__mask)((a) <= (b)))
#    define TVG__EQ(a, b) ((tvg__mask)((a) == (b)))
#    define TVG__MASK_ALL(m) TVG__ALL(m)
#    define TVG__MASK_ANY(m) TVG__ANY(m)
#    define TVG__BLEND(m, a, b) ((tvg__vec)(((tvg__mask)(a) & (m)) | ((tvg__mask)(b) & ~(m))))
#  endif
#else
#  define TVG__INLINE static inline
#  define TVG__LANES 1
typedef double tvg__vec;
typedef int tvg__mask;
static inline double tvg__vset(double a, double b)
{
    (void)b; /* the second lane's value, which one lane has no room for */
    return a;
}
#  define TVG__VDUP(a) (a)
#  define TVG__GATHER(p, a, k) ((p)[2 * (a)[0] + (k)])
#  define TVG__LANE(v, i) (*((void)(i), &(v))) /* an lvalue that uses i */
#  define TVG__ANY(m) ((m) != 0)
#  define TVG__ALL(m) ((m) != 0)
#  define TVG__NOT(m) (!(m))
#  define TVG__MASK_SET(m, i) ((m) = 1)
#  define TVG__NOT_GT(a, b) (!((a) > (b)))
#  define tvg__vabs(x) fabs(x)
#  define TVG__SELECT(m, a) ((m) ? (a) : 0.0)
#  define TVG__LT(a, b) ((a) < (b))
#  define TVG__LE(a, b) ((a) <= (b))
#  define TVG__EQ(a, b) ((a) == (b))
#  define TVG__MASK_ALL(m) ((m) != 0)
#  define TVG__MASK_ANY(m) ((m) != 0)
#  define TVG__BLEND(m, a, b) ((m) ? (a) : (b))
#endif

/* Where vector code calls a function compiled without AVX: nothing for these lanes (src/simd_avx2.h
   clears the upper halves of the registers there, see src/avx2.h). */
#define TVG__LEAVE_AVX() ((void)0)

#endif /* TVG_SIMD_H */
