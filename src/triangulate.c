/* SPDX-License-Identifier: MIT */
/* Entry points for 3-D points from two views (SPEC.md section 5): linear (DLT) triangulation, the
   fundamental matrix of two cameras, and optimal triangulation (correction, then DLT, which is
   then exact). */
#include <stdlib.h>

#include "camera.h"
#include "correction.h"
#include "options.h"
#include "scale.h"
#include "tvg.h"
#include "validate.h"

int tvg_fundamental_from_cameras(const double P1[12], const double P2[12], double F[9])
{
    double S1[12], S2[12];
    int st;
    if (!P1 || !P2 || !F)
        return TVG_EINVAL;
    st = tvg__cameras_check(P1, P2, S1, S2);
    return st == TVG_OK ? tvg__cameras_fundamental(S1, S2, F) : st;
}

int tvg_triangulate_dlt(const double P1[12], const double P2[12], const double *p1,
                        const double *p2, size_t n, double *TVG_RESTRICT X)
{
    double S1[12], S2[12];
    size_t i;
    int st;
    if (!P1 || !P2 || !p1 || !p2 || !X)
        return TVG_EINVAL;
    st = tvg__cameras_check(P1, P2, S1, S2);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, 0, 1.0);
    if (st != TVG_OK)
        return st;
    for (i = 0; i < n; i++)
        tvg__dlt_point(S1, S2, p1 + 2 * i, p2 + 2 * i, X + 4 * i);
    return TVG_OK;
}

int tvg_triangulate_optimal(const double P1[12], const double P2[12], const double *p1,
                            const double *p2, size_t n, int method, const tvg_correct_options *opt,
                            double *TVG_RESTRICT X, double *TVG_RESTRICT sq_err,
                            int *TVG_RESTRICT point_status)
{
    double F[9], *q, S1[12], S2[12];
    tvg__copt o;
    tvg__correction c;
    tvg__point_stats stats;
    size_t i;
    int st;
    if (!P1 || !P2 || !p1 || !p2 || !X)
        return TVG_EINVAL;
    st = tvg__cameras_check(P1, P2, S1, S2);
    if (st == TVG_OK)
        st = tvg__cameras_fundamental(S1, S2, F);
    if (st == TVG_OK && !tvg__correct_method_ok(method))
        st = TVG_EINVAL;
    if (st == TVG_OK)
        st = tvg__correct_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__correction_check_buffers(p1, p2, n, NULL, NULL, sq_err, point_status);
    if (st == TVG_OK)
        st = tvg__check_points(p1, p2, n, 0, o.f0);
    if (st != TVG_OK)
        return st;
    o.f0 = tvg__resolve_f0(o.f0, p1, p2, n);
    st = tvg__correction_init(&c, F, p1, p2, n, method, &o);
    if (st != TVG_OK)
        return st;
    q = malloc((4 * n + 1) * sizeof *q);
    if (!q)
        return TVG_ENOMEM;
    /* From here every point is processed: a point whose correction fails is triangulated from
       its uncorrected pair (q = p) and its status is reported. */
    tvg__correction_run(&c, q, q + 2 * n, sq_err, point_status, &stats);
    for (i = 0; i < n; i++)
        tvg__dlt_point(S1, S2, q + 2 * i, q + 2 * n + 2 * i, X + 4 * i);
    free(q);
    return stats.first;
}
