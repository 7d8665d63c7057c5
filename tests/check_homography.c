/* SPDX-License-Identifier: MIT */
/* Homography: exact recovery, each formula against an independent evaluation, bad input. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "fns.h"
#include "homography_fit.h"
#include "hyperls.h"
#include "model_h.h"
#include "linalg.h"
#include "simd.h"
#include "small.h"

static const int METHODS[] = {TVG_HOMOGRAPHY_LS,      TVG_HOMOGRAPHY_DLT, TVG_HOMOGRAPHY_TAUBIN,
                              TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_FNS, TVG_HOMOGRAPHY_ONESTEP};
#define NMETHODS 6
#define MAXN 400

/* A random homography of moderate perspective and n points of [0, 800]^2 in front of both views. */
static void random_geometry(sim_rng *r, size_t n, double *p1, double *p2, double H[9])
{
    size_t i;
    H[0] = 1 + 0.4 * (sim_uniform(r) - 0.5);
    H[1] = 0.4 * (sim_uniform(r) - 0.5);
    H[2] = 200 * (sim_uniform(r) - 0.5);
    H[3] = 0.4 * (sim_uniform(r) - 0.5);
    H[4] = 1 + 0.4 * (sim_uniform(r) - 0.5);
    H[5] = 200 * (sim_uniform(r) - 0.5);
    H[6] = 8e-4 * (sim_uniform(r) - 0.5);
    H[7] = 8e-4 * (sim_uniform(r) - 0.5);
    H[8] = 1;
    for (i = 0; i < n; i++) {
        p1[2 * i] = 800 * sim_uniform(r);
        p1[2 * i + 1] = 800 * sim_uniform(r);
        sim_apply(H, p1[2 * i], p1[2 * i + 1], &p2[2 * i], &p2[2 * i + 1]);
    }
}

/* f0: the options' f0 (0: automatic). */
static void check_recovery(const double *p1, const double *p2, size_t n, const double Ht[9],
                           double f0, const char *what)
{
    double ct[9], ch[9], H[9], err;
    tvg_homography_options o;
    int m;
    tvg_homography_options_init(&o);
    o.f0 = f0;
    canon_h(Ht, ct);
    for (m = 0; m < NMETHODS; m++) {
        const int st = tvg_homography_estimate(p1, p2, n, METHODS[m], &o, H, NULL);
        ck_assert_msg(st == TVG_OK, "%s: method %d status %d", what, METHODS[m], st);
        canon_h(H, ch);
        ck_assert_msg(max_abs_diff(ch, ct, 9) <= 1e-9, "%s: method %d off by %g", what, METHODS[m],
                      max_abs_diff(ch, ct, 9));
        ck_assert_int_eq(tvg_homography_error(H, Ht, SIM_F0, &err), TVG_OK);
        ck_assert_msg(err <= 1e-9, "%s: method %d error %g", what, METHODS[m], err);
    }
}

START_TEST(test_noise_free_config_a_c)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], H[9];
    sim_config_A(p1, p2, H);
    check_recovery(p1, p2, SIM_N, H, SIM_F0, "config A");
    check_recovery(p1, p2, SIM_N, H, 0, "config A, automatic f0");
    sim_config_C(p1, p2, H);
    check_recovery(p1, p2, SIM_N, H, SIM_F0, "config C");
    check_recovery(p1, p2, SIM_N, H, 0, "config C, automatic f0");
}
END_TEST

START_TEST(test_noise_free_random)
{
    static const size_t sizes[] = {4, 5, 8, 30, 400};
    double p1[2 * MAXN], p2[2 * MAXN], H[9];
    sim_rng r;
    int t, k;
    sim_seed(&r, 11);
    for (t = 0; t < 10; t++)
        for (k = 0; k < 5; k++) {
            random_geometry(&r, sizes[k], p1, p2, H);
            /* At the papers' f0: the rounding of FNS's eigenproblem for n = 5 depends on f0
               (measured 1.2e-9 - 3.8e-9 at the automatic f0 ~ 900, 4e-10 at 1200). */
            check_recovery(p1, p2, sizes[k], H, SIM_F0, "random");
        }
}
END_TEST

/* Relative difference of two matrices, scaled by the larger entry. */
static double rel_diff(const double *a, const double *b, size_t n)
{
    return max_abs_diff(a, b, n) / fmax(max_abs(a, n), max_abs(b, n));
}

static void noisy_a(sim_rng *r, double *q1, double *q2, double sigma)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], H[9];
    sim_config_A(p1, p2, H);
    sim_noise(r, p1, q1, SIM_N, sigma);
    sim_noise(r, p2, q2, SIM_N, sigma);
}

