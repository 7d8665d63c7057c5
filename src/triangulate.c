/* SPDX-License-Identifier: MIT */
/* 3-D points from two views (SPEC.md section 5): linear (DLT) triangulation, the fundamental
   matrix of two cameras, and optimal triangulation (correction, then DLT, which is then exact). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tvg_internal.h"

/* 3x3 determinant of the columns a, b, c of the 3x4 row-major P. */
static double det3_cols(const double P[12], int a, int b, int c)
{
    return P[a] * (P[4 + b] * P[8 + c] - P[4 + c] * P[8 + b]) -
           P[b] * (P[4 + a] * P[8 + c] - P[4 + c] * P[8 + a]) +
           P[c] * (P[4 + a] * P[8 + b] - P[4 + b] * P[8 + a]);
}

/* The centre C of P (P C = 0) by cofactors; zero when P has rank < 3. */
static void camera_centre(const double P[12], double C[4])
{
    C[0] = det3_cols(P, 1, 2, 3);
    C[1] = -det3_cols(P, 0, 2, 3);
    C[2] = det3_cols(P, 0, 1, 3);
    C[3] = -det3_cols(P, 0, 1, 2);
}

/* P divided by its largest entry: the same camera, safe from overflow in the products below. */
static int camera_scaled(const double P[12], double S[12])
{
    double m = 0;
    int i;
    for (i = 0; i < 12; i++)
        m = fmax(m, fabs(P[i]));
    if (!(m > 0) || !isfinite(m))
        return TVG_EINVAL;
    for (i = 0; i < 12; i++)
        S[i] = P[i] / m;
    return TVG_OK;
}

/* Rank 3 to working accuracy (and finite). */
static int camera_ok(const double P[12])
{
    double s[3], vt[16];
    if (!tvg__all_finite(P, 12))
        return TVG_EINVAL;
    if (tvg__svd_small(P, 3, 4, s, vt) != TVG_OK)
        return TVG_ELAPACK;
    return (s[2] > 1e-12 * s[0]) ? TVG_OK : TVG_EDEGENERATE;
}

/* Validated, scaled copies of the cameras. */
static int check_cameras(const double P1[12], const double P2[12], double S1[12], double S2[12])
{
    int st;
    if (!tvg__all_finite(P1, 12) || !tvg__all_finite(P2, 12))
        return TVG_EINVAL;
    if (camera_scaled(P1, S1) != TVG_OK || camera_scaled(P2, S2) != TVG_OK)
        return TVG_EDEGENERATE;
    st = camera_ok(S1);
    return st == TVG_OK ? camera_ok(S2) : st;
}

/* F of two validated, scaled cameras (check_cameras). */
static int fundamental_scaled(const double P1[12], const double P2[12], double F[9])
{
    double C[4], e[3], M[9], inv[9], PPt[9], Pp[12], G[9], norm = 0, big = 0, sgn;
    int i, j, k;
    camera_centre(P1, C);
    /* e2 = P2 C1, the epipole in image 2. */
    for (i = 0; i < 3; i++)
        e[i] = P2[4 * i] * C[0] + P2[4 * i + 1] * C[1] + P2[4 * i + 2] * C[2] + P2[4 * i + 3] * C[3];
    /* P1^+ = P1^T (P1 P1^T)^-1 */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 4; k++)
                s += P1[4 * i + k] * P1[4 * j + k];
            PPt[3 * i + j] = s;
        }
    if (!(fabs(tvg__inv3(PPt, inv)) > 0))
        return TVG_EDEGENERATE;
    for (i = 0; i < 4; i++) /* Pp = P1^+, 4x3 */
        for (j = 0; j < 3; j++)
            Pp[3 * i + j] = P1[i] * inv[j] + P1[4 + i] * inv[3 + j] + P1[8 + i] * inv[6 + j];
    for (i = 0; i < 3; i++) /* G = P2 P1^+ */
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 4; k++)
                s += P2[4 * i + k] * Pp[3 * k + j];
            G[3 * i + j] = s;
        }
    /* F = [e]x G */
    for (j = 0; j < 3; j++) {
        M[j] = e[1] * G[6 + j] - e[2] * G[3 + j];
        M[3 + j] = e[2] * G[j] - e[0] * G[6 + j];
        M[6 + j] = e[0] * G[3 + j] - e[1] * G[j];
    }
    for (i = 0; i < 9; i++) {
        norm += M[i] * M[i];
        if (fabs(M[i]) > fabs(big))
            big = M[i];
    }
    /* Same centres: e = P2 C1 = 0 and F vanishes. |F| <~ |e| <= |P2| |C1|, so compare with that. */
    {
        double sc = 0, cn = 0;
        for (i = 0; i < 12; i++)
            sc = fmax(sc, fabs(P2[i]));
        for (i = 0; i < 4; i++)
            cn += C[i] * C[i];
        if (!(sqrt(norm) > 1e-12 * sc * sqrt(cn)) || !isfinite(norm))
            return TVG_EDEGENERATE;
    }
    sgn = big < 0 ? -1 : 1;
    norm = sqrt(norm);
    for (i = 0; i < 9; i++)
        F[i] = sgn * M[i] / norm;
    return TVG_OK;
}

int tvg_fundamental_from_cameras(const double P1[12], const double P2[12], double F[9])
{
    double S1[12], S2[12];
    int st;
    if (!P1 || !P2 || !F)
        return TVG_EINVAL;
    st = check_cameras(P1, P2, S1, S2);
    return st == TVG_OK ? fundamental_scaled(S1, S2, F) : st;
}

