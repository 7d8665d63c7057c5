/* SPDX-License-Identifier: MIT */
/* Reference evaluations written from SPEC.md section 1 as printed there: xi_k (eq. 8), the 9x4
   Jacobians T_k (eq. 15), V0^(kl) = T_k T_l^T and every sum point by point with full 9x9 products.
   Slow and literal on purpose: the library computes the same quantities from moments and in 3x3
   Kronecker form, so agreement checks both. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

void ref_xi(const double p[4], double f0, double xi[3][9])
{
    const double x = p[0], y = p[1], u = p[2], v = p[3];
    const double a[3][9] = {{0, 0, 0, -f0 * x, -f0 * y, -f0 * f0, x * v, y * v, f0 * v},
                            {f0 * x, f0 * y, f0 * f0, 0, 0, 0, -x * u, -y * u, -f0 * u},
                            {-x * v, -y * v, -f0 * v, x * u, y * u, f0 * u, 0, 0, 0}};
    memcpy(xi, a, sizeof a);
}

void ref_jacobian(const double p[4], double f0, double T[3][9][4])
{
    const double x = p[0], y = p[1], u = p[2], v = p[3];
    memset(T, 0, 3 * 9 * 4 * sizeof(double));
    /* T1: row4 (-f0,0,0,0) row5 (0,-f0,0,0) row7 (y',0,0,x) row8 (0,y',0,y) row9 (0,0,0,f0) */
    T[0][3][0] = -f0;
    T[0][4][1] = -f0;
    T[0][6][0] = v;
    T[0][6][3] = x;
    T[0][7][1] = v;
    T[0][7][3] = y;
    T[0][8][3] = f0;
    /* T2: row1 (f0,0,0,0) row2 (0,f0,0,0) row7 (-x',0,-x,0) row8 (0,-x',-y,0) row9 (0,0,-f0,0) */
    T[1][0][0] = f0;
    T[1][1][1] = f0;
    T[1][6][0] = -u;
    T[1][6][2] = -x;
    T[1][7][1] = -u;
    T[1][7][2] = -y;
    T[1][8][2] = -f0;
    /* T3: row1 (-y',0,0,-x) row2 (0,-y',0,-y) row3 (0,0,0,-f0) row4 (x',0,x,0) row5 (0,x',y,0)
       row6 (0,0,f0,0) */
    T[2][0][0] = -v;
    T[2][0][3] = -x;
    T[2][1][1] = -v;
    T[2][1][3] = -y;
    T[2][2][3] = -f0;
    T[2][3][0] = u;
    T[2][3][2] = x;
    T[2][4][1] = u;
    T[2][4][2] = y;
    T[2][5][2] = f0;
}

void ref_v0(double T[3][9][4], int k, int l, double V[81])
{
    int i, j, c;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0;
            for (c = 0; c < 4; c++)
                s += T[k][i][c] * T[l][j][c];
            V[9 * i + j] = s;
        }
}

static void point(const double *p1, const double *p2, size_t a, double p[4])
{
    p[0] = p1[2 * a];
    p[1] = p1[2 * a + 1];
    p[2] = p2[2 * a];
    p[3] = p2[2 * a + 1];
}

static double dot9(const double *a, const double *b)
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += a[i] * b[i];
    return s;
}

static void matmul9(const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0;
            for (k = 0; k < 9; k++)
                s += A[9 * i + k] * B[9 * k + j];
            C[9 * i + j] = s;
        }
}

void ref_m(const double *p1, const double *p2, size_t n, double f0, double M[81])
{
    size_t a;
    int k, i, j;
    memset(M, 0, 81 * sizeof *M);
    for (a = 0; a < n; a++) {
        double p[4], xi[3][9];
        point(p1, p2, a, p);
        ref_xi(p, f0, xi);
        for (k = 0; k < 3; k++)
            for (i = 0; i < 9; i++)
                for (j = 0; j < 9; j++)
                    M[9 * i + j] += xi[k][i] * xi[k][j];
    }
}

void ref_nt(const double *p1, const double *p2, size_t n, double f0, double NT[81])
{
    size_t a;
    int k, i;
    memset(NT, 0, 81 * sizeof *NT);
    for (a = 0; a < n; a++) {
        double p[4], T[3][9][4], V[81];
        point(p1, p2, a, p);
        ref_jacobian(p, f0, T);
        for (k = 0; k < 3; k++) {
            ref_v0(T, k, k, V);
            for (i = 0; i < 81; i++)
                NT[i] += V[i];
        }
    }
}

