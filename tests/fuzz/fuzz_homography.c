/* SPDX-License-Identifier: MIT */
/* Fuzz target: tvg_homography_estimate (every method and option), tvg_homography_robust (with
   and without match qualities), tvg_homography_kcr and tvg_homography_error. Besides not
   crashing, a success must return a finite, unit-norm H. */
#include <math.h>
#include <stdlib.h>

#include "fuzz_input.h"
#include "tvg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 48

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, {0, 0, 0, 0}};
    double p1[2 * MAXN], p2[2 * MAXN], H[9] = {0}, H2[9], rms, cov[81], err;
    const size_t n = fuzz_byte(&in) % (MAXN + 1);
    /* every method and one number outside the enum on either side: LS - 1 .. ONESTEP + 1 */
    const int method = TVG_HOMOGRAPHY_LS - 1 +
                       (int)(fuzz_byte(&in) % (TVG_HOMOGRAPHY_ONESTEP - TVG_HOMOGRAPHY_LS + 3));
    const unsigned flags = fuzz_byte(&in);
    tvg_homography_options opt;
    tvg_homography_result res;
    int st, i;
    tvg_homography_options_init(&opt);
    tvg_homography_result_init(&res);
    if (flags & 1)
        opt.f0 = fuzz_double(&in);
    if (flags & 2)
        opt.tol = fuzz_double(&in);
    if (flags & 4)
        opt.max_iter = (int32_t)(fuzz_byte(&in) % 8) - 1;
    if (flags & 8) /* LS - 1 .. ONESTEP: the valid starts LS .. HYPERLS and invalid ones */
        opt.fns_init = TVG_HOMOGRAPHY_LS - 1 +
                       (int32_t)(fuzz_byte(&in) % (TVG_HOMOGRAPHY_ONESTEP - TVG_HOMOGRAPHY_LS + 2));
    if (flags & 16)
        opt.struct_size = (uint32_t)fuzz_byte(&in);
    fuzz_fill(&in, p1, 2 * n);
    fuzz_fill(&in, p2, 2 * n);
    st = tvg_homography_estimate(p1, p2, n, method, (flags & 32) ? NULL : &opt, H, &res);
    if (st == TVG_OK || st == TVG_ENOCONVERGE) {
        double s = 0;
        for (i = 0; i < 9; i++) {
            if (!isfinite(H[i]))
                abort();
            s += H[i] * H[i];
        }
        if (fabs(s - 1) > 1e-9 || H[8] < 0)
            abort();
    }
    {
        tvg_robust_options ro;
        unsigned char mask[MAXN];
        double q[MAXN];
        tvg_robust_options_init(&ro);
        ro.max_trials = (int32_t)(fuzz_byte(&in) % 64) + 1;
        ro.seed = fuzz_byte(&in);
        if (ro.seed & 1) { /* PROSAC, qualities from the points (no input read: the corpus keeps
                              its meaning); a huge difference overflows to Inf */
            for (i = 0; i < (int)n; i++)
                q[i] = p2[2 * i] - p1[2 * i];
            ro.quality = q;
        }
        if (flags & 128)
            ro.threshold = fuzz_double(&in);
        st = tvg_homography_robust(p1, p2, n, &ro, &opt, H2, mask, NULL);
        if (st == TVG_OK)
            for (i = 0; i < 9; i++)
                if (!isfinite(H2[i]))
                    abort();
    }
    fuzz_fill(&in, H2, 9);
    st = tvg_homography_kcr(p1, p2, n, H2, fuzz_double(&in), &rms, (flags & 64) ? cov : NULL);
    if (st == TVG_OK && !(rms >= 0))
        abort();
    st = tvg_homography_error(H, H2, fuzz_double(&in), &err);
    if (st == TVG_OK && !(err >= 0 && err <= 1 + 1e-12))
        abort();
    return 0;
}
