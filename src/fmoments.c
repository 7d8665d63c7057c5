/* SPDX-License-Identifier: MIT */
/* Moment tables for the fundamental matrix: xi = u2 (x) u1 with u = (x, y, 1), so every sum over
   the pairs that HyperLS needs is a sum of products of at most four entries of u2 and two of u1,
   or two and four, which the tables hold by monomial. An index 0, 1, 2 of u stands for x, y, 1. */

#include <string.h>

#include "fmoments.h"
#include "simd.h"

/* The monomial x^a y^b, a + b <= 4, by degree. */
static int mono(int a, int b)
{
    static const int first[5] = {0, 1, 3, 6, 10}; /* the first monomial of each degree */
    return first[a + b] + b;
}

/* The exponents of x and y that index i of u contributes. */
static int ex(int i)
{
    return i == 0;
}
static int ey(int i)
{
    return i == 1;
}

/* 1, x, y, x^2, xy, y^2, x^3, x^2 y, x y^2, y^3, x^4, x^3 y, x^2 y^2, x y^3, y^4. */
static void monomials(double x, double y, double v[TVG__FMONO4])
{
    const double xx = x * x, xy = x * y, yy = y * y;
    v[0] = 1, v[1] = x, v[2] = y, v[3] = xx, v[4] = xy, v[5] = yy;
    v[6] = xx * x, v[7] = xx * y, v[8] = x * yy, v[9] = yy * y;
    v[10] = xx * xx, v[11] = xx * xy, v[12] = xx * yy, v[13] = xy * yy, v[14] = yy * yy;
}

#define FBLOCK 4

/* t += the products of the count <= FBLOCK pairs' monomials: t42 and the 54 entries of t24 of
   degree 3 or 4 in u1 (t42 holds those of degree <= 2 in both), a block of pairs at a time so
   that each sum is loaded and stored once per block. */
/* t[j] += sum_b c_b m1_b[j0 + j], j < len, over the FBLOCK pairs b with c_b = m2_b[i] (c points
   at m2_0[i]; the pairs' monomials are TVG__FMONO4 apart), TVG__LANES entries at a time. */
static void add_row(double *t, const double *m1, int j0, int len, const double *c)
{
    const tvg__vec c0 = TVG__VDUP(c[0]), c1 = TVG__VDUP(c[TVG__FMONO4]);
    const tvg__vec c2 = TVG__VDUP(c[2 * TVG__FMONO4]), c3 = TVG__VDUP(c[3 * TVG__FMONO4]);
    const double *a = m1 + j0;
    int j;
    for (j = 0; j + TVG__LANES <= len; j += TVG__LANES) {
        tvg__vec h, a0, a1, a2, a3;
        memcpy(&h, t + j, sizeof h);
        memcpy(&a0, a + j, sizeof a0);
        memcpy(&a1, a + TVG__FMONO4 + j, sizeof a1);
        memcpy(&a2, a + 2 * TVG__FMONO4 + j, sizeof a2);
        memcpy(&a3, a + 3 * TVG__FMONO4 + j, sizeof a3);
        h += c0 * a0 + c1 * a1 + c2 * a2 + c3 * a3;
        memcpy(t + j, &h, sizeof h);
    }
    for (; j < len; j++)
        t[j] += c[0] * a[j] + c[TVG__FMONO4] * a[TVG__FMONO4 + j] +
                c[2 * TVG__FMONO4] * a[2 * TVG__FMONO4 + j] +
                c[3 * TVG__FMONO4] * a[3 * TVG__FMONO4 + j];
}

static void add_block(const double *m2, const double *m1, int count,
                      double t42[TVG__FMONO4 * TVG__FMONO2], double t24[TVG__FMONO2 * 9])
{
    int i, j, b;
    if (count == FBLOCK) {
        for (i = 0; i < TVG__FMONO4; i++)
            add_row(t42 + TVG__FMONO2 * i, m1, 0, TVG__FMONO2, m2 + i);
        for (i = 0; i < TVG__FMONO2; i++)
            add_row(t24 + 9 * i, m1, TVG__FMONO2, 9, m2 + i);
        return;
    }
    for (b = 0; b < count; b++) {
        for (i = 0; i < TVG__FMONO4; i++)
            for (j = 0; j < TVG__FMONO2; j++)
                t42[TVG__FMONO2 * i + j] += m2[TVG__FMONO4 * b + i] * m1[TVG__FMONO4 * b + j];
        for (i = 0; i < TVG__FMONO2; i++)
            for (j = TVG__FMONO2; j < TVG__FMONO4; j++)
                t24[9 * i + j - TVG__FMONO2] += m2[TVG__FMONO4 * b + i] * m1[TVG__FMONO4 * b + j];
    }
}

