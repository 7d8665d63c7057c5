/* SPDX-License-Identifier: MIT */
/* The quick 8-point fit of the robust fundamental matrix's local optimisation (src/fquick.c): the
   algebraic least-squares F of the flagged points, found by inverse iteration from the model the
   optimisation starts at, then made rank 2 as the 8-point algorithm does, without LAPACK and
   without gathering the points. The final refit (maximum likelihood, rank 2) is the accurate one; this fit only
   has to move a model into its basin, at a cost that does not dwarf the scoring. */
#ifndef TVG_FQUICK_H
#define TVG_FQUICK_H

#include <stddef.h>

/* F (in: the start, any scale; out: the fit, unit Frobenius norm, rank 2) with
   x2^T F x1 = 0 in the least-squares sense over the first `limit` of the points i < n with
   mask[i] nonzero, in the coordinates of x1, x2; pick is scratch for min(n, limit) indices. TVG_OK; TVG_EDEGENERATE when those points do not determine F (fewer
   than 8, all of an image's coinciding, or the test of TVG__F_DETERMINED); TVG_ELAPACK when the fallback eigen-decomposition
   fails. */
int tvg__fquick_fit(const double *x1, const double *x2, size_t n, const unsigned char *mask,
                    size_t limit, size_t *pick, double F[9]);

#endif /* TVG_FQUICK_H */
