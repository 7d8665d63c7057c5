/* SPDX-License-Identifier: MIT */
/* The homography estimators behind validation (src/homography_fit.c): what
   tvg_homography_estimate does once its arguments are known to be good, callable from other
   modules (the sample consensus refits with it), and the conversions between pixel H and the
   f0-normalised hn in which the estimators work. */
#ifndef TVG_HOMOGRAPHY_FIT_H
#define TVG_HOMOGRAPHY_FIT_H

#include <stddef.h>

#include "options.h"

/* 1 for a tvg_homography_method. */
int tvg__homography_method_ok(int method);

/* H (pixels, unit norm, the API's sign) of the n >= 4 validated correspondences by method, the
   same estimate as a unit f0-normalised hn_unit (may be NULL), and the FNS iterations used.
   TVG_OK, TVG_ENOCONVERGE (H holds the last iterate), TVG_EDEGENERATE (collinear points, h not
   determined), TVG_ELAPACK or TVG_ENOMEM (H untouched). */
int tvg__homography_fit(const double *p1, const double *p2, size_t n, int method,
                        const tvg__hopt *o, double H[9], double hn_unit[9], int *iterations);

/* Pixel H <-> f0-normalised hn (hn = D^-1 H D, D = diag(f0, f0, 1)), both scaled to unit norm
   with the API's sign. Return 1, or 0 when the result is zero or not representable. */
int tvg__h_to_normalised(const double H[9], double f0, double hn[9]);
int tvg__h_to_pixels(const double hn[9], double f0, double H[9]);

#endif /* TVG_HOMOGRAPHY_FIT_H */
