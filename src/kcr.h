/* SPDX-License-Identifier: MIT */
/* The KCR lower bound of the homography (src/kcr.c; Niitsuma, Rangarajan and Kanatani, sec. 8). */
#ifndef TVG_KCR_H
#define TVG_KCR_H

#include <stddef.h>

/* The bound for the true points p1, p2 (pixels) and the true unit f0-normalised hn: *rms per unit
   pixel sigma, and cov (81 doubles or NULL) per unit sigma^2. TVG_OK, TVG_EDEGENERATE (h not
   determined by the points), TVG_ELAPACK. */
int tvg__homography_kcr(const double *p1, const double *p2, size_t n, const double hn[9], double f0,
                        double *rms, double *cov);

#endif /* TVG_KCR_H */
