/* SPDX-License-Identifier: MIT */
/* The fundamental-matrix estimators behind validation (src/fmatrix.c): what
   tvg_fundamental_estimate does once its arguments are known to be good, callable from other
   modules (the sample consensus refits with it), and the small F utilities they share. Pixel F
   satisfies (x2, y2, 1) F (x1, y1, 1)^T = 0; the estimators work on the unit f0-normalised
   theta = vec(D F D) / |.|, D = diag(f0, f0, 1). */
#ifndef TVG_FMATRIX_H
#define TVG_FMATRIX_H

#include <stddef.h>

#include "options.h"

/* F is determined by the points when the second smallest eigenvalue of the 8-point's
   Hartley-normalised moment matrix exceeds this fraction of the largest. */
#define TVG__F_DETERMINED 1e-12

/* 1 for a tvg_fundamental_method. */
int tvg__fundamental_method_ok(int method);

/* F of the n >= 8 validated correspondences (pixels) by method, o->f0 > 0 already resolved. F out
   in pixels: rank 2, unit Frobenius norm, canonical sign. *iterations (ML iterations) and *cost
   (J, the sum of squared Sampson distances, pixels^2) may be NULL. TVG_OK, TVG_EDEGENERATE,
   TVG_ENOCONVERGE (F, *iterations and *cost still written), TVG_ENOMEM, TVG_ELAPACK (F untouched
   on these). */
int tvg__fundamental_fit(const double *p1, const double *p2, size_t n, int method,
                         const tvg__fopt *o, double F[9], int *iterations, double *cost);

/* Unit Frobenius norm and the entry of largest magnitude positive (the first of equal
   magnitudes). A zero or non-finite F is left as it is. */
void tvg__fundamental_canonical(double F[9]);

/* The squared Sampson distance of the pair a (image 1) -> b (image 2), 2 doubles each, from F:
   (b^T F a)^2 / ((F a)_1^2 + (F a)_2^2 + (F^T b)_1^2 + (F^T b)_2^2), in the units of the
   coordinates (pixels for a pixel F). 0 for a pair at both epipoles. */
double tvg__fundamental_sampson2(const double F[9], const double *a, const double *b);

/* Pixel F <-> unit f0-normalised theta (canonical sign). Return 1, or 0 when the result is zero
   or not finite. */
int tvg__f_to_normalised(const double F[9], double f0, double theta[9]);
int tvg__f_to_pixels(const double theta[9], double f0, double F[9]);

/* Mw = (1/n) sum xi xi^T / (theta, V0[xi] theta) for the unit normalised theta (full 9x9); pairs
   at both epipoles (weight undefined) are left out. */
void tvg__fundamental_weighted_m(const double *p1, const double *p2, size_t n, double f0,
                                 const double theta[9], double Mw[81]);

/* V = (S2 (x) P) + (P (x) S1), P = diag(1, 1, 0) (full 9x9): V0[xi] of one pair for the second
   moments S1 = u1 u1^T, S2 = u2 u2^T (3x3), or any weighted sum of them for sums of V0. */
void tvg__v0_kron(const double S2[9], const double S1[9], double V[81]);

/* 1 when the 9x9 moment matrix A of the 8-point algorithm is clearly positive definite, clearly
   determines its smallest eigenvector (second eigenvalue above TVG__F_DETERMINED tr A) and, for
   planar > 0, clearly has that second eigenvalue above planar times the smallest, all without an
   eigen-decomposition; z (in: the start of inverse iteration, unit) then holds the eigenvector,
   to tol. 0 when that is not clear (then let the eigenvalues decide). */
int tvg__f_smallest_clear(const double A[81], double planar, double tol, double z[9]);

/* TVG_OK when the n points determine F (the test of TVG__F_DETERMINED), else TVG_EDEGENERATE;
   TVG_ELAPACK. */
int tvg__fundamental_determined(const double *p1, const double *p2, size_t n);

#endif /* TVG_FMATRIX_H */
