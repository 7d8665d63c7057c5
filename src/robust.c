/* SPDX-License-Identifier: MIT */
/* Robust homography: sample consensus over minimal samples (SPEC.md section 7). Samples are scored
   by MSAC, the truncated quadratic cost sum min(d^2, T^2) on the Sampson distance d, which ranks
   models by how well their inliers fit and not only by how many there are; each new best model is
   refined on its inliers (local optimisation); the final inliers are refitted with the caller's
   method and re-evaluated until the set is stable. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tvg_internal.h"

/* A generator of its own (xoshiro256**, seeded by splitmix64): no rand(), no global state. */
typedef struct rng {
    uint64_t s[4];
} rng;

static uint64_t splitmix(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t rng_next(rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* Uniform in [0, n) without modulo bias: draws above the largest multiple of n are redrawn. */
static size_t rng_below(rng *r, size_t n)
{
    const uint64_t bound = (uint64_t)n, limit = UINT64_MAX - UINT64_MAX % bound;
    for (;;) {
        const uint64_t x = rng_next(r);
        if (x < limit)
            return (size_t)(x % bound);
    }
}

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
        if (!(fabs(a1) > 1e-6 * scale2) || !(fabs(a2) > 1e-6 * scale2))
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
    if (!(fabs(tvg__inv3(m, inv)) > 0))
        return 0;
    for (i = 0; i < 3; i++)
        l[i] = inv[3 * i] * x[6] + inv[3 * i + 1] * x[7] + inv[3 * i + 2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A[3 * i + j] = m[3 * i + j] * l[j];
    return 1;
}

/* H = B A^-1 for four correspondences (normalised coordinates). */
static int minimal_h(const double *x1, const double *x2, double h[9])
{
    double A[9], B[9], Ai[9], n = 0;
    int i, j, k;
    if (!basis(x1, A) || !basis(x2, B) || !(fabs(tvg__inv3(A, Ai)) > 0))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (k = 0; k < 3; k++)
                s += B[3 * i + k] * Ai[3 * k + j];
            h[3 * i + j] = s;
            n += s * s;
        }
    n = sqrt(n);
    if (!(n > 0) || !isfinite(n))
        return 0;
    for (i = 0; i < 9; i++)
        h[i] /= n;
    return 1;
}

/* Squared Sampson distance (normalised) of x1 -> x2 from h, from the first two rows of
   x2 x (h x1) and their 2x4 Jacobian (Hartley-Zisserman 4.2.6): the first-order joint distance,
   cheap enough for every point of every sample. */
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

/* MSAC cost of h and its inlier count; the sum stops (returning +inf) once it passes `bail`, as
   the cost only grows and such a model will not be used. */
static double msac(const double h[9], const double *x1, const double *x2, size_t n, double t2,
                   double bail, size_t *count)
{
    double cost = 0;
    size_t i, c = 0;
    for (i = 0; i < n; i++) {
        const double d2 = sampson2(h, x1 + 2 * i, x2 + 2 * i);
        if (d2 < t2) {
            cost += d2;
            c++;
        } else
            cost += t2;
        if ((i & 31) == 31 && cost > bail) {
            *count = c;
            return HUGE_VAL;
        }
    }
    *count = c;
    return cost;
}

/* Gathers the correspondences with mask set; returns how many. */
static size_t gather(const double *p1, const double *p2, size_t n, const unsigned char *mask,
                     double *g1, double *g2)
{
    size_t i, k = 0;
    for (i = 0; i < n; i++)
        if (mask[i]) {
            memcpy(g1 + 2 * k, p1 + 2 * i, 2 * sizeof *g1);
            memcpy(g2 + 2 * k, p2 + 2 * i, 2 * sizeof *g2);
            k++;
        }
    return k;
}

static size_t mask_below(const double h[9], const double *x1, const double *x2, size_t n,
                         double t2, unsigned char *mask)
{
    size_t i, c = 0;
    for (i = 0; i < n; i++) {
        mask[i] = sampson2(h, x1 + 2 * i, x2 + 2 * i) < t2;
        c += mask[i];
    }
    return c;
}

/* Trials needed for `confidence` of one all-inlier sample at inlier ratio w. */
static double trials_needed(double w, double confidence)
{
    const double p = w * w * w * w;
    if (p >= 1)
        return 1;
    if (p <= 0)
        return HUGE_VAL;
    return log(1 - confidence) / log(1 - p);
}

#define MIN_SUPPORT 8
#define SCORE_FRACTION 0.5 /* the scoring threshold, as a fraction of `threshold` */
/* Local optimisation runs from every sample whose cost is within this factor of the best sample
   so far: graf1 -> graf3 reached the true plane (0.58 px) for 400 of 400 seeds with 1.5, 399 with
   1.2, 95 with 1.0 (only strictly better samples). */
#define LO_MARGIN 1.5

static int robust(const double *p1, const double *p2, size_t n, int max_trials, double threshold,
                  double confidence, uint64_t seed, int refine, const tvg_homography_options *hopt,
                  double f0, double H[9], unsigned char *mask_out, int *trials_out,
                  size_t *inliers_out, double *rms_out)
{
    const double s = 1.0 / f0, t2 = (threshold * s) * (threshold * s);
    /* The consensus is scored more tightly than it is refitted (SPEC.md section 7): a cluster of
       matches off the plane that agree with each other a few pixels from the true homography
       wins a plain 3 px consensus; at half the threshold the true plane's matches outweigh it. */
    const double ts2 = t2 * SCORE_FRACTION * SCORE_FRACTION;
    double *x1, *x2, *g1, *g2, *d2, best_h[9], best_cost = HUGE_VAL, best_raw = HUGE_VAL;
    double scale2 = 0, mx = 0, my = 0;
    double Hout[9], rms = 0;
    size_t n_in = 0;
    unsigned char *mask;
    size_t i, best_count = 0, count;
    int trial, st = TVG_OK, round;
    double need = (double)max_trials;
    rng r;
    x1 = malloc(8 * n * sizeof *x1 + n * sizeof *d2);
    mask = malloc(n);
    if (!x1 || !mask) {
        free(x1);
        free(mask);
        return TVG_ENOMEM;
    }
    x2 = x1 + 2 * n;
    g1 = x1 + 4 * n;
    g2 = x1 + 6 * n;
    d2 = x1 + 8 * n;
    for (i = 0; i < 2 * n; i++) {
        x1[i] = p1[i] * s;
        x2[i] = p2[i] * s;
    }
    for (i = 0; i < n; i++) {
        mx += x1[2 * i];
        my += x1[2 * i + 1];
    }
    mx /= (double)n;
    my /= (double)n;
    for (i = 0; i < n; i++)
        scale2 += (x1[2 * i] - mx) * (x1[2 * i] - mx) + (x1[2 * i + 1] - my) * (x1[2 * i + 1] - my);
    scale2 /= (double)n;
    r.s[0] = splitmix(&seed);
    r.s[1] = splitmix(&seed);
    r.s[2] = splitmix(&seed);
    r.s[3] = splitmix(&seed);
    for (trial = 0; trial < max_trials && trial < need; trial++) {
        size_t idx[4];
        double s1[8], s2[8], h[9], cost;
        int k, j;
        for (k = 0; k < 4; k++) {
            int again;
            do {
                idx[k] = rng_below(&r, n);
                again = 0;
                for (j = 0; j < k; j++)
                    again |= idx[j] == idx[k];
            } while (again);
            memcpy(s1 + 2 * k, x1 + 2 * idx[k], 2 * sizeof *s1);
            memcpy(s2 + 2 * k, x2 + 2 * idx[k], 2 * sizeof *s2);
        }
        if (!sample_ok(s1, s2, scale2) || !minimal_h(s1, s2, h))
            continue;
        cost = msac(h, x1, x2, n, ts2, LO_MARGIN * best_raw, &count);
        /* Local optimisation (least squares on the inliers; the final refit is the accurate one) from
           every sample that is the best so far among the samples (not
           only among the refined models: a raw sample rarely beats a refined model, and the
           basin of the true plane would never be explored once another basin was refined). */
        if (!(cost < LO_MARGIN * best_raw))
            continue;
        if (cost < best_raw)
            best_raw = cost;
        {
            double hc[9], cc = cost;
            size_t kc = count;
            memcpy(hc, h, sizeof h);
            for (round = 0; round < 4 && kc >= MIN_SUPPORT; round++) {
                double hl[9], cl;
                size_t m, c2;
                mask_below(hc, x1, x2, n, ts2, mask);
                m = gather(p1, p2, n, mask, g1, g2);
                if (tvg__ls_quick(g1, g2, m, f0, hl) != TVG_OK)
                    break;
                cl = msac(hl, x1, x2, n, ts2, HUGE_VAL, &c2);
                if (!(cl < cc))
                    break;
                cc = cl;
                kc = c2;
                memcpy(hc, hl, sizeof hl);
            }
            if (cc < best_cost) {
                best_cost = cc;
                best_count = kc;
                memcpy(best_h, hc, sizeof hc);
            }
        }
        need = trials_needed((double)best_count / (double)n, confidence);
    }
    if (trials_out)
        *trials_out = trial;
    if (best_count < MIN_SUPPORT) {
        st = TVG_EDEGENERATE;
        goto done;
    }
    /* The final refit with the caller's method on the correspondences within the scoring
       threshold, re-evaluated with the Sampson distance of the API (rank-2 weights) until that set
       no longer changes; then the inliers are those within `threshold` of the final H. Refitting
       on everything within `threshold` instead lets the off-plane cluster pull the fit back into
       the wrong basin (graf1 -> graf3: 1.8 px instead of 0.4-0.6 px for 12 of 30 seeds). */
    {
        double hn[9], Hp[9], X[81], sum = 0;
        size_t m = mask_below(best_h, x1, x2, n, ts2, mask), k;
        for (round = 0; round < 8; round++) {
            size_t changed = 0;
            m = gather(p1, p2, n, mask, g1, g2);
            if (m < MIN_SUPPORT) {
                st = TVG_EDEGENERATE;
                goto done;
            }
            st = tvg_homography_estimate(g1, g2, m, refine, hopt, Hp, NULL);
            if (st != TVG_OK && st != TVG_ENOCONVERGE)
                goto done;
            st = TVG_OK;
            if (tvg__h_to_normalised(Hp, f0, hn) != 0) {
                st = TVG_EDEGENERATE;
                goto done;
            }
            tvg__fns_accumulate(x1, x2, n, 1.0, hn, 0, X, NULL, d2);
            for (k = 0; k < n; k++) {
                const unsigned char in = d2[k] < ts2;
                changed += in != mask[k];
                mask[k] = in;
            }
            memcpy(Hout, Hp, sizeof Hp);
            if (changed == 0)
                break;
        }
        n_in = 0;
        for (k = 0; k < n; k++) {
            mask[k] = d2[k] < t2;
            if (mask[k]) {
                n_in++;
                sum += d2[k];
            }
        }
        rms = n_in ? f0 * sqrt(sum / (double)n_in) : 0;
        if (n_in < MIN_SUPPORT)
            st = TVG_EDEGENERATE;
    }
    if (st == TVG_OK) {
        memcpy(H, Hout, sizeof Hout);
        *inliers_out = n_in;
        *rms_out = rms;
        if (mask_out)
            memcpy(mask_out, mask, n);
    }
done:
    free(x1);
    free(mask);
    return st;
}

int tvg_homography_robust(const double *p1, const double *p2, size_t n,
                          const tvg_robust_options *opt, const tvg_homography_options *hopt,
                          double H[9], unsigned char *inlier_mask, tvg_robust_result *res)
{
    tvg__ropt o;
    tvg__hopt h;
    size_t inliers = 0;
    double rms = 0;
    int trials = 0, st;
    if (!p1 || !p2 || !H || n < 4 || n > SIZE_MAX / 128)
        return TVG_EINVAL;
    st = tvg__robust_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__homography_options_read(hopt, &h);
    if (st == TVG_OK)
        st = tvg__robust_result_check(res);
    if (st != TVG_OK)
        return st;
    if (!tvg__coords_ok(p1, 2 * n, h.f0) || !tvg__coords_ok(p2, 2 * n, h.f0))
        return TVG_EINVAL;
    st = robust(p1, p2, n, o.max_trials, o.threshold, o.confidence, o.seed, o.refine_method, hopt,
                h.f0, H, inlier_mask, &trials, &inliers, &rms);
    if (st == TVG_OK)
        tvg__robust_result_write(res, trials, inliers, rms);
    return st;
}
