/* SPDX-License-Identifier: MIT */
/* Plane and parallax (Chum, Werner and Matas, CVPR 2005; Hartley and Zisserman, Multiple View
   Geometry, 2nd ed., sec. 13.2-13.3). With H the homography of a plane, every F = [e2]x H explains
   the plane; a match (x1, x2) off it says only that e2 lies on the line through x2 and H x1. So
   the epipole is found from the off-plane matches alone, by 2-point samples (two lines meet in
   e2), each promising one then freed of H (local optimisation of the full F), and a second
   search for a rival, supported mostly by other off-plane matches, measures how well the data
   decide: a rival of comparable support means they do not. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "degensac.h"
#include "fquick.h"
#include "keysort.h"
#include "linalg.h"
#include "sampson_f.h"
#include "seven_point.h"
#include "small.h"
#include "tvg.h"

#if TVG__AVX2_BUILD
#  include <immintrin.h>
/* The set bits of a 4-bit comparison mask. */
static const unsigned char BITS4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
#endif

/* 3-point samples for the plane of a consensus: a fixed count, as stopping at the confidence of
   the first good plane missed the dominant plane on 2 of the 13 stereo pairs of the demo */
#define PLANE_TRIALS 200
#define PLANE_REFITS 2       /* least-squares refits of the plane on its members */
#define PARALLAX_TRIALS 1000 /* 2-point samples of the epipole (all drawn: search_epipole) */
/* Samples are scored on at most this many consensus matches (the plane) or off-plane matches
   (the epipole), the first ones in the engine's random order, and the winner on all: on aloe
   (8801 matches, 7000 in the consensus, 2000 off the plane) the analysis took most of the time
   when every trial scored every match. */
#define PLANE_EVAL 512
#define PARALLAX_EVAL 512
#define EPIPOLE_REFITS 3 /* reweighted least-squares refits of a sampled epipole */
#define LO_ROUNDS 4      /* 8-point refits of the full F in the local optimisation */
/* The local optimisation's 8-point refits fit the matches within t among the first this many
   (a random subset: the engine's order), their support counted on all off-plane matches: on aloe
   (8801 matches, 7000 within t) the refits on all of them were a fifth of the time. Aloe, seeds
   0-59: errors 1.20-3.99 px (mean 2.54 px against 2.29 px with every match, the same inliers
   within 2), 0.82x the instructions with both LO spans (callgrind, seeds 0-4: 441 M against 498
   M with this one at every match); the demo's 840 runs the same letters. Below this many matches
   nothing changes. */
#define LO_SPAN 2048

/* ---- a small generator: splitmix64 is enough for drawing indices, and keeps no global state */
static uint64_t next_random(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static size_t below(uint64_t *x, size_t n)
{
    return (size_t)(next_random(x) % (uint64_t)n); /* bias below 2^-40 for n < 2^24 */
}

/* ---- geometry ------------------------------------------------------------------------------- */
static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void mat_vec(const double M[9], const double *x, double y[3])
{
    y[0] = M[0] * x[0] + M[1] * x[1] + M[2];
    y[1] = M[3] * x[0] + M[4] * x[1] + M[5];
    y[2] = M[6] * x[0] + M[7] * x[1] + M[8];
}

/* The epipolar residual e = x2^T F x1 and den, the squared norm of its gradient in the points. */
static double sampson_terms(const double F[9], const double *x1, const double *x2, double *den)
{
    double a[3], b0, b1;
    mat_vec(F, x1, a);
    b0 = F[0] * x2[0] + F[3] * x2[1] + F[6];
    b1 = F[1] * x2[0] + F[4] * x2[1] + F[7];
    *den = a[0] * a[0] + a[1] * a[1] + b0 * b0 + b1 * b1;
    return x2[0] * a[0] + x2[1] * a[1] + a[2];
}

double tvg__sampson_f(const double F[9], const double *x1, const double *x2)
{
    double den;
    const double e = sampson_terms(F, x1, x2, &den);
    return den > 0 ? e * e / den : HUGE_VAL;
}

/* The test of tvg__sampson_f2_below for one pair: e^2 < t2 den. */
static int sampson_below(const double F[9], const double *x1, const double *x2, double t2)
{
    double den;
    const double e = sampson_terms(F, x1, x2, &den);
    return e * e < t2 * den;
}

/* Two points at a time (src/sampson_f.h): the same values as tvg__sampson_f. */
static void sampson_all_sse2(const double *F, const double *x1, const double *x2, size_t n,
                             double *d2)
{
    size_t i = 0;
#if TVG__LANES == 2
    for (; i + 2 <= n; i += 2) {
        const double *a = x1 + 2 * i, *b = x2 + 2 * i;
        const tvg__vec d = tvg__sampson_f2(F, tvg__vset(a[0], a[2]), tvg__vset(a[1], a[3]),
                                           tvg__vset(b[0], b[2]), tvg__vset(b[1], b[3]));
        d2[i] = TVG__LANE(d, 0);
        d2[i + 1] = TVG__LANE(d, 1);
    }
#endif
    for (; i < n; i++)
        d2[i] = tvg__sampson_f(F, x1 + 2 * i, x2 + 2 * i);
}

/* Four points at a time with AVX2 where the processor has it; the same values. */
#if TVG__AVX2_BUILD
__attribute__((target("avx2"))) static void sampson_all_avx2(const double *F, const double *x1,
                                                             const double *x2, size_t n, double *d2)
{
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const double *a = x1 + 2 * i, *b = x2 + 2 * i;
        const tvg__v4d x = {a[0], a[2], a[4], a[6]}, y = {a[1], a[3], a[5], a[7]};
        const tvg__v4d u = {b[0], b[2], b[4], b[6]}, v = {b[1], b[3], b[5], b[7]};
        const tvg__v4d d = tvg__sampson_f4(F, x, y, u, v);
        memcpy(d2 + i, &d, sizeof d);
    }
    _mm256_zeroupper();
    sampson_all_sse2(F, x1 + 2 * i, x2 + 2 * i, n - i, d2 + i);
}
#endif

void tvg__sampson_f_all(const double F[9], const double *x1, const double *x2, size_t n, double *d2)
{
#if TVG__AVX2_BUILD
    if (tvg__avx2_runs()) {
        sampson_all_avx2(F, x1, x2, n, d2);
        return;
    }
#endif
    sampson_all_sse2(F, x1, x2, n, d2);
}

/* Squared transfer distance |x2 - H x1|^2 in image 2. */
static double transfer2(const double H[9], const double *x1, const double *x2)
{
    double y[3], du, dv;
    mat_vec(H, x1, y);
    if (!(fabs(y[2]) > 0))
        return HUGE_VAL;
    du = y[0] / y[2] - x2[0];
    dv = y[1] / y[2] - x2[1];
    return du * du + dv * dv;
}

/* [e]x M, for the plane-and-parallax F = [e2]x H and for A = [e2]x F. */
static void skew_times(const double e[3], const double M[9], double out[9])
{
    int j;
    for (j = 0; j < 3; j++) {
        const double m0 = M[j], m1 = M[3 + j], m2 = M[6 + j];
        out[j] = e[1] * m2 - e[2] * m1;
        out[3 + j] = e[2] * m0 - e[0] * m2;
        out[6 + j] = e[0] * m1 - e[1] * m0;
    }
}