START_TEST(test_moment_tables_match_literal_formulas)
{
    const double f0 = SIM_F0, f2 = f0 * f0, f4 = f2 * f2;
    double q1[2 * SIM_N], q2[2 * SIM_N], mom[TVG__NMOMENTS];
    double M[81], Mr[81], NT[81], NTr[81], G[81], Gp[81], C[81], Cr[81];
    sim_rng r;
    int i, j, trial;
    sim_seed(&r, 5);
    for (trial = 0; trial < 3; trial++) {
        if (trial < 2)
            noisy_a(&r, q1, q2, trial == 0 ? 1.0 : 3.0);
        else
            random_geometry(&r, 50, q1, q2, G); /* G is reused below as scratch */
        {
            const size_t n = trial < 2 ? SIM_N : 50;
            {
                static const double origin[4] = {0, 0, 0, 0};
                tvg__moments(q1, q2, n, f0, origin, mom);
            }
            tvg__moments_m(mom, M);
            tvg__moments_nt(mom, NT);
            ref_m(q1, q2, n, f0, Mr);
            ref_nt(q1, q2, n, f0, NTr);
            for (i = 0; i < 81; i++) {
                Mr[i] /= f4;
                NTr[i] /= f2;
            }
            ck_assert_msg(rel_diff(M, Mr, 81) < 1e-13, "M: %g", rel_diff(M, Mr, 81));
            ck_assert_msg(rel_diff(NT, NTr, 81) < 1e-13, "N_T: %g", rel_diff(NT, NTr, 81));
            /* The correction is linear in G: any symmetric G tests every table entry. */
            for (i = 0; i < 9; i++)
                for (j = i; j < 9; j++)
                    G[9 * i + j] = G[9 * j + i] = sim_uniform(&r) - 0.5;
            for (i = 0; i < 81; i++)
                Gp[i] = G[i] / f4;
            tvg__moments_correction(mom, G, C);
            ref_correction(q1, q2, n, f0, Gp, Cr);
            for (i = 0; i < 81; i++)
                Cr[i] /= f2;
            ck_assert_msg(rel_diff(C, Cr, 81) < 1e-12, "correction: %g", rel_diff(C, Cr, 81));
        }
    }
}
END_TEST

/* HyperLS and Taubin of the library against the same estimators assembled from the literal
   matrices (pixel units), solved by LAPACK directly. */
START_TEST(test_hyperls_taubin_against_literal)
{
    const double f0 = SIM_F0;
    double q1[2 * SIM_N], q2[2 * SIM_N], M[81], NT[81], G[81], C[81], N[81], h[9], H[9], hl[9];
    tvg_homography_options o;
    sim_rng r;
    int i, m;
    tvg_homography_options_init(&o);
    o.f0 = f0; /* the f0 of the literal matrices */
    sim_seed(&r, 21);
    noisy_a(&r, q1, q2, 2.0);
    ref_m(q1, q2, SIM_N, f0, M);
    ref_nt(q1, q2, SIM_N, f0, NT);
    for (i = 0; i < 81; i++) {
        M[i] /= SIM_N;
        NT[i] /= SIM_N;
    }
    ref_pinv9(M, 8, G);
    ref_correction(q1, q2, SIM_N, f0, G, C);
    for (m = 0; m < 2; m++) {
        const int method = m == 0 ? TVG_HOMOGRAPHY_TAUBIN : TVG_HOMOGRAPHY_HYPERLS;
        double dot = 0;
        for (i = 0; i < 81; i++)
            N[i] = NT[i] - (m == 1 ? C[i] / ((double)SIM_N * SIM_N) : 0.0);
        ck_assert_int_eq(tvg__sygv9_largest(N, M, h), TVG_OK);
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, method, &o, H, NULL), TVG_OK);
        tvg__h_to_normalised(H, f0, hl);
        for (i = 0; i < 9; i++)
            dot += h[i] * hl[i];
        ck_assert_msg(fabs(fabs(dot) - 1) < 1e-12, "method %d: |dot| = %.17g", method, dot);
    }
}
END_TEST

/* 2 (M - L) h is the gradient of J (SPEC.md section 1): central differences of the literal J. */
START_TEST(test_fns_gradient_finite_differences)
{
    const double f0 = SIM_F0, eps = 1e-6;
    double q1[2 * SIM_N], q2[2 * SIM_N], H[9], h[9], X[81], Mr[81], Lr[81], Xr[81], g[9], gfd[9];
    sim_rng r;
    int i, j;
    sim_seed(&r, 8);
    noisy_a(&r, q1, q2, 1.0);
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_LS, NULL, H, NULL),
                     TVG_OK);
    tvg__h_to_normalised(H, f0, h);
    for (i = 0; i < 9; i++) /* off the LS solution, so that the gradient is not small */
        h[i] += 1e-3 * (sim_uniform(&r) - 0.5);
    tvg__fns_accumulate(q1, q2, SIM_N, f0, h, 1, X, NULL, NULL);
    ref_fns_ml(q1, q2, SIM_N, f0, h, Mr, Lr);
    for (i = 0; i < 81; i++)
        Xr[i] = (Mr[i] - Lr[i]) / (f0 * f0);
    ck_assert_msg(rel_diff(X, Xr, 81) < 1e-10, "M - L: %g", rel_diff(X, Xr, 81));
    for (i = 0; i < 9; i++) {
        double hp[9], hm[9];
        memcpy(hp, h, sizeof hp);
        memcpy(hm, h, sizeof hm);
        hp[i] += eps;
        hm[i] -= eps;
        gfd[i] = (ref_fns_j(q1, q2, SIM_N, f0, hp) - ref_fns_j(q1, q2, SIM_N, f0, hm)) /
                 (2 * eps * f0 * f0);
        g[i] = 0;
        for (j = 0; j < 9; j++)
            g[i] += 2 * X[9 * i + j] * h[j];
    }
    ck_assert_msg(rel_diff(g, gfd, 9) < 1e-6, "gradient: %g", rel_diff(g, gfd, 9));
}
END_TEST

