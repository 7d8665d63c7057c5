/* SPDX-License-Identifier: MIT */
/* The fundamental matrices of seven correspondences (src/seven_point.c): the two-dimensional null
   space of the 7x9 epipolar system by Householder reflections and the real roots of the cubic
   det(F1 + a F2) = 0, all hand-coded: it runs once per minimal sample of the robust estimator,
   where a LAPACK call would cost more than the arithmetic. */
#ifndef TVG_SEVEN_POINT_H
#define TVG_SEVEN_POINT_H

/* The real roots of sum_k c[k] t^k (degree <= 3, lowest first) in t (at most 3); returns their
   count. Leading coefficients negligible against the others lower the degree. */
int tvg__cubic_roots(const double c[4], double t[3]);

/* The one to three F (9 doubles each, row-major, unit Frobenius norm, rank 2 to rounding) with
   x2^T F x1 = 0 for the seven pairs x1[2i], x1[2i+1] -> x2[2i], x2[2i+1]; returns their count, 0
   when the seven pairs do not fix a two-dimensional family (coincident points, rank loss). */
int tvg__seven_point(const double *x1, const double *x2, double *F);

#endif /* TVG_SEVEN_POINT_H */
