/* SPDX-License-Identifier: MIT */
/* The homography as a model of the sample consensus: 4-point samples, the exact H of a sample,
   the Sampson distance for scoring, least squares for local optimisation, and the caller's
   method for the final refit. Distances are those of f0-normalised points. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "consensus.h"
#include "fns.h"
#include "homography_fit.h"
#include "hyperls.h"
#include "model_h.h"
#include "avx2.h"
#include "simd.h"
#include "small.h"
#include "tvg.h"

/* A model has at least this many inliers: twice a minimal sample, so that its inliers say
   something beyond the sample that made it. */
#define MIN_SUPPORT 8
/* Three points of a sample closer to a line than this (twice a triangle's area relative to the
   points' mean squared spread) do not fix a homography. */
#define SAMPLE_AREA 1e-6

/* Twice the signed area of the triangle a, b, c. */
static double area2(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* A minimal sample fixes a homography only if no three of its points are collinear in either image;
   and a homography of a plane seen from the front keeps the orientation of every triangle or
   reverses every one: a sample whose orientations disagree cannot be all inliers. */
static int sample_ok(const double *x1, const double *x2, double scale2)
{
    static const int tri[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    int k, sign = 0;
    for (k = 0; k < 4; k++) {
        const double a1 = area2(x1 + 2 * tri[k][0], x1 + 2 * tri[k][1], x1 + 2 * tri[k][2]);
        const double a2 = area2(x2 + 2 * tri[k][0], x2 + 2 * tri[k][1], x2 + 2 * tri[k][2]);
        const int s = (a1 > 0) == (a2 > 0) ? 1 : -1;
        if (!(fabs(a1) > SAMPLE_AREA * scale2) || !(fabs(a2) > SAMPLE_AREA * scale2))
            return 0;
        if (sign == 0)
            sign = s;
        else if (s != sign)
            return 0;
    }
    return 1;
}

/* The 3x3 A whose columns are the first three points scaled so that they sum to the fourth
   (homogeneous): A maps the projective basis onto the points. Returns 0 if singular. */
static int basis(const double *x, double A[9])
{
    const double m[9] = {x[0], x[2], x[4], x[1], x[3], x[5], 1, 1, 1};
    double inv[9], l[3];
    int i, j;
    if (!tvg__inv3(m, inv))
        return 0;
    for (i = 0; i < 3; i++)
        l[i] = inv[3 * i] * x[6] + inv[3 * i + 1] * x[7] + inv[3 * i + 2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A[3 * i + j] = m[3 * i + j] * l[j];
    return 1;
}

/* H = B A^-1 for four correspondences: 1 model, or 0 when the sample fixes none. */
static int solve(const double *x1, const double *x2, double *h)
{
    double A[9], B[9], Ai[9];
    if (!basis(x1, A) || !basis(x2, B) || !tvg__inv3(A, Ai))
        return 0;
    tvg__matmul(B, Ai, 3, 3, 3, h);
    return tvg__unit_norm(h, 9) > 0;
}

/* The Sampson distance, two points at a time (src/simd.h). */
#define KFN(name) name##_sse2
#include "model_h_sampson.h"
#undef KFN

static void residuals_sse2(const double *h, const double *x1, const double *x2, size_t n,
                           double *d2)
{
    size_t i = 0;
#if TVG__LANES == 2
    for (; i + 2 <= n; i += 2) {
        const double *a = x1 + 2 * i, *b = x2 + 2 * i;
        const tvg__vec d = sampson_sse2(h, tvg__vset(a[0], a[2]), tvg__vset(a[1], a[3]),
                                        tvg__vset(b[0], b[2]), tvg__vset(b[1], b[3]));
        d2[i] = TVG__LANE(d, 0);
        d2[i + 1] = TVG__LANE(d, 1);
    }
#endif
    for (; i < n; i++) {
        const double *a = x1 + 2 * i, *b = x2 + 2 * i;
        const tvg__vec d = sampson_sse2(h, TVG__VDUP(a[0]), TVG__VDUP(a[1]), TVG__VDUP(b[0]),
                                        TVG__VDUP(b[1]));
        d2[i] = TVG__LANE(d, 0);
    }
}

/* The scoring distance of n points (tvg__model.residuals): AVX2 where it runs, else SSE2. */
static void residuals(const double *h, const double *x1, const double *x2, size_t n, double *d2);

static int degenerate(const tvg__consensus *c, const double *s1, const double *s2)
{
    return !sample_ok(s1, s2, c->scale2);
}

/* ---- the quick fit of local optimisation: no LAPACK ---------------------------------------- */
/* Local optimisation fits at most this many points of its mask: the first ones, a random subset
   since the engine keeps the points in random order. The fit only has to find the basin and the
   inliers; the final refit, on all of them, is the accurate one. graf1 -> graf3, 400 seeds: all
   in the true plane's basin with 128 (0.427-0.484 px, 5 % less time) and with 256 (0.427-0.439). */
#define LO_POINTS 128

/* M = sum over the chosen points of r1 r1^T + r2 r2^T, the first two rows of the DLT system
   x2 x (h x1) = 0: with a = (x, y, 1), r1 = (0, -a, v a), r2 = (a, 0, -u a), so that M is made of
   the four sums of a a^T weighted by 1, u, v and u^2 + v^2 (6 distinct entries each). Two points
   at a time. */
static void dlt_normal(const tvg__consensus *c, const unsigned char *mask, double M[81])
{
    tvg__vec s[4][6];
    double t[4][6];
    size_t i, m = 0, pick[LO_POINTS + 1];
    int w, j, k, l;
    /* without a branch: the mask's bytes are random, and mispredicted branches took a third of
       the time of fit */
    pick[0] = 0; /* read below even when no point is chosen */
    for (i = 0; i < c->n && m < LO_POINTS; i++) {
        pick[m] = i;
        m += mask[i] != 0;
    }
    pick[m] = pick[0]; /* an odd count: the pair's second lane gets weight 0 */
    for (w = 0; w < 4; w++)
        for (k = 0; k < 6; k++)
            s[w][k] = TVG__VDUP(0.0);
    for (i = 0; i < m; i += TVG__LANES) {
        const double *a0 = c->x1 + 2 * pick[i], *b0 = c->x2 + 2 * pick[i];
#if TVG__LANES == 2
        const double *a1 = c->x1 + 2 * pick[i + 1], *b1 = c->x2 + 2 * pick[i + 1];
        const tvg__vec x = tvg__vset(a0[0], a1[0]), y = tvg__vset(a0[1], a1[1]);
        const tvg__vec u = tvg__vset(b0[0], b1[0]), v = tvg__vset(b0[1], b1[1]);
        const tvg__vec g = tvg__vset(1.0, i + 1 < m ? 1.0 : 0.0);
#else
        const tvg__vec x = a0[0], y = a0[1], u = b0[0], v = b0[1], g = 1.0;
#endif
        const tvg__vec gx = g * x, gy = g * y;
        const tvg__vec aa[6] = {gx * x, gx * y, gx, gy * y, gy, g};
        const tvg__vec wt[3] = {u, v, u * u + v * v};
        for (k = 0; k < 6; k++) {
            s[0][k] += aa[k];
            s[1][k] += wt[0] * aa[k];
            s[2][k] += wt[1] * aa[k];
            s[3][k] += wt[2] * aa[k];
        }
    }
    for (w = 0; w < 4; w++)
        for (k = 0; k < 6; k++) {
            t[w][k] = TVG__LANE(s[w][k], 0);
#if TVG__LANES == 2
            t[w][k] += TVG__LANE(s[w][k], 1);
#endif
        }
    {
        /* block (r, c) of M is coef[r][c] times the weighted a a^T sum, wsel[r][c] */
        static const int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
        static const int wsel[3][3] = {{0, -1, 1}, {-1, 0, 2}, {1, 2, 3}};
        static const double sign[3][3] = {{1, 0, -1}, {0, 1, -1}, {-1, -1, 1}};
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++) {
                    int q;
                    for (q = 0; q < 3; q++)
                        M[9 * (3 * j + l) + 3 * k + q] = wsel[j][k] < 0
                                                             ? 0
                                                             : sign[j][k] *
                                                                   t[wsel[j][k]][idx[l][q]];
                }
    }
}

/* Cholesky factor L (lower, row-major) of the symmetric positive definite 9x9 A; 0 if A is not
   numerically positive definite. */
static int cholesky9(const double A[81], double L[81])
{
    int i, j, k;
    memset(L, 0, 81 * sizeof *L);
    for (j = 0; j < 9; j++) {
        double d = A[9 * j + j];
        for (k = 0; k < j; k++)
            d -= L[9 * j + k] * L[9 * j + k];
        if (!(d > 0))
            return 0;
        L[9 * j + j] = sqrt(d);
        for (i = j + 1; i < 9; i++) {
            double t = A[9 * i + j];
            for (k = 0; k < j; k++)
                t -= L[9 * i + k] * L[9 * j + k];
            L[9 * i + j] = t / L[9 * j + j];
        }
    }
    return 1;
}

/* x = (L L^T)^-1 b, in place. */
static void cholesky9_solve(const double L[81], double x[9])
{
    int i, k;
    for (i = 0; i < 9; i++) {
        for (k = 0; k < i; k++)
            x[i] -= L[9 * i + k] * x[k];
        x[i] /= L[9 * i + i];
    }
    for (i = 8; i >= 0; i--) {
        for (k = i + 1; k < 9; k++)
            x[i] -= L[9 * k + i] * x[k];
        x[i] /= L[9 * i + i];
    }
}

/* Shift of the inverse iteration, relative to the trace of M: makes M + shift I positive definite
   when M is singular (noise-free inliers) and costs nothing in accuracy, as the gap between the
   two smallest eigenvalues of M is many orders larger. */
#define LO_SHIFT 1e-12
#define LO_INVERSE_STEPS 3

/* The algebraic least-squares h of the points of mask: the smallest eigenvector of M, by inverse
   iteration from the model the mask came from (h on entry), which is close to it. */
static int fit(const tvg__consensus *c, const unsigned char *mask, double *h)
{
    double M[81], L[81], tr = 0;
    int i, k;
    dlt_normal(c, mask, M);
    for (i = 0; i < 9; i++)
        tr += M[10 * i];
    if (!(tr > 0) || !isfinite(tr))
        return TVG_EDEGENERATE;
    for (i = 0; i < 9; i++)
        M[10 * i] += LO_SHIFT * tr;
    if (!cholesky9(M, L) || tvg__unit_norm(h, 9) == 0)
        return TVG_EDEGENERATE;
    for (k = 0; k < LO_INVERSE_STEPS; k++) {
        cholesky9_solve(L, h);
        if (!(tvg__unit_norm(h, 9) > 0))
            return TVG_EDEGENERATE;
    }
    return TVG_OK;
}

/* A refit round whose inlier set changes only decides the next set, and its FNS stops within
   about this (unit h) of its minimum: 1e-8 is 2 iterations from the start on graf1 -> graf3
   instead of 3, and the same sets and results (H within 1e-12 of FNS run to its tolerance in
   every round, 100 seeds, graf and the synthetic sets). The round whose set stays goes on to
   FNS's tolerance. */
#define SET_TOL 1e-8

/* FNS from a nearby start instead of from HyperLS: the previous round's H (pixels), where the few
   points that entered or left the inlier set move the minimum little, or in the first round the
   settled basin's model (normalised). It converges in fewer iterations, to the same minimum of
   the Sampson cost, to FNS's tolerance. hn: the start on entry, FNS's iterate (f0-normalised) on
   return. */
static int fns_from_start(const tvg__consensus *c, const tvg__hopt *o, size_t m, int predict,
                          double hn[9], int *iterations, int *predicted)
{
    if (c->refit_prev) {
        if (!tvg__h_to_normalised(c->refit_prev, o->f0, hn))
            return TVG_EDEGENERATE;
    } else if (!tvg__h_to_normalised(c->refit_start, 1.0, hn))
        return TVG_EDEGENERATE;
    *predicted = 0;
    return predict ? tvg__fns_warm(c->g1, c->g2, m, o->f0, o->max_iter, o->tol,
                                   o->tol > SET_TOL ? o->tol : SET_TOL, hn, iterations, predicted)
                   : tvg__fns(c->g1, c->g2, m, o->f0, o->max_iter, o->tol, hn, iterations);
}

/* Pixel H of FNS's iterate hn and the distances d2 of all points from it. */
static int fns_result(const tvg__consensus *c, const tvg__hopt *o, const double hn[9], double Hp[9],
                      double *d2)
{
    double hu[9], hs[9];
    if (!tvg__h_to_normalised(hn, 1.0, hu) || !tvg__h_to_pixels(hu, o->f0, Hp) ||
        !tvg__h_to_normalised(Hp, c->f0, hs))
        return TVG_EDEGENERATE;
    residuals(hs, c->x1, c->x2, c->n, d2);
    return TVG_OK;
}

/* 1 when the points within the inlier threshold by d2 are not exactly those of mask. */
static int set_changes(const tvg__consensus *c, const unsigned char *mask, const double *d2)
{
    size_t i, changed = 0;
    for (i = 0; i < c->n; i++)
        changed += (d2[i] < c->t2) != (mask[i] != 0);
    return changed > 0;
}

/* The warm FNS refit. A round whose inlier set then changes is refitted again, and only its set
   matters: it stops one iteration early (tvg__fns_warm: within about tol of the minimum). A round
   whose set stays (or the last round) goes on with FNS's own stopping rule, so that the returned
   H is FNS's minimum of its inliers to FNS's precision, not only to tol (the same iterate as
   tvg__fns from the same start). */
static int refit_warm(const tvg__consensus *c, const tvg__hopt *o, const unsigned char *mask,
                      size_t m, double Hp[9], double *d2)
{
    double hn[9];
    int iterations, more, predicted, st;
    st = fns_from_start(c, o, m, !c->refit_last, hn, &iterations, &predicted);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    st = fns_result(c, o, hn, Hp, d2);
    if (st != TVG_OK || !predicted || set_changes(c, mask, d2) || iterations >= o->max_iter)
        return st;
    st = tvg__fns(c->g1, c->g2, m, o->f0, o->max_iter - iterations, o->tol, hn, &more);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    return fns_result(c, o, hn, Hp, d2);
}

/* The caller's method on the inliers; the distances of all points from it are the scoring's
   Sampson distance (two rows of x2 x H x1: the same first-order distance as the rank-2 weights of
   FNS, without the 9x9 accumulation that FNS needs and this does not). */
static int refit(const tvg__consensus *c, const unsigned char *mask, double *H, double *d2)
{
    const tvg__model_h_ctx *ctx = c->model_ctx;
    const size_t m = tvg__consensus_gather(c, mask);
    double Hp[9], hn[9];
    int iterations, st;
    if ((c->refit_prev || c->refit_start) && ctx->refine_method == TVG_HOMOGRAPHY_FNS) {
        st = refit_warm(c, &ctx->hopt, mask, m, Hp, d2);
        if (st != TVG_OK)
            return st;
        memcpy(H, Hp, sizeof Hp);
        return TVG_OK;
    }
    st = tvg__homography_fit(c->g1, c->g2, m, ctx->refine_method, &ctx->hopt, Hp, NULL,
                             &iterations);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    if (!tvg__h_to_normalised(Hp, c->f0, hn))
        return TVG_EDEGENERATE;
    residuals(hn, c->x1, c->x2, c->n, d2);
    memcpy(H, Hp, sizeof Hp);
    return TVG_OK;
}

/* ---- fused scoring: the Sampson distance and the MSAC sums in registers --------------------- */
/* (two lanes or more: one lane keeps msac's residuals path) */
#if TVG__LANES == 2

/* A block's odd last point: its distance in lane 0, as residuals_sse2 gives it, +inf in lane 1. */
TVG__INLINE tvg__vec sampson_last(const double *h, const double *a, const double *b)
{
    tvg__vec d = sampson_sse2(h, TVG__VDUP(a[0]), TVG__VDUP(a[1]), TVG__VDUP(b[0]),
                              TVG__VDUP(b[1]));
    TVG__LANE(d, 1) = HUGE_VAL;
    return d;
}

#  define KDIST(h, x, y, u, v) sampson_sse2(h, x, y, u, v)
#  define KDIST_LAST(h, a, b) sampson_last(h, a, b)
#  include "score_block_kernel.h"
#  undef KDIST_LAST
#  undef KDIST

/* AVX2 where the compiler can target it (GCC, Clang on x86), chosen per call when the processor
   and the system support it: four points at a time, the same results. */
#  if TVG__AVX2_BUILD
#    include "avx2_begin.h"
#    define KFN(name) name##_avx2
#    include "model_h_sampson.h"
#    undef KFN
#    define KDIST(h, x, y, u, v) sampson_avx2(h, x, y, u, v)
#    include "score_block_kernel.h"
#    undef KDIST

static void residuals_avx2(const double *h, const double *x1, const double *x2, size_t n,
                           double *d2)
{
    size_t k;
    for (k = 0; k + 4 <= n; k += 4) {
        tvg__vec x, y, u, v;
        load4(x1 + 2 * k, &x, &y);
        load4(x2 + 2 * k, &u, &v);
        _mm256_storeu_pd(d2 + k, (__m256d)sampson_avx2(h, x, y, u, v));
    }
    _mm256_zeroupper(); /* residuals_sse2 and the caller are SSE code (src/avx2.h) */
    if (k < n)
        residuals_sse2(h, x1 + 2 * k, x2 + 2 * k, n - k, d2 + k);
}
#    include "avx2_end.h"
#  endif

static void residuals(const double *h, const double *x1, const double *x2, size_t n, double *d2)
{
#  if TVG__AVX2_BUILD
    if (tvg__avx2_runs()) {
        residuals_avx2(h, x1, x2, n, d2);
        return;
    }
#  endif
    residuals_sse2(h, x1, x2, n, d2);
}

#  define SCORE_BLOCK score_block
#else
static void residuals(const double *h, const double *x1, const double *x2, size_t n, double *d2)
{
    residuals_sse2(h, x1, x2, n, d2);
}

#  define SCORE_BLOCK NULL
#endif

const tvg__model tvg__model_homography = {.sample_size = 4,
                                          .min_support = MIN_SUPPORT,
                                          .degenerate = degenerate,
                                          .solve = solve,
                                          .residuals = residuals,
                                          .fit = fit,
                                          .refit = refit,
                                          .models_per_sample = 1.0,
                                          .score_block = SCORE_BLOCK};
