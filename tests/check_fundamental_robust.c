/* SPDX-License-Identifier: MIT */
/* The robust fundamental matrix on synthetic scenes whose F is known (tests/fscene.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fscene.h"
#include "testutil.h"

/* ---- the robust estimator ---------------------------------------------------------------------- */
static int robust(const scene *s, uint64_t seed, double F[9], unsigned char *mask,
                  tvg_robust_result *res)
{
    tvg_robust_options o;
    tvg_fundamental_options fo;
    tvg_robust_options_init(&o);
    tvg_fundamental_options_init(&fo);
    o.threshold = 1.0;
    o.seed = seed;
    fo.f0 = SCENE_F0;
    tvg_robust_result_init(res);
    return tvg_fundamental_robust(s->p1, s->p2, s->n, &o, &fo, F, mask, res);
}

/* A wrong F, the failure of the peers on real pairs (an epipole tens of pixels wrong): it does
   not explain the true off-plane matches, fewer than half of them within the threshold (as the
   caller sees them, with their noise) or their noise-free RMS distance above twice it. */
static int wrong_epipole(const scene *s, const double F[9], double threshold)
{
    size_t i, within = 0, off = 0;
    for (i = 0; i < s->n; i++)
        if (s->kind[i] == 2) {
            off++;
            within += sampson_px(F, s->p1 + 2 * i, s->p2 + 2 * i) < threshold * threshold;
        }
    return 2 * within < off || true_rms(s, F, 2) > 2 * threshold;
}

static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Dominant planes of 60-90 % of the inliers, 10-50 % outliers: TVG_OK never with a wrong F, on
   most scenes (the rule must not give up on data that decide), and at the accuracy of right_f in
   the median. Measured (this seed): 27 of 36 TVG_OK (36 with the parallax at 4 t and without
   the count test of the rival); the 9 refused are 90 % planes, whose epipole has S = 14-23
   distinct supporters at 16 t against a rival of R = 6-10 made by chance of the outliers (not
   three standard deviations apart); median off-plane RMS 0.108 px, worst 0.351 px. */
START_TEST(test_robust_dominant_plane_right_or_degenerate)
{
    static const double plane[] = {0.6, 0.75, 0.9}, outliers[] = {0.1, 0.3, 0.5};
    static scene s;
    static unsigned char mask[NMAX];
    double rms_all[36], rms_off[36];
    sim_rng r;
    int a, b, t, ok = 0, total = 0, wrong = 0;
    sim_seed(&r, 705);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            for (t = 0; t < 4; t++) {
                const int n_in = 300, n_plane = (int)(plane[a] * n_in);
                const int n_out = (int)(outliers[b] / (1 - outliers[b]) * n_in);
                double F[9];
                tvg_robust_result res;
                int st;
                make_scene(&s, &r, n_plane, n_in - n_plane, n_out);
                st = robust(&s, (uint64_t)t, F, mask, &res);
                total++;
                ck_assert_msg(st == TVG_OK || st == TVG_EDEGENERATE, "status %d", st);
                if (st != TVG_OK)
                    continue;
                rms_all[ok] = true_rms(&s, F, 0);
                rms_off[ok] = true_rms(&s, F, 2);
                ok++;
                if (wrong_epipole(&s, F, 1.0)) {
                    wrong++;
                    printf("WRONG F: plane %.2f outliers %.2f seed %d: rms %.3f off %.3f\n",
                           plane[a], outliers[b], t, true_rms(&s, F, 0), true_rms(&s, F, 2));
                }
            }
    ck_assert_int_eq(wrong, 0);
    ck_assert_msg(ok >= total * 3 / 4, "only %d of %d decided", ok, total);
    qsort(rms_all, (size_t)ok, sizeof *rms_all, compare_doubles);
    qsort(rms_off, (size_t)ok, sizeof *rms_off, compare_doubles);
    printf("robust F, dominant plane: %d of %d TVG_OK, %d wrong; noise-free RMS from F median "
           "%.3f px (worst %.3f), off the plane %.3f px (worst %.3f)\n",
           ok, total, wrong, rms_all[ok / 2], rms_all[ok - 1], rms_off[ok / 2], rms_off[ok - 1]);
    ck_assert(rms_all[ok / 2] <= RIGHT_RMS_ALL && rms_off[ok / 2] <= RIGHT_RMS_OFF);
}
END_TEST

