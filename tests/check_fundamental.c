/* SPDX-License-Identifier: MIT */
/* Fundamental matrix: exact recovery, each method against the literal reference of
   tests/ref_fundamental.c, ML against an independent minimiser, the KCR bound against a numerical
   Fisher information, the error measure, the Sampson cost, bad input. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmatrix.h"
#include "scale.h"
#include "small.h"
#include "testutil.h"

#define NMETH 5
#define MAXN 200
#define FSENT -7.25 /* a sentinel no call writes */

static const int FMETHODS[NMETH] = {TVG_FUNDAMENTAL_8POINT, TVG_FUNDAMENTAL_LS,
                                    TVG_FUNDAMENTAL_TAUBIN, TVG_FUNDAMENTAL_HYPERLS,
                                    TVG_FUNDAMENTAL_ML};

static double rel_diff9(const double *a, const double *b)
{
    return max_abs_diff(a, b, 9) / fmax(max_abs(a, 9), max_abs(b, 9));
}

/* Unit norm, entry of largest magnitude positive: written here again, not taken from src/. */
static void canon_f(const double F[9], double out[9])
{
    double s = 0, big = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += F[i] * F[i];
    s = sqrt(s);
    for (i = 0; i < 9; i++)
        if (fabs(F[i]) > fabs(big))
            big = F[i];
    for (i = 0; i < 9; i++)
        out[i] = (big < 0 ? -F[i] : F[i]) / s;
}

/* Unit f0-normalised t of a pixel F, t = vec(D F D) / |.|, canonical sign. */
static void normalised(const double F[9], double f0, double t[9])
{
    const double d[3] = {f0, f0, 1};
    double G[9];
    int i;
    for (i = 0; i < 9; i++)
        G[i] = F[i] * d[i / 3] * d[i % 3];
    canon_f(G, t);
}

static void pixel_of(const double t[9], double f0, double F[9])
{
    const double d[3] = {f0, f0, 1};
    double G[9];
    int i;
    for (i = 0; i < 9; i++)
        G[i] = t[i] / (d[i / 3] * d[i % 3]);
    canon_f(G, F);
}

/* The properties every returned F has: rank 2 (sigma_3 <= 1e-12 sigma_1), unit norm, sign. */
static void check_form(const double F[9], const char *what)
{
    double a[9], s[3], sup[2], U[1], Vt[1], nrm = 0, big = 0;
    int i;
    memcpy(a, F, sizeof a);
    LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', 3, 3, a, 3, s, U, 1, Vt, 1, sup);
    ck_assert_msg(s[2] <= 1e-12 * s[0], "%s: sigma3 / sigma1 = %g", what, s[2] / s[0]);
    for (i = 0; i < 9; i++) {
        nrm += F[i] * F[i];
        if (fabs(F[i]) > fabs(big))
            big = F[i];
    }
    ck_assert_msg(fabs(sqrt(nrm) - 1) <= 1e-14, "%s: norm %.17g", what, sqrt(nrm));
    ck_assert_msg(big > 0, "%s: largest entry negative", what);
}

static void noisy_scene(int scene, uint64_t seed, size_t n, double sigma, double *q1, double *q2,
                        double Ft[9])
{
    double p1[2 * MAXN], p2[2 * MAXN];
    sim_fscene s;
    sim_rng r;
    sim_fscene_config(scene, &s);
    sim_seed(&r, seed);
    sim_fscene_points(&s, &r, n, p1, p2);
    sim_noise(&r, p1, q1, n, sigma);
    sim_noise(&r, p2, q2, n, sigma);
    memcpy(Ft, s.F, 9 * sizeof *Ft);
}

/* lambda_max / (lambda_2 - lambda_1) of M = sum xi xi^T: rounding of relative size eps in M moves
   its smallest eigenvector, and the estimates built on it, by about eps times this. */
static double eigen_sensitivity(const double *p1, const double *p2, size_t n, double f0)
{
    double M[81] = {0}, xi[9], w[9];
    size_t a;
    int i;
    for (a = 0; a < n; a++) {
        reff_xi(p1 + 2 * a, p2 + 2 * a, f0, xi);
        for (i = 0; i < 81; i++)
            M[i] += xi[i / 9] * xi[i % 9];
    }
    LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 9, M, 9, w);
    return w[8] / (w[1] - w[0]);
}

/* Exact data are recovered up to the rounding the eigenproblem amplifies: 1e-9, or 10 eps times
   the sensitivity of M's null vector where that is larger (only 8 points of the shallow scene:
   sensitivity 6e8, where the rounding of a different LAPACK/BLAS or of valgrind's arithmetic gave
   1.1e-9 to 1.3e-9). */
