/* SPDX-License-Identifier: MIT */
/* AVX2 variants of the kernels: whether they are built (GCC or Clang on x86, unless compiled with
   -DTVG_NO_AVX2 or -DTVG_NO_VECTOR, simd.h) and whether this processor runs them. The one test for every file that has such
   a variant; each variant is compiled between #include "avx2_begin.h" and #include "avx2_end.h"
   (a target pragma) or carries __attribute__((target("avx2"))), and is called only where
   tvg__avx2_runs().

   AVX2 code that calls or jumps to code compiled without AVX (an SSE2 tail, a plain helper)
   clears the upper halves of the vector registers first (_mm256_zeroupper; TVG__LEAVE_AVX in
   the kernel headers): GCC 12 inserts no vzeroupper before calls within a file, and the SSE
   instructions that follow 256-bit ones with dirty upper halves are slow (on aloe's robust F
   three such tails cost 5 % of the run). tests/check_avx_transitions.py finds any that remain. */
#ifndef TVG_AVX2_H
#define TVG_AVX2_H

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) &&     \
    !defined(TVG_NO_AVX2) && !defined(TVG_NO_VECTOR)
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

#if TVG__AVX2_BUILD
#  include <stdint.h>
/* The flag bytes (0 or 1) of four lanes from the 4 bits of a comparison's movemask, as one
   little-endian word (x86): lane k's flag in byte k. */
static inline uint32_t tvg__spread4(int bits)
{
    static const uint32_t spread[16] = {0x00000000, 0x00000001, 0x00000100, 0x00000101,
                                        0x00010000, 0x00010001, 0x00010100, 0x00010101,
                                        0x01000000, 0x01000001, 0x01000100, 0x01000101,
                                        0x01010000, 0x01010001, 0x01010100, 0x01010101};
    return spread[bits];
}
#endif

#endif /* TVG_AVX2_H */
