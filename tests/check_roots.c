/* SPDX-License-Identifier: MIT */
/* The companion-matrix root finder of Hartley-Sturm (src/poly_roots.c) against polynomials with
   known roots, built from the roots so that their coefficients are exact (integers and powers of
   2), and against LAPACK's dgebal + dhseqr on random companion matrices, an independent
   implementation of the same mathematics. */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "poly_roots.h"
#include "testutil.h"

#define EPS DBL_EPSILON

typedef struct root {
    double re, im;
} root;

/* a = prod_k (t - r_k), the complex roots given with their conjugates; lowest degree first. */
static int poly_from_roots(const root *r, int count, double a[7])
{
    int deg = 0, k, j;
    memset(a, 0, 7 * sizeof *a);
    a[0] = 1;
    for (k = 0; k < count; k++) {
        if (r[k].im == 0) { /* times (t - r) */
            for (j = deg + 1; j >= 1; j--)
                a[j] = a[j - 1] - r[k].re * a[j];
            a[0] = -r[k].re * a[0];
            deg += 1;
        } else { /* times t^2 - 2 re t + |r|^2 for the pair */
            const double p = -2 * r[k].re, q = r[k].re * r[k].re + r[k].im * r[k].im;
            for (j = deg + 2; j >= 2; j--)
                a[j] = a[j - 2] + p * a[j - 1] + q * a[j];
            a[1] = p * a[0] + q * a[1];
            a[0] = q * a[0];
            deg += 2;
        }
    }
    return deg;
}

/* The largest distance of a computed root from the nearest expected one (each expected complex
   root counts with its conjugate), relative to max(1, |expected|) when `relative`. */
static double worst_error(const root *r, int count, const double *re, const double *im, int deg,
                          int relative)
{
    double worst = 0;
    int i, k;
    for (i = 0; i < deg; i++) {
        double best = HUGE_VAL;
        for (k = 0; k < count; k++) {
            const double s = relative ? fmax(1, hypot(r[k].re, r[k].im)) : 1;
            best = fmin(best, hypot(re[i] - r[k].re, fabs(im[i]) - fabs(r[k].im)) / s);
        }
        worst = fmax(worst, best);
    }
    return worst;
}

/* Every expected root is found (as often as it occurs), and the computed ones are within tol. */
static void check_known(const root *r, int count, double tol, const char *what)
{
    double a[7], re[6], im[6];
    const int deg = poly_from_roots(r, count, a);
    int i, k, hits;
    ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
    ck_assert_msg(worst_error(r, count, re, im, deg, 1) <= tol, "%s: error %g > %g", what,
                  worst_error(r, count, re, im, deg, 1), tol);
    /* the multiplicities: each expected root has as many computed roots near it as it occurs */
    for (k = 0; k < count; k++) {
        int occurs = 0;
        for (i = 0; i < count; i++)
            occurs += (r[i].re == r[k].re && fabs(r[i].im) == fabs(r[k].im));
        for (hits = 0, i = 0; i < deg; i++)
            hits += hypot(re[i] - r[k].re, im[i] - r[k].im) <=
                    tol * fmax(1, hypot(r[k].re, r[k].im));
        ck_assert_msg(hits == occurs, "%s: root %g%+gi found %d times, occurs %d", what, r[k].re,
                      r[k].im, hits, occurs);
    }
}

START_TEST(test_roots_well_separated)
{
    static const root r1[6] = {{1, 0}, {2, 0}, {3, 0}, {-4, 0}, {5, 0}, {-6, 0}};
    static const root r2[3] = {{0.5, 0}, {-0.25, 0}, {3, 0}};
    static const root r3[1] = {{-7, 0}};
    static const root r4[2] = {{0, 0}, {2, 0}}; /* a root at 0: a[0] = 0 */
    check_known(r1, 6, 64 * 720 * EPS, "1, 2, 3, -4, 5, -6");
    check_known(r2, 3, 16 * EPS, "cubic");
    check_known(r3, 1, 4 * EPS, "linear");
    check_known(r4, 2, 4 * EPS, "root at 0");
}
END_TEST