START_TEST(test_noise_free_recovery)
{
    static const size_t sizes[] = {8, 9, 30, 200};
    double p1[2 * MAXN], p2[2 * MAXN], Ft[9], F[9], c[9], err, tol;
    char what[96];
    int scene, k, m, st;
    for (scene = 0; scene < 3; scene++)
        for (k = 0; k < 4; k++) {
            noisy_scene(scene, 40 + (uint64_t)k, sizes[k], 0.0, p1, p2, Ft);
            tol = fmax(1e-9,
                       10 * 2.220446049250313e-16 * eigen_sensitivity(p1, p2, sizes[k], 600.0));
            for (m = 0; m < NMETH; m++) {
                snprintf(what, sizeof what, "scene %d, n %zu, method %d", scene, sizes[k],
                         FMETHODS[m]);
                st = tvg_fundamental_estimate(p1, p2, sizes[k], FMETHODS[m], NULL, F, NULL);
                ck_assert_msg(st == TVG_OK, "%s: status %d", what, st);
                check_form(F, what);
                canon_f(Ft, c);
                ck_assert_msg(rel_diff9(F, c) <= tol, "%s: off by %g (tol %g)", what,
                              rel_diff9(F, c), tol);
                ck_assert_int_eq(tvg_fundamental_error(F, Ft, 600.0, &err), TVG_OK);
                ck_assert_msg(err <= tol, "%s: error %g (tol %g)", what, err, tol);
            }
        }
}
END_TEST

/* LS, Taubin and HyperLS, each with the rank-2 correction, and the 8-point algorithm equal the
   literal references. The two sides solve the same eigenproblems in different coordinates and
   by different algorithms (pixel xi with f0 and dsygv there, normalised Kronecker form and a
   refined generalised eigenvector here), so they agree to the rounding the eigenproblem allows:
   1000 eps times its sensitivity (1e-9 in the converging scene, 1e-6 in the shallow one), and
   the 8-point estimates to 1e-9. */
START_TEST(test_methods_match_reference)
{
    static const double sigmas[] = {0.5, 2.0};
    double q1[2 * MAXN], q2[2 * MAXN], Ft[9], F[9], R[9], t[9], worst = 0;
    int scene, k, m, trial;
    for (scene = 0; scene < 3; scene++)
        for (k = 0; k < 2; k++)
            for (trial = 0; trial < 3; trial++) {
                const double f0 = 600.0;
                tvg_fundamental_options o;
                tvg_fundamental_options_init(&o);
                o.f0 = f0;
                noisy_scene(scene, 100 + 10 * (uint64_t)trial + (uint64_t)k, 60, sigmas[k], q1, q2,
                            Ft);
                const double tol = 1000 * 2.220446049250313e-16 * eigen_sensitivity(q1, q2, 60, f0);
                for (m = 0; m < 4; m++) {
                    double d;
                    ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 60, FMETHODS[m], &o, F, NULL),
                                     TVG_OK);
                    if (FMETHODS[m] == TVG_FUNDAMENTAL_8POINT)
                        reff_8point(q1, q2, 60, R);
                    else {
                        reff_algebraic(q1, q2, 60, f0, FMETHODS[m], t);
                        reff_rank2(q1, q2, 60, f0, t);
                        pixel_of(t, f0, R);
                    }
                    canon_f(R, R);
                    d = rel_diff9(F, R);
                    worst = fmax(worst, d / (m == 0 ? 1e-9 : tol));
                    ck_assert_msg(d <= (m == 0 ? 1e-9 : tol),
                                  "scene %d sigma %g method %d: off by %g, tolerance %g", scene,
                                  sigmas[k], FMETHODS[m], d, tol);
                }
            }
    printf("fundamental: methods against the reference, worst difference %.2g of its tolerance\n",
           worst);
}
END_TEST

/* ML's J never above the lowest minimum an independent minimiser finds from three other starts
   (the true F, the reference HyperLS + correction, the reference 8-point estimate), and never
   above the J of any other method's estimate. The shallow scene has many minima of J: there
   only sigma = 0.5 px, and test_ml_global_in_shallow_scene for 1 and 2 px.
   Under make sanitize / make valgrind (memcheck_run) the first trial of each case only: the
   literal reference minimiser makes this the slowest test there. */
