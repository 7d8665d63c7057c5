/* SPDX-License-Identifier: MIT */
/* Correction to the epipolar constraint and triangulation (Kanatani, Sugaya and Niitsuma,
   "Triangulation from Two Views Revisited: Hartley-Sturm vs. Optimal Correction", BMVC 2008;
   SPEC.md sections 3-6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "tvg_internal.h"

#define NP SIM_N

static const int CMETHODS[3] = {TVG_CORRECT_OPTIMAL, TVG_CORRECT_FIRST_ORDER,
                                TVG_CORRECT_HARTLEY_STURM};

/* F = K^-T [t]x R K^-1 with t = -R C: the textbook formula, independent of the library's
   [e2]x P2 P1^+. */
static void textbook_f(const sim_stereo *s, double F[9])
{
    const double *K = s->K, *R = s->R;
    double t[3], Ki[9], E[9], tmp[9], n = 0;
    int i, j, k;
    for (i = 0; i < 3; i++)
        t[i] = -(R[3 * i] * s->C[0] + R[3 * i + 1] * s->C[1] + R[3 * i + 2] * s->C[2]);
    sim_inv3(K, Ki);
    for (j = 0; j < 3; j++) { /* E = [t]x R */
        E[j] = t[1] * R[6 + j] - t[2] * R[3 + j];
        E[3 + j] = t[2] * R[j] - t[0] * R[6 + j];
        E[6 + j] = t[0] * R[3 + j] - t[1] * R[j];
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double v = 0;
            for (k = 0; k < 3; k++)
                v += E[3 * i + k] * Ki[3 * k + j];
            tmp[3 * i + j] = v;
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double v = 0;
            for (k = 0; k < 3; k++)
                v += Ki[3 * k + i] * tmp[3 * k + j]; /* K^-T */
            F[3 * i + j] = v;
        }
    for (i = 0; i < 9; i++)
        n += F[i] * F[i];
    for (i = 0; i < 9; i++)
        F[i] /= sqrt(n);
}

/* |x2n^T Fn x1n| with unit Fn = D F D / |D F D| and x = (x/f0, y/f0, 1). */
static double epipolar_residual(const double F[9], const double q1[2], const double q2[2])
{
    const double f0 = SIM_STEREO_F0, d[3] = {f0, f0, 1};
    const double a[3] = {q1[0] / f0, q1[1] / f0, 1}, b[3] = {q2[0] / f0, q2[1] / f0, 1};
    double Fn[9], n = 0, r = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            Fn[3 * i + j] = F[3 * i + j] * d[i] * d[j];
            n += Fn[3 * i + j] * Fn[3 * i + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r += b[i] * Fn[3 * i + j] * a[j];
    return fabs(r) / sqrt(n);
}

static void setup(int cfg, sim_stereo *s, double F[9])
{
    sim_stereo_config(cfg, s);
    ck_assert_int_eq(tvg_fundamental_from_cameras(s->P1, s->P2, F), TVG_OK);
}

START_TEST(test_fundamental_from_cameras)
{
    sim_stereo s;
    double F[9], Ft[9], dot = 0;
    int cfg, i;
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        textbook_f(&s, Ft);
        for (i = 0; i < 9; i++)
            dot += F[i] * Ft[i];
        ck_assert_msg(fabs(fabs(dot) - 1) < 1e-12, "cfg %d: %.17g", cfg, dot);
        dot = 0;
        for (i = 0; i < NP; i++)
            ck_assert(epipolar_residual(F, s.p1 + 2 * i, s.p2 + 2 * i) < 1e-13);
    }
}
END_TEST

START_TEST(test_noise_free_points_stay)
{
    sim_stereo s;
    double F[9], q1[2 * NP], q2[2 * NP], e[NP];
    int cfg, m, i;
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        for (m = 0; m < 3; m++) {
            ck_assert_int_eq(tvg_correct_matches(F, s.p1, s.p2, NP, CMETHODS[m], NULL, q1, q2, e,
                                                 NULL, NULL), TVG_OK);
            ck_assert(max_abs_diff(q1, s.p1, 2 * NP) < 1e-9 && max_abs_diff(q2, s.p2, 2 * NP) < 1e-9);
            for (i = 0; i < NP; i++)
                ck_assert(e[i] < 1e-18);
        }
    }
}
END_TEST

