/* SPDX-License-Identifier: MIT */
/* Robust homography on synthetic data with a known H and outliers. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define NR 300

/* NR correspondences of a random homography, inliers with sigma = 0.5 px, a fraction `out` of
   them replaced by random points of image 2. */
static void dataset(sim_rng *r, double out, double *p1, double *p2, unsigned char *truth,
                    double H[9])
{
    int i;
    H[0] = 1 + 0.3 * (sim_uniform(r) - 0.5);
    H[1] = 0.3 * (sim_uniform(r) - 0.5);
    H[2] = 100 * (sim_uniform(r) - 0.5);
    H[3] = 0.3 * (sim_uniform(r) - 0.5);
    H[4] = 1 + 0.3 * (sim_uniform(r) - 0.5);
    H[5] = 100 * (sim_uniform(r) - 0.5);
    H[6] = 6e-4 * (sim_uniform(r) - 0.5);
    H[7] = 6e-4 * (sim_uniform(r) - 0.5);
    H[8] = 1;
    for (i = 0; i < NR; i++) {
        double u, v;
        p1[2 * i] = 800 * sim_uniform(r);
        p1[2 * i + 1] = 800 * sim_uniform(r);
        sim_apply(H, p1[2 * i], p1[2 * i + 1], &u, &v);
        truth[i] = sim_uniform(r) >= out;
        if (truth[i]) {
            p2[2 * i] = u + 0.5 * sim_gauss(r);
            p2[2 * i + 1] = v + 0.5 * sim_gauss(r);
            p1[2 * i] += 0.5 * sim_gauss(r);
            p1[2 * i + 1] += 0.5 * sim_gauss(r);
        } else {
            p2[2 * i] = 800 * sim_uniform(r);
            p2[2 * i + 1] = 800 * sim_uniform(r);
        }
    }
}

START_TEST(test_outliers_found_and_h_as_good_as_fns_on_the_true_inliers)
{
    static const double fractions[] = {0.1, 0.3, 0.5, 0.7};
    double p1[2 * NR], p2[2 * NR], g1[2 * NR], g2[2 * NR], Ht[9], H[9], Hf[9], err;
    unsigned char truth[NR], mask[NR];
    tvg_robust_options o;
    tvg_robust_result res;
    sim_rng r;
    int k, t, i;
    sim_seed(&r, 2026);
    tvg_robust_options_init(&o);
    for (k = 0; k < 4; k++) {
        double e_rob = 0, e_fns = 0, prec = 0, rec = 0;
        const int reps = 20;
        for (t = 0; t < reps; t++) {
            int tp = 0, fp = 0, fn = 0, m = 0;
            dataset(&r, fractions[k], p1, p2, truth, Ht);
            o.seed = (uint64_t)(100 * k + t);
            tvg_robust_result_init(&res);
            ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H, mask, &res), TVG_OK);
            for (i = 0; i < NR; i++) {
                tp += mask[i] && truth[i];
                fp += mask[i] && !truth[i];
                fn += !mask[i] && truth[i];
                if (truth[i]) {
                    memcpy(g1 + 2 * m, p1 + 2 * i, 2 * sizeof *g1);
                    memcpy(g2 + 2 * m, p2 + 2 * i, 2 * sizeof *g2);
                    m++;
                }
            }
            ck_assert_int_eq((int)res.n_inliers, tp + fp);
            prec += (double)tp / (tp + fp);
            rec += (double)tp / (tp + fn);
            tvg_homography_error(H, Ht, 600, &err);
            e_rob += err * err;
            ck_assert_int_eq(tvg_homography_estimate(g1, g2, (size_t)m, TVG_HOMOGRAPHY_FNS, NULL, Hf,
                                                     NULL), TVG_OK);
            tvg_homography_error(Hf, Ht, 600, &err);
            e_fns += err * err;
        }
        prec /= reps;
        rec /= reps;
        printf("robust, %.0f%% outliers: precision %.4f recall %.4f, E / E(FNS on true inliers) "
               "%.3f\n", 100 * fractions[k], prec, rec, sqrt(e_rob / e_fns));
        ck_assert_msg(prec >= 0.98 && rec >= 0.95, "precision %g recall %g", prec, rec);
        ck_assert_msg(sqrt(e_rob / e_fns) <= 1.2, "E ratio %g", sqrt(e_rob / e_fns));
    }
}
END_TEST

