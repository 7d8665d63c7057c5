/* SPDX-License-Identifier: MIT */
/* The moment tables of the fundamental matrix's HyperLS (src/fmoments.c): one pass over the pairs
   accumulates the sums of x2^a y2^b x1^c y1^d (a + b <= 4 with c + d <= 2, and a + b <= 2 with
   c + d <= 4) of the f0-normalised points, from which M = (1/n) sum xi xi^T, the second moments
   of the points and HyperLS's bracket C follow for any G by contractions whose cost does not
   grow with n (as the homography's moment tables do for its HyperLS). */
#ifndef TVG_FMOMENTS_H
#define TVG_FMOMENTS_H

#include <stddef.h>
#include <string.h>

#include "simd.h"

/* Monomials of (x, y) of degree <= 4, by degree: 1, x, y, x^2, xy, y^2, x^3, ...; the first 6
   are those of degree <= 2. */
#define TVG__FMONO4 15
#define TVG__FMONO2 6

/* The monomial of degree <= 2 that u_i u_p is, u = (x, y, 1), at 3 i + p (also for
   src/fmatrix.c's and src/fepipole.c's tables by monomial). */
static const int tvg__fmono2_of[9] = {3, 4, 1, 4, 5, 2, 1, 2, 0};

/* The tables by monomial take the pairs' monomials this many pairs at a time, so that each sum
   is loaded and stored once per block (src/fmatrix.c's too). Not a tuning knob: four is the
   block that tvg__fmono_add_row is written out for (four broadcasts, one sum of four products
   in a fixed order): with another value it would add the wrong number of pairs. */
#define TVG__FBLOCK 4
#if TVG__FBLOCK != 4
#  error "tvg__fmono_add_row adds blocks of exactly 4 pairs"
#endif

/* t[j] += sum_b c_b m1_b[j], j < len, over the TVG__FBLOCK = 4 pairs b with c_b = m2_b[i] (c points
   at m2_0[i]; the pairs' monomials are stride apart), TVG__LANES entries at a time. */
static inline void tvg__fmono_add_row(double *t, const double *m1, int len, const double *c,
                                      int stride)
{
    const tvg__vec c0 = TVG__VDUP(c[0]), c1 = TVG__VDUP(c[stride]);
    const tvg__vec c2 = TVG__VDUP(c[2 * stride]), c3 = TVG__VDUP(c[3 * stride]);
    int j;
    for (j = 0; j + TVG__LANES <= len; j += TVG__LANES) {
        tvg__vec h, a0, a1, a2, a3;
        memcpy(&h, t + j, sizeof h);
        memcpy(&a0, m1 + j, sizeof a0);
        memcpy(&a1, m1 + stride + j, sizeof a1);
        memcpy(&a2, m1 + 2 * stride + j, sizeof a2);
        memcpy(&a3, m1 + 3 * stride + j, sizeof a3);
        h += c0 * a0 + c1 * a1 + c2 * a2 + c3 * a3;
        memcpy(t + j, &h, sizeof h);
    }
    for (; j < len; j++)
        t[j] += c[0] * m1[j] + c[stride] * m1[stride + j] + c[2 * stride] * m1[2 * stride + j] +
                c[3 * stride] * m1[3 * stride + j];
}

/* t[ld i + j] += sum_b m2_b[i] m1_b[j], i < rows, j < cols, over the count <= TVG__FBLOCK pairs
   b whose monomials start at m2 + stride b and m1 + stride b. */
static inline void tvg__fmono_add_block(double *t, int ld, int rows, int cols, const double *m2,
                                        const double *m1, int stride, int count)
{
    int i, j, b;
    if (count == TVG__FBLOCK) {
        for (i = 0; i < rows; i++)
            tvg__fmono_add_row(t + ld * i, m1, cols, m2 + i, stride);
        return;
    }
    for (b = 0; b < count; b++)
        for (i = 0; i < rows; i++)
            for (j = 0; j < cols; j++)
                t[ld * i + j] += m2[stride * b + i] * m1[stride * b + j];
}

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
