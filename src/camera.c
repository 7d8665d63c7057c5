/* SPDX-License-Identifier: MIT */
/* Two cameras: validation, F = [e2]x P2 P1^+ (Hartley and Zisserman, "Multiple View Geometry",
   eq. 9.1), and the linear triangulation of one pair. */
#include <math.h>
#include <string.h>

#include "camera.h"
#include "linalg.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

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

/* Rank 3 to working accuracy, for a finite P. */
static int camera_ok(const double P[12])
{
    double s[3], vt[16];
    if (tvg__svd_small(P, 3, 4, s, vt) != TVG_OK)
        return TVG_ELAPACK;
    return (s[2] > 1e-12 * s[0]) ? TVG_OK : TVG_EDEGENERATE;
}

int tvg__cameras_check(const double P1[12], const double P2[12], double S1[12], double S2[12])
{
    int st;
    if (!tvg__all_finite(P1, 12) || !tvg__all_finite(P2, 12))
        return TVG_EINVAL;
    memcpy(S1, P1, 12 * sizeof *S1);
    memcpy(S2, P2, 12 * sizeof *S2);
    if (tvg__scale_by_max(S1, 12) == 0 || tvg__scale_by_max(S2, 12) == 0)
        return TVG_EDEGENERATE;
    st = camera_ok(S1);
    return st == TVG_OK ? camera_ok(S2) : st;
}

int tvg__cameras_fundamental(const double P1[12], const double P2[12], double F[9])
{
    double C[4], e[3], M[9], inv[9], PPt[9], Pp[12], G[9], norm = 0, big = 0, sgn;
    int i, j;
    camera_centre(P1, C);
    /* e2 = P2 C1, the epipole in image 2. */
    for (i = 0; i < 3; i++)
        e[i] = P2[4 * i] * C[0] + P2[4 * i + 1] * C[1] + P2[4 * i + 2] * C[2] +
               P2[4 * i + 3] * C[3];
    /* P1^+ = P1^T (P1 P1^T)^-1 */
    tvg__matmul_bt(P1, P1, 3, 4, 3, PPt);
    if (!tvg__inv3(PPt, inv))
        return TVG_EDEGENERATE;
    for (i = 0; i < 4; i++) /* Pp = P1^+, 4x3 */
        for (j = 0; j < 3; j++)
            Pp[3 * i + j] = P1[i] * inv[j] + P1[4 + i] * inv[3 + j] + P1[8 + i] * inv[6 + j];
    tvg__matmul(P2, Pp, 3, 4, 3, G); /* G = P2 P1^+ */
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

void tvg__dlt_point(const double P1[12], const double P2[12], const double x1[2],
                    const double x2[2], double X[4])
{
    double A[16];
    int r, k;
    const double *P[2] = {P1, P2}, *x[2] = {x1, x2};
    for (r = 0; r < 4; r++) {
        const double *Pc = P[r / 2], c = x[r / 2][r % 2];
        for (k = 0; k < 4; k++)
            A[4 * r + k] = c * Pc[8 + k] - Pc[4 * (r % 2) + k];
        /* unit rows, the largest entry divided out first; a zero row stays zero */
        if (tvg__scale_by_max(A + 4 * r, 4) > 0)
            tvg__unit_norm(A + 4 * r, 4);
    }
    tvg__null_vector4(A, X);
}