START_TEST(test_same_seed_same_result)
{
    double p1[2 * NR], p2[2 * NR], Ht[9], H1[9], H2[9];
    unsigned char truth[NR], m1[NR], m2[NR];
    tvg_robust_options o;
    tvg_robust_result r1, r2;
    sim_rng r;
    sim_seed(&r, 5);
    dataset(&r, 0.5, p1, p2, truth, Ht);
    tvg_robust_options_init(&o);
    o.seed = 42;
    tvg_robust_result_init(&r1);
    tvg_robust_result_init(&r2);
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H1, m1, &r1), TVG_OK);
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H2, m2, &r2), TVG_OK);
    ck_assert(memcmp(H1, H2, sizeof H1) == 0 && memcmp(m1, m2, sizeof m1) == 0);
    ck_assert(r1.trials == r2.trials && r1.n_inliers == r2.n_inliers);
    ck_assert(r1.trials >= 1 && r1.trials < 2000); /* adapted to the confidence */
}
END_TEST

START_TEST(test_robust_bad_input)
{
    double p1[2 * NR], p2[2 * NR], Ht[9], H[9], q[2 * NR];
    unsigned char truth[NR], mask[NR];
    tvg_robust_options o;
    tvg_robust_result res;
    sim_rng r;
    int i;
    sim_seed(&r, 6);
    dataset(&r, 0.3, p1, p2, truth, Ht);
    for (i = 0; i < 9; i++)
        H[i] = 77;
    memset(mask, 9, sizeof mask);
    ck_assert_int_eq(tvg_homography_robust(NULL, p2, NR, NULL, NULL, H, mask, NULL), TVG_EINVAL);
    ck_assert_int_eq(tvg_homography_robust(p1, p2, 3, NULL, NULL, H, mask, NULL), TVG_EINVAL);
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, NULL, NULL, NULL, mask, NULL), TVG_EINVAL);
    tvg_robust_options_init(&o);
    o.threshold = 0;
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H, mask, NULL), TVG_EINVAL);
    tvg_robust_options_init(&o);
    o.confidence = 1;
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H, mask, NULL), TVG_EINVAL);
    tvg_robust_options_init(&o);
    o.refine_method = TVG_HOMOGRAPHY_ONESTEP + 4;
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H, mask, NULL), TVG_EINVAL);
    tvg_robust_options_init(&o);
    o.struct_size = 8;
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, &o, NULL, H, mask, NULL), TVG_ESIZE);
    tvg_robust_result_init(&res);
    res.struct_size = 4;
    ck_assert_int_eq(tvg_homography_robust(p1, p2, NR, NULL, NULL, H, mask, &res), TVG_ESIZE);
    memcpy(q, p1, sizeof q);
    q[11] = NAN;
    ck_assert_int_eq(tvg_homography_robust(q, p2, NR, NULL, NULL, H, mask, NULL), TVG_EINVAL);
    /* no inliers: unrelated random points */
    for (i = 0; i < 2 * NR; i++)
        q[i] = 800 * sim_uniform(&r);
    ck_assert_int_eq(tvg_homography_robust(p1, q, NR, NULL, NULL, H, mask, NULL), TVG_EDEGENERATE);
    /* all degenerate: every point on one line */
    for (i = 0; i < NR; i++) {
        q[2 * i] = 3.0 * i;
        q[2 * i + 1] = 1.0 * i + 5;
    }
    ck_assert_int_eq(tvg_homography_robust(q, q, NR, NULL, NULL, H, mask, NULL), TVG_EDEGENERATE);
    for (i = 0; i < 9; i++)
        ck_assert(H[i] == 77);
    for (i = 0; i < NR; i++)
        ck_assert(mask[i] == 9);
}
END_TEST

Suite *robust_suite(void)
{
    Suite *s = suite_create("robust homography");
    TCase *tc = tcase_create("robust");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_outliers_found_and_h_as_good_as_fns_on_the_true_inliers);
    tcase_add_test(tc, test_same_seed_same_result);
    tcase_add_test(tc, test_robust_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
