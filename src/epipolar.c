/* SPDX-License-Identifier: MIT */
/* The f0-normalised fundamental matrix and its epipoles, shared by all points of a call
   (converted once per call). */
#include <math.h>
#include <string.h>

#include "epipolar.h"
#include "linalg.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

int tvg__epipolar_init(const double F[9], double f0, tvg__epipolar *ep)
{
    const double d[3] = {f0, f0, 1};
    double s[3], vt[9], Ft[9];
    int i, j, st;
    if (!tvg__all_finite(F, 9))
        return TVG_EINVAL;
    /* x2^T F x1 = 0 in pixels with x = D xn gives xn2^T (D F D) xn1 = 0. */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            ep->F[3 * i + j] = F[3 * i + j] * d[i] * d[j];
    if (tvg__unit_norm(ep->F, 9) == 0)
        return TVG_EINVAL;
    st = tvg__svd_small(ep->F, 3, 3, s, vt);
    if (st != TVG_OK)
        return st;
    /* A fundamental matrix has rank 2 exactly; an estimate that was never projected onto rank 2
       has no epipoles and no consistent correction. */
    if (s[2] > TVG__F_RANK2_TOL * s[0] || !(s[1] > 1e-12 * s[0]))
        return TVG_EINVAL;
    memcpy(ep->e1, vt + 6, 3 * sizeof *ep->e1); /* F e1 = 0 */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            Ft[3 * i + j] = ep->F[3 * j + i];
    st = tvg__svd_small(Ft, 3, 3, s, vt);
    if (st != TVG_OK)
        return st;
    memcpy(ep->e2, vt + 6, 3 * sizeof *ep->e2); /* F^T e2 = 0 */
    /* Finite epipoles as (x, y, 1), for the subtraction that keeps F x accurate near them. */
    ep->e1_finite = fabs(ep->e1[2]) > 1e-10;
    ep->e2_finite = fabs(ep->e2[2]) > 1e-10;
    for (i = 0; i < 3; i++) {
        ep->e1f[i] = ep->e1_finite ? ep->e1[i] / ep->e1[2] : 0;
        ep->e2f[i] = ep->e2_finite ? ep->e2[i] / ep->e2[2] : 0;
    }
    return TVG_OK;
}
