/* SPDX-License-Identifier: MIT */
/* Entry point of the robust fundamental matrix: the sample consensus of src/consensus.c with the
   model of src/model_f.c. */
#include "consensus.h"
#include "model_f.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

/* The fewest correspondences: a minimal sample is 7, the maximum-likelihood refit needs 8. */
#define N_MIN 8

int tvg_fundamental_robust(const double *p1, const double *p2, size_t n,
                           const tvg_robust_options *opt, const tvg_fundamental_options *fopt,
                           double F[9], unsigned char *inlier_mask, tvg_robust_result *res)
{
    tvg__ropt o;
    tvg__model_f_ctx ctx;
    tvg__model_f_state state;
    tvg__consensus_result r;
    int st;
    if (!p1 || !p2 || !F)
        return TVG_EINVAL;
    st = tvg__robust_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__fundamental_options_read(fopt, &ctx.fopt);
    if (st == TVG_OK)
        st = tvg__robust_result_check(res);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, N_MIN, ctx.fopt.f0);
    if (st != TVG_OK)
        return st;
    ctx.fopt.f0 = tvg__resolve_f0(ctx.fopt.f0, p1, p2, n);
    ctx.seed = o.seed;
    ctx.state = &state;
    st = tvg__model_f_state_init(&state, n);
    if (st == TVG_OK)
        st = tvg__consensus_run(&tvg__model_fundamental, &ctx, p1, p2, n, ctx.fopt.f0, &o, F,
                                inlier_mask, &r);
    tvg__model_f_state_free(&state);
    if (st == TVG_OK)
        tvg__robust_result_write(res, r.trials, r.n_inliers, r.inlier_rms);
    return st;
}
