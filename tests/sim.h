/* SPDX-License-Identifier: MIT */
/* Simulation set-ups of SPEC.md section 2, shared by the tests, the demo and the benchmark: a
   deterministic random generator (xoshiro256**, seeded by splitmix64), Gaussian noise, and the
   configurations A (origin at the top-left corner) and C (origin at the image centre). */
#ifndef TVG_SIM_H
#define TVG_SIM_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

typedef struct sim_rng {
    uint64_t s[4];
} sim_rng;

static inline uint64_t sim_splitmix(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline void sim_seed(sim_rng *r, uint64_t seed)
{
    int i;
    for (i = 0; i < 4; i++)
        r->s[i] = sim_splitmix(&seed);
}

static inline uint64_t sim_next(sim_rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = ((s[1] * 5) << 7 | (s[1] * 5) >> 57) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return result;
}

/* Uniform in (0, 1). */
static inline double sim_uniform(sim_rng *r)
{
    return ((double)(sim_next(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/* Standard normal (Box-Muller; one value per call keeps the stream simple to reproduce). */
static inline double sim_gauss(sim_rng *r)
{
    const double u = sim_uniform(r), v = sim_uniform(r);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* The true normalised homography and scale constant of Niitsuma, Rangarajan and Kanatani
   (SSII 2010). */
static const double SIM_HN[9] = {0.431, 0.260, -0.433, 0.260, 0.431, -0.433, 0.209, 0.209, -0.178};
#define SIM_F0 600.0

/* Pixel H = D Hn D^-1, D = diag(f0, f0, 1). */
static inline void sim_h_pixels(const double Hn[9], double f0, double H[9])
{
    const double d[3] = {f0, f0, 1};
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            H[3 * i + j] = Hn[3 * i + j] * d[i] / d[j];
}

static inline void sim_apply(const double H[9], double x, double y, double *u, double *v)
{
    const double w = H[6] * x + H[7] * y + H[8];
    *u = (H[0] * x + H[1] * y + H[2]) / w;
    *v = (H[3] * x + H[4] * y + H[5]) / w;
}

static inline void sim_inv3(const double a[9], double b[9])
{
    const double c0 = a[4] * a[8] - a[5] * a[7], c1 = a[5] * a[6] - a[3] * a[8],
                 c2 = a[3] * a[7] - a[4] * a[6];
    const double det = a[0] * c0 + a[1] * c1 + a[2] * c2;
    b[0] = c0 / det;
    b[1] = (a[2] * a[7] - a[1] * a[8]) / det;
    b[2] = (a[1] * a[5] - a[2] * a[4]) / det;
    b[3] = c1 / det;
    b[4] = (a[0] * a[8] - a[2] * a[6]) / det;
    b[5] = (a[2] * a[3] - a[0] * a[5]) / det;
    b[6] = c2 / det;
    b[7] = (a[1] * a[6] - a[0] * a[7]) / det;
    b[8] = (a[0] * a[4] - a[1] * a[3]) / det;
}

#define SIM_GRID 11
#define SIM_N (SIM_GRID * SIM_GRID)

/* A: origin at the top-left corner, an 11x11 grid on [400, 780]^2 in image 1, mapped into
   [165, 774]^2 of image 2. p1, p2: SIM_N points each. H: the true pixel homography. */
static inline size_t sim_config_A(double *p1, double *p2, double H[9])
{
    int i, j, k = 0;
    sim_h_pixels(SIM_HN, SIM_F0, H);
    for (i = 0; i < SIM_GRID; i++)
        for (j = 0; j < SIM_GRID; j++, k++) {
            p1[2 * k] = 400.0 + 38.0 * j;
            p1[2 * k + 1] = 400.0 + 38.0 * i;
            sim_apply(H, p1[2 * k], p1[2 * k + 1], &p2[2 * k], &p2[2 * k + 1]);
        }
    return SIM_N;
}

/* C: origin at the image centre. Only a ~96x96 px corner of image 1 ([302, 398]^2) maps into
   image 2 ([-400, 400]^2): an 11x11 grid regular on [-400, -150]^2 in image 2 (the largest such
   square whose pre-image lies in image 1), pulled back into image 1. Strong perspective. */
static inline size_t sim_config_C(double *p1, double *p2, double H[9])
{
    double Hi[9];
    int i, j, k = 0;
    sim_h_pixels(SIM_HN, SIM_F0, H);
    sim_inv3(H, Hi);
    for (i = 0; i < SIM_GRID; i++)
        for (j = 0; j < SIM_GRID; j++, k++) {
            p2[2 * k] = -400.0 + 25.0 * j;
            p2[2 * k + 1] = -400.0 + 25.0 * i;
            sim_apply(Hi, p2[2 * k], p2[2 * k + 1], &p1[2 * k], &p1[2 * k + 1]);
        }
    return SIM_N;
}

/* q = p + N(0, sigma^2) on every coordinate (2n values). */
static inline void sim_noise(sim_rng *r, const double *p, double *q, size_t n, double sigma)
{
    size_t i;
    for (i = 0; i < 2 * n; i++)
        q[i] = p[i] + sigma * sim_gauss(r);
}

/* ---- SPEC.md section 6: two cameras viewing a planar 11x11 grid ------------------------------ */
/* The set-up of Kanatani, Sugaya and Niitsuma (BMVC 2008): 400x400 images, focal length 1200 px,
   principal point at the centre (200, 200), pixel origin at the top-left corner; camera 1 at the
   origin looking along +Z; the grid on the plane
   Z = 10 + 0.1 X, X, Y in [-1.2, 1.2]. P = K R [I | -C]:
   SIM_LATERAL: camera 2 at C = (2, 0.2, 0.3), turned 11 degrees about Y towards the grid: both
   epipoles far outside the images ("stable").
   SIM_FORWARD: camera 2 at C = (0.2, 0.1, 2), turned 1 degree about Y: both epipoles inside the
   grid ("unstable").
   Beyond the paper, a forward scene closer to the epipoles and deeper:
   SIM_FORWARD_NEAR: 1600x1200 images, focal length 1200 px, principal point (800, 600); camera 2 at
   C = (0.2, 0.1, 1), turned 10 degrees about Y; epipoles e1 = (1040, 720), e2 = (1268, 726), both
   inside the images. The points are not on a plane: an 11x11 pixel grid of step 12 px around e1
   (offset by 6 px, so that none is at the epipole) at depths Z from 3 to 100, spread evenly in
   inverse depth. cv::correctMatches is off the minimum on most of its points (OpenCV works in
   pixels, without normalisation; measured by make bench). */
enum { SIM_LATERAL = 0, SIM_FORWARD = 1, SIM_FORWARD_NEAR = 2 };
#define SIM_N_STEREO 3
#define SIM_STEREO_F0 600.0
/* SIM_FORWARD_NEAR: the half width of the pixel box around e1 and the depth range. */
#define SIM_NEAR_BOX 60.0
#define SIM_NEAR_ZMIN 3.0
#define SIM_NEAR_ZMAX 100.0

static inline const char *sim_stereo_name(int which)
{
    return which == SIM_LATERAL ? "lateral" : which == SIM_FORWARD ? "forward" : "fwd-near";
}

typedef struct sim_stereo {
    double P1[12], P2[12];
    double K[9], R[9], C[3];             /* camera 2 (camera 1 has the same K) */
    double X[4 * SIM_N];                 /* true homogeneous points, X[4i+3] = 1 */
    double p1[2 * SIM_N], p2[2 * SIM_N]; /* their projections, pixels */
    double e1[2], e2[2];                 /* epipoles in pixels (images of the other centre) */
    int which;
} sim_stereo;

static inline void sim_project(const double P[12], const double X[4], double x[2])
{
    const double w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
    x[0] = (P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3] * X[3]) / w;
    x[1] = (P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7] * X[3]) / w;
}

/* The point of camera 1's pixel (u, v) at depth Z (camera 1 is K [I | 0]). */
static inline void sim_backproject(const sim_stereo *s, double u, double v, double Z, double X[4])
{
    X[0] = (u - s->K[2]) / s->K[0] * Z;
    X[1] = (v - s->K[5]) / s->K[4] * Z;
    X[2] = Z;
    X[3] = 1;
}

/* SIM_FORWARD_NEAR: depth for a fraction u in [0, 1] of the inverse-depth range. */
static inline double sim_near_depth(double u)
{
    return 1.0 / (1.0 / SIM_NEAR_ZMAX + (1.0 / SIM_NEAR_ZMIN - 1.0 / SIM_NEAR_ZMAX) * u);
}

/* A random true point of the scene: on the grid's plane (SIM_LATERAL, SIM_FORWARD), or in the box
   around e1 at a random inverse depth (SIM_FORWARD_NEAR). */
static inline void sim_stereo_random_point(const sim_stereo *s, sim_rng *r, double X[4])
{
    if (s->which == SIM_FORWARD_NEAR) {
        const double u = s->e1[0] + SIM_NEAR_BOX * (2 * sim_uniform(r) - 1);
        const double v = s->e1[1] + SIM_NEAR_BOX * (2 * sim_uniform(r) - 1);
        sim_backproject(s, u, v, sim_near_depth(sim_uniform(r)), X);
    } else {
        X[0] = -1.2 + 2.4 * sim_uniform(r);
        X[1] = -1.2 + 2.4 * sim_uniform(r);
        X[2] = 10 + 0.1 * X[0];
        X[3] = 1;
    }
}

static inline void sim_stereo_config(int which, sim_stereo *s)
{
    const int near = which == SIM_FORWARD_NEAR;
    const double deg = which == SIM_LATERAL ? -11.0 : near ? -10.0 : -1.0;
    const double ang = deg * 3.141592653589793 / 180.0;
    const double C2[3] = {which == SIM_LATERAL ? 2.0 : 0.2, which == SIM_LATERAL ? 0.2 : 0.1,
                          which == SIM_LATERAL ? 0.3
                          : near               ? 1.0
                                               : 2.0};
    const double cx = near ? 800 : 200, cy = near ? 600 : 200;
    const double K[9] = {1200, 0, cx, 0, 1200, cy, 0, 0, 1};
    const double R[9] = {cos(ang), 0, -sin(ang), 0, 1, 0, sin(ang), 0, cos(ang)};
    const double c1[4] = {0, 0, 0, 1}, c2[4] = {C2[0], C2[1], C2[2], 1};
    int i, j, k;
    s->which = which;
    for (i = 0; i < 9; i++) {
        s->K[i] = K[i];
        s->R[i] = R[i];
    }
    for (i = 0; i < 3; i++)
        s->C[i] = C2[i];
    for (i = 0; i < 3; i++) {
        double mc = 0;
        for (j = 0; j < 3; j++) {
            double m = 0;
            for (k = 0; k < 3; k++)
                m += K[3 * i + k] * R[3 * k + j];
            s->P1[4 * i + j] = K[3 * i + j];
            s->P2[4 * i + j] = m; /* K R */
            mc += m * C2[j];
        }
        s->P1[4 * i + 3] = 0;
        s->P2[4 * i + 3] = -mc; /* -K R C */
    }
    sim_project(s->P1, c2, s->e1);
    sim_project(s->P2, c1, s->e2);
    for (i = 0; i < SIM_GRID; i++)
        for (j = 0; j < SIM_GRID; j++) {
            const int n = SIM_GRID * i + j;
            double *X = s->X + 4 * n;
            if (near) {
                /* depths in a fixed scrambled order (golden-ratio sequence), not by grid row */
                const double u = fmod(0.5 + 0.6180339887498949 * n, 1.0);
                sim_backproject(s, s->e1[0] + 12.0 * (j - 5) + 6, s->e1[1] + 12.0 * (i - 5) + 6,
                                sim_near_depth(u), X);
            } else {
                X[0] = -1.2 + 0.24 * j;
                X[1] = -1.2 + 0.24 * i;
                X[2] = 10 + 0.1 * X[0];
                X[3] = 1;
            }
            sim_project(s->P1, X, s->p1 + 2 * n);
            sim_project(s->P2, X, s->p2 + 2 * n);
        }
}

/* ---- the fundamental matrix: three scene types of SPEC.md section 8 -------------------------- */
/* 800x600 images, focal length 800 px, principal point (400, 300), pixel origin at the top-left
   corner; camera 1 at the origin looking along +Z, camera 2 P2 = K R [I | -C]. Points: a uniform
   pixel of image 1 at a uniform depth Z in [z0, z1], kept when camera 2 sees it inside its image.
   SIM_F_CONVERGING: C = (3, 0.3, 1), turned towards (0, 0, 10); Z in [6, 14]; both epipoles far
   outside the images.
   SIM_F_FORWARD: C = (0.3, 0.2, 2), turned 2 degrees about Y; Z in [6, 14]; both epipoles inside.
   SIM_F_SHALLOW: the forward motion with Z in [9.5, 10.5] (a narrow depth range, close to one
   plane). */
enum { SIM_F_CONVERGING = 0, SIM_F_FORWARD = 1, SIM_F_SHALLOW = 2 };
#define SIM_F_W 800.0
#define SIM_F_H 600.0

typedef struct sim_fscene {
    double K[9], R[9], C[3], z0, z1;
    double P1[12], P2[12];
    double F[9]; /* the true F, unit Frobenius norm, entry of largest magnitude positive */
} sim_fscene;

static inline void sim_fscene_config(int which, sim_fscene *s)
{
    const double K[9] = {800, 0, 400, 0, 800, 300, 0, 0, 1};
    const double Ki[9] = {1.0 / 800, 0, -0.5, 0, 1.0 / 800, -0.375, 0, 0, 1};
    const double sn = which == SIM_F_CONVERGING ? 3 / sqrt(90.0) : sin(2 * 3.141592653589793 / 180);
    const double cs = sqrt(1 - sn * sn);
    const double R[9] = {cs, 0, -sn, 0, 1, 0, sn, 0, cs};
    double t[3], E[9], tx[9], A[9], nrm = 0, big = 0;
    int i, j, k;
    s->C[0] = which == SIM_F_CONVERGING ? 3.0 : 0.3;
    s->C[1] = which == SIM_F_CONVERGING ? 0.3 : 0.2;
    s->C[2] = which == SIM_F_CONVERGING ? 1.0 : 2.0;
    s->z0 = which == SIM_F_SHALLOW ? 9.5 : 6.0;
    s->z1 = which == SIM_F_SHALLOW ? 10.5 : 14.0;
    for (i = 0; i < 9; i++) {
        s->K[i] = K[i];
        s->R[i] = R[i];
    }
    for (i = 0; i < 3; i++) { /* t = -R C; P1 = K [I | 0], P2 = K [R | t] */
        t[i] = -(R[3 * i] * s->C[0] + R[3 * i + 1] * s->C[1] + R[3 * i + 2] * s->C[2]);
        for (j = 0; j < 3; j++) {
            double kr = 0;
            for (k = 0; k < 3; k++)
                kr += K[3 * i + k] * R[3 * k + j];
            s->P1[4 * i + j] = K[3 * i + j];
            s->P2[4 * i + j] = kr;
        }
        s->P1[4 * i + 3] = 0;
    }
    for (i = 0; i < 3; i++)
        s->P2[4 * i + 3] = K[3 * i] * t[0] + K[3 * i + 1] * t[1] + K[3 * i + 2] * t[2];
    tx[0] = 0, tx[1] = -t[2], tx[2] = t[1], tx[3] = t[2], tx[4] = 0, tx[5] = -t[0];
    tx[6] = -t[1], tx[7] = t[0], tx[8] = 0;
    for (i = 0; i < 3; i++) /* E = [t]x R, F = K^-T E K^-1 */
        for (j = 0; j < 3; j++) {
            E[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                E[3 * i + j] += tx[3 * i + k] * R[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            A[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                A[3 * i + j] += E[3 * i + k] * Ki[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            s->F[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                s->F[3 * i + j] += Ki[3 * k + i] * A[3 * k + j];
            nrm += s->F[3 * i + j] * s->F[3 * i + j];
        }
    nrm = sqrt(nrm);
    for (i = 0; i < 9; i++) {
        s->F[i] /= nrm;
        if (fabs(s->F[i]) > fabs(big))
            big = s->F[i];
    }
    if (big < 0)
        for (i = 0; i < 9; i++)
            s->F[i] = -s->F[i];
}

/* n true correspondences of the scene (pixels). */
static inline void sim_fscene_points(const sim_fscene *s, sim_rng *r, size_t n, double *p1,
                                     double *p2)
{
    size_t a = 0;
    while (a < n) {
        const double x = SIM_F_W * sim_uniform(r), y = SIM_F_H * sim_uniform(r);
        const double z = s->z0 + (s->z1 - s->z0) * sim_uniform(r);
        const double X[4] = {(x - s->K[2]) / s->K[0] * z, (y - s->K[5]) / s->K[4] * z, z, 1};
        const double w = s->P2[8] * X[0] + s->P2[9] * X[1] + s->P2[10] * X[2] + s->P2[11];
        double q[2];
        if (!(w > 0))
            continue;
        sim_project(s->P2, X, q);
        if (q[0] < 0 || q[0] > SIM_F_W || q[1] < 0 || q[1] > SIM_F_H)
            continue;
        p1[2 * a] = x;
        p1[2 * a + 1] = y;
        p2[2 * a] = q[0];
        p2[2 * a + 1] = q[1];
        a++;
    }
}

#endif /* TVG_SIM_H */
