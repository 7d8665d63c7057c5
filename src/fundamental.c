/* SPDX-License-Identifier: MIT */
/* Entry points of the fundamental matrix: estimation, its KCR lower bound and the error
   measure. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "fkcr.h"
#include "fmatrix.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

#define N_MIN 8

/* The point lists, then f0 from them when the options leave it to the data, then the coordinate
   limit for the f0 of the call: one pass over the points for the limit. A non-finite coordinate,
   or one so large that its square overflows, gives tvg__auto_f0's fallback f0 = 1, at which the
   limit refuses it, so no separate finiteness pass is needed before f0 is chosen. */
static int points_and_f0(const double *p1, const double *p2, size_t n, tvg__fopt *o)
{
    if (o->f0 == 0) {
        if (!p1 || !p2 || n < N_MIN || n > TVG__MAX_POINTS)
            return TVG_EINVAL;
        o->f0 = tvg__resolve_f0(0.0, p1, p2, n);
    }
    return tvg__check_points(p1, p2, n, N_MIN, o->f0);
}

int tvg_fundamental_estimate(const double *p1, const double *p2, size_t n, int method,
                             const tvg_fundamental_options *opt, double *TVG_RESTRICT F,
                             tvg_fundamental_result *TVG_RESTRICT res)
{
    tvg__fopt o;
    double Fp[9], J = 0;
    int st, iters = 0;
    if (!p1 || !p2 || !F || !tvg__fundamental_method_ok(method))
        return TVG_EINVAL;
    st = tvg__fundamental_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__fundamental_result_check(res);
    if (st == TVG_OK)
        st = points_and_f0(p1, p2, n, &o);
    if (st != TVG_OK)
        return st;
    st = tvg__fundamental_fit(p1, p2, n, method, &o, Fp, &iters, res ? &J : NULL);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    tvg__fundamental_result_write(res, iters, sqrt(J / (double)n), J);
    memcpy(F, Fp, sizeof Fp);
    return st;
}

int tvg_fundamental_kcr(const double *p1, const double *p2, size_t n, const double F[9], double f0,
                        double *TVG_RESTRICT rms, double *TVG_RESTRICT cov)
{
    double t[9], r, V[81];
    int st;
    if (!p1 || !p2 || !F || !rms || !isfinite(f0) || !(f0 > 0))
        return TVG_EINVAL;
    if (!tvg__all_finite(F, 9) || tvg__check_points(p1, p2, n, N_MIN, f0) != TVG_OK ||
        !tvg__f_to_normalised(F, f0, t))
        return TVG_EINVAL;
    st = tvg__fundamental_kcr(p1, p2, n, t, f0, &r, cov ? V : NULL);
    if (st != TVG_OK)
        return st;
    *rms = r;
    if (cov)
        memcpy(cov, V, sizeof V);
    return TVG_OK;
}

int tvg_fundamental_error(const double F[9], const double F_true[9], double f0, double *err)
{
    double t[9], tb[9], dot = 0, e2 = 0;
    int i;
    if (!F || !F_true || !err || !isfinite(f0) || !(f0 > 0) || !tvg__all_finite(F, 9) ||
        !tvg__all_finite(F_true, 9))
        return TVG_EINVAL;
    if (!tvg__f_to_normalised(F, f0, t) || !tvg__f_to_normalised(F_true, f0, tb))
        return TVG_EINVAL;
    for (i = 0; i < 9; i++)
        dot += t[i] * tb[i];
    for (i = 0; i < 9; i++) {
        const double d = t[i] - dot * tb[i]; /* (I - tb tb^T) t; the sign of t drops out */
        e2 += d * d;
    }
    *err = sqrt(e2);
    return TVG_OK;
}
