/* SPDX-License-Identifier: MIT */
/* Relative pose from F and the camera matrices: exact recovery of R and t from noise-free
   synthetic cameras, the cheirality of the four candidates, noisy data, bad input. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pose.h"
#include "small.h"
#include "testutil.h"

#define NP 60

typedef struct pose_scene {
    double K1[9], K2[9], R[9], t[3]; /* t unit */
    double F[9];
    double X[3 * NP]; /* in camera 1 */
    double p1[2 * NP], p2[2 * NP];
} pose_scene;

static void rotation(const double axis[3], double angle, double R[9])
{
    const double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n, c = cos(angle), s = sin(angle),
                 C = 1 - c;
    const double r[9] = {c + x * x * C,     x * y * C - z * s, x * z * C + y * s,
                         y * x * C + z * s, c + y * y * C,     y * z * C - x * s,
                         z * x * C - y * s, z * y * C + x * s, c + z * z * C};
    memcpy(R, r, sizeof r);
}

static void project(const double K[9], const double X[3], double x[2])
{
    const double u = K[0] * X[0] + K[1] * X[1] + K[2] * X[2];
    const double v = K[3] * X[0] + K[4] * X[1] + K[5] * X[2];
    const double w = K[6] * X[0] + K[7] * X[1] + K[8] * X[2];
    x[0] = u / w;
    x[1] = v / w;
}

/* Camera 2 at X2 = R X1 + t; points at depths 4-12 in front of both. forward: t mostly along
   the optical axis (epipoles in the images). */
static void make_pose_scene(pose_scene *s, sim_rng *r, int forward)
{
    const double K1[9] = {1000, 0, 480, 0, 1010, 370, 0, 0, 1};
    const double K2[9] = {800, 2, 520, 0, 790, 390, 0, 0, 1};
    double axis[3], P1[12], P2[12], n;
    int i, j, k;
    memcpy(s->K1, K1, sizeof K1);
    memcpy(s->K2, K2, sizeof K2);
    for (i = 0; i < 3; i++)
        axis[i] = sim_uniform(r) - 0.5;
    rotation(axis, 0.3 * (sim_uniform(r) - 0.5), s->R);
    for (i = 0; i < 3; i++)
        s->t[i] = sim_uniform(r) - 0.5;
    if (forward)
        s->t[2] = 2 + sim_uniform(r);
    n = sqrt(s->t[0] * s->t[0] + s->t[1] * s->t[1] + s->t[2] * s->t[2]);
    for (i = 0; i < 3; i++)
        s->t[i] /= n;
    for (k = 0; k < NP;) {
        double X[3], Y[3], a[2], b[2];
        X[2] = 4 + 8 * sim_uniform(r);
        X[0] = (sim_uniform(r) - 0.5) * X[2] * 0.8;
        X[1] = (sim_uniform(r) - 0.5) * X[2] * 0.6;
        for (i = 0; i < 3; i++)
            Y[i] = s->R[3 * i] * X[0] + s->R[3 * i + 1] * X[1] + s->R[3 * i + 2] * X[2] + s->t[i];
        if (!(Y[2] > 0.5))
            continue;
        project(s->K1, X, a);
        project(s->K2, Y, b);
        memcpy(s->X + 3 * k, X, sizeof X);
        memcpy(s->p1 + 2 * k, a, sizeof a);
        memcpy(s->p2 + 2 * k, b, sizeof b);
        k++;
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            P1[4 * i + j] = s->K1[3 * i + j];
            P2[4 * i + j] = 0;
            for (k = 0; k < 3; k++)
                P2[4 * i + j] += s->K2[3 * i + k] * s->R[3 * k + j];
        }
        P1[4 * i + 3] = 0;
        P2[4 * i + 3] = s->K2[3 * i] * s->t[0] + s->K2[3 * i + 1] * s->t[1] +
                        s->K2[3 * i + 2] * s->t[2];
    }
    ck_assert_int_eq(tvg_fundamental_from_cameras(P1, P2, s->F), TVG_OK);
}

