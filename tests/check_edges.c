/* SPDX-License-Identifier: MIT */
/* Numerical edges (issue: hardening). The criterion throughout: a call either reports the data as
   degenerate (TVG_EDEGENERATE, or TVG_ENOCONVERGE for an iteration) or returns an answer whose
   error against the truth is bounded by the figure asserted next to the case - never a silently
   wrong result. All data here are noise-free, so the truth is exactly determined whenever the data
   determine it at all. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static const int HMETHODS[] = {TVG_HOMOGRAPHY_LS,      TVG_HOMOGRAPHY_DLT, TVG_HOMOGRAPHY_TAUBIN,
                               TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_FNS, TVG_HOMOGRAPHY_ONESTEP};
static const int CMETHODS[] = {TVG_CORRECT_OPTIMAL, TVG_CORRECT_FIRST_ORDER,
                               TVG_CORRECT_HARTLEY_STURM};

static void mat3(const double A[9], const double B[9], double C[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
        }
}

/* status OK with error <= bound, or one of the degenerate statuses */
static void expect_bounded(int st, const double H[9], const double Ht[9], double f0, double bound,
                           const char *what, int m)
{
    double err;
    if (st == TVG_EDEGENERATE || st == TVG_ENOCONVERGE)
        return;
    ck_assert_msg(st == TVG_OK, "%s, method %d: status %d", what, m, st);
    ck_assert_int_eq(tvg_homography_error(H, Ht, f0, &err), TVG_OK);
    ck_assert_msg(err <= bound, "%s, method %d: error %g > %g", what, m, err, bound);
}

/* Coordinates up to 1e6 px with f0 set to the image size: the same problem as at 600 px. */
START_TEST(test_homography_megapixel_coordinates)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], Ht[9], H[9], err;
    tvg_homography_options o;
    int i, m;
    const double s = 1e6 / 800.0; /* configuration A on a 1e6 x 1e6 px image */
    sim_config_A(p1, p2, Ht);
    for (i = 0; i < 2 * SIM_N; i++) {
        p1[i] *= s;
        p2[i] *= s;
    }
    Ht[2] *= s;
    Ht[5] *= s;
    Ht[6] /= s;
    Ht[7] /= s;
    tvg_homography_options_init(&o);
    o.f0 = 600 * s;
    for (m = 0; m < 6; m++) {
        ck_assert_int_eq(tvg_homography_estimate(p1, p2, SIM_N, HMETHODS[m], &o, H, NULL), TVG_OK);
        ck_assert_int_eq(tvg_homography_error(H, Ht, o.f0, &err), TVG_OK);
        ck_assert_msg(err < 1e-9, "method %d: %g", HMETHODS[m], err);
    }
}
END_TEST

/* Far from the origin. With f0 = 600 the moments of LS, Taubin and HyperLS lose digits as
   (x/f0)^6 grows (measured: 7e-12 at a 1e3 px offset, 2e-8 at 1e4, degenerate from 1e5); DLT
   normalises and stays exact (its determinacy test uses centred points). The automatic f0 grows
   with the offset, so that the 380 px patch looks ever smaller at that scale: every method, DLT
   included, is exact up to 1e4 and TVG_EDEGENERATE from 1e5 (measured), which is why tvg.h says
   to set f0 to the image size for points far from the origin. Bound: 1e-6, or TVG_EDEGENERATE. */
START_TEST(test_homography_far_from_origin)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], Ht[9], H[9], T[9], tmp[9];
    double shift;
    tvg_homography_options o;
    int i, m;
    tvg_homography_options_init(&o);
    o.f0 = _i == 0 ? SIM_F0 : 0;
    sim_config_A(p1, p2, Ht);
    for (shift = 1e3; shift <= 1e7; shift *= 10) {
        const double A[9] = {1, 0, shift, 0, 1, shift, 0, 0, 1};
        const double Ai[9] = {1, 0, -shift, 0, 1, -shift, 0, 0, 1};
        for (i = 0; i < 2 * SIM_N; i++) {
            q1[i] = p1[i] + shift;
            q2[i] = p2[i] + shift;
        }
        mat3(Ht, Ai, tmp);
        mat3(A, tmp, T);
        for (m = 0; m < 6; m++)
            expect_bounded(tvg_homography_estimate(q1, q2, SIM_N, HMETHODS[m], &o, H, NULL), H, T,
                           600, 1e-6, "far from the origin", HMETHODS[m]);
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_DLT, &o, H, NULL),
                         o.f0 > 0 || shift < 1e5 ? TVG_OK : TVG_EDEGENERATE);
    }
}
END_TEST

