/* SPDX-License-Identifier: MIT */
/* Precision of the correction against a high-precision reference, on pairs
   whose epipoles are anywhere from 1e2 px off the image centre to 1e8 px and at infinity. The
   reference repeats eq. 45 of Kanatani, Sugaya and Niitsuma (BMVC 2008) in binary128 (a 113-bit
   significand: 17 digits beyond double), evaluating F h
   directly, so that it has no epipole to cancel against; iterated until it no longer moves, it is
   the exact minimum of the reprojection error, and one pass of it is the exact first-order
   correction. (Checked once against the same iteration at 50 digits with mpmath on every fourth
   pair of every scene: within 1.6e-30 px.)

   The normalised residual of a corrected pair (q1, q2) in pixels is
     |x2^T Fn x1| / (|Fn| |x1| |x2|),   x = (qx / f0, qy / f0, 1),   Fn = D F D,  D = diag(f0, f0, 1),
   with |.| the Euclidean (Frobenius for Fn) norm: scale-free in F and in the points, and the
   cosine-like quantity that rounding the outputs to double perturbs by about one unit in the last
   place (2^-53 = 1.1e-16) per image. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "correction.h"
#include "testutil.h"

/* binary128: GCC's and Clang's __float128 (emulated in software, so exact under valgrind too,
   which runs the x87's 80-bit long double at double precision), or long double where that is
   binary128 already (AArch64). */
#if defined(__SIZEOF_FLOAT128__) && LDBL_MANT_DIG < 113
__extension__ typedef __float128 hp;
#else
typedef long double hp;
#endif

static hp hp_abs(hp x)
{
    return x < 0 ? -x : x;
}

static hp hp_max(hp a, hp b)
{
    return a > b ? a : b;
}

/* Two Newton steps from the double root: binary128 accuracy for x > 0. */
static hp hp_sqrt(hp x)
{
    hp r;
    if (!(x > 0))
        return 0;
    r = (hp)sqrt((double)x);
    r = (r + x / r) / 2;
    return (r + x / r) / 2;
}

#define F0 600.0
#define NPT (SIM_N * 4 + 1) /* the grid at two noise levels, then mismatched pairs */

/* The goals (px, and the dimensionless residual). */
#define OPT_TOL 1e-10
#define FIRST_TOL 1e-11
#define RESIDUAL_TOL 1e-15
/* tol = 0 iterates to rounding: every point converges (no TVG_ENOCONVERGE) and ends this close. */
#define ROUNDING_TOL 2e-12

/* A pair of cameras P1 = K [I | 0], P2 = K R [I | -C] whose epipoles are both about `dist` px
   from the principal point (dist = 0: at infinity): C = (2, 0.2, -2.412e3 / dist) and R the
   rotation by 7 degrees about C, which leaves the direction of C, and so both epipoles, where
   they are while making F generic. */
typedef struct scene {
    double F[9];
    double p1[2 * NPT], p2[2 * NPT];
    char name[48];
} scene;

static void rotation_about(const double u[3], double ang, double R[9])
{
    const double n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double a[3] = {u[0] / n, u[1] / n, u[2] / n}, c = cos(ang), s = sin(ang);
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[3 * i + j] = (i == j ? c : 0) + (1 - c) * a[i] * a[j];
    R[1] -= s * a[2];
    R[2] += s * a[1];
    R[3] += s * a[2];
    R[5] -= s * a[0];
    R[6] -= s * a[1];
    R[7] += s * a[0];
}

static void project(const double P[12], const double X[3], double x[2])
{
    const double w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11];
    x[0] = (P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3]) / w;
    x[1] = (P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7]) / w;
}

/* The grid of SPEC.md section 6 seen by both cameras with noise 0.5 and 5 px, then 2 SIM_N
   grossly mismatched pairs (uniform over the 400x400 images, independently). */
static void make_points(const double P1[12], const double P2[12], sim_rng *r, scene *s)
{
    static const double sigma[2] = {0.5, 5};
    int i, j, k, n = 0;
    for (k = 0; k < 2; k++)
        for (i = 0; i < SIM_GRID; i++)
            for (j = 0; j < SIM_GRID; j++, n++) {
                const double X[3] = {-1.2 + 0.24 * j, -1.2 + 0.24 * i,
                                     10 + 0.1 * (-1.2 + 0.24 * j)};
                project(P1, X, s->p1 + 2 * n);
                project(P2, X, s->p2 + 2 * n);
                s->p1[2 * n] += sigma[k] * sim_gauss(r);
                s->p1[2 * n + 1] += sigma[k] * sim_gauss(r);
                s->p2[2 * n] += sigma[k] * sim_gauss(r);
                s->p2[2 * n + 1] += sigma[k] * sim_gauss(r);
            }
    for (; n < NPT; n++)
        for (k = 0; k < 2; k++) {
            s->p1[2 * n + k] = 400 * sim_uniform(r);
            s->p2[2 * n + k] = 400 * sim_uniform(r);
        }
}

