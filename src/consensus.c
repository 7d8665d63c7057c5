/* SPDX-License-Identifier: MIT */
/* Sample consensus (SPEC.md section 7). Samples are scored by MSAC, the truncated quadratic cost
   sum min(d^2, T^2) at half the inlier threshold, which ranks models by how well their inliers
   fit and not only by how many there are; bad models are rejected early by a sequential
   probability ratio test over the points in a random order; near-best samples outside the best
   model's basin are refined on their inliers (local optimisation, LAPACK-free quick fits), and
   after the search, where the model asks for it, samples of the best model's inliers too (inner
   RANSAC); the basin of the best model is settled at the scoring threshold, then the points within the inlier
   threshold are refitted with the model's refit and re-evaluated until the set is stable, so that
   the returned model is the refit of exactly the returned inliers. With match qualities the
   samples are drawn PROSAC's way from the best-ranked matches first. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "consensus.h"
#include "keysort.h"
#include "simd.h"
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
/* Local optimisation runs from every sample whose MSAC gain (n T^2 - cost) is at least this share
   of the best sample's so far, not only from samples better than the best: a raw sample rarely
   beats a refined model, and the basin of the true plane of graf1 -> graf3 is found only by
   refining many near-best samples (with a cost margin of 1.5, 1.2, 1.0 the true plane was
   reached for 400, 399, 95 of 400 seeds in 0.1). A share of the gain, unlike a factor on the
   cost, lets the bail-out reject bad models when the inliers' noise is close to T: their cost is
   then close to that of calling every point an outlier. With 0.3 and the rules below: 400 of 400
   seeds, 0.427-0.439 px. */
#define LO_GAIN 0.3
/* A sample whose inliers are at least this share of the best model's inliers is not refined
   (unless it is the best sample yet): its refinement would find the best model's basin again.
   0.5 lost the true plane of graf1 -> graf3 for 24 of 400 seeds, and so did a test of the shared
   points within the inlier threshold (31 of 400): models of the plane and of the plane with the
   cluster beside it share most of those. */
#define SAME_BASIN 0.8
#define LO_ROUNDS 4 /* local optimisation: refits while the cost decreases by ... */
/* ... at least this share per round (stopping below it: 5 % less time on graf1 -> graf3 and on
   the synthetic sets of make bench, the same results on graf for 400 seeds) */
#define LO_TOL 1e-2
#define REFIT_ROUNDS 8 /* basin and final refit: re-evaluations until the inlier set is stable */
/* Scoring tests the bail-out and the SPRT every BLOCK points. */
#define BLOCK 16
/* A model's fused scoring (tvg__model.score_block) is called for this many blocks at a time: the
   call's overhead was a third of the scoring's time with one block; the blocks past a rejection
   are a little wasted work (a model rejected by the SPRT reads 64 points on average on
   graf1 -> graf3). */
#define CHUNK 4

/* ---- early rejection of bad models: SPRT ------------------------------------------------- */
/* The sequential probability ratio test of Matas and Chum ("Randomized RANSAC with sequential
   probability ratio test", ICCV 2005; Chum and Matas, "Optimal randomized RANSAC", PAMI 2008):
   the points are read in order, each within the scoring threshold multiplies the likelihood
   ratio by delta / eps, each outside it by (1 - delta) / (1 - eps), where eps is the inlier
   ratio of a good model (the best so far) and delta that of a bad one (the mean over the models
   scored); the model is rejected once the ratio passes A. A is the optimum of the PAMI paper,
   A = K + 1 + log A with K = t_M C / m_S, C the Kullback-Leibler divergence of the two Bernoulli
   models, t_M the time of a sample's solution in point evaluations and m_S models per sample. */
#define SPRT_TM 200.0 /* the papers' measurement for the homography */
#define SPRT_EPS0 0.1 /* inlier ratio of a good model before one is found */
/* A good model is one worth refining: the test is designed for the inlier ratio of the best raw
   sample times this share, not for the best model's, since a raw sample of the right basin has
   far fewer inliers than its refinement, and the search relies on refining such samples. With
   eps the best model's own ratio (and the points in the caller's order), graf1 -> graf3 lost its
   true plane for 72 of 400 seeds; with shares 0.3, 0.4, 0.5 for 0, 0, 1 (0.4: 12 % less time
   than 0.3). */
