/* SPDX-License-Identifier: MIT */
/* Statistical accuracy of the F estimators with fixed seeds, in the three scene types of SPEC.md
   section 8 (n = 100): E = sqrt(mean err^2) over Monte-Carlo trials against the KCR bound with
   the rank constraint. With 7 degrees of freedom and TRIALS trials, E is estimated to about
   1 / sqrt(2 * 7 * TRIALS) = 3 % (one standard deviation); each bound below says what it rests
   on. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define TRIALS 400
#define NPTS 100
#define NM 4          /* 8POINT, HYPERLS, ML, and the reference HyperLS + correction */
#define REF_TRIALS 50 /* the (slow, literal) reference runs on the first trials only */

static const char *const SCENE_NAME[3] = {"converging", "forward", "shallow forward"};

typedef struct cell {
    double E[NM], kcr;
    double E_hyper_ref_trials; /* HYPERLS over the trials of the reference */
    int fail[NM];
} cell;

static void run_cell(int scene, double sigma, uint64_t seed, cell *c)
{
    static const int methods[3] = {TVG_FUNDAMENTAL_8POINT, TVG_FUNDAMENTAL_HYPERLS,
                                   TVG_FUNDAMENTAL_ML};
    double p1[2 * NPTS], p2[2 * NPTS], q1[2 * NPTS], q2[2 * NPTS], F[9], t[9], err;
    double sum[NM] = {0}, sum_h = 0;
    const double d[3] = {600.0, 600.0, 1};
    tvg_fundamental_options o;
    sim_fscene s;
    sim_rng r;
    int k, m, i;
    sim_fscene_config(scene, &s);
    sim_seed(&r, seed);
    sim_fscene_points(&s, &r, NPTS, p1, p2);
    ck_assert_int_eq(tvg_fundamental_kcr(p1, p2, NPTS, s.F, 600.0, &c->kcr, NULL), TVG_OK);
    c->kcr *= sigma;
    tvg_fundamental_options_init(&o);
    o.f0 = 600.0;
    memset(c->fail, 0, sizeof c->fail);
    for (k = 0; k < TRIALS; k++) {
        sim_noise(&r, p1, q1, NPTS, sigma);
        sim_noise(&r, p2, q2, NPTS, sigma);
        for (m = 0; m < 3; m++) {
            if (tvg_fundamental_estimate(q1, q2, NPTS, methods[m], &o, F, NULL) != TVG_OK) {
                c->fail[m]++;
                continue;
            }
            tvg_fundamental_error(F, s.F, 600.0, &err);
            sum[m] += err * err;
            if (m == 1 && k < REF_TRIALS)
                sum_h += err * err;
        }
        if (k >= REF_TRIALS)
            continue;
        reff_algebraic(q1, q2, NPTS, 600.0, TVG_FUNDAMENTAL_HYPERLS, t);
        reff_rank2(q1, q2, NPTS, 600.0, t);
        for (i = 0; i < 9; i++)
            F[i] = t[i] / (d[i / 3] * d[i % 3]);
        tvg_fundamental_error(F, s.F, 600.0, &err);
        sum[3] += err * err;
    }
    for (m = 0; m < 3; m++)
        c->E[m] = sqrt(sum[m] / (TRIALS - c->fail[m])) / c->kcr;
    c->E[3] = sqrt(sum[3] / REF_TRIALS) / c->kcr;
    c->E_hyper_ref_trials = sqrt(sum_h / REF_TRIALS) / c->kcr;
}

/* The table of SPEC section 8 for this project's scenes, and what must hold in it:
   - ML converges in every trial of every scene (FNS + correction fails in 5-92 % of such trials);
   - HYPERLS is the reference HyperLS + correction (the same estimator: within 3 %, in fact to
     rounding), compared on the first REF_TRIALS trials;
   - converging scene (nearly uniform noise weights): every method within 15 % of the bound at
     sigma <= 1 px (measured 1.01-1.11; the estimate's spread is larger than the 3 % above, since
     the seven variances of the bound are unequal: about 5 % at 100 trials, 2.5 % at 400);
   - forward scene: ML within 15 % of the bound and at least 10 % better than HYPERLS and the
     8-point algorithm (measured 1.04 against 1.27-1.30) at sigma <= 1 px;
   - shallow forward scene at sigma 0.5 px: ML at least 1.5x better than the 8-point algorithm
     (measured 1.25 against 2.29). */
START_TEST(test_accuracy_table)
{
    static const double sigmas[3] = {0.5, 1.0, 2.0};
    int scene, k, m;
    printf("fundamental E/KCR (n = %d, %d trials; the reference on the first %d): 8POINT HYPERLS "
           "ML refHyperLS+corr\n",
           NPTS, TRIALS, REF_TRIALS);
    for (scene = 0; scene < 3; scene++)
        for (k = 0; k < 3; k++) {
            cell c;
            run_cell(scene, sigmas[k], 500 + 10 * (uint64_t)scene + (uint64_t)k, &c);
            printf("  %-16s sigma %.1f: %.3f %.3f %.3f %.3f\n", SCENE_NAME[scene], sigmas[k],
                   c.E[0], c.E[1], c.E[2], c.E[3]);
            for (m = 0; m < 3; m++)
                ck_assert_msg(c.fail[m] == 0, "%s sigma %g: method %d failed %d times",
                              SCENE_NAME[scene], sigmas[k], m, c.fail[m]);
            ck_assert_msg(fabs(c.E_hyper_ref_trials / c.E[3] - 1) <= 0.03,
                          "HYPERLS %g, reference %g", c.E_hyper_ref_trials, c.E[3]);
            if (scene == SIM_F_CONVERGING && sigmas[k] <= 1)
                for (m = 0; m < 3; m++)
                    ck_assert_msg(c.E[m] <= 1.15, "converging sigma %g method %d: E/KCR %g",
                                  sigmas[k], m, c.E[m]);
            if (scene == SIM_F_FORWARD && sigmas[k] <= 1) {
                ck_assert_msg(c.E[2] <= 1.15, "forward sigma %g: ML E/KCR %g", sigmas[k], c.E[2]);
                ck_assert(c.E[2] <= 0.9 * c.E[1] && c.E[2] <= 0.9 * c.E[0]);
            }
            if (scene == SIM_F_SHALLOW && sigmas[k] == 0.5)
                ck_assert_msg(c.E[2] <= 0.67 * c.E[0], "shallow: ML %g, 8-point %g", c.E[2],
                              c.E[0]);
        }
}
END_TEST

Suite *fundamental_stats_suite(void)
{
    Suite *s = suite_create("fundamental_stats");
    TCase *tc = tcase_create("accuracy");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_accuracy_table);
    suite_add_tcase(s, tc);
    return s;
}