/* The epipole in image 2, F^T e2 = 0: the largest cross product of two columns of F. */
static int left_epipole(const double F[9], double e2[3])
{
    static const int pair[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    double best = 0;
    int k;
    for (k = 0; k < 3; k++) {
        const double a[3] = {F[pair[k][0]], F[3 + pair[k][0]], F[6 + pair[k][0]]};
        const double b[3] = {F[pair[k][1]], F[3 + pair[k][1]], F[6 + pair[k][1]]};
        double c[3];
        cross(a, b, c);
        if (dot3(c, c) > best) {
            best = dot3(c, c);
            memcpy(e2, c, sizeof c);
        }
    }
    return tvg__unit_norm(e2, 3) > 0 && best > 0;
}

/* The homography of the plane through three matches compatible with F (Hartley-Zisserman result
   13.6): H = A - e2 (M^-1 b)^T, A = [e2]x F, M the rows x1_i^T, b_i = (x2_i x A x1_i) .
   (x2_i x e2) / |x2_i x e2|^2. Returns 0 when the three are collinear or at the epipole. */
static int compatible_h(const double A[9], const double e2[3], const double *x1, const double *x2,
                        const size_t idx[3], double H[9])
{
    double M[9], Mi[9], b[3], v[3];
    int k, i, j;
    for (k = 0; k < 3; k++) {
        const double *p = x1 + 2 * idx[k], *q = x2 + 2 * idx[k];
        const double qh[3] = {q[0], q[1], 1};
        double ax[3], c1[3], c2[3], den;
        mat_vec(A, p, ax);
        cross(qh, ax, c1);
        cross(qh, e2, c2);
        den = dot3(c2, c2);
        if (!(den > 0))
            return 0;
        b[k] = dot3(c1, c2) / den;
        M[3 * k] = p[0];
        M[3 * k + 1] = p[1];
        M[3 * k + 2] = 1;
    }
    if (!tvg__inv3(M, Mi))
        return 0;
    for (i = 0; i < 3; i++)
        v[i] = Mi[3 * i] * b[0] + Mi[3 * i + 1] * b[1] + Mi[3 * i + 2] * b[2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            H[3 * i + j] = A[3 * i + j] - e2[i] * v[j];
    return tvg__unit_norm(H, 9) > 0;
}

/* The unit eigenvector of the smallest eigenvalue of the symmetric positive semi-definite S: the
   root of the characteristic cubic, then the largest row of adj(S - lambda I). */
static int smallest_eigenvector3(const double S[9], double v[3])
{
    double c[4], roots[3], lambda, K[9], best = 0;
    const double tr = S[0] + S[4] + S[8];
    int k, count;
    if (!(tr > 0))
        return 0;
    /* det(S - l I) = det S - c1 l + tr l^2 - l^3, c1 the sum of the principal 2x2 minors */
    c[0] = S[0] * (S[4] * S[8] - S[5] * S[7]) - S[1] * (S[3] * S[8] - S[5] * S[6]) +
           S[2] * (S[3] * S[7] - S[4] * S[6]);
    c[1] = -(S[0] * S[4] - S[1] * S[3] + S[0] * S[8] - S[2] * S[6] + S[4] * S[8] - S[5] * S[7]);
    c[2] = tr;
    c[3] = -1;
    count = tvg__cubic_roots(c, roots);
    if (count == 0)
        return 0;
    lambda = roots[0];
    for (k = 1; k < count; k++)
        lambda = roots[k] < lambda ? roots[k] : lambda;
    memcpy(K, S, sizeof K);
    K[0] -= lambda;
    K[4] -= lambda;
    K[8] -= lambda;
    for (k = 0; k < 3; k++) {
        const double *r0 = K + 3 * ((k + 1) % 3), *r1 = K + 3 * ((k + 2) % 3);
        double w[3];
        cross(r0, r1, w);
        if (dot3(w, w) > best) {
            best = dot3(w, w);
            memcpy(v, w, sizeof w);
        }
    }
    return best > 0 && tvg__unit_norm(v, 3) > 0;
}

/* ---- the plane ------------------------------------------------------------------------------ */
static size_t plane_members(const tvg__degensac *d, const double *x1, const double *x2,
                            const double H[9], double tp2, const unsigned char *within,
                            unsigned char *flag)
{
    size_t i, count = 0;
    for (i = 0; i < d->n; i++) {
        flag[i] = (!within || within[i]) && transfer2(H, x1 + 2 * i, x2 + 2 * i) < tp2;
        count += flag[i];
    }
    return count;
}

/* The rows of d->soa: x1, y1, x2, y2 of the matches idx[0..m). */
static void soa_fill(const tvg__degensac *d, const double *x1, const double *x2, const size_t *idx,
                     size_t m)
{
    const size_t s = d->n + 4;
    size_t k;
    for (k = 0; k < m; k++) {
        d->soa[k] = x1[2 * idx[k]];
        d->soa[s + k] = x1[2 * idx[k] + 1];
        d->soa[2 * s + k] = x2[2 * idx[k]];
        d->soa[3 * s + k] = x2[2 * idx[k] + 1];
    }
}

/* Matches are counted in chunks of this many, after each of which a count that can no longer
   pass `beat` stops (cannot_pass; the plane samples and the epipole trials). Checked at the same
   places in every code path, so that the paths return the same counts. */
#define COUNT_CHUNK 32

static int cannot_pass(size_t count, size_t k, size_t m, size_t beat)
{
    return k % COUNT_CHUNK == 0 && count + (m - k) <= beat;
}

/* transfer2 of the soa row entry k, the same operations. */
static double transfer2_soa(const tvg__degensac *d, const double H[9], size_t k)
{
    const size_t s = d->n + 4;
    const double p[2] = {d->soa[k], d->soa[s + k]}, q[2] = {d->soa[2 * s + k], d->soa[3 * s + k]};
    return transfer2(H, p, q);
}

static size_t plane_count_plain(const tvg__degensac *d, const double H[9], double tp2, size_t k0,
                                size_t m, size_t count, size_t beat)
{
    size_t k;
    for (k = k0; k < m; k++) {
        if (cannot_pass(count, k, m, beat))
            return count;
        count += transfer2_soa(d, H, k) < tp2;
    }
    return count;
}

#if TVG__AVX2_BUILD
/* Four at a time: the two divisions and the sums of transfer2, lane by lane. */
__attribute__((target("avx2"))) static size_t
plane_count_avx2(const tvg__degensac *d, const double H[9], double tp2, size_t m, size_t beat)
{
    const size_t s = d->n + 4;
    const tvg__v4d zero = {0, 0, 0, 0}, t = {tp2, tp2, tp2, tp2};
    size_t k, count = 0;
    for (k = 0; k + 4 <= m; k += 4) {
        tvg__v4d x, y, u, v, y0, y1, y2, du, dv;
        tvg__v4m ok;
        if (cannot_pass(count, k, m, beat))
            break; /* the tail stops at once, at this k */
        memcpy(&x, d->soa + k, sizeof x);
        memcpy(&y, d->soa + s + k, sizeof y);
        memcpy(&u, d->soa + 2 * s + k, sizeof u);
        memcpy(&v, d->soa + 3 * s + k, sizeof v);
        y0 = H[0] * x + H[1] * y + H[2];
        y1 = H[3] * x + H[4] * y + H[5];
        y2 = H[6] * x + H[7] * y + H[8];
        du = y0 / y2 - u;
        dv = y1 / y2 - v;
        /* transfer2: HUGE_VAL where |y2| is not positive */
        ok = (tvg__v4m)((y2 > zero) | (y2 < zero)) & (tvg__v4m)(du * du + dv * dv < t);
        count += BITS4[_mm256_movemask_pd((__m256d)ok)];
    }
    _mm256_zeroupper();
    return plane_count_plain(d, H, tp2, k, m, count, beat);
}
#endif

/* The first m matches of the soa rows within tp of the plane H: their count, or, once it can no
   longer exceed beat, a count <= beat. */
static size_t plane_count(const tvg__degensac *d, const double H[9], double tp2, size_t m,
                          size_t beat)
{
#if TVG__AVX2_BUILD
    if (tvg__avx2_runs())
        return plane_count_avx2(d, H, tp2, m, beat);
#endif
    return plane_count_plain(d, H, tp2, 0, m, 0, beat);
}

/* B = [l1 p1, l2 p2, l3 p3] with p4 = l1 p1 + l2 p2 + l3 p3 (a projective basis): the
   homography taking (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1) to the four points. */
static int projective_basis(const double *x, const size_t idx[4], double B[9])
{
    double P[9], Pi[9], l[3];
    int k, i;
    for (k = 0; k < 3; k++) {
        P[k] = x[2 * idx[k]];
        P[3 + k] = x[2 * idx[k] + 1];
        P[6 + k] = 1;
    }
    if (!tvg__inv3(P, Pi))
        return 0;
    for (i = 0; i < 3; i++)
        l[i] = Pi[3 * i] * x[2 * idx[3]] + Pi[3 * i + 1] * x[2 * idx[3] + 1] + Pi[3 * i + 2];
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++)
            B[3 * i + k] = P[3 * i + k] * l[k];
    return l[0] != 0 && l[1] != 0 && l[2] != 0;
}

/* The homography through four matches, B2 B1^-1; 0 when three of them are collinear. */
static int four_point_h(const double *x1, const double *x2, const size_t idx[4], double H[9])
{
    double B1[9], B2[9], B1i[9];
    int i, j, k;
    if (!projective_basis(x1, idx, B1) || !projective_basis(x2, idx, B2) || !tvg__inv3(B1, B1i))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            H[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                H[3 * i + j] += B2[3 * i + k] * B1i[3 * k + j];
        }
    return tvg__unit_norm(H, 9) > 0;
}

/* The plane's homography of the matches flagged in d->plane by Hartley's normalised DLT (each
   image's flagged points translated to their centroid and scaled to mean distance sqrt(2), as
   src/dlt.c), from the normal equations of its 2N x 9 system instead of its SVD: with the
   rows (0, -z, v z) and (z, 0, -u z) of a match (z = (x, y, 1) in image 1, (u, v) in image 2,
   normalised) M = A^T A has the 3x3 blocks S, 0, -Su; S, -Sv; Sw for S = sum z z^T, Su =
   sum u z z^T, Sv = sum v z z^T, Sw = sum (u^2 + v^2) z z^T, and h is its smallest
   eigenvector. The SVD of the stacked system of a few thousand members was most of the plane
   search's time (aloe: 3500). 0 when h is not determined (a second small singular value, as
   tvg__dlt judges it: sigma_8 / sigma_1 <= 1e-6) or the eigen-decomposition fails. */
static int plane_fit(const tvg__degensac *d, const double *x1, const double *x2, double H[9])
{
    double c[4] = {0, 0, 0, 0}, s1 = 0, s2 = 0, S[4][6] = {{0}}, M[81], w[9], Z[81], K[9];
    size_t i, k = 0;
    int a, b, j;
    for (i = 0; i < d->n; i++)
        if (d->plane[i]) {
            c[0] += x1[2 * i], c[1] += x1[2 * i + 1];
            c[2] += x2[2 * i], c[3] += x2[2 * i + 1];
            k++;
        }
    if (k < 4)
        return 0;
    for (j = 0; j < 4; j++)
        c[j] /= (double)k;
    for (i = 0; i < d->n; i++)
        if (d->plane[i]) {
            const double a1 = x1[2 * i] - c[0], b1 = x1[2 * i + 1] - c[1];
            const double a2 = x2[2 * i] - c[2], b2 = x2[2 * i + 1] - c[3];
            s1 += sqrt(a1 * a1 + b1 * b1);
            s2 += sqrt(a2 * a2 + b2 * b2);
        }
    s1 = s1 > 0 ? sqrt(2.0) * (double)k / s1 : 1;
    s2 = s2 > 0 ? sqrt(2.0) * (double)k / s2 : 1;
    for (i = 0; i < d->n; i++)
        if (d->plane[i]) {
            const double x = s1 * (x1[2 * i] - c[0]), y = s1 * (x1[2 * i + 1] - c[1]);
            const double u = s2 * (x2[2 * i] - c[2]), v = s2 * (x2[2 * i + 1] - c[3]);
            const double zz[6] = {x * x, x * y, x, y * y, y, 1}, f[4] = {1, u, v, u * u + v * v};
            for (a = 0; a < 4; a++)
                for (j = 0; j < 6; j++)
                    S[a][j] += f[a] * zz[j];
        }
    memset(M, 0, sizeof M);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            static const int sym[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
            const int e = sym[a][b];
            M[9 * a + b] = M[9 * (3 + a) + 3 + b] = S[0][e];
            M[9 * a + 6 + b] = M[9 * (6 + b) + a] = -S[1][e];
            M[9 * (3 + a) + 6 + b] = M[9 * (6 + b) + 3 + a] = -S[2][e];
            M[9 * (6 + a) + 6 + b] = S[3][e];
        }
    if (tvg__sym9_eig(M, w, Z) != TVG_OK || !(w[8] > 0) || !(w[1] > 1e-12 * w[8]))
        return 0;
    /* H = T2^-1 Hn T1 with T = [[s, 0, -s cx], [0, s, -s cy], [0, 0, 1]] */
    for (a = 0; a < 3; a++) {
        K[3 * a] = Z[3 * a] * s1;
        K[3 * a + 1] = Z[3 * a + 1] * s1;
        K[3 * a + 2] = Z[3 * a + 2] - s1 * (Z[3 * a] * c[0] + Z[3 * a + 1] * c[1]);
    }
    for (a = 0; a < 3; a++) {
        H[a] = K[a] / s2 + c[2] * K[6 + a];
        H[3 + a] = K[3 + a] / s2 + c[3] * K[6 + a];
        H[6 + a] = K[6 + a];
    }
    return tvg__unit_norm(H, 9) > 0;
}

/* The plane of the consensus: 3-point samples of homographies compatible with F, the one with
   the most consensus members; when that is not a dominant plane, also 4-point samples of any
   homography (an F fitted to matches of a small plane patch explains them within t without
   being compatible with their homography: in a synthetic rig with 200 matches on a patch of a
   tenth of the image and 50 off it, the F compatible planes of a wrong consensus held 36 of its
   197 matches, and the wrong F was returned as not plane-dominated). The winner is refitted on
   all its members while that keeps them. Returns 0 when no plane was found. */
static int find_plane(tvg__degensac *d, const double *x1, const double *x2, const double F[9],
                      const unsigned char *cons, double tp2, uint64_t *rng)
{
    double e2[3], A[9], H[9];
    size_t *idx = d->off, m = 0, i, best = 0, me, members;
    int trial, round;
    if (!left_epipole(F, e2))
        return 0;
    skew_times(e2, F, A);
    for (i = 0; i < d->n; i++)
        if (cons[i])
            idx[m++] = i;
    if (m < 4)
        return 0;
    me = m < PLANE_EVAL ? m : PLANE_EVAL;
    soa_fill(d, x1, x2, idx, me);
    for (trial = 0; trial < PLANE_TRIALS; trial++) {
        size_t s[3], count;
        s[0] = idx[below(rng, m)];
        s[1] = idx[below(rng, m)];
        s[2] = idx[below(rng, m)];
        if (s[0] == s[1] || s[0] == s[2] || s[1] == s[2] || !compatible_h(A, e2, x1, x2, s, H))
            continue;
        count = plane_count(d, H, tp2, me, best);
        if (count > best) {
            best = count;
            memcpy(d->H, H, sizeof H);
        }
    }
    for (trial = 0; trial < PLANE_TRIALS && (double)best < TVG__PLANE_FOUR_POINT * (double)me;
         trial++) {
        size_t s[4], count;
        s[0] = idx[below(rng, m)];
        s[1] = idx[below(rng, m)];
        s[2] = idx[below(rng, m)];
        s[3] = idx[below(rng, m)];
        if (s[0] == s[1] || s[0] == s[2] || s[0] == s[3] || s[1] == s[2] || s[1] == s[3] ||
            s[2] == s[3] || !four_point_h(x1, x2, s, H))
            continue;
        count = plane_count(d, H, tp2, me, best);
        if (count > best) {
            best = count;
            memcpy(d->H, H, sizeof H);
        }
    }
    if (best < 4)
        return 0;
    members = plane_members(d, x1, x2, d->H, tp2, NULL, d->plane);
    for (round = 0; round < PLANE_REFITS; round++) {
        size_t count;
        /* Hartley's normalisation, not the f0-normalised least squares: about the image's
           origin, the latter tilted the plane of a patch a tenth of the image wide (in the
           synthetic rig above: from 192 members to 36) */
        if (!plane_fit(d, x1, x2, H))
            break;
        count = plane_members(d, x1, x2, H, tp2, NULL, d->trial);
        if (count < members)
            break;
        members = count;
        memcpy(d->H, H, sizeof H);
        memcpy(d->plane, d->trial, d->n);
    }
    return members >= 4;
}

/* ---- the epipole ---------------------------------------------------------------------------- */
/* The off-plane matches (transfer distance at least `tq`) and their lines x2 x (H x1). */
static size_t off_plane(tvg__degensac *d, const double *x1, const double *x2, double tq2)
{
    size_t i, m = 0;
    for (i = 0; i < d->n; i++) {
        const double q[3] = {x2[2 * i], x2[2 * i + 1], 1};
        double y[3];
        if (!(transfer2(d->H, x1 + 2 * i, x2 + 2 * i) >= tq2))
            continue;
        mat_vec(d->H, x1 + 2 * i, y);
        cross(q, y, d->lines + 3 * m);
        d->off[m++] = i;
    }
    soa_fill(d, x1, x2, d->off, m);
    return m;
}

#if TVG__AVX2_BUILD
/* The single-precision copy of match k's form and the bound on the error of its value in single
   precision (flag_epipole_avx2). For a unit e the six weights are at most 1, and the value v =
   sum q_j w_j formed in single precision sees at most six roundings of 2^-24 per term (q_j, w_j,
   the product, three sums of the tree), so it differs from the double value (a few roundings of
   2^-53) by less than 16 2^-24 sum |q_j| plus what underflow adds: 2^-120 covers that with
   subnormals and also where the caller runs with them flushed to zero (FTZ/DAZ), up to 2^-126
   an operation. Where |v| in single precision is not above the bound its sign is taken from the
   double value, so the flags are the double path's. Forms beyond single precision's range get
   an infinite bound (always the double value). */
static void quadf_fill(tvg__degensac *d, size_t k)
{
    const size_t s = d->n + 4, sf = d->n + 8;
    double sum = 0;
    int j;
    for (j = 0; j < 6; j++) {
        sum += fabs(d->quad[(size_t)j * s + k]);
        d->quadf[(size_t)j * sf + k] = (float)d->quad[(size_t)j * s + k];
    }
    d->quadf[6 * sf + k] = sum < 1e36 ? (float)(16 * 0x1p-24 * sum + 0x1p-120) : HUGE_VALF;
}
#endif

/* For F = [e]x H every term of the Sampson test of match k is linear in e: the residual
   x2^T F x1 = e . (y x x2) with y = H x1, (F x1)_12 = rows 1-2 of e x y, and (F^T x2)_12 = rows
   1-2 of H^T (x2 x e). So e^2 < t2 den is e^T M_k e < 0, M_k = r r^T - t2 (sum of the four
   gradient rows' c c^T): six numbers per match, written to d->quad (rows of stride n + 4, the
   off-diagonal ones doubled), and an epipole trial costs six products a match instead of the
   Sampson distance of [e]x H. */
static void quad_fill(tvg__degensac *d, const double *x1, const double *x2, size_t m, double t2)
{
    const size_t s = d->n + 4;
    const double *H = d->H;
    size_t k;
    int i, j;
    for (k = 0; k < m; k++) {
        const double *a = x1 + 2 * d->off[k], *b = x2 + 2 * d->off[k];
        const double q[3] = {b[0], b[1], 1};
        double y[3], c[5][3], M[3][3];
        /* the coefficients of the residual and of the four gradient terms in e */
        const double z[3][3] = {{0, -1, q[1]}, {1, 0, -q[0]}, {-q[1], q[0], 0}};
        mat_vec(H, a, y);
        cross(y, q, c[0]);
        c[1][0] = 0, c[1][1] = y[2], c[1][2] = -y[1];
        c[2][0] = -y[2], c[2][1] = 0, c[2][2] = y[0];
        for (j = 0; j < 3; j++) {
            c[3][j] = H[0] * z[0][j] + H[3] * z[1][j] + H[6] * z[2][j];
            c[4][j] = H[1] * z[0][j] + H[4] * z[1][j] + H[7] * z[2][j];
        }
        for (i = 0; i < 3; i++)
            for (j = i; j < 3; j++)
                M[i][j] = c[0][i] * c[0][j] - t2 * (c[1][i] * c[1][j] + c[2][i] * c[2][j] +
                                                    c[3][i] * c[3][j] + c[4][i] * c[4][j]);
        d->quad[k] = M[0][0];
        d->quad[s + k] = M[1][1];
        d->quad[2 * s + k] = M[2][2];
        d->quad[3 * s + k] = 2 * M[0][1];
        d->quad[4 * s + k] = 2 * M[0][2];
        d->quad[5 * s + k] = 2 * M[1][2];
#if TVG__AVX2_BUILD
        if (d->quadf)
            quadf_fill(d, k);
#endif
    }
}

/* ---- distinct points ------------------------------------------------------------------------ */
/* group[k]: the lowest off-plane index whose point (of x, image 1 or 2) is within `tol` of
   match k's in both coordinates, found over a sort by x (chains of near points join). Then p's
   single[k] says whether match k's group has no other member, for distinct; its seen flags are
   left clear. */
static void group_points(tvg__degensac *d, const double *x, size_t m, double tol, tvg__dg_points *p)
{
    size_t a, b, *group = p->group;
    for (a = 0; a < m; a++) {
        d->keys[a].key = tvg__ascending_key(x[2 * d->off[a]]);
        d->keys[a].index = a;
        group[a] = a;
    }
    tvg__radix_sort(d->keys, d->keys + d->n, m); /* by x, ties in index order */
    for (a = 0; a < m; a++) {
        const double *pa = x + 2 * d->off[d->keys[a].index];
        for (b = a + 1; b < m; b++) {
            const double *pb = x + 2 * d->off[d->keys[b].index];
            if (!(pb[0] - pa[0] <= tol))
                break;
            if (fabs(pb[1] - pa[1]) <= tol) {
                size_t *ga = &group[d->keys[a].index], *gb = &group[d->keys[b].index];
                const size_t g = *ga < *gb ? *ga : *gb;
                *ga = *gb = g;
            }
        }
    }
    /* a chain's members point at members: follow to the root (groups only decrease) */
    for (a = 0; a < m; a++)
        while (group[group[a]] != group[a])
            group[a] = group[group[a]];
    memset(p->seen, 0, m);
    for (a = 0; a < m; a++) /* members per group, counted to 2 */
        p->seen[group[a]] = (unsigned char)(p->seen[group[a]] + (p->seen[group[a]] < 2));
    for (a = 0; a < m; a++)
        p->single[a] = p->seen[group[a]] == 1;
    memset(p->seen, 0, m);
}

/* Match k, flagged and sharing its point in p's image with others: its group counts once. */
static void count_group(const tvg__dg_points *p, size_t k, size_t *touched)
{
    const size_t g = p->group[k];
    if (!p->seen[g]) {
        p->seen[g] = 1;
        p->multi[(*touched)++] = g;
    }
}

/* The flagged matches k <= i < end that share their point in p's image with others. */
static void count_groups(const tvg__dg_points *p, const unsigned char *flag, size_t k, size_t end,
                         size_t *touched)
{
    size_t i;
    for (i = k; i < end; i++)
        if (flag[i] && !p->single[i])
            count_group(p, i, touched);
}

/* The distinct points among the flagged (0 or 1) off-plane matches k < m: the fewer of those in
   image 1 and in image 2. In each image, every flagged match whose point no other shares is one
   (summed eight flags a word), the rare others are counted by group; p->multi is the scratch of
   the groups seen, their seen flags cleared after. */
static size_t distinct(const tvg__degensac *d, const unsigned char *flag, size_t m)
{
    const uint64_t ones = 0x0101010101010101ULL;
    const tvg__dg_points *p1 = &d->points1, *p2 = &d->points2;
    size_t k = 0, c1 = 0, c2 = 0, t1 = 0, t2 = 0, j;
    while (k + 8 <= m) {
        uint64_t sum1 = 0, sum2 = 0; /* byte lanes: at most 31 words, so each byte stays < 32 */
        int w;
        for (w = 0; w < 31 && k + 8 <= m; w++, k += 8) {
            uint64_t f, s1, s2;
            memcpy(&f, flag + k, 8);
            memcpy(&s1, p1->single + k, 8);
            memcpy(&s2, p2->single + k, 8);
            sum1 += f & s1;
            sum2 += f & s2;
            if (f & ~s1)
                count_groups(p1, flag, k, k + 8, &t1);
            if (f & ~s2)
                count_groups(p2, flag, k, k + 8, &t2);
        }
        c1 += (size_t)((sum1 * ones) >> 56);
        c2 += (size_t)((sum2 * ones) >> 56);
    }
    count_groups(p1, flag, k, m, &t1);
    count_groups(p2, flag, k, m, &t2);
    for (; k < m; k++) {
        c1 += flag[k] & p1->single[k];
        c2 += flag[k] & p2->single[k];
    }
    for (j = 0; j < t1; j++)
        p1->seen[p1->multi[j]] = 0;
    for (j = 0; j < t2; j++)
        p2->seen[p2->multi[j]] = 0;
    c1 += t1;
    c2 += t2;
    return c1 < c2 ? c1 : c2;
}

/* Flags the off-plane matches k0 <= k < m within t of F (in[k]), by e^2 < t^2 den without the
   division of the Sampson distance; returns how many. Two at a time (src/sampson_f.h) from the
   soa rows. */

static size_t flag_within_sse2(const tvg__degensac *d, size_t k0, size_t m, const double F[9],
                               double t2, unsigned char *in)
{
    const double *x = d->soa, *y = x + d->n + 4, *u = y + d->n + 4, *v = u + d->n + 4;
    size_t k = k0, count = 0;
#if TVG__LANES == 2
    for (; k + 2 <= m; k += 2) {
        const tvg__mask s = tvg__sampson_f2_below(F, tvg__vset(x[k], x[k + 1]),
                                                  tvg__vset(y[k], y[k + 1]),
                                                  tvg__vset(u[k], u[k + 1]),
                                                  tvg__vset(v[k], v[k + 1]), t2);
        in[k] = TVG__LANE(s, 0) != 0;
        in[k + 1] = TVG__LANE(s, 1) != 0;
        count += (size_t)in[k] + in[k + 1];
    }
#endif
    for (; k < m; k++) {
        const double p[2] = {x[k], y[k]}, q[2] = {u[k], v[k]};
        in[k] = (unsigned char)sampson_below(F, p, q, t2);
        count += in[k];
    }
    return count;
}

/* Four at a time with AVX2 where the processor has it: the same test. */
#if TVG__AVX2_BUILD
__attribute__((target("avx2"))) static size_t
flag_within_avx2(const tvg__degensac *d, size_t m, const double F[9], double t2, unsigned char *in)
{
    const double *px = d->soa, *py = px + d->n + 4, *pu = py + d->n + 4, *pv = pu + d->n + 4;
    size_t k = 0, count = 0;
    for (; k + 4 <= m; k += 4) {
        tvg__v4d x, y, u, v;
        int bits;
        memcpy(&x, px + k, sizeof x);
        memcpy(&y, py + k, sizeof y);
        memcpy(&u, pu + k, sizeof u);
        memcpy(&v, pv + k, sizeof v);
        bits = _mm256_movemask_pd((__m256d)tvg__sampson_f4_below(F, x, y, u, v, t2));
        const uint32_t bytes = tvg__spread4(bits);
        memcpy(in + k, &bytes, 4);
        count += BITS4[bits];
    }
    _mm256_zeroupper();
    return count + flag_within_sse2(d, k, m, F, t2, in);
}
#endif

static size_t flag_within(const tvg__degensac *d, size_t m, const double F[9], double t2,
                          unsigned char *in)
{
#if TVG__AVX2_BUILD
    if (tvg__avx2_runs())
        return flag_within_avx2(d, m, F, t2, in);
#endif
    return flag_within_sse2(d, 0, m, F, t2, in);
}

/* flag_within for F = [e]x H by its quadratic form (quad_fill): w holds e0^2, e1^2, e2^2,
   e0 e1, e0 e2, e1 e2, and the sums are formed in the same order in every path. */
static void epipole_weights(const double e[3], double w[6])
{
    w[0] = e[0] * e[0], w[1] = e[1] * e[1], w[2] = e[2] * e[2];
    w[3] = e[0] * e[1], w[4] = e[0] * e[2], w[5] = e[1] * e[2];
}

/* Inlined into the AVX2 pass too, so compiled there without the switch to SSE encoding. */
TVG__INLINE int quad_below(const tvg__degensac *d, const double w[6], size_t k)
{
    const size_t s = d->n + 4;
    const double *q = d->quad + k;
    return q[0] * w[0] + q[s] * w[1] + q[2 * s] * w[2] + q[3 * s] * w[3] + q[4 * s] * w[4] +
               q[5 * s] * w[5] <
           0;
}

static size_t flag_epipole_sse2(const tvg__degensac *d, size_t k0, size_t m, const double w[6],
                                size_t count, size_t beat, unsigned char *in)
{
    size_t k = k0;
#if TVG__LANES == 2
    const size_t s = d->n + 4;
    const double *q0 = d->quad, *q1 = q0 + s, *q2 = q1 + s, *q3 = q2 + s, *q4 = q3 + s,
                 *q5 = q4 + s;
    const tvg__vec w0 = TVG__VDUP(w[0]), w1 = TVG__VDUP(w[1]), w2 = TVG__VDUP(w[2]),
                   w3 = TVG__VDUP(w[3]), w4 = TVG__VDUP(w[4]), w5 = TVG__VDUP(w[5]);
    const tvg__vec zero = TVG__VDUP(0.0);
    for (; k + 2 <= m; k += 2) {
        tvg__mask below;
        if (cannot_pass(count, k, m, beat))
            return count;
        below = TVG__LT(tvg__vset(q0[k], q0[k + 1]) * w0 + tvg__vset(q1[k], q1[k + 1]) * w1 +
                            tvg__vset(q2[k], q2[k + 1]) * w2 + tvg__vset(q3[k], q3[k + 1]) * w3 +
                            tvg__vset(q4[k], q4[k + 1]) * w4 + tvg__vset(q5[k], q5[k + 1]) * w5,
                        zero);
        in[k] = TVG__LANE(below, 0) != 0;
        in[k + 1] = TVG__LANE(below, 1) != 0;
        count += (size_t)in[k] + in[k + 1];
    }
#endif
    for (; k < m; k++) {
        if (cannot_pass(count, k, m, beat))
            return count;
        in[k] = (unsigned char)quad_below(d, w, k);
        count += in[k];
    }
    return count;
}

#if TVG__AVX2_BUILD
/* Eight matches at a time in single precision (quadf_fill), the lanes within the bound of zero
   decided by the double value (quad_below): the flags and counts of flag_epipole_sse2. */
__attribute__((target("avx2"))) static size_t flag_epipole_avx2(const tvg__degensac *d, size_t m,
                                                                const double w[6], size_t beat,
                                                                unsigned char *in)
{
    const size_t sf = d->n + 8;
    const float *q0 = d->quadf, *q1 = q0 + sf, *q2 = q1 + sf, *q3 = q2 + sf, *q4 = q3 + sf,
                *q5 = q4 + sf, *bound = q5 + sf;
    const __m256 w0 = _mm256_set1_ps((float)w[0]), w1 = _mm256_set1_ps((float)w[1]),
                 w2 = _mm256_set1_ps((float)w[2]), w3 = _mm256_set1_ps((float)w[3]),
                 w4 = _mm256_set1_ps((float)w[4]), w5 = _mm256_set1_ps((float)w[5]);
    const __m256 zero = _mm256_setzero_ps(), sign = _mm256_set1_ps(-0.0f);
    size_t k = 0, count = 0;
    for (; k + 8 <= m; k += 8) {
        __m256 v;
        int bits, near;
        uint32_t lo, hi;
        if (cannot_pass(count, k, m, beat))
            break; /* the tail stops at once, at this k */
        v = _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(q0 + k), w0),
                                                      _mm256_mul_ps(_mm256_loadu_ps(q1 + k), w1)),
                                        _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(q2 + k), w2),
                                                      _mm256_mul_ps(_mm256_loadu_ps(q3 + k), w3))),
                          _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(q4 + k), w4),
                                        _mm256_mul_ps(_mm256_loadu_ps(q5 + k), w5)));
        bits = _mm256_movemask_ps(_mm256_cmp_ps(v, zero, _CMP_LT_OQ));
        near = _mm256_movemask_ps(
            _mm256_cmp_ps(_mm256_andnot_ps(sign, v), _mm256_loadu_ps(bound + k), _CMP_NGT_UQ));
        if (near) {
            int j;
            for (j = 0; j < 8; j++)
                if (near >> j & 1)
                    bits = (bits & ~(1 << j)) | quad_below(d, w, k + (size_t)j) << j;
        }
        lo = tvg__spread4(bits & 15);
        hi = tvg__spread4(bits >> 4);
        memcpy(in + k, &lo, 4);
        memcpy(in + k + 4, &hi, 4);
        count += (size_t)BITS4[bits & 15] + BITS4[bits >> 4];
    }
    _mm256_zeroupper();
    return flag_epipole_sse2(d, k, m, w, count, beat, in);
}
#endif

