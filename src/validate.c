/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "tvg.h"
#include "validate.h"

int tvg__all_finite(const double *v, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Collinear (or coincident) points have a 2x2 scatter matrix of rank < 2. The scatter is taken
   about the centroid so that points far from the origin are judged by their spread alone. The
   threshold says: the spread across the best line is below 1e-10 of the spread along it, i.e. the
   points are on a line to about the rounding of their coordinates. */
#define COLLINEAR_RATIO 1e-20 /* smallest over largest eigenvalue of the scatter (squared spread) */

int tvg__collinear(const double *p, size_t n)
{
    double mx = 0, my = 0, sxx = 0, sxy = 0, syy = 0, tr, det, disc, lmax, lmin;
    size_t i;
    for (i = 0; i < n; i++) {
        mx += p[2 * i];
        my += p[2 * i + 1];
    }
    mx /= (double)n;
    my /= (double)n;
    for (i = 0; i < n; i++) {
        const double dx = p[2 * i] - mx, dy = p[2 * i + 1] - my;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    tr = sxx + syy;
    if (!(tr > 0))
        return 1;
    det = sxx * syy - sxy * sxy;
    disc = sqrt(fmax(0.25 * tr * tr - det, 0.0));
    lmax = 0.5 * tr + disc;
    lmin = det / lmax; /* avoids the cancellation of 0.5 tr - disc */
    return lmin <= COLLINEAR_RATIO * lmax;
}

int tvg__coords_ok(const double *p, size_t count, double f0)
{
    const double lim = f0 > 0 ? TVG__MAX_COORD_F0 * f0 : TVG__MAX_COORD_AUTO;
    size_t i;
    for (i = 0; i < count; i++)
        if (!(fabs(p[i]) <= lim))
            return 0;
    return 1;
}

int tvg__check_points(const double *p1, const double *p2, size_t n, size_t n_min, double f0)
{
    if (!p1 || !p2 || n < n_min || n > TVG__MAX_POINTS)
        return TVG_EINVAL;
    if (!tvg__coords_ok(p1, 2 * n, f0) || !tvg__coords_ok(p2, 2 * n, f0))
        return TVG_EINVAL;
    return TVG_OK;
}