static void camera_scene(double dist, scene *s)
{
    const double K[9] = {1200, 0, 200, 0, 1200, 200, 0, 0, 1};
    const double C[3] = {2, 0.2, dist > 0 ? -2.412e3 / dist : 0};
    double R[9], P1[12], P2[12];
    sim_rng r;
    int i, j, k;
    rotation_about(C, 7 * 3.141592653589793 / 180, R);
    for (i = 0; i < 3; i++) {
        double kc = 0;
        for (j = 0; j < 3; j++) {
            double m = 0;
            for (k = 0; k < 3; k++)
                m += K[3 * i + k] * R[3 * k + j];
            P1[4 * i + j] = K[3 * i + j];
            P2[4 * i + j] = m;
            kc += m * C[j];
        }
        P1[4 * i + 3] = 0;
        P2[4 * i + 3] = -kc;
    }
    ck_assert_int_eq(tvg_fundamental_from_cameras(P1, P2, s->F), TVG_OK);
    sim_seed(&r, 1000 + (uint64_t)(dist > 0 ? log10(dist) : 99));
    make_points(P1, P2, &r, s);
    if (dist > 0)
        snprintf(s->name, sizeof s->name, "epipoles at %g px", dist);
    else
        snprintf(s->name, sizeof s->name, "epipoles at infinity");
}

/* Rectified: y2 = y1, F = [e]x with e = (1, 0, 0), the textbook stereo pair, in which the
   minimum is known in closed form (the mean of y1 and y2), checked separately below. */
static void rectified_scene(scene *s)
{
    static const double F[9] = {0, 0, 0, 0, 0, -1, 0, 1, 0};
    sim_rng r;
    int i;
    memcpy(s->F, F, sizeof F);
    sim_seed(&r, 2024);
    for (i = 0; i < NPT; i++) {
        const double sigma = i < SIM_N ? 0.5 : i < 2 * SIM_N ? 5 : 200;
        s->p1[2 * i] = 400 * sim_uniform(&r);
        s->p1[2 * i + 1] = 400 * sim_uniform(&r);
        s->p2[2 * i] = s->p1[2 * i] - 40 * sim_uniform(&r);
        s->p2[2 * i + 1] = s->p1[2 * i + 1] + sigma * sim_gauss(&r);
    }
    snprintf(s->name, sizeof s->name, "rectified");
}

/* ---- the reference, in binary128 -------------------------------------------------------------- */
static void hp_fn(const double F[9], hp Fn[9])
{
    const hp d[3] = {F0, F0, 1};
    hp n = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            Fn[3 * i + j] = (hp)F[3 * i + j] * d[i] * d[j];
            n += Fn[3 * i + j] * Fn[3 * i + j];
        }
    n = hp_sqrt(n);
    for (i = 0; i < 9; i++)
        Fn[i] /= n;
}

/* One pass of eq. 45 from the displacements t of the normalised data x (x1, y1, x2, y2). */
static void hp_pass(const hp Fn[9], const hp x[4], hp t[4])
{
    const hp h1[3] = {x[0] - t[0], x[1] - t[1], 1}, h2[3] = {x[2] - t[2], x[3] - t[3], 1};
    hp fh1[3], fth2[3], num, den, c;
    int i;
    for (i = 0; i < 3; i++) {
        fh1[i] = Fn[3 * i] * h1[0] + Fn[3 * i + 1] * h1[1] + Fn[3 * i + 2] * h1[2];
        fth2[i] = Fn[i] * h2[0] + Fn[3 + i] * h2[1] + Fn[6 + i] * h2[2];
    }
    num = h2[0] * fh1[0] + h2[1] * fh1[1] + h2[2] * fh1[2] + t[2] * fh1[0] + t[3] * fh1[1] +
          t[0] * fth2[0] + t[1] * fth2[1];
    den = fth2[0] * fth2[0] + fth2[1] * fth2[1] + fh1[0] * fh1[0] + fh1[1] * fh1[1];
    c = num / den;
    t[0] = c * fth2[0];
    t[1] = c * fth2[1];
    t[2] = c * fh1[0];
    t[3] = c * fh1[1];
}