/* The KCR covariance equals the inverse Fisher information of the measurement model
   (x, y, x', y') = (xb, yb, H(xb, yb)) + noise, with the true points as nuisance parameters,
   computed here by numerical derivatives of the projection and a Schur complement. */
static void measure(const double hn[9], const double q[2], double f0, double out[4])
{
    const double z[3] = {q[0] / f0, q[1] / f0, 1};
    const double w = hn[6] * z[0] + hn[7] * z[1] + hn[8];
    out[0] = q[0];
    out[1] = q[1];
    out[2] = f0 * (hn[0] * z[0] + hn[1] * z[1] + hn[2]) / w;
    out[3] = f0 * (hn[3] * z[0] + hn[4] * z[1] + hn[5]) / w;
}

static void fisher_cov(const double *p1, size_t n, const double hn[9], double f0, double cov[81])
{
    double F[81] = {0};
    size_t a;
    int i, j, c;
    for (a = 0; a < n; a++) {
        double A[4][9], B[4][2], BtB[4], inv[4], m1[4], m2[4];
        for (j = 0; j < 11; j++) {
            double hp[9], hm[9], qp[2], qm[2];
            const double step = j < 9 ? 1e-7 : 1e-4;
            memcpy(hp, hn, sizeof hp);
            memcpy(hm, hn, sizeof hm);
            qp[0] = qm[0] = p1[2 * a];
            qp[1] = qm[1] = p1[2 * a + 1];
            if (j < 9) {
                hp[j] += step;
                hm[j] -= step;
            } else {
                qp[j - 9] += step;
                qm[j - 9] -= step;
            }
            measure(hp, qp, f0, m1);
            measure(hm, qm, f0, m2);
            for (c = 0; c < 4; c++) {
                const double d = (m1[c] - m2[c]) / (2 * step);
                if (j < 9)
                    A[c][j] = d;
                else
                    B[c][j - 9] = d;
            }
        }
        for (i = 0; i < 2; i++)
            for (j = 0; j < 2; j++) {
                BtB[2 * i + j] = 0;
                for (c = 0; c < 4; c++)
                    BtB[2 * i + j] += B[c][i] * B[c][j];
            }
        {
            const double det = BtB[0] * BtB[3] - BtB[1] * BtB[2];
            inv[0] = BtB[3] / det;
            inv[1] = -BtB[1] / det;
            inv[2] = -BtB[2] / det;
            inv[3] = BtB[0] / det;
        }
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                double s = 0, ab[2] = {0, 0}, ba[2] = {0, 0};
                int k, l;
                for (c = 0; c < 4; c++)
                    s += A[c][i] * A[c][j];
                for (k = 0; k < 2; k++)
                    for (c = 0; c < 4; c++) {
                        ab[k] += A[c][i] * B[c][k];
                        ba[k] += B[c][k] * A[c][j];
                    }
                for (k = 0; k < 2; k++)
                    for (l = 0; l < 2; l++)
                        s -= ab[k] * inv[2 * k + l] * ba[l];
                F[9 * i + j] += s;
            }
    }
    ref_pinv9(F, 8, cov); /* h is in the null space: scaling h does not move the points */
}

START_TEST(test_kcr_is_inverse_fisher_information)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], H[9], hn[9], cov[81], covf[81], rms, tr = 0;
    int cfg, i;
    for (cfg = 0; cfg < 2; cfg++) {
        if (cfg == 0)
            sim_config_A(p1, p2, H);
        else
            sim_config_C(p1, p2, H);
        ck_assert_int_eq(tvg_homography_kcr(p1, p2, SIM_N, H, SIM_F0, &rms, cov), TVG_OK);
        tvg__h_to_normalised(H, SIM_F0, hn);
        fisher_cov(p1, SIM_N, hn, SIM_F0, covf);
        ck_assert_msg(rel_diff(cov, covf, 81) < 1e-5, "config %d: %g", cfg,
                      rel_diff(cov, covf, 81));
        tr = 0;
        for (i = 0; i < 9; i++)
            tr += cov[10 * i];
        ck_assert(fabs(rms - sqrt(tr)) <= 1e-12 * rms);
    }
}
END_TEST

START_TEST(test_residual_is_sampson_distance)
{
    double q1[2 * SIM_N], q2[2 * SIM_N], p1[2 * SIM_N], p2[2 * SIM_N], H[9], hn[9];
    tvg_homography_options o;
    tvg_homography_result res;
    sim_rng r;
    sim_seed(&r, 3);
    noisy_a(&r, q1, q2, 1.5);
    tvg_homography_options_init(&o);
    o.f0 = SIM_F0; /* the f0 of the reference distance */
    tvg_homography_result_init(&res);
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_HYPERLS, &o, H, &res),
                     TVG_OK);
    tvg__h_to_normalised(H, SIM_F0, hn);
    ck_assert(fabs(res.residual_rms - sqrt(ref_fns_j(q1, q2, SIM_N, SIM_F0, hn) / SIM_N)) <
              1e-9 * res.residual_rms);
    ck_assert_int_eq(res.iterations, 0);
    /* Sampson distance of iid noise sigma on 4 coordinates against 2 constraints: ~ sigma sqrt 2 */
    ck_assert(res.residual_rms > 1.5 * 1.2 && res.residual_rms < 1.5 * 1.6);
    sim_config_A(p1, p2, H);
    ck_assert_int_eq(tvg_homography_estimate(p1, p2, SIM_N, TVG_HOMOGRAPHY_FNS, NULL, H, &res),
                     TVG_OK);
    ck_assert(res.residual_rms < 1e-9);
    ck_assert_int_ge(res.iterations, 1);
}
END_TEST

