/* SPDX-License-Identifier: MIT */
/* The automatic f0 (options f0 = 0, the default; rule in tvg.h, measurements in src/scale.c):
   HyperLS with the default options against a scan of fixed f0 on the same noisy data (paired
   trials, fixed seeds), on the paper's configuration A (600 px images) and on a 6000x4000 camera;
   the scale equivariance that the rule gives; the correction's independence of f0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define MAXP 400

/* A plane seen by two 6000x4000 cameras (focal length 5000 px, principal point at the centre,
   pixel origin at the top-left corner): camera 1 at the origin looking along +Z, the plane
   Z = 10 + 0.2 X, camera 2 at (2, 0.3, 0.5) turned 10 degrees about Y. n points drawn uniformly
   over image 1 and kept when they fall inside image 2. Ht: the true pixel homography, from the
   plane and the cameras (H = K2 R (I - C n^T / d) K1^-1 for the plane n^T X = d). */
#define CAM_W 6000.0
#define CAM_H 4000.0
#define CAM_F 5000.0

static void cam_apply(const double P[12], const double X[3], double x[2])
{
    const double w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11];
    x[0] = (P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3]) / w;
    x[1] = (P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7]) / w;
}

static size_t camera_scene(sim_rng *r, size_t n, double *p1, double *p2, double Ht[9])
{
    const double a = -10.0 * 3.141592653589793 / 180.0, C[3] = {2, 0.3, 0.5};
    const double R[9] = {cos(a), 0, -sin(a), 0, 1, 0, sin(a), 0, cos(a)};
    const double K[9] = {CAM_F, 0, CAM_W / 2, 0, CAM_F, CAM_H / 2, 0, 0, 1};
    /* plane n^T X = d with n = (-0.2, 0, 1), d = 10: H = K R (I - C n^T / d) K^-1 */
    const double nv[3] = {-0.2, 0, 1}, d = 10;
    const double Ki[9] = {1 / CAM_F, 0, -CAM_W / 2 / CAM_F, 0, 1 / CAM_F, -CAM_H / 2 / CAM_F, 0,
                          0,         1};
    double P2[12], A[9], B[9], KR[9];
    size_t k = 0;
    int i, j, l;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            KR[3 * i + j] = 0;
            for (l = 0; l < 3; l++)
                KR[3 * i + j] += K[3 * i + l] * R[3 * l + j];
        }
    for (i = 0; i < 3; i++) {
        double m = 0;
        for (j = 0; j < 3; j++) {
            P2[4 * i + j] = KR[3 * i + j];
            m += KR[3 * i + j] * C[j];
            A[3 * i + j] = (i == j) - C[i] * nv[j] / d;
        }
        P2[4 * i + 3] = -m;
    }
    for (i = 0; i < 9; i++) {
        B[i] = 0;
        for (l = 0; l < 3; l++)
            B[i] += KR[3 * (i / 3) + l] * A[3 * l + i % 3];
    }
    for (i = 0; i < 9; i++) {
        Ht[i] = 0;
        for (l = 0; l < 3; l++)
            Ht[i] += B[3 * (i / 3) + l] * Ki[3 * l + i % 3];
    }
    while (k < n) {
        const double u = CAM_W * sim_uniform(r), v = CAM_H * sim_uniform(r);
        const double dx = (u - CAM_W / 2) / CAM_F, dy = (v - CAM_H / 2) / CAM_F;
        const double Z = d / (1 - 0.2 * dx), X[3] = {dx * Z, dy * Z, Z};
        double x[2];
        cam_apply(P2, X, x);
        if (x[0] < 0 || x[0] > CAM_W || x[1] < 0 || x[1] > CAM_H)
            continue;
        p1[2 * k] = u;
        p1[2 * k + 1] = v;
        p2[2 * k] = x[0];
        p2[2 * k + 1] = x[1];
        k++;
    }
    return k;
}

