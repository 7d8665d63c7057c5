/* SPDX-License-Identifier: MIT */
/* Robust homography on synthetic data with a known H and outliers. */
#include <math.h>
#include <stddef.h>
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
            ck_assert_int_eq(tvg_homography_estimate(g1, g2, (size_t)m, TVG_HOMOGRAPHY_FNS, NULL,
                                                     Hf, NULL),
                             TVG_OK);
            tvg_homography_error(Hf, Ht, 600, &err);
            e_fns += err * err;
        }
        prec /= reps;
        rec /= reps;
        printf("robust, %.0f%% outliers: precision %.4f recall %.4f, E / E(FNS on true inliers) "
               "%.3f\n",
               100 * fractions[k], prec, rec, sqrt(e_rob / e_fns));
        ck_assert_msg(prec >= 0.98 && rec >= 0.95, "precision %g recall %g", prec, rec);
        ck_assert_msg(sqrt(e_rob / e_fns) <= 1.2, "E ratio %g", sqrt(e_rob / e_fns));
    }
}
END_TEST

/* ---- the final fit: 1000 matches with Gaussian inlier noise ----------------------------------- */
#define NB 1000

/* NB matches of a random homography of a 1000 x 1000 image, exactly round(out * NB) of them
   outliers (image 2 point uniform, at random places), inliers with sigma px of noise in both
   images; t1 gets the true positions in image 1. */
static void dataset_big(sim_rng *r, double out, double sigma, double *p1, double *p2, double *t1,
                        unsigned char *truth, double H[9])
{
    int i, k;
    H[0] = 1 + 0.3 * (sim_uniform(r) - 0.5);
    H[1] = 0.3 * (sim_uniform(r) - 0.5);
    H[2] = 100 * (sim_uniform(r) - 0.5);
    H[3] = 0.3 * (sim_uniform(r) - 0.5);
    H[4] = 1 + 0.3 * (sim_uniform(r) - 0.5);
    H[5] = 100 * (sim_uniform(r) - 0.5);
    H[6] = 4e-4 * (sim_uniform(r) - 0.5);
    H[7] = 4e-4 * (sim_uniform(r) - 0.5);
    H[8] = 1;
    memset(truth, 1, NB);
    for (k = 0; k < (int)lround(out * NB);) {
        i = (int)(sim_uniform(r) * NB);
        if (truth[i]) {
            truth[i] = 0;
            k++;
        }
    }
    for (i = 0; i < NB; i++) {
        double u, v;
        t1[2 * i] = 1000 * sim_uniform(r);
        t1[2 * i + 1] = 1000 * sim_uniform(r);
        sim_apply(H, t1[2 * i], t1[2 * i + 1], &u, &v);
        p1[2 * i] = t1[2 * i];
        p1[2 * i + 1] = t1[2 * i + 1];
        if (truth[i]) {
            p1[2 * i] += sigma * sim_gauss(r);
            p1[2 * i + 1] += sigma * sim_gauss(r);
            p2[2 * i] = u + sigma * sim_gauss(r);
            p2[2 * i + 1] = v + sigma * sim_gauss(r);
        } else {
            p2[2 * i] = 1000 * sim_uniform(r);
            p2[2 * i + 1] = 1000 * sim_uniform(r);
        }
    }
}

/* Sum over the true inliers of |H x - H_true x|^2 at their true positions x; *m gets their
   count. */
static double transfer_sq(const double H[9], const double Ht[9], const double *t1,
                          const unsigned char *truth, int *m)
{
    double sum = 0;
    int i;
    *m = 0;
    for (i = 0; i < NB; i++)
        if (truth[i]) {
            double u, v, ut, vt;
            sim_apply(H, t1[2 * i], t1[2 * i + 1], &u, &v);
            sim_apply(Ht, t1[2 * i], t1[2 * i + 1], &ut, &vt);
            sum += (u - ut) * (u - ut) + (v - vt) * (v - vt);
            ++*m;
        }
    return sum;
}

static int gather_flagged(const double *p1, const double *p2, const unsigned char *flag, double *g1,
                          double *g2)
{
    int i, m = 0;
    for (i = 0; i < NB; i++)
        if (flag[i]) {
            memcpy(g1 + 2 * m, p1 + 2 * i, 2 * sizeof *g1);
            memcpy(g2 + 2 * m, p2 + 2 * i, 2 * sizeof *g2);
            m++;
        }
    return m;
}

