/* SPDX-License-Identifier: MIT */
/* Synthetic two-view scenes whose F is known, for the tests of the fundamental matrix: two
   cameras, matches on a dominant plane and off it (sigma 0.5 px), and outliers; and measures of an
   estimate against the truth. Static inline, as tests/sim.h. */
#ifndef TVG_FSCENE_H
#define TVG_FSCENE_H

#include <check.h>
#include <math.h>
#include <string.h>

#include "sim.h"
#include "tvg.h"

#define NMAX 1200
#define SCENE_F0 1000.0

/* ---- scenes ----------------------------------------------------------------------------------- */
/* Camera 1 = K [I | 0], camera 2 = K R [I | -C]; 1000 x 800 images, focal length 1000 px. */
typedef struct scene {
    double P1[12], P2[12], F[9];
    double e2[3]; /* true epipole in image 2, unit homogeneous */
    size_t n;
    double p1[2 * NMAX], p2[2 * NMAX]; /* observed (noisy, outliers) */
    double t1[2 * NMAX], t2[2 * NMAX]; /* noise-free (inliers only) */
    unsigned char kind[NMAX];          /* 0 outlier, 1 plane, 2 off-plane */
} scene;

static inline void cameras(scene *s, const double C[3], double yaw)
{
    const double K[9] = {1000, 0, 500, 0, 1000, 400, 0, 0, 1};
    const double R[9] = {cos(yaw), 0, -sin(yaw), 0, 1, 0, sin(yaw), 0, cos(yaw)};
    double KR[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            KR[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                KR[3 * i + j] += K[3 * i + k] * R[3 * k + j];
        }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            s->P1[4 * i + j] = K[3 * i + j];
            s->P2[4 * i + j] = KR[3 * i + j];
        }
        s->P1[4 * i + 3] = 0;
        s->P2[4 * i + 3] = -(KR[3 * i] * C[0] + KR[3 * i + 1] * C[1] + KR[3 * i + 2] * C[2]);
    }
    ck_assert_int_eq(tvg_fundamental_from_cameras(s->P1, s->P2, s->F), TVG_OK);
    /* e2 = P2 C1 */
    for (i = 0; i < 3; i++)
        s->e2[i] = s->P2[4 * i + 3];
    {
        const double nrm = sqrt(s->e2[0] * s->e2[0] / (SCENE_F0 * SCENE_F0) +
                                s->e2[1] * s->e2[1] / (SCENE_F0 * SCENE_F0) + s->e2[2] * s->e2[2]);
        s->e2[0] /= SCENE_F0 * nrm;
        s->e2[1] /= SCENE_F0 * nrm;
        s->e2[2] /= nrm;
    }
}

static inline int in_image(const double x[2])
{
    return x[0] > 0 && x[0] < 1000 && x[1] > 0 && x[1] < 800;
}

/* The scene point X (homogeneous) of `kind` as a match, its projections with noise sigma px
   added: 1, or 0 (nothing drawn or kept) when it is not seen in both images. */
static inline int add_seen(scene *s, sim_rng *r, const double X[4], int kind, double sigma)
{
    double a[2], b[2];
    const size_t i = s->n;
    sim_project(s->P1, X, a);
    sim_project(s->P2, X, b);
    if (!in_image(a) || !in_image(b))
        return 0;
    memcpy(s->t1 + 2 * i, a, sizeof a);
    memcpy(s->t2 + 2 * i, b, sizeof b);
    s->p1[2 * i] = a[0] + sigma * sim_gauss(r);
    s->p1[2 * i + 1] = a[1] + sigma * sim_gauss(r);
    s->p2[2 * i] = b[0] + sigma * sim_gauss(r);
    s->p2[2 * i + 1] = b[1] + sigma * sim_gauss(r);
    s->kind[i] = (unsigned char)kind;
    s->n++;
    return 1;
}

/* A point of the plane Z = 8 + 0.3 X + 0.2 Y (kind 1) or of the volume in front of it (kind 2),
   projected into both images, kept when it is seen in both. */
