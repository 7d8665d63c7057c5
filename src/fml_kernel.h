/* SPDX-License-Identifier: MIT */
/* One step of the ML cost pass with the Hessian (src/fml.c's cost) for TVG__LANES pairs, written
   once for any lane count and included by fml.c once per instruction set: the baseline (SSE2 on
   x86-64: two lanes) and, where the compiler can target it, AVX2 (four lanes, chosen at run
   time). The pass gives lane j of its accumulators the pairs a with a % 4 == j whatever the
   width (two lanes: two sets of accumulators, one for a % 4 in {0, 1}, one for {2, 3}), and adds
   the four lanes in the order of j at the end, so that every instance forms the same sums in the
   same order. The includer defines tvg__vec, TVG__VDUP, TVG__LT, TVG__SELECT, TVG__LANE for its
   lanes, KFN(name) for the names of this instance, the accumulators' layout FML_ACC_*, FML_GROUP
   and FML_LOAD(p, x1, y1, x2, y2): the lanes' pairs from TVG__LANES pairs (x1, y1, x2, y2) at p
   (with four lanes the four pairs of one step). No FMA. */

/* Adds the terms of the pairs (x1, y1) -> (x2, y2) of the lanes to acc: J, g9, the upper
   triangles of D1, D2 and of sum z y^T (see cost). Pairs at both epipoles (g = 0) add zeros. */
TVG__INLINE void KFN(cost_step)(tvg__vec x1, tvg__vec y1, tvg__vec x2, tvg__vec y2,
                                const double t[9], tvg__vec acc[FML_ACC_N])
{
    const tvg__vec zero = TVG__VDUP(0.0), one = TVG__VDUP(1.0);
    const tvg__vec a0 = t[0] * x1 + t[1] * y1 + t[2], a1 = t[3] * x1 + t[4] * y1 + t[5];
    const tvg__vec a2 = t[6] * x1 + t[7] * y1 + t[8];
    const tvg__vec b0 = t[0] * x2 + t[3] * y2 + t[6], b1 = t[1] * x2 + t[4] * y2 + t[7];
    const tvg__vec e = x2 * a0 + y2 * a1 + a2, g = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
    const tvg__mask valid = TVG__LT(zero, g);
    const tvg__vec ig = TVG__SELECT(valid, one / g), k = TVG__SELECT(valid, e * ig);
    const tvg__vec k2 = k * k, kk = k + k;
    const tvg__vec xi[8] = {x2 * x1, x2 * y1, x2, y2 * x1, y2 * y1, y2, x1, y1};
    const tvg__vec w[8] = {
        x2 * b0 + a0 * x1, x2 * b1 + a0 * y1, a0, y2 * b0 + a1 * x1, y2 * b1 + a1 * y1, a1, b0, b1};
    tvg__vec y[9], z[9];
    int i, j, h;
    acc[FML_ACC_J] += e * k;
    for (i = 0; i < 8; i++) {
        acc[FML_ACC_G + i] += k * (xi[i] - k * w[i]);
        y[i] = xi[i] - kk * w[i];
        z[i] = y[i] * ig;
    }
    acc[FML_ACC_G + 8] += k;
    y[8] = one;
    z[8] = ig;
    acc[FML_ACC_D1] += k2 * x1 * x1, acc[FML_ACC_D1 + 1] += k2 * x1 * y1;
    acc[FML_ACC_D1 + 2] += k2 * x1, acc[FML_ACC_D1 + 3] += k2 * y1 * y1;
    acc[FML_ACC_D1 + 4] += k2 * y1, acc[FML_ACC_D1 + 5] += k2;
    acc[FML_ACC_D2] += k2 * x2 * x2, acc[FML_ACC_D2 + 1] += k2 * x2 * y2;
    acc[FML_ACC_D2 + 2] += k2 * x2, acc[FML_ACC_D2 + 3] += k2 * y2 * y2;
    acc[FML_ACC_D2 + 4] += k2 * y2;
    h = FML_ACC_H;
    /* unrolled: the loops' index arithmetic cost as much as the products */
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC unroll 9
#endif
    for (i = 0; i < 9; i++)
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC unroll 9
#endif
        for (j = i; j < 9; j++)
            acc[h++] += z[i] * y[j];
}

/* The pass over the first n - n % FML_GROUP pairs of q (FML_GROUP / TVG__LANES sets of
   accumulators, set s holding the pairs a % FML_GROUP = s TVG__LANES + lane); sums gets each
   accumulator's FML_GROUP lanes added in order. Returns the pairs summed. */
static size_t KFN(cost_lanes)(const double *q, size_t n, const double t[9], double sums[FML_ACC_N])
{
    tvg__vec acc[FML_GROUP / TVG__LANES][FML_ACC_N];
    size_t a;
    int i, s, l;
    for (s = 0; s < FML_GROUP / TVG__LANES; s++)
        for (i = 0; i < FML_ACC_N; i++)
            acc[s][i] = TVG__VDUP(0.0);
    for (a = 0; a + FML_GROUP <= n; a += FML_GROUP)
        for (s = 0; s < FML_GROUP / TVG__LANES; s++) {
            const double *p = q + 4 * (a + (size_t)(s * TVG__LANES));
            tvg__vec x1, y1, x2, y2;
            FML_LOAD(p, x1, y1, x2, y2);
            KFN(cost_step)(x1, y1, x2, y2, t, acc[s]);
        }
    for (i = 0; i < FML_ACC_N; i++) {
        double v = TVG__LANE(acc[0][i], 0);
        for (l = 1; l < FML_GROUP; l++)
            v += TVG__LANE(acc[l / TVG__LANES][i], l % TVG__LANES);
        sums[i] = v;
    }
    return a;
}
