/* SPDX-License-Identifier: MIT */
/* Entry point of the robust homography: the sample consensus of src/consensus.c with the
   homography model of src/model_h.c. */
#include "consensus.h"
#include "model_h.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

int tvg_homography_robust(const double *p1, const double *p2, size_t n,
                          const tvg_robust_options *opt, const tvg_homography_options *hopt,
                          double H[9], unsigned char *inlier_mask, tvg_robust_result *res)
{
    tvg__ropt o;
    tvg__model_h_ctx ctx;
    tvg__consensus_result r;
    int st;
    if (!p1 || !p2 || !H)
        return TVG_EINVAL;
    st = tvg__robust_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__homography_options_read(hopt, &ctx.hopt);
    if (st == TVG_OK)
        st = tvg__robust_result_check(res);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, 4, ctx.hopt.f0);
    if (st != TVG_OK)
        return st;
    ctx.hopt.f0 = tvg__resolve_f0(ctx.hopt.f0, p1, p2, n);
    ctx.refine_method = o.refine_method;
    st = tvg__consensus_run(&tvg__model_homography, &ctx, p1, p2, n, ctx.hopt.f0, &o, H,
                            inlier_mask, &r);
    if (st == TVG_OK)
        tvg__robust_result_write(res, r.trials, r.n_inliers, r.inlier_rms);
    return st;
}