START_TEST(test_fns_options)
{
    static const int starts[4] = {TVG_HOMOGRAPHY_LS, TVG_HOMOGRAPHY_DLT, TVG_HOMOGRAPHY_TAUBIN,
                                  TVG_HOMOGRAPHY_HYPERLS};
    double q1[2 * SIM_N], q2[2 * SIM_N], H[9], H2[9];
    tvg_homography_options o;
    tvg_homography_result res;
    sim_rng r;
    int init;
    sim_seed(&r, 4);
    noisy_a(&r, q1, q2, 1.0);
    tvg_homography_options_init(&o);
    tvg_homography_result_init(&res);
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_FNS, &o, H, &res),
                     TVG_OK);
    /* Every start converges to the same ML solution. */
    for (init = 0; init < 4; init++) {
        double c1[9], c2[9];
        o.fns_init = starts[init];
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_FNS, &o, H2, NULL),
                         TVG_OK);
        canon_h(H, c1);
        canon_h(H2, c2);
        ck_assert_msg(max_abs_diff(c1, c2, 9) < 1e-9, "fns_init %d", starts[init]);
    }
    o.fns_init = TVG_HOMOGRAPHY_FNS;
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_FNS, &o, H2, NULL),
                     TVG_EINVAL);
    /* max_iter = 1 cannot converge: ENOCONVERGE, and H and res hold the last iterate. */
    tvg_homography_options_init(&o);
    o.max_iter = 1;
    o.tol = 0;
    memset(H2, 0, sizeof H2);
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_FNS, &o, H2, &res),
                     TVG_ENOCONVERGE);
    ck_assert_int_eq(res.iterations, 1);
    ck_assert(max_abs(H2, 9) > 0);
    /* ONESTEP is that same single step, with no convergence test. */
    ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_ONESTEP, NULL, H, &res),
                     TVG_OK);
    ck_assert_int_eq(res.iterations, 1);
    ck_assert(max_abs_diff(H, H2, 9) == 0);
}
END_TEST

/* The two eigen-solvers of the generalised problem agree; the rank-2 pseudo-inverse agrees with
   LAPACK's symmetric eigen-decomposition. */
START_TEST(test_linalg_fallbacks)
{
    double A[81], B[81], R[81], h1[9], h2[9], dot = 0;
    sim_rng r;
    int i, j, k, t;
    sim_seed(&r, 9);
    for (i = 0; i < 81; i++)
        R[i] = sim_uniform(&r) - 0.5;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            B[9 * i + j] = (i == j) ? 0.5 : 0;
            for (k = 0; k < 9; k++)
                B[9 * i + j] += R[9 * i + k] * R[9 * j + k];
            A[9 * i + j] = A[9 * j + i] = sim_uniform(&r) - 0.5;
        }
    for (i = 0; i < 9; i++)
        for (j = 0; j < i; j++)
            A[9 * i + j] = A[9 * j + i];
    ck_assert_int_eq(tvg__sygv9_largest(A, B, h1), TVG_OK);
    ck_assert_int_eq(tvg__ggev9_smallest(B, A, h2), TVG_OK);
    for (i = 0; i < 9; i++)
        dot += h1[i] * h2[i];
    ck_assert(fabs(fabs(dot) - 1) < 1e-10);
    for (t = 0; t < 200; t++) {
        double g[4][3], V[9] = {0}, W[9], Wr[9];
        const double third = t % 3 == 0 ? 0 : pow(10, -(double)(t % 12)); /* rank 2 .. 3 */
        for (k = 0; k < 4; k++)
            for (i = 0; i < 3; i++)
                g[k][i] = sim_uniform(&r) - 0.5;
        for (i = 0; i < 3; i++) /* the third vector mostly along the plane of the first two */
            g[2][i] = third * g[2][i] + g[0][i] - g[1][i];
        for (k = 0; k < 3; k++)
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++)
                    V[3 * i + j] += g[k][i] * g[k][j];
        {
            const double Vp[6] = {V[0], V[1], V[2], V[4], V[5], V[8]};
            double Wp[6];
            ck_assert_int_eq(tvg__sym3_pinv2(Vp, Wp), 1);
            W[0] = Wp[0];
            W[1] = W[3] = Wp[1];
            W[2] = W[6] = Wp[2];
            W[4] = Wp[3];
            W[5] = W[7] = Wp[4];
            W[8] = Wp[5];
        }
        ref_pinv2(V, Wr);
        ck_assert_msg(rel_diff(W, Wr, 9) < 1e-9, "t %d: %g", t, rel_diff(W, Wr, 9));
    }
}
END_TEST

/* ---- bad input: tables of cases, each its status and nothing written ------------------------- */
/* Each case starts from valid arguments (configuration A, every method, default options, an H
   and a result to write), changes one thing and names it; the first row is the unchanged
   control, which must succeed, so that each other row fails by its change alone. */
#define HSENT 12345.0

