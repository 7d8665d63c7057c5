/* SPDX-License-Identifier: MIT */
/* LS, Taubin and HyperLS from the moments of the data (src/hyperls.c, with the contraction tables
   of the generated src/hyperls_table.c). All in f0-normalised coordinates. */
#ifndef TVG_HYPERLS_H
#define TVG_HYPERLS_H

#include <stddef.h>

#include "hyperls_table.h" /* TVG__NMOMENTS, the moment layout and the tables */

/* Moments of the f0-normalised points (x - c) / f0, c = (cx1, cy1, cx2, cy2), in the order of
   tools/gen_hyperls.py. */
void tvg__moments(const double *p1, const double *p2, size_t n, double f0, const double c[4],
                  double mom[TVG__NMOMENTS]);
/* Sum over the points, from the moments: full symmetric 9x9 matrices (column- = row-major). */
void tvg__moments_m(const double mom[TVG__NMOMENTS], double M[81]);
void tvg__moments_nt(const double mom[TVG__NMOMENTS], double NT[81]);
/* sum_a of the per-point bracket of eq. 41 for the symmetric G (full 9x9). */
void tvg__moments_correction(const double mom[TVG__NMOMENTS], const double G[81], double C[81]);

/* h is determined by the data when the second smallest eigenvalue of M (or of the KCR's Mbar)
   exceeds this fraction of the largest. */
#define TVG__H_DETERMINED 1e-12

/* TVG_OK when the data determine h, judged on M in f0-normalised coordinates (every method uses
   this test, so that the answer to "determined?" does not depend on the method), else
   TVG_EDEGENERATE; TVG_ELAPACK. */
int tvg__determined(const double *p1, const double *p2, size_t n, double f0);
/* LS without the determinacy test: the smallest eigenvector of M only (the sample consensus's
   local optimisation, where the samples are known to be non-degenerate and only speed matters). */
int tvg__ls_quick(const double *p1, const double *p2, size_t n, double f0, double hn[9]);
/* LS, TAUBIN or HYPERLS: unit f0-normalised hn. */
int tvg__algebraic(const double *p1, const double *p2, size_t n, double f0, int method,
                   double hn[9]);

#endif /* TVG_HYPERLS_H */