/* Points on a line with a tiny sideways offset eps: the data determine H ever more weakly.
   Measured: errors up to 4e-5 at eps = 0.01 px, TVG_EDEGENERATE (or FNS's ENOCONVERGE) below.
   Bound: 1e-3. */
START_TEST(test_homography_nearly_collinear)
{
    double q1[2 * SIM_N], q2[2 * SIM_N], Ht[9], H[9], p1[2 * SIM_N], p2[2 * SIM_N], eps;
    int i, m;
    sim_config_A(p1, p2, Ht);
    for (eps = 1e-2; eps >= 1e-13; eps /= 10) {
        for (i = 0; i < SIM_N; i++) {
            q1[2 * i] = 400 + 3.0 * i;
            q1[2 * i + 1] = 400 + 2.0 * i + eps * ((i * 7) % 5 - 2);
            sim_apply(Ht, q1[2 * i], q1[2 * i + 1], &q2[2 * i], &q2[2 * i + 1]);
        }
        for (m = 0; m < 6; m++)
            expect_bounded(tvg_homography_estimate(q1, q2, SIM_N, HMETHODS[m], NULL, H, NULL), H,
                           Ht, 600, 1e-3, "nearly collinear", HMETHODS[m]);
    }
}
END_TEST

/* All points within eps of one point: degenerate, or bounded as above. */
START_TEST(test_homography_nearly_coincident)
{
    double q1[2 * SIM_N], q2[2 * SIM_N], Ht[9], H[9], p1[2 * SIM_N], p2[2 * SIM_N], eps;
    int i, m;
    sim_config_A(p1, p2, Ht);
    for (eps = 1e-1; eps >= 1e-12; eps /= 100) {
        for (i = 0; i < SIM_N; i++) {
            q1[2 * i] = 500 + eps * (p1[2 * i] - 500) / 400;
            q1[2 * i + 1] = 500 + eps * (p1[2 * i + 1] - 500) / 400;
            sim_apply(Ht, q1[2 * i], q1[2 * i + 1], &q2[2 * i], &q2[2 * i + 1]);
        }
        for (m = 0; m < 6; m++) {
            const int st = tvg_homography_estimate(q1, q2, SIM_N, HMETHODS[m], NULL, H, NULL);
            if (eps < 1e-6)
                ck_assert_msg(st == TVG_EDEGENERATE, "eps %g method %d: %d", eps, HMETHODS[m], st);
            else
                expect_bounded(st, H, Ht, 600, 1e-2, "nearly coincident", HMETHODS[m]);
        }
    }
}
END_TEST

/* Correction with megapixel coordinates and f0 to match: the same corrected points, scaled. */
START_TEST(test_correct_megapixel_coordinates)
{
    sim_stereo s;
    double F[9], Fs[9], p1[2 * SIM_N], p2[2 * SIM_N], a1[2 * SIM_N], a2[2 * SIM_N], q1[2 * SIM_N],
        q2[2 * SIM_N], b1[2 * SIM_N], b2[2 * SIM_N];
    const double k = 2500; /* 400 px -> 1e6 px */
    tvg_correct_options o;
    sim_rng r;
    int i, m;
    sim_stereo_config(SIM_FORWARD, &s);
    ck_assert_int_eq(tvg_fundamental_from_cameras(s.P1, s.P2, F), TVG_OK);
    sim_seed(&r, 3);
    sim_noise(&r, s.p1, p1, SIM_N, 1.0);
    sim_noise(&r, s.p2, p2, SIM_N, 1.0);
    for (i = 0; i < 9; i++) /* F for coordinates scaled by k: diag(1/k,1/k,1) F diag(1/k,1/k,1) */
        Fs[i] = F[i] / ((i / 3 < 2 ? k : 1) * (i % 3 < 2 ? k : 1));
    for (i = 0; i < 2 * SIM_N; i++) {
        a1[i] = p1[i] * k;
        a2[i] = p2[i] * k;
    }
    tvg_correct_options_init(&o);
    o.f0 = 600 * k;
    o.tol = 1e-11 * k;
    for (m = 0; m < 3; m++) {
        const int method = CMETHODS[m];
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, SIM_N, method, NULL, q1, q2, NULL, NULL,
                                             NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_correct_matches(Fs, a1, a2, SIM_N, method, &o, b1, b2, NULL, NULL,
                                             NULL),
                         TVG_OK);
        for (i = 0; i < 2 * SIM_N; i++) {
            ck_assert_msg(fabs(b1[i] / k - q1[i]) < 1e-8, "method %d", method);
            ck_assert_msg(fabs(b2[i] / k - q2[i]) < 1e-8, "method %d", method);
        }
    }
}
END_TEST

