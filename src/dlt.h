/* SPDX-License-Identifier: MIT */
/* Hartley's normalised DLT of the homography (src/dlt.c). */
#ifndef TVG_DLT_H
#define TVG_DLT_H

#include <stddef.h>

/* Pixel H (any scale) of n >= 4 correspondences. TVG_EDEGENERATE when h is not determined (a
   second small singular value), TVG_ENOMEM, TVG_ELAPACK. */
int tvg__dlt(const double *p1, const double *p2, size_t n, double H[9]);

#endif /* TVG_DLT_H */