/* Mismatches that agree: a keypoint of image 2 matched by a row of keypoints of image 1 along its
   epipolar line under a wrong F = [e]x H of the dominant plane H (an edge, repeated texture). Two
   such rows (40 or more matches, within the image) satisfy that wrong F exactly, more than the
   30 true off-plane matches; counted in
   distinct points they are 2 (one point in image 2 each), and F must be the true one, or
   refused. */
static void add_row(scene *s, const double Fw[9], const double q[2], int count)
{
    /* the line l = Fw^T (q, 1) of image 1, walked across the image in x */
    const double l[3] = {Fw[0] * q[0] + Fw[3] * q[1] + Fw[6], Fw[1] * q[0] + Fw[4] * q[1] + Fw[7],
                         Fw[2] * q[0] + Fw[5] * q[1] + Fw[8]};
    int k;
    for (k = 0; k < count; k++) {
        const size_t i = s->n;
        const double x = 50 + 900 * (k + 0.5) / count, y = -(l[0] * x + l[2]) / l[1];
        if (!(y > 0 && y < 800))
            continue;
        s->p1[2 * i] = x;
        s->p1[2 * i + 1] = y;
        s->p2[2 * i] = q[0];
        s->p2[2 * i + 1] = q[1];
        s->kind[i] = 0;
        s->n++;
    }
}

START_TEST(test_robust_rows_of_mismatches_count_once)
{
    static scene s;
    static unsigned char mask[NMAX];
    static const double e_wrong[3] = {300, 250, 1}, q[2][2] = {{150, 650}, {850, 600}};
    double g1[2 * NMAX], g2[2 * NMAX], H[9], Fw[9];
    sim_rng r;
    int t, right = 0;
    sim_seed(&r, 709);
    for (t = 0; t < 6; t++) {
        tvg_homography_options ho;
        tvg_robust_result res;
        size_t i, m = 0, before;
        int st;
        double F[9];
        make_scene(&s, &r, 240, 30, 20);
        for (i = 0; i < s.n; i++)
            if (s.kind[i] == 1) {
                memcpy(g1 + 2 * m, s.t1 + 2 * i, 2 * sizeof *g1);
                memcpy(g2 + 2 * m, s.t2 + 2 * i, 2 * sizeof *g2);
                m++;
            }
        tvg_homography_options_init(&ho);
        ck_assert_int_eq(tvg_homography_estimate(g1, g2, m, TVG_HOMOGRAPHY_LS, &ho, H, NULL),
                         TVG_OK);
        /* Fw = [e]x H */
        for (i = 0; i < 3; i++) {
            Fw[i] = e_wrong[1] * H[6 + i] - e_wrong[2] * H[3 + i];
            Fw[3 + i] = e_wrong[2] * H[i] - e_wrong[0] * H[6 + i];
            Fw[6 + i] = e_wrong[0] * H[3 + i] - e_wrong[1] * H[i];
        }
        before = s.n;
        add_row(&s, Fw, q[0], 30);
        add_row(&s, Fw, q[1], 30);
        ck_assert_int_ge((int)(s.n - before), 40);
        st = robust(&s, (uint64_t)t, F, mask, &res);
        ck_assert_msg(st == TVG_OK || st == TVG_EDEGENERATE, "status %d", st);
        if (st != TVG_OK)
            continue;
        ck_assert_msg(!wrong_epipole(&s, F, 1.0), "seed %d: rms %.3f off %.3f", t,
                      true_rms(&s, F, 0), true_rms(&s, F, 2));
        right++;
    }
    printf("robust F, dominant plane and two rows of mismatches: %d of 6 right, the rest "
           "refused\n",
           right);
    ck_assert_int_ge(right, 3);
}
END_TEST

/* A nearly rectified rig (baseline along x, the epipole 2 10^4 px off the image) looking at a
   plane patch in the centre of the image (a chessboard), the off-plane matches spread over the
   whole image at depths 3-30: the layout of the demo's stereo-calibration pairs. A homography
   fitted on the patch errs more and more towards the image edges, where most off-plane matches
   lie, so in the family F = [e]x H the true epipole keeps only part of their support; and F
   fitted to a small patch explains it within the threshold without being compatible with its
   homography. `patch` scales the patch: 0.5 is a sixth of the image wide. */
