/* SPDX-License-Identifier: MIT */
/* Relative pose from F: E = K2^T F K1 projected onto the essential matrices (two equal singular
   values, one zero), its four (R, t) and the one that puts the points in front of both cameras
   (Hartley and Zisserman, Multiple View Geometry, 2nd ed., sec. 9.6). */
#include <math.h>
#include <string.h>

#include "linalg.h"
#include "pose.h"
#include "small.h"
#include "tvg.h"

/* K2^T F K1 has rank 2 when its second singular value exceeds this fraction of the first. */
#define RANK2_TOL 1e-12
/* Rays whose cross product is below this (unit rays) are parallel: no depth. */
#define PARALLEL_TOL 1e-14

static void transpose3(const double a[9], double b[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            b[3 * i + j] = a[3 * j + i];
}

static double det3(const double a[9])
{
    return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
           a[2] * (a[3] * a[7] - a[4] * a[6]);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

int tvg__essential(const double F[9], const double K1[9], const double K2[9], double U[9],
                   double V[9])
{
    double K2t[9], tmp[9], E[9], s[3], vt[9];
    int i, j, st;
    transpose3(K2, K2t);
    tvg__matmul(K2t, F, 3, 3, 3, tmp);
    tvg__matmul(tmp, K1, 3, 3, 3, E);
    if (!(tvg__scale_by_max(E, 9) > 0))
        return TVG_EDEGENERATE;
    st = tvg__svd_small(E, 3, 3, s, vt);
    if (st != TVG_OK)
        return st;
    if (!(s[1] > RANK2_TOL * s[0]))
        return TVG_EDEGENERATE;
    /* V's columns are the right singular vectors; U's first two are E v_i / s_i (the second made
       orthogonal to the first), the third their cross product, so that U is a rotation; V's third
       is flipped to make V one too */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            V[3 * i + j] = vt[3 * j + i];
    if (det3(V) < 0)
        for (i = 0; i < 3; i++)
            V[3 * i + 2] = -V[3 * i + 2];
    for (j = 0; j < 2; j++) {
        double u[3];
        for (i = 0; i < 3; i++)
            u[i] = (E[3 * i] * V[j] + E[3 * i + 1] * V[3 + j] + E[3 * i + 2] * V[6 + j]) / s[j];
        if (j == 1) { /* E v_2 / s_2 carries errors of eps s_1 / s_2 along u_1: remove them */
            const double d = u[0] * U[0] + u[1] * U[3] + u[2] * U[6];
            for (i = 0; i < 3; i++)
                u[i] -= d * U[3 * i];
        }
        tvg__unit_norm(u, 3);
        for (i = 0; i < 3; i++)
            U[3 * i + j] = u[i];
    }
    {
        const double u0[3] = {U[0], U[3], U[6]}, u1[3] = {U[1], U[4], U[7]};
        double u2[3];
        cross(u0, u1, u2);
        tvg__unit_norm(u2, 3);
        for (i = 0; i < 3; i++)
            U[3 * i + 2] = u2[i];
    }
    return TVG_OK;
}

void tvg__pose_candidate(const double U[9], const double V[9], int k, double R[9], double t[3])
{
    static const double W[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, Wt[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1};
    double UW[9];
    int i;
    tvg__matmul(U, (k & 1) ? Wt : W, 3, 3, 3, UW);
    tvg__matmul_bt(UW, V, 3, 3, 3, R);
    for (i = 0; i < 3; i++)
        t[i] = (k & 2) ? -U[3 * i + 2] : U[3 * i + 2];
}

size_t tvg__pose_in_front(const double R[9], const double t[3], const double *a, const double *b,
                          size_t n)
{
    size_t i, count = 0;
    for (i = 0; i < n; i++) {
        const double *x = a + 3 * i, *y = b + 3 * i;
        const double ra[3] = {R[0] * x[0] + R[1] * x[1] + R[2] * x[2],
                              R[3] * x[0] + R[4] * x[1] + R[5] * x[2],
                              R[6] * x[0] + R[7] * x[1] + R[8] * x[2]};
        /* z1 ra - z2 y = -t in least squares: the 2x2 normal equations */
        const double aa = ra[0] * ra[0] + ra[1] * ra[1] + ra[2] * ra[2];
        const double bb = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
        const double ab = ra[0] * y[0] + ra[1] * y[1] + ra[2] * y[2];
        const double at = ra[0] * t[0] + ra[1] * t[1] + ra[2] * t[2];
        const double bt = y[0] * t[0] + y[1] * t[1] + y[2] * t[2];
        const double det = aa * bb - ab * ab;
        double z1, z2;
        if (!(det > PARALLEL_TOL * aa * bb))
            continue;
        z1 = (-at * bb + ab * bt) / det;
        z2 = (aa * bt - ab * at) / det;
        count += z1 > 0 && z2 > 0;
    }
    return count;
}