static size_t flag_epipole(const tvg__degensac *d, size_t m, const double e[3], size_t beat,
                           unsigned char *in)
{
    double w[6];
    epipole_weights(e, w);
#if TVG__AVX2_BUILD
    if (d->quadf) /* allocated only where the AVX2 code runs */
        return flag_epipole_avx2(d, m, w, beat, in);
#endif
    return flag_epipole_sse2(d, 0, m, w, 0, beat, in);
}

/* The support of the count flagged matches in `in`: its count in distinct points, and in *own
   how many of them are not flagged in `against` (NULL: all of them). When at most beat matches
   are flagged, the count (in distinct points, at most the matches) cannot pass beat: then that
   number (flag_epipole may have stopped early with a number <= beat) is returned as the count
   and as own (a search trial that cannot beat the best needs neither; with beat 0 both are the
   exact 0). */
static size_t support_from(const tvg__degensac *d, size_t m, size_t count, const unsigned char *in,
                           const unsigned char *against, size_t beat, size_t *own)
{
    size_t k;
    if (count <= beat) {
        *own = count;
        return count;
    }
    count = distinct(d, in, m);
    if (!against) {
        *own = count;
        return count;
    }
    for (k = 0; k < m; k++)
        d->in[k] = in[k] && !against[k];
    *own = distinct(d, d->in, m);
    return count;
}

