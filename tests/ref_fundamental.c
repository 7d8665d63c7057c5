/* SPDX-License-Identifier: MIT */
/* Reference estimators of F written from SPEC.md section 8 as printed there: pixel xi and its 9x4
   Jacobian T with f0, V0 = T T^T as a full 9x9 matrix per point, every sum point by point, LAPACK
   called directly (dsyev, dsygv, dggev, dgesvd). Slow and literal on purpose: the library works in
   f0-normalised coordinates, with V0 in Kronecker form and its own minimiser, so agreement checks
   both. The ML reference is an independent minimiser: Levenberg-Marquardt with numerical
   derivatives on the column parametrisation F = [c_i, c_j, a c_i + b c_j] (the library uses the
   orthonormal representation and analytic derivatives). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static double dot9f(const double *a, const double *b)
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += a[i] * b[i];
    return s;
}

static void unit9(double *t)
{
    const double s = sqrt(dot9f(t, t));
    int i;
    for (i = 0; i < 9; i++)
        t[i] /= s;
}

void reff_xi(const double a[2], const double b[2], double f0, double xi[9])
{
    const double x1 = a[0], y1 = a[1], x2 = b[0], y2 = b[1];
    const double v[9] = {x2 * x1, x2 * y1, f0 * x2, y2 * x1, y2 * y1,
                         f0 * y2, f0 * x1, f0 * y1, f0 * f0};
    memcpy(xi, v, sizeof v);
}

/* V0 = T T^T with the columns of T = d xi / d(x1, y1, x2, y2) as printed in SPEC section 8. */
void reff_v0(const double a[2], const double b[2], double f0, double V[81])
{
    const double x1 = a[0], y1 = a[1], x2 = b[0], y2 = b[1];
    const double T[4][9] = {{x2, 0, 0, y2, 0, 0, f0, 0, 0},
                            {0, x2, 0, 0, y2, 0, 0, f0, 0},
                            {x1, y1, f0, 0, 0, 0, 0, 0, 0},
                            {0, 0, 0, x1, y1, f0, 0, 0, 0}};
    int i, j, c;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0;
            for (c = 0; c < 4; c++)
                s += T[c][i] * T[c][j];
            V[9 * i + j] = s;
        }
}

static double quad9(const double V[81], const double t[9])
{
    double s = 0;
    int i, j;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            s += t[i] * V[9 * i + j] * t[j];
    return s;
}

double reff_j(const double *p1, const double *p2, size_t n, double f0, const double t[9])
{
    double J = 0, xi[9], V[81];
    size_t a;
    for (a = 0; a < n; a++) {
        double e;
        reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
        reff_v0(p1 + 2 * a, p2 + 2 * a, f0, V);
        e = dot9f(xi, t);
        J += e * e / quad9(V, t);
    }
    return J;
}

/* Eigenvalues ascending, eigenvectors in the columns of Z (row-major), by dsyev. */
static void eig9(const double A[81], double w[9], double Z[81])
{
    memcpy(Z, A, 81 * sizeof *Z);
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 9, Z, 9, w);
}

static void column(const double Z[81], int k, double t[9])
{
    int i;
    for (i = 0; i < 9; i++)
        t[i] = Z[9 * i + k];
}

/* N t = mu M t, the largest |mu| (dsygv); else M t = lambda N t, the smallest |lambda| (dggev). */
static void generalised_ref(const double N[81], const double M[81], double t[9])
{
    double a[81], b[81], w[9], ar[9], ai[9], be[9], vl[1], vr[81], best = HUGE_VAL;
    int j, jb = 0;
    memcpy(a, N, sizeof a);
    memcpy(b, M, sizeof b);
    if (LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', 9, a, 9, b, 9, w) == 0) {
        column(a, fabs(w[0]) > fabs(w[8]) ? 0 : 8, t);
        unit9(t);
        return;
    }
    memcpy(a, M, sizeof a);
    memcpy(b, N, sizeof b);
    LAPACKE_dggev(LAPACK_ROW_MAJOR, 'N', 'V', 9, a, 9, b, 9, ar, ai, be, vl, 1, vr, 9);
    for (j = 0; j < 9; j++)
        if (ai[j] == 0 && be[j] != 0 && fabs(ar[j] / be[j]) < best) {
            best = fabs(ar[j] / be[j]);
            jb = j;
        }
    column(vr, jb, t);
    unit9(t);
}

