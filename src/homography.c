/* SPDX-License-Identifier: MIT */
/* Entry points of the homography: estimation, its KCR lower bound and the error measure. */
#include <math.h>
#include <string.h>

#include "fns.h"
#include "homography_fit.h"
#include "kcr.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

int tvg_homography_estimate(const double *p1, const double *p2, size_t n, int method,
                            const tvg_homography_options *opt, double H[9],
                            tvg_homography_result *res)
{
    tvg__hopt o;
    double hn[9], Hp[9];
    int st, iters = 0;
    if (!p1 || !p2 || !H || !tvg__homography_method_ok(method))
        return TVG_EINVAL;
    st = tvg__homography_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__homography_result_check(res);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, 4, o.f0);
    if (st != TVG_OK)
        return st;
    o.f0 = tvg__resolve_f0(o.f0, p1, p2, n);
    st = tvg__homography_fit(p1, p2, n, method, &o, Hp, hn, &iters);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    if (res) { /* one more pass over the points: only when asked for */
        double X[81], d2 = 0;
        tvg__fns_accumulate(p1, p2, n, o.f0, hn, 0, X, &d2, NULL);
        tvg__homography_result_write(res, iters, o.f0 * sqrt(fmax(d2, 0.0) / (double)n));
    }
    memcpy(H, Hp, sizeof Hp);
    return st;
}

int tvg_homography_kcr(const double *p1, const double *p2, size_t n, const double H[9], double f0,
                       double *TVG_RESTRICT rms, double *TVG_RESTRICT cov)
{
    double hn[9];
    if (!p1 || !p2 || !H || !rms || !isfinite(f0) || !(f0 > 0))
        return TVG_EINVAL;
    if (!tvg__all_finite(H, 9) || tvg__check_points(p1, p2, n, 4, f0) != TVG_OK ||
        !tvg__h_to_normalised(H, f0, hn))
        return TVG_EINVAL;
    if (tvg__collinear(p1, n) || tvg__collinear(p2, n))
        return TVG_EDEGENERATE;
    return tvg__homography_kcr(p1, p2, n, hn, f0, rms, cov);
}

int tvg_homography_error(const double H[9], const double H_true[9], double f0, double *err)
{
    double h[9], hb[9], dot = 0, e2 = 0;
    int i;
    if (!H || !H_true || !err || !isfinite(f0) || !(f0 > 0) || !tvg__all_finite(H, 9) ||
        !tvg__all_finite(H_true, 9))
        return TVG_EINVAL;
    if (!tvg__h_to_normalised(H, f0, h) || !tvg__h_to_normalised(H_true, f0, hb))
        return TVG_EINVAL;
    for (i = 0; i < 9; i++)
        dot += h[i] * hb[i];
    for (i = 0; i < 9; i++) {
        const double d = h[i] - dot * hb[i]; /* (I - hb hb^T) h; the sign of h drops out */
        e2 += d * d;
    }
    *err = sqrt(e2);
    return TVG_OK;
}
