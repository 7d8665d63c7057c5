/* SPDX-License-Identifier: MIT */
/* Internal declarations shared between the source files. Nothing here is exported: the shared
   library is built with -fvisibility=hidden and only TVG_API symbols of tvg.h are visible. */
#ifndef TVG_INTERNAL_H
#define TVG_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "tvg.h"

/* Arrays handed to LAPACK/BLAS are 64-byte aligned: the kernels pick code paths (and so the order
   of summation, and the last bits) by the alignment of their operands, and results must not
   depend on which thread or stack depth made the call. */
#if defined(__GNUC__) || defined(__clang__)
#define TVG__ALIGN64 __attribute__((aligned(64)))
#else
#define TVG__ALIGN64
#endif

/* The first 64-byte boundary in a block malloc'd with 64 bytes to spare. */
static inline double *tvg__align64(void *p)
{
    return (double *)(((uintptr_t)p + 63) & ~(uintptr_t)63);
}

/* ---- validate.c ------------------------------------------------------------------------------- */
int tvg__all_finite(const double *v, size_t count);
/* 1 when the n points p lie on one line (or coincide) to rounding. */
int tvg__collinear(const double *p, size_t n);
/* 1 when all coordinates are finite with |x| <= 1e30 f0 (NaN fails). */
int tvg__coords_ok(const double *p, size_t count, double f0);

/* ---- options.c: the fields of the caller's struct that fit in its struct_size ----------------- */
typedef struct tvg__hopt {
    int max_iter;
    double f0;
    double tol;
    int fns_init;
} tvg__hopt;
int tvg__homography_options_read(const tvg_homography_options *opt, tvg__hopt *out);
int tvg__homography_result_check(const tvg_homography_result *res);
void tvg__homography_result_write(tvg_homography_result *res, int iterations, double rms);

typedef struct tvg__copt {
    int max_iter;
    double f0;
    double tol;
} tvg__copt;
int tvg__correct_options_read(const tvg_correct_options *opt, tvg__copt *out);
int tvg__correct_result_check(const tvg_correct_result *res);
void tvg__correct_result_write(tvg_correct_result *res, int max_iterations, uint64_t n_failed,
                               uint64_t n_exact);

typedef struct tvg__ropt {
    int max_trials;
    double threshold, confidence;
    uint64_t seed;
    int refine_method;
} tvg__ropt;
int tvg__robust_options_read(const tvg_robust_options *opt, tvg__ropt *out);
int tvg__robust_result_check(const tvg_robust_result *res);
void tvg__robust_result_write(tvg_robust_result *res, int trials, size_t n_inliers, double rms);

/* ---- linalg.c: LAPACKE calls on small dense matrices (column-major; symmetric inputs need only
   their upper triangle in column-major order) ------------------------------------------------- */
/* All eigenpairs of a symmetric 9x9 matrix: w ascending, eigenvector j in Z[9*j .. 9*j+8]. */
int tvg__sym9_eig(const double A[81], double w[9], double Z[81]);
/* The unit eigenvector of the smallest eigenvalue of a symmetric 9x9 matrix. */
int tvg__sym9_smallest(const double A[81], double *lambda, double z[9]);
/* N h = mu M h with M positive definite (dsygv): unit h of the largest |mu|. Returns TVG_ELAPACK
   when M is not positive definite to rounding, so that the caller can fall back. */
int tvg__sygv9_largest(const double N[81], const double M[81], double h[9]);
/* M h = lambda N h by the QZ algorithm (dggev): unit h of the smallest |lambda|. */
int tvg__ggev9_smallest(const double M[81], const double N[81], double h[9]);
/* Unit right singular vector of the smallest singular value of the m x 9 column-major A; *ratio
   gets the second smallest singular value over the largest (how well h is determined). */
int tvg__svd_smallest_right9(double *A, size_t m, double h[9], double *ratio);

/* Real parts of the roots of sum_k a[k] t^k (degree deg >= 1, a[deg] != 0): the eigenvalues of
   the companion matrix, balanced (dgebal) and reduced by the QR algorithm (dhseqr). */
int tvg__poly_roots(const double *a, int deg, double *re, double *im);
/* Singular values (descending) and right singular vectors (rows of vt, row-major) of the m x k
   row-major A, m, k <= 4. */
int tvg__svd_small(const double *A, int m, int k, double *s, double *vt);