static void cameras_of(const double K1[9], const double K2[9], const double R[9], const double t[3],
                       double P1[12], double P2[12])
{
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 4; j++) {
            P1[4 * i + j] = j < 3 ? K1[3 * i + j] : 0;
            P2[4 * i + j] = 0;
            for (k = 0; k < 3; k++)
                P2[4 * i + j] += K2[3 * i + k] * (j < 3 ? R[3 * k + j] : t[k]);
        }
    }
}

/* Noise-free: R and t to rounding, every pair in front, E = [t]x R / sqrt(2), and the points
   triangulated from P1 = K1 [I | 0], P2 = K2 [R | t] are the true points at the scale |t| = 1. */
START_TEST(test_pose_exact)
{
    sim_rng r;
    int trial;
    double worst_r = 0, worst_t = 0, worst_x = 0;
    sim_seed(&r, 801);
    for (trial = 0; trial < 20; trial++) {
        pose_scene s;
        double E[9], R[9], t[3], P1[12], P2[12], X[4 * NP];
        size_t n_front = 0;
        int i;
        make_pose_scene(&s, &r, trial % 2);
        ck_assert_int_eq(tvg_relative_pose(s.F, s.K1, s.K2, s.p1, s.p2, NP, E, R, t, &n_front),
                         TVG_OK);
        ck_assert_int_eq((int)n_front, NP);
        worst_r = fmax(worst_r, max_abs_diff(R, s.R, 9));
        worst_t = fmax(worst_t, max_abs_diff(t, s.t, 3));
        ck_assert_double_eq_tol(E[1], (t[1] * R[7] - t[2] * R[4]) / sqrt(2.0), 1e-15);
        cameras_of(s.K1, s.K2, R, t, P1, P2);
        ck_assert_int_eq(tvg_triangulate_optimal(P1, P2, s.p1, s.p2, NP, TVG_CORRECT_OPTIMAL, NULL,
                                                 X, NULL, NULL),
                         TVG_OK);
        for (i = 0; i < NP; i++) {
            int k;
            for (k = 0; k < 3; k++)
                worst_x = fmax(worst_x,
                               fabs(X[4 * i + k] / X[4 * i + 3] - s.X[3 * i + k]) / s.X[3 * i + 2]);
        }
    }
    printf("relative pose, noise-free: max |R - R_true| %.1e, |t - t_true| %.1e, relative 3-D "
           "error %.1e\n",
           worst_r, worst_t, worst_x);
    ck_assert(worst_r < 1e-9 && worst_t < 1e-9 && worst_x < 1e-8);
}
END_TEST

/* Of the four decompositions of E, only the true one has the points in front of both cameras:
   (R, -t) puts them behind both, the twisted pair (H R, +-t), H = 2 t t^T - I, behind one. */
START_TEST(test_pose_cheirality)
{
    sim_rng r;
    pose_scene s;
    double a[3 * NP], b[3 * NP], K1i[9], K2i[9], Ht[9], HR[9], mt[3];
    int i, j;
    sim_seed(&r, 802);
    make_pose_scene(&s, &r, 0);
    ck_assert(tvg__inv3(s.K1, K1i) && tvg__inv3(s.K2, K2i));
    for (i = 0; i < NP; i++)
        for (j = 0; j < 3; j++) {
            a[3 * i + j] = K1i[3 * j] * s.p1[2 * i] + K1i[3 * j + 1] * s.p1[2 * i + 1] +
                           K1i[3 * j + 2];
            b[3 * i + j] = K2i[3 * j] * s.p2[2 * i] + K2i[3 * j + 1] * s.p2[2 * i + 1] +
                           K2i[3 * j + 2];
        }
    for (i = 0; i < 3; i++) {
        mt[i] = -s.t[i];
        for (j = 0; j < 3; j++)
            Ht[3 * i + j] = 2 * s.t[i] * s.t[j] - (i == j);
    }
    tvg__matmul(Ht, s.R, 3, 3, 3, HR);
    ck_assert_int_eq((int)tvg__pose_in_front(s.R, s.t, a, b, NP), NP);
    ck_assert_int_eq((int)tvg__pose_in_front(s.R, mt, a, b, NP), 0);
    ck_assert_int_eq((int)tvg__pose_in_front(HR, s.t, a, b, NP), 0);
    ck_assert_int_eq((int)tvg__pose_in_front(HR, mt, a, b, NP), 0);
}
END_TEST

