/* SPDX-License-Identifier: MIT */
/* The squared Sampson distance of tvg__sampson_f (src/degensac.c) for two points at a time
   (src/simd.h): the same operations in the same order, so the same values lane by lane. The robust
   F's scoring and the plane-and-parallax search spend most of their time in it. */
#ifndef TVG_SAMPSON_F_H
#define TVG_SAMPSON_F_H

#include <math.h>

#include "avx2.h"
#include "simd.h"

/* (u, v, 1) F (x, y, 1)^T squared over the squared norm of its gradient in (x, y, u, v), for the
   lanes' points (x, y) -> (u, v); +inf where the gradient is zero. */
TVG__INLINE tvg__vec tvg__sampson_f2(const double F[9], tvg__vec x, tvg__vec y, tvg__vec u,
                                     tvg__vec v)
{
    const tvg__vec a0 = F[0] * x + F[1] * y + F[2], a1 = F[3] * x + F[4] * y + F[5];
    const tvg__vec a2 = F[6] * x + F[7] * y + F[8];
    const tvg__vec b0 = F[0] * u + F[3] * v + F[6], b1 = F[1] * u + F[4] * v + F[7];
    const tvg__vec e = u * a0 + v * a1 + a2;
    const tvg__vec den = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    const tvg__mask bad = TVG__NOT_GT(den, TVG__VDUP(0.0));
    return TVG__SELECT(TVG__NOT(bad), e * e / den) + TVG__SELECT(bad, TVG__VDUP(HUGE_VAL));
}

/* The lanes where the squared Sampson distance is below t2, without its division: e^2 < t2 den,
   tvg__sampson_f2's value compared with t2 but for a quotient within rounding of t2 (a zero
   gradient: never below). The same test as tvg__sampson_f4_below, lane by lane. */
TVG__INLINE tvg__mask tvg__sampson_f2_below(const double F[9], tvg__vec x, tvg__vec y, tvg__vec u,
                                            tvg__vec v, double t2)
{
    const tvg__vec a0 = F[0] * x + F[1] * y + F[2], a1 = F[3] * x + F[4] * y + F[5];
    const tvg__vec a2 = F[6] * x + F[7] * y + F[8];
    const tvg__vec b0 = F[0] * u + F[3] * v + F[6], b1 = F[1] * u + F[4] * v + F[7];
    const tvg__vec e = u * a0 + v * a1 + a2;
    const tvg__vec den = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return TVG__LT(e * e, t2 * den);
}

/* Four lanes with AVX2 where the compiler can target it (GCC, Clang on x86): for functions
   compiled for AVX2 and called only where the processor has it (tvg__avx2_runs, src/avx2.h). The
   same operations again, never FMA, so the same values. */
#if TVG__AVX2_BUILD
typedef double tvg__v4d __attribute__((vector_size(32)));
typedef long long tvg__v4m __attribute__((vector_size(32)));

__attribute__((target("avx2"))) static inline tvg__v4d
tvg__sampson_f4(const double F[9], tvg__v4d x, tvg__v4d y, tvg__v4d u, tvg__v4d v)
{
    const tvg__v4d zero = {0, 0, 0, 0}, inf = {HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
    const tvg__v4d a0 = F[0] * x + F[1] * y + F[2], a1 = F[3] * x + F[4] * y + F[5];
    const tvg__v4d a2 = F[6] * x + F[7] * y + F[8];
    const tvg__v4d b0 = F[0] * u + F[3] * v + F[6], b1 = F[1] * u + F[4] * v + F[7];
    const tvg__v4d e = u * a0 + v * a1 + a2;
    const tvg__v4d den = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    const tvg__v4m ok = (tvg__v4m)(den > zero);
    return (tvg__v4d)((tvg__v4m)(e * e / den) & ok) + (tvg__v4d)((tvg__v4m)inf & ~ok);
}
/* The lanes where the squared Sampson distance is below t2, without its division: e^2 < t2 den,
   the comparison of tvg__sampson_f4's value with t2 but for a quotient within rounding of t2
   (a zero gradient: never below). */
__attribute__((target("avx2"))) static inline tvg__v4m
tvg__sampson_f4_below(const double F[9], tvg__v4d x, tvg__v4d y, tvg__v4d u, tvg__v4d v, double t2)
{
    const tvg__v4d a0 = F[0] * x + F[1] * y + F[2], a1 = F[3] * x + F[4] * y + F[5];
    const tvg__v4d a2 = F[6] * x + F[7] * y + F[8];
    const tvg__v4d b0 = F[0] * u + F[3] * v + F[6], b1 = F[1] * u + F[4] * v + F[7];
    const tvg__v4d e = u * a0 + v * a1 + a2;
    const tvg__v4d den = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    return (tvg__v4m)(e * e < t2 * den);
}
#endif

#endif /* TVG_SAMPSON_F_H */