START_TEST(test_ml_at_reference_minimum)
{
    static const double sigmas[] = {0.5, 1.0, 2.0};
    double q1[2 * MAXN], q2[2 * MAXN], Ft[9], F[9], t[9], s[9], u[9], worst = -1;
    int scene, k, trial, m;
    for (scene = 0; scene < 3; scene++)
        for (k = 0; k < (scene == SIM_F_SHALLOW ? 1 : 3); k++)
            for (trial = 0; trial < (memcheck_run() ? 1 : 4); trial++) {
                const double f0 = 600.0;
                tvg_fundamental_options o;
                tvg_fundamental_result res;
                double Jref = HUGE_VAL, J;
                tvg_fundamental_options_init(&o);
                tvg_fundamental_result_init(&res);
                o.f0 = f0;
                noisy_scene(scene, 300 + 10 * (uint64_t)trial + (uint64_t)k, 100, sigmas[k], q1, q2,
                            Ft);
                ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 100, TVG_FUNDAMENTAL_ML, &o, F,
                                                          &res),
                                 TVG_OK);
                normalised(F, f0, u);
                J = reff_j(q1, q2, 100, f0, u);
                ck_assert_msg(fabs(J - res.cost) <= 1e-10 * J, "cost %.17g, J %.17g", res.cost, J);
                normalised(Ft, f0, s);
                Jref = fmin(Jref, reff_ml(q1, q2, 100, f0, s, t));
                reff_algebraic(q1, q2, 100, f0, TVG_FUNDAMENTAL_HYPERLS, s);
                reff_rank2(q1, q2, 100, f0, s);
                Jref = fmin(Jref, reff_ml(q1, q2, 100, f0, s, t));
                reff_8point(q1, q2, 100, F);
                normalised(F, f0, s);
                Jref = fmin(Jref, reff_ml(q1, q2, 100, f0, s, t));
                worst = fmax(worst, J / Jref - 1);
                ck_assert_msg(J <= Jref * (1 + 1e-9),
                              "scene %d sigma %g trial %d: J %.17g, ref %.17g", scene, sigmas[k],
                              trial, J, Jref);
                for (m = 0; m < 4; m++) {
                    double Jm;
                    tvg_fundamental_estimate(q1, q2, 100, FMETHODS[m], &o, F, NULL);
                    normalised(F, f0, s);
                    Jm = reff_j(q1, q2, 100, f0, s);
                    ck_assert_msg(J <= Jm * (1 + 1e-12), "method %d: J %.17g below ML %.17g",
                                  FMETHODS[m], Jm, J);
                }
            }
    printf("fundamental: ML J / lowest reference minimum - 1 at most %.2g\n", worst);
}
END_TEST

/* The shallow scene at sigma 1 and 2 px, where J has many local minima (a dip at every pair:
   SPEC section 8): ML's J never above the lowest minimum of an independent global search
   (tests/ref_fundamental.c: the profile over the epipole of image 1, scanned and refined by
   Nelder-Mead; the library searches that of image 2 on a spiral, with dips at every x1 by the
   transposed problem, and refines by Levenberg-Marquardt), 40
   fixed seeds each. The first trial of each sigma under make sanitize / make valgrind. */
START_TEST(test_ml_global_in_shallow_scene)
{
    static const double sigmas[] = {1.0, 2.0};
    double q1[2 * MAXN], q2[2 * MAXN], Ft[9], F[9], t[9], u[9], worst = -1, below = 0;
    int k, trial, lower = 0;
    for (k = 0; k < 2; k++)
        for (trial = 0; trial < (memcheck_run() ? 1 : 40); trial++) {
            const double f0 = 600.0;
            tvg_fundamental_options o;
            tvg_fundamental_result res;
            double J, Jref;
            tvg_fundamental_options_init(&o);
            tvg_fundamental_result_init(&res);
            o.f0 = f0;
            noisy_scene(SIM_F_SHALLOW, 500 + 100 * (uint64_t)k + (uint64_t)trial, 100, sigmas[k],
                        q1, q2, Ft);
            ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 100, TVG_FUNDAMENTAL_ML, &o, F, &res),
                             TVG_OK);
            normalised(F, f0, u);
            J = reff_j(q1, q2, 100, f0, u);
            Jref = reff_ml_global(q1, q2, 100, f0, t);
            worst = fmax(worst, J / Jref - 1);
            if (J < Jref * (1 - 1e-9)) {
                lower++;
                below = fmax(below, 1 - J / Jref);
            }
            ck_assert_msg(J <= Jref * (1 + 1e-9), "sigma %g trial %d: J %.17g, global ref %.17g",
                          sigmas[k], trial, J, Jref);
        }
    printf("fundamental: shallow scene, sigma 1 and 2: ML J / global reference minimum - 1 at most "
           "%.2g; below it in %d trials (by up to %.2g)\n",
           worst, lower, below);
}
END_TEST

/* ---- KCR against a numerical Fisher information ------------------------------------------ */
/* The measurement model: F = [c_i, c_j, a c_i + b c_j] in normalised coordinates (8 parameters
   p), the cameras P1 = [I | 0], P2 = [[e2]x F | e2] with e2 = c_i x c_j (the left null vector),
   and per pair a 3-D point X = (X0, X1, 1, X3) (nuisance); the measurement is the four pixel
   coordinates of its projections. The Fisher information of p with the nuisance eliminated (Schur
   complement, numerical derivatives), mapped to the unit theta by its Jacobian, is the bound. */
static void fisher_theta(const double p[8], double t[9])
{
    int r;
    for (r = 0; r < 3; r++) {
        t[3 * r] = p[r];
        t[3 * r + 1] = p[3 + r];
        t[3 * r + 2] = p[6] * p[r] + p[7] * p[3 + r];
    }
}