/* The corrected pair (pixels) after `passes` passes, or at the limit (passes = 0: until the
   displacements stop changing in binary128). */
static void hp_correct(const hp Fn[9], const double p1[2], const double p2[2], int passes, hp q1[2],
                       hp q2[2])
{
    const hp x[4] = {p1[0] / (hp)F0, p1[1] / (hp)F0, p2[0] / (hp)F0, p2[1] / (hp)F0};
    hp t[4] = {0, 0, 0, 0};
    hp least = (hp)HUGE_VAL;
    int it, i, since = 0;
    /* at the limit: until the step has not set a new low for 5 passes (it is rounding then) */
    for (it = 0; passes ? it < passes : since < 5 && it < 100000; it++) {
        hp o[4], step = 0;
        memcpy(o, t, sizeof o);
        hp_pass(Fn, x, t);
        for (i = 0; i < 4; i++)
            step += (t[i] - o[i]) * (t[i] - o[i]);
        since = step < least ? 0 : since + 1;
        least = step < least ? step : least;
    }
    ck_assert_msg(passes || it < 100000, "reference did not settle");
    q1[0] = (x[0] - t[0]) * F0;
    q1[1] = (x[1] - t[1]) * F0;
    q2[0] = (x[2] - t[2]) * F0;
    q2[1] = (x[3] - t[3]) * F0;
}

/* The reference's limit is a stationary point of the reprojection error on the constraint
   (Lagrange): t1 = lambda (F^T h2)_{1,2} and t2 = lambda (F h1)_{1,2} with one lambda, and
   h2^T F h1 = 0; checked here from those formulas, apart from hp_pass, so that a slip in the
   reference cannot pass as its own standard. */