/* The returned H is the FNS fit of exactly the returned inliers (the same minimum as
   tvg_homography_estimate on them with the same f0, to 1e-11), and it is as accurate as FNS fitted to
   the true inliers: RMS over the true inliers of the error at their true positions within 1.10
   of it, recall and precision >= 0.99, at sigma = 0.75 px with the default 3 px threshold and at
   sigma = 1 px with a 4 px threshold. Both make the threshold 4 sigma of the Sampson distance
   (Rayleigh), so that all but exp(-8) = 3e-4 of the true inliers lie within it of the true H: at
   sigma = 1 px and 3 px, 1 - exp(-4.5) = 1.1 % lie outside, no mask of the points within the
   threshold could reach a recall of 0.99, and FNS on the true inliers within 3 px of the true H
   is itself 1.00-1.09x FNS on all of them (make bench).
   Both calls get the same f0 (1000 px): FNS's minimum depends on f0 (its rank-2 weights are not
   scale-invariant; between f0 = 600 and the automatic f0 it moves by up to 1e-7 in eq. 46), and
   with f0 = 0 the robust call takes the automatic f0 of all the matches where
   tvg_homography_estimate on the inliers takes that of the inliers (with f0 = 0 in both they
   differ by up to 1.03e-8). With one f0 they agree to 1.4e-13. */
