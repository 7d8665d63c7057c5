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

/* The columns T[c] of T = d xi / d(x1, y1, x2, y2) as printed in SPEC section 8. */
static void t_columns(const double a[2], const double b[2], double f0, double T[4][9])
{
    const double x1 = a[0], y1 = a[1], x2 = b[0], y2 = b[1];
    const double Tc[4][9] = {{x2, 0, 0, y2, 0, 0, f0, 0, 0},
                             {0, x2, 0, 0, y2, 0, 0, f0, 0},
                             {x1, y1, f0, 0, 0, 0, 0, 0, 0},
                             {0, 0, 0, x1, y1, f0, 0, 0, 0}};
    memcpy(T, Tc, sizeof Tc);
}

/* V0 = T T^T. */
void reff_v0(const double a[2], const double b[2], double f0, double V[81])
{
    double T[4][9];
    int i, j, c;
    t_columns(a, b, f0, T);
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

/* ---- an independent global minimiser: the profile of J over the epipole of image 1 ---------- */
/* Every rank-2 F has a right null vector e1 (F e1 = 0), and the F with F e1 = 0 are F = C B^T
   (B = [b1 b2] a basis of e1's orthogonal complement, C 3x2): for fixed e1 a six-parameter
   problem, solved here by FNS on the literal xi and T of SPEC section 8 (dsyev per step). Its
   minimum over e1, the profile, is scanned on a regular pixel grid around image 1's points, a far
   field of rings and at every x1 (where the profile dips: the pair then satisfies F x1 = 0), and
   the lowest candidates are refined by Nelder-Mead on the profile. The library searches the
   epipole of image 2 on a spiral (and at every x1 by the transposed problem), with an algebraic
   start and one FNS step and then
   Levenberg-Marquardt in seven parameters: a different parametrisation and minimiser. */

typedef struct ref_pairs {
    size_t n;
    double *xi, *T; /* per pair: xi (9) and T (9 x 4, row-major), pixels with f0 */
} ref_pairs;

static void epipole1_basis(const double e[3], double B[6])
{
    double a[3];
    int i;
    if (fabs(e[2]) < 0.9) /* a = e x z */
        a[0] = e[1], a[1] = -e[0], a[2] = 0;
    else /* a = e x x */
        a[0] = 0, a[1] = e[2], a[2] = -e[1];
    for (i = 0; i < 3; i++)
        B[i] = a[i] / sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    B[3] = e[1] * B[2] - e[2] * B[1];
    B[4] = e[2] * B[0] - e[0] * B[2];
    B[5] = e[0] * B[1] - e[1] * B[0];
}

/* t = vec(C B^T) for c = (C_00, C_01, C_10, C_11, C_20, C_21), and K^T x for a 9-vector x. */
static void c_theta(const double B[6], const double c[6], double t[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] = c[2 * i] * B[j] + c[2 * i + 1] * B[3 + j];
}

static void k_transpose(const double B[6], const double *x, int stride, double y[6])
{
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 2; k++)
            y[2 * i + k] = B[3 * k] * x[stride * (3 * i)] + B[3 * k + 1] * x[stride * (3 * i + 1)] +
                           B[3 * k + 2] * x[stride * (3 * i + 2)];
}

/* The eigenvector of the 6x6 symmetric A for the eigenvalue of least absolute value (smallest
   value for PSD A), by dsyev. */
static void nearest_zero6(const double A[36], double c[6])
{
    double a[36], w[6];
    int k, best = 0;
    memcpy(a, A, sizeof a);
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 6, a, 6, w);
    for (k = 1; k < 6; k++)
        if (fabs(w[k]) < fabs(w[best]))
            best = k;
    for (k = 0; k < 6; k++)
        c[k] = a[6 * k + best];
}

/* J of C (pixels^2) and, when X, the FNS matrix sum a a^T / g - sum (e / g)^2 (K^T T)(K^T T)^T
   with a = K^T xi, g = |T^T t|^2 = (t, V0 t), e = (xi, t). */
