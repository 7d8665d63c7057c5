/* SPDX-License-Identifier: MIT */
/* Entry point of the correction of correspondences to the epipolar constraint. */
#include "correction.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

int tvg_correct_matches(const double F[9], const double *p1, const double *p2, size_t n, int method,
                        const tvg_correct_options *opt, double *q1, double *q2, double *sq_err,
                        int *point_status, tvg_correct_result *res)
{
    tvg__copt o;
    tvg__correction c;
    tvg__point_stats stats;
    int st;
    if (!F || !p1 || !p2 || !q1 || !q2 || !tvg__correct_method_ok(method))
        return TVG_EINVAL;
    st = tvg__correct_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__correct_result_check(res);
    if (st == TVG_OK)
        st = tvg__correction_check_buffers(p1, p2, n, q1, q2, sq_err, point_status);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, 0, o.f0);
    if (st != TVG_OK)
        return st;
    o.f0 = tvg__resolve_f0(o.f0, p1, p2, n);
    st = tvg__correction_init(&c, F, p1, p2, n, method, &o);
    if (st != TVG_OK)
        return st;
    tvg__correction_run(&c, q1, q2, sq_err, point_status, &stats);
    tvg__correct_result_write(res, &stats);
    return stats.first;
}