void reff_algebraic(const double *p1, const double *p2, size_t n, double f0, int method,
                    double t[9])
{
    double M[81] = {0}, NT[81] = {0}, N[81], C[81] = {0}, w[9], Z[81], G[81] = {0};
    double xi[9], V[81];
    size_t a;
    int i, j, k;
    for (a = 0; a < n; a++) {
        reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
        reff_v0(p1 + 2 * a, p2 + 2 * a, f0, V);
        for (i = 0; i < 81; i++) {
            M[i] += xi[i / 9] * xi[i % 9] / (double)n;
            NT[i] += V[i] / (double)n;
        }
    }
    eig9(M, w, Z);
    if (method == TVG_FUNDAMENTAL_LS) {
        column(Z, 0, t);
        return;
    }
    memcpy(N, NT, sizeof N);
    if (method == TVG_FUNDAMENTAL_HYPERLS) {
        for (k = 1; k < 9; k++) /* M^-: the rank-8 pseudo-inverse */
            for (i = 0; i < 9; i++)
                for (j = 0; j < 9; j++)
                    G[9 * i + j] += Z[9 * i + k] * Z[9 * j + k] / w[k];
        for (a = 0; a < n; a++) {
            double trGV = 0, xGx = 0, VG[81], VGx[9];
            reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
            reff_v0(p1 + 2 * a, p2 + 2 * a, f0, V);
            for (i = 0; i < 9; i++)
                for (j = 0; j < 9; j++) {
                    double s = 0;
                    for (k = 0; k < 9; k++)
                        s += V[9 * i + k] * G[9 * k + j];
                    VG[9 * i + j] = s;
                }
            for (i = 0; i < 9; i++) {
                trGV += VG[9 * i + i];
                VGx[i] = dot9f(VG + 9 * i, xi);
            }
            for (i = 0; i < 9; i++)
                for (j = 0; j < 9; j++)
                    xGx += xi[i] * G[9 * i + j] * xi[j];
            for (i = 0; i < 9; i++) /* 2 S[V G xi xi^T] = VGx xi^T + xi VGx^T */
                for (j = 0; j < 9; j++)
                    C[9 * i + j] += trGV * xi[i] * xi[j] + xGx * V[9 * i + j] + VGx[i] * xi[j] +
                                    xi[i] * VGx[j];
        }
        for (i = 0; i < 81; i++)
            N[i] -= C[i] / ((double)n * (double)n);
    }
    generalised_ref(N, M, t);
}

/* The 3x3 full SVD: A = U diag(s) V^T (row-major U, Vt). */
static void svd3(const double A[9], double U[9], double s[3], double Vt[9])
{
    double a[9], sup[2];
    memcpy(a, A, sizeof a);
    LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'A', 'A', 3, 3, a, 3, s, U, 3, Vt, 3, sup);
}

static void cofactor_ref(const double t[9], double c[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            const int r0 = (i + 1) % 3, r1 = (i + 2) % 3, c0 = (j + 1) % 3, c1 = (j + 2) % 3;
            c[3 * i + j] = t[3 * r0 + c0] * t[3 * r1 + c1] - t[3 * r0 + c1] * t[3 * r1 + c0];
        }
}

