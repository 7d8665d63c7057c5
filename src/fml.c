/* SPDX-License-Identifier: MIT */
/* Maximum likelihood F: the minimum over rank-2 F of the Sampson cost
   J = sum (xi, theta)^2 / (theta, V0[xi] theta), by Levenberg-Marquardt on the orthonormal
   representation F = U diag(cos phi, sin phi, 0) V^T (Bartoli and Sturm, "Nonlinear estimation of
   the fundamental matrix with minimal parameters", PAMI 2004): seven parameters, the rotations
   U <- U R(a), V <- V R(b) and phi, every iterate of rank 2 and unit norm. FNS followed by a rank-2
   correction, the classical route, fails to converge in a large fraction of forward-motion trials
   (SPEC section 8); this does not. J has local minima in near-planar scenes, so it is run from
   several starts and the lowest minimum is kept. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "avx2.h"
#include "fml.h"
#include "fmatrix.h"
#include "simd.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

#define NP 7
#define LAMBDA_START 1e-3
#define LAMBDA_MIN 1e-15
#define LAMBDA_MAX 1e30

typedef struct orth {
    double U[9], V[9]; /* row-major, the columns are the singular vectors */
    double phi;
} orth;

/* c = a b for 3x3 matrices in tvg__matmul's summation order (identical results), written out. */
static void mul3(const double a[9], const double b[9], double c[9])
{
    double r[9];
    r[0] = 0 + a[0] * b[0] + a[1] * b[3] + a[2] * b[6];
    r[1] = 0 + a[0] * b[1] + a[1] * b[4] + a[2] * b[7];
    r[2] = 0 + a[0] * b[2] + a[1] * b[5] + a[2] * b[8];
    r[3] = 0 + a[3] * b[0] + a[4] * b[3] + a[5] * b[6];
    r[4] = 0 + a[3] * b[1] + a[4] * b[4] + a[5] * b[7];
    r[5] = 0 + a[3] * b[2] + a[4] * b[5] + a[5] * b[8];
    r[6] = 0 + a[6] * b[0] + a[7] * b[3] + a[8] * b[6];
    r[7] = 0 + a[6] * b[1] + a[7] * b[4] + a[8] * b[7];
    r[8] = 0 + a[6] * b[2] + a[7] * b[5] + a[8] * b[8];
    memcpy(c, r, sizeof r);
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The columns of A (row-major 3x3) made orthonormal again (Gram-Schmidt, third = cross product):
   rounding would otherwise accumulate over the iterations. */
static void reorthonormalise(double A[9])
{
    double c0[3] = {A[0], A[3], A[6]}, c1[3] = {A[1], A[4], A[7]}, c2[3], d = 0;
    int i;
    tvg__unit_norm(c0, 3);
    for (i = 0; i < 3; i++)
        d += c0[i] * c1[i];
    for (i = 0; i < 3; i++)
        c1[i] -= d * c0[i];
    tvg__unit_norm(c1, 3);
    cross3(c0, c1, c2);
    for (i = 0; i < 3; i++) {
        A[3 * i] = c0[i];
        A[3 * i + 1] = c1[i];
        A[3 * i + 2] = c2[i];
    }
}

#define SVD3_SWEEPS 12

/* s (descending) and the right singular vectors (rows of vt) of the 3x3 t by one-sided Jacobi
   (Hestenes; Demmel and Veselic, "Jacobi's method is more accurate than QR", SIAM J. Matrix
   Anal. Appl. 1992): rotations of column pairs of t V until the columns are orthogonal to
   rounding, with the accuracy of an SVD and without a LAPACK call, which costs several times as
   much for 3x3. 0 for a non-finite t. */
static int svd3(const double t[9], double s[3], double vt[9])
{
    double A[9], V[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, n2[3];
    int sweep, p, q, i, rotated = 1, order[3] = {0, 1, 2};
    if (!tvg__all_finite(t, 9))
        return 0;
    memcpy(A, t, sizeof A);
    for (sweep = 0; sweep < SVD3_SWEEPS && rotated; sweep++)
        for (rotated = 0, p = 0; p < 2; p++)
            for (q = p + 1; q < 3; q++) {
                double al = 0, be = 0, ga = 0, ze, tn, c, sn;
                for (i = 0; i < 3; i++) {
                    al += A[3 * i + p] * A[3 * i + p];
                    be += A[3 * i + q] * A[3 * i + q];
                    ga += A[3 * i + p] * A[3 * i + q];
                }
                if (!(fabs(ga) > DBL_EPSILON * sqrt(al * be)))
                    continue;
                rotated = 1;
                ze = (be - al) / (2 * ga);
                tn = (ze >= 0 ? 1.0 : -1.0) / (fabs(ze) + sqrt(1 + ze * ze));
                c = 1 / sqrt(1 + tn * tn);
                sn = c * tn;
                for (i = 0; i < 3; i++) {
                    const double ap = A[3 * i + p], aq = A[3 * i + q];
                    const double vp = V[3 * i + p], vq = V[3 * i + q];
                    A[3 * i + p] = c * ap - sn * aq;
                    A[3 * i + q] = sn * ap + c * aq;
                    V[3 * i + p] = c * vp - sn * vq;
                    V[3 * i + q] = sn * vp + c * vq;
                }
            }
    for (p = 0; p < 3; p++)
        n2[p] = A[p] * A[p] + A[3 + p] * A[3 + p] + A[6 + p] * A[6 + p];
    for (p = 0; p < 2; p++) /* by decreasing norm */
        for (q = p + 1; q < 3; q++)
            if (n2[order[q]] > n2[order[p]]) {
                const int tmp = order[p];
                order[p] = order[q];
                order[q] = tmp;
            }
    for (p = 0; p < 3; p++) {
        s[p] = sqrt(n2[order[p]]);
        for (i = 0; i < 3; i++)
            vt[3 * p + i] = V[3 * i + order[p]];
    }
    return 1;
}

static int orth_from_theta(const double t[9], orth *o)
{
    double s[3], vt[9];
    int i, k;
    if (!svd3(t, s, vt))
        return TVG_ELAPACK;
    if (!(s[0] > 0))
        return TVG_ELAPACK;
    for (k = 0; k < 3; k++)
        for (i = 0; i < 3; i++)
            o->V[3 * i + k] = vt[3 * k + i];
    for (k = 0; k < 2; k++) /* u_k = t v_k / s_k; a rank-1 start gets u_1 from Gram-Schmidt */
        for (i = 0; i < 3; i++) {
            const double tv = t[3 * i] * vt[3 * k] + t[3 * i + 1] * vt[3 * k + 1] +
                              t[3 * i + 2] * vt[3 * k + 2];
            o->U[3 * i + k] = s[k] > 0 ? tv / s[k] : (i == k + 1 ? 1.0 : 0.0);
        }
    reorthonormalise(o->U);
    reorthonormalise(o->V);
    o->phi = atan2(s[1], s[0]);
    return TVG_OK;
}

static void orth_theta(const orth *o, double t[9])
{
    const double c = cos(o->phi), s = sin(o->phi);
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] = c * o->U[3 * i] * o->V[3 * j] + s * o->U[3 * i + 1] * o->V[3 * j + 1];
}

/* R = exp([w]x) (Rodrigues). */
static void rodrigues(const double w[3], double R[9])
{
    const double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], th = sqrt(th2);
    const double a = th > 1e-8 ? sin(th) / th : 1 - th2 / 6;
    const double b = th > 1e-8 ? (1 - cos(th)) / th2 : 0.5 - th2 / 24;
    const double K[9] = {0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
    double K2[9];
    int i;
    mul3(K, K, K2);
    for (i = 0; i < 9; i++)
        R[i] = (i % 4 == 0 ? 1.0 : 0.0) + a * K[i] + b * K2[i];
}

static void orth_step(const orth *o, const double d[NP], orth *out)
{
    double R[9];
    rodrigues(d, R);
    mul3(o->U, R, out->U);
    rodrigues(d + 3, R);
    mul3(o->V, R, out->V);
    reorthonormalise(out->U);
    reorthonormalise(out->V);
    out->phi = o->phi + d[6];
}

/* B = alpha u_a v_b^T + beta u_c v_d^T for the columns u of U and v of V. */
static void two_outer(const orth *o, int a, int b, double alpha, int c, int d, double beta,
                      double B[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            B[3 * i + j] = alpha * o->U[3 * i + a] * o->V[3 * j + b] +
                           beta * o->U[3 * i + c] * o->V[3 * j + d];
}

/* B[k] (9 entries) = d theta / d parameter k at the current point: U [e_k]x S V^T for the
   rotation of U, -U S [e_k]x V^T for that of V, U diag(-sin phi, cos phi, 0) V^T for phi. With
   [e_a]x = E_pq - E_qp (p = a + 2, q = a + 1 mod 3) and S = diag(d), each is a sum of two outer
   products of the columns of U and V. */
static void orth_basis(const orth *o, double B[NP][9])
{
    const double d[3] = {cos(o->phi), sin(o->phi), 0};
    int axis;
    for (axis = 0; axis < 3; axis++) {
        const int p = (axis + 2) % 3, q = (axis + 1) % 3;
        two_outer(o, p, q, d[q], q, p, -d[p], B[axis]);
        two_outer(o, p, q, -d[p], q, p, d[q], B[3 + axis]);
    }
    two_outer(o, 0, 0, -d[1], 1, 1, d[0], B[6]);
}

/* The sums of cost's pass with H over the first n - n % 4 pairs of q, in the lanes of
   src/fml_kernel.h (each lane summing every fourth pair, the four lanes added in order at the
   end: the same sums with AVX2 and without): J, the upper triangle of sum z y^T into H, g9, the
   upper triangles of D1 (with D1[8]) and D2. Pairs at both epipoles contribute nothing. */
#define FML_ACC_J 0
#define FML_ACC_G 1
#define FML_ACC_D1 10 /* entries 0, 1, 2, 4, 5, 8 */
#define FML_ACC_D2 16 /* entries 0, 1, 2, 4, 5 */
#define FML_ACC_H 21  /* the upper triangle, row by row */
#define FML_ACC_N 66
#define FML_GROUP 4 /* pairs a step of the pass */
#define KFN(name) name##_base
#if TVG__LANES == 2
#  define FML_LOAD(p, x1, y1, x2, y2)                                                              \
    ((x1) = tvg__vset((p)[0], (p)[4]), (y1) = tvg__vset((p)[1], (p)[5]),                           \
     (x2) = tvg__vset((p)[2], (p)[6]), (y2) = tvg__vset((p)[3], (p)[7]))
#else
#  define FML_LOAD(p, x1, y1, x2, y2) ((x1) = (p)[0], (y1) = (p)[1], (x2) = (p)[2], (y2) = (p)[3])
#endif
#include "fml_kernel.h"
#undef FML_LOAD
#undef KFN

/* The accumulators' sums into J, H, g9, D1, D2. */
static void scatter_sums(const double s[FML_ACC_N], double *J, double *H, double g9[9],
                         double D1[9], double D2[9])
{
    static const int d_entry[6] = {0, 1, 2, 4, 5, 8};
    int i, j, h;
    *J = s[FML_ACC_J];
    for (i = 0; i < 9; i++)
        g9[i] = s[FML_ACC_G + i];
    for (i = 0; i < 6; i++)
        D1[d_entry[i]] = s[FML_ACC_D1 + i];
    for (i = 0; i < 5; i++)
        D2[d_entry[i]] = s[FML_ACC_D2 + i];
    for (i = 0, h = FML_ACC_H; i < 9; i++)
        for (j = i; j < 9; j++)
            H[9 * i + j] = s[h++];
}

#if TVG__AVX2_BUILD
static size_t cost_lanes_avx2(const double *q, size_t n, const double t[9], double sums[FML_ACC_N]);
#endif

/* J = sum r^2, r = e / sqrt(g), e = (xi, t), g = (t, V0[xi] t), g9 = sum r grad r and the exact
   Hessian H of J / 2 in theta, over the n normalised pairs q: with k = e / g,
   grad r = (xi - k w) / sqrt(g) for w = V0[xi] t = u2 (u2^T T P) + P T u1 u1^T (T the 3x3 of t)
   and, since grad g = 2 w and the Hessian of g is 2 V0,
   grad r grad r^T + r Hess r = (xi - 2 k w)(xi - 2 k w)^T / g - k^2 V0
   (so r grad r = k (xi - k w)). The Gauss-Newton part alone converges only linearly (rate 0.9
   seen in the shallow scene), where the residual term matters. Pairs at both epipoles (g = 0)
   contribute nothing. One pass over the pairs, with one division a pair (1 / g) and no square
   root: the first term is accumulated as the products of (xi - 2 k w) / g with (xi - 2 k w);
   u1, u2 have third entry 1, which the explicit products use. */
static double cost(const double *q, size_t n, const double t[9], double H[81], double g9[9])
{
    double J, D1[9], D2[9], sums[FML_ACC_N], z[TVG__BLOCK * 9], y[TVG__BLOCK * 9];
    size_t a;
    int i, j, nb = 0;
#if TVG__AVX2_BUILD
    a = tvg__avx2_runs() ? cost_lanes_avx2(q, n, t, sums) : cost_lanes_base(q, n, t, sums);
#else
    a = cost_lanes_base(q, n, t, sums);
#endif
    scatter_sums(sums, &J, H, g9, D1, D2);
    for (; a < n; a++) { /* the last n % 4 pairs, one by one onto the lanes' sums */
        const double x1 = q[4 * a], y1 = q[4 * a + 1], x2 = q[4 * a + 2], y2 = q[4 * a + 3];
        const double a0 = t[0] * x1 + t[1] * y1 + t[2], a1 = t[3] * x1 + t[4] * y1 + t[5];
        const double a2 = t[6] * x1 + t[7] * y1 + t[8];
        const double b0 = t[0] * x2 + t[3] * y2 + t[6], b1 = t[1] * x2 + t[4] * y2 + t[7];
        const double e = x2 * a0 + y2 * a1 + a2, g = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
        double xi[9], w[9], k, ig, k2, *zk, *yk;
        if (!(g > 0))
            continue;
        ig = 1.0 / g; /* the one division of a pair */
        k = e * ig;
        J += e * k;
        zk = z + 9 * nb;
        yk = y + 9 * nb;
        xi[0] = x2 * x1, xi[1] = x2 * y1, xi[2] = x2;
        xi[3] = y2 * x1, xi[4] = y2 * y1, xi[5] = y2;
        xi[6] = x1, xi[7] = y1, xi[8] = 1;
        w[0] = x2 * b0 + a0 * x1, w[1] = x2 * b1 + a0 * y1, w[2] = a0;
        w[3] = y2 * b0 + a1 * x1, w[4] = y2 * b1 + a1 * y1, w[5] = a1;
        w[6] = b0, w[7] = b1, w[8] = 0;
        for (i = 0; i < 9; i++) {
            g9[i] += k * (xi[i] - k * w[i]);
            yk[i] = xi[i] - 2 * k * w[i];
            zk[i] = yk[i] * ig;
        }
        if (++nb == TVG__BLOCK) {
            tvg__add_products9(H, z, y, nb);
            nb = 0;
        }
        k2 = k * k; /* the upper triangles of k^2 u u^T */
        D1[0] += k2 * x1 * x1, D1[1] += k2 * x1 * y1, D1[2] += k2 * x1;
        D1[4] += k2 * y1 * y1, D1[5] += k2 * y1, D1[8] += k2;
        D2[0] += k2 * x2 * x2, D2[1] += k2 * x2 * y2, D2[2] += k2 * x2;
        D2[4] += k2 * y2 * y2, D2[5] += k2 * y2;
    }
    D2[8] = D1[8];
    if (nb > 0)
        tvg__add_products9(H, z, y, nb);
    for (i = 0; i < 3; i++)
        for (j = 0; j < i; j++) {
            D1[3 * i + j] = D1[3 * j + i];
            D2[3 * i + j] = D2[3 * j + i];
        }
    for (i = 0; i < 9; i++) /* H -= V0 of D2, D1 (tvg__v0_kron's entries, its zeros skipped) */
        for (j = i; j < 9; j++) {
            const int r = i / 3, c = i % 3, p = j / 3, l = j % 3;
            const double v = (c == l && c < 2 ? D2[3 * r + p] : 0) +
                             (r == p && r < 2 ? D1[3 * c + l] : 0);
            H[9 * j + i] = H[9 * i + j] -= v;
        }
    return J;
}

/* sum_i a_i b_i from 0 in increasing i, as the plain loop adds them, written out. */
TVG__INLINE double dot9(const double *a, const double *b)
{
    double s = 0;
    s += a[0] * b[0];
    s += a[1] * b[1];
    s += a[2] * b[2];
    s += a[3] * b[3];
    s += a[4] * b[4];
    s += a[5] * b[5];
    s += a[6] * b[6];
    s += a[7] * b[7];
    s += a[8] * b[8];
    return s;
}

/* A = B H B^T and b = B g in the seven parameters. */
static void project_normal(double B[NP][9], const double H[81], const double g[9],
                           double A[NP * NP], double b[NP])
{
    double HB[NP][9];
    int k, l, i;
    for (k = 0; k < NP; k++) {
        for (i = 0; i < 9; i++)
            HB[k][i] = dot9(H + 9 * i, B[k]);
        b[k] = dot9(B[k], g);
    }
    for (k = 0; k < NP; k++) /* exactly symmetric */
        for (l = k; l < NP; l++)
            A[NP * k + l] = A[NP * l + k] = dot9(B[k], HB[l]);
}

/* x = -(A + lambda diag(A))^-1 b by Cholesky; 0 when the damped matrix is not positive definite. */
static int damped_step(const double A[NP * NP], const double b[NP], double lambda, double x[NP])
{
    double L[NP * NP], r[NP], dmax = 0;
    int i, j, k;
    for (i = 0; i < NP; i++)
        dmax = fmax(dmax, fabs(A[NP * i + i]));
    memcpy(L, A, sizeof L);
    for (i = 0; i < NP; i++)
        L[NP * i + i] += lambda * fmax(fabs(A[NP * i + i]), 1e-12 * dmax);
    for (j = 0; j < NP; j++) { /* with the pivots' reciprocals r: one division a column */
        double d = L[NP * j + j];
        for (k = 0; k < j; k++)
            d -= L[NP * j + k] * L[NP * j + k];
        if (!(d > 0))
            return 0;
        r[j] = 1.0 / sqrt(d);
        for (i = j + 1; i < NP; i++) {
            double s = L[NP * i + j];
            for (k = 0; k < j; k++)
                s -= L[NP * i + k] * L[NP * j + k];
            L[NP * i + j] = s * r[j];
        }
    }
    for (i = 0; i < NP; i++) { /* L y = -b, then L^T x = y */
        double s = -b[i];
        for (k = 0; k < i; k++)
            s -= L[NP * i + k] * x[k];
        x[i] = s * r[i];
    }
    for (i = NP - 1; i >= 0; i--) {
        double s = x[i];
        for (k = i + 1; k < NP; k++)
            s -= L[NP * k + i] * x[k];
        x[i] = s * r[i];
    }
    return 1;
}

typedef struct lm_state {
    orth o;
    double J, H[81], g[9], A[NP * NP], b[NP];
} lm_state;

/* [e_a]x, and (K_a K_b + K_b K_a) / 2 = (e_a e_b^T + e_b e_a^T) / 2 - [a = b] I at 3 a + b: the
   values that products of the [e_a]x give exactly, as constants. */
static const double CROSS[3][9] = {{0, 0, 0, 0, 0, -1, 0, 1, 0},
                                   {0, 0, 1, 0, 0, 0, -1, 0, 0},
                                   {0, -1, 0, 1, 0, 0, 0, 0, 0}};
static const double CROSS_SYM[9][9] = {
    {0, 0, 0, 0, -1, 0, 0, 0, -1},   {0, 0.5, 0, 0.5, 0, 0, 0, 0, 0},
    {0, 0, 0.5, 0, 0, 0, 0.5, 0, 0}, {0, 0.5, 0, 0.5, 0, 0, 0, 0, 0},
    {-1, 0, 0, 0, 0, 0, 0, 0, -1},   {0, 0, 0, 0, 0, 0.5, 0, 0.5, 0},
    {0, 0, 0.5, 0, 0, 0, 0.5, 0, 0}, {0, 0, 0, 0, 0, 0.5, 0, 0.5, 0},
    {-1, 0, 0, 0, -1, 0, 0, 0, 0}};

/* X = A diag(d) and X = diag(d) A: mul3 with a diagonal factor, the same values. */
static void scale_columns(const double A[9], const double d[3], double X[9])
{
    int i;
    for (i = 0; i < 9; i++)
        X[i] = A[i] * d[i % 3];
}

static void scale_rows(const double d[3], const double A[9], double X[9])
{
    int i;
    for (i = 0; i < 9; i++)
        X[i] = d[i / 3] * A[i];
}

/* X = the second derivative of theta in the parameters k <= l at the current point, in the frame
   of U and V (theta'' = U X V^T): R(a) = I + [a]x + [a]x^2 / 2 + ..., so that two rotations of
   one side give the symmetrised product of their generators. S = diag(s), dS = diag(ds). */
static void second_derivative(int k, int l, const double s[3], const double ds[3], double X[9])
{
    const double *Kk = CROSS[k % 3], *Kl = CROSS[l % 3];
    double P[9];
    int i;
    if (l == 6) {
        if (k == 6)
            for (i = 0; i < 9; i++)
                X[i] = i % 4 == 0 ? -s[i / 3] : -0.0;
        else if (k < 3)
            scale_columns(Kk, ds, X);
        else {
            scale_rows(ds, Kk, X);
            for (i = 0; i < 9; i++)
                X[i] = -X[i];
        }
        return;
    }
    if (k < 3 && l >= 3) { /* -K_k S K_l */
        scale_columns(Kk, s, P);
        mul3(P, Kl, X);
        for (i = 0; i < 9; i++)
            X[i] = -X[i];
        return;
    }
    if (k < 3)
        scale_columns(CROSS_SYM[3 * (k % 3) + l % 3], s, X);
    else
        scale_rows(s, CROSS_SYM[3 * (k % 3) + l % 3], X);
}

/* C_kl = (g9, d^2 theta / dp_k dp_l): the curvature of the representation against the gradient,
   the part of the Hessian of J / 2 in the parameters that the theta Hessian does not give. */
static void manifold_term(const orth *o, const double g9[9], double C[NP * NP])
{
    const double c = cos(o->phi), s = sin(o->phi);
    const double S[3] = {c, s, 0}, dS[3] = {-s, c, 0};
    double T[9], Gr[9], X[9];
    int k, l, i;
    for (i = 0; i < 9; i++) /* T = U^T G */
        T[i] = o->U[i / 3] * g9[i % 3] + o->U[3 + i / 3] * g9[3 + i % 3] +
               o->U[6 + i / 3] * g9[6 + i % 3];
    mul3(T, o->V, Gr);
    for (k = 0; k < NP; k++)
        for (l = k; l < NP; l++) {
            double v = 0;
            second_derivative(k, l, S, dS, X);
            for (i = 0; i < 9; i++)
                v += Gr[i] * X[i];
            C[NP * k + l] = C[NP * l + k] = v;
        }
}

static void linearise(lm_state *s)
{
    double B[NP][9], C[NP * NP];
    int i;
    orth_basis(&s->o, B);
    project_normal(B, s->H, s->g, s->A, s->b);
    manifold_term(&s->o, s->g, C);
    for (i = 0; i < NP * NP; i++)
        s->A[i] += C[i];
}

/* The decrease of J / 2 a Newton step promises, b^T A^-1 b / 2, when A is positive definite;
   -1 when it is not (no promise). */
static double newton_decrement(const lm_state *s, double d[NP])
{
    double v = 0;
    int i;
    if (!damped_step(s->A, s->b, 0.0, d))
        return -1;
    for (i = 0; i < NP; i++)
        v -= 0.5 * s->b[i] * d[i];
    return v;
}

/* J at the step d from s (in trial); 1, and s moved there and linearised, when it is lower. */
static int take_step(const double *q, size_t n, const double d[NP], lm_state *s, lm_state *trial)
{
    double tt[9];
    orth_step(&s->o, d, &trial->o);
    orth_theta(&trial->o, tt);
    trial->J = cost(q, n, tt, trial->H, trial->g);
    if (!(trial->J < s->J))
        return 0;
    *s = *trial;
    linearise(s);
    return 1;
}

/* One start: TVG_OK once the Newton step promises a decrease of J below tol J (near a
   nondegenerate minimum Newton's method converges quadratically and the promise is the remaining
   gap), or no step of any damping decreases J; TVG_ENOCONVERGE at max_iter. The damping starts
   at *damping and is left there as it ends. With newton_first (a start in the basin of the
   minimum sought) the undamped Newton step is tried first wherever A is positive definite, and
   the damped one only when it does not decrease J: the Hessian of the robust F's refits is
   ill-conditioned (on aloe's 6950 inliers the damping had to fall from 1e-3 to 1e-11 of the
   diagonal before the steps stopped crawling: 11-13 passes a refit, 4-6 this way). From the
   starts of a global search it is not used: there it led to higher minima. */
static int lm_from(const double *q, size_t n, int max_iter, double tol, const double start[9],
                   int newton_first, double *damping, double t[9], double *J, int *iters)
{
    lm_state s, trial;
    double lambda = *damping, d[NP], tt[9];
    int st = orth_from_theta(start, &s.o), it, newton_failed = 0;
    if (st != TVG_OK)
        return st;
    orth_theta(&s.o, tt);
    s.J = cost(q, n, tt, s.H, s.g);
    linearise(&s);
    st = TVG_ENOCONVERGE;
    for (it = 0; it < max_iter; it++) {
        const double promise = newton_decrement(&s, d);
        if (promise >= 0 && 2 * promise <= tol * s.J) {
            st = TVG_OK;
            break;
        }
        /* a Newton step that failed from this s would fail again: tried once per s */
        if (newton_first && promise >= 0 && !newton_failed) {
            if (take_step(q, n, d, &s, &trial))
                continue;
            newton_failed = 1;
        }
        while (!damped_step(s.A, s.b, lambda, d) && lambda <= LAMBDA_MAX)
            lambda *= 10; /* A indefinite: damp until positive definite, at no pass's cost */
        if (lambda > LAMBDA_MAX)
            break;
        if (take_step(q, n, d, &s, &trial)) {
            lambda = fmax(lambda / 10, LAMBDA_MIN);
            newton_failed = 0;
        } else if ((lambda *= 10) > LAMBDA_MAX) {
            st = TVG_OK; /* J is at its minimum to rounding */
            break;
        }
    }
    *iters = it;
    *damping = lambda;
    orth_theta(&s.o, t);
    *J = s.J;
    return st;
}

double *tvg__fundamental_ml_pairs(const double *p1, const double *p2, size_t n, double f0,
                                  double *small)
{
    double *q = n <= TVG__ML_SMALL_PAIRS ? small : malloc(4 * n * sizeof *q);
    size_t a;
    if (!q)
        return NULL;
    for (a = 0; a < n; a++) {
        q[4 * a] = p1[2 * a] / f0, q[4 * a + 1] = p1[2 * a + 1] / f0;
        q[4 * a + 2] = p2[2 * a] / f0, q[4 * a + 3] = p2[2 * a + 1] / f0;
    }
    return q;
}

int tvg__fundamental_ml(const double *q, size_t n, int max_iter, double tol, const double *starts,
                        int count, double t[9], int *iterations)
{
    double best = HUGE_VAL;
    int k, total = 0, best_st = TVG_ELAPACK;
    for (k = 0; k < count; k++) {
        double tk[9], J = HUGE_VAL, lambda = LAMBDA_START; /* a failed start sets no J */
        int it = 0;
        const int st = lm_from(q, n, max_iter, tol, starts + 9 * k, 0, &lambda, tk, &J, &it);
        total += it;
        if (st == TVG_ELAPACK)
            continue;
        if (J < best) {
            best = J;
            best_st = st;
            memcpy(t, tk, sizeof tk);
        }
    }
    *iterations = total;
    return best_st;
}

double tvg__fundamental_ml_damping(void)
{
    return LAMBDA_START;
}

int tvg__fundamental_ml_warm(const double *q, size_t n, int max_iter, double tol,
                             const double start[9], double *damping, double t[9], int *iterations)
{
    double J = HUGE_VAL;
    int it = 0;
    const int st = lm_from(q, n, max_iter, tol, start, 1, damping, t, &J, &it);
    *iterations = it;
    return st;
}

#if TVG__AVX2_BUILD
/* ---- four lanes with AVX2 (after everything else: the region renames tvg__vec) ------------- */
#  include "avx2_begin.h"
#  define KFN(name) name##_avx2
/* four pairs (x1, y1, x2, y2) transposed into four lanes each */
#  define FML_LOAD(p, x1, y1, x2, y2)                                                              \
    do {                                                                                           \
      const __m256d r0 = _mm256_loadu_pd(p), r1 = _mm256_loadu_pd((p) + 4);                        \
      const __m256d r2 = _mm256_loadu_pd((p) + 8), r3 = _mm256_loadu_pd((p) + 12);                 \
      const __m256d u0 = _mm256_unpacklo_pd(r0, r1), u1 = _mm256_unpackhi_pd(r0, r1);              \
      const __m256d u2 = _mm256_unpacklo_pd(r2, r3), u3 = _mm256_unpackhi_pd(r2, r3);              \
      (x1) = _mm256_permute2f128_pd(u0, u2, 0x20), (y1) = _mm256_permute2f128_pd(u1, u3, 0x20);    \
      (x2) = _mm256_permute2f128_pd(u0, u2, 0x31), (y2) = _mm256_permute2f128_pd(u1, u3, 0x31);    \
    } while (0)
#  include "fml_kernel.h"
#  undef FML_LOAD
#  undef KFN

#  include "avx2_end.h"
#endif