static void add_rig_point(scene *s, sim_rng *r, int kind, double patch)
{
    for (;;) {
        double X[4];
        if (kind == 1) {
            X[0] = patch * (1.6 * sim_uniform(r) - 0.8);
            X[1] = patch * (1.2 * sim_uniform(r) - 0.6);
            X[2] = 6 + 0.4 * X[0] + 0.3 * X[1];
        } else {
            X[2] = 3 + 27 * sim_uniform(r);
            X[0] = (1.1 * sim_uniform(r) - 0.55) * X[2];
            X[1] = (0.9 * sim_uniform(r) - 0.45) * X[2];
        }
        X[3] = 1;
        if (add_seen(s, r, X, kind, 0.5))
            return;
    }
}

static void make_rig(scene *s, sim_rng *r, int n_plane, int n_off, int n_out, double patch)
{
    static const double C[3] = {-1.0, 0.02, 0.05};
    const int total = n_plane + n_off + n_out;
    int k;
    memset(s, 0, sizeof *s);
    cameras(s, C, 0.004);
    for (k = 0; k < total; k++) {
        const double u = sim_uniform(r) * (double)(total - k);
        if (u < n_plane)
            add_rig_point(s, r, 1, patch), n_plane--;
        else if (u < n_plane + n_off)
            add_rig_point(s, r, 2, patch), n_off--;
        else
            add_outlier(s, r), n_out--;
    }
}

/* Never a wrong F, and right on at least 3/4 of the runs. Measured (these seeds): 40 of 40 right;
   the analysis before the local optimisation of the full F, the 4-point planes and the plane's
   refit by the normalised DLT refused 25. */
START_TEST(test_robust_rectified_rig_dominant_plane)
{
    static const struct {
        int plane, off, out;
        double patch;
    } cfg[2] = {{150, 90, 80, 0.5}, {200, 50, 80, 0.4}};
    static scene s;
    static unsigned char mask[NMAX];
    sim_rng r;
    int c, scn, t, right = 0, total = 0;
    sim_seed(&r, 710);
    for (c = 0; c < 2; c++)
        for (scn = 0; scn < 4; scn++) {
            make_rig(&s, &r, cfg[c].plane, cfg[c].off, cfg[c].out, cfg[c].patch);
            for (t = 0; t < 5; t++) {
                double F[9];
                tvg_robust_result res;
                const int st = robust(&s, (uint64_t)t, F, mask, &res);
                total++;
                ck_assert_msg(st == TVG_OK || st == TVG_EDEGENERATE, "status %d", st);
                if (st != TVG_OK)
                    continue;
                ck_assert_msg(!wrong_epipole(&s, F, 1.0),
                              "%d/%d/%d scene %d seed %d: rms %.3f off %.3f", cfg[c].plane,
                              cfg[c].off, cfg[c].out, scn, t, true_rms(&s, F, 0),
                              true_rms(&s, F, 2));
                right++;
            }
        }
    printf("robust F, nearly rectified rig with a dominant plane patch: %d of %d right, the rest "
           "refused\n",
           right, total);
    ck_assert_msg(right >= total * 3 / 4, "only %d of %d decided", right, total);
}
END_TEST

/* No plane: the inliers are found and F is at the accuracy of the noise. */
START_TEST(test_robust_general_scene)
{
    static scene s;
    static unsigned char mask[NMAX];
    sim_rng r;
    int t;
    sim_seed(&r, 706);
    for (t = 0; t < 5; t++) {
        double F[9];
        tvg_robust_result res;
        size_t i, tp = 0, fp = 0, n_in = 0;
        make_scene(&s, &r, 0, 200, 100);
        ck_assert_int_eq(robust(&s, (uint64_t)t, F, mask, &res), TVG_OK);
        for (i = 0; i < s.n; i++) {
            tp += mask[i] && s.kind[i];
            fp += mask[i] && !s.kind[i];
            n_in += s.kind[i] != 0;
        }
        ck_assert_int_eq((int)res.n_inliers, (int)(tp + fp));
        ck_assert_msg(right_f(&s, F), "rms %g epipole %g", true_rms(&s, F, 0),
                      epipole_angle(&s, F));
        ck_assert_msg(tp >= n_in * 9 / 10, "recall %zu of %zu", tp, n_in);
        ck_assert(res.trials >= 1 && res.trials <= 2000);
    }
}
END_TEST

