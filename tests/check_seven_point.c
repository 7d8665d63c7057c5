/* SPDX-License-Identifier: MIT */
/* The 7-point solver and the dominant-plane analysis of the robust fundamental matrix. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "degensac.h"
#include "fscene.h"
#include "seven_point.h"
#include "testutil.h"

/* ---- the cubic and the 7-point solver ------------------------------------------------------- */
START_TEST(test_cubic_roots)
{
    /* (t - 1)(t - 2)(t + 3) = t^3 - 7 t + 6; 2 (t - 0.5)(t^2 + 1) = 2 t^3 - t^2 + 2 t - 1;
       a quadratic in disguise (leading 1e-20) 3 (t - 4)(t + 1) = 3 t^2 - 9 t - 12 */
    static const double three[4] = {6, -7, 0, 1}, one[4] = {-1, 2, -1, 2},
                        quad[4] = {-12, -9, 3, 1e-20};
    double t[3];
    int k, n, found;
    n = tvg__cubic_roots(three, t);
    ck_assert_int_eq(n, 3);
    for (k = 0, found = 0; k < 3; k++)
        found += fabs(t[k] - 1) < 1e-14 || fabs(t[k] - 2) < 1e-14 || fabs(t[k] + 3) < 1e-14;
    ck_assert_int_eq(found, 3);
    ck_assert_int_eq(tvg__cubic_roots(one, t), 1);
    ck_assert_double_eq_tol(t[0], 0.5, 1e-15);
    n = tvg__cubic_roots(quad, t);
    ck_assert_int_eq(n, 2);
    ck_assert(fabs(fmax(t[0], t[1]) - 4) < 1e-14 && fabs(fmin(t[0], t[1]) + 1) < 1e-14);
}
END_TEST

/* Seven noise-free matches of random points in front of both cameras: one of the solutions is
   the true F to rounding, and every solution satisfies the seven constraints and det F = 0. */
START_TEST(test_seven_point_exact)
{
    static scene s;
    sim_rng r;
    int trial, worst_found = 0;
    double worst = 0;
    sim_seed(&r, 701);
    for (trial = 0; trial < 200; trial++) {
        double x1[14], x2[14], F[27], Ft[9], best = HUGE_VAL;
        int k, i, count;
        make_scene(&s, &r, 0, 7, 0);
        for (i = 0; i < 14; i++) {
            x1[i] = s.t1[i] / SCENE_F0;
            x2[i] = s.t2[i] / SCENE_F0;
        }
        /* the true F in normalised coordinates: D F D, unit norm */
        for (i = 0; i < 9; i++)
            Ft[i] = s.F[i] * (i % 3 < 2 ? SCENE_F0 : 1) * (i / 3 < 2 ? SCENE_F0 : 1);
        {
            double nn = 0;
            for (i = 0; i < 9; i++)
                nn += Ft[i] * Ft[i];
            for (i = 0; i < 9; i++)
                Ft[i] /= sqrt(nn);
        }
        count = tvg__seven_point(x1, x2, F);
        ck_assert(count >= 1 && count <= 3);
        for (k = 0; k < count; k++) {
            const double *G = F + 9 * k;
            double dp = 0, dm = 0, det;
            for (i = 0; i < 9; i++) {
                dp += (G[i] - Ft[i]) * (G[i] - Ft[i]);
                dm += (G[i] + Ft[i]) * (G[i] + Ft[i]);
            }
            best = fmin(best, sqrt(fmin(dp, dm)));
            det = G[0] * (G[4] * G[8] - G[5] * G[7]) - G[1] * (G[3] * G[8] - G[5] * G[6]) +
                  G[2] * (G[3] * G[7] - G[4] * G[6]);
            ck_assert_msg(fabs(det) < 1e-11, "det %g", det);
            for (i = 0; i < 7; i++)
                ck_assert_msg(tvg__sampson_f(G, x1 + 2 * i, x2 + 2 * i) < 1e-24,
                              "constraint %d: %g", i, tvg__sampson_f(G, x1 + 2 * i, x2 + 2 * i));
        }
        if (best > worst) {
            worst = best;
            worst_found = count;
        }
    }
    printf("7-point: the true F among the solutions, worst distance %.2e (of %d)\n", worst,
           worst_found);
    ck_assert_msg(worst < 1e-9, "true F not recovered: %g", worst);
}
END_TEST

START_TEST(test_seven_point_degenerate_sample)
{
    double x1[14], x2[14], F[27];
    int i;
    for (i = 0; i < 7; i++) {
        x1[2 * i] = 0.1 * i;
        x1[2 * i + 1] = 0.2;
        x2[2 * i] = 0.3;
        x2[2 * i + 1] = 0.1 * i;
    }
    memcpy(x1 + 2, x1, 2 * sizeof *x1); /* coincident: rank < 7 */
    memcpy(x2 + 2, x2, 2 * sizeof *x2);
    ck_assert_int_eq(tvg__seven_point(x1, x2, F), 0);
}
END_TEST

