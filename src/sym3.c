/* SPDX-License-Identifier: MIT */
/* The rank-2 pseudo-inverse of the 3x3 covariance of a point's three homography constraints
   (FNS weights, SPEC.md section 1). It runs once per point per FNS iteration, so the usual case
   takes a cheap path: V is nearly rank 2, its adjugate is nearly rank 1, and the adjugate's
   dominant direction is the null direction n. A Jacobi eigen-decomposition covers the rest. */
#include <math.h>
#include <string.h>

#include "tvg_internal.h"

/* Cyclic Jacobi: eigenvalues d, eigenvectors in the columns of e (row-major). */
static void jacobi3(const double V[9], double d[3], double e[9])
{
    double a[9];
    int sweep, p, q, k;
    memcpy(a, V, sizeof a);
    memset(e, 0, 9 * sizeof *e);
    e[0] = e[4] = e[8] = 1;
    for (sweep = 0; sweep < 30; sweep++) {
        const double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
        const double diag = a[0] * a[0] + a[4] * a[4] + a[8] * a[8];
        if (off <= 1e-36 * diag || off == 0)
            break;
        for (p = 0; p < 2; p++) {
            for (q = p + 1; q < 3; q++) {
                const double apq = a[3 * p + q];
                double theta, t, c, s;
                if (apq == 0)
                    continue;
                theta = (a[3 * q + q] - a[3 * p + p]) / (2 * apq);
                t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                c = 1 / sqrt(t * t + 1);
                s = t * c;
                for (k = 0; k < 3; k++) { /* columns p, q of A */
                    const double akp = a[3 * k + p], akq = a[3 * k + q];
                    a[3 * k + p] = c * akp - s * akq;
                    a[3 * k + q] = s * akp + c * akq;
                }
                for (k = 0; k < 3; k++) { /* rows p, q of A */
                    const double apk = a[3 * p + k], aqk = a[3 * q + k];
                    a[3 * p + k] = c * apk - s * aqk;
                    a[3 * q + k] = s * apk + c * aqk;
                }
                for (k = 0; k < 3; k++) {
                    const double ekp = e[3 * k + p], ekq = e[3 * k + q];
                    e[3 * k + p] = c * ekp - s * ekq;
                    e[3 * k + q] = s * ekp + c * ekq;
                }
            }
        }
    }
    d[0] = a[0];
    d[1] = a[4];
    d[2] = a[8];
}

static int pinv2_jacobi(const double V[9], double W[9])
{
    double d[3], e[9];
    int i, j, k, lo = 0;
    jacobi3(V, d, e);
    for (k = 1; k < 3; k++)
        if (d[k] < d[lo])
            lo = k;
    memset(W, 0, 9 * sizeof *W);
    for (k = 0; k < 3; k++) {
        if (k == lo)
            continue;
        if (!(d[k] > 1e-14 * (fabs(d[0]) + fabs(d[1]) + fabs(d[2])))) {
            memset(W, 0, 9 * sizeof *W);
            return -1;
        }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                W[3 * i + j] += e[3 * i + k] * e[3 * j + k] / d[k];
    }
    return 0;
}

/* Adjugate of the symmetric s = (s00, s01, s02, s11, s12, s22); symmetric too. */
static void adjugate_sym(const double s[6], double c[6])
{
    c[0] = s[3] * s[5] - s[4] * s[4];
    c[1] = s[2] * s[4] - s[1] * s[5];
    c[2] = s[1] * s[4] - s[2] * s[3];
    c[3] = s[0] * s[5] - s[2] * s[2];
    c[4] = s[1] * s[2] - s[0] * s[4];
    c[5] = s[0] * s[3] - s[1] * s[1];
}

static void matvec_sym(const double s[6], const double x[3], double y[3])
{
    y[0] = s[0] * x[0] + s[1] * x[1] + s[2] * x[2];
    y[1] = s[1] * x[0] + s[3] * x[1] + s[4] * x[2];
    y[2] = s[2] * x[0] + s[4] * x[1] + s[5] * x[2];
}

int tvg__sym3_pinv2(const double V[9], double W[9])
{
    static const int col[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const double v[6] = {V[0], V[1], V[2], V[4], V[5], V[8]};
    double c[6], k[6], kc[6], n[3], vn[3], nn, lambda, t, det, r2, a, b;
    int i, it, best = 0;
    t = v[0] + v[3] + v[5];
    if (!(t > 0) || !isfinite(t)) {
        memset(W, 0, 9 * sizeof *W);
        return -1;
    }
    adjugate_sym(v, c);
    if (c[3] > c[best])
        best = 3;
    if (c[5] > c[best])
        best = 5;
    best = best == 0 ? 0 : best == 3 ? 1 : 2;
    for (i = 0; i < 3; i++)
        n[i] = c[col[best][i]];
    nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(nn > 1e-48 * t * t * t * t))
        return pinv2_jacobi(V, W); /* adjugate ~ 0: rank < 2, or a cluster of small eigenvalues */
    /* Power steps on the adjugate converge as (lambda_3 / lambda_2)^k: one or two for the usual
       nearly rank-2 V, none for noise-free data (lambda_3 = 0). n is kept unnormalised; every
       test below is scaled by nn = |n|^2. */
    for (it = 0;; it++) {
        matvec_sym(v, n, vn);
        lambda = (n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2]) / nn;
        r2 = 0;
        for (i = 0; i < 3; i++)
            r2 += (vn[i] - lambda * n[i]) * (vn[i] - lambda * n[i]);
        if (r2 <= 1e-20 * t * t * nn) /* n to ~1e-10: far below any noise the weights see */
            break;
        if (it == 8)
            return pinv2_jacobi(V, W); /* lambda_3 close to lambda_2: slow convergence */
        matvec_sym(c, n, vn);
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
    adjugate_sym(k, kc);
    det = k[0] * kc[0] + k[1] * kc[1] + k[2] * kc[2];
    if (!(det > 1e-14 * t * t * t))
        return pinv2_jacobi(V, W);
    a = 1.0 / det;
    b = 1.0 / (t * nn);
    W[0] = kc[0] * a - b * n[0] * n[0];
    W[1] = W[3] = kc[1] * a - b * n[0] * n[1];
    W[2] = W[6] = kc[2] * a - b * n[0] * n[2];
    W[4] = kc[3] * a - b * n[1] * n[1];
    W[5] = W[7] = kc[4] * a - b * n[1] * n[2];
    W[8] = kc[5] * a - b * n[2] * n[2];
    return 0;
}
