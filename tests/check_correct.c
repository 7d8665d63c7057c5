/* SPDX-License-Identifier: MIT */
/* Correction to the epipolar constraint and triangulation (Kanatani, Sugaya and Niitsuma,
   "Triangulation from Two Views Revisited: Hartley-Sturm vs. Optimal Correction", BMVC 2008;
   SPEC.md sections 3-6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "tvg.h"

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
                                                 NULL, NULL),
                             TVG_OK);
            ck_assert(max_abs_diff(q1, s.p1, 2 * NP) < 1e-9 &&
                      max_abs_diff(q2, s.p2, 2 * NP) < 1e-9);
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
        const double d =
            fmax(fmax(fabs(q1[2 * i] - h1[2 * i]), fabs(q1[2 * i + 1] - h1[2 * i + 1])),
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
    for (cfg = 0; cfg < SIM_N_STEREO; cfg++) {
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
    for (cfg = 0; cfg < SIM_N_STEREO; cfg++) {
        /* anywhere in the images: 400x400, or 1600x1200 for SIM_FORWARD_NEAR */
        const double w = cfg == SIM_FORWARD_NEAR ? 1600 : 400,
                     h = cfg == SIM_FORWARD_NEAR ? 1200 : 400;
        char what[64];
        setup(cfg, &s, F);
        for (i = 0; i < 4000; i++) {
            p1[2 * i] = w * sim_uniform(&r);
            p1[2 * i + 1] = h * sim_uniform(&r);
            p2[2 * i] = w * sim_uniform(&r);
            p2[2 * i + 1] = h * sim_uniform(&r);
        }
        snprintf(what, sizeof what, "mismatched %s", sim_stereo_name(cfg));
        check_agreement(F, p1, p2, 4000, what);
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
                                             NULL, NULL, NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL, o1, o2, NULL,
                                             NULL, NULL),
                         TVG_OK);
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
                                         &res),
                     TVG_OK);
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
                                         ps, &res),
                     TVG_EDEGENERATE);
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
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, method, NULL, q1, q2, NULL, NULL, NULL),
                         TVG_OK);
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
                                                         NULL, X, NULL, NULL),
                                 TVG_OK);
            for (i = 0; i < NP; i++) {
                const double *Xt = s.X + 4 * i,
                             nt = sqrt(Xt[0] * Xt[0] + Xt[1] * Xt[1] + Xt[2] * Xt[2] + 1);
                ck_assert(X[4 * i + 3] >= 0);
                for (k = 0; k < 4; k++)
                    ck_assert_msg(fabs(X[4 * i + k] - Xt[k] / nt) < 1e-9, "cfg %d m %d", cfg, m);
            }
        }
        /* noisy: the optimal X reprojects exactly onto the corrected points */
        sim_noise(&r, s.p1, p1, NP, 1.0);
        sim_noise(&r, s.p2, p2, NP, 1.0);
        ck_assert_int_eq(tvg_correct_matches(F, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL, q1, q2, e,
                                             NULL, NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, p1, p2, NP, TVG_CORRECT_OPTIMAL, NULL,
                                                 X, eo, ps),
                         TVG_OK);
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

/* ---- bad input: tables of cases, each its status and nothing written ------------------------- */
/* Each case starts from valid arguments (the lateral pair, its first 8 points, every method,
   separate output buffers filled with a sentinel), changes one thing and names it; row 0 is the
   unchanged control, which must succeed, so that each other row fails by its change alone. A
   failing call must leave the whole call record - every buffer any argument can point at -
   byte-for-byte as it was. */
#define SENT 4242.0
#define NB 8

static void fill(double *a, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        a[i] = SENT;
}

typedef struct ccall {
    const double *F, *p1, *p2;
    size_t n;
    int method;
    const tvg_correct_options *opt;
    double *q1, *q2, *sq_err;
    int *ps;
    tvg_correct_result *res;
    /* the valid data, and storage a case may point the arguments at */
    double Fb[9], b1[2 * NB], b2[2 * NB], G[9], pt[2 * NB], buf[64];
    double q1b[2 * NB], q2b[2 * NB], eb[NB];
    int psb[NB];
    tvg_correct_options o;
    tvg_correct_result r;
} ccall;

static void ccall_setup(ccall *c, int method)
{
    sim_stereo s;
    int i;
    memset(c, 0, sizeof *c);
    setup(SIM_LATERAL, &s, c->Fb);
    memcpy(c->b1, s.p1, sizeof c->b1);
    memcpy(c->b2, s.p2, sizeof c->b2);
    c->F = c->Fb;
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = NB;
    c->method = method;
    c->opt = NULL;
    fill(c->q1b, 2 * NB);
    fill(c->q2b, 2 * NB);
    fill(c->eb, NB);
    for (i = 0; i < NB; i++)
        c->psb[i] = -9;
    c->q1 = c->q1b;
    c->q2 = c->q2b;
    c->sq_err = c->eb;
    c->ps = c->psb;
    tvg_correct_result_init(&c->r);
    c->r.max_iterations = -7;
    c->r.n_failed = c->r.n_exact = 77;
    c->res = &c->r;
    tvg_correct_options_init(&c->o);
}