/* ---- the dominant-plane analysis on a constructed consensus --------------------------------- */
/* The least-squares homography of normalised points (f0 = 1). */
static void plane_h(const double *g1, const double *g2, size_t m, double H[9])
{
    tvg_homography_options ho;
    tvg_homography_options_init(&ho);
    ho.f0 = 1;
    ck_assert_int_eq(tvg_homography_estimate(g1, g2, m, TVG_HOMOGRAPHY_LS, &ho, H, NULL), TVG_OK);
}

static void normalised(const scene *s, double *x1, double *x2)
{
    size_t i;
    for (i = 0; i < 2 * s->n; i++) {
        x1[i] = s->p1[i] / SCENE_F0;
        x2[i] = s->p2[i] / SCENE_F0;
    }
}

/* The plane's homography of the scene (noise-free plane points, least squares) and a wrong F
   compatible with it: [e]x H for an epipole e inside the image. */
static void wrong_f(const scene *s, double Fw[9])
{
    double g1[2 * NMAX], g2[2 * NMAX], H[9];
    const double e[3] = {0.45, 0.35, 1};
    size_t i, m = 0;
    for (i = 0; i < s->n; i++)
        if (s->kind[i] == 1) {
            g1[2 * m] = s->t1[2 * i] / SCENE_F0;
            g1[2 * m + 1] = s->t1[2 * i + 1] / SCENE_F0;
            g2[2 * m] = s->t2[2 * i] / SCENE_F0;
            g2[2 * m + 1] = s->t2[2 * i + 1] / SCENE_F0;
            m++;
        }
    plane_h(g1, g2, m, H);
    for (i = 0; i < 3; i++) {
        Fw[i] = e[1] * H[6 + i] - e[2] * H[3 + i];
        Fw[3 + i] = e[2] * H[i] - e[0] * H[6 + i];
        Fw[6 + i] = e[0] * H[3 + i] - e[1] * H[i];
    }
}

static void consensus_of(const double F[9], const double *x1, const double *x2, size_t n, double ts,
                         unsigned char *cons)
{
    size_t i;
    for (i = 0; i < n; i++)
        cons[i] = tvg__sampson_f(F, x1 + 2 * i, x2 + 2 * i) < ts * ts;
}

/* A wrong F that explains the plane: its consensus is plane-dominated, and the parallax replaces
   it by the true epipole. */
START_TEST(test_degensac_replaces_a_wrong_epipole)
{
    static scene s;
    static double x1[2 * NMAX], x2[2 * NMAX];
    static unsigned char cons[NMAX];
    double Fw[9], Fp[9];
    const double t = 1.0 / SCENE_F0;
    tvg__degensac d;
    sim_rng r;
    int i;
    sim_seed(&r, 702);
    make_scene(&s, &r, 240, 60, 100);
    normalised(&s, x1, x2);
    wrong_f(&s, Fw);
    consensus_of(Fw, x1, x2, s.n, t / 2, cons);
    ck_assert_int_eq(tvg__degensac_init(&d, s.n), TVG_OK);
    ck_assert_int_eq(tvg__degensac_analyse(&d, x1, x2, s.n, Fw, cons, t, 1), TVG_OK);
    printf("degensac, wrong epipole: verdict %d, consensus %zu, plane %zu, off %zu, support %zu, "
           "rival %zu\n",
           d.verdict, d.n_consensus, d.n_plane, d.n_off, d.n_support, d.n_rival);
    ck_assert_int_eq(d.verdict, TVG__DG_REPLACED);
    /* back to pixels: F = D^-1 Fn D^-1 */
    for (i = 0; i < 9; i++)
        Fp[i] = d.F[i] / ((i % 3 < 2 ? SCENE_F0 : 1) * (i / 3 < 2 ? SCENE_F0 : 1));
    /* [e2]x H before the refit: the plane and the parallax fitted separately */
    ck_assert_msg(epipole_angle(&s, Fp) < 0.05, "epipole off by %g rad", epipole_angle(&s, Fp));
    ck_assert_msg(true_rms(&s, Fp, 2) < 2 * RIGHT_RMS_OFF, "off-plane rms %g px",
                  true_rms(&s, Fp, 2));
    tvg__degensac_free(&d);
}
END_TEST

