/* SPDX-License-Identifier: MIT */
/* The KCR lower bound of F with the rank constraint (src/fkcr.c). */
#ifndef TVG_FKCR_H
#define TVG_FKCR_H

#include <stddef.h>

/* The bound for the true points p1, p2 (pixels) and the true unit f0-normalised rank-2 theta:
   *rms per unit pixel sigma, cov (81 doubles or NULL) per unit sigma^2. TVG_OK, TVG_EDEGENERATE
   (F not determined by the points, or theta of rank < 2), TVG_ELAPACK. */
int tvg__fundamental_kcr(const double *p1, const double *p2, size_t n, const double theta[9],
                         double f0, double *rms, double *cov);

#endif /* TVG_FKCR_H */