/* A camera whose third row is nearly the sum of the others: rank 2 to 1e-13 is reported, a
   well-separated (1e-4) one triangulates its own noise-free projections to 1e-6 relative. */
START_TEST(test_nearly_rank2_camera)
{
    sim_stereo s;
    double P[12], X[4 * SIM_N], x2[2 * SIM_N], delta;
    int i, k;
    sim_stereo_config(SIM_LATERAL, &s);
    for (delta = 1e-4; delta >= 1e-15; delta /= 100) {
        const int st0 = 0;
        memcpy(P, s.P2, sizeof P);
        for (k = 0; k < 4; k++)
            P[8 + k] = (P[k] + P[4 + k]) * 1e-3 + (k == 2 ? delta * 1000 : 0.0);
        for (i = 0; i < SIM_N; i++)
            sim_project(P, s.X + 4 * i, x2 + 2 * i);
        (void)st0;
        {
            const int st = tvg_triangulate_dlt(s.P1, P, s.p1, x2, SIM_N, X);
            if (delta < 1e-12) {
                ck_assert_msg(st == TVG_EDEGENERATE, "delta %g: %d", delta, st);
                continue;
            }
            if (st == TVG_EDEGENERATE)
                continue;
            ck_assert_int_eq(st, TVG_OK);
            for (i = 0; i < SIM_N; i++) {
                const double *Xt = s.X + 4 * i;
                const double nt = sqrt(Xt[0] * Xt[0] + Xt[1] * Xt[1] + Xt[2] * Xt[2] + 1);
                for (k = 0; k < 4; k++)
                    ck_assert_msg(fabs(X[4 * i + k] - Xt[k] / nt) < 1e-6, "delta %g", delta);
            }
        }
    }
}
END_TEST

/* Coordinates beyond 1e30 f0 are refused (TVG_EINVAL) by every entry point that takes points: the
   homography moments are sixth powers of x / f0 and would overflow. The value used, 1e33 with
   f0 = 600 (1.7e30 f0), is just past that limit, where the arithmetic does not yet overflow: only
   the coordinate check can refuse it (with that check disabled, every case here fails: the
   homography calls return EDEGENERATE or OK, the others OK). At 1e300 the homography moments
   overflow and the linear algebra's finiteness checks refuse them anyway, so a test there passes
   without the coordinate check. Each entry point is first called on the valid data (TVG_OK), then
   with one coordinate of image 1, then of image 2, replaced; the outputs are separate buffers
   overlapping no input (tvg_correct_matches refuses overlap before it looks at coordinates), and
   nothing may be written. The limit is relative to f0, which is set to 600 here: the automatic
   f0 grows with the coordinates and keeps every one within the limit (src/scale.h). */
enum { ABS_ESTIMATE, ABS_KCR, ABS_ROBUST, ABS_CORRECT, ABS_DLT, ABS_OPTIMAL, ABS_N };
static const char *const ABS_NAME[ABS_N] = {"tvg_homography_estimate", "tvg_homography_kcr",
                                            "tvg_homography_robust",   "tvg_correct_matches",
                                            "tvg_triangulate_dlt",     "tvg_triangulate_optimal"};
