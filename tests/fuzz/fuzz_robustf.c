/* SPDX-License-Identifier: MIT */
/* Fuzz target: tvg_fundamental_robust (options, thresholds, seeds) and tvg_relative_pose.
   Invariants: a TVG_OK F is finite with unit norm and its mask counts res.n_inliers; a TVG_OK pose
   has a rotation R (R R^T = I, det +1) and a unit t; nothing is written on failure. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "tvg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXN 48

static void check_f(const double F[9])
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += F[i] * F[i];
    if (!(fabs(s - 1) < 1e-9))
        abort();
}

static void check_pose(const double R[9], const double t[3])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double d = 0;
            for (k = 0; k < 3; k++)
                d += R[3 * i + k] * R[3 * j + k];
            if (!(fabs(d - (i == j)) < 1e-9))
                abort();
        }
    if (!(fabs(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] - 1) < 1e-9))
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, {0, 0, 0, 0}};
    double p1[2 * MAXN], p2[2 * MAXN], F[9], Fr[9], K1[9], K2[9], E[9], R[9], t[3], before[9];
    unsigned char mask[MAXN];
    const size_t n = fuzz_byte(&in) % (MAXN + 1);
    const unsigned flags = fuzz_byte(&in);
    tvg_robust_options opt;
    tvg_fundamental_options fopt;
    tvg_robust_result res;
    size_t i, count = 0, n_front = 0;
    int st;
    tvg_robust_options_init(&opt);
    tvg_fundamental_options_init(&fopt);
    tvg_robust_result_init(&res);
    opt.max_trials = 50;
    opt.threshold = 1.0;
    opt.seed = fuzz_byte(&in);
    if (flags & 1)
        opt.threshold = fuzz_double(&in);
    if (flags & 2)
        fopt.f0 = fuzz_double(&in);
    if (flags & 4)
        fopt.max_iter = (int32_t)(fuzz_byte(&in) % 8) - 1;
    fuzz_fill(&in, p1, 2 * n);
    fuzz_fill(&in, p2, 2 * n);
    for (i = 0; i < 9; i++)
        Fr[i] = before[i] = 7;
    st = tvg_fundamental_robust(p1, p2, n, &opt, &fopt, Fr, mask, &res);
    if (st == TVG_OK) {
        check_f(Fr);
        for (i = 0; i < n; i++)
            count += mask[i] != 0;
        if (count != res.n_inliers)
            abort();
    } else if (memcmp(Fr, before, sizeof Fr) != 0)
        abort();
    fuzz_fill(&in, F, 9);
    fuzz_fill(&in, K1, 9);
    if (flags & 8)
        memcpy(K2, K1, sizeof K2);
    else
        fuzz_fill(&in, K2, 9);
    if (st == TVG_OK && (flags & 16))
        memcpy(F, Fr, sizeof F);
    memcpy(t, before, sizeof t);
    st = tvg_relative_pose(F, K1, K2, p1, p2, n, E, R, t, &n_front);
    if (st == TVG_OK) {
        check_pose(R, t);
        if (n_front == 0 || n_front > n)
            abort();
    } else if (memcmp(t, before, sizeof t) != 0)
        abort();
    return 0;
}