void reff_rank2(const double *p1, const double *p2, size_t n, double f0, double t[9])
{
    double Mw[81] = {0}, w[9], Z[81], G[81] = {0}, P[81], V[81], tmp[81], xi[9], V0[81];
    size_t a;
    int i, j, k, it;
    for (a = 0; a < n; a++) {
        reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
        reff_v0(p1 + 2 * a, p2 + 2 * a, f0, V0);
        {
            const double g = quad9(V0, t);
            for (i = 0; i < 81; i++)
                Mw[i] += xi[i / 9] * xi[i % 9] / g / (double)n;
        }
    }
    eig9(Mw, w, Z);
    for (k = 1; k < 9; k++)
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                G[9 * i + j] += Z[9 * i + k] * Z[9 * j + k] / w[k];
    for (it = 0; it < 50; it++) {
        double c[9], Vc[9], num, den;
        for (i = 0; i < 81; i++)
            P[i] = (i / 9 == i % 9 ? 1.0 : 0.0) - t[i / 9] * t[i % 9];
        if (it == 0)
            memcpy(V, G, sizeof V);
        for (i = 0; i < 9; i++) /* V <- P V P */
            for (j = 0; j < 9; j++) {
                double s = 0;
                for (k = 0; k < 9; k++)
                    s += P[9 * i + k] * V[9 * k + j];
                tmp[9 * i + j] = s;
            }
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                double s = 0;
                for (k = 0; k < 9; k++)
                    s += tmp[9 * i + k] * P[9 * k + j];
                V[9 * i + j] = s;
            }
        cofactor_ref(t, c);
        num = dot9f(c, t);
        if (fabs(num) < 1e-16)
            break;
        for (i = 0; i < 9; i++)
            Vc[i] = dot9f(V + 9 * i, c);
        den = 3 * dot9f(c, Vc);
        for (i = 0; i < 9; i++)
            t[i] -= num * Vc[i] / den;
        unit9(t);
    }
    { /* exactly rank 2 */
        double U[9], s[3], Vt[9];
        svd3(t, U, s, Vt);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                t[3 * i + j] = U[3 * i] * s[0] * Vt[j] + U[3 * i + 1] * s[1] * Vt[3 + j];
        unit9(t);
    }
}

/* Hartley's 8-point algorithm: centroid, mean distance sqrt(2), the smallest right singular vector
   of the stacked n x 9 system (dgesvd), SVD truncation, denormalisation; pixel F out. */
