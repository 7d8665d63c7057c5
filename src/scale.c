/* SPDX-License-Identifier: MIT */
/* The scale constant f0 from the data: twice the larger of the two images' RMS coordinate about
   the pixel origin (the rule of tvg.h). Measured on HyperLS, whose accuracy depends on f0 (FNS's
   does not), with 1 px noise and the same noise for every f0 (tests/check_f0.c prints its scan):
   - a 6000x4000 camera (a plane, 200 points, 150 trials): the rule gives about 5700, E within
     0.2 % of f0 = 6000 and 0.9 % of the best of 17 fixed f0 (19200); the old default 600 is 1.72
     times the best. Two other 6000x4000 scenes scanned the same way: within 0.1 % and 0.2 % of
     f0 = 6000, 0.3 % and 2.5 % of the best (the error still falls slowly beyond f0 = 24000);
   - the paper's configuration A (600 px images): about 1240, equal to the best (1200) and 3 %
     better than the paper's f0 = 600; a 640x480 camera: 640, within 1.2 % of the best (2000).
   The error falls steeply below the best f0 and rises slowly above it, hence twice the RMS
   rather than the RMS. The paper's configuration C, a 96 px patch seen under strong perspective,
   is the exception: there HyperLS is most accurate near f0 = 100 px, below any point's distance
   from the origin, which no rule from the coordinates' magnitude finds (this rule gives 700, 2.3 %
   above f0 = 600). */
#include <float.h>
#include <math.h>

#include "scale.h"

/* sqrt(sum p_i^2 / (2n)), or infinity when the squares overflow (coordinates beyond about 1e154)
   or are not finite: tvg__auto_f0 then falls back to 1 (the entry points never see this: they refuse
   coordinates beyond TVG__MAX_COORD_AUTO before f0 is chosen). */
static double rms_coordinate(const double *p, size_t n)
{
    double s = 0;
    size_t i;
    for (i = 0; i < 2 * n; i++)
        s += p[i] * p[i];
    return sqrt(s / (2.0 * (double)n));
}

double tvg__auto_f0(const double *p1, const double *p2, size_t n)
{
    const double a = n ? rms_coordinate(p1, n) : 0, b = n ? rms_coordinate(p2, n) : 0;
    const double f0 = 2 * (a > b ? a : b);
    return f0 > 0 && f0 <= DBL_MAX ? f0 : 1.0;
}

double tvg__resolve_f0(double f0, const double *p1, const double *p2, size_t n)
{
    return f0 > 0 ? f0 : tvg__auto_f0(p1, p2, n);
}