static double profile1_pass(const ref_pairs *d, const double B[6], const double c[6], double *X)
{
    double t[9], J = 0;
    size_t p;
    int i, j, k;
    c_theta(B, c, t);
    if (X)
        memset(X, 0, 36 * sizeof *X);
    for (p = 0; p < d->n; p++) {
        const double *xi = d->xi + 9 * p, *T = d->T + 36 * p;
        double a[6], Tk[4][6], g = 0, e = dot9f(xi, t);
        for (k = 0; k < 4; k++) {
            double s = 0;
            for (i = 0; i < 9; i++)
                s += T[4 * i + k] * t[i];
            g += s * s;
        }
        if (!(g > 0))
            continue;
        J += e * e / g;
        if (!X)
            continue;
        k_transpose(B, xi, 1, a);
        for (k = 0; k < 4; k++)
            k_transpose(B, T + k, 4, Tk[k]);
        for (i = 0; i < 6; i++)
            for (j = 0; j < 6; j++) {
                double v = a[i] * a[j] / g;
                for (k = 0; k < 4; k++)
                    v -= (e / g) * (e / g) * Tk[k][i] * Tk[k][j];
                X[6 * i + j] += v;
            }
    }
    return J;
}

/* The profile at the unit normalised e1: FNS from the least-squares C, at most `steps` steps
   (until J changes by less than 1e-13 relative); the lowest J seen, its unit t. */
static double profile1(const ref_pairs *d, const double e[3], int steps, double t[9])
{
    double B[6], c[6], A[36] = {0}, X[36], a[6], J, best = HUGE_VAL, cb[6];
    size_t p;
    int i, j, s;
    epipole1_basis(e, B);
    for (p = 0; p < d->n; p++) {
        k_transpose(B, d->xi + 9 * p, 1, a);
        for (i = 0; i < 6; i++)
            for (j = 0; j < 6; j++)
                A[6 * i + j] += a[i] * a[j];
    }
    nearest_zero6(A, c);
    for (s = 0; s <= steps; s++) {
        J = profile1_pass(d, B, c, s < steps ? X : NULL);
        if (J < best) {
            const int settled = best - J < 1e-13 * J;
            best = J;
            memcpy(cb, c, sizeof cb);
            if (settled)
                break;
        }
        if (s < steps)
            nearest_zero6(X, c);
    }
    c_theta(B, cb, t);
    unit9(t);
    return best;
}

/* e = N(e0 + s0 u + s1 v) on the tangent frame (u, v) of e0. */
static void tangent_point(const double e0[3], const double u[3], const double v[3],
                          const double s[2], double e[3])
{
    int i;
    double r = 0;
    for (i = 0; i < 3; i++) {
        e[i] = e0[i] + s[0] * u[i] + s[1] * v[i];
        r += e[i] * e[i];
    }
    for (i = 0; i < 3; i++)
        e[i] /= sqrt(r);
}

#define NM_EVALS 120
#define NM_STEPS 12

/* A Nelder-Mead search on the profile in the tangent plane (u, v) of e0: its evaluations, the
   lowest J seen and its F. */
typedef struct nm_search {
    const ref_pairs *d;
    const double *e0, *u, *v;
    int evals;
    double best, *t;
} nm_search;

/* The profile at the tangent point s, counted, the best kept. */
static double nm_eval(nm_search *ns, const double s[2])
{
    double e[3], tt[9], f;
    tangent_point(ns->e0, ns->u, ns->v, s, e);
    f = profile1(ns->d, e, NM_STEPS, tt);
    ns->evals++;
    if (f < ns->best) {
        ns->best = f;
        memcpy(ns->t, tt, sizeof tt);
    }
    return f;
}