/* The off-plane matches within t of F, their support as support_from's; flag (NULL: scratch)
   receives them. */
static size_t support_of(const tvg__degensac *d, size_t m, const double F[9],
                         const unsigned char *against, double t2, unsigned char *flag, size_t *own)
{
    unsigned char *in = flag ? flag : d->in;
    return support_from(d, m, flag_within(d, m, F, t2, in), in, against, 0, own);
}

/* The same for the plane-and-parallax F = [e]x H (written to F), by its quadratic form at the
   analysis's t (quad_fill); a trial that cannot pass beat stops early (flag_epipole). */
static size_t epipole_support(const tvg__degensac *d, size_t m, const double e[3],
                              const unsigned char *against, size_t beat, double F[9],
                              unsigned char *flag, size_t *own)
{
    unsigned char *in = flag ? flag : d->in;
    if (F)
        skew_times(e, d->H, F);
    return support_from(d, m, flag_epipole(d, m, e, beat, in), in, against, beat, own);
}

/* A rival must be supported mostly by matches of its own: at least half of its support is not
   the best epipole's. Epipoles near each other share their support and are one answer. */
static int admissible(size_t count, size_t own, const unsigned char *against)
{
    return !against || 2 * own >= count;
}

/* The epipole minimising the linearised Sampson cost of the supporting lines: the smallest
   eigenvector of sum l l^T / (|(F x1)_12|^2 + |(F^T x2)_12|^2), weights at the current e. */