typedef struct hcall {
    const double *p1, *p2;
    size_t n;
    int method;
    const tvg_homography_options *opt;
    double *H;
    tvg_homography_result *res;
    /* the valid data, and storage a case may point the arguments at */
    double b1[2 * SIM_N], b2[2 * SIM_N], Ht[9];
    double q[2 * SIM_N], a1[2 * 12], a2[2 * 12], Hbuf[9];
    tvg_homography_options o;
    tvg_homography_result r;
} hcall;

static void hcall_setup(hcall *c, int method)
{
    int i;
    memset(c, 0, sizeof *c); /* padding too: the record is compared bytewise */
    sim_config_A(c->b1, c->b2, c->Ht);
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = SIM_N;
    c->method = method;
    c->opt = NULL;
    for (i = 0; i < 9; i++)
        c->Hbuf[i] = HSENT;
    c->H = c->Hbuf;
    tvg_homography_result_init(&c->r);
    c->r.iterations = -7;
    c->r.residual_rms = -7;
    c->res = &c->r;
    tvg_homography_options_init(&c->o);
}

static void h_valid(hcall *c)
{
    (void)c;
}
static void h_null_p1(hcall *c)
{
    c->p1 = NULL;
}
static void h_null_p2(hcall *c)
{
    c->p2 = NULL;
}
static void h_null_h(hcall *c)
{
    c->H = NULL;
}
static void h_n3(hcall *c)
{
    c->n = 3;
}
static void h_n0(hcall *c)
{
    c->n = 0;
}
static void h_nan(hcall *c)
{
    memcpy(c->q, c->b1, sizeof c->q);
    c->q[17] = NAN;
    c->p1 = c->q;
}
static void h_inf(hcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[17] = -INFINITY;
    c->p2 = c->q;
}
static void h_line(double *q)
{
    int i;
    for (i = 0; i < SIM_N; i++) {
        q[2 * i] = 3.0 * i;
        q[2 * i + 1] = 10.0 + 0.5 * i;
    }
}
static void h_collinear1(hcall *c)
{
    h_line(c->q);
    c->p1 = c->q;
}
static void h_collinear2(hcall *c)
{
    h_line(c->q);
    c->p2 = c->q;
}
static void h_coincident(hcall *c)
{
    int i;
    for (i = 0; i < SIM_N; i++) {
        c->q[2 * i] = 5;
        c->q[2 * i + 1] = 7;
    }
    c->p1 = c->p2 = c->q;
}
/* only three distinct correspondences (not collinear), each repeated: h is not determined */
static void h_three_distinct(hcall *c)
{
    int i;
    for (i = 0; i < 12; i++) {
        memcpy(c->a1 + 2 * i, c->b1 + 2 * (i % 3) * 13, 2 * sizeof(double));
        memcpy(c->a2 + 2 * i, c->b2 + 2 * (i % 3) * 13, 2 * sizeof(double));
    }
    c->p1 = c->a1;
    c->p2 = c->a2;
    c->n = 12;
}
static void h_unknown_method(hcall *c)
{
    c->method = TVG_HOMOGRAPHY_ONESTEP + 1;
}
static void h_negative_method(hcall *c)
{
    c->method = TVG_HOMOGRAPHY_LS - 1;
}
static void h_opt_size(hcall *c)
{
    c->o.struct_size = 8;
    c->opt = &c->o;
}
static void h_f0_negative(hcall *c)
{
    c->o.f0 = -1;
    c->opt = &c->o;
}
static void h_f0_nan(hcall *c)
{
    c->o.f0 = NAN;
    c->opt = &c->o;
}
static void h_f0_inf(hcall *c)
{
    c->o.f0 = INFINITY;
    c->opt = &c->o;
}
static void h_max_iter_zero(hcall *c)
{
    c->o.max_iter = 0;
    c->opt = &c->o;
}
static void h_tol_negative(hcall *c)
{
    c->o.tol = -1;
    c->opt = &c->o;
}
static void h_tol_nan(hcall *c)
{
    c->o.tol = NAN;
    c->opt = &c->o;
}
static void h_fns_init_fns(hcall *c)
{
    c->o.fns_init = TVG_HOMOGRAPHY_FNS;
    c->opt = &c->o;
}
static void h_fns_init_negative(hcall *c)
{
    c->o.fns_init = TVG_HOMOGRAPHY_LS - 1;
    c->opt = &c->o;
}
static void h_reserved(hcall *c)
{
    c->o.reserved = 1;
    c->opt = &c->o;
}
static void h_res_size(hcall *c)
{
    c->r.struct_size = 4;
}
/* Every field exists since the first release (0.1.0): a struct one field short is too small. */
static void h_one_field_short(hcall *c)
{
    c->o.struct_size = (uint32_t)offsetof(tvg_homography_options, reserved);
    c->opt = &c->o;
}

