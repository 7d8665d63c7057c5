/* SPDX-License-Identifier: MIT */
/* Statistical accuracy with fixed seeds (SPEC.md section 2): E of eq. 46 over Monte-Carlo trials
   against the KCR lower bound. The bounds asserted are the issue's; the Monte-Carlo spread of E
   at 500 trials is about 3%. */
#include <math.h>
#include <stdio.h>

#include "testutil.h"

#define TRIALS 500

typedef size_t (*config_fn)(double *, double *, double *);

/* E (eq. 46) of each method over TRIALS noisy copies; nonconv counts non-TVG_OK statuses. */
static void run(config_fn cfg, double sigma, const int *methods, int nm, double *E, int *nonconv,
                double *kcr, uint64_t seed)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], Ht[9], H[9], err;
    double sum[8] = {0};
    sim_rng r;
    int t, m;
    cfg(p1, p2, Ht);
    ck_assert_int_eq(tvg_homography_kcr(p1, p2, SIM_N, Ht, SIM_F0, kcr, NULL), TVG_OK);
    *kcr *= sigma;
    sim_seed(&r, seed);
    for (m = 0; m < nm; m++)
        nonconv[m] = 0;
    for (t = 0; t < TRIALS; t++) {
        sim_noise(&r, p1, q1, SIM_N, sigma);
        sim_noise(&r, p2, q2, SIM_N, sigma);
        for (m = 0; m < nm; m++) {
            const int st = tvg_homography_estimate(q1, q2, SIM_N, methods[m], NULL, H, NULL);
            if (st != TVG_OK) {
                nonconv[m]++;
                continue;
            }
            tvg_homography_error(H, Ht, SIM_F0, &err);
            sum[m] += err * err;
        }
    }
    for (m = 0; m < nm; m++)
        E[m] = sqrt(sum[m] / (TRIALS - nonconv[m]));
}

START_TEST(test_config_a_sigma1_bounds)
{
    const int methods[3] = {TVG_HOMOGRAPHY_LS, TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_FNS};
    double E[3], kcr;
    int nc[3];
    run(sim_config_A, 1.0, methods, 3, E, nc, &kcr, 2024);
    printf("config A, sigma 1, %d trials: E/KCR LS %.3f HyperLS %.3f FNS %.3f\n", TRIALS,
           E[0] / kcr, E[1] / kcr, E[2] / kcr);
    ck_assert_int_eq(nc[0] + nc[1] + nc[2], 0);
    ck_assert_msg(E[2] <= 1.05 * kcr, "FNS %g", E[2] / kcr);
    ck_assert_msg(E[1] <= 1.10 * kcr, "HyperLS %g", E[1] / kcr);
    ck_assert_msg(E[0] > E[1], "LS %g not worse than HyperLS %g", E[0] / kcr, E[1] / kcr);
}
END_TEST

START_TEST(test_config_c_fns_from_hyperls_converges)
{
    const int methods[1] = {TVG_HOMOGRAPHY_FNS};
    static const double sigmas[] = {0.5, 1.0, 1.5};
    double E, kcr;
    int nc, k;
    for (k = 0; k < 3; k++) {
        run(sim_config_C, sigmas[k], methods, 1, &E, &nc, &kcr, 77 + (uint64_t)k);
        printf("config C, sigma %.1f: FNS from HyperLS failed %d of %d, E/KCR %.3f\n",
               sigmas[k], nc, TRIALS, E / kcr);
        ck_assert_int_eq(nc, 0);
    }
}
END_TEST

/* ONESTEP (HyperLS + one FNS step) against converged FNS on the same trials, and the bound. */
static void check_onestep(config_fn cfg, double sigma, const char *name, uint64_t seed)
{
    const int methods[3] = {TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_ONESTEP, TVG_HOMOGRAPHY_FNS};
    double E[3], kcr;
    int nc[3];
    run(cfg, sigma, methods, 3, E, nc, &kcr, seed);
    printf("config %s, sigma %.1f, %d trials: E/KCR HyperLS %.3f ONESTEP %.3f FNS %.3f\n", name,
           sigma, TRIALS, E[0] / kcr, E[1] / kcr, E[2] / kcr);
    ck_assert_int_eq(nc[0] + nc[1] + nc[2], 0);
    ck_assert_msg(fabs(E[1] - E[2]) <= 0.03 * E[2], "%s %.1f: ONESTEP %g vs FNS %g", name, sigma,
                  E[1], E[2]);
    ck_assert_msg(E[1] <= 1.08 * kcr, "%s %.1f: ONESTEP %g KCR", name, sigma, E[1] / kcr);
}

START_TEST(test_onestep_at_the_bound)
{
    check_onestep(sim_config_C, 0.5, "C", 501);
    check_onestep(sim_config_C, 1.5, "C", 502);
    check_onestep(sim_config_A, 1.0, "A", 503);
    check_onestep(sim_config_A, 3.0, "A", 504);
}
END_TEST

Suite *homography_stats_suite(void)
{
    Suite *s = suite_create("homography statistics");
    TCase *tc = tcase_create("statistics");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_config_a_sigma1_bounds);
    tcase_add_test(tc, test_config_c_fns_from_hyperls_converges);
    tcase_add_test(tc, test_onestep_at_the_bound);
    suite_add_tcase(s, tc);
    return s;
}
