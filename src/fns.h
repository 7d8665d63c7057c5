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

/* tvg__fns from a start near the minimum (a refit): the same limit to FNS's tolerance, with one
   iteration fewer where the steps shrink geometrically (it stops once the steps still to come,
   predicted from the last two, sum below tol, instead of after a step below tol); *predicted
   says whether it stopped so (then hn is within about tol of the minimum, and tvg__fns from it
   takes the iteration tvg__fns would have taken) or by tvg__fns's rule. */
int tvg__fns_warm(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
                  double hn[9], int *iterations, int *predicted);

#endif /* TVG_FNS_H */