static void fisher_measure(const double p[8], const double X[3], double f0, double m[4])
{
    double t[9], e[3], P2[12], x[3], ex[9];
    const double c0[3] = {p[0], p[1], p[2]}, c1[3] = {p[3], p[4], p[5]};
    int i, j;
    fisher_theta(p, t);
    e[0] = c0[1] * c1[2] - c0[2] * c1[1];
    e[1] = c0[2] * c1[0] - c0[0] * c1[2];
    e[2] = c0[0] * c1[1] - c0[1] * c1[0];
    ex[0] = 0, ex[1] = -e[2], ex[2] = e[1], ex[3] = e[2], ex[4] = 0, ex[5] = -e[0];
    ex[6] = -e[1], ex[7] = e[0], ex[8] = 0;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            P2[4 * i + j] = ex[3 * i] * t[j] + ex[3 * i + 1] * t[3 + j] + ex[3 * i + 2] * t[6 + j];
        P2[4 * i + 3] = e[i];
    }
    m[0] = f0 * X[0];
    m[1] = f0 * X[1];
    for (i = 0; i < 3; i++)
        x[i] = P2[4 * i] * X[0] + P2[4 * i + 1] * X[1] + P2[4 * i + 2] + P2[4 * i + 3] * X[2];
    m[2] = f0 * x[0] / x[2];
    m[3] = f0 * x[1] / x[2];
}

/* X of the true pair: X0, X1 from image 1, and X3 such that P2 X = [e2]x F u1 + X3 e2 ~ u2 (least
   squares of u2 x (.) = 0). */
static void fisher_point(const double p[8], const double a[2], const double b[2], double f0,
                         double X[3])
{
    const double u2[3] = {b[0] / f0, b[1] / f0, 1};
    double t[9], e[3], Fu[3], xa[3], ca[3], cb[3], num = 0, den = 0;
    int i;
    X[0] = a[0] / f0;
    X[1] = a[1] / f0;
    fisher_theta(p, t);
    e[0] = p[1] * p[5] - p[2] * p[4];
    e[1] = p[2] * p[3] - p[0] * p[5];
    e[2] = p[0] * p[4] - p[1] * p[3];
    for (i = 0; i < 3; i++)
        Fu[i] = t[3 * i] * X[0] + t[3 * i + 1] * X[1] + t[3 * i + 2];
    xa[0] = e[1] * Fu[2] - e[2] * Fu[1];
    xa[1] = e[2] * Fu[0] - e[0] * Fu[2];
    xa[2] = e[0] * Fu[1] - e[1] * Fu[0];
    ca[0] = u2[1] * xa[2] - u2[2] * xa[1];
    ca[1] = u2[2] * xa[0] - u2[0] * xa[2];
    ca[2] = u2[0] * xa[1] - u2[1] * xa[0];
    cb[0] = u2[1] * e[2] - u2[2] * e[1];
    cb[1] = u2[2] * e[0] - u2[0] * e[2];
    cb[2] = u2[0] * e[1] - u2[1] * e[0];
    for (i = 0; i < 3; i++) {
        num += ca[i] * cb[i];
        den += cb[i] * cb[i];
    }
    X[2] = -num / den;
}

static void fisher_cov_f(const double *p1, const double *p2, size_t n, const double t0[9],
                         double f0, double cov[81])
{
    double p[8], Fi[64] = {0}, Fp[64], Jt[9][8], tp[9], tm[9];
    size_t a;
    int i, j, c, k, l;
    /* t0 with its third column dependent: t0 v = 0, v the right null vector */
    {
        double A[9], sv[3], U[9], Vt[9], sup[2];
        memcpy(A, t0, sizeof A);
        LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'A', 'A', 3, 3, A, 3, sv, U, 3, Vt, 3, sup);
        for (i = 0; i < 3; i++) {
            p[i] = t0[3 * i];
            p[3 + i] = t0[3 * i + 1];
        }
        p[6] = -Vt[6] / Vt[8];
        p[7] = -Vt[7] / Vt[8];
    }
    for (a = 0; a < n; a++) {
        double X[3], A[4][8], B[4][3], BtB[9], inv[9], m1[4], m2[4];
        fisher_point(p, p1 + 2 * a, p2 + 2 * a, f0, X);
        for (j = 0; j < 11; j++) {
            double pp[8], pm[8], Xp[3], Xm[3];
            const double step = 1e-6;
            memcpy(pp, p, sizeof pp);
            memcpy(pm, p, sizeof pm);
            memcpy(Xp, X, sizeof Xp);
            memcpy(Xm, X, sizeof Xm);
            if (j < 8) {
                pp[j] += step;
                pm[j] -= step;
            } else {
                Xp[j - 8] += step;
                Xm[j - 8] -= step;
            }
            fisher_measure(pp, Xp, f0, m1);
            fisher_measure(pm, Xm, f0, m2);
            for (c = 0; c < 4; c++) {
                const double d = (m1[c] - m2[c]) / (2 * step);
                if (j < 8)
                    A[c][j] = d;
                else
                    B[c][j - 8] = d;
            }
        }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                BtB[3 * i + j] = 0;
                for (c = 0; c < 4; c++)
                    BtB[3 * i + j] += B[c][i] * B[c][j];
            }
        sim_inv3(BtB, inv);
        for (i = 0; i < 8; i++)
            for (j = 0; j < 8; j++) {
                double v = 0, ab[3] = {0, 0, 0}, ba[3] = {0, 0, 0};
                for (c = 0; c < 4; c++)
                    v += A[c][i] * A[c][j];
                for (k = 0; k < 3; k++)
                    for (c = 0; c < 4; c++) {
                        ab[k] += A[c][i] * B[c][k];
                        ba[k] += B[c][k] * A[c][j];
                    }
                for (k = 0; k < 3; k++)
                    for (l = 0; l < 3; l++)
                        v -= ab[k] * inv[3 * k + l] * ba[l];
                Fi[8 * i + j] += v;
            }
    }
    { /* Fp = pinv of rank 7 (the scale of p is a gauge) */
        double w[8], Z[64];
        memcpy(Z, Fi, sizeof Z);
        LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 8, Z, 8, w);
        memset(Fp, 0, sizeof Fp);
        for (k = 1; k < 8; k++)
            for (i = 0; i < 8; i++)
                for (j = 0; j < 8; j++)
                    Fp[8 * i + j] += Z[8 * i + k] * Z[8 * j + k] / w[k];
    }
    for (j = 0; j < 8; j++) { /* Jacobian of the unit theta */
        double pp[8], pm[8], np = 0, nm = 0;
        const double step = 1e-6;
        memcpy(pp, p, sizeof pp);
        memcpy(pm, p, sizeof pm);
        pp[j] += step;
        pm[j] -= step;
        fisher_theta(pp, tp);
        fisher_theta(pm, tm);
        for (i = 0; i < 9; i++) {
            np += tp[i] * tp[i];
            nm += tm[i] * tm[i];
        }
        for (i = 0; i < 9; i++)
            Jt[i][j] = (tp[i] / sqrt(np) - tm[i] / sqrt(nm)) / (2 * step);
    }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double v = 0;
            for (k = 0; k < 8; k++)
                for (l = 0; l < 8; l++)
                    v += Jt[i][k] * Fp[8 * k + l] * Jt[j][l];
            cov[9 * i + j] = v;
        }
}