static const struct {
    const char *name;
    void (*mutate)(hcall *);
    int want;
} HBAD[] = {
    {"valid arguments (control)", h_valid, TVG_OK},
    {"NULL p1", h_null_p1, TVG_EINVAL},
    {"NULL p2", h_null_p2, TVG_EINVAL},
    {"NULL H", h_null_h, TVG_EINVAL},
    {"n = 3", h_n3, TVG_EINVAL},
    {"n = 0", h_n0, TVG_EINVAL},
    {"NaN in image 1", h_nan, TVG_EINVAL},
    {"-Inf in image 2", h_inf, TVG_EINVAL},
    {"collinear in image 1", h_collinear1, TVG_EDEGENERATE},
    {"collinear in image 2", h_collinear2, TVG_EDEGENERATE},
    {"all points coincide", h_coincident, TVG_EDEGENERATE},
    {"3 distinct correspondences", h_three_distinct, TVG_EDEGENERATE},
    {"unknown method (ONESTEP + 1)", h_unknown_method, TVG_EINVAL},
    {"negative method (LS - 1)", h_negative_method, TVG_EINVAL},
    {"options struct_size 8", h_opt_size, TVG_ESIZE},
    {"f0 = -1", h_f0_negative, TVG_EINVAL},
    {"f0 = NaN", h_f0_nan, TVG_EINVAL},
    {"f0 = Inf", h_f0_inf, TVG_EINVAL},
    {"max_iter = 0", h_max_iter_zero, TVG_EINVAL},
    {"tol < 0", h_tol_negative, TVG_EINVAL},
    {"tol = NaN", h_tol_nan, TVG_EINVAL},
    {"fns_init = FNS", h_fns_init_fns, TVG_EINVAL},
    {"fns_init = LS - 1", h_fns_init_negative, TVG_EINVAL},
    {"reserved = 1", h_reserved, TVG_EINVAL},
    {"result struct_size 4", h_res_size, TVG_ESIZE},
    {"options struct one field short", h_one_field_short, TVG_ESIZE},
};
#define N_HBAD ((int)(sizeof HBAD / sizeof HBAD[0]))

/* Row _i with every method (a row that sets the method makes the same call six times). A failing
   call must leave the whole call record (H, the result, every buffer an argument can point at)
   byte-identical. */
START_TEST(test_bad_input)
{
    static hcall c, before;
    int m, st;
    for (m = 0; m < NMETHODS; m++) {
        hcall_setup(&c, METHODS[m]);
        HBAD[_i].mutate(&c);
        memcpy(&before, &c, sizeof c);
        st = tvg_homography_estimate(c.p1, c.p2, c.n, c.method, c.opt, c.H, c.res);
        ck_assert_msg(st == HBAD[_i].want, "%s, method %d: status %d, want %d", HBAD[_i].name,
                      METHODS[m], st, HBAD[_i].want);
        if (st != TVG_OK)
            ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s, method %d: something written",
                          HBAD[_i].name, METHODS[m]);
    }
}
END_TEST

/* tvg_homography_kcr: the true points and H of configuration A, rms and cov to write. */
typedef struct kcall {
    const double *p1, *p2, *H;
    size_t n;
    double f0, *rms, *cov;
    double b1[2 * SIM_N], b2[2 * SIM_N], Ht[9], q[2 * SIM_N], G[9], out[82];
} kcall;

static void k_valid(kcall *c)
{
    (void)c;
}
static void k_null_p1(kcall *c)
{
    c->p1 = NULL;
}
static void k_null_p2(kcall *c)
{
    c->p2 = NULL;
}
static void k_null_h(kcall *c)
{
    c->H = NULL;
}
static void k_null_rms(kcall *c)
{
    c->rms = NULL;
}
static void k_n3(kcall *c)
{
    c->n = 3;
}
static void k_f0_zero(kcall *c)
{
    c->f0 = 0;
}
static void k_f0_nan(kcall *c)
{
    c->f0 = NAN;
}
static void k_zero_h(kcall *c)
{
    memset(c->G, 0, sizeof c->G);
    c->H = c->G;
}
static void k_nan_h(kcall *c)
{
    memcpy(c->G, c->Ht, sizeof c->G);
    c->G[4] = NAN;
    c->H = c->G;
}
static void k_inf_point(kcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[30] = INFINITY;
    c->p2 = c->q;
}
static void k_collinear(kcall *c)
{
    h_line(c->q);
    c->p1 = c->q;
}

static const struct {
    const char *name;
    void (*mutate)(kcall *);
    int want;
} KBAD[] = {
    {"valid arguments (control)", k_valid, TVG_OK},
    {"NULL p1", k_null_p1, TVG_EINVAL},
    {"NULL p2", k_null_p2, TVG_EINVAL},
    {"NULL H", k_null_h, TVG_EINVAL},
    {"NULL rms", k_null_rms, TVG_EINVAL},
    {"n = 3", k_n3, TVG_EINVAL},
    {"f0 = 0", k_f0_zero, TVG_EINVAL},
    {"f0 = NaN", k_f0_nan, TVG_EINVAL},
    {"zero H", k_zero_h, TVG_EINVAL},
    {"NaN in H", k_nan_h, TVG_EINVAL},
    {"Inf in image 2", k_inf_point, TVG_EINVAL},
    {"collinear in image 1", k_collinear, TVG_EDEGENERATE},
};
#define N_KBAD ((int)(sizeof KBAD / sizeof KBAD[0]))

START_TEST(test_kcr_bad_input)
{
    kcall c;
    int i, st;
    sim_config_A(c.b1, c.b2, c.Ht);
    c.p1 = c.b1;
    c.p2 = c.b2;
    c.H = c.Ht;
    c.n = SIM_N;
    c.f0 = SIM_F0;
    for (i = 0; i < 82; i++)
        c.out[i] = HSENT;
    c.rms = c.out;
    c.cov = c.out + 1;
    KBAD[_i].mutate(&c);
    st = tvg_homography_kcr(c.p1, c.p2, c.n, c.H, c.f0, c.rms, c.cov);
    ck_assert_msg(st == KBAD[_i].want, "kcr, %s: status %d, want %d", KBAD[_i].name, st,
                  KBAD[_i].want);
    if (st != TVG_OK)
        for (i = 0; i < 82; i++)
            ck_assert_msg(c.out[i] == HSENT, "kcr, %s: rms or cov written", KBAD[_i].name);
}
END_TEST

