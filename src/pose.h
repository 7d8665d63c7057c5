/* SPDX-License-Identifier: MIT */
/* Relative pose of two calibrated cameras from F (src/pose.c): the essential matrix, its four
   decompositions into a rotation and a translation direction, and the cheirality count that
   chooses between them. */
#ifndef TVG_POSE_H
#define TVG_POSE_H

#include <stddef.h>

/* The essential matrix nearest to K2^T F K1 (Frobenius, up to scale: singular values (1, 1, 0))
   as U diag(1, 1, 0) V^T with U, V rotations. TVG_OK; TVG_EDEGENERATE when K2^T F K1 has rank
   below 2; TVG_ELAPACK. */
int tvg__essential(const double F[9], const double K1[9], const double K2[9], double U[9],
                   double V[9]);

/* Candidate k (0..3) of E = U diag(1, 1, 0) V^T: R = U W V^T or U W^T V^T, t = +-(third column
   of U) (Hartley and Zisserman, Multiple View Geometry, 2nd ed., result 9.19). */
void tvg__pose_candidate(const double U[9], const double V[9], int k, double R[9], double t[3]);

/* How many of the n pairs of normalised rays a = K1^-1 x1, b = K2^-1 x2 (3 doubles each) meet in
   front of both cameras, P1 = [I | 0] and P2 = [R | t]: depths z1, z2 > 0 of the least-squares
   meeting point z2 b = z1 R a + t. Rays parallel to rounding count as not in front. */
size_t tvg__pose_in_front(const double R[9], const double t[3], const double *a, const double *b,
                          size_t n);

#endif /* TVG_POSE_H */