static void check_stationary(const hp Fn[9], const double p1[2], const double p2[2], const hp q1[2],
                             const hp q2[2])
{
    const hp h1[3] = {q1[0] / F0, q1[1] / F0, 1}, h2[3] = {q2[0] / F0, q2[1] / F0, 1};
    const hp t[4] = {p1[0] / (hp)F0 - h1[0], p1[1] / (hp)F0 - h1[1], p2[0] / (hp)F0 - h2[0],
                     p2[1] / (hp)F0 - h2[1]};
    hp a[2], b[2], r = 0, la, na, nb;
    int i, j;
    for (i = 0; i < 2; i++) {
        a[i] = Fn[i] * h2[0] + Fn[3 + i] * h2[1] + Fn[6 + i] * h2[2];
        b[i] = Fn[3 * i] * h1[0] + Fn[3 * i + 1] * h1[1] + Fn[3 * i + 2] * h1[2];
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r += h2[i] * Fn[3 * i + j] * h1[j];
    na = a[0] * a[0] + a[1] * a[1];
    nb = b[0] * b[0] + b[1] * b[1];
    la = (t[0] * a[0] + t[1] * a[1] + t[2] * b[0] + t[3] * b[1]) / (na + nb);
    /* absolute, normalised (1e-28 is 6e-26 px) */
    ck_assert_msg(hp_abs(r) <= (hp)1e-28, "reference off the constraint: %g", (double)r);
    ck_assert_msg(hp_abs(t[0] - la * a[0]) + hp_abs(t[1] - la * a[1]) + hp_abs(t[2] - la * b[0]) +
                          hp_abs(t[3] - la * b[1]) <=
                      (hp)1e-28,
                  "reference not stationary: %g",
                  (double)(hp_abs(t[0] - la * a[0]) + hp_abs(t[1] - la * a[1]) +
                           hp_abs(t[2] - la * b[0]) + hp_abs(t[3] - la * b[1])));
}

/* The normalised residual defined at the top, in binary128 from the double outputs. */
static hp hp_residual(const hp Fn[9], const double q1[2], const double q2[2])
{
    const hp a[3] = {q1[0] / (hp)F0, q1[1] / (hp)F0, 1}, b[3] = {q2[0] / (hp)F0, q2[1] / (hp)F0, 1};
    hp r = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r += b[i] * Fn[3 * i + j] * a[j];
    return hp_abs(r) / hp_sqrt((a[0] * a[0] + a[1] * a[1] + 1) * (b[0] * b[0] + b[1] * b[1] + 1));
}

static hp hp_dist(const hp r1[2], const hp r2[2], const double *q1, const double *q2)
{
    hp d = 0;
    int k;
    for (k = 0; k < 2; k++) {
        d = hp_max(d, hp_abs(r1[k] - (hp)q1[k]));
        d = hp_max(d, hp_abs(r2[k] - (hp)q2[k]));
    }
    return d;
}

/* ---- the checks ---------------------------------------------------------------------------- */
typedef struct worst {
    hp dist, residual;
} worst;

/* Corrects every pair of s with method and options o (NULL: the defaults) and compares with the
   reference of `passes` passes. */
static worst check_scene(const scene *s, int method, const tvg_correct_options *o, int passes,
                         double tol)
{
    static double q1[2 * NPT], q2[2 * NPT];
    int ps[NPT], i, st;
    worst w = {0, 0};
    hp Fn[9];
    hp_fn(s->F, Fn);
    st = tvg_correct_matches(s->F, s->p1, s->p2, NPT, method, o, q1, q2, NULL, ps, NULL);
    ck_assert_msg(st == TVG_OK, "%s, method %d: status %d", s->name, method, st);
    for (i = 0; i < NPT; i++) {
        hp r1[2], r2[2], d, res;
        hp_correct(Fn, s->p1 + 2 * i, s->p2 + 2 * i, passes, r1, r2);
        if (!passes)
            check_stationary(Fn, s->p1 + 2 * i, s->p2 + 2 * i, r1, r2);
        d = hp_dist(r1, r2, q1 + 2 * i, q2 + 2 * i);
        res = hp_residual(Fn, q1 + 2 * i, q2 + 2 * i);
        ck_assert_msg(d <= tol, "%s, method %d, pair %d: %g px from the reference", s->name, method,
                      i, (double)d);
        if (method == TVG_CORRECT_OPTIMAL)
            ck_assert_msg(res <= RESIDUAL_TOL, "%s, pair %d: normalised residual %g", s->name, i,
                          (double)res);
        w.dist = hp_max(w.dist, d);
        w.residual = hp_max(w.residual, res);
    }
    return w;
}

static void make_scene(int k, scene *s)
{
    if (k < 7)
        camera_scene(pow(10, 2 + k), s);
    else if (k == 7)
        camera_scene(0, s);
    else
        rectified_scene(s);
}
#define N_SCENES 9

START_TEST(test_reference_precision)
{
    static scene s;
    worst o, f, z;
    tvg_correct_options zero;
    ck_assert((hp)1 + (hp)1e-30 != (hp)1); /* binary128 at run time */
    make_scene(_i, &s);
    o = check_scene(&s, TVG_CORRECT_OPTIMAL, NULL, 0, OPT_TOL);
    f = check_scene(&s, TVG_CORRECT_FIRST_ORDER, NULL, 1, FIRST_TOL);
    tvg_correct_options_init(&zero);
    zero.tol = 0;
    z = check_scene(&s, TVG_CORRECT_OPTIMAL, &zero, 0, ROUNDING_TOL);
    printf(
        "precision, %-22s OPTIMAL %.2e px (residual %.2e; tol 0: %.2e px), FIRST_ORDER %.2e px\n",
        s.name, (double)o.dist, (double)o.residual, (double)z.dist, (double)f.dist);
}
END_TEST

/* Rectified: the constraint is y1 = y2, so the minimum moves only y, both to the mean (and the
   constraint being linear in the points, the first pass is already exact). Checks the library
   and the reference against a closed form. */
START_TEST(test_rectified_closed_form)
{
    static scene s;
    static double q1[2 * NPT], q2[2 * NPT], f1[2 * NPT], f2[2 * NPT];
    hp Fn[9];
    int i;
    rectified_scene(&s);
    hp_fn(s.F, Fn);
    ck_assert_int_eq(tvg_correct_matches(s.F, s.p1, s.p2, NPT, TVG_CORRECT_OPTIMAL, NULL, q1, q2,
                                         NULL, NULL, NULL),
                     TVG_OK);
    ck_assert_int_eq(tvg_correct_matches(s.F, s.p1, s.p2, NPT, TVG_CORRECT_FIRST_ORDER, NULL, f1,
                                         f2, NULL, NULL, NULL),
                     TVG_OK);
    for (i = 0; i < NPT; i++) {
        const hp m = ((hp)s.p1[2 * i + 1] + (hp)s.p2[2 * i + 1]) / 2;
        const hp c1[2] = {s.p1[2 * i], m}, c2[2] = {s.p2[2 * i], m};
        hp r1[2], r2[2];
        hp_correct(Fn, s.p1 + 2 * i, s.p2 + 2 * i, 0, r1, r2);
        ck_assert_msg(hp_dist(c1, c2, q1 + 2 * i, q2 + 2 * i) <= 1e-12, "OPTIMAL, pair %d", i);
        ck_assert_msg(hp_dist(c1, c2, f1 + 2 * i, f2 + 2 * i) <= 1e-12, "FIRST_ORDER, pair %d", i);
        ck_assert_msg(hp_abs(r1[0] - c1[0]) + hp_abs(r1[1] - m) + hp_abs(r2[0] - c2[0]) +
                              hp_abs(r2[1] - m) <=
                          (hp)1e-25,
                      "reference, pair %d", i);
    }
}
END_TEST

/* The AVX2 kernel (4 lanes, where the processor has it) and the SSE2 one (2 lanes) round the same
   operations in the same order: bit-identical outputs, statuses and summaries, whatever the
   group boundaries (n = NPT is no multiple of 4 or 8), on every scene above and on points at
   and near the epipoles of a forward pair (some finished by the sextic). */
static void run_kernel(const double F[9], const double *p1, const double *p2, size_t n, int method,
                       int avx2, double *out, int *ps, tvg__point_stats *stats)
{
    tvg__copt o;
    tvg__correction c;
    ck_assert_int_eq(tvg__correct_options_read(NULL, &o), TVG_OK);
    o.f0 = F0; /* explicit: the entry points, not init, resolve an automatic f0 */
    ck_assert_int_eq(tvg__correction_init(&c, F, p1, p2, n, method, &o), TVG_OK);
    c.avx2 = avx2;
    tvg__correction_run(&c, out, out + 2 * n, out + 4 * n, ps, stats);
}

START_TEST(test_kernels_bit_identical)
{
    static scene s;
    static double a[5 * NPT], b[5 * NPT];
    int pa[NPT], pb[NPT], k, m, i;
    tvg__point_stats sa, sb;
    if (!tvg__correction_simd_avx2())
        return; /* only the SSE2 kernel runs here */
    for (k = 0; k <= N_SCENES; k++) {
        if (k < N_SCENES)
            make_scene(k, &s);
        else { /* forward motion, points around both epipoles */
            sim_stereo st;
            sim_rng r;
            sim_stereo_config(SIM_FORWARD, &st);
            ck_assert_int_eq(tvg_fundamental_from_cameras(st.P1, st.P2, s.F), TVG_OK);
            sim_seed(&r, 55);
            for (i = 0; i < NPT; i++) {
                const double rad = pow(10, -8 + 10 * sim_uniform(&r));
                s.p1[2 * i] = st.e1[0] + rad * sim_gauss(&r);
                s.p1[2 * i + 1] = st.e1[1] + rad * sim_gauss(&r);
                s.p2[2 * i] = st.e2[0] + rad * sim_gauss(&r);
                s.p2[2 * i + 1] = st.e2[1] + rad * sim_gauss(&r);
            }
        }
        for (m = 0; m < 2; m++) {
            const int method = m == 0 ? TVG_CORRECT_OPTIMAL : TVG_CORRECT_FIRST_ORDER;
            run_kernel(s.F, s.p1, s.p2, NPT, method, 1, a, pa, &sa);
            run_kernel(s.F, s.p1, s.p2, NPT, method, 0, b, pb, &sb);
            ck_assert_msg(memcmp(a, b, sizeof a) == 0, "scene %d, method %d: outputs differ", k,
                          method);
            ck_assert(memcmp(pa, pb, sizeof pa) == 0);
            ck_assert(sa.first == sb.first && sa.n_failed == sb.n_failed &&
                      sa.n_exact == sb.n_exact && sa.max_passes == sb.max_passes);
        }
    }
}
END_TEST

Suite *precision_suite(void)
{
    Suite *s = suite_create("precision with far epipoles");
    TCase *tc = tcase_create("precision");
    tcase_set_timeout(tc, 120);
    tcase_add_loop_test(tc, test_reference_precision, 0, N_SCENES);
    tcase_add_test(tc, test_rectified_closed_form);
    tcase_add_test(tc, test_kernels_bit_identical);
    suite_add_tcase(s, tc);
    return s;
}