/* Every inlier on one plane: F is not determined, whatever the outliers. */
START_TEST(test_robust_planar_scene_is_degenerate)
{
    static const int outliers[] = {0, 30, 100, 300};
    static scene s;
    static unsigned char mask[NMAX];
    sim_rng r;
    int k, t;
    sim_seed(&r, 707);
    for (k = 0; k < 4; k++)
        for (t = 0; t < 3; t++) {
            double F[9];
            tvg_robust_result res;
            int st;
            make_scene(&s, &r, 300, 0, outliers[k]);
            st = robust(&s, (uint64_t)t, F, mask, &res);
            ck_assert_msg(st == TVG_EDEGENERATE, "%d outliers, seed %d: status %d", outliers[k], t,
                          st);
        }
}
END_TEST

START_TEST(test_robust_same_seed_same_result)
{
    static scene s;
    static unsigned char m1[NMAX], m2[NMAX];
    double F1[9], F2[9];
    tvg_robust_result r1, r2;
    sim_rng r;
    sim_seed(&r, 708);
    make_scene(&s, &r, 200, 60, 150);
    ck_assert_int_eq(robust(&s, 9, F1, m1, &r1), TVG_OK);
    ck_assert_int_eq(robust(&s, 9, F2, m2, &r2), TVG_OK);
    ck_assert(memcmp(F1, F2, sizeof F1) == 0 && memcmp(m1, m2, s.n) == 0);
    ck_assert(r1.trials == r2.trials && r1.n_inliers == r2.n_inliers);
}
END_TEST

/* ---- bad input: each row one change from a valid call; nothing written on failure ------------ */
#define NB 200
typedef struct fcall {
    const double *p1, *p2;
    size_t n;
    const tvg_robust_options *opt;
    const tvg_fundamental_options *fopt;
    double *F;
    unsigned char *mask;
    tvg_robust_result *res;
    double b1[2 * NB], b2[2 * NB], q[2 * NB], Fb[9];
    unsigned char maskb[NB];
    tvg_robust_options o;
    tvg_fundamental_options fo;
    tvg_robust_result r;
} fcall;

static void fcall_setup(fcall *c)
{
    static scene s;
    sim_rng r;
    int i;
    memset(c, 0, sizeof *c);
    sim_seed(&r, 709);
    make_scene(&s, &r, 0, 150, NB - 150);
    memcpy(c->b1, s.p1, sizeof c->b1);
    memcpy(c->b2, s.p2, sizeof c->b2);
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = NB;
    for (i = 0; i < 9; i++)
        c->Fb[i] = 77;
    memset(c->maskb, 9, sizeof c->maskb);
    c->F = c->Fb;
    c->mask = c->maskb;
    tvg_robust_result_init(&c->r);
    c->r.trials = -7;
    c->res = &c->r;
    tvg_robust_options_init(&c->o);
    c->o.threshold = 1;
    c->opt = &c->o;
    tvg_fundamental_options_init(&c->fo);
}

static void f_valid(fcall *c)
{
    (void)c;
}
static void f_null_p1(fcall *c)
{
    c->p1 = NULL;
}
static void f_null_p2(fcall *c)
{
    c->p2 = NULL;
}
static void f_null_f(fcall *c)
{
    c->F = NULL;
}
static void f_n7(fcall *c)
{
    c->n = 7;
}
static void f_threshold_zero(fcall *c)
{
    c->o.threshold = 0;
}
static void f_threshold_inf(fcall *c)
{
    c->o.threshold = INFINITY;
}
static void f_confidence_one(fcall *c)
{
    c->o.confidence = 1;
}
static void f_max_trials_zero(fcall *c)
{
    c->o.max_trials = 0;
}
static void f_reserved(fcall *c)
{
    c->o.reserved = 3;
}
static void f_opt_size(fcall *c)
{
    c->o.struct_size = 8;
}
static void f_fopt_size(fcall *c)
{
    c->fo.struct_size = 4;
    c->fopt = &c->fo;
}
static void f_fopt_f0_negative(fcall *c)
{
    c->fo.f0 = -1;
    c->fopt = &c->fo;
}
static void f_fopt_max_iter_zero(fcall *c)
{
    c->fo.max_iter = 0;
    c->fopt = &c->fo;
}
static void f_res_size(fcall *c)
{
    c->r.struct_size = 4;
}
static void f_nan_point(fcall *c)
{
    memcpy(c->q, c->b1, sizeof c->q);
    c->q[17] = NAN;
    c->p1 = c->q;
}
static void f_inf_point(fcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[100] = INFINITY;
    c->p2 = c->q;
}
static void f_huge_point(fcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[3] = 1e300;
    c->p2 = c->q;
}
static void f_no_inliers(fcall *c)
{
    sim_rng r;
    int i;
    sim_seed(&r, 710);
    for (i = 0; i < 2 * NB; i++)
        c->q[i] = 900 * sim_uniform(&r);
    c->p2 = c->q;
}
static void f_same_points(fcall *c)
{
    int i;
    for (i = 0; i < NB; i++) {
        c->q[2 * i] = 100;
        c->q[2 * i + 1] = 200;
    }
    c->p1 = c->p2 = c->q;
}
/* image 2 = image 1: every F = [e]x I explains them */
static void f_identical_images(fcall *c)
{
    c->p2 = c->p1;
}

