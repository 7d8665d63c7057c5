/* SPDX-License-Identifier: MIT */
/* The root finder's iteration limit, and what Hartley-Sturm does with it. This program compiles
   src/poly_roots.c itself with a budget of one QR sweep per root instead of 30 (a static link then
   takes its copy instead of the library's), so that the companion-matrix iteration really runs
   out on some sextics and not on others. The rule of tvg.h for per-point functions: a point whose
   roots were not found gets TVG_ENOCONVERGE in point_status, q = p and sq_err 0; every other point
   is corrected (checked against OPTIMAL, which finds no roots, at the same minimum); the call
   returns the first point's status and counts the failures in n_failed. */
#define ITER_PER_ROOT 1
#include "poly_roots.c" /* src/, by -Isrc */

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim.h"
#include "tvg.h"

static int failures;

static void expect(int cond, const char *what)
{
    if (!cond) {
        printf("roots_fail: FAILED: %s\n", what);
        failures++;
    }
}

/* A polynomial with well-separated roots needs more than one sweep per root: the full eigenvalue
   search must report its limit. */
static void check_root_finder(void)
{
    /* (t - 1)(t - 2)...(t - 6) */
    const double a[7] = {720, -1764, 1624, -735, 175, -21, 1};
    double re[6], im[6];
    const int st = tvg__poly_roots(a, 6, re, im);
    expect(st == TVG_ENOCONVERGE, "tvg__poly_roots reaches its limit with 1 sweep per root");
}

int main(void)
{
    static sim_stereo s;
    static double F[9], p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], e[SIM_N];
    static double o1[2 * SIM_N], o2[2 * SIM_N], oe[SIM_N];
    static int ps[SIM_N], ops[SIM_N];
    tvg_correct_result res;
    sim_rng r;
    size_t i, failed = 0, first = SIM_N;
    int st, ost;

    check_root_finder();

    sim_stereo_config(SIM_FORWARD_NEAR, &s);
    expect(tvg_fundamental_from_cameras(s.P1, s.P2, F) == TVG_OK, "F from the cameras");
    sim_seed(&r, 7);
    sim_noise(&r, s.p1, p1, SIM_N, 2.0);
    sim_noise(&r, s.p2, p2, SIM_N, 2.0);

    tvg_correct_result_init(&res);
    st = tvg_correct_matches(F, p1, p2, SIM_N, TVG_CORRECT_HARTLEY_STURM, NULL, q1, q2, e, ps,
                             &res);
    ost = tvg_correct_matches(F, p1, p2, SIM_N, TVG_CORRECT_OPTIMAL, NULL, o1, o2, oe, ops, NULL);
    expect(ost == TVG_OK, "OPTIMAL (no roots) corrects every point");
    for (i = 0; i < SIM_N; i++) {
        if (ps[i] == TVG_ENOCONVERGE) {
            failed++;
            if (first == SIM_N)
                first = i;
            expect(memcmp(q1 + 2 * i, p1 + 2 * i, 2 * sizeof *q1) == 0 &&
                       memcmp(q2 + 2 * i, p2 + 2 * i, 2 * sizeof *q2) == 0 && e[i] == 0,
                   "a failed point keeps q = p and sq_err 0");
        } else {
            const double d = fabs(q1[2 * i] - o1[2 * i]) + fabs(q1[2 * i + 1] - o1[2 * i + 1]) +
                             fabs(q2[2 * i] - o2[2 * i]) + fabs(q2[2 * i + 1] - o2[2 * i + 1]);
            expect(ps[i] == TVG_OK, "a point's status is TVG_OK or TVG_ENOCONVERGE");
            expect(d < 1e-6 && fabs(e[i] - oe[i]) <= 1e-9 * (1 + oe[i]),
                   "a corrected point is OPTIMAL's minimum");
        }
    }
    expect(failed > 0 && failed < SIM_N,
           "some points fail and some do not (else change the budget)");
    expect(st == (failed ? TVG_ENOCONVERGE : TVG_OK), "the call returns the first point's status");
    expect(res.n_failed == failed, "n_failed counts the failed points");
    if (failures == 0)
        printf(
            "roots_fail: root finder at its limit: %zu of %d points TVG_ENOCONVERGE (first %zu), "
            "q = p there, the others at OPTIMAL's minimum\n",
            failed, SIM_N, first);
    return failures != 0;
}
