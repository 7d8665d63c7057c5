/* SPDX-License-Identifier: MIT */
/* Fuzz target: tvg_correct_matches (every method, options, in place), tvg_fundamental_from_cameras,
   tvg_triangulate_dlt and tvg_triangulate_optimal. Invariants: a point reported TVG_OK has finite
   corrected coordinates and sq_err; a failed point keeps q = p; a successful triangulation gives
   unit-norm points with X[3] >= 0. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "tvg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 32

static void check_points(const double *X, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const double *x = X + 4 * i;
        const double s = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
        if (!(fabs(s - 1) < 1e-9) || !(x[3] >= 0))
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, {0, 0, 0, 0}};
    double F[9], P1[12], P2[12], p1[2 * MAXN], p2[2 * MAXN], q1[2 * MAXN], q2[2 * MAXN];
    double e[MAXN], X[4 * MAXN];
    int ps[MAXN];
    const size_t n = fuzz_byte(&in) % (MAXN + 1);
    /* every method and one number outside the enum on either side: OPTIMAL - 1 .. HS + 1 */
    const int method = TVG_CORRECT_OPTIMAL - 1 +
                       (int)(fuzz_byte(&in) %
                             (TVG_CORRECT_HARTLEY_STURM - TVG_CORRECT_OPTIMAL + 3));
    const unsigned flags = fuzz_byte(&in);
    tvg_correct_options opt;
    tvg_correct_result res;
    size_t i;
    int st;
    tvg_correct_options_init(&opt);
    tvg_correct_result_init(&res);
    if (flags & 1)
        opt.f0 = fuzz_double(&in);
    if (flags & 2)
        opt.tol = fuzz_double(&in);
    if (flags & 4)
        opt.max_iter = (int32_t)(fuzz_byte(&in) % 8) - 1;
    fuzz_fill(&in, P1, 12);
    fuzz_fill(&in, P2, 12);
    fuzz_fill(&in, p1, 2 * n);
    fuzz_fill(&in, p2, 2 * n);
    /* F from the cameras when they are valid (a true rank-2 F), else raw bytes */
    if ((flags & 8) || tvg_fundamental_from_cameras(P1, P2, F) != TVG_OK)
        fuzz_fill(&in, F, 9);
    memcpy(q1, p1, sizeof q1);
    memcpy(q2, p2, sizeof q2);
    if (flags & 16) /* in place */
        st = tvg_correct_matches(F, q1, q2, n, method, &opt, q1, q2, e, ps, &res);
    else
        st = tvg_correct_matches(F, p1, p2, n, method, &opt, q1, q2, e, ps, &res);
    if (st == TVG_OK || st == TVG_EDEGENERATE || st == TVG_ENOCONVERGE || st == TVG_ELAPACK) {
        uint64_t failed = 0;
        for (i = 0; i < n; i++) {
            if (ps[i] == TVG_OK) {
                if (!isfinite(q1[2 * i]) || !isfinite(q1[2 * i + 1]) || !isfinite(q2[2 * i]) ||
                    !isfinite(q2[2 * i + 1]) || !(e[i] >= 0))
                    abort();
            } else {
                failed++;
                if (memcmp(q1 + 2 * i, p1 + 2 * i, 2 * sizeof *q1) ||
                    memcmp(q2 + 2 * i, p2 + 2 * i, 2 * sizeof *q2) || e[i] != 0)
                    abort();
            }
        }
        if (failed != res.n_failed)
            abort();
    }
    if (tvg_triangulate_dlt(P1, P2, p1, p2, n, X) == TVG_OK)
        check_points(X, n);
    st = tvg_triangulate_optimal(P1, P2, p1, p2, n, method, &opt, X, e, ps);
    if (st == TVG_OK)
        check_points(X, n);
    return 0;
}
