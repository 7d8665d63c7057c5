/* SPDX-License-Identifier: MIT */
/* Sample consensus (SPEC.md section 7). Samples are scored by MSAC, the truncated quadratic cost
   sum min(d^2, T^2), which ranks models by how well their inliers fit and not only by how many
   there are; near-best samples are refined on their inliers (local optimisation); the final
   inliers are refitted with the model's refit and re-evaluated until the set is stable. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "consensus.h"
#include "tvg.h"

/* ---- a generator of its own (xoshiro256**, seeded by splitmix64): no rand(), no global state */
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

static uint64_t rng_next(uint64_t s[4])
{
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
static size_t rng_below(uint64_t s[4], size_t n)
{
    const uint64_t bound = (uint64_t)n, limit = UINT64_MAX - UINT64_MAX % bound;
    for (;;) {
        const uint64_t x = rng_next(s);
        if (x < limit)
            return (size_t)(x % bound);
    }
}

/* ---- tuning, with the measurements behind it --------------------------------------------- */
/* The consensus is scored more tightly than it is refitted: a cluster of matches off the plane
   that agree with each other a few pixels from the true homography wins a plain 3 px consensus;
   at half the threshold the true plane's matches outweigh it (SPEC.md section 7). */
#define SCORE_FRACTION 0.5
/* Local optimisation runs from every sample whose cost is within this factor of the best sample
   so far: graf1 -> graf3 reached the true plane (0.58 px) for 400 of 400 seeds with 1.5, 399 with
   1.2, 95 with 1.0 (only strictly better samples). */
#define LO_MARGIN 1.5
#define LO_ROUNDS 4    /* local optimisation: refits while the cost decreases */
#define REFIT_ROUNDS 8 /* final refit: re-evaluations until the inlier set is stable */
/* MSAC sums stop once a model's cost passes the bail-out, tested every BLOCK points. */
#define BLOCK 32

/* ---- state ---------------------------------------------------------------------------------- */
static int state_init(tvg__consensus *c, const tvg__model *model, const void *model_ctx,
                      const double *p1, const double *p2, size_t n, double f0, const tvg__ropt *o)
{
    const double s = 1.0 / f0;
    double mx = 0, my = 0, scale2 = 0;
    uint64_t seed = o->seed;
    size_t i;
    memset(c, 0, sizeof *c);
    c->x1 = malloc(8 * n * sizeof *c->x1 + n * sizeof *c->d2);
    c->mask = malloc(n);
    if (!c->x1 || !c->mask)
        return TVG_ENOMEM;
    c->x2 = c->x1 + 2 * n;
    c->g1 = c->x1 + 4 * n;
    c->g2 = c->x1 + 6 * n;
    c->d2 = c->x1 + 8 * n;
    c->model = model;
    c->model_ctx = model_ctx;
    c->p1 = p1;
    c->p2 = p2;
    c->n = n;
    c->f0 = f0;
    for (i = 0; i < 2 * n; i++) {
        c->x1[i] = p1[i] * s;
        c->x2[i] = p2[i] * s;
    }
    for (i = 0; i < n; i++) {
        mx += c->x1[2 * i];
        my += c->x1[2 * i + 1];
    }
    mx /= (double)n;
    my /= (double)n;
    for (i = 0; i < n; i++)
        scale2 += (c->x1[2 * i] - mx) * (c->x1[2 * i] - mx) +
                  (c->x1[2 * i + 1] - my) * (c->x1[2 * i + 1] - my);
    c->scale2 = scale2 / (double)n;
    c->t2 = (o->threshold * s) * (o->threshold * s);
    c->ts2 = c->t2 * SCORE_FRACTION * SCORE_FRACTION;
    c->confidence = o->confidence;
    c->max_trials = o->max_trials;
    for (i = 0; i < 4; i++)
        c->rng[i] = splitmix(&seed);
    c->best_cost = c->best_raw = HUGE_VAL;
    c->need = (double)o->max_trials;
    return TVG_OK;
}

static void state_free(tvg__consensus *c)
{
    free(c->x1);
    free(c->mask);
}

size_t tvg__consensus_gather(const tvg__consensus *c, const unsigned char *mask)
{
    size_t i, k = 0;
    for (i = 0; i < c->n; i++)
        if (mask[i]) {
            memcpy(c->g1 + 2 * k, c->p1 + 2 * i, 2 * sizeof *c->g1);
            memcpy(c->g2 + 2 * k, c->p2 + 2 * i, 2 * sizeof *c->g2);
            k++;
        }
    return k;
}

/* ---- scoring -------------------------------------------------------------------------------- */
/* MSAC cost of model m and its inlier count; +inf once the sum passes `bail`, as the cost only
   grows and such a model will not be used. */
static double msac(const tvg__consensus *c, const double *m, double bail, size_t *count)
{
    double d2[BLOCK], cost = 0;
    size_t i, k, cnt = 0;
    for (i = 0; i < c->n; i += BLOCK) {
        const size_t len = c->n - i < BLOCK ? c->n - i : BLOCK;
        c->model->residuals(m, c->x1 + 2 * i, c->x2 + 2 * i, len, d2);
        for (k = 0; k < len; k++) {
            if (d2[k] < c->ts2) {
                cost += d2[k];
                cnt++;
            } else
                cost += c->ts2;
        }
        if (len == BLOCK && cost > bail) {
            *count = cnt;
            return HUGE_VAL;
        }
    }
    *count = cnt;
    return cost;
}

/* mask = the points within the scoring threshold of m. */
static void mask_below(tvg__consensus *c, const double *m)
{
    size_t i;
    c->model->residuals(m, c->x1, c->x2, c->n, c->d2);
    for (i = 0; i < c->n; i++)
        c->mask[i] = c->d2[i] < c->ts2;
}

/* Trials needed for `confidence` of one all-inlier sample at inlier ratio w. */
static double trials_needed(double w, int sample_size, double confidence)
{
    double p = 1;
    int k;
    for (k = 0; k < sample_size; k++)
        p *= w;
    if (p >= 1)
        return 1;
    if (p <= 0)
        return HUGE_VAL;
    /* log1p: for a 7-point sample at a low first inlier ratio p underflows 1 - p to 1, and the
       bound would be -inf, ending the search after one trial */
    return log(1 - confidence) / log1p(-p);
}

/* ---- the search ----------------------------------------------------------------------------- */
/* A minimal sample of distinct points, normalised. */
static void draw_sample(tvg__consensus *c, double *s1, double *s2)
{
    size_t idx[TVG__SAMPLE_MAX];
    int k, j;
    for (k = 0; k < c->model->sample_size; k++) {
        int again;
        do {
            idx[k] = rng_below(c->rng, c->n);
            again = 0;
            for (j = 0; j < k; j++)
                again |= idx[j] == idx[k];
        } while (again);
        memcpy(s1 + 2 * k, c->x1 + 2 * idx[k], 2 * sizeof *s1);
        memcpy(s2 + 2 * k, c->x2 + 2 * idx[k], 2 * sizeof *s2);
    }
}

/* Refit on the inliers (the model's quick fit; the final refit is the accurate one) while the
   cost decreases; the result replaces the best model if it is better. */
static void local_optimise(tvg__consensus *c, const double *m, double cost, size_t count)
{
    double hc[TVG__MODEL_MAX], cc = cost;
    size_t kc = count;
    int round;
    memcpy(hc, m, sizeof hc);
    for (round = 0; round < LO_ROUNDS && kc >= (size_t)c->model->min_support; round++) {
        double hl[TVG__MODEL_MAX], cl;
        size_t c2;
        mask_below(c, hc);
        if (c->model->fit(c, c->mask, hl) != TVG_OK)
            break;
        cl = msac(c, hl, HUGE_VAL, &c2);
        if (!(cl < cc))
            break;
        cc = cl;
        kc = c2;
        memcpy(hc, hl, sizeof hl);
    }
    if (cc < c->best_cost) {
        c->best_cost = cc;
        c->best_count = kc;
        memcpy(c->best, hc, sizeof hc);
    }
}

/* Scores a model of a sample and, when it is within LO_MARGIN of the best sample so far,
   refines it. Every near-best sample is refined, not only those that beat the refined models: a
   raw sample rarely beats a refined model, and the basin of the true plane would never be
   explored once another basin was refined. */
static void consider(tvg__consensus *c, const double *m)
{
    size_t count;
    const double cost = msac(c, m, LO_MARGIN * c->best_raw, &count);
    if (!(cost < LO_MARGIN * c->best_raw))
        return;
    if (cost < c->best_raw)
        c->best_raw = cost;
    local_optimise(c, m, cost, count);
    c->need = trials_needed((double)c->best_count / (double)c->n, c->model->sample_size,
                            c->confidence);
}

static int search(tvg__consensus *c)
{
    int trial;
    for (trial = 0; trial < c->max_trials && trial < c->need; trial++) {
        double s1[2 * TVG__SAMPLE_MAX], s2[2 * TVG__SAMPLE_MAX];
        double models[TVG__SOLUTIONS_MAX * TVG__MODEL_MAX];
        int k, count;
        draw_sample(c, s1, s2);
        if (c->model->degenerate(c, s1, s2))
            continue;
        count = c->model->solve(s1, s2, models);
        for (k = 0; k < count; k++)
            consider(c, models + TVG__MODEL_MAX * k);
    }
    return trial;
}

/* The final refit on the points within the scoring threshold of the best model, re-evaluated
   until that set no longer changes. Refitting on everything within `threshold` instead lets an
   off-plane cluster pull the fit back into the wrong basin (graf1 -> graf3: 1.8 px instead of
   0.4-0.6 px for 12 of 30 seeds). c->d2 ends with the distances from out. */
static int refit_until_stable(tvg__consensus *c, double *out)
{
    size_t i, m;
    int round, st;
    mask_below(c, c->best);
    for (round = 0; round < REFIT_ROUNDS; round++) {
        double fitted[TVG__MODEL_MAX];
        size_t changed = 0;
        for (i = 0, m = 0; i < c->n; i++)
            m += c->mask[i];
        if (m < (size_t)c->model->min_support)
            return TVG_EDEGENERATE;
        st = c->model->refit(c, c->mask, fitted, c->d2);
        if (st != TVG_OK)
            return st;
        for (i = 0; i < c->n; i++) {
            const unsigned char in = c->d2[i] < c->ts2;
            changed += in != c->mask[i];
            c->mask[i] = in;
        }
        memcpy(out, fitted, sizeof fitted);
        if (changed == 0)
            break;
    }
    return TVG_OK;
}

/* The inliers are those within `threshold` of the final model. */
static size_t final_inliers(tvg__consensus *c, double *rms)
{
    double sum = 0;
    size_t i, n_in = 0;
    for (i = 0; i < c->n; i++) {
        c->mask[i] = c->d2[i] < c->t2;
        if (c->mask[i]) {
            n_in++;
            sum += c->d2[i];
        }
    }
    *rms = n_in ? c->f0 * sqrt(sum / (double)n_in) : 0;
    return n_in;
}

int tvg__consensus_run(const tvg__model *model, const void *model_ctx, const double *p1,
                       const double *p2, size_t n, double f0, const tvg__ropt *o, double *out,
                       unsigned char *mask_out, tvg__consensus_result *res)
{
    tvg__consensus c;
    double fitted[TVG__MODEL_MAX], rms = 0;
    size_t n_in = 0;
    int trials = 0, st = state_init(&c, model, model_ctx, p1, p2, n, f0, o);
    if (st == TVG_OK) {
        trials = search(&c);
        st = c.best_count < (size_t)model->min_support ? TVG_EDEGENERATE
                                                       : refit_until_stable(&c, fitted);
    }
    if (st == TVG_OK) {
        n_in = final_inliers(&c, &rms);
        if (n_in < (size_t)model->min_support)
            st = TVG_EDEGENERATE;
    }
    if (st == TVG_OK) {
        memcpy(out, fitted, sizeof fitted);
        if (mask_out)
            memcpy(mask_out, c.mask, n);
        res->trials = trials;
        res->n_inliers = n_in;
        res->inlier_rms = rms;
    }
    state_free(&c);
    return st;
}