/* The right singular vector of the smallest singular value of the row-major 4x4 A, by one-sided
   Jacobi (Hestenes): rotate pairs of columns of A until they are orthogonal, accumulating the
   rotations in V; the singular values are then the column norms. It keeps the relative accuracy
   that forming A^T A would square away, and for 4x4 it is several times faster than a LAPACK
   call. Unit norm, last coordinate >= 0. */
static void null_vector4(const double A[16], double X[4])
{
    double U[16], V[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, best = HUGE_VAL, n = 0;
    int sweep, p, q, k, jmin = 3;
    memcpy(U, A, sizeof U);
    for (sweep = 0; sweep < 30; sweep++) {
        double off = 0;
        for (p = 0; p < 3; p++)
            for (q = p + 1; q < 4; q++) {
                double a = 0, b = 0, g = 0, zeta, t, c, sn;
                for (k = 0; k < 4; k++) {
                    a += U[4 * k + p] * U[4 * k + p];
                    b += U[4 * k + q] * U[4 * k + q];
                    g += U[4 * k + p] * U[4 * k + q];
                }
                /* a pair orthogonal to working accuracy needs no rotation; a sweep without
                   rotations ends the iteration */
                if (g == 0 || fabs(g) <= 1e-15 * sqrt(a * b))
                    continue;
                off = 1;
                zeta = (b - a) / (2 * g);
                t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1 + zeta * zeta));
                c = 1 / sqrt(1 + t * t);
                sn = c * t;
                for (k = 0; k < 4; k++) {
                    const double up = U[4 * k + p], uq = U[4 * k + q];
                    const double vp = V[4 * k + p], vq = V[4 * k + q];
                    U[4 * k + p] = c * up - sn * uq;
                    U[4 * k + q] = sn * up + c * uq;
                    V[4 * k + p] = c * vp - sn * vq;
                    V[4 * k + q] = sn * vp + c * vq;
                }
            }
        if (off == 0)
            break;
    }
    for (q = 0; q < 4; q++) {
        double s2 = 0;
        for (k = 0; k < 4; k++)
            s2 += U[4 * k + q] * U[4 * k + q];
        if (s2 < best) {
            best = s2;
            jmin = q;
        }
    }
    for (k = 0; k < 4; k++)
        n += V[4 * k + jmin] * V[4 * k + jmin];
    n = sqrt(n);
    if (V[12 + jmin] < 0)
        n = -n;
    for (k = 0; k < 4; k++)
        X[k] = V[4 * k + jmin] / n;
}

/* One point: the smallest right singular vector of the 4x4 system, rows normalised. */
static int dlt_point(const double P1[12], const double P2[12], const double x1[2],
                     const double x2[2], double X[4])
{
    double A[16];
    int r, k;
    const double *P[2] = {P1, P2}, *x[2] = {x1, x2};
    for (r = 0; r < 4; r++) {
        const double *Pc = P[r / 2], c = x[r / 2][r % 2];
        double rm = 0, rn = 0;
        for (k = 0; k < 4; k++) {
            A[4 * r + k] = c * Pc[8 + k] - Pc[4 * (r % 2) + k];
            rm = fmax(rm, fabs(A[4 * r + k]));
        }
        if (rm > 0) { /* unit rows, the largest entry divided out first */
            for (k = 0; k < 4; k++) {
                A[4 * r + k] /= rm;
                rn += A[4 * r + k] * A[4 * r + k];
            }
            rn = sqrt(rn);
            for (k = 0; k < 4; k++)
                A[4 * r + k] /= rn;
        }
    }
    null_vector4(A, X);
    return TVG_OK;
}

int tvg_triangulate_dlt(const double P1[12], const double P2[12], const double *p1,
                        const double *p2, size_t n, double *TVG_RESTRICT X)
{
    double S1[12], S2[12];
    size_t i;
    int st;
    if (!P1 || !P2 || !p1 || !p2 || !X || n > SIZE_MAX / 32)
        return TVG_EINVAL;
    st = check_cameras(P1, P2, S1, S2);
    if (st != TVG_OK)
        return st;
    if (!tvg__coords_ok(p1, 2 * n, 1.0) || !tvg__coords_ok(p2, 2 * n, 1.0))
        return TVG_EINVAL;
    for (i = 0; i < n; i++) {
        st = dlt_point(S1, S2, p1 + 2 * i, p2 + 2 * i, X + 4 * i);
        if (st != TVG_OK)
            return st;
    }
    return TVG_OK;
}

int tvg_triangulate_optimal(const double P1[12], const double P2[12], const double *p1,
                            const double *p2, size_t n, int method,
                            const tvg_correct_options *opt, double *TVG_RESTRICT X,
                            double *TVG_RESTRICT sq_err, int *TVG_RESTRICT point_status)
{
    double F[9], *q, S1[12], S2[12];
    int st, first;
    size_t i;
    if (!P1 || !P2 || !p1 || !p2 || !X || n > SIZE_MAX / 32)
        return TVG_EINVAL;
    st = check_cameras(P1, P2, S1, S2);
    if (st == TVG_OK)
        st = fundamental_scaled(S1, S2, F);
    if (st != TVG_OK)
        return st;
    q = malloc((4 * n + 1) * sizeof *q);
    if (!q)
        return TVG_ENOMEM;
    first = tvg_correct_matches(F, p1, p2, n, method, opt, q, q + 2 * n, sq_err, point_status,
                                NULL);
    if (first != TVG_OK && first != TVG_EDEGENERATE && first != TVG_ENOCONVERGE &&
        first != TVG_ELAPACK) {
        free(q);
        return first; /* an argument error: nothing was written */
    }
    for (i = 0; i < n; i++) {
        st = dlt_point(S1, S2, q + 2 * i, q + 2 * n + 2 * i, X + 4 * i);
        if (st != TVG_OK && first == TVG_OK)
            first = st;
    }
    free(q);
    return first;
}