/* tvg_homography_error: the true H against itself (error 0), err to write. */
typedef struct ecall {
    const double *H, *Ht;
    double f0, *err;
    double b[9], G[9], errbuf;
} ecall;

static void e_valid(ecall *c)
{
    (void)c;
}
static void e_null_h(ecall *c)
{
    c->H = NULL;
}
static void e_null_ht(ecall *c)
{
    c->Ht = NULL;
}
static void e_null_err(ecall *c)
{
    c->err = NULL;
}
static void e_f0_negative(ecall *c)
{
    c->f0 = -1;
}
static void e_zero_h(ecall *c)
{
    memset(c->G, 0, sizeof c->G);
    c->H = c->G;
}
static void e_zero_ht(ecall *c)
{
    memset(c->G, 0, sizeof c->G);
    c->Ht = c->G;
}
static void e_nan_ht(ecall *c)
{
    memset(c->G, 0, sizeof c->G);
    c->G[0] = NAN;
    c->Ht = c->G;
}
static void e_inf_h(ecall *c)
{
    memcpy(c->G, c->b, sizeof c->G);
    c->G[8] = -INFINITY;
    c->H = c->G;
}

static const struct {
    const char *name;
    void (*mutate)(ecall *);
    int want;
} EBAD[] = {
    {"valid arguments (control)", e_valid, TVG_OK},
    {"NULL H", e_null_h, TVG_EINVAL},
    {"NULL H_true", e_null_ht, TVG_EINVAL},
    {"NULL err", e_null_err, TVG_EINVAL},
    {"f0 = -1", e_f0_negative, TVG_EINVAL},
    {"zero H", e_zero_h, TVG_EINVAL},
    {"zero H_true", e_zero_ht, TVG_EINVAL},
    {"NaN in H_true", e_nan_ht, TVG_EINVAL},
    {"-Inf in H", e_inf_h, TVG_EINVAL},
};
#define N_EBAD ((int)(sizeof EBAD / sizeof EBAD[0]))

START_TEST(test_error_bad_input)
{
    double p1[2 * SIM_N], p2[2 * SIM_N];
    ecall c;
    int st;
    sim_config_A(p1, p2, c.b);
    c.H = c.Ht = c.b;
    c.f0 = SIM_F0;
    c.errbuf = HSENT;
    c.err = &c.errbuf;
    EBAD[_i].mutate(&c);
    st = tvg_homography_error(c.H, c.Ht, c.f0, c.err);
    ck_assert_msg(st == EBAD[_i].want, "error, %s: status %d, want %d", EBAD[_i].name, st,
                  EBAD[_i].want);
    if (st == TVG_OK)
        ck_assert_msg(c.errbuf < 1e-15, "error, %s: %g for H against itself", EBAD[_i].name,
                      c.errbuf);
    else
        ck_assert_msg(c.errbuf == HSENT, "error, %s: err written", EBAD[_i].name);
}
END_TEST

START_TEST(test_error_measure)
{
    /* err = ||(I - hb hb^T) h|| on normalised unit vectors: independent of scale and sign, and
       equal to sin of the angle between h and hb. */
    double H[9], Ht[9], hn[9], hb[9], err, err2, dot = 0;
    int i;
    sim_h_pixels(SIM_HN, SIM_F0, Ht);
    for (i = 0; i < 9; i++)
        H[i] = Ht[i] * (1 + 1e-3 * (i - 4));
    ck_assert_int_eq(tvg_homography_error(H, Ht, SIM_F0, &err), TVG_OK);
    for (i = 0; i < 9; i++)
        H[i] *= -3.5;
    ck_assert_int_eq(tvg_homography_error(H, Ht, SIM_F0, &err2), TVG_OK);
    ck_assert(fabs(err - err2) < 1e-15);
    tvg__h_to_normalised(H, SIM_F0, hn);
    tvg__h_to_normalised(Ht, SIM_F0, hb);
    for (i = 0; i < 9; i++)
        dot += hn[i] * hb[i];
    ck_assert(fabs(err - sqrt(1 - dot * dot)) < 1e-12);
    ck_assert(err > 1e-4);
}
END_TEST

/* tvg__fns_warm stops on the predicted steps to come, so with predict_tol = tol it takes one
   iteration fewer than tvg__fns where the steps shrink geometrically, and tvg__fns from its
   iterate takes the iteration tvg__fns would have taken: the same H to the last bit. */
