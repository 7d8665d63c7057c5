/* SPDX-License-Identifier: MIT */
/* Cholesky factor, inverse iteration and the deflated inverse of a symmetric positive definite
   9x9 matrix: a few hundred multiply-adds each, where a LAPACK eigen-decomposition of the same
   matrix costs tens of thousands of instructions. */
#include <math.h>
#include <string.h>

#include "simd.h"
#include "spd9.h"

#define INVERSE_STEPS 100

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

/* A = L D L^T with L unit lower (the square-root-free Cholesky factorisation: one division a
   column and no square root on the factorisation's critical path), W = L D by rows as it goes. */
int tvg__spd9_cholesky(const double A[81], double L[81])
{
    double W[81];
    int i, j;
    for (j = 0; j < 9; j++) {
        const double d = minus_dot(A[10 * j], W + 9 * j, 1, L + 9 * j, j);
        double r;
        if (!(d > 0) || !isfinite(d))
            return 0;
        r = 1.0 / d;
        L[10 * j] = r;
        for (i = j + 1; i < 9; i++) {
            W[9 * i + j] = minus_dot(A[9 * i + j], W + 9 * i, 1, L + 9 * j, j);
            L[9 * i + j] = W[9 * i + j] * r;
        }
    }
    for (i = 1; i < 9; i++) /* L^T by rows above the diagonal, for the back substitution */
        for (j = 0; j < i; j++)
            L[9 * j + i] = L[9 * i + j];
    return 1;
}

/* Each row of a substitution is one product and one subtraction after the previous row's
   unknown: L is unit triangular, and D^-1 scales the right-hand side of the back substitution
   off that critical path. */
void tvg__spd9_solve(const double L[81], const double b[9], double x[9])
{
    double y[9];
    int i;
    for (i = 0; i < 9; i++) /* L y = b, then L^T x = D^-1 y */
        y[i] = minus_dot(b[i], L + 9 * i, 1, y, i);
    for (i = 8; i >= 0; i--)
        x[i] = minus_dot(y[i] * L[10 * i], L + 10 * i + 1, 1, x + i + 1, 8 - i);
}

static double norm9(const double v[9])
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

int tvg__spd9_smallest(const double A[81], const double L[81], double tol, double z[9],
                       double *lambda)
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
        r = (dot < 0 ? -1.0 : 1.0) / r; /* one division a step */
        for (i = 0; i < 9; i++) {
            const double v = x[i] * r;
            d2 += (v - z[i]) * (v - z[i]);
            z[i] = v;
        }
        done = d2 <= tol * tol;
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

/* B^-1 = R^T D^-1 R from the inverse R = L^-1 (unit lower, row-major): each entry a sum of
   products, exactly symmetric, where nine solves would cost twice the arithmetic. */
static void inverse_from_factor(const double L[81], double G[81])
{
    double R[81];
    int i, j, k;
    for (j = 0; j < 9; j++) { /* column j of R: L R e_j = e_j by forward substitution */
        R[10 * j] = 1;
        for (i = j + 1; i < 9; i++) {
            double s = 0;
            for (k = j; k < i; k++)
                s -= L[9 * i + k] * R[9 * k + j];
            R[9 * i + j] = s;
        }
    }
    for (i = 0; i < 9; i++)
        for (j = i; j < 9; j++) { /* G_ij = sum_{k >= j} R_ki R_kj / d_k */
            double s = 0;
            for (k = j; k < 9; k++)
                s += R[9 * k + i] * L[10 * k] * R[9 * k + j];
            G[9 * i + j] = G[9 * j + i] = s;
        }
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
    inverse_from_factor(L, G);
    for (i = 0; i < 9; i++) /* exactly symmetric, as the eigen-decomposition's */
        for (j = i; j < 9; j++)
            G[9 * i + j] = G[9 * j + i] = G[9 * i + j] - z[i] * z[j] / (c + lambda);
    return 1;
}