/* OPTIMAL and HARTLEY_STURM: two independent exact methods, the same minimum. */
static void check_agreement(const double F[9], const double *p1, const double *p2, size_t n,
                            const char *what)
{
    static double q1[2 * 4000], q2[2 * 4000], h1[2 * 4000], h2[2 * 4000], eo[4000], eh[4000];
    tvg_correct_result res;
    size_t i;
    int st;
    ck_assert(n <= 4000);
    tvg_correct_result_init(&res);
    st = tvg_correct_matches(F, p1, p2, n, TVG_CORRECT_OPTIMAL, NULL, q1, q2, eo, NULL, &res);
    ck_assert_msg(st == TVG_OK, "%s: OPTIMAL status %d", what, st);
    ck_assert_int_eq((int)res.n_failed, 0);
    st = tvg_correct_matches(F, p1, p2, n, TVG_CORRECT_HARTLEY_STURM, NULL, h1, h2, eh, NULL, NULL);
    ck_assert_msg(st == TVG_OK, "%s: HS status %d", what, st);
    for (i = 0; i < n; i++) {
        const double d = fmax(fmax(fabs(q1[2 * i] - h1[2 * i]), fabs(q1[2 * i + 1] - h1[2 * i + 1])),
                              fmax(fabs(q2[2 * i] - h2[2 * i]), fabs(q2[2 * i + 1] - h2[2 * i + 1])));
        ck_assert_msg(d <= 1e-8, "%s: point %zu differs by %g px (E %.17g vs %.17g)", what, i, d,
                      eo[i], eh[i]);
        ck_assert_msg(epipolar_residual(F, q1 + 2 * i, q2 + 2 * i) < 1e-12, "%s: constraint", what);
        ck_assert_msg(epipolar_residual(F, h1 + 2 * i, h2 + 2 * i) < 1e-12, "%s: HS constraint",
                      what);
    }
}

START_TEST(test_optimal_equals_hartley_sturm_noisy)
{
    static const double sigmas[] = {0.1, 0.3, 1, 3, 10};
    sim_stereo s;
    double F[9], p1[2 * NP * 8], p2[2 * NP * 8];
    sim_rng r;
    int cfg, k, rep;
    char what[64];
    sim_seed(&r, 31);
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        for (k = 0; k < 5; k++) {
            for (rep = 0; rep < 8; rep++) {
                sim_noise(&r, s.p1, p1 + 2 * NP * rep, NP, sigmas[k]);
                sim_noise(&r, s.p2, p2 + 2 * NP * rep, NP, sigmas[k]);
            }
            snprintf(what, sizeof what, "cfg %d sigma %g", cfg, sigmas[k]);
            check_agreement(F, p1, p2, NP * 8, what);
        }
    }
}
END_TEST

START_TEST(test_optimal_equals_hartley_sturm_mismatched)
{
    sim_stereo s;
    static double p1[2 * 4000], p2[2 * 4000];
    double F[9];
    sim_rng r;
    int cfg, i;
    sim_seed(&r, 77);
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        for (i = 0; i < 2 * 4000; i++) {
            p1[i] = 400 * sim_uniform(&r);
            p2[i] = 400 * sim_uniform(&r);
        }
        check_agreement(F, p1, p2, 4000, cfg == 0 ? "mismatched lateral" : "mismatched forward");
    }
}
END_TEST