#define SPRT_EPS_SHARE 0.4
#define SPRT_DELTA0 0.01 /* inlier ratio of a bad model before one is measured */

static void sprt_design(tvg__consensus *c)
{
    const double e = c->sprt_eps, d = c->sprt_delta;
    double C, K, A;
    int k;
    if (!(d < e)) { /* the test cannot tell the models apart: never reject */
        c->sprt_log_in = c->sprt_log_out = 0;
        c->sprt_log_a = HUGE_VAL;
        return;
    }
    C = (1 - d) * log((1 - d) / (1 - e)) + d * log(d / e);
    K = SPRT_TM * C / (c->model->models_per_sample > 0 ? c->model->models_per_sample : 1.0);
    A = K + 1;
    for (k = 0; k < 10; k++)
        A = K + 1 + log(A);
    c->sprt_log_in = log(d / e);
    c->sprt_log_out = log((1 - d) / (1 - e));
    c->sprt_log_a = log(A);
}

/* A bad model's inlier ratio joins the running mean of delta. */
static void sprt_update_delta(tvg__consensus *c, double ratio)
{
    const double d = (c->sprt_delta * c->sprt_models + ratio) / (c->sprt_models + 1);
    c->sprt_models += 1;
    if (fabs(d - c->sprt_delta) > 0.05 * c->sprt_delta) {
        c->sprt_delta = d < 1e-4 ? 1e-4 : d;
        sprt_design(c);
    } else
        c->sprt_delta = d;
}

/* ---- PROSAC ------------------------------------------------------------------------------- */
/* Chum and Matas, "Matching with PROSAC -- progressive sample consensus", CVPR 2005. With T_N
   samples in all, T_n = T_N C(n, m) / C(N, m) of them would come from the n best-ranked points
   alone (m = sample size); the growth function T'_{n+1} = T'_n + ceil(T_{n+1} - T_n), T'_m = 1,
   says after how many samples the set grows from n to n + 1 (section 2.3). The sample t is point
   n (0-based: n - 1) with m - 1 others of the first n - 1 while t <= T'_n, then m of the first
   n. Here T_N = max_trials, so that the last sample is drawn from all points: with
   uninformative qualities the search degrades towards uniform sampling. */
#define PROSAC_PSI 0.05 /* non-randomness: the chance that a wrong model's support passes */

/* Ranks from qualities: rank[r] is the point of rank r, by decreasing quality and, among equal
   ones, increasing caller index, so that the ranks do not depend on the seed. A stable LSD radix
   sort, byte by byte, of keys whose unsigned order is the decreasing order of the qualities,
   starting from the caller's order (glibc's qsort of the same took a third of a call's time at
   1000 matches). The unsigned order of descending_key is the decreasing order of q. */
static uint64_t descending_key(double q)
{
    return ~tvg__ascending_key(q);
}

static int prosac_init(tvg__consensus *c, const double *quality)
{
    const int m = c->model->sample_size;
    tvg__keyed *r = malloc(2 * c->n * sizeof *r);
    size_t i;
    int k;
    if (!r)
        return TVG_ENOMEM;
    for (i = 0; i < c->n; i++) {
        r[c->order[i]].key = descending_key(quality[c->order[i]]);
        r[c->order[i]].index = i;
    }
    tvg__radix_sort(r, r + c->n, c->n);
    for (i = 0; i < c->n; i++)
        c->rank[i] = r[i].index;
    free(r);
    c->prosac_n = (size_t)m < c->n ? (size_t)m : c->n;
    c->prosac_tn = (double)c->max_trials;
    for (k = 0; k < m; k++)
        c->prosac_tn *= (double)(m - k) / (double)(c->n - (size_t)k);
    c->prosac_tn_prime = 1;
    c->prosac_need = HUGE_VAL;
    c->prosac_cost = HUGE_VAL;
    return TVG_OK;
}

/* count distinct indices below `below` (count <= below). */
static void draw_distinct(uint64_t rng[4], size_t below, int count, size_t *idx)
{
    int k, j;
    for (k = 0; k < count; k++) {
        int again;
        do {
            idx[k] = rng_below(rng, below);
            again = 0;
            for (j = 0; j < k; j++)
                again |= idx[j] == idx[k];
        } while (again);
    }
}

