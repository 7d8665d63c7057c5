/* SPDX-License-Identifier: MIT */
/* Two cameras (src/camera.c): validation, their fundamental matrix, and the linear triangulation
   of one pair. */
#ifndef TVG_CAMERA_H
#define TVG_CAMERA_H

/* Validated copies of the 3x4 cameras P1, P2, each divided by its largest entry (the same camera,
   safe from overflow in products): TVG_EINVAL for NaN/Inf, TVG_EDEGENERATE for a zero camera or
   one of rank < 3, TVG_ELAPACK. */
int tvg__cameras_check(const double P1[12], const double P2[12], double S1[12], double S2[12]);
/* F = [e2]x P2 P1^+ of two cameras from tvg__cameras_check: unit norm, largest entry positive.
   TVG_EDEGENERATE when the centres coincide. */
int tvg__cameras_fundamental(const double P1[12], const double P2[12], double F[9]);
/* The homogeneous X (unit norm, X[3] >= 0) of one pair by DLT: the smallest right singular vector
   of the 4x4 system with rows normalised. */
void tvg__dlt_point(const double P1[12], const double P2[12], const double x1[2],
                    const double x2[2], double X[4]);

#endif /* TVG_CAMERA_H */
