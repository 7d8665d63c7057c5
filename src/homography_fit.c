/* SPDX-License-Identifier: MIT */
/* The choice of estimator and the f0 normalisation (SPEC.md section 0) of the homography. */
#include <math.h>
#include <string.h>

#include "dlt.h"
#include "fns.h"
#include "homography_fit.h"
#include "hyperls.h"
#include "small.h"
#include "validate.h"

/* Unit Frobenius norm and the sign rule of the API: H[8] > 0, else the first nonzero entry. The
   largest entry is divided out first, so that entries near the overflow or underflow threshold
   still normalise. Returns 0 for a zero or non-finite matrix. */
static int canonical_scale(double H[9])
{
    int i = 8, k;
    if (tvg__scale_by_max(H, 9) == 0)
        return 0;
    if (H[8] == 0)
        for (i = 0; i < 8 && H[i] == 0; i++)
            ;
    if (H[i] < 0)
        for (k = 0; k < 9; k++)
            H[k] = -H[k];
    return tvg__unit_norm(H, 9) > 0;
}

/* out = D^-1 in D with D = diag(d, d, 1), canonically scaled: d = f0 takes a pixel H to the
   normalised hn, d = 1/f0 takes hn back to pixels. 0 when the result is not representable (an
   f0 so extreme that entries overflow, or a zero matrix). */
static int conjugate_diag(const double in[9], double d, double out[9])
{
    const double dd[3] = {d, d, 1};
    double tmp[9];
    int i, j;
    memcpy(tmp, in, sizeof tmp);
    if (!canonical_scale(tmp))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            out[3 * i + j] = tmp[3 * i + j] * dd[j] / dd[i];
    return canonical_scale(out);
}

int tvg__h_to_normalised(const double H[9], double f0, double hn[9])
{
    return conjugate_diag(H, f0, hn);
}

int tvg__h_to_pixels(const double hn[9], double f0, double H[9])
{
    return conjugate_diag(hn, 1.0 / f0, H);
}

int tvg__homography_method_ok(int m)
{
    return m >= TVG_HOMOGRAPHY_LS && m <= TVG_HOMOGRAPHY_ONESTEP;
}

static int non_iterative(const double *p1, const double *p2, size_t n, double f0, int method,
                         double hn[9])
{
    if (method == TVG_HOMOGRAPHY_DLT) {
        double H[9];
        int st = tvg__determined(p1, p2, n, f0);
        if (st == TVG_OK)
            st = tvg__dlt(p1, p2, n, H);
        if (st != TVG_OK)
            return st;
        return tvg__h_to_normalised(H, f0, hn) ? TVG_OK : TVG_EDEGENERATE;
    }
    return tvg__algebraic(p1, p2, n, f0, method, hn);
}

int tvg__homography_fit(const double *p1, const double *p2, size_t n, int method,
                        const tvg__hopt *o, double H[9], double hn_unit[9], int *iterations)
{
    double hn[9];
    int st;
    *iterations = 0;
    if (tvg__collinear(p1, n) || tvg__collinear(p2, n))
        return TVG_EDEGENERATE;
    switch (method) {
    case TVG_HOMOGRAPHY_FNS:
        st = non_iterative(p1, p2, n, o->f0, o->fns_init, hn);
        if (st == TVG_OK)
            st = tvg__fns(p1, p2, n, o->f0, o->max_iter, o->tol, hn, iterations);
        break;
    case TVG_HOMOGRAPHY_ONESTEP:
        st = non_iterative(p1, p2, n, o->f0, TVG_HOMOGRAPHY_HYPERLS, hn);
        if (st == TVG_OK)
            st = tvg__fns(p1, p2, n, o->f0, 1, -1.0, hn, iterations);
        break;
    default: st = non_iterative(p1, p2, n, o->f0, method, hn); break;
    }
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    /* unit norm, as the Sampson distance assumes; then pixels */
    if (!tvg__h_to_normalised(hn, 1.0, hn) || !tvg__h_to_pixels(hn, o->f0, H))
        return TVG_EDEGENERATE;
    if (hn_unit)
        memcpy(hn_unit, hn, sizeof hn);
    return st;
}
