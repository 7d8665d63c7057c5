/* SPDX-License-Identifier: MIT */
/* Small dense linear algebra without LAPACK: per-point and per-sample work, where a LAPACK call
   would cost more than the arithmetic (and would tie the result to the backend). */
#include <math.h>
#include <string.h>

#include "simd.h"
#include "small.h"
#include "sym3.h"

void tvg__cofactor3(const double a[9], double c[9])
{
    c[0] = a[4] * a[8] - a[5] * a[7];
    c[1] = a[5] * a[6] - a[3] * a[8];
    c[2] = a[3] * a[7] - a[4] * a[6];
    c[3] = a[2] * a[7] - a[1] * a[8];
    c[4] = a[0] * a[8] - a[2] * a[6];
    c[5] = a[1] * a[6] - a[0] * a[7];
    c[6] = a[1] * a[5] - a[2] * a[4];
    c[7] = a[2] * a[3] - a[0] * a[5];
    c[8] = a[0] * a[4] - a[1] * a[3];
}

int tvg__inv3(const double a[9], double inv[9])
{
    const double c0 = a[4] * a[8] - a[5] * a[7], c1 = a[5] * a[6] - a[3] * a[8],
                 c2 = a[3] * a[7] - a[4] * a[6];
    const double det = a[0] * c0 + a[1] * c1 + a[2] * c2;
    if (det == 0)
        return 0;
    inv[0] = c0 / det;
    inv[1] = (a[2] * a[7] - a[1] * a[8]) / det;
    inv[2] = (a[1] * a[5] - a[2] * a[4]) / det;
    inv[3] = c1 / det;
    inv[4] = (a[0] * a[8] - a[2] * a[6]) / det;
    inv[5] = (a[2] * a[3] - a[0] * a[5]) / det;
    inv[6] = c2 / det;
    inv[7] = (a[1] * a[6] - a[0] * a[7]) / det;
    inv[8] = (a[0] * a[4] - a[1] * a[3]) / det;
    return fabs(det) > 0;
}

void tvg__jacobi3(const double V[9], double d[3], double e[9])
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

static int pinv2_jacobi(const double v[6], double W[6])
{
    const double V[9] = {v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]};
    static const int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
    double d[3], e[9];
    int i, k, lo = 0;
    tvg__jacobi3(V, d, e);
    for (k = 1; k < 3; k++)
        if (d[k] < d[lo])
            lo = k;
    memset(W, 0, 6 * sizeof *W);
    for (k = 0; k < 3; k++) {
        if (k == lo)
            continue;
        if (!(d[k] > 1e-14 * (fabs(d[0]) + fabs(d[1]) + fabs(d[2])))) {
            memset(W, 0, 6 * sizeof *W);
            return 0;
        }
        for (i = 0; i < 6; i++)
            W[i] += e[3 * row[i] + k] * e[3 * col[i] + k] / d[k];
    }
    return 1;
}

int tvg__sym3_pinv2(const double v[6], double W[6])
{
    tvg__vec vv[6], ww[6];
    int i;
    for (i = 0; i < 6; i++)
        vv[i] = TVG__VDUP(v[i]);
    if (TVG__ANY(tvg__sym3_pinv2_fast(vv, ww)))
        return pinv2_jacobi(v, W);
    for (i = 0; i < 6; i++)
        W[i] = TVG__LANE(ww[i], 0);
    return 1;
}

/* The right singular vector of the smallest singular value of the row-major 4x4 A, by one-sided
   Jacobi (Hestenes): rotate pairs of columns of A until they are orthogonal, accumulating the
   rotations in V; the singular values are then the column norms. It keeps the relative accuracy
   that forming A^T A would square away, and for 4x4 it is several times faster than a LAPACK
   call. Unit norm, last coordinate >= 0. */
void tvg__null_vector4(const double A[16], double X[4])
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

void tvg__matmul(const double *a, const double *b, int m, int k, int n, double *c)
{
    int i, j, l;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double s = 0;
            for (l = 0; l < k; l++)
                s += a[k * i + l] * b[n * l + j];
            c[n * i + j] = s;
        }
}

void tvg__matmul_bt(const double *a, const double *b, int m, int k, int n, double *c)
{
    int i, j, l;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double s = 0;
            for (l = 0; l < k; l++)
                s += a[k * i + l] * b[k * j + l];
            c[n * i + j] = s;
        }
}

void tvg__sym9_pinv(const double w[9], const double Z[81], int drop, double G[81])
{
    int i, j, k;
    memset(G, 0, 81 * sizeof *G);
    for (k = drop; k < 9; k++) {
        const double *z = Z + 9 * k, r = 1.0 / w[k];
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                G[9 * i + j] += r * z[i] * z[j];
    }
}

double tvg__scale_by_max(double *v, int count)
{
    double m = 0;
    int i;
    for (i = 0; i < count; i++)
        m = fmax(m, fabs(v[i]));
    if (!(m > 0) || !isfinite(m))
        return 0;
    for (i = 0; i < count; i++)
        v[i] /= m;
    return m;
}

double tvg__unit_norm(double *v, int count)
{
    double s = 0;
    int i;
    for (i = 0; i < count; i++)
        s += v[i] * v[i];
    s = sqrt(s);
    if (!(s > 0) || !isfinite(s))
        return 0;
    for (i = 0; i < count; i++)
        v[i] /= s;
    return s;
}

void tvg__add_products9(double A[81], const double *a, const double *b, int count)
{
    int i, j, k;
    if (count == TVG__BLOCK) { /* the common case: TVG__LANES entries of a row at a time */
        for (i = 0; i < 9; i++) {
            const tvg__vec a0 = TVG__VDUP(a[i]), a1 = TVG__VDUP(a[9 + i]);
            const tvg__vec a2 = TVG__VDUP(a[18 + i]), a3 = TVG__VDUP(a[27 + i]);
            for (j = i; j < 9 && (j % TVG__LANES != 0 || j + TVG__LANES > 9); j++)
                A[9 * i + j] += a[i] * b[j] + a[9 + i] * b[9 + j] + a[18 + i] * b[18 + j] +
                                a[27 + i] * b[27 + j];
            for (; j + TVG__LANES <= 9; j += TVG__LANES) {
                tvg__vec h, b0, b1, b2, b3;
                memcpy(&h, A + 9 * i + j, sizeof h);
                memcpy(&b0, b + j, sizeof b0);
                memcpy(&b1, b + 9 + j, sizeof b1);
                memcpy(&b2, b + 18 + j, sizeof b2);
                memcpy(&b3, b + 27 + j, sizeof b3);
                h += a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3;
                memcpy(A + 9 * i + j, &h, sizeof h);
            }
            for (; j < 9; j++)
                A[9 * i + j] += a[i] * b[j] + a[9 + i] * b[9 + j] + a[18 + i] * b[18 + j] +
                                a[27 + i] * b[27 + j];
        }
        return;
    }
    for (i = 0; i < 9; i++)
        for (j = i; j < 9; j++) {
            double v = A[9 * i + j];
            for (k = 0; k < count; k++)
                v += a[9 * k + i] * b[9 * k + j];
            A[9 * i + j] = v;
        }
}
