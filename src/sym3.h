/* SPDX-License-Identifier: MIT */
/* The rank-2 pseudo-inverse of the 3x3 covariance of a point's three homography constraints
   (FNS weights, SPEC.md section 1). It runs once per point per FNS iteration, so the usual case
   is inline and takes a cheap path: V is nearly rank 2, its adjugate is nearly rank 1, and the
   adjugate's dominant direction is the null direction n. A Jacobi eigen-decomposition
   (src/sym3.c) covers the rest. Packed symmetric layout (s00, s01, s02, s11, s12, s22). */
#ifndef TVG_SYM3_H
#define TVG_SYM3_H

#include <math.h>
#include <string.h>

/* Jacobi fallback: W = V^-_2; returns -1 (W zeroed) when V has rank < 2. */
int tvg__sym3_pinv2_jacobi(const double v[6], double W[6]);

/* Adjugate of the symmetric s = (s00, s01, s02, s11, s12, s22); symmetric too. */
static inline void tvg__adjugate_sym(const double s[6], double c[6])
{
    c[0] = s[3] * s[5] - s[4] * s[4];
    c[1] = s[2] * s[4] - s[1] * s[5];
    c[2] = s[1] * s[4] - s[2] * s[3];
    c[3] = s[0] * s[5] - s[2] * s[2];
    c[4] = s[1] * s[2] - s[0] * s[4];
    c[5] = s[0] * s[3] - s[1] * s[1];
}

static inline void tvg__matvec_sym(const double s[6], const double x[3], double y[3])
{
    y[0] = s[0] * x[0] + s[1] * x[1] + s[2] * x[2];
    y[1] = s[1] * x[0] + s[3] * x[1] + s[4] * x[2];
    y[2] = s[2] * x[0] + s[4] * x[1] + s[5] * x[2];
}

static inline int tvg__sym3_pinv2(const double v[6], double W[6])
{
    static const int col[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    double c[6], k[6], kc[6], n[3], vn[3], nn, lambda, t, det, r2, a, b;
    int i, it, best = 0;
    t = v[0] + v[3] + v[5];
    if (!(t > 0) || !isfinite(t)) {
        memset(W, 0, 6 * sizeof *W);
        return -1;
    }
    tvg__adjugate_sym(v, c);
    if (c[3] > c[best])
        best = 3;
    if (c[5] > c[best])
        best = 5;
    best = best == 0 ? 0 : best == 3 ? 1 : 2;
    for (i = 0; i < 3; i++)
        n[i] = c[col[best][i]];
    nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(nn > 1e-48 * t * t * t * t))
        return tvg__sym3_pinv2_jacobi(v, W); /* adjugate ~ 0: rank < 2, or a cluster of small eigenvalues */
    /* Power steps on the adjugate converge as (lambda_3 / lambda_2)^k: one or two for the usual
       nearly rank-2 V, none for noise-free data (lambda_3 = 0). n is kept unnormalised; every
       test below is scaled by nn = |n|^2. */
    for (it = 0;; it++) {
        tvg__matvec_sym(v, n, vn);
        lambda = (n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2]) / nn;
        r2 = 0;
        for (i = 0; i < 3; i++)
            r2 += (vn[i] - lambda * n[i]) * (vn[i] - lambda * n[i]);
        if (r2 <= 1e-20 * t * t * nn) /* n to ~1e-10: far below any noise the weights see */
            break;
        if (it == 8)
            return tvg__sym3_pinv2_jacobi(v, W); /* lambda_3 close to lambda_2: slow convergence */
        tvg__matvec_sym(c, n, vn);
        a = 1.0 / sqrt(vn[0] * vn[0] + vn[1] * vn[1] + vn[2] * vn[2]);
        for (i = 0; i < 3; i++)
            n[i] = vn[i] * a;
        nn = 1;
    }
    /* K = V + (t - lambda) n n^T keeps V's other eigenpairs and moves lambda to t, so
       K^-1 - n n^T / t is the pseudo-inverse with lambda dropped. */
    a = (t - lambda) / nn;
    k[0] = v[0] + a * n[0] * n[0];
    k[1] = v[1] + a * n[0] * n[1];
    k[2] = v[2] + a * n[0] * n[2];
    k[3] = v[3] + a * n[1] * n[1];
    k[4] = v[4] + a * n[1] * n[2];
    k[5] = v[5] + a * n[2] * n[2];
    tvg__adjugate_sym(k, kc);
    det = k[0] * kc[0] + k[1] * kc[1] + k[2] * kc[2];
    if (!(det > 1e-14 * t * t * t))
        return tvg__sym3_pinv2_jacobi(v, W);
    a = 1.0 / det;
    b = 1.0 / (t * nn);
    W[0] = kc[0] * a - b * n[0] * n[0];
    W[1] = kc[1] * a - b * n[0] * n[1];
    W[2] = kc[2] * a - b * n[0] * n[2];
    W[3] = kc[3] * a - b * n[1] * n[1];
    W[4] = kc[4] * a - b * n[1] * n[2];
    W[5] = kc[5] * a - b * n[2] * n[2];
    return 0;
}

#endif /* TVG_SYM3_H */