START_TEST(test_roots_complex_pairs)
{
    /* each complex root listed once; poly_from_roots adds its conjugate */
    static const root r1[4] = {{0, 1}, {1, 2}, {3, 0}, {-0.5, 0}};
    static const root r2[3] = {{-1, 0.5}, {2, 3}, {0.25, 0.125}};
    static const root r3[2] = {{0, 1}, {0, 2}}; /* purely imaginary: all even powers */
    const double tol = 256 * EPS * 36;
    double a[7], re[6], im[6];
    int deg, i, pos = 0;
    check_known(r1, 4, tol, "i, 1+2i, 3, -1/2");
    check_known(r2, 3, tol, "three pairs");
    check_known(r3, 2, tol, "i, 2i");
    /* a complex pair comes back as a conjugate pair */
    deg = poly_from_roots(r2, 3, a);
    ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
    for (i = 0; i < deg; i++)
        pos += im[i] > 0;
    ck_assert_int_eq(pos, 3);
}
END_TEST

/* Roots of multiplicity m move by about (c eps)^(1/m) under rounding: that, not the method, sets
   the tolerance. */
START_TEST(test_roots_repeated_and_clustered)
{
    static const root dbl[6] = {{1, 0}, {1, 0}, {-2, 0}, {-2, 0}, {3, 0}, {0.5, 0}};
    static const root tri[5] = {{1, 0}, {1, 0}, {1, 0}, {-2, 0}, {4, 0}};
    static const root cpx2[4] = {{0.5, 2}, {0.5, 2}, {1, 0}, {-1, 0}}; /* a double complex pair */
    const double h = ldexp(1.0, -20);
    const root clu[6] = {{1, 0}, {1 + h, 0}, {1 - h, 0}, {-3, 0}, {0.25, 0}, {2, 0}};
    double a[7], re[6], im[6];
    int deg;
    check_known(dbl, 6, 1e-6, "double roots");
    check_known(tri, 5, 1e-4, "a triple root");
    check_known(cpx2, 4, 1e-6, "a double complex pair");
    /* three roots 1e-6 apart: each ill-conditioned (an eps / h^2 amplification), still there */
    deg = poly_from_roots(clu, 6, a);
    ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
    ck_assert(worst_error(clu, 6, re, im, deg, 1) <= 1e-4);
    /* t^6 = 0: a Jordan block of order 6, the worst case; the roots are near 0 */
    {
        const double z[7] = {0, 0, 0, 0, 0, 0, 1};
        int i;
        ck_assert_int_eq(tvg__poly_roots(z, 6, re, im), TVG_OK);
        for (i = 0; i < 6; i++)
            ck_assert(hypot(re[i], im[i]) == 0);
    }
}
END_TEST

/* t^n - 1 and t^n + 1: companions that are permutation matrices, on which the standard shifts
   make no progress at all (Francis's shifts from the trailing block are both 0); only the
   exceptional shifts get the iteration going. */
START_TEST(test_roots_need_exceptional_shifts)
{
    int n, sgn;
    for (n = 2; n <= 6; n++)
        for (sgn = -1; sgn <= 1; sgn += 2) {
            double a[7] = {0}, re[6], im[6];
            int i, k;
            a[0] = sgn;
            a[n] = 1;
            ck_assert_int_eq(tvg__poly_roots(a, n, re, im), TVG_OK);
            for (i = 0; i < n; i++) {
                /* the n-th roots of -sgn: angle (2k + (sgn > 0)) pi / n */
                double best = HUGE_VAL;
                for (k = 0; k < n; k++) {
                    const double ang = (2.0 * k + (sgn > 0)) * 3.141592653589793 / n;
                    best = fmin(best, hypot(re[i] - cos(ang), im[i] - sin(ang)));
                }
                ck_assert_msg(best <= 1e-14, "t^%d %+d: error %g", n, sgn, best);
            }
        }
}
END_TEST

/* Roots spread over 2^-50 .. 2^50: widely separated roots are well conditioned relative to their
   own size, but the coefficients are rounded and a companion matrix spans their whole range;
   balancing is what keeps the small roots. The test: within 1024 eps of each root relative to its
   size, or at most 64 times LAPACK's dgebal + dhseqr error on the same companion. Measured: within
   a few eps except next to a 2^50 root, where both lose digits (root 8: 4.7e-9 against LAPACK's
   8.8e-11; Hartley-Sturm's Newton polish on the factored sextic then recovers them). */
static int lapack_roots(const double *a, int deg, double *re, double *im)
{
    double c[36], scale[6], work[64], z[1];
    lapack_int ilo = 1, ihi = deg;
    int j;
    memset(c, 0, sizeof c);
    for (j = 0; j < deg; j++)
        c[deg * j] = -a[deg - 1 - j] / a[deg];
    for (j = 1; j < deg; j++)
        c[j + deg * (j - 1)] = 1;
    if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', deg, c, deg, &ilo, &ihi, scale) != 0)
        return 1;
    return LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', deg, ilo, ihi, c, deg, re, im, z, 1,
                               work, 64) != 0;
}

