/* SPDX-License-Identifier: MIT */
/* Checks of caller data shared by every entry point (src/validate.c). Predicates return 1 or 0;
   the check_* functions return a tvg status. */
#ifndef TVG_VALIDATE_H
#define TVG_VALIDATE_H

#include <stddef.h>
#include <stdint.h>

/* The most points any call accepts: every per-call buffer (at most 128 bytes per point, the
   sample consensus's) then has a size that fits in size_t. Point lists of more than this could
   not exist in memory anyway (16 bytes per point per image). */
#define TVG__MAX_POINTS (SIZE_MAX / 128)

/* Coordinates, relative to the scale f0, must stay below this: the moments of the homography
   estimators are sixth powers of x / f0, and anything larger overflows before any geometry. */
#define TVG__MAX_COORD_F0 1e30
/* With the automatic f0 (f0 == 0), coordinates must stay below this, pixels: then the squares that
   tvg__auto_f0 sums cannot overflow for any n up to TVG__MAX_POINTS, and the f0 it returns keeps
   every coordinate within TVG__MAX_COORD_F0 f0. */
#define TVG__MAX_COORD_AUTO 1e140

/* 1 when all count values are finite. */
int tvg__all_finite(const double *v, size_t count);
/* 1 when the n points p lie on one line (or coincide) to rounding. */
int tvg__collinear(const double *p, size_t n);
/* 1 when all coordinates are finite with |x| <= TVG__MAX_COORD_F0 f0 (NaN fails). f0 == 0 (the
   automatic f0, resolved after this check by tvg__resolve_f0): |x| <= TVG__MAX_COORD_AUTO, under
   which the automatic f0 satisfies the limit by construction (src/scale.h). */
int tvg__coords_ok(const double *p, size_t count, double f0);
/* The point lists of a call: TVG_EINVAL for NULL lists, n < n_min, n > TVG__MAX_POINTS, or a
   coordinate that fails tvg__coords_ok (f0 == 0: automatic, see there); else TVG_OK. */
int tvg__check_points(const double *p1, const double *p2, size_t n, size_t n_min, double f0);

#endif /* TVG_VALIDATE_H */