static void c_valid(ccall *c)
{
    (void)c;
}
static void c_null_f(ccall *c)
{
    c->F = NULL;
}
static void c_null_p1(ccall *c)
{
    c->p1 = NULL;
}
static void c_null_p2(ccall *c)
{
    c->p2 = NULL;
}
static void c_null_q1(ccall *c)
{
    c->q1 = NULL;
}
static void c_null_q2(ccall *c)
{
    c->q2 = NULL;
}
static void c_zero_f(ccall *c)
{
    memset(c->G, 0, sizeof c->G);
    c->F = c->G;
}
static void c_nan_f(ccall *c)
{
    memcpy(c->G, c->Fb, sizeof c->G);
    c->G[4] = NAN;
    c->F = c->G;
}
static void c_inf_f(ccall *c)
{
    memcpy(c->G, c->Fb, sizeof c->G);
    c->G[7] = -INFINITY;
    c->F = c->G;
}
static void c_rank3_f(ccall *c)
{
    memcpy(c->G, c->Fb, sizeof c->G);
    c->G[0] += 0.1;
    c->F = c->G;
}
static void c_inf_point(ccall *c)
{
    memcpy(c->pt, c->b1, sizeof c->pt);
    c->pt[5] = INFINITY;
    c->p1 = c->pt;
}
static void c_nan_point(ccall *c)
{
    memcpy(c->pt, c->b2, sizeof c->pt);
    c->pt[0] = NAN;
    c->p2 = c->pt;
}
static void c_unknown_method(ccall *c)
{
    c->method = TVG_CORRECT_HARTLEY_STURM + 1;
}
static void c_negative_method(ccall *c)
{
    c->method = TVG_CORRECT_OPTIMAL - 1;
}
static void c_opt_size(ccall *c)
{
    c->o.struct_size = 4;
    c->opt = &c->o;
}
static void c_f0_negative(ccall *c)
{
    c->o.f0 = -1;
    c->opt = &c->o;
}
static void c_max_iter_zero(ccall *c)
{
    c->o.max_iter = 0;
    c->opt = &c->o;
}
static void c_tol_negative(ccall *c)
{
    c->o.tol = -1e-9;
    c->opt = &c->o;
}
static void c_res_size(ccall *c)
{
    c->r.struct_size = 8;
}
/* inputs p1 = buf[0..16), p2 = buf[16..32) */
static void c_inputs_in_buf(ccall *c)
{
    memcpy(c->buf, c->b1, sizeof c->b1);
    memcpy(c->buf + 16, c->b2, sizeof c->b2);
    c->p1 = c->buf;
    c->p2 = c->buf + 16;
}
static void c_q1_overlaps_p1(ccall *c)
{
    c_inputs_in_buf(c);
    c->q1 = c->buf + 1;
    c->q2 = c->buf + 32;
}
static void c_q1_overlaps_q2(ccall *c)
{
    c_inputs_in_buf(c);
    c->q1 = c->buf + 32;
    c->q2 = c->buf + 40;
}
static void c_sq_err_overlaps_q2(ccall *c)
{
    c->sq_err = c->q2 + 3;
}

static const struct {
    const char *name;
    void (*mutate)(ccall *);
    int want;
} CBAD[] = {
    {"valid arguments (control)", c_valid, TVG_OK},
    {"NULL F", c_null_f, TVG_EINVAL},
    {"NULL p1", c_null_p1, TVG_EINVAL},
    {"NULL p2", c_null_p2, TVG_EINVAL},
    {"NULL q1", c_null_q1, TVG_EINVAL},
    {"NULL q2", c_null_q2, TVG_EINVAL},
    {"zero F", c_zero_f, TVG_EINVAL},
    {"NaN in F", c_nan_f, TVG_EINVAL},
    {"-Inf in F", c_inf_f, TVG_EINVAL},
    {"rank-3 F", c_rank3_f, TVG_EINVAL},
    {"Inf point in image 1", c_inf_point, TVG_EINVAL},
    {"NaN point in image 2", c_nan_point, TVG_EINVAL},
    {"unknown method (HARTLEY_STURM + 1)", c_unknown_method, TVG_EINVAL},
    {"negative method (OPTIMAL - 1)", c_negative_method, TVG_EINVAL},
    {"options struct_size 4", c_opt_size, TVG_ESIZE},
    {"f0 = -1", c_f0_negative, TVG_EINVAL},
    {"max_iter = 0", c_max_iter_zero, TVG_EINVAL},
    {"tol < 0", c_tol_negative, TVG_EINVAL},
    {"result struct_size 8", c_res_size, TVG_ESIZE},
    {"q1 partly overlapping p1", c_q1_overlaps_p1, TVG_EINVAL},
    {"q1 and q2 overlapping", c_q1_overlaps_q2, TVG_EINVAL},
    {"sq_err overlapping q2", c_sq_err_overlaps_q2, TVG_EINVAL},
};
#define N_CBAD ((int)(sizeof CBAD / sizeof CBAD[0]))