START_TEST(test_roots_wide_range)
{
    static const int ex[][6] = {{-30, -10, 0, 10, 30, 20}, {-40, -20, -5, 5, 20, 40},
                                {0, 1, 2, 3, 4, 50},       {-50, 0, 1, 2, 3, 4},
                                {-8, -4, 0, 4, 8, 12},     {-24, -12, 0, 12, 24, 36}};
    int c, k;
    for (c = 0; c < (int)(sizeof ex / sizeof ex[0]); c++) {
        root r[6];
        double a[7], re[6], im[6], lre[6], lim[6];
        int deg;
        for (k = 0; k < 6; k++) {
            r[k].re = (k % 2 ? -1 : 1) * ldexp(1.0, ex[c][k]);
            r[k].im = 0;
        }
        deg = poly_from_roots(r, 6, a);
        ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
        ck_assert_int_eq(lapack_roots(a, deg, lre, lim), 0);
        for (k = 0; k < 6; k++) {
            /* the error of the computed root nearest to r[k], relative to |r[k]|, for both */
            double mine = HUGE_VAL, theirs = HUGE_VAL;
            int i;
            for (i = 0; i < 6; i++) {
                mine = fmin(mine, hypot(re[i] - r[k].re, im[i]) / fabs(r[k].re));
                theirs = fmin(theirs, hypot(lre[i] - r[k].re, lim[i]) / fabs(r[k].re));
            }
            ck_assert_msg(mine <= fmax(64 * theirs, 1024 * EPS),
                          "case %d root 2^%d: %g vs LAPACK %g", c, ex[c][k], mine, theirs);
        }
    }
}
END_TEST

/* Random polynomials, degrees 1 to 6, Gaussian coefficients: the eigenvalues agree with LAPACK's
   to a small multiple of eps times their condition number kappa = sum_j |a_j| |r|^j / |p'(r)|
   (the change of r per relative change of the coefficients). Measured worst: 51 eps kappa. */
static double condition(const double *a, int deg, double re, double im)
{
    double dr = 0, di = 0, mag = 0, rr = 1;
    const double r = hypot(re, im);
    int j;
    for (j = deg; j >= 1; j--) { /* p'(z) by Horner, complex */
        const double t = dr * re - di * im + j * a[j];
        di = dr * im + di * re;
        dr = t;
    }
    for (j = 0; j <= deg; j++, rr *= r)
        mag += fabs(a[j]) * rr;
    return mag / hypot(dr, di);
}

/* The coefficientwise backward error of r as a root, |p(r)| / sum_j |a_j| |r|^j, in long
   double. */
static double backward_error(const double *a, int deg, double re, double im)
{
    long double pr = 0, pi = 0, m = 0, rr = 1;
    const long double r = hypotl(re, im);
    int j;
    for (j = deg; j >= 0; j--) {
        const long double t = pr * re - pi * im + a[j];
        pi = pr * im + pi * re;
        pr = t;
    }
    for (j = 0; j <= deg; j++, rr *= r)
        m += fabsl((long double)a[j]) * rr;
    return (double)(hypotl(pr, pi) / m);
}

START_TEST(test_roots_match_lapack_random)
{
    sim_rng g;
    int trial, worst_trial = -1;
    double worst = 0;
    sim_seed(&g, 2024);
    for (trial = 0; trial < 20000; trial++) {
        const int deg = 1 + trial % 6;
        double a[7], re[6], im[6], lre[6], lim[6];
        int i, k, used[6] = {0};
        for (k = 0; k <= deg; k++)
            a[k] = sim_gauss(&g);
        ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
        ck_assert_int_eq(lapack_roots(a, deg, lre, lim), 0);
        /* pair each LAPACK eigenvalue with the nearest unused one of ours */
        for (k = 0; k < deg; k++) {
            const double kappa = condition(a, deg, lre[k], lim[k]);
            double best = HUGE_VAL, ratio;
            int bi = -1;
            for (i = 0; i < deg; i++)
                if (!used[i] && hypot(re[i] - lre[k], im[i] - lim[k]) < best) {
                    best = hypot(re[i] - lre[k], im[i] - lim[k]);
                    bi = i;
                }
            used[bi] = 1;
            ratio = best / (EPS * (kappa + hypot(lre[k], lim[k])));
            if (ratio > worst) {
                worst = ratio;
                worst_trial = trial;
            }
        }
    }
    ck_assert_msg(worst <= 100, "worst disagreement %g eps kappa (trial %d)", worst, worst_trial);
}
END_TEST

