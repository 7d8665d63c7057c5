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

/* t += the products of the count <= TVG__FBLOCK pairs' monomials: t42 and the 54 entries of t24
   of degree 3 or 4 in u1 (t42 holds those of degree <= 2 in both). */
static void add_block(const double *m2, const double *m1, int count,
                      double t42[TVG__FMONO4 * TVG__FMONO2], double t24[TVG__FMONO2 * 9])
{
    tvg__fmono_add_block(t42, TVG__FMONO2, TVG__FMONO4, TVG__FMONO2, m2, m1, TVG__FMONO4, count);
    tvg__fmono_add_block(t24, 9, TVG__FMONO2, 9, m2, m1 + TVG__FMONO2, TVG__FMONO4, count);
}

void tvg__fmoments_accumulate(const double *p1, const double *p2, size_t n, double f0,
                              tvg__fmoments *m)
{
    double t42[TVG__FMONO4 * TVG__FMONO2] = {0}, t24[TVG__FMONO2 * 9] = {0};
    double m1[TVG__FBLOCK * TVG__FMONO4], m2[TVG__FBLOCK * TVG__FMONO4];
    const double s = 1.0 / f0;
    size_t a;
    int i, j, nb = 0;
    for (a = 0; a < n; a++) {
        monomials(p1[2 * a] * s, p1[2 * a + 1] * s, m1 + TVG__FMONO4 * nb);
        monomials(p2[2 * a] * s, p2[2 * a + 1] * s, m2 + TVG__FMONO4 * nb);
        if (++nb == TVG__FBLOCK) {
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

/* The bracket works in monomial space: every sum it needs is an entry of t42 or t24 whose
   monomials are sums of exponents, so G and A2, A1 are first folded onto the monomials their
   indices multiply to (the pair (k, l) of u's indices onto the degree-2 monomial u_k u_l, tvg__fmono2_of),
   and each sum that is symmetric in a pair of indices is formed once for the pair. */
/* add[6 mu + nu] = the monomial of degree <= 4 that the product of the degree-2 ones mu, nu is. */
static void monomial_products(int add[36])
{
    static const int EA[6] = {0, 1, 0, 2, 1, 0}, EB[6] = {0, 0, 1, 0, 1, 2};
    int mu, nu;
    for (mu = 0; mu < 6; mu++)
        for (nu = 0; nu < 6; nu++)
            add[6 * mu + nu] = mono(EA[mu] + EA[nu], EB[mu] + EB[nu]);
}

/* g1[j][mu][r] = sum over u2_k u2_l = mu of G[(k j), (l r)], g2[i][l][la] = sum over
   u1_k u1_r = la of G[(i k), (l r)] (j, i < 2), gs[mu][la] = sum over u2_k u2_p = mu,
   u1_l u1_r = la of G[(k l), (p r)], a2, a1 = A2, A1 by monomial. */
static void fold(const double G[81], const double A2[9], const double A1[9], double g1[2][6][3],
                 double g2[2][3][6], double gs[6][6], double a2[6], double a1[6])
{
    int i, k, l, r;
    memset(g1, 0, 2 * 6 * 3 * sizeof ***g1);
    memset(g2, 0, 2 * 3 * 6 * sizeof ***g2);
    memset(gs, 0, 6 * 6 * sizeof **gs);
    memset(a2, 0, 6 * sizeof *a2);
    memset(a1, 0, 6 * sizeof *a1);
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            for (l = 0; l < 3; l++)
                for (r = 0; r < 3; r++) {
                    const double g = G[9 * (3 * i + k) + 3 * l + r];
                    if (k < 2)
                        g1[k][tvg__fmono2_of[3 * i + l]][r] += g;
                    if (i < 2)
                        g2[i][l][tvg__fmono2_of[3 * k + r]] += g;
                    gs[tvg__fmono2_of[3 * i + l]][tvg__fmono2_of[3 * k + r]] += g;
                }
    for (k = 0; k < 9; k++) {
        a2[tvg__fmono2_of[k]] += A2[k];
        a1[tvg__fmono2_of[k]] += A1[k];
    }
}

/* F1[j][nu][q] = sum_mu,r g1[j][mu][r] t42[nu + mu][u1_r u1_q] and
   F2[i][nu][p] = sum_l,la g2[i][l][la] t24[u2_l u2_p][la + nu], for j, i = 0, 1 in the two
   lanes (each lane's sum in the order of the scalar loop). */
static void x_terms(const double *t42, const double *t24, const int add[36], double g1[2][6][3],
                    double g2[2][3][6], double F1[2][6][3], double F2[2][6][3])
{
    int nu, q, mu, r, la, j;
#if TVG__LANES == 2
    tvg__vec g1v[6][3], g2v[3][6];
    for (mu = 0; mu < 6; mu++)
        for (r = 0; r < 3; r++) {
            g1v[mu][r] = tvg__vset(g1[0][mu][r], g1[1][mu][r]);
            g2v[r][mu] = tvg__vset(g2[0][r][mu], g2[1][r][mu]);
        }
    for (nu = 0; nu < 6; nu++)
        for (q = 0; q < 3; q++) {
            const int c0 = tvg__fmono2_of[q], c1 = tvg__fmono2_of[3 + q],
                      c2 = tvg__fmono2_of[6 + q];
            tvg__vec v1 = TVG__VDUP(0.0), v2 = TVG__VDUP(0.0);
            for (mu = 0; mu < 6; mu++) {
                const double *e = t42 + TVG__FMONO2 * add[6 * nu + mu];
                v1 += g1v[mu][0] * TVG__VDUP(e[c0]);
                v1 += g1v[mu][1] * TVG__VDUP(e[c1]);
                v1 += g1v[mu][2] * TVG__VDUP(e[c2]);
            }
            for (r = 0; r < 3; r++) { /* r is l here */
                const double *e = t24 + TVG__FMONO4 * tvg__fmono2_of[3 * r + q];
                for (la = 0; la < 6; la++)
                    v2 += g2v[r][la] * TVG__VDUP(e[add[6 * la + nu]]);
            }
            for (j = 0; j < 2; j++) {
                F1[j][nu][q] = TVG__LANE(v1, j);
                F2[j][nu][q] = TVG__LANE(v2, j);
            }
        }
#else
    for (j = 0; j < 2; j++)
        for (nu = 0; nu < 6; nu++)
            for (q = 0; q < 3; q++) {
                double v1 = 0, v2 = 0;
                for (mu = 0; mu < 6; mu++) {
                    const double *e = t42 + TVG__FMONO2 * add[6 * nu + mu];
                    for (r = 0; r < 3; r++)
                        v1 += g1[j][mu][r] * e[tvg__fmono2_of[3 * r + q]];
                }
                for (r = 0; r < 3; r++) {
                    const double *e = t24 + TVG__FMONO4 * tvg__fmono2_of[3 * r + q];
                    for (la = 0; la < 6; la++)
                        v2 += g2[j][r][la] * e[add[6 * la + nu]];
                }
                F1[j][nu][q] = v1;
                F2[j][nu][q] = v2;
            }
#endif
}

void tvg__fmoments_bracket(const tvg__fmoments *m, const double G[81], const double A2[9],
                           const double A1[9], double C[81])
{
    double g1[2][6][3], g2[2][3][6], gs[6][6], a2[6], a1[6];
    double F1[2][6][3], F2[2][6][3], D2[6], D1[6], T[6][6];
    const double *t42 = m->t42, *t24 = m->t24;
    int add[36], i, j, p, q, mu, nu, la;
    monomial_products(add);
    fold(G, A2, A1, g1, g2, gs, a2, a1);
    /* X = sum w xi^T, w = V0 G xi: w_ij = [j < 2] u2_i (u2^T Y)_j + [i < 2] (Y u1)_i u1_j for the
       3x3 Y of G xi, so X_(ij),(pq) = [j < 2] F1[j][u2_i u2_p][q] + [i < 2] F2[i][u1_j u1_q][p]
       with F1 = sum G[(k j), (l r)] u2_i u2_k u2_l u2_p u1_r u1_q and
       F2 = sum G[(i k), (l r)] u2_l u2_p u1_k u1_j u1_r u1_q. */
    x_terms(t42, t24, add, g1, g2, F1, F2);
    /* D2 = sum (xi, G xi) u2 u2^T, D1 = sum (xi, G xi) u1 u1^T by monomial; T = the sums of
       tr(G V0[xi]) xi xi^T = (u2^T A2 u2 + u1^T A1 u1) u2_i u2_p u1_j u1_q by the monomials
       u2_i u2_p and u1_j u1_q. */
    for (nu = 0; nu < 6; nu++) {
        double d2 = 0, d1 = 0;
        for (mu = 0; mu < 6; mu++)
            for (la = 0; la < 6; la++) {
                d2 += gs[mu][la] * t42[TVG__FMONO2 * add[6 * mu + nu] + la];
                d1 += gs[mu][la] * t24[TVG__FMONO4 * mu + add[6 * la + nu]];
            }
        D2[nu] = d2;
        D1[nu] = d1;
        for (la = 0; la < 6; la++) {
            double v = 0;
            for (mu = 0; mu < 6; mu++) {
                v += a2[mu] * t42[TVG__FMONO2 * add[6 * mu + nu] + la];
                v += a1[mu] * t24[TVG__FMONO4 * nu + add[6 * mu + la]];
            }
            T[nu][la] = v;
        }
    }
    /* C = sum (u2^T A2 u2 + u1^T A1 u1) xi xi^T + X + X^T + (D2 (x) P + P (x) D1): exactly
       symmetric (the upper triangle is computed and mirrored). */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++) {
                    const int row = 3 * i + j, col = 3 * p + q;
                    const int ip = tvg__fmono2_of[3 * i + p], jq = tvg__fmono2_of[3 * j + q];
                    double v = T[ip][jq];
                    if (col < row)
                        continue;
                    if (j < 2) /* X_(ij),(pq) + X_(pq),(ij), F1 symmetric in i, p */
                        v += F1[j][ip][q];
                    if (q < 2)
                        v += F1[q][ip][j];
                    if (i < 2) /* F2 symmetric in j, q */
                        v += F2[i][jq][p];
                    if (p < 2)
                        v += F2[p][jq][i];
                    if (j == q && j < 2)
                        v += D2[ip];
                    if (i == p && i < 2)
                        v += D1[jq];
                    C[9 * row + col] = C[9 * col + row] = v;
                }
}