/* Case _i with every method (the method cases replace it: the same call three times). */
START_TEST(test_bad_input)
{
    static ccall c, before;
    int m, st;
    for (m = 0; m < 3; m++) {
        ccall_setup(&c, CMETHODS[m]);
        CBAD[_i].mutate(&c);
        memcpy(&before, &c, sizeof c);
        st = tvg_correct_matches(c.F, c.p1, c.p2, c.n, c.method, c.opt, c.q1, c.q2, c.sq_err, c.ps,
                                 c.res);
        ck_assert_msg(st == CBAD[_i].want, "%s, method %d: status %d, want %d", CBAD[_i].name,
                      CMETHODS[m], st, CBAD[_i].want);
        if (st != TVG_OK)
            ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s, method %d: something written",
                          CBAD[_i].name, CMETHODS[m]);
    }
}
END_TEST

/* The cameras: tvg_triangulate_dlt, tvg_triangulate_optimal and tvg_fundamental_from_cameras
   from the lateral pair's cameras and first 8 points; each case applies to the functions that
   take what it changes. */
enum {
    T_DLT = 1,
    T_OPTIMAL = 2,
    T_FUNDAMENTAL = 4,
    T_POINTS = T_DLT | T_OPTIMAL,
    T_ALL = T_DLT | T_OPTIMAL | T_FUNDAMENTAL
};

typedef struct tcall {
    const double *P1, *P2, *p1, *p2;
    size_t n;
    int method;
    const tvg_correct_options *opt;
    double *X, *F, *sq_err;
    int *ps;
    /* the valid data, and storage a case may point the arguments at */
    double C1[12], C2[12], b1[2 * NB], b2[2 * NB], P[12], pt[2 * NB];
    double Xb[4 * NB], Fb[9], eb[NB];
    int psb[NB];
    tvg_correct_options o;
} tcall;

static void tcall_setup(tcall *c)
{
    sim_stereo s;
    int i;
    memset(c, 0, sizeof *c);
    sim_stereo_config(SIM_LATERAL, &s);
    memcpy(c->C1, s.P1, sizeof c->C1);
    memcpy(c->C2, s.P2, sizeof c->C2);
    memcpy(c->b1, s.p1, sizeof c->b1);
    memcpy(c->b2, s.p2, sizeof c->b2);
    c->P1 = c->C1;
    c->P2 = c->C2;
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = NB;
    c->method = TVG_CORRECT_OPTIMAL;
    c->opt = NULL;
    fill(c->Xb, 4 * NB);
    fill(c->Fb, 9);
    fill(c->eb, NB);
    for (i = 0; i < NB; i++)
        c->psb[i] = -9;
    c->X = c->Xb;
    c->F = c->Fb;
    c->sq_err = c->eb;
    c->ps = c->psb;
    tvg_correct_options_init(&c->o);
}

static void t_valid(tcall *c)
{
    (void)c;
}
static void t_rank2(const double *P, double *out)
{
    int i;
    memcpy(out, P, 12 * sizeof *out);
    for (i = 0; i < 4; i++)
        out[8 + i] = out[i] + out[4 + i];
}
static void t_rank2_p1(tcall *c)
{
    t_rank2(c->C1, c->P);
    c->P1 = c->P;
}
static void t_rank2_p2(tcall *c)
{
    t_rank2(c->C2, c->P);
    c->P2 = c->P;
}
static void t_same_centre(tcall *c)
{
    c->P2 = c->C1;
}
static void t_nan_p1(tcall *c)
{
    memcpy(c->P, c->C1, sizeof c->P);
    c->P[8] = NAN;
    c->P1 = c->P;
}
static void t_inf_p2(tcall *c)
{
    memcpy(c->P, c->C2, sizeof c->P);
    c->P[3] = INFINITY;
    c->P2 = c->P;
}
static void t_null_p1cam(tcall *c)
{
    c->P1 = NULL;
}
static void t_null_p2cam(tcall *c)
{
    c->P2 = NULL;
}
static void t_null_x(tcall *c)
{
    c->X = NULL;
}
static void t_null_f(tcall *c)
{
    c->F = NULL;
}
static void t_nan_point(tcall *c)
{
    memcpy(c->pt, c->b1, sizeof c->pt);
    c->pt[3] = NAN;
    c->p1 = c->pt;
}
static void t_inf_point(tcall *c)
{
    memcpy(c->pt, c->b2, sizeof c->pt);
    c->pt[10] = -INFINITY;
    c->p2 = c->pt;
}
static void t_unknown_method(tcall *c)
{
    c->method = TVG_CORRECT_HARTLEY_STURM + 5;
}
static void t_f0_nan(tcall *c)
{
    c->o.f0 = NAN;
    c->opt = &c->o;
}