/* FIRST_ORDER is one pass of the literal 9x9 iteration; OPTIMAL is its limit. */
START_TEST(test_first_order_and_limit_match_literal)
{
    sim_stereo s;
    double F[9], p1[2 * NP], p2[2 * NP], q1[2 * NP], q2[2 * NP], o1[2 * NP], o2[2 * NP];
    sim_rng r;
    int cfg, i;
    sim_seed(&r, 13);
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        sim_noise(&r, s.p1, p1, NP, 2.0);
        sim_noise(&r, s.p2, p2, NP, 2.0);
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, TVG_CORRECT_FIRST_ORDER, NULL, q1, q2,
                                             NULL, NULL, NULL), TVG_OK);
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL, o1, o2, NULL,
                                             NULL, NULL), TVG_OK);
        for (i = 0; i < NP; i++) {
            double r1[2], r2[2];
            ref_correct(F, SIM_STEREO_F0, p1 + 2 * i, p2 + 2 * i, 1, r1, r2);
            ck_assert(fabs(r1[0] - q1[2 * i]) < 1e-10 && fabs(r1[1] - q1[2 * i + 1]) < 1e-10);
            ck_assert(fabs(r2[0] - q2[2 * i]) < 1e-10 && fabs(r2[1] - q2[2 * i + 1]) < 1e-10);
            ref_correct(F, SIM_STEREO_F0, p1 + 2 * i, p2 + 2 * i, 500, r1, r2);
            ck_assert(fabs(r1[0] - o1[2 * i]) < 1e-9 && fabs(r1[1] - o1[2 * i + 1]) < 1e-9);
            ck_assert(fabs(r2[0] - o2[2 * i]) < 1e-9 && fabs(r2[1] - o2[2 * i + 1]) < 1e-9);
        }
        /* and the first pass is not already the minimum (forward motion: far from it) */
        ck_assert(max_abs_diff(q1, o1, 2 * NP) > (cfg == SIM_FORWARD ? 1e-3 : 1e-7));
    }
}
END_TEST

START_TEST(test_epipoles)
{
    sim_stereo s;
    double F[9], p1[2 * 6], p2[2 * 6], q1[2 * 6], q2[2 * 6], e[6], h1[2 * 6], h2[2 * 6], eh[6];
    int ps[6], i;
    tvg_correct_result res;
    setup(SIM_FORWARD, &s, F);
    /* 0: point 1 at its epipole; 1: point 2 at its epipole; 2: both; 3: both within 1e-8 px;
       4: point 1 within 1e-3 px; 5: an ordinary noisy pair. */
    for (i = 0; i < 6; i++) {
        p1[2 * i] = s.p1[2 * (40 + i)] + 0.7;
        p1[2 * i + 1] = s.p1[2 * (40 + i) + 1] - 0.4;
        p2[2 * i] = s.p2[2 * (40 + i)] - 0.5;
        p2[2 * i + 1] = s.p2[2 * (40 + i) + 1] + 0.9;
    }
    memcpy(p1 + 0, s.e1, sizeof s.e1);
    memcpy(p2 + 2, s.e2, sizeof s.e2);
    memcpy(p1 + 4, s.e1, sizeof s.e1);
    memcpy(p2 + 4, s.e2, sizeof s.e2);
    p1[6] = s.e1[0] + 1e-8;
    p1[7] = s.e1[1] - 1e-8;
    p2[6] = s.e2[0] - 1e-8;
    p2[7] = s.e2[1];
    p1[8] = s.e1[0] + 1e-3;
    p1[9] = s.e1[1];
    tvg_correct_result_init(&res);
    ck_assert_int_eq(tvg_correct_matches(F, p1, p2, 6, TVG_CORRECT_OPTIMAL, NULL, q1, q2, e, ps,
                                         &res), TVG_OK);
    for (i = 0; i < 6; i++)
        ck_assert_int_eq(ps[i], TVG_OK);
    ck_assert(res.max_iterations < 20);
    /* A point at its epipole already satisfies the constraint: nothing moves, E = 0. */
    for (i = 0; i < 3; i++) {
        ck_assert_msg(e[i] < 1e-20, "case %d: E %g", i, e[i]);
        ck_assert(max_abs_diff(q1 + 2 * i, p1 + 2 * i, 2) < 1e-9);
        ck_assert(max_abs_diff(q2 + 2 * i, p2 + 2 * i, 2) < 1e-9);
    }
    ck_assert_msg(e[3] < 1e-12, "both near: E %g", e[3]);
    for (i = 0; i < 6; i++)
        ck_assert(epipolar_residual(F, q1 + 2 * i, q2 + 2 * i) < 1e-12);
    /* Hartley-Sturm cannot rotate a point at its epipole: EDEGENERATE there, q = p, and every
       other point is still corrected, to the same minimum. */
    ck_assert_int_eq(tvg_correct_matches(F, p1, p2, 6, TVG_CORRECT_HARTLEY_STURM, NULL, h1, h2, eh,
                                         ps, &res), TVG_EDEGENERATE);
    for (i = 0; i < 3; i++) {
        ck_assert_int_eq(ps[i], TVG_EDEGENERATE);
        ck_assert(memcmp(h1 + 2 * i, p1 + 2 * i, 2 * sizeof *h1) == 0);
        ck_assert(memcmp(h2 + 2 * i, p2 + 2 * i, 2 * sizeof *h2) == 0);
        ck_assert(eh[i] == 0);
    }
    ck_assert_int_eq((int)res.n_failed, 3);
    for (i = 3; i < 6; i++) {
        ck_assert_int_eq(ps[i], TVG_OK);
        ck_assert_msg(max_abs_diff(h1 + 2 * i, q1 + 2 * i, 2) < 1e-8 &&
                          max_abs_diff(h2 + 2 * i, q2 + 2 * i, 2) < 1e-8,
                      "case %d", i);
    }
}
END_TEST