/* Nelder-Mead on the profile from e0 with the initial step h (radians); t gets the best F. */
static double nelder_mead1(const ref_pairs *d, const double e0[3], double h, double t[9])
{
    double uv[6], S[3][2], f[3];
    nm_search ns;
    int i, k;
    epipole1_basis(e0, uv);
    ns.d = d, ns.e0 = e0, ns.u = uv, ns.v = uv + 3, ns.evals = 0, ns.best = HUGE_VAL, ns.t = t;
    for (k = 0; k < 3; k++) {
        S[k][0] = k == 1 ? h : 0;
        S[k][1] = k == 2 ? h : 0;
        f[k] = nm_eval(&ns, S[k]);
    }
    while (ns.evals < NM_EVALS) {
        int lo = 0, hi = 0, mid;
        double cen[2], xr[2], fr;
        for (k = 1; k < 3; k++) {
            if (f[k] < f[lo])
                lo = k;
            if (f[k] > f[hi])
                hi = k;
        }
        mid = 3 - lo - hi;
        if (lo == hi || f[hi] - f[lo] <= 1e-12 * f[lo])
            break;
        for (i = 0; i < 2; i++) {
            cen[i] = (S[lo][i] + S[mid][i]) / 2;
            xr[i] = 2 * cen[i] - S[hi][i];
        }
        fr = nm_eval(&ns, xr);
        if (fr < f[lo]) { /* expand */
            double xe[2], fe;
            for (i = 0; i < 2; i++)
                xe[i] = 3 * cen[i] - 2 * S[hi][i];
            fe = nm_eval(&ns, xe);
            if (fe < fr) {
                memcpy(S[hi], xe, sizeof xe);
                f[hi] = fe;
            } else {
                memcpy(S[hi], xr, sizeof xr);
                f[hi] = fr;
            }
        } else if (fr < f[mid]) {
            memcpy(S[hi], xr, sizeof xr);
            f[hi] = fr;
        } else { /* contract towards the better of hi and its reflection */
            double xc[2], fc;
            const int outside = fr < f[hi];
            for (i = 0; i < 2; i++)
                xc[i] = cen[i] + (outside ? 0.5 : -0.5) * (cen[i] - S[hi][i]);
            fc = nm_eval(&ns, xc);
            if (fc < fmin(fr, f[hi])) {
                memcpy(S[hi], xc, sizeof xc);
                f[hi] = fc;
            } else { /* shrink towards lo */
                for (k = 0; k < 3; k++) {
                    if (k == lo)
                        continue;
                    for (i = 0; i < 2; i++)
                        S[k][i] = (S[k][i] + S[lo][i]) / 2;
                    f[k] = nm_eval(&ns, S[k]);
                }
            }
        }
    }
    return ns.best;
}

#define GRID_X 32
#define GRID_Y 24
#define RINGS 7
#define RING_ANGLES 16
#define SCAN_STEPS 3
#define GRID_MINIMA 4
#define RING_MINIMA 2
#define DIP_MINIMA 4

/* The indices of the lowest `count` values of f[0..m) with keep[k] set (all for keep NULL),
   ascending, in best; returns how many. */
static int lowest_of(const double *f, const int *keep, int m, int count, int *best)
{
    int k, r, got = 0;
    for (k = 0; k < m; k++) {
        if ((keep && !keep[k]) || (got == count && f[k] >= f[best[count - 1]]))
            continue;
        r = got < count ? got++ : count - 1;
        for (; r > 0 && f[best[r - 1]] > f[k]; r--)
            best[r] = best[r - 1];
        best[r] = k;
    }
    return got;
}