START_TEST(test_h_is_the_refit_of_its_inliers_and_as_good_as_fns_on_the_true_inliers)
{
    static const double fractions[] = {0.1, 0.3, 0.6};
    static const double sigmas[] = {0.75, 1.0}, thresholds[] = {3.0, 4.0};
    static double p1[2 * NB], p2[2 * NB], t1[2 * NB], g1[2 * NB], g2[2 * NB];
    static unsigned char truth[NB], mask[NB];
    double Ht[9], H[9], Hm[9], Hf[9], err;
    tvg_robust_options o;
    tvg_homography_options ho;
    sim_rng r;
    int c, k, set, seed, i, m;
    sim_seed(&r, 2027);
    tvg_robust_options_init(&o);
    tvg_homography_options_init(&ho);
    ho.f0 = 1000;
    for (c = 0; c < 2; c++)
        for (k = 0; k < 3; k++) {
            double e_rob = 0, e_fns = 0, tp = 0, fp = 0, fn = 0;
            for (set = 0; set < 4; set++) {
                dataset_big(&r, fractions[k], sigmas[c], p1, p2, t1, truth, Ht);
                m = gather_flagged(p1, p2, truth, g1, g2);
                ck_assert_int_eq(tvg_homography_estimate(g1, g2, (size_t)m, TVG_HOMOGRAPHY_FNS,
                                                         NULL, Hf, NULL),
                                 TVG_OK);
                for (seed = 0; seed < 3; seed++) {
                    o.seed = (uint64_t)(10 * set + seed);
                    o.threshold = thresholds[c];
                    ck_assert_int_eq(tvg_homography_robust(p1, p2, NB, &o, &ho, H, mask, NULL),
                                     TVG_OK);
                    for (i = 0; i < NB; i++) {
                        tp += mask[i] && truth[i];
                        fp += mask[i] && !truth[i];
                        fn += !mask[i] && truth[i];
                    }
                    m = gather_flagged(p1, p2, mask, g1, g2);
                    ck_assert_int_eq(tvg_homography_estimate(g1, g2, (size_t)m, TVG_HOMOGRAPHY_FNS,
                                                             &ho, Hm, NULL),
                                     TVG_OK);
                    ck_assert_int_eq(tvg_homography_error(H, Hm, 600, &err), TVG_OK);
                    ck_assert_msg(err < 1e-11, "H is %g from the FNS fit of its inliers", err);
                    e_rob += transfer_sq(H, Ht, t1, truth, &m);
                    e_fns += transfer_sq(Hf, Ht, t1, truth, &m);
                }
            }
            printf("robust, %d matches, %.0f%% outliers, sigma %.2f, threshold %.0f: recall %.4f "
                   "precision %.4f, RMS / RMS(FNS on true inliers) %.3f\n",
                   NB, 100 * fractions[k], sigmas[c], thresholds[c], tp / (tp + fn), tp / (tp + fp),
                   sqrt(e_rob / e_fns));
            ck_assert_msg(tp / (tp + fn) >= 0.99 && tp / (tp + fp) >= 0.99,
                          "recall %g precision %g", tp / (tp + fn), tp / (tp + fp));
            ck_assert_msg(sqrt(e_rob / e_fns) <= 1.10, "RMS ratio %g", sqrt(e_rob / e_fns));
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

/* ---- PROSAC: match qualities ------------------------------------------------------------------ */
/* Qualities of the matches: informative (inliers uniform in [0.5, 1.5), outliers in [0, 1), so
   that the distributions overlap), adversarial (the outliers' above the inliers') or constant. */
enum { Q_INFORMATIVE, Q_ADVERSARIAL, Q_CONSTANT };
static void qualities(sim_rng *r, int kind, const unsigned char *truth, double *q)
{
    int i;
    for (i = 0; i < NB; i++) {
        const double u = sim_uniform(r);
        q[i] = kind == Q_CONSTANT ? 1.0 : u + ((kind == Q_INFORMATIVE) == (truth[i] != 0)) * 0.5;
    }
}

/* One call on a dataset_big set: its status, trials (max_trials when it failed), squared error
   sum over the true inliers (transfer_sq), the FNS fit's on the true inliers, recall, precision. */
typedef struct prun {
    int st, trials;
    double e, e_fns, recall, precision;
} prun;

static prun run_once(const double *p1, const double *p2, const double *t1,
                     const unsigned char *truth, const double Ht[9], const double *q, uint64_t seed)
{
    static double g1[2 * NB], g2[2 * NB];
    static unsigned char mask[NB];
    double H[9], Hf[9];
    tvg_robust_options o;
    tvg_robust_result res;
    prun pr;
    int i, m, tp = 0, fp = 0, fn = 0;
    tvg_robust_options_init(&o);
    o.seed = seed;
    o.quality = q;
    tvg_robust_result_init(&res);
    memset(&pr, 0, sizeof pr);
    pr.st = tvg_homography_robust(p1, p2, NB, &o, NULL, H, mask, &res);
    pr.trials = pr.st == TVG_OK ? res.trials : o.max_trials;
    if (pr.st != TVG_OK)
        return pr;
    for (i = 0; i < NB; i++) {
        tp += mask[i] && truth[i];
        fp += mask[i] && !truth[i];
        fn += !mask[i] && truth[i];
    }
    pr.recall = (double)tp / (tp + fn);
    pr.precision = tp + fp ? (double)tp / (tp + fp) : 0;
    pr.e = transfer_sq(H, Ht, t1, truth, &m);
    m = gather_flagged(p1, p2, truth, g1, g2);
    ck_assert_int_eq(tvg_homography_estimate(g1, g2, (size_t)m, TVG_HOMOGRAPHY_FNS, NULL, Hf, NULL),
                     TVG_OK);
    pr.e_fns = transfer_sq(Hf, Ht, t1, truth, &m);
    return pr;
}

/* With informative qualities, 1000 matches and 70-90 % outliers, PROSAC needs at least 20 times
   fewer trials than uniform sampling (which, at 90 %, would need some 70000 and fails within
   its 2000), and its H is as accurate: RMS over the true inliers within 1.10 of FNS on the true
   inliers, and within 1 % of the uniform search's where that succeeded. */
START_TEST(test_prosac_informative_qualities_need_far_fewer_trials)
{
    static const double fractions[] = {0.7, 0.8, 0.9};
    static double p1[2 * NB], p2[2 * NB], t1[2 * NB], q[NB];
    static unsigned char truth[NB];
    double Ht[9];
    sim_rng r;
    int k, t;
    sim_seed(&r, 2027);
    for (k = 0; k < 3; k++) {
        double e_p = 0, e_f = 0, e_pc = 0, e_uc = 0;
        long tr_p = 0, tr_u = 0;
        int ok_u = 0;
        const int reps = 5;
        for (t = 0; t < reps; t++) {
            prun pp, pu;
            dataset_big(&r, fractions[k], 0.75, p1, p2, t1, truth, Ht);
            qualities(&r, Q_INFORMATIVE, truth, q);
            pp = run_once(p1, p2, t1, truth, Ht, q, (uint64_t)t);
            pu = run_once(p1, p2, t1, truth, Ht, NULL, (uint64_t)t);
            ck_assert_int_eq(pp.st, TVG_OK);
            ck_assert_msg(pp.recall >= 0.99 && pp.precision >= 0.99, "recall %g precision %g",
                          pp.recall, pp.precision);
            e_p += pp.e;
            e_f += pp.e_fns;
            tr_p += pp.trials;
            tr_u += pu.trials;
            if (pu.st == TVG_OK && pu.recall >= 0.99 && pu.precision >= 0.99) {
                ok_u++;
                e_pc += pp.e;
                e_uc += pu.e;
            }
        }
        printf("prosac, %.0f%% outliers, informative: trials %ld (uniform %ld, right %d of %d), "
               "RMS / FNS on the true inliers %.4f, / uniform's %.4f\n",
               100 * fractions[k], tr_p, tr_u, ok_u, reps, sqrt(e_p / e_f),
               ok_u ? sqrt(e_pc / e_uc) : 0.0);
        ck_assert_msg(20 * tr_p <= tr_u, "trials %ld against %ld", tr_p, tr_u);
        ck_assert_msg(sqrt(e_p / e_f) <= 1.10, "RMS ratio %g", sqrt(e_p / e_f));
        ck_assert_msg(!ok_u || sqrt(e_pc / e_uc) <= 1.01, "against uniform %g", sqrt(e_pc / e_uc));
    }
}
END_TEST

/* With adversarial qualities (every outlier ranked above every inlier) or constant ones the
   sampling becomes uniform over all matches by max_trials, and the result is still right. */
START_TEST(test_prosac_adversarial_or_constant_qualities_still_right)
{
    static const struct {
        double out;
        int kind;
    } cases[] = {{0.5, Q_ADVERSARIAL}, {0.7, Q_ADVERSARIAL}, {0.7, Q_CONSTANT}};
    static double p1[2 * NB], p2[2 * NB], t1[2 * NB], q[NB];
    static unsigned char truth[NB];
    double Ht[9];
    sim_rng r;
    int k, t;
    sim_seed(&r, 2028);
    for (k = 0; k < 3; k++) {
        double e_p = 0, e_f = 0;
        long tr = 0;
        const int reps = 5;
        for (t = 0; t < reps; t++) {
            prun pp;
            dataset_big(&r, cases[k].out, 0.75, p1, p2, t1, truth, Ht);
            qualities(&r, cases[k].kind == Q_ADVERSARIAL ? Q_ADVERSARIAL : Q_CONSTANT, truth, q);
            pp = run_once(p1, p2, t1, truth, Ht, q, (uint64_t)(10 + t));
            ck_assert_int_eq(pp.st, TVG_OK);
            ck_assert_msg(pp.recall >= 0.99 && pp.precision >= 0.99, "recall %g precision %g",
                          pp.recall, pp.precision);
            e_p += pp.e;
            e_f += pp.e_fns;
            tr += pp.trials;
        }
        printf("prosac, %.0f%% outliers, %s qualities: trials %ld, RMS / FNS on the true inliers "
               "%.4f\n",
               100 * cases[k].out, cases[k].kind == Q_ADVERSARIAL ? "adversarial" : "constant", tr,
               sqrt(e_p / e_f));
        ck_assert_msg(sqrt(e_p / e_f) <= 1.10, "RMS ratio %g", sqrt(e_p / e_f));
    }
}
END_TEST

/* The same seed, data and qualities give the same result; so do qualities with ties (constant),
   ranked by index. */
START_TEST(test_prosac_same_seed_same_result)
{
    static double p1[2 * NB], p2[2 * NB], t1[2 * NB], q[NB];
    static unsigned char truth[NB], m1[NB], m2[NB];
    double Ht[9], H1[9], H2[9];
    tvg_robust_options o;
    tvg_robust_result r1, r2;
    sim_rng r;
    int kind;
    sim_seed(&r, 2029);
    dataset_big(&r, 0.8, 0.75, p1, p2, t1, truth, Ht);
    for (kind = Q_INFORMATIVE; kind <= Q_CONSTANT; kind += Q_CONSTANT - Q_INFORMATIVE) {
        qualities(&r, kind, truth, q);
        tvg_robust_options_init(&o);
        o.seed = 99;
        o.quality = q;
        tvg_robust_result_init(&r1);
        tvg_robust_result_init(&r2);
        ck_assert_int_eq(tvg_homography_robust(p1, p2, NB, &o, NULL, H1, m1, &r1),
                         tvg_homography_robust(p1, p2, NB, &o, NULL, H2, m2, &r2));
        ck_assert(memcmp(H1, H2, sizeof H1) == 0 && memcmp(m1, m2, sizeof m1) == 0);
        ck_assert(r1.trials == r2.trials && r1.n_inliers == r2.n_inliers);
    }
}
END_TEST

/* ---- bad input: a table of cases, each its status and nothing written ------------------------ */
/* Each case starts from valid arguments (a dataset with 30% outliers, default options, H, mask
   and result to write), changes one thing and names it; row 0 is the unchanged control, which
   must succeed, so that each other row fails by its change alone. A failing call must leave the
   whole call record (every buffer an argument can point at) byte-identical. */
typedef struct rcall {
    const double *p1, *p2;
    size_t n;
    const tvg_robust_options *opt;
    const tvg_homography_options *hopt;
    double *H;
    unsigned char *mask;
    tvg_robust_result *res;
    /* the valid data, and storage a case may point the arguments at */
    double b1[2 * NR], b2[2 * NR], Ht[9], q[2 * NR], Hb[9], quality[NR];
    unsigned char truth[NR], maskb[NR];
    tvg_robust_options o;
    tvg_homography_options ho;
    tvg_robust_result r;
} rcall;

static void rcall_setup(rcall *c)
{
    sim_rng r;
    int i;
    memset(c, 0, sizeof *c);
    sim_seed(&r, 6);
    dataset(&r, 0.3, c->b1, c->b2, c->truth, c->Ht);
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = NR;
    for (i = 0; i < 9; i++)
        c->Hb[i] = 77;
    memset(c->maskb, 9, sizeof c->maskb);
    c->H = c->Hb;
    c->mask = c->maskb;
    tvg_robust_result_init(&c->r);
    c->r.trials = -7;
    c->res = &c->r;
    tvg_robust_options_init(&c->o);
    tvg_homography_options_init(&c->ho);
}

static void r_valid(rcall *c)
{
    (void)c;
}
static void r_null_p1(rcall *c)
{
    c->p1 = NULL;
}
static void r_null_p2(rcall *c)
{
    c->p2 = NULL;
}
static void r_null_h(rcall *c)
{
    c->H = NULL;
}
static void r_n3(rcall *c)
{
    c->n = 3;
}
static void r_max_trials_zero(rcall *c)
{
    c->o.max_trials = 0;
    c->opt = &c->o;
}
static void r_threshold_zero(rcall *c)
{
    c->o.threshold = 0;
    c->opt = &c->o;
}
static void r_threshold_nan(rcall *c)
{
    c->o.threshold = NAN;
    c->opt = &c->o;
}
static void r_confidence_one(rcall *c)
{
    c->o.confidence = 1;
    c->opt = &c->o;
}
static void r_confidence_zero(rcall *c)
{
    c->o.confidence = 0;
    c->opt = &c->o;
}
static void r_refine_unknown(rcall *c)
{
    c->o.refine_method = TVG_HOMOGRAPHY_ONESTEP + 4;
    c->opt = &c->o;
}
static void r_refine_negative(rcall *c)
{
    c->o.refine_method = TVG_HOMOGRAPHY_LS - 1;
    c->opt = &c->o;
}
static void r_reserved(rcall *c)
{
    c->o.reserved = 1;
    c->opt = &c->o;
}
static void r_opt_size(rcall *c)
{
    c->o.struct_size = 8;
    c->opt = &c->o;
}
static void r_nan_quality(rcall *c)
{
    c->quality[NR / 2] = NAN;
    c->o.quality = c->quality;
    c->opt = &c->o;
}
static void r_inf_quality(rcall *c)
{
    c->quality[NR - 1] = -INFINITY;
    c->o.quality = c->quality;
    c->opt = &c->o;
}
/* A caller built against 0.1 passes that struct's size: quality, beyond it, is not read (a
   pointer that would crash if it were). */
static void r_opt_size_0_1(rcall *c)
{
    c->o.struct_size = (uint32_t)offsetof(tvg_robust_options, quality);
    c->o.quality = (const double *)(uintptr_t)8;
    c->opt = &c->o;
}
static void r_opt_size_below_0_1(rcall *c)
{
    c->o.struct_size = (uint32_t)offsetof(tvg_robust_options, quality) - 1;
    c->opt = &c->o;
}
static void r_hopt_f0_negative(rcall *c)
{
    c->ho.f0 = -1;
    c->hopt = &c->ho;
}
static void r_res_size(rcall *c)
{
    c->r.struct_size = 4;
}
static void r_nan_point(rcall *c)
{
    memcpy(c->q, c->b1, sizeof c->q);
    c->q[11] = NAN;
    c->p1 = c->q;
}
static void r_inf_point(rcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[40] = -INFINITY;
    c->p2 = c->q;
}
/* no inliers: image 2 unrelated random points */
static void r_no_inliers(rcall *c)
{
    sim_rng r;
    int i;
    sim_seed(&r, 7);
    for (i = 0; i < 2 * NR; i++)
        c->q[i] = 800 * sim_uniform(&r);
    c->p2 = c->q;
}
/* all degenerate: every point on one line, in both images */
static void r_collinear(rcall *c)
{
    int i;
    for (i = 0; i < NR; i++) {
        c->q[2 * i] = 3.0 * i;
        c->q[2 * i + 1] = 1.0 * i + 5;
    }
    c->p1 = c->p2 = c->q;
}

static const struct {
    const char *name;
    void (*mutate)(rcall *);
    int want;
} RBAD[] = {
    {"valid arguments (control)", r_valid, TVG_OK},
    {"NULL p1", r_null_p1, TVG_EINVAL},
    {"NULL p2", r_null_p2, TVG_EINVAL},
    {"NULL H", r_null_h, TVG_EINVAL},
    {"n = 3", r_n3, TVG_EINVAL},
    {"max_trials = 0", r_max_trials_zero, TVG_EINVAL},
    {"threshold = 0", r_threshold_zero, TVG_EINVAL},
    {"threshold = NaN", r_threshold_nan, TVG_EINVAL},
    {"confidence = 1", r_confidence_one, TVG_EINVAL},
    {"confidence = 0", r_confidence_zero, TVG_EINVAL},
    {"refine_method = ONESTEP + 4", r_refine_unknown, TVG_EINVAL},
    {"refine_method = LS - 1", r_refine_negative, TVG_EINVAL},
    {"reserved = 1", r_reserved, TVG_EINVAL},
    {"options struct_size 8", r_opt_size, TVG_ESIZE},
    {"NaN quality", r_nan_quality, TVG_EINVAL},
    {"-Inf quality", r_inf_quality, TVG_EINVAL},
    {"options of 0.1's size: quality not read", r_opt_size_0_1, TVG_OK},
    {"options struct_size one below 0.1's", r_opt_size_below_0_1, TVG_ESIZE},
    {"homography options f0 = -1", r_hopt_f0_negative, TVG_EINVAL},
    {"result struct_size 4", r_res_size, TVG_ESIZE},
    {"NaN point in image 1", r_nan_point, TVG_EINVAL},
    {"-Inf point in image 2", r_inf_point, TVG_EINVAL},
    {"no inliers", r_no_inliers, TVG_EDEGENERATE},
    {"all points on one line", r_collinear, TVG_EDEGENERATE},
};
#define N_RBAD ((int)(sizeof RBAD / sizeof RBAD[0]))

START_TEST(test_robust_bad_input)
{
    static rcall c, before;
    int st;
    rcall_setup(&c);
    RBAD[_i].mutate(&c);
    memcpy(&before, &c, sizeof c);
    st = tvg_homography_robust(c.p1, c.p2, c.n, c.opt, c.hopt, c.H, c.mask, c.res);
    ck_assert_msg(st == RBAD[_i].want, "%s: status %d, want %d", RBAD[_i].name, st, RBAD[_i].want);
    if (st != TVG_OK)
        ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s: something written", RBAD[_i].name);
}
END_TEST

Suite *robust_suite(void)
{
    Suite *s = suite_create("robust homography");
    TCase *tc = tcase_create("robust");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_outliers_found_and_h_as_good_as_fns_on_the_true_inliers);
    tcase_add_test(tc, test_h_is_the_refit_of_its_inliers_and_as_good_as_fns_on_the_true_inliers);
    tcase_add_test(tc, test_same_seed_same_result);
    tcase_add_test(tc, test_prosac_informative_qualities_need_far_fewer_trials);
    tcase_add_test(tc, test_prosac_adversarial_or_constant_qualities_still_right);
    tcase_add_test(tc, test_prosac_same_seed_same_result);
    tcase_add_loop_test(tc, test_robust_bad_input, 0, N_RBAD);
    suite_add_tcase(s, tc);
    return s;
}