/* Coefficients of random sign and magnitude 10^-8 .. 10^8: a companion matrix then spans up to
   10^16, and a normwise backward-stable method (LAPACK's too) can lose every digit of the small
   roots; LAPACK is not a reference there. The test: no more roots with a coefficientwise
   backward error above 1e3 eps than LAPACK has on the same polynomials (measured on 2e5
   polynomials, above 1e6 eps: 8030 roots here, 9499 for LAPACK). */
START_TEST(test_roots_wide_coefficients_no_worse_than_lapack)
{
    sim_rng g;
    int trial, mine = 0, theirs = 0;
    sim_seed(&g, 2025);
    for (trial = 0; trial < 20000; trial++) {
        const int deg = 1 + trial % 6;
        double a[7], re[6], im[6], lre[6], lim[6];
        int k;
        for (k = 0; k <= deg; k++)
            a[k] = (sim_uniform(&g) < 0.5 ? -1 : 1) * pow(10, 16 * sim_uniform(&g) - 8);
        ck_assert_int_eq(tvg__poly_roots(a, deg, re, im), TVG_OK);
        ck_assert_int_eq(lapack_roots(a, deg, lre, lim), 0);
        for (k = 0; k < deg; k++) {
            mine += backward_error(a, deg, re[k], im[k]) > 1e3 * EPS;
            theirs += backward_error(a, deg, lre[k], lim[k]) > 1e3 * EPS;
        }
    }
    ck_assert_msg(mine <= theirs, "inaccurate roots: %d here, %d for LAPACK", mine, theirs);
}
END_TEST

/* tvg__poly_real_roots: every real root is among the starting points it returns. */
static void check_real_candidates(const root *r, int count, double tol, int exact, const char *what)
{
    double a[7], t[6];
    const int deg = poly_from_roots(r, count, a);
    int n = -1, k, i, real = 0;
    ck_assert_int_eq(tvg__poly_real_roots(a, deg, t, &n), TVG_OK);
    ck_assert(n >= 0 && n <= deg);
    for (k = 0; k < count; k++) {
        double best = HUGE_VAL;
        if (r[k].im != 0)
            continue;
        real++;
        for (i = 0; i < n; i++)
            best = fmin(best, fabs(t[i] - r[k].re) / fmax(1, fabs(r[k].re)));
        ck_assert_msg(best <= tol, "%s: real root %g missed (nearest %g away)", what, r[k].re,
                      best);
    }
    if (exact) /* the Sturm count certified, the iteration stopped with the real roots only */
        ck_assert_msg(n == real, "%s: %d starting points for %d real roots", what, n, real);
}

START_TEST(test_real_roots_are_all_found)
{
    /* the forward-motion shape: two close complex pairs near +-i/f, a large and a small root */
    static const root fwd[4] = {{125.4, 0}, {-0.00225, 0}, {0.00025, 0.495}, {-0.000635, 0.4945}};
    static const root lat[4] = {{-101.8, 0}, {-0.003, 0}, {5.4, 16.8}, {-5.6, 13.9}};
    static const root six[6] = {{-3, 0}, {-1, 0}, {0.5, 0}, {2, 0}, {4, 0}, {7, 0}};
    /* a double root: the Sturm chain is degenerate, so all real parts come back */
    static const root dbl[5] = {{1, 0}, {1, 0}, {-2, 0}, {3, 0}, {0, 1}};
    static const root none[3] = {{0.5, 1}, {0.5, 1.01}, {-2, 0.25}};
    /* forward motion near the epipoles (a sextic of the bench's fwd-near scene): roots from 1e-3
       to 0.4 and two close complex pairs near +-0.03i, coefficients over ten decades; the count
       is certified only on the root-scaled polynomial. Also scaled by 2^-40 and 2^40. */
    static const root near_epi[4] = {{-0.38101, 0},
                                     {0.00140477, 0},
                                     {-0.000876411, 0.0302602},
                                     {-0.000570883, 0.0286897}};
    root scaled[4];
    double a[7], t[6];
    int n = -1, k, e;
    check_real_candidates(near_epi, 4, 1e-10, 1, "near-epipole shape");
    for (e = -40; e <= 40; e += 80) {
        for (k = 0; k < 4; k++) {
            scaled[k].re = ldexp(near_epi[k].re, e);
            scaled[k].im = ldexp(near_epi[k].im, e);
        }
        /* 1e-7 relative: the unscaled 1e-10 absolute for the root at 1.4e-3 */
        check_real_candidates(scaled, 4, 1e-7, 1, "near-epipole shape, scaled");
    }
    check_real_candidates(fwd, 4, 1e-10, 1, "forward shape");
    check_real_candidates(lat, 4, 1e-10, 0, "lateral shape"); /* its real roots converge last */
    check_real_candidates(six, 6, 1e-10, 1, "six real roots");
    check_real_candidates(dbl, 5, 1e-6, 0, "double root");
    check_real_candidates(none, 3, 1e-10, 1, "no real root");
    ck_assert_int_eq(tvg__poly_real_roots(a, poly_from_roots(none, 3, a), t, &n), TVG_OK);
    ck_assert_int_eq(n, 0);
}
END_TEST

