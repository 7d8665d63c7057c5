/* SPDX-License-Identifier: MIT */
/* The per-point covariance V_a of FNS (src/fns.c), written once for any lane count and included
   by fns.c once per instruction set: SSE2 (2 lanes) and, where the compiler can target it, AVX2
   (4 lanes, chosen at run time). The includer defines tvg__vec and TVG__VDUP for its lanes and
   KFN(name) for the names of this instance. No FMA: every instance rounds the same operations in
   the same order, so that each lane's values are bit-identical whichever runs. */

/* Adds s [y]x^T P [y]x (packed symmetric): the Gram matrix of the first two rows of [y]x. */
TVG__INLINE void KFN(add_cross_gram)(const tvg__vec y[3], double s, tvg__vec V[6])
{
    V[0] += s * y[2] * y[2];
    V[2] -= s * y[0] * y[2];
    V[3] += s * y[2] * y[2];
    V[4] -= s * y[1] * y[2];
    V[5] += s * (y[0] * y[0] + y[1] * y[1]);
}

TVG__INLINE void KFN(add_outer_sym)(const tvg__vec g[3], tvg__vec V[6])
{
    V[0] += g[0] * g[0];
    V[1] += g[0] * g[1];
    V[2] += g[0] * g[2];
    V[3] += g[1] * g[1];
    V[4] += g[1] * g[2];
    V[5] += g[2] * g[2];
}

/* For points (x, y) -> (u, v) (normalised): Hz, the residual e = w x Hz and V_a (packed
   symmetric). */
TVG__INLINE void KFN(covariance)(tvg__vec x, tvg__vec y, tvg__vec u, tvg__vec v, const double hn[9],
                                 tvg__vec hz[3], tvg__vec e[3], tvg__vec V[6])
{
    tvg__vec g0[3], g1[3];
    int i;
    hz[0] = hn[0] * x + hn[1] * y + hn[2];
    hz[1] = hn[3] * x + hn[4] * y + hn[5];
    hz[2] = hn[6] * x + hn[7] * y + hn[8];
    /* e = w x Hz; g_m = w x (column m of H), m = 0, 1 */
    e[0] = v * hz[2] - hz[1];
    e[1] = hz[0] - u * hz[2];
    e[2] = u * hz[1] - v * hz[0];
    g0[0] = v * hn[6] - hn[3];
    g0[1] = hn[0] - u * hn[6];
    g0[2] = u * hn[3] - v * hn[0];
    g1[0] = v * hn[7] - hn[4];
    g1[1] = hn[1] - u * hn[7];
    g1[2] = u * hn[4] - v * hn[1];
    for (i = 0; i < 6; i++)
        V[i] = TVG__VDUP(0.0);
    KFN(add_outer_sym)(g0, V);
    KFN(add_outer_sym)(g1, V);
    KFN(add_cross_gram)(hz, 1, V);
}
