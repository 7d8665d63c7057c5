/* SPDX-License-Identifier: MIT */
/* Multi-constraint FNS (paper 000 ref. 14; SPEC.md section 1) in 3x3 form.
   With z = (x, y, 1), w = (x', y', 1) (normalised) and A = [w]x, the constraint vectors are
   xi_k = a_k (x) z (a_k the rows of A) and V0^(kl) = a_k a_l^T (x) P + [e_k]x P [e_l]x^T (x) z z^T,
   P = diag(1, 1, 0). So per point
     V_a = [(h, V0^(kl) h)] = sum_m (w x H e_m)(w x H e_m)^T + [Hz]x^T P [Hz]x,
     M_a = (A^T W A) (x) z z^T,   L_a = (A^T v)(A^T v)^T (x) P + [v]x P [v]x^T (x) z z^T,
   with W the rank-2 pseudo-inverse of V_a, residuals e = (xi_k, h) = w x Hz and v = W e. Only 3x3
   products are formed per point and the Kronecker factors are expanded once at the end. */
#include <math.h>
#include <string.h>

#include "tvg_internal.h"

/* Index of the pair (i, j), i <= j, of a symmetric 3x3 matrix. */
static const int PAIR[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* Adds s [y]x^T P [y]x (packed symmetric): the Gram matrix of the first two rows of [y]x. */
static void add_cross_gram(const double y[3], double s, double V[6])
{
    V[0] += s * y[2] * y[2];
    V[2] -= s * y[0] * y[2];
    V[3] += s * y[2] * y[2];
    V[4] -= s * y[1] * y[2];
    V[5] += s * (y[0] * y[0] + y[1] * y[1]);
}

static void add_outer_sym(const double g[3], double V[6])
{
    V[0] += g[0] * g[0];
    V[1] += g[0] * g[1];
    V[2] += g[0] * g[2];
    V[3] += g[1] * g[1];
    V[4] += g[1] * g[2];
    V[5] += g[2] * g[2];
}

/* S = [w]x^T W [w]x for w = (u, v, 1) and the packed symmetric W, written out: S_ij = c_i^T W c_j
   with c_0 = (0, 1, -v), c_1 = (-1, 0, u), c_2 = (v, -u, 0). */
static void skew_congruence(const double W[6], double u, double v, double S[6])
{
    const double w00 = W[0], w01 = W[1], w02 = W[2], w11 = W[3], w12 = W[4], w22 = W[5];
    const double uv = u * v;
    S[0] = w11 - 2 * v * w12 + v * v * w22;
    S[1] = -w01 + u * w12 + v * w02 - uv * w22;
    S[2] = v * w01 - u * w11 - v * v * w02 + uv * w12;
    S[3] = w00 - 2 * u * w02 + u * u * w22;
    S[4] = -v * w00 + u * w01 + uv * w02 - u * u * w12;
    S[5] = v * v * w00 - 2 * uv * w01 + u * u * w11;
}

void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson)
{
    double acc[6][6], accr[6], sum_d2 = 0;
    const double s = 1.0 / f0;
    size_t a;
    int p, q, i, j, r, t;
    memset(acc, 0, sizeof acc);
    memset(accr, 0, sizeof accr);
    for (a = 0; a < n; a++) {
        const double x = p1[2 * a] * s, y = p1[2 * a + 1] * s;
        const double u = p2[2 * a] * s, v = p2[2 * a + 1] * s;
        const double zz[6] = {x * x, x * y, x, y * y, y, 1};
        const double hz[3] = {hn[0] * x + hn[1] * y + hn[2], hn[3] * x + hn[4] * y + hn[5],
                              hn[6] * x + hn[7] * y + hn[8]};
        /* e = w x Hz; g_m = w x (column m of H), m = 0, 1 */
        const double e[3] = {v * hz[2] - hz[1], hz[0] - u * hz[2], u * hz[1] - v * hz[0]};
        const double g0[3] = {v * hn[6] - hn[3], hn[0] - u * hn[6], u * hn[3] - v * hn[0]};
        const double g1[3] = {v * hn[7] - hn[4], hn[1] - u * hn[7], u * hn[4] - v * hn[1]};
        double V[6] = {0}, W[6], vw[3], S[6];
        add_outer_sym(g0, V);
        add_outer_sym(g1, V);
        add_cross_gram(hz, 1, V);
        tvg__sym3_pinv2(V, W); /* rank < 2 only for a degenerate H: the point then weighs 0 */
        vw[0] = W[0] * e[0] + W[1] * e[1] + W[2] * e[2];
        vw[1] = W[1] * e[0] + W[3] * e[1] + W[4] * e[2];
        vw[2] = W[2] * e[0] + W[4] * e[1] + W[5] * e[2];
        sum_d2 += e[0] * vw[0] + e[1] * vw[1] + e[2] * vw[2];
        skew_congruence(W, u, v, S);
        if (want_l) {
            const double rv[3] = {vw[1] - vw[2] * v, vw[2] * u - vw[0], vw[0] * v - vw[1] * u};
            add_cross_gram(vw, -1, S);
            add_outer_sym(rv, accr); /* rv = A^T v = v x w */
        }
        for (p = 0; p < 6; p++) {
            const double sp = S[p];
            for (q = 0; q < 5; q++)
                acc[p][q] += sp * zz[q];
            acc[p][5] += sp;
        }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (r = 0; r < 3; r++)
                for (t = 0; t < 3; t++) {
                    double xv = acc[PAIR[i][j]][PAIR[r][t]];
                    if (want_l && r == t && r < 2)
                        xv -= accr[PAIR[i][j]];
                    X[9 * (3 * i + r) + 3 * j + t] = xv;
                }
    if (sampson)
        *sampson = sum_d2;
}

int tvg__fns(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
             double hn[9], int *iterations)
{
    double X[81], h[9], d2, dot;
    int it, i, st;
    for (it = 1; it <= max_iter; it++) {
        tvg__fns_accumulate(p1, p2, n, f0, hn, 1, X, NULL);
        st = tvg__sym9_smallest(X, NULL, h);
        if (st != TVG_OK)
            return st;
        dot = 0;
        for (i = 0; i < 9; i++)
            dot += h[i] * hn[i];
        d2 = 0;
        for (i = 0; i < 9; i++) {
            const double hi = dot < 0 ? -h[i] : h[i];
            d2 += (hi - hn[i]) * (hi - hn[i]);
            hn[i] = hi;
        }
        *iterations = it;
        if (tol >= 0 && sqrt(d2) < tol)
            return TVG_OK;
    }
    return tol < 0 ? TVG_OK : TVG_ENOCONVERGE;
}
