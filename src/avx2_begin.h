/* SPDX-License-Identifier: MIT */
/* Opens a region compiled for AVX2 (only where TVG__AVX2_BUILD, src/avx2.h): the target pragma,
   then the names of src/simd.h for four lanes (src/simd_avx2.h). src/avx2_end.h closes it. No
   include guard: included once per region. */
#if defined(__clang__)
#  pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#  pragma GCC push_options
#  pragma GCC target("avx2")
#endif
#include "simd_avx2.h"