/* All inliers on the plane: nothing off it supports an epipole. */
START_TEST(test_degensac_planar_scene_has_no_parallax)
{
    static scene s;
    static double x1[2 * NMAX], x2[2 * NMAX];
    static unsigned char cons[NMAX];
    double Fw[9];
    const double t = 1.0 / SCENE_F0;
    tvg__degensac d;
    sim_rng r;
    sim_seed(&r, 703);
    make_scene(&s, &r, 300, 0, 150);
    normalised(&s, x1, x2);
    wrong_f(&s, Fw);
    consensus_of(Fw, x1, x2, s.n, t / 2, cons);
    ck_assert_int_eq(tvg__degensac_init(&d, s.n), TVG_OK);
    ck_assert_int_eq(tvg__degensac_analyse(&d, x1, x2, s.n, Fw, cons, t, 1), TVG_OK);
    printf("degensac, planar scene: verdict %d, plane %zu, off %zu, support %zu, rival %zu\n",
           d.verdict, d.n_plane, d.n_off, d.n_support, d.n_rival);
    ck_assert(d.verdict == TVG__DG_NO_PARALLAX || d.verdict == TVG__DG_AMBIGUOUS);
    tvg__degensac_free(&d);
}
END_TEST

/* The plane and two groups of off-plane matches, each consistent with its own epipole (the
   second group moved along the epipolar lines of a second epipole): ambiguous. */
START_TEST(test_degensac_two_epipoles_are_ambiguous)
{
    static scene s;
    static double x1[2 * NMAX], x2[2 * NMAX];
    static unsigned char cons[NMAX];
    double Fw[9], H[9], g1[2 * NMAX], g2[2 * NMAX];
    const double t = 1.0 / SCENE_F0, e_b[3] = {0.45, 0.35, 1};
    tvg__degensac d;
    sim_rng r;
    size_t i, m = 0, half = 0;
    sim_seed(&r, 704);
    make_scene(&s, &r, 240, 80, 60);
    normalised(&s, x1, x2);
    for (i = 0; i < s.n; i++)
        if (s.kind[i] == 1) {
            memcpy(g1 + 2 * m, x1 + 2 * i, 2 * sizeof *g1);
            memcpy(g2 + 2 * m, x2 + 2 * i, 2 * sizeof *g2);
            m++;
        }
    plane_h(g1, g2, m, H);
    /* half of the off-plane matches: x2 = a point of the line through e_b and H x1, at the true
       parallax's distance from H x1 */
    for (i = 0; i < s.n; i++)
        if (s.kind[i] == 2 && (half++ % 2)) {
            double y[3], dx, dy, len, par;
            y[0] = H[0] * x1[2 * i] + H[1] * x1[2 * i + 1] + H[2];
            y[1] = H[3] * x1[2 * i] + H[4] * x1[2 * i + 1] + H[5];
            y[2] = H[6] * x1[2 * i] + H[7] * x1[2 * i + 1] + H[8];
            y[0] /= y[2];
            y[1] /= y[2];
            par = hypot(x2[2 * i] - y[0], x2[2 * i + 1] - y[1]);
            dx = e_b[0] - y[0];
            dy = e_b[1] - y[1];
            len = hypot(dx, dy);
            x2[2 * i] = y[0] + par * dx / len;
            x2[2 * i + 1] = y[1] + par * dy / len;
        }
    /* the consensus of the true F (as the engine would pass it) */
    for (i = 0; i < 9; i++)
        Fw[i] = s.F[i] * (i % 3 < 2 ? SCENE_F0 : 1) * (i / 3 < 2 ? SCENE_F0 : 1);
    consensus_of(Fw, x1, x2, s.n, t / 2, cons);
    ck_assert_int_eq(tvg__degensac_init(&d, s.n), TVG_OK);
    ck_assert_int_eq(tvg__degensac_analyse(&d, x1, x2, s.n, Fw, cons, t, 1), TVG_OK);
    printf("degensac, two epipoles: verdict %d, plane %zu, off %zu, support %zu, rival %zu\n",
           d.verdict, d.n_plane, d.n_off, d.n_support, d.n_rival);
    ck_assert_int_eq(d.verdict, TVG__DG_AMBIGUOUS);
    tvg__degensac_free(&d);
}
END_TEST

Suite *seven_point_suite(void)
{
    Suite *s = suite_create("7-point and dominant planes");
    TCase *tc = tcase_create("7-point");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_cubic_roots);
    tcase_add_test(tc, test_seven_point_exact);
    tcase_add_test(tc, test_seven_point_degenerate_sample);
    tcase_add_test(tc, test_degensac_replaces_a_wrong_epipole);
    tcase_add_test(tc, test_degensac_planar_scene_has_no_parallax);
    tcase_add_test(tc, test_degensac_two_epipoles_are_ambiguous);
    suite_add_tcase(s, tc);
    return s;
}