static const struct {
    const char *name;
    void (*mutate)(fcall *);
    int want;
} FBAD[] = {
    {"valid arguments (control)", f_valid, TVG_OK},
    {"NULL p1", f_null_p1, TVG_EINVAL},
    {"NULL p2", f_null_p2, TVG_EINVAL},
    {"NULL F", f_null_f, TVG_EINVAL},
    {"n = 7", f_n7, TVG_EINVAL},
    {"threshold = 0", f_threshold_zero, TVG_EINVAL},
    {"threshold = Inf", f_threshold_inf, TVG_EINVAL},
    {"confidence = 1", f_confidence_one, TVG_EINVAL},
    {"max_trials = 0", f_max_trials_zero, TVG_EINVAL},
    {"reserved = 3", f_reserved, TVG_EINVAL},
    {"robust options struct_size 8", f_opt_size, TVG_ESIZE},
    {"fundamental options struct_size 4", f_fopt_size, TVG_ESIZE},
    {"fundamental options f0 = -1", f_fopt_f0_negative, TVG_EINVAL},
    {"fundamental options max_iter = 0", f_fopt_max_iter_zero, TVG_EINVAL},
    {"result struct_size 4", f_res_size, TVG_ESIZE},
    {"NaN point in image 1", f_nan_point, TVG_EINVAL},
    {"+Inf point in image 2", f_inf_point, TVG_EINVAL},
    {"1e300 point in image 2", f_huge_point, TVG_EINVAL},
    {"no inliers", f_no_inliers, TVG_EDEGENERATE},
    {"all points the same", f_same_points, TVG_EDEGENERATE},
    {"image 2 = image 1 (no motion)", f_identical_images, TVG_EDEGENERATE},
};
#define N_FBAD ((int)(sizeof FBAD / sizeof FBAD[0]))

START_TEST(test_fundamental_robust_bad_input)
{
    static fcall c, before;
    int st;
    fcall_setup(&c);
    FBAD[_i].mutate(&c);
    memcpy(&before, &c, sizeof c);
    st = tvg_fundamental_robust(c.p1, c.p2, c.n, c.opt, c.fopt, c.F, c.mask, c.res);
    ck_assert_msg(st == FBAD[_i].want, "%s: status %d, want %d", FBAD[_i].name, st, FBAD[_i].want);
    if (st != TVG_OK)
        ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s: something written", FBAD[_i].name);
}
END_TEST

Suite *fundamental_robust_suite(void)
{
    Suite *s = suite_create("robust fundamental matrix");
    TCase *tc = tcase_create("robust F");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_robust_dominant_plane_right_or_degenerate);
    tcase_add_test(tc, test_robust_rows_of_mismatches_count_once);
    tcase_add_test(tc, test_robust_rectified_rig_dominant_plane);
    tcase_add_test(tc, test_robust_general_scene);
    tcase_add_test(tc, test_robust_planar_scene_is_degenerate);
    tcase_add_test(tc, test_robust_same_seed_same_result);
    tcase_add_loop_test(tc, test_fundamental_robust_bad_input, 0, N_FBAD);
    suite_add_tcase(s, tc);
    return s;
}
