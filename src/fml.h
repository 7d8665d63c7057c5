/* SPDX-License-Identifier: MIT */
/* Maximum likelihood F (src/fml.c): the minimum of the Sampson cost over rank-2 F. */
#ifndef TVG_FML_H
#define TVG_FML_H

#include <stddef.h>

/* The n pairs normalised, q = (x1, y1, x2, y2) = (p1, p2) / f0, four doubles a pair, for
   tvg__fundamental_ml and tvg__epipole_starts: in small (4 TVG__ML_SMALL_PAIRS doubles) when
   n <= TVG__ML_SMALL_PAIRS, else in memory of malloc (the caller frees q when it is not small);
   NULL when there is no memory. */
#define TVG__ML_SMALL_PAIRS 256
double *tvg__fundamental_ml_pairs(const double *p1, const double *p2, size_t n, double f0,
                                  double *small);

/* Levenberg-Marquardt on the orthonormal representation from each of the count starts (unit
   normalised rank-2 theta, 9 doubles each), at most max_iter iterations each, over the n pairs q
   of tvg__fundamental_ml_pairs; t gets the lowest minimum of J = sum (xi, t)^2 / (t, V0[xi] t)
   (normalised coordinates), *iterations the iterations summed over the starts. TVG_OK,
   TVG_ENOCONVERGE (the chosen start reached max_iter; t written), TVG_ELAPACK. */
int tvg__fundamental_ml(const double *q, size_t n, int max_iter, double tol, const double *starts,
                        int count, double t[9], int *iterations);

/* The same from one start whose basin is known (the robust F's refits, each from the previous
   one's minimum), with Levenberg-Marquardt's damping starting at *damping and left where it
   ended: a refit on a slightly changed set started near its minimum, where the damping of a
   cold start (tvg__fundamental_ml_damping()) cost the tail of the iterations. The undamped
   Newton step is tried first wherever the Hessian is positive definite (lm_from in fml.c), so
   that an iteration (max_iter counts them) can cost two passes over the pairs. The
   n pairs come normalised, q = (x1, y1, x2, y2) = (p1, p2) / f0, four doubles a pair (from
   tvg__consensus_gather_pairs: no copy of the pixels and no buffer of its own). */
double tvg__fundamental_ml_damping(void);
int tvg__fundamental_ml_warm(const double *q, size_t n, int max_iter, double tol,
                             const double start[9], double *damping, double t[9], int *iterations);

#endif /* TVG_FML_H */