START_TEST(test_in_place)
{
    sim_stereo s;
    double F[9], p1[2 * NP], p2[2 * NP], q1[2 * NP], q2[2 * NP], a[2 * NP], b[2 * NP];
    sim_rng r;
    int m;
    sim_seed(&r, 5);
    setup(SIM_LATERAL, &s, F);
    sim_noise(&r, s.p1, p1, NP, 1.0);
    sim_noise(&r, s.p2, p2, NP, 1.0);
    for (m = 0; m < 3; m++) {
        const int method = CMETHODS[m];
        memcpy(a, p1, sizeof a);
        memcpy(b, p2, sizeof b);
        ck_assert_int_eq(
            tvg_correct_matches(F, p1, p2, NP, method, NULL, q1, q2, NULL, NULL, NULL), TVG_OK);
        ck_assert_int_eq(tvg_correct_matches(F, a, b, NP, method, NULL, a, b, NULL, NULL, NULL),
                         TVG_OK);
        ck_assert(memcmp(a, q1, sizeof a) == 0 && memcmp(b, q2, sizeof b) == 0);
    }
}
END_TEST

START_TEST(test_triangulation)
{
    sim_stereo s;
    double F[9], X[4 * NP], p1[2 * NP], p2[2 * NP], q1[2 * NP], q2[2 * NP], e[NP], eo[NP];
    sim_rng r;
    int cfg, i, k, m, ps[NP];
    sim_seed(&r, 17);
    for (cfg = 0; cfg < 2; cfg++) {
        setup(cfg, &s, F);
        /* noise-free: both methods recover the true points */
        ck_assert_int_eq(tvg_triangulate_dlt(s.P1, s.P2, s.p1, s.p2, NP, X), TVG_OK);
        for (m = -1; m < 3; m++) { /* -1: the DLT result above, then each method */
            if (m >= 0)
                ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, s.p1, s.p2, NP, CMETHODS[m],
                                                         NULL, X, NULL, NULL), TVG_OK);
            for (i = 0; i < NP; i++) {
                const double *Xt = s.X + 4 * i, nt = sqrt(Xt[0] * Xt[0] + Xt[1] * Xt[1] +
                                                          Xt[2] * Xt[2] + 1);
                ck_assert(X[4 * i + 3] >= 0);
                for (k = 0; k < 4; k++)
                    ck_assert_msg(fabs(X[4 * i + k] - Xt[k] / nt) < 1e-9, "cfg %d m %d", cfg, m);
            }
        }
        /* noisy: the optimal X reprojects exactly onto the corrected points */
        sim_noise(&r, s.p1, p1, NP, 1.0);
        sim_noise(&r, s.p2, p2, NP, 1.0);
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL, q1, q2, e,
                                             NULL, NULL), TVG_OK);
        ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL,
                                                 X, eo, ps), TVG_OK);
        for (i = 0; i < NP; i++) {
            double x[2];
            ck_assert_int_eq(ps[i], TVG_OK);
            ck_assert(fabs(eo[i] - e[i]) <= 1e-12 * (1 + e[i]));
            sim_project(s.P1, X + 4 * i, x);
            ck_assert(fabs(x[0] - q1[2 * i]) < 1e-6 && fabs(x[1] - q1[2 * i + 1]) < 1e-6);
            sim_project(s.P2, X + 4 * i, x);
            ck_assert(fabs(x[0] - q2[2 * i]) < 1e-6 && fabs(x[1] - q2[2 * i + 1]) < 1e-6);
        }
    }
}
END_TEST