double reff_ml_global(const double *p1, const double *p2, size_t n, double f0, double t[9])
{
    const int ng = GRID_X * GRID_Y, nr = RINGS * RING_ANGLES + RING_ANGLES;
    const int m = ng + nr + (int)n;
    ref_pairs d;
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL}, tt[9];
    double *E = malloc(3 * (size_t)m * sizeof *E), *f = malloc((size_t)m * sizeof *f), Jbest;
    int *keep = calloc((size_t)ng, sizeof *keep), cand[GRID_MINIMA + RING_MINIMA + DIP_MINIMA];
    int k, i, j, nc = 0, got;
    size_t p;
    d.n = n;
    d.xi = malloc(9 * n * sizeof *d.xi);
    d.T = malloc(36 * n * sizeof *d.T);
    for (p = 0; p < n; p++) {
        const double *a = p1 + 2 * p, *b = p2 + 2 * p;
        double Tc[4][9];
        t_columns(a, b, f0, Tc);
        reff_xi(a, b, f0, d.xi + 9 * p);
        for (i = 0; i < 9; i++)
            for (k = 0; k < 4; k++)
                d.T[36 * p + 4 * i + k] = Tc[k][i];
        for (i = 0; i < 2; i++) {
            lo[i] = fmin(lo[i], a[i]);
            hi[i] = fmax(hi[i], a[i]);
        }
    }
    for (j = 0; j < GRID_Y; j++) /* the box of image 1's points, half its size added each side */
        for (i = 0; i < GRID_X; i++) {
            double *e = E + 3 * (GRID_X * j + i);
            e[0] = (lo[0] + (hi[0] - lo[0]) * (-0.5 + 2.0 * i / (GRID_X - 1))) / f0;
            e[1] = (lo[1] + (hi[1] - lo[1]) * (-0.5 + 2.0 * j / (GRID_Y - 1))) / f0;
            e[2] = 1;
        }
    for (j = 0; j <= RINGS; j++) /* rings at 2, 4, 8, ... box sizes, the last at infinity */
        for (i = 0; i < RING_ANGLES; i++) {
            const double a = 6.283185307179586 * i / RING_ANGLES,
                         r = (hi[0] - lo[0]) * pow(2, j + 1);
            double *e = E + 3 * (ng + RING_ANGLES * j + i);
            e[0] = j < RINGS ? ((lo[0] + hi[0]) / 2 + r * cos(a)) / f0 : cos(a);
            e[1] = j < RINGS ? ((lo[1] + hi[1]) / 2 + r * sin(a)) / f0 : sin(a);
            e[2] = j < RINGS ? 1 : 0;
        }
    for (p = 0; p < n; p++) { /* the dips */
        double *e = E + 3 * (ng + nr + (int)p);
        e[0] = p1[2 * p] / f0, e[1] = p1[2 * p + 1] / f0, e[2] = 1;
    }
    for (k = 0; k < m; k++) {
        const double r = sqrt(E[3 * k] * E[3 * k] + E[3 * k + 1] * E[3 * k + 1] +
                              E[3 * k + 2] * E[3 * k + 2]);
        for (i = 0; i < 3; i++)
            E[3 * k + i] /= r;
        f[k] = profile1(&d, E + 3 * k, SCAN_STEPS, tt);
    }
    for (j = 0; j < GRID_Y; j++) /* the grid's local minima (8 neighbours) */
        for (i = 0; i < GRID_X; i++) {
            int di, dj, lowest = 1;
            for (dj = -1; dj <= 1; dj++)
                for (di = -1; di <= 1; di++)
                    if ((di || dj) && i + di >= 0 && i + di < GRID_X && j + dj >= 0 &&
                        j + dj < GRID_Y && f[GRID_X * (j + dj) + i + di] < f[GRID_X * j + i])
                        lowest = 0;
            keep[GRID_X * j + i] = lowest;
        }
    got = lowest_of(f, keep, ng, GRID_MINIMA, cand);
    nc += got;
    got = lowest_of(f + ng, NULL, nr, RING_MINIMA, cand + nc);
    for (k = 0; k < got; k++)
        cand[nc + k] += ng;
    nc += got;
    got = lowest_of(f + ng + nr, NULL, (int)n, DIP_MINIMA, cand + nc);
    for (k = 0; k < got; k++)
        cand[nc + k] += ng + nr;
    nc += got;
    Jbest = HUGE_VAL;
    for (k = 0; k < nc; k++) {
        const int c = cand[k];
        const double h = c < ng        ? 2.0 * (hi[0] - lo[0]) / (GRID_X - 1) / f0
                         : c < ng + nr ? 0.2
                                       : 0.01;
        const double J = nelder_mead1(&d, E + 3 * c, h, tt);
        if (J < Jbest) {
            Jbest = J;
            memcpy(t, tt, sizeof tt);
        }
    }
    free(E);
    free(f);
    free(keep);
    free(d.xi);
    free(d.T);
    return reff_j(p1, p2, n, f0, t);
}