static inline void add_point(scene *s, sim_rng *r, int kind, double sigma)
{
    for (;;) {
        double X[4];
        X[0] = 6 * sim_uniform(r) - 3;
        X[1] = 5 * sim_uniform(r) - 2.5;
        X[2] = kind == 1 ? 8 + 0.3 * X[0] + 0.2 * X[1] : 4 + 6 * sim_uniform(r);
        if (kind == 2) {
            X[0] *= X[2] / 8;
            X[1] *= X[2] / 8;
        }
        X[3] = 1;
        if (add_seen(s, r, X, kind, sigma))
            return;
    }
}

static inline void add_outlier(scene *s, sim_rng *r)
{
    const size_t i = s->n++;
    s->p1[2 * i] = 1000 * sim_uniform(r);
    s->p1[2 * i + 1] = 800 * sim_uniform(r);
    s->p2[2 * i] = 1000 * sim_uniform(r);
    s->p2[2 * i + 1] = 800 * sim_uniform(r);
    s->kind[i] = 0;
}

/* n_plane + n_off inliers (sigma 0.5 px) and n_out outliers, shuffled by kind order of draws. */
static inline void make_scene(scene *s, sim_rng *r, int n_plane, int n_off, int n_out)
{
    static const double C[3] = {1.0, 0.1, 0.15};
    int k, total = n_plane + n_off + n_out;
    memset(s, 0, sizeof *s);
    cameras(s, C, -0.08);
    for (k = 0; k < total; k++) {
        /* interleave the kinds so that no index range is special */
        const double u = sim_uniform(r) * (double)(total - k);
        if (u < n_plane) {
            add_point(s, r, 1, 0.5);
            n_plane--;
        } else if (u < n_plane + n_off) {
            add_point(s, r, 2, 0.5);
            n_off--;
        } else {
            add_outlier(s, r);
            n_out--;
        }
    }
}

/* ---- measures of an estimate against the truth ----------------------------------------------- */
static inline double sampson_px(const double F[9], const double *a, const double *b)
{
    const double fa0 = F[0] * a[0] + F[1] * a[1] + F[2], fa1 = F[3] * a[0] + F[4] * a[1] + F[5],
                 fa2 = F[6] * a[0] + F[7] * a[1] + F[8];
    const double fb0 = F[0] * b[0] + F[3] * b[1] + F[6], fb1 = F[1] * b[0] + F[4] * b[1] + F[7];
    const double e = b[0] * fa0 + b[1] * fa1 + fa2;
    return e * e / (fa0 * fa0 + fa1 * fa1 + fb0 * fb0 + fb1 * fb1);
}

/* RMS Sampson distance, pixels, of the noise-free matches of `kind` (0: all inliers) from F. */
static inline double true_rms(const scene *s, const double F[9], int kind)
{
    double sum = 0;
    size_t i, m = 0;
    for (i = 0; i < s->n; i++)
        if (s->kind[i] && (kind == 0 || s->kind[i] == kind)) {
            sum += sampson_px(F, s->t1 + 2 * i, s->t2 + 2 * i);
            m++;
        }
    return sqrt(sum / (double)m);
}

/* The angle between the epipole of F in image 2 and the true one, both as unit f0-normalised
   homogeneous vectors (sign-free): radians. */
static inline double epipole_angle(const scene *s, const double F[9])
{
    /* F^T e = 0: cross product of two columns of D F (D = diag(f0, f0, 1) on image 2) */
    const double a[3] = {F[0] * SCENE_F0, F[3] * SCENE_F0, F[6]};
    const double b[3] = {F[1] * SCENE_F0, F[4] * SCENE_F0, F[7]};
    double e[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double n = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    const double c = fabs(e[0] * s->e2[0] + e[1] * s->e2[1] + e[2] * s->e2[2]) / n;
    return acos(c > 1 ? 1 : c);
}

/* The F of a TVG_OK is right: it explains the noise-free matches, all of them and those off the
   plane, within a fraction of the noise (sigma 0.5 px). A wrong epipole cannot: every F of the
   plane's family fits the plane, so the off-plane matches are the test. Maximum likelihood on
   the true inliers reaches 0.04-0.13 px (all) and 0.04-0.21 px (off the plane) on these scenes. */
#define RIGHT_RMS_ALL 0.25
#define RIGHT_RMS_OFF 0.5
static inline int right_f(const scene *s, const double F[9])
{
    return true_rms(s, F, 0) <= RIGHT_RMS_ALL && true_rms(s, F, 2) <= RIGHT_RMS_OFF;
}

#endif /* TVG_FSCENE_H */