static int refit_epipole(const tvg__degensac *d, const double *x1, const double *x2, size_t m,
                         const unsigned char *flag, double e[3])
{
    double S[9] = {0}, F[9];
    size_t k;
    int i, j;
    skew_times(e, d->H, F);
    for (k = 0; k < m; k++) {
        const size_t p = d->off[k];
        const double *l = d->lines + 3 * k, *a = x1 + 2 * p, *b = x2 + 2 * p;
        double w;
        if (!flag[k])
            continue;
        (void)sampson_terms(F, a, b, &w);
        if (!(w > 0))
            continue;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                S[3 * i + j] += l[i] * l[j] / w;
    }
    return smallest_eigenvector3(S, e);
}

/* A candidate of the search: a full F (normalised, unit norm), its support and its flags. */
typedef struct {
    double F[9];
    size_t count;
    unsigned char *flag; /* per off-plane match */
} candidate;

/* Local optimisation of a candidate in the full family of F (Chum, Matas and Kittler, "Locally
   optimized RANSAC", DAGM 2003): the 8-point F of all matches within t of it (the plane and its
   off-plane support), while the off-plane support grows. The plane-and-parallax F = [e]x H
   inherits the error of H, which grows away from the plane's matches: on the demo's stereo pairs
   the true epipole in that family kept, on many seeds, a third to two thirds of the off-plane
   support of the consensus's (unconstrained) F. */
