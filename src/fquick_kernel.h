/* SPDX-License-Identifier: MIT */
/* The quick fit's moment matrix (src/fquick.c's moments) over the points of pick four at a time,
   written once for any lane count and included by fquick.c once per instruction set: the
   baseline (SSE2 on x86-64: two lanes) and, where the compiler can target it, AVX2 (four lanes,
   chosen at run time). Lane j of the accumulators sums the points k with k % 4 == j whatever the
   width (two lanes: two sets of accumulators), and the four lanes are added in the order of j
   at the end, so that every instance forms the same sums in the same order. The includer defines
   tvg__vec, TVG__VDUP, TVG__GATHER, TVG__LANE, TVG__LANES for its lanes, KFN(name) for the names
   of this instance, and FQ_GROUP (4). No FMA. */

/* The upper triangle of A = sum r r^T but for A[80] (row by row, 44 entries) over the first
   m - m % 4 points of pick into sums, r = u2 (x) u1 of the normalised points (r_8 = 1). Returns
   the points summed. */
static size_t KFN(moments_lanes)(const normaliser *q, const double *x1, const double *x2,
                                 const size_t *pick, size_t m, double sums[44])
{
    tvg__vec acc[FQ_GROUP / TVG__LANES][44];
    size_t k;
    int i, j, h, s, l;
    for (s = 0; s < FQ_GROUP / TVG__LANES; s++)
        for (h = 0; h < 44; h++)
            acc[s][h] = TVG__VDUP(0.0);
    for (k = 0; k + FQ_GROUP <= m; k += FQ_GROUP)
        for (s = 0; s < FQ_GROUP / TVG__LANES; s++) {
            const size_t *p = pick + k + (size_t)(s * TVG__LANES);
            const tvg__vec a = (TVG__GATHER(x1, p, 0) - q->c1[0]) * q->s1;
            const tvg__vec b = (TVG__GATHER(x1, p, 1) - q->c1[1]) * q->s1;
            const tvg__vec c = (TVG__GATHER(x2, p, 0) - q->c2[0]) * q->s2;
            const tvg__vec d = (TVG__GATHER(x2, p, 1) - q->c2[1]) * q->s2;
            const tvg__vec v[8] = {c * a, c * b, c, d * a, d * b, d, a, b};
            h = 0;
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC unroll 8
#endif
            for (i = 0; i < 8; i++) {
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC unroll 8
#endif
                for (j = i; j < 8; j++)
                    acc[s][h++] += v[i] * v[j];
                acc[s][h++] += v[i]; /* v[8] = 1 */
            }
        }
    for (h = 0; h < 44; h++) {
        double v = TVG__LANE(acc[0][h], 0);
        for (l = 1; l < FQ_GROUP; l++)
            v += TVG__LANE(acc[l / TVG__LANES][h], l % TVG__LANES);
        sums[h] = v;
    }
    return k;
}
