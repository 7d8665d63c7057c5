/* SPDX-License-Identifier: MIT */
/* Statistical accuracy with fixed seeds (SPEC.md section 2): E of eq. 46 over Monte-Carlo trials
   against the KCR lower bound. Each test says what its bounds rest on; the Monte-Carlo spread of
   E at 500 trials is about 3%. */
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
    tvg_homography_options o;
    sim_rng r;
    int t, m;
    tvg_homography_options_init(&o);
    o.f0 = SIM_F0; /* the papers' figures are for f0 = 600 */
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
            const int st = tvg_homography_estimate(q1, q2, SIM_N, methods[m], &o, H, NULL);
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

/* Configuration C (strong perspective): FNS started from HyperLS converges in every trial, and the
   ratios E/KCR are what the theory says (SPEC.md section 2, the README's "Which method" table):
   - FNS, the maximum-likelihood estimate, attains the KCR bound to first order: 0.85 <= E/KCR <=
     1.10, 1.10 being 3 Monte-Carlo spreads above the bound. The bound holds for unbiased
     estimators and ML is unbiased only to first order, so at these sigma E may fall a little
     below it, never far (measured here 1.01-1.04; over 40 other seeds of 500 trials 0.92-1.08).
     Non-convergence, or a wrong step, leaves E near HyperLS's 2.
   - HyperLS shares the first-order covariance of the algebraic methods (eq. 34), which predicts
     1.98 KCR in C ("about 2x" in the README): 1.7 <= E/KCR <= 2.3, i.e. that prediction +-15%
     (measured 1.98-2.14; over 40 seeds 1.87-2.17). Above it means an accuracy regression; below,
     that HyperLS no longer is the method documented.
   - LS is dominated by its bias in C (SPEC.md: 6.3 KCR at sigma 0.5, 17.8 at 1):
     E_LS >= 2 E_HyperLS (measured 3.1-8.8 times; over 40 seeds at least 2.9). HyperLS below LS
     is the paper's claim.
   No method may fail on these data (the non-iterative ones have no failure mode here). */
START_TEST(test_config_c_fns_from_hyperls_converges)
{
    const int methods[3] = {TVG_HOMOGRAPHY_LS, TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_FNS};
    static const double sigmas[] = {0.5, 1.0, 1.5};
    double E[3], kcr;
    int nc[3], k;
    for (k = 0; k < 3; k++) {
        const double s = sigmas[k];
        run(sim_config_C, s, methods, 3, E, nc, &kcr, 77 + (uint64_t)k);
        printf("config C, sigma %.1f: FNS from HyperLS failed %d of %d; E/KCR LS %.3f HyperLS "
               "%.3f FNS %.3f\n",
               s, nc[2], TRIALS, E[0] / kcr, E[1] / kcr, E[2] / kcr);
        ck_assert_msg(nc[2] == 0, "C %.1f: FNS failed in %d trials", s, nc[2]);
        ck_assert_msg(nc[0] + nc[1] == 0, "C %.1f: LS failed %d, HyperLS %d", s, nc[0], nc[1]);
        ck_assert_msg(E[2] <= 1.10 * kcr && E[2] >= 0.85 * kcr, "C %.1f: FNS %g KCR", s,
                      E[2] / kcr);
        ck_assert_msg(E[1] <= 2.3 * kcr && E[1] >= 1.7 * kcr, "C %.1f: HyperLS %g KCR", s,
                      E[1] / kcr);
        ck_assert_msg(E[0] >= 2 * E[1], "C %.1f: LS %g KCR not above 2x HyperLS %g KCR", s,
                      E[0] / kcr, E[1] / kcr);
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