/* Random Gaussian polynomials: each real root that LAPACK finds, well conditioned, is among
   tvg__poly_real_roots' starting points. */
START_TEST(test_real_roots_random)
{
    sim_rng g;
    int trial;
    sim_seed(&g, 2026);
    for (trial = 0; trial < 20000; trial++) {
        const int deg = 1 + trial % 6;
        double a[7], t[6], lre[6], lim[6];
        int i, k, n;
        for (k = 0; k <= deg; k++)
            a[k] = sim_gauss(&g);
        ck_assert_int_eq(tvg__poly_real_roots(a, deg, t, &n), TVG_OK);
        ck_assert_int_eq(lapack_roots(a, deg, lre, lim), 0);
        for (k = 0; k < deg; k++) {
            const double kappa = condition(a, deg, lre[k], lim[k]);
            double best = HUGE_VAL;
            if (lim[k] != 0 || !(kappa * EPS < 1e-8 * fmax(1, fabs(lre[k]))))
                continue;
            for (i = 0; i < n; i++)
                best = fmin(best, fabs(t[i] - lre[k]));
            ck_assert_msg(best <= 100 * EPS * (kappa + fmax(1, fabs(lre[k]))),
                          "trial %d: real root %.17g missed (nearest %g away)", trial, lre[k],
                          best);
        }
    }
}
END_TEST

START_TEST(test_roots_bad_input)
{
    const double a[7] = {1, 2, 3, 4, 5, 6, 7}, z[3] = {1, 2, 0};
    double n[3] = {1, 2, 1}, re[6], im[6];
    ck_assert_int_eq(tvg__poly_roots(a, 0, re, im), TVG_EINVAL);
    ck_assert_int_eq(tvg__poly_roots(a, 7, re, im), TVG_EINVAL);
    ck_assert_int_eq(tvg__poly_roots(z, 2, re, im), TVG_EINVAL); /* a[deg] == 0 */
    n[1] = NAN;
    ck_assert_int_eq(tvg__poly_roots(n, 2, re, im), TVG_EINVAL);
    n[1] = 1e300;
    n[2] = 1e-300; /* a[1] / a[2] overflows */
    ck_assert_int_eq(tvg__poly_roots(n, 2, re, im), TVG_EINVAL);
    {
        double t[6];
        int count = 7;
        ck_assert_int_eq(tvg__poly_real_roots(n, 2, t, &count), TVG_EINVAL);
        ck_assert_int_eq(count, 0);
        ck_assert_int_eq(tvg__poly_real_roots(a, 0, t, &count), TVG_EINVAL);
    }
}
END_TEST

Suite *roots_suite(void)
{
    Suite *s = suite_create("companion-matrix roots");
    TCase *tc = tcase_create("roots");
    tcase_add_test(tc, test_roots_well_separated);
    tcase_add_test(tc, test_roots_complex_pairs);
    tcase_add_test(tc, test_roots_repeated_and_clustered);
    tcase_add_test(tc, test_roots_need_exceptional_shifts);
    tcase_add_test(tc, test_roots_wide_range);
    tcase_add_test(tc, test_roots_match_lapack_random);
    tcase_add_test(tc, test_roots_wide_coefficients_no_worse_than_lapack);
    tcase_add_test(tc, test_real_roots_are_all_found);
    tcase_add_test(tc, test_real_roots_random);
    tcase_add_test(tc, test_roots_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
