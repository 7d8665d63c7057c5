/* SPDX-License-Identifier: MIT */
/* Cholesky factor, inverse iteration and the deflated inverse of a symmetric positive definite
   9x9 matrix: a few hundred multiply-adds each, where a LAPACK eigen-decomposition of the same
   matrix costs tens of thousands of instructions. */
#include <math.h>
#include <string.h>

#include "simd.h"
#include "spd9.h"

#define INVERSE_STEPS 100
#define INVERSE_TOL 1e-15

/* s - sum_{k < len} a[k * stride] x[k], subtracted in increasing k as the plain loop would, three
   terms per step: the solves' inner loops are short and their control costs as much as the
   arithmetic. */
TVG__INLINE double minus_dot(double s, const double *a, int stride, const double *x, int len)
{
    int k;
    for (k = 0; k + 3 <= len; k += 3) {
        s -= a[k * stride] * x[k];
        s -= a[(k + 1) * stride] * x[k + 1];
        s -= a[(k + 2) * stride] * x[k + 2];
    }
    for (; k < len; k++)
        s -= a[k * stride] * x[k];
    return s;
}

int tvg__spd9_cholesky(const double A[81], double L[81])
{
    int i, j;
    for (j = 0; j < 9; j++) {
        const double d = minus_dot(A[10 * j], L + 9 * j, 1, L + 9 * j, j);
        if (!(d > 0) || !isfinite(d))
            return 0;
        L[10 * j] = sqrt(d);
        for (i = j + 1; i < 9; i++) {
            L[9 * i + j] = minus_dot(A[9 * i + j], L + 9 * i, 1, L + 9 * j, j) / L[10 * j];
            L[9 * j + i] = 0;
        }
    }
    return 1;
}

void tvg__spd9_solve(const double L[81], const double b[9], double x[9])
{
    double y[9];
    int i;
    for (i = 0; i < 9; i++) /* L y = b, then L^T x = y */
        y[i] = minus_dot(b[i], L + 9 * i, 1, y, i) / L[10 * i];
    for (i = 8; i >= 0; i--)
        x[i] = minus_dot(y[i], L + 9 * (i + 1) + i, 9, x + i + 1, 8 - i) / L[10 * i];
}

static double norm9(const double v[9])
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

int tvg__spd9_smallest(const double A[81], const double L[81], double z[9], double *lambda)
{
    int it, i, j, done = 0;
    for (it = 0; it < INVERSE_STEPS && !done; it++) {
        double x[9], r, dot = 0, d2 = 0;
        tvg__spd9_solve(L, z, x);
        r = norm9(x);
        if (!(r > 0) || !isfinite(r))
            return 0;
        for (i = 0; i < 9; i++)
            dot += x[i] * z[i];
        if (dot < 0)
            r = -r;
        for (i = 0; i < 9; i++) {
            const double v = x[i] / r;
            d2 += (v - z[i]) * (v - z[i]);
            z[i] = v;
        }
        done = d2 <= INVERSE_TOL * INVERSE_TOL;
    }
    *lambda = 0;
    for (i = 0; i < 9; i++) {
        double s = 0;
        for (j = 0; j < 9; j++)
            s += A[9 * i + j] * z[j];
        *lambda += z[i] * s;
    }
    return done;
}

int tvg__spd9_pinv_deflated(const double A[81], const double z[9], double lambda, double G[81])
{
    double B[81], L[81], c = 0;
    int i, j;
    for (i = 0; i < 9; i++)
        c += A[10 * i];
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            B[9 * i + j] = A[9 * i + j] + c * z[i] * z[j];
    if (!tvg__spd9_cholesky(B, L))
        return 0;
    for (j = 0; j < 9; j++) { /* column j of B^-1; B^-1 is symmetric, so rows = columns */
        double e[9] = {0};
        e[j] = 1;
        tvg__spd9_solve(L, e, G + 9 * j);
    }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            G[9 * i + j] -= z[i] * z[j] / (c + lambda);
    for (i = 0; i < 9; i++) /* exactly symmetric, as the eigen-decomposition's */
        for (j = i + 1; j < 9; j++)
            G[9 * i + j] = G[9 * j + i] = 0.5 * (G[9 * i + j] + G[9 * j + i]);
    return 1;
}