START_TEST(test_kcr_is_inverse_fisher_information)
{
    double p1[2 * MAXN], p2[2 * MAXN], Ft[9], t[9], cov[81], covf[81], rms, tr = 0;
    int scene, i;
    for (scene = 0; scene < 3; scene++) {
        noisy_scene(scene, 7, 50, 0.0, p1, p2, Ft);
        ck_assert_int_eq(tvg_fundamental_kcr(p1, p2, 50, Ft, 600.0, &rms, cov), TVG_OK);
        normalised(Ft, 600.0, t);
        /* the Fisher side wants the third column dependent: every scene's F has F[:, 2] large */
        fisher_cov_f(p1, p2, 50, t, 600.0, covf);
        ck_assert_msg(max_abs_diff(cov, covf, 81) < 1e-5 * max_abs(cov, 81), "scene %d: %g", scene,
                      max_abs_diff(cov, covf, 81) / max_abs(cov, 81));
        tr = 0;
        for (i = 0; i < 9; i++)
            tr += cov[10 * i];
        ck_assert(fabs(rms - sqrt(tr)) <= 1e-12 * rms);
    }
}
END_TEST

/* err = ||(I - tb tb^T) t||: 0 for the truth at any scale and sign, sin(a) for t rotated by a
   away from tb, and symmetric in the sign of F. */
START_TEST(test_error_measure)
{
    double Ft[9], tb[9], v[9], t[9], F[9], G[9], err, dot = 0, nv = 0;
    const double f0 = 600.0, ang = 0.01;
    sim_fscene s;
    int i;
    sim_fscene_config(SIM_F_FORWARD, &s);
    memcpy(Ft, s.F, sizeof Ft);
    normalised(Ft, f0, tb);
    for (i = 0; i < 9; i++)
        G[i] = -3.5 * Ft[i];
    ck_assert_int_eq(tvg_fundamental_error(G, Ft, f0, &err), TVG_OK);
    ck_assert(err <= 1e-15);
    for (i = 0; i < 9; i++) /* v = e_0 orthogonalised against tb */
        v[i] = (i == 0) - tb[0] * tb[i];
    for (i = 0; i < 9; i++)
        nv += v[i] * v[i];
    for (i = 0; i < 9; i++) {
        t[i] = cos(ang) * tb[i] + sin(ang) * v[i] / sqrt(nv);
        dot += t[i] * tb[i];
    }
    for (i = 0; i < 9; i++)
        F[i] = 2 * t[i] / ((i / 3 < 2 ? f0 : 1) * (i % 3 < 2 ? f0 : 1));
    ck_assert_int_eq(tvg_fundamental_error(F, Ft, f0, &err), TVG_OK);
    ck_assert_msg(fabs(err - sin(ang)) <= 1e-14, "err %.17g", err);
    for (i = 0; i < 9; i++)
        F[i] = -F[i];
    ck_assert_int_eq(tvg_fundamental_error(F, Ft, f0, &err), TVG_OK);
    ck_assert_msg(fabs(err - sin(ang)) <= 1e-14, "err %.17g", err);
}
END_TEST