/* The fixed f0 scanned: 150 px to 24000 px, geometric steps of about 1.4. */
static const double SCAN[] = {150,  212,  300,  424,  600,  849,   1200,  1697, 2400,
                              3394, 4800, 6000, 6788, 9600, 13576, 19200, 24000};
#define NSCAN (sizeof SCAN / sizeof SCAN[0])

/* E (eq. 46, measured at f0 = fref) of HyperLS at the options' f0 = f0 (0: automatic), over
   `trials` noisy copies drawn from `seed`: the same noise for every f0. */
static double hyperls_E(const double *p1, const double *p2, size_t n, const double Ht[9],
                        double sigma, int trials, uint64_t seed, double f0, double fref)
{
    double q1[2 * MAXP], q2[2 * MAXP], H[9], err, sum = 0;
    tvg_homography_options o;
    sim_rng r;
    int t;
    tvg_homography_options_init(&o);
    o.f0 = f0;
    sim_seed(&r, seed);
    for (t = 0; t < trials; t++) {
        sim_noise(&r, p1, q1, n, sigma);
        sim_noise(&r, p2, q2, n, sigma);
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, n, TVG_HOMOGRAPHY_HYPERLS, &o, H, NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_homography_error(H, Ht, fref, &err), TVG_OK);
        sum += err * err;
    }
    return sqrt(sum / trials);
}

/* E at the default options within 2 % of the best E of the scan, and within 2 % of E at f0 =
   f_image (the image's size). The comparisons are paired (the same noise for every f0), so that
   the Monte-Carlo spread of E (about 3 % at 500 trials) cancels to first order. */
static void expect_near_best(const char *what, const double *p1, const double *p2, size_t n,
                             const double Ht[9], int trials, double f_image)
{
    const double e_auto = hyperls_E(p1, p2, n, Ht, 1.0, trials, 99, 0, f_image);
    const double e_image = hyperls_E(p1, p2, n, Ht, 1.0, trials, 99, f_image, f_image);
    double best = INFINITY, f_best = 0, e600 = 0;
    size_t k;
    for (k = 0; k < NSCAN; k++) {
        const double e = hyperls_E(p1, p2, n, Ht, 1.0, trials, 99, SCAN[k], f_image);
        if (SCAN[k] == 600)
            e600 = e;
        if (e < best) {
            best = e;
            f_best = SCAN[k];
        }
    }
    printf("%s, sigma 1, %d trials: HyperLS E (at f0 = %g) with the default f0 %.4e, with f0 = "
           "%g %.4e (x%.3f), best of the scan %.4e at f0 = %g (x%.3f); f0 = 600 (0.1's default) "
           "x%.3f\n",
           what, trials, f_image, e_auto, f_image, e_image, e_auto / e_image, best, f_best,
           e_auto / best, e600 / best);
    ck_assert_msg(e_auto <= 1.02 * best, "%s: default %g, best %g at f0 = %g", what, e_auto, best,
                  f_best);
    ck_assert_msg(e_auto <= 1.02 * e_image, "%s: default %g, f0 = %g: %g", what, e_auto, f_image,
                  e_image);
}

START_TEST(test_auto_f0_config_a)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], Ht[9];
    sim_config_A(p1, p2, Ht);
    expect_near_best("config A (600 px)", p1, p2, SIM_N, Ht, 500, SIM_F0);
}
END_TEST

/* The scene: 200 points, 1 px noise, 150 trials, on a 6000x4000 camera. With the old
   default f0 = 600 HyperLS was 1.6-1.8 times less accurate here (src/scale.c). */
START_TEST(test_auto_f0_6000x4000)
{
    double p1[2 * MAXP], p2[2 * MAXP], Ht[9];
    sim_rng r;
    sim_seed(&r, 1);
    camera_scene(&r, 200, p1, p2, Ht);
    expect_near_best("6000x4000 camera", p1, p2, 200, Ht, 150, CAM_W);
}
END_TEST