#define ABS_SENT 31337.0
#define ABS_OUT (4 * SIM_N)

static int absurd_call(int entry, const double *p1, const double *p2, const double Ht[9],
                       const sim_stereo *s, const double F[9], double *out)
{
    tvg_homography_options ho;
    tvg_correct_options co;
    tvg_homography_options_init(&ho);
    tvg_correct_options_init(&co);
    ho.f0 = co.f0 = SIM_F0;
    switch (entry) {
    case ABS_ESTIMATE:
        return tvg_homography_estimate(p1, p2, SIM_N, TVG_HOMOGRAPHY_HYPERLS, &ho, out, NULL);
    case ABS_KCR: return tvg_homography_kcr(p1, p2, SIM_N, Ht, SIM_F0, out, out + 1);
    case ABS_ROBUST: return tvg_homography_robust(p1, p2, SIM_N, NULL, &ho, out, NULL, NULL);
    case ABS_CORRECT:
        return tvg_correct_matches(F, p1, p2, SIM_N, TVG_CORRECT_OPTIMAL, &co, out, out + 2 * SIM_N,
                                   NULL, NULL, NULL);
    case ABS_DLT: return tvg_triangulate_dlt(s->P1, s->P2, p1, p2, SIM_N, out);
    default:
        return tvg_triangulate_optimal(s->P1, s->P2, p1, p2, SIM_N, TVG_CORRECT_OPTIMAL, &co, out,
                                       NULL, NULL);
    }
}

START_TEST(test_absurd_coordinates)
{
    static const double bad[2] = {1e33, -1e33}; /* image 1, image 2 */
    static const int index[2] = {7, 12};        /* y of point 3, x of point 6 */
    const int entry = _i;
    double a1[2 * SIM_N], a2[2 * SIM_N], Ht[9], F[9], q1[2 * SIM_N], q2[2 * SIM_N], out[ABS_OUT];
    const double *p1 = a1, *p2 = a2;
    sim_stereo s;
    int img, i, st;
    sim_config_A(a1, a2, Ht);
    sim_stereo_config(SIM_LATERAL, &s);
    ck_assert_int_eq(tvg_fundamental_from_cameras(s.P1, s.P2, F), TVG_OK);
    if (entry >= ABS_CORRECT) {
        p1 = s.p1;
        p2 = s.p2;
    }
    st = absurd_call(entry, p1, p2, Ht, &s, F, out);
    ck_assert_msg(st == TVG_OK, "%s, valid data (control): status %d", ABS_NAME[entry], st);
    for (img = 0; img < 2; img++) {
        memcpy(q1, p1, sizeof q1);
        memcpy(q2, p2, sizeof q2);
        (img == 0 ? q1 : q2)[index[img]] = bad[img];
        for (i = 0; i < ABS_OUT; i++)
            out[i] = ABS_SENT;
        st = absurd_call(entry, q1, q2, Ht, &s, F, out);
        ck_assert_msg(st == TVG_EINVAL, "%s, coordinate %g in image %d: status %d, want EINVAL",
                      ABS_NAME[entry], bad[img], img + 1, st);
        for (i = 0; i < ABS_OUT; i++)
            ck_assert_msg(out[i] == ABS_SENT, "%s, coordinate %g in image %d: output written",
                          ABS_NAME[entry], bad[img], img + 1);
    }
}
END_TEST

Suite *edges_suite(void)
{
    Suite *s = suite_create("numerical edges");
    TCase *tc = tcase_create("edges");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_homography_megapixel_coordinates);
    tcase_add_loop_test(tc, test_homography_far_from_origin, 0, 2); /* f0 600, automatic */
    tcase_add_test(tc, test_homography_nearly_collinear);
    tcase_add_test(tc, test_homography_nearly_coincident);
    tcase_add_test(tc, test_correct_megapixel_coordinates);
    tcase_add_test(tc, test_nearly_rank2_camera);
    tcase_add_loop_test(tc, test_absurd_coordinates, 0, ABS_N);
    suite_add_tcase(s, tc);
    return s;
}