START_TEST(test_fns_warm_is_fns_one_iteration_early)
{
    double q1[2 * SIM_N], q2[2 * SIM_N], H[9], h0[9], ref[9], warm[9];
    const double f0 = 600;
    sim_rng r;
    int seed, early = 0;
    for (seed = 0; seed < 5; seed++) {
        int it_ref, it_warm, more = 0, predicted;
        sim_seed(&r, 40 + (uint64_t)seed);
        noisy_a(&r, q1, q2, 1.0);
        ck_assert_int_eq(tvg_homography_estimate(q1, q2, SIM_N, TVG_HOMOGRAPHY_LS, NULL, H, NULL),
                         TVG_OK);
        ck_assert(tvg__h_to_normalised(H, f0, h0));
        memcpy(ref, h0, sizeof h0);
        memcpy(warm, h0, sizeof h0);
        ck_assert_int_eq(tvg__fns(q1, q2, SIM_N, f0, 100, 1e-10, ref, &it_ref), TVG_OK);
        ck_assert_int_eq(tvg__fns_warm(q1, q2, SIM_N, f0, 100, 1e-10, 1e-10, warm, &it_warm,
                                       &predicted),
                         TVG_OK);
        if (predicted) {
            early++;
            ck_assert_int_eq(tvg__fns(q1, q2, SIM_N, f0, 100, 1e-10, warm, &more), TVG_OK);
            ck_assert_int_eq(more, 1);
        }
        ck_assert_int_eq(it_warm + more, it_ref);
        ck_assert_msg(memcmp(warm, ref, sizeof ref) == 0, "seed %d", seed);
    }
    ck_assert_int_gt(early, 0);
}
END_TEST

/* The homography model's fused scoring (tvg__model.score_block) is the MSAC of its residuals
   as the engine sums it, to the last bit: per block of 16, min(d2, ts2) summed alternately in two
   lanes, the lanes added, an odd block's missing partner counted at ts2 and taken out again;
   the count below ts2 and the flags of both thresholds. With one lane (src/simd.h without vector
   extensions, or -DTVG_NO_VECTOR) the model has none: the engine scores its residuals itself. */
START_TEST(test_fused_scoring_is_msac_of_the_residuals)
{
    enum { N = 203 };
    static const size_t lens[] = {1, 2, 3, 5, 15, 16, 17, 33, 64, 203};
    static double x1[2 * N], x2[2 * N], d2[N];
    const double h[9] = {1.02, 0.03, 0.01, -0.02, 0.97, 0.02, 0.05, -0.04, 1};
    const double ts2 = 2.5e-5, t2 = 1e-4;
    const tvg__model *model = &tvg__model_homography;
    sim_rng r;
    size_t i, li, off;
    sim_seed(&r, 77);
    for (i = 0; i < N; i++) {
        double w;
        x1[2 * i] = 2 * sim_uniform(&r) - 1;
        x1[2 * i + 1] = 2 * sim_uniform(&r) - 1;
        w = h[6] * x1[2 * i] + h[7] * x1[2 * i + 1] + h[8];
        x2[2 * i] = (h[0] * x1[2 * i] + h[1] * x1[2 * i + 1] + h[2]) / w + 0.01 * sim_gauss(&r);
        x2[2 * i + 1] = (h[3] * x1[2 * i] + h[4] * x1[2 * i + 1] + h[5]) / w + 0.01 * sim_gauss(&r);
    }
#if TVG__LANES == 1
    ck_assert(model->score_block == NULL);
    return;
#endif
    ck_assert(model->score_block != NULL);
    for (li = 0; li < sizeof lens / sizeof lens[0]; li++)
        for (off = 0; off + lens[li] <= N; off += 37) {
            const size_t len = lens[li];
            double cost[N / 16 + 1];
            size_t count[N / 16 + 1], b, k;
            unsigned char mask[N];
            model->residuals(h, x1 + 2 * off, x2 + 2 * off, len, d2);
            model->score_block(h, x1 + 2 * off, x2 + 2 * off, len, 16, ts2, t2, mask, cost, count);
            for (b = 0; 16 * b < len; b++) {
                const size_t m = len - 16 * b < 16 ? len - 16 * b : 16;
                double lane[2] = {0, 0};
                size_t in = 0;
                for (k = 0; k < m; k++) {
                    const double d = d2[16 * b + k];
                    lane[k % 2] += d < ts2 ? d : ts2;
                    in += d < ts2;
                    ck_assert_int_eq(mask[16 * b + k], (d < ts2) | (d < t2) << 1);
                }
                if (m % 2)
                    lane[1] += ts2;
                ck_assert_uint_eq(count[b], in);
                ck_assert_msg(cost[b] == lane[0] + lane[1] - (double)(m % 2) * ts2,
                              "len %zu block %zu", len, b);
            }
        }
}
END_TEST

Suite *homography_suite(void)
{
    Suite *s = suite_create("homography");
    TCase *tc = tcase_create("homography");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_noise_free_config_a_c);
    tcase_add_test(tc, test_noise_free_random);
    tcase_add_test(tc, test_moment_tables_match_literal_formulas);
    tcase_add_test(tc, test_hyperls_taubin_against_literal);
    tcase_add_test(tc, test_fns_gradient_finite_differences);
    tcase_add_test(tc, test_kcr_is_inverse_fisher_information);
    tcase_add_test(tc, test_residual_is_sampson_distance);
    tcase_add_test(tc, test_fns_options);
    tcase_add_test(tc, test_fns_warm_is_fns_one_iteration_early);
    tcase_add_test(tc, test_fused_scoring_is_msac_of_the_residuals);
    tcase_add_test(tc, test_linalg_fallbacks);
    tcase_add_loop_test(tc, test_bad_input, 0, N_HBAD);
    tcase_add_loop_test(tc, test_kcr_bad_input, 0, N_KBAD);
    tcase_add_loop_test(tc, test_error_bad_input, 0, N_EBAD);
    tcase_add_test(tc, test_error_measure);
    suite_add_tcase(s, tc);
    return s;
}