void tvg__fmoments_accumulate(const double *p1, const double *p2, size_t n, double f0,
                              tvg__fmoments *m)
{
    double t42[TVG__FMONO4 * TVG__FMONO2] = {0}, t24[TVG__FMONO2 * 9] = {0};
    double m1[FBLOCK * TVG__FMONO4], m2[FBLOCK * TVG__FMONO4];
    const double s = 1.0 / f0;
    size_t a;
    int i, j, nb = 0;
    for (a = 0; a < n; a++) {
        monomials(p1[2 * a] * s, p1[2 * a + 1] * s, m1 + TVG__FMONO4 * nb);
        monomials(p2[2 * a] * s, p2[2 * a + 1] * s, m2 + TVG__FMONO4 * nb);
        if (++nb == FBLOCK) {
            add_block(m2, m1, nb, t42, t24);
            nb = 0;
        }
    }
    if (nb > 0)
        add_block(m2, m1, nb, t42, t24);
    for (i = 0; i < TVG__FMONO4; i++)
        for (j = 0; j < TVG__FMONO2; j++)
            m->t42[TVG__FMONO2 * i + j] = t42[TVG__FMONO2 * i + j];
    for (i = 0; i < TVG__FMONO2; i++)
        for (j = 0; j < TVG__FMONO4; j++)
            m->t24[TVG__FMONO4 * i + j] = j < TVG__FMONO2 ? t42[TVG__FMONO2 * i + j]
                                                          : t24[9 * i + j - TVG__FMONO2];
    m->n = (double)n;
}

/* sum u2_i u2_k u2_l u2_p u1_j u1_q. */
static double s42(const tvg__fmoments *m, int i, int k, int l, int p, int j, int q)
{
    const int a = ex(i) + ex(k) + ex(l) + ex(p), b = ey(i) + ey(k) + ey(l) + ey(p);
    return m->t42[TVG__FMONO2 * mono(a, b) + mono(ex(j) + ex(q), ey(j) + ey(q))];
}

void tvg__fmoments_first(const tvg__fmoments *m, double M[81], double S1[9], double S2[9])
{
    const double s = 1.0 / m->n;
    int i, j, p, q;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++)
                    M[9 * (3 * i + j) + 3 * p + q] = s42(m, i, p, 2, 2, j, q) * s;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            S1[3 * i + j] = s42(m, 2, 2, 2, 2, i, j) * s;
            S2[3 * i + j] = s42(m, i, j, 2, 2, 2, 2) * s;
        }
}

/* The tables by index: e42[27 i + 9 k + 3 l + p][3 j + q] = sum u2_i u2_k u2_l u2_p u1_j u1_q,
   e24[3 i + p][27 j + 9 k + 3 l + q] = sum u2_i u2_p u1_j u1_k u1_l u1_q. */
static void expand(const tvg__fmoments *m, double e42[81 * 9], double e24[9 * 81])
{
    static const int EX[3] = {1, 0, 0}, EY[3] = {0, 1, 0};
    static const int M2[9] = {3, 4, 1, 4, 5, 2, 1, 2, 0}; /* the monomial of u_j u_q, b = 3 j + q */
    int a, b, i, k, l, p;
    for (i = 0, a = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++)
                for (p = 0; p < 3; p++, a++) {
                    const int m4 = mono(EX[i] + EX[k] + EX[l] + EX[p],
                                        EY[i] + EY[k] + EY[l] + EY[p]);
                    const double *r42 = m->t42 + TVG__FMONO2 * m4, *c24 = m->t24 + m4;
                    for (b = 0; b < 9; b++) {
                        e42[9 * a + b] = r42[M2[b]];
                        e24[81 * b + a] = c24[TVG__FMONO4 * M2[b]];
                    }
                }
}

