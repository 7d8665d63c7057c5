/* SPDX-License-Identifier: MIT */
/* Multi-constraint FNS of the homography (src/fns.c). */
#ifndef TVG_FNS_H
#define TVG_FNS_H

#include <stddef.h>

/* Sum over the points of the FNS matrices for the unit normalised h: M (SPEC.md section 1), and
   X = M - L when want_l. *sampson (may be NULL) gets sum_a of the squared Sampson distances
   (normalised), and d2_each (n doubles, may be NULL) each point's. */
void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson,
                         double *d2_each);
/* Iterate FNS from hn (in place) for at most max_iter steps; tol < 0 means "exactly max_iter
   steps, no convergence test". *iterations gets the steps taken. TVG_OK, TVG_ENOCONVERGE,
   TVG_ELAPACK. */
int tvg__fns(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
             double hn[9], int *iterations);

/* tvg__fns from a start near the minimum (a refit), which also stops once the steps still to
   come, predicted from the last two as a geometric series where the steps shrink by 10 or more,
   sum below predict_tol; *predicted says whether it stopped so (hn then within about predict_tol
   of the limit; tvg__fns from it goes on to FNS's own stop) or by tvg__fns's rule. */
int tvg__fns_warm(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
                  double predict_tol, double hn[9], int *iterations, int *predicted);

#endif /* TVG_FNS_H */
