/* SPDX-License-Identifier: MIT */
/* The scale constant f0 from the data. Provisional rule (to be settled by measurement): twice the
   larger of the two images' RMS coordinate, so that x / f0 and y / f0 are of order 1/2 like the
   papers' 600 px images with f0 = 600. */
#include <math.h>

#include "scale.h"

static double rms_coordinate(const double *p, size_t n)
{
    double s = 0;
    size_t i;
    for (i = 0; i < 2 * n; i++)
        s += p[i] * p[i];
    return n ? sqrt(s / (2.0 * (double)n)) : 0;
}

double tvg__auto_f0(const double *p1, const double *p2, size_t n)
{
    const double a = rms_coordinate(p1, n), b = rms_coordinate(p2, n);
    const double f0 = 2 * (a > b ? a : b);
    return f0 > 0 && isfinite(f0) ? f0 : 1.0;
}

double tvg__resolve_f0(double f0, const double *p1, const double *p2, size_t n)
{
    return f0 > 0 ? f0 : tvg__auto_f0(p1, p2, n);
}