/* residual_rms and cost are the Sampson distances of the returned F, evaluated here by the
   literal formula; tvg__fundamental_sampson2 is that distance in pixels; the internal entry point
   returns what the public one does. */
START_TEST(test_cost_is_sampson)
{
    double q1[2 * MAXN], q2[2 * MAXN], Ft[9], F[9], G[9], t[9], J = 0, cost, e2;
    tvg_fundamental_result res;
    tvg_fundamental_options o;
    tvg__fopt fo = {100, 600.0, 1e-10};
    int m, it;
    size_t a;
    noisy_scene(SIM_F_CONVERGING, 9, 80, 1.0, q1, q2, Ft);
    tvg_fundamental_options_init(&o);
    o.f0 = 600.0;
    for (m = 0; m < NMETH; m++) {
        tvg_fundamental_result_init(&res);
        ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 80, FMETHODS[m], &o, F, &res), TVG_OK);
        normalised(F, 600.0, t);
        J = reff_j(q1, q2, 80, 600.0, t);
        ck_assert_msg(fabs(res.cost - J) <= 1e-10 * J, "method %d: %.17g vs %.17g", FMETHODS[m],
                      res.cost, J);
        ck_assert(fabs(res.residual_rms - sqrt(J / 80)) <= 1e-10 * res.residual_rms);
        ck_assert(FMETHODS[m] == TVG_FUNDAMENTAL_ML ? res.iterations > 0 : res.iterations == 0);
        ck_assert_int_eq(tvg__fundamental_fit(q1, q2, 80, FMETHODS[m], &fo, G, &it, &cost), TVG_OK);
        ck_assert(memcmp(F, G, sizeof F) == 0 && cost == res.cost && it == res.iterations);
        ck_assert_int_eq(tvg__fundamental_fit(q1, q2, 80, FMETHODS[m], &fo, G, NULL, NULL), TVG_OK);
        ck_assert(memcmp(F, G, sizeof F) == 0);
    }
    for (a = 0; a < 80; a++) { /* the pixel Sampson distance, from its definition */
        const double x1[3] = {q1[2 * a], q1[2 * a + 1], 1}, x2[3] = {q2[2 * a], q2[2 * a + 1], 1};
        double Fx[3], Ftx[3], e = 0;
        int i;
        for (i = 0; i < 3; i++) {
            Fx[i] = F[3 * i] * x1[0] + F[3 * i + 1] * x1[1] + F[3 * i + 2];
            Ftx[i] = F[i] * x2[0] + F[3 + i] * x2[1] + F[6 + i];
            e += x2[i] * Fx[i];
        }
        e2 = e * e / (Fx[0] * Fx[0] + Fx[1] * Fx[1] + Ftx[0] * Ftx[0] + Ftx[1] * Ftx[1]);
        ck_assert(fabs(tvg__fundamental_sampson2(F, q1 + 2 * a, q2 + 2 * a) - e2) <= 1e-14 * e2);
    }
    memcpy(G, F, sizeof G);
    for (m = 0; m < 9; m++)
        G[m] *= -2.5;
    tvg__fundamental_canonical(G);
    ck_assert(max_abs_diff(F, G, 9) <= 1e-15);
}
END_TEST

/* f0 = 0 (the default) is chosen from the data: the same F as with that f0 given. */
START_TEST(test_automatic_f0)
{
    double q1[2 * MAXN], q2[2 * MAXN], Ft[9], F[9], G[9];
    tvg_fundamental_options o;
    int m;
    noisy_scene(SIM_F_FORWARD, 3, 50, 1.0, q1, q2, Ft);
    for (m = 0; m < NMETH; m++) {
        tvg_fundamental_options_init(&o);
        ck_assert(o.f0 == 0);
        ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 50, FMETHODS[m], &o, F, NULL), TVG_OK);
        o.f0 = tvg__resolve_f0(0.0, q1, q2, 50);
        ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, 50, FMETHODS[m], &o, G, NULL), TVG_OK);
        ck_assert(memcmp(F, G, sizeof F) == 0);
    }
}
END_TEST

