/* SPDX-License-Identifier: MIT */
/* AVX2 variants of the kernels: whether they are built (GCC or Clang on x86, unless compiled with
   -DTVG_NO_AVX2) and whether this processor runs them. The one test for every file that has such
   a variant; each variant is compiled between #include "avx2_begin.h" and #include "avx2_end.h"
   (a target pragma) or carries __attribute__((target("avx2"))), and is called only where
   tvg__avx2_runs(). */
#ifndef TVG_AVX2_H
#define TVG_AVX2_H

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) &&     \
    !defined(TVG_NO_AVX2)
#  define TVG__AVX2_BUILD 1
#else
#  define TVG__AVX2_BUILD 0
#endif

static inline int tvg__avx2_runs(void)
{
#if TVG__AVX2_BUILD
    return __builtin_cpu_supports("avx2") != 0;
#else
    return 0;
#endif
}

#endif /* TVG_AVX2_H */
