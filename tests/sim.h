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

/* The paper's true normalised homography and scale constant. */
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

#endif /* TVG_SIM_H */