void reff_8point(const double *p1, const double *p2, size_t n, double F[9])
{
    double c[2][2] = {{0, 0}, {0, 0}}, sc[2] = {0, 0}, *A, s[9], U[1], Vt[81], sup[8];
    double G[9], Ug[9], sg[3], Vg[9], T[2][9], tmp[9];
    const double *p[2] = {p1, p2};
    size_t a;
    int im, i, j, k;
    for (im = 0; im < 2; im++) {
        for (a = 0; a < n; a++)
            for (k = 0; k < 2; k++)
                c[im][k] += p[im][2 * a + k] / (double)n;
        for (a = 0; a < n; a++)
            sc[im] += hypot(p[im][2 * a] - c[im][0], p[im][2 * a + 1] - c[im][1]) / (double)n;
        sc[im] = sqrt(2.0) / sc[im];
        memset(T[im], 0, sizeof T[im]);
        T[im][0] = T[im][4] = sc[im];
        T[im][2] = -sc[im] * c[im][0];
        T[im][5] = -sc[im] * c[im][1];
        T[im][8] = 1;
    }
    A = (double *)malloc(9 * n * sizeof *A);
    for (a = 0; a < n; a++) {
        const double x1 = (p1[2 * a] - c[0][0]) * sc[0], y1 = (p1[2 * a + 1] - c[0][1]) * sc[0];
        const double x2 = (p2[2 * a] - c[1][0]) * sc[1], y2 = (p2[2 * a + 1] - c[1][1]) * sc[1];
        const double r[9] = {x2 * x1, x2 * y1, x2, y2 * x1, y2 * y1, y2, x1, y1, 1};
        memcpy(A + 9 * a, r, sizeof r);
    }
    LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)n, 9, A, 9, s, U, 1, Vt, 9, sup);
    free(A);
    memcpy(G, Vt + 72, sizeof G);
    svd3(G, Ug, sg, Vg);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] = Ug[3 * i] * sg[0] * Vg[j] + Ug[3 * i + 1] * sg[1] * Vg[3 + j];
    for (i = 0; i < 3; i++) /* F = T2^T G T1 */
        for (j = 0; j < 3; j++) {
            tmp[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                tmp[3 * i + j] += G[3 * i + k] * T[0][3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            F[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                F[3 * i + j] += T[1][3 * k + i] * tmp[3 * k + j];
        }
}

/* ---- the independent ML minimiser ---------------------------------------------------------- */

typedef struct colparam {
    int i, j, k; /* column k = a column i + b column j */
} colparam;

static void col_theta(const colparam *cp, const double p[8], double t[9])
{
    int r;
    for (r = 0; r < 3; r++) {
        t[3 * r + cp->i] = p[r];
        t[3 * r + cp->j] = p[3 + r];
        t[3 * r + cp->k] = p[6] * p[r] + p[7] * p[3 + r];
    }
}

static void residuals(const double *p1, const double *p2, size_t n, double f0, const double t[9],
                      double *r)
{
    double xi[9], V[81];
    size_t a;
    for (a = 0; a < n; a++) {
        reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
        reff_v0(p1 + 2 * a, p2 + 2 * a, f0, V);
        r[a] = dot9f(xi, t) / sqrt(quad9(V, t));
    }
}

double reff_ml(const double *p1, const double *p2, size_t n, double f0, const double start[9],
               double t[9])
{
    double U[9], s[3], Vt[9], p[8], *r = malloc(n * sizeof *r), *rt = malloc(n * sizeof *rt);
    double *Jc = malloc(8 * n * sizeof *Jc), lambda = 1e-3, J;
    colparam cp;
    size_t a;
    int it, q, u, stall = 0;
    svd3(start, U, s, Vt);
    { /* the dependent column: the largest entry of the right null vector */
        const double *v = Vt + 6;
        cp.k = fabs(v[0]) >= fabs(v[1]) && fabs(v[0]) >= fabs(v[2]) ? 0
               : fabs(v[1]) >= fabs(v[2])                           ? 1
                                                                    : 2;
        cp.i = (cp.k + 1) % 3;
        cp.j = (cp.k + 2) % 3;
        for (q = 0; q < 3; q++) {
            p[q] = start[3 * q + cp.i];
            p[3 + q] = start[3 * q + cp.j];
        }
        p[6] = -v[cp.i] / v[cp.k]; /* F v = 0: c_k = -(v_i c_i + v_j c_j) / v_k */
        p[7] = -v[cp.j] / v[cp.k];
    }
    col_theta(&cp, p, t);
    residuals(p1, p2, n, f0, t, r);
    J = 0;
    for (a = 0; a < n; a++)
        J += r[a] * r[a];
    for (it = 0; it < 500 && stall < 8; it++) {
        double A[64], g[8], d[8], pt[8], Jt = 0;
        for (q = 0; q < 8; q++) { /* central differences */
            const double h = 1e-6 * fmax(fabs(p[q]), 1e-3);
            double pp[8], tp[9];
            memcpy(pp, p, sizeof pp);
            pp[q] = p[q] + h;
            col_theta(&cp, pp, tp);
            residuals(p1, p2, n, f0, tp, rt);
            for (a = 0; a < n; a++)
                Jc[8 * a + q] = rt[a];
            pp[q] = p[q] - h;
            col_theta(&cp, pp, tp);
            residuals(p1, p2, n, f0, tp, rt);
            for (a = 0; a < n; a++)
                Jc[8 * a + q] = (Jc[8 * a + q] - rt[a]) / (2 * h);
        }
        for (q = 0; q < 8; q++) {
            g[q] = 0;
            for (a = 0; a < n; a++)
                g[q] += Jc[8 * a + q] * r[a];
            for (u = 0; u < 8; u++) {
                double v = 0;
                for (a = 0; a < n; a++)
                    v += Jc[8 * a + q] * Jc[8 * a + u];
                A[8 * q + u] = v;
            }
        }
        for (;;) {
            double B[64];
            memcpy(B, A, sizeof B);
            for (q = 0; q < 8; q++) {
                B[9 * q] += lambda * A[9 * q] + 1e-300;
                d[q] = -g[q];
            }
            if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 8, 1, B, 8, d, 1) == 0)
                break;
            lambda *= 10;
        }
        for (q = 0; q < 8; q++)
            pt[q] = p[q] + d[q];
        {
            double tt[9];
            col_theta(&cp, pt, tt);
            residuals(p1, p2, n, f0, tt, rt);
            for (a = 0; a < n; a++)
                Jt += rt[a] * rt[a];
            if (Jt < J) {
                stall = J - Jt < 1e-15 * J ? stall + 1 : 0;
                memcpy(p, pt, sizeof p);
                memcpy(r, rt, n * sizeof *r);
                memcpy(t, tt, sizeof tt);
                J = Jt;
                lambda = fmax(lambda / 10, 1e-12);
            } else {
                lambda *= 10;
                stall++;
            }
        }
    }
    unit9(t);
    free(r);
    free(rt);
    free(Jc);
    return reff_j(p1, p2, n, f0, t);
}