static void optimise(tvg__degensac *d, const double *x1, const double *x2, size_t m,
                     const unsigned char *against, double t2, candidate *c)
{
    const size_t span = d->n < LO_SPAN ? d->n : LO_SPAN;
    int round;
    for (round = 0; round < LO_ROUNDS; round++) {
        double F[9];
        size_t i, count, own;
        tvg__sampson_f_all(c->F, x1, x2, span, d->d2);
        for (i = 0; i < span; i++)
            d->in[i] = d->d2[i] < t2;
        memcpy(F, c->F, sizeof F);
        if (tvg__fquick_fit(x1, x2, span, d->in, span, d->off + d->n, F) != TVG_OK)
            return;
        count = support_of(d, m, F, against, t2, d->trial, &own);
        if (count <= c->count || !admissible(count, own, against))
            return;
        c->count = count;
        memcpy(c->F, F, sizeof F);
        memcpy(c->flag, d->trial, m);
    }
}

/* The plane-and-parallax candidate of epipole e, refined: reweighted least squares of e on its
   support, then the local optimisation of the full F. */
static void parallax_candidate(tvg__degensac *d, const double *x1, const double *x2, size_t m,
                               const unsigned char *against, double t2, const double e[3],
                               candidate *c)
{
    double er[3], F[9];
    size_t own, count;
    int round;
    c->count = epipole_support(d, m, e, against, 0, c->F, c->flag, &own);
    if (!admissible(c->count, own, against)) {
        c->count = 0;
        return;
    }
    memcpy(er, e, sizeof er);
    for (round = 0; round < EPIPOLE_REFITS; round++) {
        if (!refit_epipole(d, x1, x2, m, c->flag, er))
            break;
        count = epipole_support(d, m, er, against, 0, F, d->trial, &own);
        if (count < c->count || !admissible(count, own, against))
            break;
        c->count = count;
        memcpy(c->F, F, sizeof F);
        memcpy(c->flag, d->trial, m);
    }
    optimise(d, x1, x2, m, against, t2, c);
}