void tvg__fmoments_bracket(const tvg__fmoments *m, const double G[81], const double A2[9],
                           const double A1[9], double C[81])
{
    double e42[81 * 9], e24[9 * 81], X[81], D1[9], D2[9];
    int i, j, p, q, k, l;
    expand(m, e42, e24);
    /* X = sum w xi^T, w = V0 G xi: w_ij = [j < 2] u2_i (u2^T Y)_j + [i < 2] (Y u1)_i u1_j for the
       3x3 Y of G xi. The innermost sums are written out term by term, in the loops' order. */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++) {
                    double v = 0;
                    if (j < 2) /* G[(k j), (l r)] u2_i u2_k u2_l u2_p u1_r u1_q */
                        for (k = 0; k < 3; k++)
                            for (l = 0; l < 3; l++) {
                                const double *g = G + 9 * (3 * k + j) + 3 * l;
                                const double *e = e42 + 9 * (27 * i + 9 * k + 3 * l + p) + q;
                                v += g[0] * e[0];
                                v += g[1] * e[3];
                                v += g[2] * e[6];
                            }
                    if (i < 2) /* G[(i k), (l r)] u2_l u2_p u1_k u1_j u1_r u1_q */
                        for (k = 0; k < 3; k++)
                            for (l = 0; l < 3; l++) {
                                const double *g = G + 9 * (3 * i + k) + 3 * l;
                                const double *e = e24 + 81 * (3 * l + p) + 27 * k + 9 * j + q;
                                v += g[0] * e[0];
                                v += g[1] * e[3];
                                v += g[2] * e[6];
                            }
                    X[9 * (3 * i + j) + 3 * p + q] = v;
                }
    /* D2 = sum (xi, G xi) u2 u2^T, D1 = sum (xi, G xi) u1 u1^T. */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double v2 = 0, v1 = 0;
            for (k = 0; k < 3; k++) /* G[(k l), (p r)] */
                for (l = 0; l < 3; l++)
                    for (p = 0; p < 3; p++) {
                        const double *g = G + 27 * k + 9 * l + 3 * p;
                        const double *e2 = e42 + 9 * (27 * k + 9 * p + 3 * i + j) + 3 * l;
                        const double *e1 = e24 + 81 * (3 * k + p) + 27 * l + 3 * i + j;
                        v2 += g[0] * e2[0];
                        v1 += g[0] * e1[0];
                        v2 += g[1] * e2[1];
                        v1 += g[1] * e1[9];
                        v2 += g[2] * e2[2];
                        v1 += g[2] * e1[18];
                    }
            D2[3 * i + j] = v2;
            D1[3 * i + j] = v1;
        }
    /* C = sum (u2^T A2 u2 + u1^T A1 u1) xi xi^T + X + X^T + (D2 (x) P + P (x) D1): exactly
       symmetric (the moments and D1, D2 are symmetric in their indices and each sum runs in the
       same order for (row, col) and (col, row)), so the upper triangle is computed and mirrored. */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++) {
                    const int row = 3 * i + j, col = 3 * p + q;
                    double v;
                    if (col < row)
                        continue;
                    v = X[9 * row + col] + X[9 * col + row];
                    for (k = 0; k < 3; k++) {
                        const double *a2 = A2 + 3 * k, *a1 = A1 + 3 * k;
                        const double *e2 = e42 + 9 * (27 * k + 3 * i + p) + 3 * j + q;
                        const double *e1 = e24 + 81 * (3 * i + p) + 27 * k + 3 * j + q;
                        v += a2[0] * e2[0] + a1[0] * e1[0];
                        v += a2[1] * e2[81] + a1[1] * e1[9];
                        v += a2[2] * e2[162] + a1[2] * e1[18];
                    }
                    if (j == q && j < 2)
                        v += D2[3 * i + p];
                    if (i == p && i < 2)
                        v += D1[3 * j + q];
                    C[9 * row + col] = C[9 * col + row] = v;
                }
}
