/* SPDX-License-Identifier: MIT */
/* The moment tables of the fundamental matrix's HyperLS (src/fmoments.c): one pass over the pairs
   accumulates the sums of x2^a y2^b x1^c y1^d (a + b <= 4 with c + d <= 2, and a + b <= 2 with
   c + d <= 4) of the f0-normalised points, from which M = (1/n) sum xi xi^T, the second moments
   of the points and HyperLS's bracket C follow for any G by contractions whose cost does not
   grow with n (as the homography's moment tables do for its HyperLS). */
#ifndef TVG_FMOMENTS_H
#define TVG_FMOMENTS_H

#include <stddef.h>

/* Monomials of (x, y) of degree <= 4, by degree: 1, x, y, x^2, xy, y^2, x^3, ...; the first 6
   are those of degree <= 2. */
#define TVG__FMONO4 15
#define TVG__FMONO2 6

typedef struct tvg__fmoments {
    double t42[TVG__FMONO4 * TVG__FMONO2]; /* [u2 monomial of degree <= 4][u1 one of <= 2] */
    double t24[TVG__FMONO2 * TVG__FMONO4]; /* [u2 monomial of degree <= 2][u1 one of <= 4] */
    double n;
} tvg__fmoments;

/* The tables of the n pairs (pixels), normalised by f0. */
void tvg__fmoments_accumulate(const double *p1, const double *p2, size_t n, double f0,
                              tvg__fmoments *m);

/* M = (1/n) sum xi xi^T, S1, S2 = (1/n) sum u1 u1^T, u2 u2^T. */
void tvg__fmoments_first(const tvg__fmoments *m, double M[81], double S1[9], double S2[9]);

/* C = sum_a [ tr(G V0) xi xi^T + (xi, G xi) V0 + 2 S[V0 G xi xi^T] ] for the symmetric G, with
   A2, A1 the partial traces of G over the P factor (tr(G V0[xi]) = u2^T A2 u2 + u1^T A1 u1). */
void tvg__fmoments_bracket(const tvg__fmoments *m, const double G[81], const double A2[9],
                           const double A1[9], double C[81]);

#endif /* TVG_FMOMENTS_H */