/* ---- sym3.h / sym3.c --------------------------------------------------------------------------- */
#include "sym3.h"
/* W = the rank-2 pseudo-inverse of the symmetric positive semi-definite 3x3 V (V with its smallest
   eigenvalue dropped), both packed as (s00, s01, s02, s11, s12, s22). Returns 0, or -1 (W zeroed)
   when V has rank < 2. */
int tvg__sym3_pinv2(const double V[6], double W[6]);

/* ---- hyperls.c / hyperls_table.c -------------------------------------------------------------- */
#include "hyperls_table.h" /* TVG__NMOMENTS, the moment layout */

/* Moments of the f0-normalised points (x - c) / f0, c = (cx1, cy1, cx2, cy2), laid out as
   hyperls_table.h says. */
void tvg__moments(const double *p1, const double *p2, size_t n, double f0, const double c[4],
                  double mom[TVG__NMOMENTS]);
/* Sum over the points, from the moments: full symmetric 9x9 matrices (column- = row-major). */
void tvg__moments_m(const double mom[TVG__NMOMENTS], double M[81]);
void tvg__moments_nt(const double mom[TVG__NMOMENTS], double NT[81]);
/* sum_a of the per-point bracket of eq. 41 for the symmetric G (full 9x9). */
void tvg__moments_correction(const double mom[TVG__NMOMENTS], const double G[81], double C[81]);
/* TVG_OK when the data determine h, judged on M in f0-normalised coordinates (every method uses
   this test, so that the answer to "determined?" does not depend on the method). */
int tvg__determined(const double *p1, const double *p2, size_t n, double f0);
/* LS without the determinacy test: the smallest eigenvector of M only (robust.c's local
   optimisation, where the samples are known to be non-degenerate and only speed matters). */
int tvg__ls_quick(const double *p1, const double *p2, size_t n, double f0, double hn[9]);
/* LS, TAUBIN or HYPERLS: unit f0-normalised hn. */
int tvg__algebraic(const double *p1, const double *p2, size_t n, double f0, int method,
                   double hn[9]);

/* ---- fns.c ------------------------------------------------------------------------------------ */
/* Sum over the points of the FNS matrices for the unit normalised h: M (eq. of SPEC sec. 1), and
   X = M - L when want_l. *sampson gets sum_a of the squared Sampson distances (normalised), and
   d2_each (n doubles, may be NULL) each point's. */
void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson,
                         double *d2_each);
/* Iterate FNS from hn (in place) for at most max_iter steps; tol < 0 means "exactly max_iter
   steps, no convergence test". *iterations gets the steps taken. */
int tvg__fns(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
             double hn[9], int *iterations);

/* ---- epipolar.c, correct.c, sextic.c: all in f0-normalised coordinates ---------------------- */
typedef struct tvg__epipolar {
    double F[9];           /* xn2^T F xn1 = 0, unit Frobenius norm, row-major */
    double e1[3], e2[3];   /* unit null vectors: F e1 = 0, F^T e2 = 0 */
    double e1f[3], e2f[3]; /* the finite epipoles as (x, y, 1), or zero */
    int e1_finite, e2_finite;
} tvg__epipolar;
/* TVG_EINVAL for NaN/Inf, zero F, rank 3 or rank 1. */
int tvg__epipolar_init(const double F[9], double f0, tvg__epipolar *ep);
/* Hartley-Sturm for one pair x1, x2 (normalised): the corrected q1, q2. TVG_EDEGENERATE when a
   point is at its epipole. */
int tvg__hartley_sturm(const tvg__epipolar *ep, const double x1[2], const double x2[2],
                       double q1[2], double q2[2]);
/* The sextic g(t) of the appendix (eq. 53-54, a4 corrected) for the rotated F's a, b, c, d and
   the epipole coordinates f, f': a[0..6], lowest degree first. */
void tvg__hs_sextic(double a, double b, double c, double d, double f, double fp, double g[7]);

/* ---- mat3.c ----------------------------------------------------------------------------------- */
/* inv = a^-1 (row-major); returns det(a), 0 (inv untouched) when a is singular. */
double tvg__inv3(const double a[9], double inv[9]);

/* ---- dlt.c ------------------------------------------------------------------------------------ */
int tvg__dlt(const double *p1, const double *p2, size_t n, double H[9]);

/* ---- homography.c ----------------------------------------------------------------------------- */
/* Pixel H <-> f0-normalised hn (hn = D^-1 H D), both scaled to unit norm; -1 when the result is
   zero or not representable. */
int tvg__h_to_normalised(const double H[9], double f0, double hn[9]);
int tvg__h_to_pixels(const double hn[9], double f0, double H[9]);

#endif /* TVG_INTERNAL_H */
