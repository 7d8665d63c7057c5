/* SPDX-License-Identifier: MIT */
/* The f0-normalised fundamental matrix of a call and its epipoles (src/epipolar.c), and the
   Hartley-Sturm method for one pair (src/sextic.c). All coordinates are f0-normalised. */
#ifndef TVG_EPIPOLAR_H
#define TVG_EPIPOLAR_H

typedef struct tvg__epipolar {
    double F[9];           /* xn2^T F xn1 = 0, unit Frobenius norm, row-major */
    double e1[3], e2[3];   /* unit null vectors: F e1 = 0, F^T e2 = 0 */
    double e1f[3], e2f[3]; /* the finite epipoles as (x, y, 1), or zero */
    int e1_finite, e2_finite;
} tvg__epipolar;

/* An F of rank 2 has sigma_3 below this fraction of sigma_1 (documented in tvg.h); anything
   larger is an estimate that was never projected onto rank 2. */
#define TVG__F_RANK2_TOL 1e-10

/* TVG_EINVAL for NaN/Inf, zero F, rank 3 (sigma_3 > TVG__F_RANK2_TOL sigma_1) or rank 1;
   TVG_ELAPACK. */
int tvg__epipolar_init(const double F[9], double f0, tvg__epipolar *ep);

/* Hartley-Sturm for one pair x1, x2: the corrected q1, q2. TVG_EDEGENERATE when a point is at its
   epipole (or F and the pair have no finite cost); TVG_ENOCONVERGE when the root finder reached
   its iteration limit. No LAPACK call. */
int tvg__hartley_sturm(const tvg__epipolar *ep, const double x1[2], const double x2[2],
                       double q1[2], double q2[2]);
/* The sextic g(t) of the appendix (eq. 53-54, a4 corrected) for the rotated F's a, b, c, d and
   the epipole coordinates f, f': g[0..6], lowest degree first. */
void tvg__hs_sextic(double a, double b, double c, double d, double f, double fp, double g[7]);

#endif /* TVG_EPIPOLAR_H */
