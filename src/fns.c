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

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Index of the pair (i, j), i <= j, of a symmetric 3x3 matrix. */
static const int PAIR[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* (g g^T) of the cross-product rows of a vector y: [y]x^T P [y]x = [y]x P [y]x^T, symmetric. */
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

/* S = [w]x^T W [w]x (symmetric, 6 entries) for the symmetric W: S_ij = c_i^T W c_j with
   c_j = w x e_j. */
static void skew_congruence(const double W[9], const double w[3], double S[6])
{
    const double c[3][3] = {{0, w[2], -w[1]}, {-w[2], 0, w[0]}, {w[1], -w[0], 0}};
    double Wc[3][3];
    int i, j;
    for (j = 0; j < 3; j++)
        for (i = 0; i < 3; i++)
            Wc[j][i] = W[3 * i] * c[j][0] + W[3 * i + 1] * c[j][1] + W[3 * i + 2] * c[j][2];
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++)
            S[PAIR[i][j]] = c[i][0] * Wc[j][0] + c[i][1] * Wc[j][1] + c[i][2] * Wc[j][2];
}

void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson)
{
    const double c0[3] = {hn[0], hn[3], hn[6]}, c1[3] = {hn[1], hn[4], hn[7]};
    double acc[6][6], accr[6], sum_d2 = 0;
    const double s = 1.0 / f0;
    size_t a;
    int p, q, i, j, r, t;
    memset(acc, 0, sizeof acc);
    memset(accr, 0, sizeof accr);
    for (a = 0; a < n; a++) {
        const double z[3] = {p1[2 * a] * s, p1[2 * a + 1] * s, 1};
        const double w[3] = {p2[2 * a] * s, p2[2 * a + 1] * s, 1};
        const double y[3] = {hn[0] * z[0] + hn[1] * z[1] + hn[2], hn[3] * z[0] + hn[4] * z[1] + hn[5],
                             hn[6] * z[0] + hn[7] * z[1] + hn[8]};
        const double zz[6] = {z[0] * z[0], z[0] * z[1], z[0], z[1] * z[1], z[1], 1};
        double e[3], g[3], V6[6] = {0}, V[9], W[9], v[3], S[6];
        cross3(w, y, e);
        cross3(w, c0, g);
        add_outer_sym(g, V6);
        cross3(w, c1, g);
        add_outer_sym(g, V6);
        add_cross_gram(y, 1, V6);
        V[0] = V6[0];
        V[1] = V[3] = V6[1];
        V[2] = V[6] = V6[2];
        V[4] = V6[3];
        V[5] = V[7] = V6[4];
        V[8] = V6[5];
        tvg__sym3_pinv2(V, W); /* rank < 2 only for a degenerate H: the point then weighs 0 */
        v[0] = W[0] * e[0] + W[1] * e[1] + W[2] * e[2];
        v[1] = W[3] * e[0] + W[4] * e[1] + W[5] * e[2];
        v[2] = W[6] * e[0] + W[7] * e[1] + W[8] * e[2];
        sum_d2 += e[0] * v[0] + e[1] * v[1] + e[2] * v[2];
        skew_congruence(W, w, S);
        if (want_l) {
            double rv[3];
            add_cross_gram(v, -1, S);
            cross3(v, w, rv); /* A^T v */
            add_outer_sym(rv, accr);
        }
        for (p = 0; p < 6; p++) {
            const double sp = S[p];
            for (q = 0; q < 6; q++)
                acc[p][q] += sp * zz[q];
        }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (r = 0; r < 3; r++)
                for (t = 0; t < 3; t++) {
                    double x = acc[PAIR[i][j]][PAIR[r][t]];
                    if (want_l && r == t && r < 2)
                        x -= accr[PAIR[i][j]];
                    X[9 * (3 * i + r) + 3 * j + t] = x;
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