/* The points of sample t (1-based), growing the set first when T'_n has been reached. */
static void prosac_draw(tvg__consensus *c, int t, size_t *idx)
{
    const int m = c->model->sample_size;
    const size_t mm = (size_t)m;
    int k;
    if (c->prosac_n < c->n && t > c->prosac_tn_prime) {
        const double next = c->prosac_tn * (double)(c->prosac_n + 1) /
                            (double)(c->prosac_n + 1 - mm);
        c->prosac_tn_prime += ceil(next - c->prosac_tn);
        c->prosac_tn = next;
        c->prosac_n++;
    }
    if (t >= c->max_trials)
        c->prosac_n = c->n;
    if (t > c->prosac_tn_prime || t >= c->max_trials || c->prosac_n == mm)
        draw_distinct(c->rng, c->prosac_n, m, idx);
    else {
        draw_distinct(c->rng, c->prosac_n - 1, m - 1, idx);
        idx[m - 1] = c->prosac_n - 1;
    }
    for (k = 0; k < m; k++)
        idx[k] = c->rank[idx[k]];
}

/* The fewest points among n that a wrong model is unlikely (below PROSAC_PSI) to have within
   the scoring threshold: its m sample points and the upper tail of the binomial count of the
   n - m others at a bad model's inlier ratio beta (the SPRT's running delta; section 2.2,
   the non-randomness constraint), with the normal approximation when the count's mean is large. */
static size_t random_support(size_t n, int m, double beta)
{
    const size_t r = n - (size_t)m;
    const double log_p0 = (double)r * log1p(-beta);
    double p, cdf;
    size_t j;
    if (log_p0 < -500) {
        const double mu = (double)r * beta, sd = sqrt(mu * (1 - beta));
        return (size_t)m + (size_t)ceil(mu + 1.645 * sd + 0.5);
    }
    p = cdf = exp(log_p0);
    for (j = 0; j < r && 1 - cdf >= PROSAC_PSI; j++) {
        p *= (double)(r - j) / (double)(j + 1) * beta / (1 - beta);
        cdf += p;
    }
    return (size_t)m + j + 1;
}

/* ---- state ---------------------------------------------------------------------------------- */
/* The points' random order (Fisher-Yates, from the seed): the SPRT assumes that whether a point
   fits a model is independent of its place, and matches come ordered (by position, scale or
   strength), so that a model good in one region would otherwise meet its outliers in a run.
   c->order[k] is the caller's index of point k; the pixels are read through it (a permuted copy
   of them was a sixth of the memory a call touches, each page a fault on aloe's 8801 matches). */
static void permute(tvg__consensus *c)
{
    size_t i;
    for (i = 0; i < c->n; i++)
        c->order[i] = i;
    for (i = c->n - 1; i > 0; i--) {
        const size_t j = rng_below(c->rng, i + 1), t = c->order[i];
        c->order[i] = c->order[j];
        c->order[j] = t;
    }
}

