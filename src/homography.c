/* SPDX-License-Identifier: MIT */
/* Public homography entry points: validation, the f0 normalisation (SPEC.md section 0) and the
   choice of estimator. */
#include <math.h>
#include <string.h>

#include "tvg_internal.h"

/* Unit Frobenius norm and the sign rule of the API: H[8] > 0, else the first nonzero entry. The
   largest entry is divided out first, so that entries near the overflow or underflow threshold
   still normalise. Returns -1 for a zero or non-finite matrix. */
static int canonical_scale(double H[9])
{
    double m = 0, s = 0;
    int i = 8;
    for (i = 0; i < 9; i++)
        m = fmax(m, fabs(H[i]));
    if (!(m > 0) || !isfinite(m))
        return -1;
    for (i = 0; i < 9; i++) {
        H[i] /= m;
        s += H[i] * H[i];
    }
    s = sqrt(s);
    i = 8;
    if (H[8] == 0)
        for (i = 0; i < 8 && H[i] == 0; i++)
            ;
    if (H[i] < 0)
        s = -s;
    for (i = 0; i < 9; i++)
        H[i] /= s;
    return 0;
}

/* out = D^-1 in D with D = diag(d, d, 1), canonically scaled: d = f0 takes a pixel H to the
   normalised hn, d = 1/f0 takes hn back to pixels. -1 when the result is not representable (an
   f0 so extreme that entries overflow, or a zero matrix). */
static int conjugate_diag(const double in[9], double d, double out[9])
{
    const double dd[3] = {d, d, 1};
    double tmp[9];
    int i, j;
    for (i = 0; i < 9; i++)
        tmp[i] = in[i];
    if (canonical_scale(tmp) != 0)
        return -1;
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

static int is_method(int m)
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
        return tvg__h_to_normalised(H, f0, hn) == 0 ? TVG_OK : TVG_EDEGENERATE;
    }
    return tvg__algebraic(p1, p2, n, f0, method, hn);
}

int tvg_homography_estimate(const double *p1, const double *p2, size_t n, int method,
                            const tvg_homography_options *opt, double H[9],
                            tvg_homography_result *res)
{
    tvg__hopt o;
    double hn[9], Hp[9], d2 = 0;
    int st, iters = 0;
    if (!p1 || !p2 || !H || n < 4 || !is_method(method))
        return TVG_EINVAL;
    st = tvg__homography_options_read(opt, &o);
    if (st != TVG_OK)
        return st;
    st = tvg__homography_result_check(res);
    if (st != TVG_OK)
        return st;
    if (n > SIZE_MAX / 32 || !tvg__coords_ok(p1, 2 * n, o.f0) || !tvg__coords_ok(p2, 2 * n, o.f0))
        return TVG_EINVAL;
    if (tvg__collinear(p1, n) || tvg__collinear(p2, n))
        return TVG_EDEGENERATE;
    switch (method) {
    case TVG_HOMOGRAPHY_FNS:
        st = non_iterative(p1, p2, n, o.f0, o.fns_init, hn);
        if (st == TVG_OK)
            st = tvg__fns(p1, p2, n, o.f0, o.max_iter, o.tol, hn, &iters);
        break;
    case TVG_HOMOGRAPHY_ONESTEP:
        st = non_iterative(p1, p2, n, o.f0, TVG_HOMOGRAPHY_HYPERLS, hn);
        if (st == TVG_OK)
            st = tvg__fns(p1, p2, n, o.f0, 1, -1.0, hn, &iters);
        break;
    default:
        st = non_iterative(p1, p2, n, o.f0, method, hn);
        break;
    }
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    /* unit norm, as the Sampson distance assumes; then pixels */
    if (tvg__h_to_normalised(hn, 1.0, hn) != 0 || tvg__h_to_pixels(hn, o.f0, Hp) != 0)
        return TVG_EDEGENERATE;
    if (res) { /* one more pass over the points: only when asked for */
        double X[81];
        tvg__fns_accumulate(p1, p2, n, o.f0, hn, 0, X, &d2, NULL);
        tvg__homography_result_write(res, iters, o.f0 * sqrt(fmax(d2, 0.0) / (double)n));
    }
    memcpy(H, Hp, sizeof Hp);
    return st;
}

int tvg_homography_kcr(const double *p1, const double *p2, size_t n, const double H[9],
                       double f0, double *TVG_RESTRICT rms, double *TVG_RESTRICT cov)
{
    double hn[9], M[81], w[9], Z[81], tr = 0;
    int i, j, k, st;
    if (!p1 || !p2 || !H || !rms || n < 4 || !isfinite(f0) || !(f0 > 0))
        return TVG_EINVAL;
    if (!tvg__all_finite(H, 9) || !tvg__coords_ok(p1, 2 * n, f0) ||
        !tvg__coords_ok(p2, 2 * n, f0) || tvg__h_to_normalised(H, f0, hn) != 0)
        return TVG_EINVAL;
    if (tvg__collinear(p1, n) || tvg__collinear(p2, n))
        return TVG_EDEGENERATE;
    tvg__fns_accumulate(p1, p2, n, f0, hn, 0, M, NULL, NULL);
    for (i = 0; i < 81; i++)
        M[i] /= (double)n;
    st = tvg__sym9_eig(M, w, Z);
    if (st != TVG_OK)
        return st;
    if (!(w[8] > 0) || !(w[1] > 1e-12 * w[8]))
        return TVG_EDEGENERATE;
    for (k = 1; k < 9; k++)
        tr += 1.0 / w[k];
    *rms = sqrt(tr / (double)n) / f0;
    if (cov) {
        const double s = 1.0 / ((double)n * f0 * f0);
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                double c = 0;
                for (k = 1; k < 9; k++)
                    c += Z[9 * k + i] * Z[9 * k + j] / w[k];
                cov[9 * i + j] = s * c;
            }
    }
    return TVG_OK;
}

int tvg_homography_error(const double H[9], const double H_true[9], double f0, double *err)
{
    double h[9], hb[9], dot = 0, e2 = 0;
    int i;
    if (!H || !H_true || !err || !isfinite(f0) || !(f0 > 0) || !tvg__all_finite(H, 9) ||
        !tvg__all_finite(H_true, 9))
        return TVG_EINVAL;
    if (tvg__h_to_normalised(H, f0, h) != 0 || tvg__h_to_normalised(H_true, f0, hb) != 0)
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
