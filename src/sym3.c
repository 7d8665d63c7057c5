/* SPDX-License-Identifier: MIT */
/* The rank-2 pseudo-inverse of the 3x3 covariance of a point's three homography constraints
   (FNS weights, SPEC.md section 1). It runs once per point per FNS iteration, so the usual case
   takes a cheap path: V is nearly rank 2, its adjugate is nearly rank 1, and the adjugate's
   dominant direction is the null direction n. A Jacobi eigen-decomposition covers the rest. */
#include <math.h>
#include <string.h>

#include "tvg_internal.h"

static void adjugate3(const double a[9], double c[9])
{
    c[0] = a[4] * a[8] - a[5] * a[7];
    c[1] = a[2] * a[7] - a[1] * a[8];
    c[2] = a[1] * a[5] - a[2] * a[4];
    c[3] = a[5] * a[6] - a[3] * a[8];
    c[4] = a[0] * a[8] - a[2] * a[6];
    c[5] = a[2] * a[3] - a[0] * a[5];
    c[6] = a[3] * a[7] - a[4] * a[6];
    c[7] = a[1] * a[6] - a[0] * a[7];
    c[8] = a[0] * a[4] - a[1] * a[3];
}

static void matvec3(const double a[9], const double x[3], double y[3])
{
    y[0] = a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
    y[1] = a[3] * x[0] + a[4] * x[1] + a[5] * x[2];
    y[2] = a[6] * x[0] + a[7] * x[1] + a[8] * x[2];
}

static double normalise3(double x[3])
{
    const double s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (s > 0) {
        x[0] /= s;
        x[1] /= s;
        x[2] /= s;
    }
    return s;
}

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

int tvg__sym3_pinv2(const double V[9], double W[9])
{
    double c[9], n[3], vn[3], k[9], kinv[9], lambda, t, det, r2;
    int i, j, it, best = 0;
    t = V[0] + V[4] + V[8];
    if (!(t > 0) || !isfinite(t)) {
        memset(W, 0, 9 * sizeof *W);
        return -1;
    }
    adjugate3(V, c);
    for (i = 1; i < 3; i++)
        if (c[4 * i] > c[4 * best])
            best = i;
    n[0] = c[best];
    n[1] = c[3 + best];
    n[2] = c[6 + best];
    if (normalise3(n) <= 1e-24 * t * t)
        return pinv2_jacobi(V, W); /* adjugate ~ 0: rank < 2, or a cluster of small eigenvalues */
    /* Power steps on the adjugate converge as (lambda_3 / lambda_2)^k: one or two for the usual
       nearly rank-2 V, exact at once for noise-free data (lambda_3 = 0). */
    for (it = 0;; it++) {
        matvec3(V, n, vn);
        lambda = n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2];
        r2 = 0;
        for (i = 0; i < 3; i++)
            r2 += (vn[i] - lambda * n[i]) * (vn[i] - lambda * n[i]);
        if (r2 <= 1e-24 * t * t)
            break;
        if (it == 8)
            return pinv2_jacobi(V, W); /* lambda_3 close to lambda_2: slow convergence */
        matvec3(c, n, vn);
        n[0] = vn[0];
        n[1] = vn[1];
        n[2] = vn[2];
        normalise3(n);
    }
    /* K = V + (t - lambda) n n^T keeps V's other eigenpairs and moves lambda to t, so
       K^-1 - n n^T / t is the pseudo-inverse with lambda dropped. */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            k[3 * i + j] = V[3 * i + j] + (t - lambda) * n[i] * n[j];
    adjugate3(k, kinv);
    det = k[0] * kinv[0] + k[1] * kinv[3] + k[2] * kinv[6];
    if (!(det > 1e-14 * t * t * t))
        return pinv2_jacobi(V, W);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            W[3 * i + j] = kinv[3 * i + j] / det - n[i] * n[j] / t;
    return 0;
}