/* The best-supported F of the off-plane matches (an admissible rival of `against` when that is
   not NULL), started from `start` (the consensus's F; NULL: none): 2-point samples of the
   epipole in the family [e]x H, every sample better than the previous ones refined (LO). All
   PARALLAX_TRIALS samples are drawn: two lines of a nearly rectified rig meet far off, and most
   pairs of true off-plane matches give an epipole that few lines pass near, so a stop at the
   confidence of the sample's inlier ratio ended the search early on the demo's stereo pairs (on
   some seeds with a third of the support of the true epipole). Returns the support; F and flag
   are written when it is nonzero. */
static size_t search_epipole(tvg__degensac *d, const double *x1, const double *x2, size_t m,
                             const unsigned char *against, const double *start, double t2,
                             uint64_t *rng, double F[9], unsigned char *flag)
{
    const size_t me = m < PARALLAX_EVAL ? m : PARALLAX_EVAL;
    size_t best_sample = 0, own;
    candidate best = {{0}, 0, flag}, c = {{0}, 0, d->cand};
    int trial;
    if (m < 2)
        return 0;
    memset(flag, 0, m);
    if (start) {
        memcpy(best.F, start, sizeof best.F);
        best.count = support_of(d, m, start, against, t2, best.flag, &own);
        optimise(d, x1, x2, m, against, t2, &best);
    }
    for (trial = 0; trial < PARALLAX_TRIALS; trial++) {
        const size_t a = below(rng, me), b = below(rng, me);
        double e[3];
        size_t count;
        if (a == b)
            continue;
        cross(d->lines + 3 * a, d->lines + 3 * b, e);
        if (!(tvg__unit_norm(e, 3) > 0))
            continue;
        count = epipole_support(d, me, e, against, best_sample, NULL, NULL, &own);
        if (count <= best_sample || !admissible(count, own, against))
            continue;
        best_sample = count;
        parallax_candidate(d, x1, x2, m, against, t2, e, &c);
        if (c.count > best.count) {
            best.count = c.count;
            memcpy(best.F, c.F, sizeof best.F);
            memcpy(best.flag, c.flag, m);
        }
    }
    if (best.count > 0) {
        memcpy(F, best.F, sizeof best.F);
        tvg__unit_norm(F, 9);
    }
    return best.count;
}