/* ---- bad input ---------------------------------------------------------------------------- */
typedef struct fcall {
    const double *p1, *p2;
    size_t n;
    int method;
    tvg_fundamental_options *opt;
    double *F;
    tvg_fundamental_result *res;
    double b1[2 * MAXN], b2[2 * MAXN], q[2 * MAXN], Fbuf[9];
    tvg_fundamental_options o;
    tvg_fundamental_result r;
} fcall;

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
static void f_nan(fcall *c)
{
    memcpy(c->q, c->b1, sizeof c->q);
    c->q[5] = NAN;
    c->p1 = c->q;
}
static void f_inf(fcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[12] = -INFINITY;
    c->p2 = c->q;
}
static void f_huge(fcall *c)
{
    memcpy(c->q, c->b2, sizeof c->q);
    c->q[12] = 1e300;
    c->p2 = c->q;
}
/* 8 pairs, of which two are the same: 7 distinct. */
static void f_seven_distinct(fcall *c)
{
    memcpy(c->q, c->b1, sizeof c->q);
    c->n = 8;
    c->q[14] = c->q[0];
    c->q[15] = c->q[1];
    memcpy(c->b2 + 14, c->b2, 2 * sizeof *c->b2);
    c->p1 = c->q;
}
/* All pairs from one plane: image 2 = H image 1. */
static void f_planar(fcall *c)
{
    static const double H[9] = {1.1, 0.05, 20, -0.03, 0.95, -10, 1e-4, 2e-4, 1};
    size_t a;
    for (a = 0; a < c->n; a++)
        sim_apply(H, c->b1[2 * a], c->b1[2 * a + 1], &c->q[2 * a], &c->q[2 * a + 1]);
    c->p2 = c->q;
}
static void f_coincident(fcall *c)
{
    size_t a;
    for (a = 0; a < c->n; a++) {
        c->q[2 * a] = 100;
        c->q[2 * a + 1] = 200;
    }
    c->p1 = c->q;
}
static void f_method_negative(fcall *c)
{
    c->method = -1;
}
static void f_method_5(fcall *c)
{
    c->method = 5;
}
static void f_size_small(fcall *c)
{
    c->o.struct_size = 4;
}
static void f_one_field_short(fcall *c)
{
    c->o.struct_size = (uint32_t)(sizeof c->o - sizeof c->o.tol);
}
static void f_max_iter_0(fcall *c)
{
    c->o.max_iter = 0;
}
static void f_f0_negative(fcall *c)
{
    c->o.f0 = -600;
}
static void f_f0_nan(fcall *c)
{
    c->o.f0 = NAN;
}
static void f_f0_inf(fcall *c)
{
    c->o.f0 = INFINITY;
}
static void f_tol_negative(fcall *c)
{
    c->o.tol = -1;
}
static void f_tol_nan(fcall *c)
{
    c->o.tol = NAN;
}
static void f_res_size(fcall *c)
{
    c->r.struct_size = 8;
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
    {"NaN in image 1", f_nan, TVG_EINVAL},
    {"-Inf in image 2", f_inf, TVG_EINVAL},
    {"1e300 in image 2", f_huge, TVG_EINVAL},
    {"8 pairs, 7 distinct", f_seven_distinct, TVG_EDEGENERATE},
    {"all pairs on one plane", f_planar, TVG_EDEGENERATE},
    {"all points of image 1 coincide", f_coincident, TVG_EDEGENERATE},
    {"method -1", f_method_negative, TVG_EINVAL},
    {"method 5", f_method_5, TVG_EINVAL},
    {"options struct_size 4", f_size_small, TVG_ESIZE},
    {"options struct one field short", f_one_field_short, TVG_ESIZE},
    {"max_iter 0", f_max_iter_0, TVG_EINVAL},
    {"f0 negative", f_f0_negative, TVG_EINVAL},
    {"f0 NaN", f_f0_nan, TVG_EINVAL},
    {"f0 Inf", f_f0_inf, TVG_EINVAL},
    {"tol negative", f_tol_negative, TVG_EINVAL},
    {"tol NaN", f_tol_nan, TVG_EINVAL},
    {"result struct_size 8", f_res_size, TVG_ESIZE},
};
#define N_FBAD ((int)(sizeof FBAD / sizeof FBAD[0]))

static void fcall_setup(fcall *c, int method)
{
    double Ft[9];
    int i;
    memset(c, 0, sizeof *c);
    noisy_scene(SIM_F_CONVERGING, 5, 40, 0.5, c->b1, c->b2, Ft);
    c->p1 = c->b1;
    c->p2 = c->b2;
    c->n = 40;
    c->method = method;
    tvg_fundamental_options_init(&c->o);
    tvg_fundamental_result_init(&c->r);
    c->r.iterations = -3;
    c->r.cost = FSENT;
    c->r.residual_rms = FSENT;
    c->opt = &c->o;
    c->res = &c->r;
    for (i = 0; i < 9; i++)
        c->Fbuf[i] = FSENT;
    c->F = c->Fbuf;
}

/* Row _i with every method. A failing call leaves the whole call record byte-identical. */
START_TEST(test_bad_input)
{
    static fcall c, before;
    int m, st;
    for (m = 0; m < NMETH; m++) {
        fcall_setup(&c, FMETHODS[m]);
        FBAD[_i].mutate(&c);
        memcpy(&before, &c, sizeof c);
        st = tvg_fundamental_estimate(c.p1, c.p2, c.n, c.method, c.opt, c.F, c.res);
        ck_assert_msg(st == FBAD[_i].want, "%s, method %d: status %d, want %d", FBAD[_i].name,
                      FMETHODS[m], st, FBAD[_i].want);
        if (st != TVG_OK)
            ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s, method %d: something written",
                          FBAD[_i].name, FMETHODS[m]);
    }
}
END_TEST