/* The rule scales with the coordinates: points scaled by 4 (exact in binary) give the scaled H
   exactly, for every method; with f0 fixed they would not (HyperLS depends on x / f0). */
START_TEST(test_auto_f0_scale_equivariant)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], s1[2 * SIM_N], s2[2 * SIM_N],
        Ht[9], H[9], Hs[9], Hb[9], c[9], cs[9];
    sim_rng r;
    int i, m;
    sim_config_A(p1, p2, Ht);
    sim_seed(&r, 5);
    sim_noise(&r, p1, q1, SIM_N, 1.0);
    sim_noise(&r, p2, q2, SIM_N, 1.0);
    for (i = 0; i < 2 * SIM_N; i++) {
        s1[i] = 4 * q1[i];
        s2[i] = 4 * q2[i];
    }
    for (m = TVG_HOMOGRAPHY_LS; m <= TVG_HOMOGRAPHY_ONESTEP; m++) {
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, m, NULL, H, NULL), TVG_OK);
        ck_assert_int_eq(tvg_homography_estimate(s1, s2, SIM_N, m, NULL, Hs, NULL), TVG_OK);
        /* Hs = S H S^-1, S = diag(4, 4, 1) */
        for (i = 0; i < 9; i++)
            Hb[i] = H[i] * (i / 3 < 2 ? 4.0 : 1.0) / (i % 3 < 2 ? 4.0 : 1.0);
        canon_h(Hb, c);
        canon_h(Hs, cs);
        ck_assert_msg(max_abs_diff(c, cs, 9) <= 1e-13, "method %d: %g", m, max_abs_diff(c, cs, 9));
    }
}
END_TEST

/* The correction minimises the reprojection error in pixels, which does not depend on f0: the
   default and f0 = 600 reach the same points (to the iteration's tolerance, 1e-9 px). */
START_TEST(test_auto_f0_correction)
{
    sim_stereo s;
    double F[9], q1[2 * SIM_N], q2[2 * SIM_N], a1[2 * SIM_N], a2[2 * SIM_N], b1[2 * SIM_N],
        b2[2 * SIM_N];
    tvg_correct_options o;
    sim_rng r;
    int w;
    tvg_correct_options_init(&o);
    o.f0 = SIM_STEREO_F0;
    for (w = SIM_LATERAL; w <= SIM_FORWARD; w++) {
        sim_stereo_config(w, &s);
        ck_assert_int_eq(tvg_fundamental_from_cameras(s.P1, s.P2, F), TVG_OK);
        sim_seed(&r, 17);
        sim_noise(&r, s.p1, q1, SIM_N, 1.0);
        sim_noise(&r, s.p2, q2, SIM_N, 1.0);
        ck_assert_int_eq(tvg_correct_matches(F, q1, q2, SIM_N, TVG_CORRECT_OPTIMAL, NULL, a1, a2,
                                             NULL, NULL, NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_correct_matches(F, q1, q2, SIM_N, TVG_CORRECT_OPTIMAL, &o, b1, b2,
                                             NULL, NULL, NULL),
                         TVG_OK);
        ck_assert_msg(max_abs_diff(a1, b1, 2 * SIM_N) < 1e-8 &&
                          max_abs_diff(a2, b2, 2 * SIM_N) < 1e-8,
                      "motion %d: %g %g", w, max_abs_diff(a1, b1, 2 * SIM_N),
                      max_abs_diff(a2, b2, 2 * SIM_N));
    }
}
END_TEST

Suite *f0_suite(void)
{
    Suite *s = suite_create("automatic f0");
    TCase *tc = tcase_create("f0");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_auto_f0_config_a);
    tcase_add_test(tc, test_auto_f0_6000x4000);
    tcase_add_test(tc, test_auto_f0_scale_equivariant);
    tcase_add_test(tc, test_auto_f0_correction);
    suite_add_tcase(s, tc);
    return s;
}