void ref_correction(const double *p1, const double *p2, size_t n, double f0, const double G[81],
                    double C[81])
{
    size_t a;
    int k, l, i, j;
    memset(C, 0, 81 * sizeof *C);
    for (a = 0; a < n; a++) {
        double p[4], xi[3][9], T[3][9][4];
        point(p1, p2, a, p);
        ref_xi(p, f0, xi);
        ref_jacobian(p, f0, T);
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++) {
                double V[81], GV[81], VG[81], Gxl[9], tr = 0, q;
                ref_v0(T, k, l, V);
                matmul9(G, V, GV);
                matmul9(V, G, VG);
                for (i = 0; i < 9; i++)
                    tr += GV[10 * i];
                for (i = 0; i < 9; i++)
                    Gxl[i] = dot9(G + 9 * i, xi[l]);
                q = dot9(xi[k], Gxl);
                for (i = 0; i < 9; i++) {
                    const double vgxk = dot9(VG + 9 * i, xi[k]); /* (V0 G xi_k)_i */
                    for (j = 0; j < 9; j++) {
                        const double vgxk_j = dot9(VG + 9 * j, xi[k]);
                        C[9 * i + j] += tr * xi[k][i] * xi[l][j] + q * V[9 * i + j] +
                                        vgxk * xi[l][j] + vgxk_j * xi[l][i]; /* 2 S[.] */
                    }
                }
            }
    }
}

void ref_pinv2(const double V[9], double W[9])
{
    double a[9], w[3];
    int i, j, k;
    memcpy(a, V, sizeof a);
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, a, 3, w);
    memset(W, 0, 9 * sizeof *W);
    for (k = 1; k < 3; k++) /* w ascending: drop w[0] */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                W[3 * i + j] += a[3 * i + k] * a[3 * j + k] / w[k];
}

void ref_pinv9(const double A[81], int r, double P[81])
{
    double a[81], w[9];
    int i, j, k;
    memcpy(a, A, sizeof a);
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 9, a, 9, w);
    memset(P, 0, 81 * sizeof *P);
    for (k = 9 - r; k < 9; k++)
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                P[9 * i + j] += a[9 * i + k] * a[9 * j + k] / w[k];
}

/* Per point: V_kl = (h, V0^(kl) h), W = V^-_2, e_k = (xi_k, h). */
static void fns_point(const double p[4], double f0, const double h[9], double xi[3][9],
                      double T[3][9][4], double W[9], double e[3])
{
    double V[9];
    int k, l;
    ref_xi(p, f0, xi);
    ref_jacobian(p, f0, T);
    for (k = 0; k < 3; k++) {
        e[k] = dot9(xi[k], h);
        for (l = 0; l < 3; l++) {
            double V0[81], Vh[9];
            int i;
            ref_v0(T, k, l, V0);
            for (i = 0; i < 9; i++)
                Vh[i] = dot9(V0 + 9 * i, h);
            V[3 * k + l] = dot9(h, Vh);
        }
    }
    ref_pinv2(V, W);
}

double ref_fns_j(const double *p1, const double *p2, size_t n, double f0, const double h[9])
{
    double J = 0;
    size_t a;
    int k, l;
    for (a = 0; a < n; a++) {
        double p[4], xi[3][9], T[3][9][4], W[9], e[3];
        point(p1, p2, a, p);
        fns_point(p, f0, h, xi, T, W, e);
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++)
                J += W[3 * k + l] * e[k] * e[l];
    }
    return J;
}

void ref_fns_ml(const double *p1, const double *p2, size_t n, double f0, const double h[9],
                double M[81], double L[81])
{
    size_t a;
    int k, l, i, j;
    memset(M, 0, 81 * sizeof *M);
    memset(L, 0, 81 * sizeof *L);
    for (a = 0; a < n; a++) {
        double p[4], xi[3][9], T[3][9][4], W[9], e[3], v[3];
        point(p1, p2, a, p);
        fns_point(p, f0, h, xi, T, W, e);
        for (k = 0; k < 3; k++)
            v[k] = W[3 * k] * e[0] + W[3 * k + 1] * e[1] + W[3 * k + 2] * e[2];
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++) {
                double V0[81];
                ref_v0(T, k, l, V0);
                for (i = 0; i < 9; i++)
                    for (j = 0; j < 9; j++) {
                        M[9 * i + j] += W[3 * k + l] * xi[k][i] * xi[l][j];
                        L[9 * i + j] += v[k] * v[l] * V0[9 * i + j];
                    }
            }
    }
}

double max_abs_diff(const double *a, const double *b, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

double max_abs(const double *a, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(a[i]));
    return m;
}

void canon_h(const double H[9], double out[9])
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += H[i] * H[i];
    s = sqrt(s);
    if (H[8] < 0)
        s = -s;
    for (i = 0; i < 9; i++)
        out[i] = H[i] / s;
}