/* ---- bad input ------------------------------------------------------------------------------- */
#define SENT 4242.0
static void fill(double *a, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        a[i] = SENT;
}
static int untouched(const double *a, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (a[i] != SENT)
            return 0;
    return 1;
}

static void expect_correct(const double *F, const double *p1, const double *p2, size_t n, int m,
                           const tvg_correct_options *o, int want, const char *what)
{
    double q1[2 * 8], q2[2 * 8], e[8];
    int ps[8] = {-9, -9, -9, -9, -9, -9, -9, -9}, st, i;
    fill(q1, 16);
    fill(q2, 16);
    fill(e, 8);
    st = tvg_correct_matches(F, p1, p2, n, m, o, q1, q2, e, ps, NULL);
    ck_assert_msg(st == want, "%s: %d, want %d", what, st, want);
    ck_assert_msg(untouched(q1, 16) && untouched(q2, 16) && untouched(e, 8), "%s: written", what);
    for (i = 0; i < 8; i++)
        ck_assert_msg(ps[i] == -9, "%s: status written", what);
}

START_TEST(test_bad_input)
{
    sim_stereo s;
    double F[9], G[9], p1[16], p2[16], X[32], P[12], buf[64];
    tvg_correct_options o;
    tvg_correct_result res;
    int m, i;
    setup(SIM_LATERAL, &s, F);
    memcpy(p1, s.p1, sizeof p1);
    memcpy(p2, s.p2, sizeof p2);
    for (m = 0; m < 3; m++) {
        expect_correct(NULL, p1, p2, 8, m, NULL, TVG_EINVAL, "NULL F");
        expect_correct(F, NULL, p2, 8, m, NULL, TVG_EINVAL, "NULL p1");
        expect_correct(F, p1, NULL, 8, m, NULL, TVG_EINVAL, "NULL p2");
        memset(G, 0, sizeof G);
        expect_correct(G, p1, p2, 8, m, NULL, TVG_EINVAL, "zero F");
        memcpy(G, F, sizeof G);
        G[4] = NAN;
        expect_correct(G, p1, p2, 8, m, NULL, TVG_EINVAL, "NaN F");
        memcpy(G, F, sizeof G);
        G[0] += 0.1; /* rank 3 */
        expect_correct(G, p1, p2, 8, m, NULL, TVG_EINVAL, "rank-3 F");
        p1[5] = INFINITY;
        expect_correct(F, p1, p2, 8, m, NULL, TVG_EINVAL, "Inf point");
        p1[5] = s.p1[5];
        p2[0] = NAN;
        expect_correct(F, p1, p2, 8, m, NULL, TVG_EINVAL, "NaN point");
        p2[0] = s.p2[0];
        tvg_correct_options_init(&o);
        o.struct_size = 4;
        expect_correct(F, p1, p2, 8, m, &o, TVG_ESIZE, "struct_size");
        tvg_correct_options_init(&o);
        o.f0 = -1;
        expect_correct(F, p1, p2, 8, m, &o, TVG_EINVAL, "f0");
        tvg_correct_options_init(&o);
        o.max_iter = 0;
        expect_correct(F, p1, p2, 8, m, &o, TVG_EINVAL, "max_iter");
    }
    expect_correct(F, p1, p2, 8, 3, NULL, TVG_EINVAL, "unknown method");
    ck_assert_int_eq(tvg_correct_matches(F, p1, p2, 8, 0, NULL, NULL, p2, NULL, NULL, NULL),
                     TVG_EINVAL);
    /* partial overlap of an output with an input */
    memcpy(buf, p1, sizeof p1);
    memcpy(buf + 16, p2, sizeof p2);
    ck_assert_int_eq(tvg_correct_matches(F, buf, buf + 16, 8, 0, NULL, buf + 1, buf + 32, NULL,
                                         NULL, NULL), TVG_EINVAL);
    ck_assert_int_eq(tvg_correct_matches(F, buf, buf + 16, 8, 0, NULL, buf + 32, buf + 40, NULL,
                                         NULL, NULL), TVG_EINVAL); /* q1, q2 overlap */
    /* n = 0: nothing to do */
    tvg_correct_result_init(&res);
    res.max_iterations = 5;
    ck_assert_int_eq(tvg_correct_matches(F, p1, p2, 0, 0, NULL, X, X + 8, NULL, NULL, &res), TVG_OK);
    ck_assert_int_eq(res.max_iterations, 0);
    res.struct_size = 8;
    ck_assert_int_eq(tvg_correct_matches(F, p1, p2, 8, 0, NULL, X, X + 16, NULL, NULL, &res),
                     TVG_ESIZE);

    /* cameras */
    fill(X, 32);
    memcpy(P, s.P1, sizeof P);
    for (i = 0; i < 4; i++)
        P[8 + i] = P[i] + P[4 + i]; /* rank 2 */
    ck_assert_int_eq(tvg_triangulate_dlt(P, s.P2, p1, p2, 8, X), TVG_EDEGENERATE);
    ck_assert_int_eq(tvg_triangulate_optimal(s.P1, P, p1, p2, 8, 0, NULL, X, NULL, NULL),
                     TVG_EDEGENERATE);
    ck_assert_int_eq(tvg_fundamental_from_cameras(P, s.P2, G), TVG_EDEGENERATE);
    ck_assert_int_eq(tvg_fundamental_from_cameras(s.P1, s.P1, G), TVG_EDEGENERATE); /* one centre */
    ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P1, p1, p2, 8, 0, NULL, X, NULL, NULL),
                     TVG_EDEGENERATE);
    P[8] = NAN;
    ck_assert_int_eq(tvg_triangulate_dlt(P, s.P2, p1, p2, 8, X), TVG_EINVAL);
    ck_assert_int_eq(tvg_fundamental_from_cameras(P, s.P2, G), TVG_EINVAL);
    ck_assert_int_eq(tvg_triangulate_dlt(NULL, s.P2, p1, p2, 8, X), TVG_EINVAL);
    ck_assert_int_eq(tvg_triangulate_dlt(s.P1, s.P2, p1, p2, 8, NULL), TVG_EINVAL);
    ck_assert_int_eq(tvg_fundamental_from_cameras(s.P1, s.P2, NULL), TVG_EINVAL);
    p1[3] = NAN;
    ck_assert_int_eq(tvg_triangulate_dlt(s.P1, s.P2, p1, p2, 8, X), TVG_EINVAL);
    ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, p1, p2, 8, 0, NULL, X, NULL, NULL),
                     TVG_EINVAL);
    ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, p1, p2, 8, 7, NULL, X, NULL, NULL),
                     TVG_EINVAL);
    ck_assert(untouched(X, 32));
    ck_assert_int_eq(tvg_triangulate_dlt(s.P1, s.P2, p1, p2, 0, X), TVG_OK);
}
END_TEST

Suite *correct_suite(void)
{
    Suite *s = suite_create("correction and triangulation");
    TCase *tc = tcase_create("correct");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_fundamental_from_cameras);
    tcase_add_test(tc, test_noise_free_points_stay);
    tcase_add_test(tc, test_optimal_equals_hartley_sturm_noisy);
    tcase_add_test(tc, test_optimal_equals_hartley_sturm_mismatched);
    tcase_add_test(tc, test_first_order_and_limit_match_literal);
    tcase_add_test(tc, test_epipoles);
    tcase_add_test(tc, test_in_place);
    tcase_add_test(tc, test_triangulation);
    tcase_add_test(tc, test_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
