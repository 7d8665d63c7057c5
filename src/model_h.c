/* SPDX-License-Identifier: MIT */
/* The homography as a model of the sample consensus: 4-point samples, the exact H of a sample,
   the Sampson distance for scoring, least squares for local optimisation, and the caller's
   method for the final refit. Distances are those of f0-normalised points. */
#include <math.h>
#include <string.h>

#include "consensus.h"
#include "fns.h"
#include "homography_fit.h"
#include "hyperls.h"
#include "model_h.h"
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

/* Squared Sampson distance of x1 -> x2 from h, from the first two rows of x2 x (h x1) and their
   2x4 Jacobian (Hartley-Zisserman 4.2.6): the first-order joint distance, cheap enough for every
   point of every sample. */
static double sampson2(const double h[9], const double *a, const double *b)
{
    const double x = a[0], y = a[1], u = b[0], v = b[1];
    const double y0 = h[0] * x + h[1] * y + h[2], y1 = h[3] * x + h[4] * y + h[5];
    const double y2 = h[6] * x + h[7] * y + h[8];
    const double e0 = v * y2 - y1, e1 = y0 - u * y2;
    const double j0 = v * h[6] - h[3], j1 = v * h[7] - h[4], k0 = h[0] - u * h[6],
                 k1 = h[1] - u * h[7];
    const double p = j0 * j0 + j1 * j1 + y2 * y2, q = j0 * k0 + j1 * k1,
                 r = k0 * k0 + k1 * k1 + y2 * y2;
    const double det = p * r - q * q;
    if (!(det > 0))
        return HUGE_VAL;
    return (r * e0 * e0 - 2 * q * e0 * e1 + p * e1 * e1) / det;
}

static void residuals(const double *h, const double *x1, const double *x2, size_t n, double *d2)
{
    size_t i;
    for (i = 0; i < n; i++)
        d2[i] = sampson2(h, x1 + 2 * i, x2 + 2 * i);
}

static int degenerate(const tvg__consensus *c, const double *s1, const double *s2)
{
    return !sample_ok(s1, s2, c->scale2);
}

static int fit(const tvg__consensus *c, const unsigned char *mask, double *h)
{
    const size_t m = tvg__consensus_gather(c, mask);
    return tvg__ls_quick(c->g1, c->g2, m, c->f0, h);
}

/* The caller's method on the inliers; the distances are re-evaluated with the Sampson distance of
   the API (the rank-2 weights of FNS), which the returned inliers are judged by. */
static int refit(const tvg__consensus *c, const unsigned char *mask, double *H, double *d2)
{
    const tvg__model_h_ctx *ctx = c->model_ctx;
    const size_t m = tvg__consensus_gather(c, mask);
    double Hp[9], hn[9], X[81];
    int iterations, st = tvg__homography_fit(c->g1, c->g2, m, ctx->refine_method, &ctx->hopt, Hp,
                                             NULL, &iterations);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    if (!tvg__h_to_normalised(Hp, c->f0, hn))
        return TVG_EDEGENERATE;
    tvg__fns_accumulate(c->x1, c->x2, c->n, 1.0, hn, 0, X, NULL, d2);
    memcpy(H, Hp, sizeof Hp);
    return TVG_OK;
}

const tvg__model tvg__model_homography = {4, MIN_SUPPORT, degenerate, solve, residuals, fit, refit};
