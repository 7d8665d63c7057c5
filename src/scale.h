/* SPDX-License-Identifier: MIT */
/* The scale constant f0 chosen from the data (src/scale.c), for the options whose f0 is 0. */
#ifndef TVG_SCALE_H
#define TVG_SCALE_H

#include <stddef.h>

/* f0 for n correspondences p1, p2 (interleaved pixels): twice the larger of the two images' RMS
   coordinate, the rule documented in tvg.h; 1 when that is 0 (every point at the origin, n = 0)
   or not finite (non-finite input, or coordinates whose squares overflow, beyond about 1e154 px;
   tvg__check_points refuses coordinates beyond 1e140 px before f0 is chosen). Always positive and finite.
   Every coordinate is then within sqrt(n) f0 of the origin, so that the limit of
   tvg__check_points (TVG__MAX_COORD_F0 f0) holds for any n a call accepts. */
double tvg__auto_f0(const double *p1, const double *p2, size_t n);

/* The f0 of a call: the caller's f0 when it is positive, else (0, "automatic") tvg__auto_f0. */
double tvg__resolve_f0(double f0, const double *p1, const double *p2, size_t n);

#endif /* TVG_SCALE_H */
