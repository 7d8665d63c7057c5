/* SPDX-License-Identifier: MIT */
/* The scale constant f0 chosen from the data (src/scale.c), for the options whose f0 is 0. */
#ifndef TVG_SCALE_H
#define TVG_SCALE_H

#include <stddef.h>

/* f0 for n correspondences p1, p2 (interleaved pixels, validated finite): positive and finite
   for any input; the rule is documented in tvg.h. */
double tvg__auto_f0(const double *p1, const double *p2, size_t n);

/* The f0 of a call: the caller's f0 when it is positive, else tvg__auto_f0. */
double tvg__resolve_f0(double f0, const double *p1, const double *p2, size_t n);

#endif /* TVG_SCALE_H */