/* sigma = 0.5 px, F by maximum likelihood: the pose within a few milliradians. */
START_TEST(test_pose_noisy)
{
    sim_rng r;
    int trial;
    double worst_r = 0, worst_t = 0;
    sim_seed(&r, 803);
    for (trial = 0; trial < 10; trial++) {
        pose_scene s;
        double q1[2 * NP], q2[2 * NP], F[9], E[9], R[9], t[3], RRt[9], tr, c;
        size_t n_front;
        int i;
        make_pose_scene(&s, &r, trial % 2);
        sim_noise(&r, s.p1, q1, NP, 0.5);
        sim_noise(&r, s.p2, q2, NP, 0.5);
        ck_assert_int_eq(tvg_fundamental_estimate(q1, q2, NP, TVG_FUNDAMENTAL_ML, NULL, F, NULL),
                         TVG_OK);
        ck_assert_int_eq(tvg_relative_pose(F, s.K1, s.K2, q1, q2, NP, E, R, t, &n_front), TVG_OK);
        ck_assert_int_eq((int)n_front, NP);
        tvg__matmul_bt(R, s.R, 3, 3, 3, RRt);
        tr = RRt[0] + RRt[4] + RRt[8];
        worst_r = fmax(worst_r, acos(fmin(1, (tr - 1) / 2)));
        c = t[0] * s.t[0] + t[1] * s.t[1] + t[2] * s.t[2];
        worst_t = fmax(worst_t, acos(fmin(1, c)));
        for (i = 0; i < 9; i++)
            ck_assert(isfinite(E[i]));
    }
    printf("relative pose, sigma 0.5 px: worst rotation error %.2e rad, translation %.2e rad\n",
           worst_r, worst_t);
    ck_assert(worst_r < 0.01 && worst_t < 0.05);
}
END_TEST

/* ---- bad input ------------------------------------------------------------------------------- */
typedef struct pcall {
    const double *F, *K1, *K2, *p1, *p2;
    size_t n;
    double *E, *R, *t;
    size_t *n_front;
    pose_scene s;
    double Fb[9], Kb[9], q[2 * NP], Eb[9], Rb[9], tb[3];
    size_t nf;
} pcall;

static void pcall_setup(pcall *c)
{
    sim_rng r;
    int i;
    memset(c, 0, sizeof *c);
    sim_seed(&r, 804);
    make_pose_scene(&c->s, &r, 0);
    c->F = c->s.F;
    c->K1 = c->s.K1;
    c->K2 = c->s.K2;
    c->p1 = c->s.p1;
    c->p2 = c->s.p2;
    c->n = NP;
    for (i = 0; i < 9; i++)
        c->Eb[i] = c->Rb[i] = 77;
    c->tb[0] = c->tb[1] = c->tb[2] = 77;
    c->nf = 12345;
    c->E = c->Eb;
    c->R = c->Rb;
    c->t = c->tb;
    c->n_front = &c->nf;
}