/* ---- the analysis --------------------------------------------------------------------------- */
int tvg__degensac_init(tvg__degensac *d, size_t n)
{
    memset(d, 0, sizeof *d);
    d->n = n;
    d->verdict = TVG__DG_PENDING;
    d->plane = malloc(10 * n);
    d->off = malloc(6 * n * sizeof *d->off);
    d->lines = malloc(4 * n * sizeof *d->lines);
    d->keys = malloc(2 * n * sizeof *d->keys);
    d->soa = malloc(10 * (n + 4) * sizeof *d->soa);
#if TVG__AVX2_BUILD
    if (tvg__avx2_runs()) { /* only flag_epipole_avx2 reads it */
        d->quadf = malloc(7 * (n + 8) * sizeof *d->quadf);
        if (!d->quadf) {
            tvg__degensac_free(d);
            return TVG_ENOMEM;
        }
    }
#endif
    if (!d->plane || !d->off || !d->lines || !d->keys || !d->soa) {
        tvg__degensac_free(d);
        return TVG_ENOMEM;
    }
    d->support = d->plane + n;
    d->rival = d->plane + 2 * n;
    d->points1.seen = d->plane + 3 * n;
    d->points2.seen = d->plane + 4 * n;
    d->in = d->plane + 5 * n;
    d->cand = d->plane + 6 * n;
    d->trial = d->plane + 7 * n;
    d->points1.single = d->plane + 8 * n;
    d->points2.single = d->plane + 9 * n;
    d->points1.group = d->off + 2 * n;
    d->points2.group = d->off + 3 * n;
    d->points1.multi = d->off + 4 * n;
    d->points2.multi = d->off + 5 * n;
    d->d2 = d->lines + 3 * n;
    d->quad = d->soa + 4 * (n + 4);
    return TVG_OK;
}

void tvg__degensac_free(tvg__degensac *d)
{
    free(d->plane);
    free(d->off);
    free(d->lines);
    free(d->keys);
    free(d->soa);
    free(d->quadf);
    d->quadf = NULL;
    d->keys = NULL;
    d->soa = d->quad = NULL;
    d->plane = d->support = d->rival = d->in = d->cand = d->trial = NULL;
    d->off = NULL;
    d->lines = d->d2 = NULL;
    memset(&d->points1, 0, sizeof d->points1);
    memset(&d->points2, 0, sizeof d->points2);
}

static size_t count_flags(const unsigned char *f, size_t n)
{
    size_t i, k = 0;
    for (i = 0; i < n; i++)
        k += f[i];
    return k;
}

/* McNemar's test of two supports of the same off-plane matches: with b the distinct points only
   `a` supports and c those only `other` supports, each match that tells the two apart is, when
   they are equally good, equally likely to be either's, and b - c has standard deviation
   sqrt(b + c). `a` is better beyond that noise when b - c >= z sqrt(b + c). Matches both
   support say nothing about which is right. */
static int clearly_more(tvg__degensac *d, size_t m, const unsigned char *a,
                        const unsigned char *other)
{
    size_t k, b, c;
    for (k = 0; k < m; k++)
        d->trial[k] = a[k] && !other[k];
    b = distinct(d, d->trial, m);
    for (k = 0; k < m; k++)
        d->trial[k] = other[k] && !a[k];
    c = distinct(d, d->trial, m);
    return (double)b - (double)c >= TVG__RIVAL_Z * sqrt((double)(b + c)) && b > c;
}

/* The MSAC cost of F on all matches at the threshold t: sum min(d^2, t^2). */
static double msac_cost(const tvg__degensac *d, const double *x1, const double *x2,
                        const double F[9], double t2)
{
    double cost = 0;
    size_t i;
    tvg__sampson_f_all(F, x1, x2, d->n, d->d2);
    for (i = 0; i < d->n; i++)
        cost += d->d2[i] < t2 ? d->d2[i] : t2;
    return cost;
}

/* The rule of TVG__RIVAL_RATIO and TVG__RIVAL_Z: S - R >= z sqrt(S + R), the difference of two
   independent counts, as the rival's support is mostly its own; it is the more cautious test,
   and both counts are the best of a search. */
static int rival_comparable(size_t best, size_t rival)
{
    const double s = (double)best, r = (double)rival;
    return r >= TVG__RIVAL_RATIO * s || s - r < TVG__RIVAL_Z * sqrt(s + r);
}

int tvg__degensac_analyse(tvg__degensac *d, const double *x1, const double *x2, size_t n,
                          const double F[9], const unsigned char *cons, double t, uint64_t seed)
{
    const double tp = TVG__PLANE_FACTOR * t, tq = TVG__PARALLAX_FACTOR * t;
    uint64_t rng = seed ^ 0x5bd1e9955bd1e995ULL;
    double F_rival[9];
    size_t m, i, own;
    int distinct_answer;
    d->verdict = TVG__DG_FREE;
    d->n_consensus = count_flags(cons, n);
    d->n_plane = d->n_off = d->n_support = d->n_rival = d->n_cons_support = 0;
    if (!find_plane(d, x1, x2, F, cons, tp * tp, &rng))
        return TVG_OK;
    for (i = 0; i < n; i++)
        d->n_plane += d->plane[i] && cons[i];
    if ((double)d->n_plane < TVG__PLANE_DOMINANT * (double)d->n_consensus)
        return TVG_OK;
    m = d->n_off = off_plane(d, x1, x2, tq * tq);
    quad_fill(d, x1, x2, m, t * t);
    group_points(d, x1, m, TVG__SAME_POINT * t, &d->points1);
    group_points(d, x2, m, TVG__SAME_POINT * t, &d->points2);
    d->n_support = search_epipole(d, x1, x2, m, NULL, F, t * t, &rng, d->F, d->support);
    if (d->n_support < TVG__OFF_MIN || !left_epipole(d->F, d->e2)) {
        d->verdict = TVG__DG_NO_PARALLAX;
        return TVG_OK;
    }
    d->n_rival = search_epipole(d, x1, x2, m, d->support, NULL, t * t, &rng, F_rival, d->rival);
    /* the consensus's own F is an answer too: when most of its off-plane support is not the
       best's, it is a rival like the searched one */
    d->n_cons_support = support_of(d, m, F, d->support, t * t, d->cand, &own);
    distinct_answer = admissible(d->n_cons_support, own, d->support);
    if (distinct_answer && d->n_cons_support > d->n_rival)
        d->n_rival = d->n_cons_support;
    if (rival_comparable(d->n_support, d->n_rival)) {
        d->verdict = TVG__DG_AMBIGUOUS;
        return TVG_OK;
    }
    /* the parallax's F replaces the consensus's, when that is the same answer, only when it is
       clearly better supported off the plane or better by the engine's own objective (the MSAC
       cost on all matches at t): on aloe (8801 SIFT matches, 77 % inliers) a replacement by a
       few more off-plane matches cost 26 % and 42 % more at the scoring threshold than the
       consensus's model (seeds 3 and 5), and the refit from it ended 10-23 px off the true F.
       The support test is paired: on the demo's stereo 08, seed 0, a consensus 13 px off the
       true F had C = 41 against S = 55, not apart by 3 sqrt(S + C), but of the matches telling
       them apart 16 were the best's and 2 the consensus's (z = 3.3); on seeds 13, 18, 23, 39 and
       47 (z = 1.2-2.0) the consensus cost 6-10 % more than the parallax's F, and its refit ended
       12-16 px off */
    if (!distinct_answer && !clearly_more(d, m, d->support, d->cand) &&
        !(msac_cost(d, x1, x2, d->F, t * t) < msac_cost(d, x1, x2, F, t * t))) {
        d->verdict = TVG__DG_AGREE;
        return TVG_OK;
    }
    d->verdict = TVG__DG_REPLACED;
    return TVG_OK;
}
