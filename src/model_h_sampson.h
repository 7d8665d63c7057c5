/* SPDX-License-Identifier: MIT */
/* The Sampson distance of the homography (src/model_h.c), written once for any lane count and
   included by model_h.c once per instruction set: SSE2 (2 lanes) and, where the compiler can
   target it, AVX2 (4 lanes, chosen at run time). The includer defines tvg__vec, tvg__mask,
   TVG__VDUP, TVG__SELECT, TVG__NOT of src/simd.h for its lanes, KNOT_GT(a, b) (the lanes where
   a > b fails, NaN included, as a compare instruction) and KFN(name) for the names of this
   instance. No FMA: every instance rounds the same operations in the same order, so
   that the distances are bit-identical whichever runs. */

/* Squared Sampson distance of x1 -> x2 from h, from the first two rows of x2 x (h x1) and their
   2x4 Jacobian (Hartley-Zisserman 4.2.6): the first-order joint distance, cheap enough for every
   point of every sample; +inf where the Jacobian is rank deficient. */
TVG__INLINE tvg__vec KFN(sampson)(const double h[9], tvg__vec x, tvg__vec y, tvg__vec u, tvg__vec v)
{
    const tvg__vec y0 = h[0] * x + h[1] * y + h[2], y1 = h[3] * x + h[4] * y + h[5];
    const tvg__vec y2 = h[6] * x + h[7] * y + h[8];
    const tvg__vec e0 = v * y2 - y1, e1 = y0 - u * y2;
    const tvg__vec j0 = v * h[6] - h[3], j1 = v * h[7] - h[4], k0 = h[0] - u * h[6],
                   k1 = h[1] - u * h[7];
    const tvg__vec y22 = y2 * y2;
    const tvg__vec p = j0 * j0 + j1 * j1 + y22, q = j0 * k0 + j1 * k1, r = k0 * k0 + k1 * k1 + y22;
    const tvg__vec det = p * r - q * q, num = r * e0 * e0 - 2.0 * q * e0 * e1 + p * e1 * e1;
    const tvg__mask bad = TVG__NOT_GT(det, TVG__VDUP(0.0));
    return TVG__SELECT(TVG__NOT(bad), num / det) + TVG__SELECT(bad, TVG__VDUP(HUGE_VAL));
}
