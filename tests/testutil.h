/* SPDX-License-Identifier: MIT */
#ifndef TVG_TESTUTIL_H
#define TVG_TESTUTIL_H

#include <check.h>
#include <stddef.h>

#include "sim.h"
#include "tvg.h"

Suite *core_suite(void);
Suite *homography_suite(void);
Suite *homography_stats_suite(void);
Suite *correct_suite(void);
Suite *edges_suite(void);
Suite *robust_suite(void);
Suite *precision_suite(void);
Suite *seven_point_suite(void);
Suite *fundamental_robust_suite(void);
Suite *pose_suite(void);
Suite *fundamental_suite(void);
Suite *fundamental_stats_suite(void);
Suite *roots_suite(void);
Suite *f0_suite(void);

/* ---- ref_homography.c: the literal 9x9 formulas of SPEC.md section 1, in pixels with f0 ----- */
void ref_xi(const double p[4], double f0, double xi[3][9]);
void ref_jacobian(const double p[4], double f0, double T[3][9][4]);
/* V0^(kl) = T_k T_l^T, 9x9 row-major. */
void ref_v0(double T[3][9][4], int k, int l, double V[81]);
/* Sums over the n correspondences (not divided by n): M (eq. 11), N_T (eq. 37) and the bracket of
   eq. 41 for a given symmetric G. */
void ref_m(const double *p1, const double *p2, size_t n, double f0, double M[81]);
void ref_nt(const double *p1, const double *p2, size_t n, double f0, double NT[81]);
void ref_correction(const double *p1, const double *p2, size_t n, double f0, const double G[81],
                    double C[81]);
/* FNS quantities for the unit h: J = sum_a sum_kl W^(kl) (xi_k, h)(xi_l, h) and the sums M, L. */
double ref_fns_j(const double *p1, const double *p2, size_t n, double f0, const double h[9]);
void ref_fns_ml(const double *p1, const double *p2, size_t n, double f0, const double h[9],
                double M[81], double L[81]);
/* Rank-2 pseudo-inverse of a symmetric 3x3 by LAPACK dsyev (independent of src/sym3.c). */
void ref_pinv2(const double V[9], double W[9]);
/* Rank-r pseudo-inverse of a symmetric 9x9 by LAPACK dsyev: drops the 9 - r smallest. */
void ref_pinv9(const double A[81], int r, double P[81]);

/* ---- ref_correct.c: SPEC.md section 3, literally (9x9 V0, paper convention) ---------------- */
/* `passes` passes of steps 2-5 (stopping early once the points move < 1e-12 px when passes > 1);
   returns the passes made. */
int ref_correct(const double F[9], double f0, const double p1[2], const double p2[2], int passes,
                double q1[2], double q2[2]);

/* ---- ref_fundamental.c: SPEC.md section 8, literally (pixel xi with f0, 9x9 V0 per point) ---- */
void reff_xi(const double a[2], const double b[2], double f0, double xi[9]);
void reff_v0(const double a[2], const double b[2], double f0, double V[81]);
/* J = sum (xi, t)^2 / (t, V0 t), pixels^2, for the unit f0-normalised t. */
double reff_j(const double *p1, const double *p2, size_t n, double f0, const double t[9]);
/* Unconstrained unit t by TVG_FUNDAMENTAL_LS, _TAUBIN or _HYPERLS. */
void reff_algebraic(const double *p1, const double *p2, size_t n, double f0, int method,
                    double t[9]);
/* The optimal rank-2 correction of t in place (then exactly rank 2 by SVD). */
void reff_rank2(const double *p1, const double *p2, size_t n, double f0, double t[9]);
/* Hartley's normalised 8-point algorithm by the SVD of the stacked system: pixel F. */
void reff_8point(const double *p1, const double *p2, size_t n, double F[9]);
/* Levenberg-Marquardt with numerical derivatives on F = [c_i, c_j, a c_i + b c_j] from the
   rank-2 unit start; t gets the minimum, and its J (pixels^2) is returned. */
double reff_ml(const double *p1, const double *p2, size_t n, double f0, const double start[9],
               double t[9]);
/* The lowest minimum of J found by a search of the profile of J over the epipole of image 1
   (F = C B^T for each e1, FNS on the literal xi and T; a pixel grid, far rings and every x1, then
   Nelder-Mead on the profile from the lowest candidates); t gets it, its J (pixels^2) is returned. */
double reff_ml_global(const double *p1, const double *p2, size_t n, double f0, double t[9]);

double max_abs_diff(const double *a, const double *b, size_t n);
double max_abs(const double *a, size_t n);
/* Canonical form of a pixel H (unit norm, H[8] > 0) for comparisons. */
void canon_h(const double H[9], double out[9]);

/* 1 when TVG_TEST_MEMCHECK is set (not "0"): make sanitize and make valgrind, which look for
   memory errors, set it; suites with many statistical trials then run a few trials that take the
   same code paths, and leave the statistical bounds (meaningless on a few trials) to make check. */
int memcheck_run(void);

#endif