static void p_valid(pcall *c)
{
    (void)c;
}
static void p_null_f(pcall *c)
{
    c->F = NULL;
}
static void p_null_k1(pcall *c)
{
    c->K1 = NULL;
}
static void p_null_k2(pcall *c)
{
    c->K2 = NULL;
}
static void p_null_p1(pcall *c)
{
    c->p1 = NULL;
}
static void p_null_p2(pcall *c)
{
    c->p2 = NULL;
}
static void p_null_e(pcall *c)
{
    c->E = NULL;
}
static void p_null_r(pcall *c)
{
    c->R = NULL;
}
static void p_null_t(pcall *c)
{
    c->t = NULL;
}
static void p_null_n_front(pcall *c)
{
    c->n_front = NULL; /* allowed */
}
static void p_n0(pcall *c)
{
    c->n = 0;
}
static void p_nan_f(pcall *c)
{
    memcpy(c->Fb, c->s.F, sizeof c->Fb);
    c->Fb[4] = NAN;
    c->F = c->Fb;
}
static void p_zero_f(pcall *c)
{
    memset(c->Fb, 0, sizeof c->Fb);
    c->F = c->Fb;
}
static void p_rank1_f(pcall *c)
{
    static const double f[9] = {1, 2, 3, 2, 4, 6, 3, 6, 9};
    memcpy(c->Fb, f, sizeof f);
    c->F = c->Fb;
}
static void p_singular_k(pcall *c)
{
    memcpy(c->Kb, c->s.K2, sizeof c->Kb);
    c->Kb[8] = 0;
    c->Kb[5] = 0;
    c->Kb[2] = 0;
    c->K2 = c->Kb;
}
static void p_inf_k(pcall *c)
{
    memcpy(c->Kb, c->s.K1, sizeof c->Kb);
    c->Kb[0] = INFINITY;
    c->K1 = c->Kb;
}
static void p_nan_point(pcall *c)
{
    memcpy(c->q, c->s.p2, sizeof c->q);
    c->q[7] = NAN;
    c->p2 = c->q;
}

static const struct {
    const char *name;
    void (*mutate)(pcall *);
    int want;
} PBAD[] = {
    {"valid arguments (control)", p_valid, TVG_OK},
    {"NULL F", p_null_f, TVG_EINVAL},
    {"NULL K1", p_null_k1, TVG_EINVAL},
    {"NULL K2", p_null_k2, TVG_EINVAL},
    {"NULL p1", p_null_p1, TVG_EINVAL},
    {"NULL p2", p_null_p2, TVG_EINVAL},
    {"NULL E", p_null_e, TVG_EINVAL},
    {"NULL R", p_null_r, TVG_EINVAL},
    {"NULL t", p_null_t, TVG_EINVAL},
    {"NULL n_front (allowed)", p_null_n_front, TVG_OK},
    {"n = 0", p_n0, TVG_EINVAL},
    {"NaN in F", p_nan_f, TVG_EINVAL},
    {"zero F", p_zero_f, TVG_EINVAL},
    {"F of rank 1", p_rank1_f, TVG_EDEGENERATE},
    {"singular K2", p_singular_k, TVG_EINVAL},
    {"Inf in K1", p_inf_k, TVG_EINVAL},
    {"NaN point", p_nan_point, TVG_EINVAL},
};
#define N_PBAD ((int)(sizeof PBAD / sizeof PBAD[0]))

START_TEST(test_pose_bad_input)
{
    static pcall c, before;
    int st;
    pcall_setup(&c);
    PBAD[_i].mutate(&c);
    memcpy(&before, &c, sizeof c);
    st = tvg_relative_pose(c.F, c.K1, c.K2, c.p1, c.p2, c.n, c.E, c.R, c.t, c.n_front);
    ck_assert_msg(st == PBAD[_i].want, "%s: status %d, want %d", PBAD[_i].name, st, PBAD[_i].want);
    if (st != TVG_OK)
        ck_assert_msg(memcmp(&before, &c, sizeof c) == 0, "%s: something written", PBAD[_i].name);
}
END_TEST

Suite *pose_suite(void)
{
    Suite *s = suite_create("relative pose");
    TCase *tc = tcase_create("pose");
    tcase_add_test(tc, test_pose_exact);
    tcase_add_test(tc, test_pose_cheirality);
    tcase_add_test(tc, test_pose_noisy);
    tcase_add_loop_test(tc, test_pose_bad_input, 0, N_PBAD);
    suite_add_tcase(s, tc);
    return s;
}