static const struct {
    const char *name;
    void (*mutate)(tcall *);
    int want, entries;
} TBAD[] = {
    {"valid arguments (control)", t_valid, TVG_OK, T_ALL},
    {"P1 of rank 2", t_rank2_p1, TVG_EDEGENERATE, T_ALL},
    {"P2 of rank 2", t_rank2_p2, TVG_EDEGENERATE, T_ALL},
    {"P2 with the centre of P1", t_same_centre, TVG_EDEGENERATE, T_OPTIMAL | T_FUNDAMENTAL},
    {"NaN in P1", t_nan_p1, TVG_EINVAL, T_ALL},
    {"Inf in P2", t_inf_p2, TVG_EINVAL, T_ALL},
    {"NULL P1", t_null_p1cam, TVG_EINVAL, T_ALL},
    {"NULL P2", t_null_p2cam, TVG_EINVAL, T_ALL},
    {"NULL X", t_null_x, TVG_EINVAL, T_POINTS},
    {"NULL F", t_null_f, TVG_EINVAL, T_FUNDAMENTAL},
    {"NaN point in image 1", t_nan_point, TVG_EINVAL, T_POINTS},
    {"-Inf point in image 2", t_inf_point, TVG_EINVAL, T_POINTS},
    {"unknown method (HARTLEY_STURM + 5)", t_unknown_method, TVG_EINVAL, T_OPTIMAL},
    {"f0 = NaN", t_f0_nan, TVG_EINVAL, T_OPTIMAL},
};
#define N_TBAD ((int)(sizeof TBAD / sizeof TBAD[0]))

START_TEST(test_camera_bad_input)
{
    static const char *const fn[3] = {"tvg_triangulate_dlt", "tvg_triangulate_optimal",
                                      "tvg_fundamental_from_cameras"};
    static tcall c, before;
    int e, st;
    for (e = 0; e < 3; e++) {
        if (!(TBAD[_i].entries & (1 << e)))
            continue;
        tcall_setup(&c);
        TBAD[_i].mutate(&c);
        memcpy(&before, &c, sizeof c);
        if (e == 0)
            st = tvg_triangulate_dlt(c.P1, c.P2, c.p1, c.p2, c.n, c.X);
        else if (e == 1)
            st = tvg_triangulate_optimal(c.P1, c.P2, c.p1, c.p2, c.n, c.method, c.opt, c.X,
                                         c.sq_err, c.ps);
        else
            st = tvg_fundamental_from_cameras(c.P1, c.P2, c.F);
        ck_assert_msg(st == TBAD[_i].want, "%s, %s: status %d, want %d", fn[e], TBAD[_i].name, st,
                      TBAD[_i].want);
        if (st != TVG_OK)
            ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s, %s: something written", fn[e],
                          TBAD[_i].name);
    }
}
END_TEST

/* n = 0 is valid: nothing to do, the correction's result zeroed. */
START_TEST(test_zero_points)
{
    sim_stereo s;
    double F[9], X[32];
    tvg_correct_result res;
    setup(SIM_LATERAL, &s, F);
    fill(X, 32);
    tvg_correct_result_init(&res);
    res.max_iterations = 5;
    ck_assert_int_eq(tvg_correct_matches(F, s.p1, s.p2, 0, TVG_CORRECT_OPTIMAL, NULL, X, X + 8,
                                         NULL, NULL, &res),
                     TVG_OK);
    ck_assert_int_eq(res.max_iterations, 0);
    ck_assert_int_eq(tvg_triangulate_dlt(s.P1, s.P2, s.p1, s.p2, 0, X), TVG_OK);
    /* "as tvg_correct_matches": before the correction was shared internally this was TVG_EINVAL
       (the two halves of its empty scratch buffer compared equal as q1 and q2) */
    ck_assert_int_eq(tvg_triangulate_optimal(s.P1, s.P2, s.p1, s.p2, 0, TVG_CORRECT_OPTIMAL, NULL,
                                             X, NULL, NULL),
                     TVG_OK);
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
    tcase_add_loop_test(tc, test_bad_input, 0, N_CBAD);
    tcase_add_loop_test(tc, test_camera_bad_input, 0, N_TBAD);
    tcase_add_test(tc, test_zero_points);
    suite_add_tcase(s, tc);
    return s;
}