START_TEST(test_null_options_and_result_are_defaults)
{
    fcall c;
    double G[9];
    tvg_fundamental_options o;
    fcall_setup(&c, TVG_FUNDAMENTAL_ML);
    ck_assert_int_eq(tvg_fundamental_estimate(c.p1, c.p2, c.n, c.method, NULL, c.F, NULL), TVG_OK);
    tvg_fundamental_options_init(&o);
    ck_assert(o.struct_size == sizeof o && o.max_iter == 100 && o.f0 == 0 && o.tol == 1e-10);
    ck_assert_int_eq(tvg_fundamental_estimate(c.p1, c.p2, c.n, c.method, &o, G, &c.r), TVG_OK);
    ck_assert(memcmp(c.F, G, sizeof G) == 0);
    tvg_fundamental_options_init(NULL);
    tvg_fundamental_result_init(NULL);
}
END_TEST

/* ML at the iteration limit: TVG_ENOCONVERGE with F and the result written. */
START_TEST(test_ml_iteration_limit)
{
    fcall c;
    fcall_setup(&c, TVG_FUNDAMENTAL_ML);
    c.o.max_iter = 1;
    ck_assert_int_eq(tvg_fundamental_estimate(c.p1, c.p2, c.n, c.method, &c.o, c.F, &c.r),
                     TVG_ENOCONVERGE);
    check_form(c.F, "max_iter 1");
    ck_assert(c.r.cost > 0 && c.r.iterations >= 1);
}
END_TEST

/* tvg_fundamental_kcr and tvg_fundamental_error: bad arguments write nothing. */
START_TEST(test_kcr_and_error_bad_input)
{
    double p1[2 * MAXN], p2[2 * MAXN], Ft[9], Z[9] = {0}, N9[9], out[82], q[2 * MAXN];
    static const double H[9] = {1.1, 0.05, 20, -0.03, 0.95, -10, 1e-4, 2e-4, 1};
    size_t a;
    int i;
    noisy_scene(SIM_F_CONVERGING, 5, 40, 0.0, p1, p2, Ft);
    memcpy(N9, Ft, sizeof N9);
    N9[3] = NAN;
    for (i = 0; i < 82; i++)
        out[i] = FSENT;
#define KCR_BAD(call, want)                                                                        \
  do {                                                                                             \
    ck_assert_int_eq((call), (want));                                                              \
    for (i = 0; i < 82; i++)                                                                       \
      ck_assert(out[i] == FSENT);                                                                  \
  } while (0)
    KCR_BAD(tvg_fundamental_kcr(NULL, p2, 40, Ft, 600, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, NULL, 40, Ft, 600, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, NULL, 600, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, Ft, 600, NULL, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 7, Ft, 600, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, Ft, 0, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, Ft, NAN, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, Z, 600, out, out + 1), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_kcr(p1, p2, 40, N9, 600, out, out + 1), TVG_EINVAL);
    memcpy(q, p2, sizeof q);
    q[3] = INFINITY;
    KCR_BAD(tvg_fundamental_kcr(p1, q, 40, Ft, 600, out, out + 1), TVG_EINVAL);
    for (a = 0; a < 40; a++)
        sim_apply(H, p1[2 * a], p1[2 * a + 1], &q[2 * a], &q[2 * a + 1]);
    { /* planar points cannot determine F: with any F of the plane, the bound is undefined */
        double Fp[9] = {0}, ex[9] = {0, -1, 0.2, 1, 0, -0.3, -0.2, 0.3, 0};
        tvg__matmul(ex, H, 3, 3, 3, Fp);
        KCR_BAD(tvg_fundamental_kcr(p1, q, 40, Fp, 600, out, out + 1), TVG_EDEGENERATE);
    }
    KCR_BAD(tvg_fundamental_error(NULL, Ft, 600, out), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Ft, NULL, 600, out), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Ft, Ft, 600, NULL), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Ft, Ft, -1, out), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Ft, Ft, NAN, out), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Z, Ft, 600, out), TVG_EINVAL);
    KCR_BAD(tvg_fundamental_error(Ft, N9, 600, out), TVG_EINVAL);
#undef KCR_BAD
}
END_TEST

Suite *fundamental_suite(void)
{
    Suite *s = suite_create("fundamental");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_noise_free_recovery);
    tcase_add_test(tc, test_methods_match_reference);
    tcase_add_test(tc, test_ml_at_reference_minimum);
    tcase_add_test(tc, test_ml_global_in_shallow_scene);
    tcase_add_test(tc, test_kcr_is_inverse_fisher_information);
    tcase_add_test(tc, test_error_measure);
    tcase_add_test(tc, test_cost_is_sampson);
    tcase_add_test(tc, test_automatic_f0);
    tcase_add_loop_test(tc, test_bad_input, 0, N_FBAD);
    tcase_add_test(tc, test_null_options_and_result_are_defaults);
    tcase_add_test(tc, test_ml_iteration_limit);
    tcase_add_test(tc, test_kcr_and_error_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