static int state_init(tvg__consensus *c, const tvg__model *model, const void *model_ctx,
                      const double *p1, const double *p2, size_t n, double f0, const tvg__ropt *o)
{
    const double s = 1.0 / f0;
    double mx = 0, my = 0, scale2 = 0;
    uint64_t seed = o->seed;
    size_t i;
    memset(c, 0, sizeof *c);
    c->x1 = malloc(8 * n * sizeof *c->x1 + n * sizeof *c->d2);
    c->mask = malloc(3 * n);
    c->order = malloc((model->inner_trials > 0 ? 2 : 1) * n * sizeof *c->order);
    c->rank = o->quality ? malloc(n * sizeof *c->rank) : NULL;
    if (!c->x1 || !c->mask || !c->order || (o->quality && !c->rank))
        return TVG_ENOMEM;
    c->pool = model->inner_trials > 0 ? c->order + n : NULL;
    c->mask2 = c->mask + n;
    c->best_mask = c->mask + 2 * n;
    c->x2 = c->x1 + 2 * n;
    c->g1 = c->x1 + 4 * n;
    c->g2 = c->x1 + 6 * n;
    c->d2 = c->x1 + 8 * n;
    c->model = model;
    c->model_ctx = model_ctx;
    c->n = n;
    c->f0 = f0;
    for (i = 0; i < 4; i++)
        c->rng[i] = splitmix(&seed);
    permute(c);
    c->p1 = p1;
    c->p2 = p2;
    for (i = 0; i < n; i++) {
        const size_t j = c->order[i];
        c->x1[2 * i] = p1[2 * j] * s, c->x1[2 * i + 1] = p1[2 * j + 1] * s;
        c->x2[2 * i] = p2[2 * j] * s, c->x2[2 * i + 1] = p2[2 * j + 1] * s;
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
    c->best_cost = HUGE_VAL;
    c->best_gain = 0;
    c->sprt_eps = SPRT_EPS0;
    c->sprt_delta = SPRT_DELTA0;
    c->sprt_models = 1;
    sprt_design(c);
    c->need = (double)o->max_trials;
    return o->quality ? prosac_init(c, o->quality) : TVG_OK;
}

static void state_free(tvg__consensus *c)
{
    free(c->x1);
    free(c->mask);
    free(c->order);
    free(c->rank);
}

size_t tvg__consensus_gather(const tvg__consensus *c, const unsigned char *mask)
{
    size_t i, k = 0;
    for (i = 0; i < c->n; i++)
        if (mask[i]) {
            memcpy(c->g1 + 2 * k, c->p1 + 2 * c->order[i], 2 * sizeof *c->g1);
            memcpy(c->g2 + 2 * k, c->p2 + 2 * c->order[i], 2 * sizeof *c->g2);
            k++;
        }
    return k;
}

size_t tvg__consensus_gather_pairs(const tvg__consensus *c, const unsigned char *mask)
{
    size_t i, k = 0;
    for (i = 0; i < c->n; i++)
        if (mask[i]) {
            const double *a = c->p1 + 2 * c->order[i], *b = c->p2 + 2 * c->order[i];
            double *q = c->g1 + 4 * k++;
            q[0] = a[0] / c->f0, q[1] = a[1] / c->f0, q[2] = b[0] / c->f0, q[3] = b[1] / c->f0;
        }
    return k;
}

/* ---- scoring -------------------------------------------------------------------------------- */
/* The score of a model: its MSAC cost at the scoring threshold and the points within it. */
typedef struct score {
    double cost;
    size_t count;
} score;

/* The block of len points from point i scored from the model's residuals: what
   tvg__model.score_block computes when the model has it. */
static void block_from_residuals(tvg__consensus *c, const double *m, size_t i, size_t len,
                                 unsigned char *mask, double *block_cost, size_t *in_block)
{
    const tvg__vec ts2 = TVG__VDUP(c->ts2), one = TVG__VDUP(1.0);
    tvg__vec vcost = TVG__VDUP(0.0), vin = TVG__VDUP(0.0);
    double d2[BLOCK + 1];
    size_t k;
    c->model->residuals(m, c->x1 + 2 * i, c->x2 + 2 * i, len, d2);
    for (k = len; k % TVG__LANES; k++)
        d2[k] = HUGE_VAL; /* pad the last pair: an outlier of zero weight below */
    for (k = 0; k < len; k += TVG__LANES) {
        const tvg__vec d = tvg__vset(d2[k], d2[k + TVG__LANES - 1]);
        const tvg__mask in = TVG__NOT(TVG__NOT_GT(ts2, d));
        vcost += TVG__SELECT(in, d) + TVG__SELECT(TVG__NOT(in), ts2);
        vin += TVG__SELECT(in, one);
    }
    *in_block = (size_t)(TVG__LANE(vin, 0) + TVG__LANE(vin, TVG__LANES - 1) * (TVG__LANES - 1));
    /* the padded lane was counted as an outlier at ts2: take it out again */
    *block_cost = TVG__LANE(vcost, 0) + TVG__LANE(vcost, TVG__LANES - 1) * (TVG__LANES - 1) -
                  (double)(len % TVG__LANES) * c->ts2;
    if (mask)
        for (k = 0; k < len; k++)
            mask[k] = (unsigned char)((d2[k] < c->ts2) | (d2[k] < c->t2) << 1);
}

/* Scores model m on the points i0 <= i < n into *sc, added to the score of the points before
   (*sc: zero for i0 = 0; i0 a multiple of CHUNK * BLOCK, so that the blocks, sums and bail tests
   are those of one pass from 0), and, when mask is not NULL, flags each point: bit 0 within the
   scoring threshold, bit 1 within the inlier threshold (so that the mask selects, as nonzero,
   the points within the inlier threshold, which local optimisation fits). Returns 0 (sc, mask
   partial) once the cost passes `bail`, as the cost only grows and such a model will not be
   used, or, when sprt (from 0 only), once the sequential probability ratio test says the model
   is bad. */
static int msac_range(tvg__consensus *c, size_t i0, size_t n, const double *m, double bail,
                      int sprt, unsigned char *mask, score *sc)
{
    double cost = sc->cost, log_lambda = 0, chunk_cost[CHUNK];
    size_t i, cnt = sc->count, chunk_count[CHUNK], b = 0, nb = 0;
    if (cost > bail)
        return 0;
    for (i = i0; i < n; i += BLOCK) {
        const size_t len = n - i < BLOCK ? n - i : BLOCK;
        double block_cost;
        size_t in_block;
        if (c->model->score_block) { /* the model's fused scoring, the same to the last bit */
            if (b == nb) {
                const size_t span = n - i < CHUNK * BLOCK ? n - i : CHUNK * BLOCK;
                c->model->score_block(m, c->x1 + 2 * i, c->x2 + 2 * i, span, BLOCK, c->ts2, c->t2,
                                      mask ? mask + i : NULL, chunk_cost, chunk_count);
                nb = (span + BLOCK - 1) / BLOCK;
                b = 0;
            }
            block_cost = chunk_cost[b];
            in_block = chunk_count[b++];
        } else
            block_from_residuals(c, m, i, len, mask ? mask + i : NULL, &block_cost, &in_block);
        cnt += in_block;
        cost += block_cost;
        log_lambda += (double)in_block * c->sprt_log_in +
                      (double)(len - in_block) * c->sprt_log_out;
        if (cost > bail || (sprt && log_lambda > c->sprt_log_a)) {
            if (sprt)
                sprt_update_delta(c, (double)cnt / (double)(i + len));
            return 0;
        }
    }
    sc->cost = cost;
    sc->count = cnt;
    return 1;
}

/* msac_range on the first n points. */
static int msac_first(tvg__consensus *c, size_t n, const double *m, double bail, int sprt,
                      unsigned char *mask, score *sc)
{
    sc->cost = 0;
    sc->count = 0;
    return msac_range(c, 0, n, m, bail, sprt, mask, sc);
}

/* mask = the points within the scoring threshold of m. */
static void mask_below(tvg__consensus *c, const double *m)
{
    size_t i;
    c->model->residuals(m, c->x1, c->x2, c->n, c->d2);
    for (i = 0; i < c->n; i++)
        c->mask[i] = c->d2[i] < c->ts2;
}

/* Trials needed for `confidence` of one all-inlier sample at inlier ratio w that the SPRT of
   threshold exp(log_a) keeps (it rejects a good model with probability at most 1 / A). */
static double trials_needed(double w, int sample_size, double confidence, double log_a)
{
    double p = 1 - exp(-log_a);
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
/* Minimal sample t (1-based) of distinct points, normalised: uniform, or PROSAC's. */
static void draw_sample(tvg__consensus *c, int t, double *s1, double *s2)
{
    size_t idx[TVG__SAMPLE_MAX];
    int k;
    if (c->rank)
        prosac_draw(c, t, idx);
    else
        draw_distinct(c->rng, c->n, c->model->sample_size, idx);
    for (k = 0; k < c->model->sample_size; k++) {
        memcpy(s1 + 2 * k, c->x1 + 2 * idx[k], 2 * sizeof *s1);
        memcpy(s2 + 2 * k, c->x2 + 2 * idx[k], 2 * sizeof *s2);
    }
}

/* PROSAC's stopping rule (section 2.2, maximality): the trials the confidence needs at the best
   model's inlier ratio within the n best-ranked points, for the n that needs fewest among those
   where the model's support is not random (and at least min_support). The ratio is counted at
   the scoring threshold, as for the uniform bound. Recomputed only when the best model changed. */
static double prosac_bound(tvg__consensus *c)
{
    double best_ratio = 0;
    size_t k, in = 0;
    if (c->best_cost == c->prosac_cost)
        return c->prosac_need;
    for (k = 0; k < c->n; k++) {
        double ratio;
        in += c->best_mask[c->rank[k]] & 1;
        ratio = (double)in / (double)(k + 1);
        if (in >= (size_t)c->model->min_support && ratio > best_ratio &&
            k + 1 > (size_t)c->model->sample_size &&
            in >= random_support(k + 1, c->model->sample_size, c->sprt_delta))
            best_ratio = ratio;
    }
    c->prosac_cost = c->best_cost;
    c->prosac_need = best_ratio > 0 ? trials_needed(best_ratio, c->model->sample_size,
                                                    c->confidence, c->sprt_log_a)
                                    : HUGE_VAL;
    return c->prosac_need;
}

/* The points local optimisation's rounds score: the first lo_span, or all. */
static size_t lo_span(const tvg__consensus *c)
{
    /* a multiple of the scoring chunk, so that local optimisation's last fit continues the
       score of its rounds (msac_range) */
    const size_t span = c->model->lo_span / (CHUNK * BLOCK) * (CHUNK * BLOCK);
    return span > 0 && span < c->n ? span : c->n;
}

/* Refit on the points within the inlier threshold (the model's quick fit; the final refit is the
   accurate one) while the scoring cost decreases; the result replaces the best model if it is
   better. Fitting the points within half the threshold instead (a truncated sample of the noise,
   biased towards the model it came from) took 4 rounds for most samples and 20 % more time. With
   the model's lo_span below n the rounds compare their costs on the first lo_span points (a
   random subset: the engine's order), and the last refit alone is scored on all, given up once
   it costs more than the best model. On entry c->mask holds the flags of m (msac). */
static void local_optimise(tvg__consensus *c, size_t span, const double *m, const score *raw)
{
    double hc[TVG__MODEL_MAX];
    unsigned char *cur = c->mask, *next = c->mask2;
    score sc = *raw;
    int round;
    memcpy(hc, m, sizeof hc);
    /* the fits see no flags past span (msac_first writes only the first span) */
    memset(cur + span, 0, c->n - span);
    memset(next + span, 0, c->n - span);
    for (round = 0; round < LO_ROUNDS && sc.count >= (size_t)c->model->min_support; round++) {
        double hl[TVG__MODEL_MAX];
        score sl;
        unsigned char *t;
        int small;
        memcpy(hl, hc, sizeof hl);
        if (c->model->fit(c, cur, hl) != TVG_OK)
            break;
        if (!msac_first(c, span, hl, sc.cost, 0, next, &sl) || !(sl.cost < sc.cost))
            break;
        small = sl.cost > (1 - LO_TOL) * sc.cost;
        sc = sl;
        memcpy(hc, hl, sizeof hl);
        t = cur;
        cur = next;
        next = t;
        if (small)
            break;
    }
    /* the result on all points: it wins only if better than the best; the first span points
       are scored already (sc, and their flags in cur) */
    if (span < c->n && !msac_range(c, span, c->n, hc, c->best_cost, 0, cur, &sc))
        return;
    if (sc.cost < c->best_cost) {
        c->best_cost = sc.cost;
        c->best_count = sc.count;
        memcpy(c->best, hc, sizeof hc);
        memcpy(c->best_mask, cur, c->n);
    }
}

/* 1 when the raw sample's inliers (c->mask) are mostly inliers of the best model: its
   refinement would end in the best model's basin again. */
static int in_best_basin(const tvg__consensus *c, size_t span, const score *sc)
{
    const double same = c->model->same_basin > 0 ? c->model->same_basin : SAME_BASIN;
    size_t i, shared = 0;
    if (c->best_cost == HUGE_VAL || same > 1) /* above 1: no sample is skipped, skip the count */
        return 0;
    for (i = 0; i < span; i++)
        shared += c->mask[i] & c->best_mask[i] & 1;
    return (double)shared >= same * (double)sc->count;
}

/* Scores a model of a sample and, when its MSAC gain (n T^2 - cost: what its inliers save over
   calling every point an outlier) is at least LO_GAIN of the best gain of a sample so far,
   refines it. Every near-best sample is refined, not only those that beat the refined models: a
   raw sample rarely beats a refined model, and the basin of the true plane would never be
   explored once another basin was refined. With the model's lo_span below n the sample and the
   gains are scored on the first lo_span points (a random subset: the engine's order); the
   refinement's last fit alone is scored on all. */
static void consider(tvg__consensus *c, const double *m)
{
    const size_t span = lo_span(c);
    const double all_out = (double)span * c->ts2;
    const double bail = all_out - LO_GAIN * c->best_gain;
    score sc;
    if (!msac_first(c, span, m, bail, 1, c->mask, &sc))
        return;
    sprt_update_delta(c, (double)sc.count / (double)span);
    if (!(all_out - sc.cost > 0))
        return;
    if (all_out - sc.cost > c->best_gain) {
        c->best_gain = all_out - sc.cost;
        c->sprt_eps = SPRT_EPS_SHARE * (double)sc.count / (double)span;
        sprt_design(c);
    } else if (in_best_basin(c, span, &sc))
        return;
    local_optimise(c, span, m, &sc);
    /* the inlier ratio at the scoring threshold: the share of points whose samples lead to the
       basin; the ratio at the inlier threshold stopped the search before the true plane of
       graf1 -> graf3 was found for 41 of 400 seeds */
    c->need = trials_needed((double)c->best_count / (double)c->n, c->model->sample_size,
                            c->confidence, c->sprt_log_a);
    if (c->rank) {
        const double prosac = prosac_bound(c);
        if (prosac < c->need)
            c->need = prosac;
    }
}

static int search(tvg__consensus *c)
{
    const double factor = c->model->trials_factor > 0 ? c->model->trials_factor : 1.0;
    int trial;
    for (trial = 0; trial < c->max_trials && trial < factor * c->need; trial++) {
        double s1[2 * TVG__SAMPLE_MAX], s2[2 * TVG__SAMPLE_MAX];
        double models[TVG__SOLUTIONS_MAX * TVG__MODEL_MAX];
        int k, count;
        draw_sample(c, trial + 1, s1, s2);
        if (c->model->degenerate(c, s1, s2))
            continue;
        count = c->model->solve(s1, s2, models);
        for (k = 0; k < count; k++)
            consider(c, models + TVG__MODEL_MAX * k);
    }
    return trial;
}

/* Inner RANSAC (Chum, Matas and Kittler, "Locally optimized RANSAC", DAGM 2003): once the
   search has ended, model->inner_trials samples of twice the minimal size are drawn from the best
   model's inliers (within the inlier threshold), each fitted by the quick fit and refined by
   local optimisation, and a better result replaces the best model. The refits of local
   optimisation stop at the first inlier set that refits to itself, and on a plane-dominated pair
   that can be a wrong epipole sharing the plane and most off-plane matches with the true one; a
   fit to a part of the inliers starts elsewhere and can leave it (measured with the
   fundamental matrix: src/model_f.c). The inliers are those of the best model at each trial
   (Chum et al. sample those of the model the inner RANSAC started from): a trial that improved
   the best model moves the next ones to its inliers. The sample keeps the points' flags of
   best_mask, as fit receives them elsewhere. */
static void inner_ransac(tvg__consensus *c)
{
    const size_t span = lo_span(c), size = 2 * (size_t)c->model->sample_size;
    int trial;
    for (trial = 0; trial < c->model->inner_trials; trial++) {
        double m[TVG__MODEL_MAX];
        size_t i, k, in = 0;
        score sc;
        for (i = 0; i < c->n; i++)
            if (c->best_mask[i] & 2)
                c->pool[in++] = i;
        if (in <= size)
            return;
        memset(c->mask2, 0, c->n);
        for (k = 0; k < size; k++) {
            const size_t j = k + rng_below(c->rng, in - k), t = c->pool[k];
            c->pool[k] = c->pool[j];
            c->pool[j] = t;
            c->mask2[c->pool[k]] = c->best_mask[c->pool[k]];
        }
        memcpy(m, c->best, sizeof m);
        if (c->model->fit(c, c->mask2, m) != TVG_OK)
            continue;
        if (msac_first(c, span, m, HUGE_VAL, 0, c->mask, &sc))
            local_optimise(c, span, m, &sc);
    }
}

/* The basin of the final model: the quick fit on the points within the scoring threshold of the
   best model, re-evaluated until that set no longer changes. Refitting on everything within
   `threshold` from the search's best model instead lets an off-plane cluster pull the fit back
   into the wrong basin (graf1 -> graf3: 1.8 px instead of 0.4-0.6 px for 12 of 30 seeds).
   Leaves in m the last model whose cost did not increase. */
static void settle_basin(tvg__consensus *c, double *m)
{
    double cost = c->best_cost;
    int round;
    memcpy(m, c->best, sizeof c->best);
    c->fit_all = 1;
    mask_below(c, m);
    for (round = 0; round < REFIT_ROUNDS; round++) {
        double fitted[TVG__MODEL_MAX];
        size_t i, changed = 0;
        score sf;
        memcpy(fitted, m, sizeof fitted);
        if (c->model->fit(c, c->mask, fitted) != TVG_OK)
            break;
        /* the flags of the scoring are the next round's set (bit 0: within the scoring
           threshold), as mask_below would find them again */
        if (!msac_first(c, c->n, fitted, cost, 0, c->mask2, &sf))
            break;
        for (i = 0; i < c->n; i++) {
            const unsigned char f = c->mask2[i] & 1;
            changed += f != c->mask[i];
            c->mask[i] = f;
        }
        memcpy(m, fitted, sizeof fitted);
        cost = sf.cost;
        if (changed == 0)
            break;
    }
}

/* The final model: the model's refit of the points within `threshold` of the previous model,
   starting from the settled basin, until the set no longer changes. So out is the refit of
   exactly the points of c->mask, and c->mask those within `threshold` of out (of the previous
   iterate, if the set has not settled in REFIT_ROUNDS). c->d2 ends with the distances from
   out. Fitting the full set and not the scoring set matters for accuracy: the points within half
   the threshold are a truncated sample of the noise (2/3 of the inliers at sigma = threshold /
   3), and their fit is 1.2-2.9x less accurate than that of all the inliers. */
static int refit_until_stable(tvg__consensus *c, double *out)
{
    double start[TVG__MODEL_MAX], prev[TVG__MODEL_MAX];
    size_t i, m;
    int round, st;
    settle_basin(c, start);
    c->model->residuals(start, c->x1, c->x2, c->n, c->d2);
    for (i = 0; i < c->n; i++)
        c->mask[i] = c->d2[i] < c->t2;
    for (round = 0; round < REFIT_ROUNDS; round++) {
        size_t changed = 0;
        for (i = 0, m = 0; i < c->n; i++)
            m += c->mask[i];
        if (m < (size_t)c->model->min_support)
            return TVG_EDEGENERATE;
        c->refit_prev = round == 0 ? NULL : prev;
        c->refit_start = start;
        c->refit_last = round + 1 == REFIT_ROUNDS;
        st = c->model->refit(c, c->mask, out, c->d2);
        c->refit_prev = c->refit_start = NULL;
        if (st != TVG_OK)
            return st;
        memcpy(prev, out, sizeof prev);
        for (i = 0; i < c->n; i++)
            changed += (c->d2[i] < c->t2) != c->mask[i];
        if (changed == 0 || round + 1 == REFIT_ROUNDS)
            break;
        for (i = 0; i < c->n; i++)
            c->mask[i] = c->d2[i] < c->t2;
    }
    return TVG_OK;
}

/* The inliers are the points out was fitted to; their RMS distance from out. */
static size_t final_inliers(tvg__consensus *c, double *rms)
{
    double sum = 0;
    size_t i, n_in = 0;
    for (i = 0; i < c->n; i++)
        if (c->mask[i]) {
            n_in++;
            sum += c->d2[i];
        }
    *rms = n_in ? c->f0 * sqrt(sum / (double)n_in) : 0;
    return n_in;
}

static int finite_all(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int tvg__consensus_run(const tvg__model *model, const void *model_ctx, const double *p1,
                       const double *p2, size_t n, double f0, const tvg__ropt *o, double *out,
                       unsigned char *mask_out, tvg__consensus_result *res)
{
    tvg__consensus c;
    double fitted[TVG__MODEL_MAX], rms = 0;
    size_t n_in = 0;
    int trials = 0, st;
    if (o->quality && !finite_all(o->quality, n))
        return TVG_EINVAL;
    st = state_init(&c, model, model_ctx, p1, p2, n, f0, o);
    if (st == TVG_OK) {
        trials = search(&c);
        if (c.best_count >= (size_t)model->min_support)
            inner_ransac(&c);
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
        if (mask_out) {
            size_t i;
            for (i = 0; i < n; i++)
                mask_out[c.order[i]] = c.mask[i];
        }
        res->trials = trials;
        res->n_inliers = n_in;
        res->inlier_rms = rms;
    }
    state_free(&c);
    return st;
}
