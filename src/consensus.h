/* SPDX-License-Identifier: MIT */
/* The sample-consensus engine (src/consensus.c): minimal samples scored by MSAC on a squared
   distance with early rejection (SPRT), local optimisation of near-best samples, optionally an
   inner RANSAC of the best model's inliers, and a final refit re-evaluated until the inlier set
   is stable. It knows a model only through tvg__model, so
   that each robust estimator is a model table and a thin entry point.

   What the engine expects of a model, and what changed in 0.2 (a model written against 0.1
   keeps working; its results change as the engine's do):
   - The engine keeps the points in a random order of its own (from the seed): c->x1, c->x2
     and every mask are in that order (c->order[k] is the caller's index of point k; c->p1,
     c->p2 are the caller's arrays), the caller's mask is put back at the end.
     A model must not assume the caller's order (tvg__consensus_gather is the way to the pixels).
   - fit (local optimisation) gets, in mask, the points within the INLIER threshold of the model
     it starts from (0.1: within the scoring threshold), and in m that model (0.1: garbage); with
     inner_trials (0.2), also a random subset of 2 sample_size of the best model's inliers, m
     then the best model. The mask's nonzero bytes are the points to fit; their value carries
     engine flags.
   - refit is called first on the points within the inlier threshold of the settled basin, then
     on those of its own previous result until the set is stable; the model returned to the
     caller is the refit of exactly the returned inliers. c->refit_prev is NULL in the first
     round and the previous round's refit after it, c->refit_start the settled basin's model; an
     iterative refit may start from them. The d2
     it writes decide the inliers (d2 < t2): they must be the scoring distance of residuals, or
     one that agrees with it. (0.1: refit was also used for the basin rounds, at the scoring
     threshold, and its last result was returned with the points within the inlier threshold.)
   - models_per_sample (optional, at the end) tunes the SPRT. */
#ifndef TVG_CONSENSUS_H
#define TVG_CONSENSUS_H

#include <stddef.h>
#include <stdint.h>

#include "options.h"

#define TVG__MODEL_MAX 9     /* doubles per model */
#define TVG__SAMPLE_MAX 8    /* points per minimal sample */
#define TVG__SOLUTIONS_MAX 3 /* models per minimal sample */

typedef struct tvg__consensus tvg__consensus;

/* A model. Points handed to degenerate, solve and residuals are f0-normalised. */
typedef struct tvg__model {
    int sample_size; /* points per minimal sample, <= TVG__SAMPLE_MAX */
    int min_support; /* fewest inliers an accepted model has */
    /* 1 when the minimal sample cannot be all inliers or fixes no model. */
    int (*degenerate)(const tvg__consensus *c, const double *s1, const double *s2);
    /* The models of a minimal sample, TVG__MODEL_MAX doubles apart; returns their count. */
    int (*solve)(const double *s1, const double *s2, double *models);
    /* The squared distances d2[i] of n points from model m (the scoring distance). */
    void (*residuals)(const double *m, const double *x1, const double *x2, size_t n, double *d2);
    /* Local optimisation: a quick fit m to the points of mask (nonzero bytes); a tvg status. On
       entry m holds the model whose inliers mask are, or whose inliers mask is a subset of
       (inner_trials): a starting point the fit may use or ignore. */
    int (*fit)(const tvg__consensus *c, const unsigned char *mask, double *m);
    /* The final refit to the points of mask: the model as returned to the caller in out, and the
       squared distances of all n points from it in d2 (the scoring distance); a tvg status (not
       TVG_OK: the call fails with it). */
    int (*refit)(const tvg__consensus *c, const unsigned char *mask, double *out, double *d2);
    /* ---- optional, added in 0.2 (0 or NULL: the default stated) ---- */
    /* mean number of models solve returns per sample, for the SPRT; 0 means 1 */
    double models_per_sample;
    /* factor on the trials the confidence needs; 0 means 1 */
    double trials_factor;
    /* a sample whose inliers at the scoring threshold are at least this share of the best
       model's is not refined (unless it is the best sample yet); 0 means the engine's
       SAME_BASIN, above 1 refines every near-best sample */
    double same_basin;
    /* the scoring of len points (x1, x2 from the first) in blocks of `block` points (the last
       may be shorter), fused with residuals, bit-identical to what msac computes from residuals:
       per block b, cost[b] the sum of min(d2, ts2) summed as msac sums it (two lanes: the points
       alternately, in order, the lanes added at the end; an odd last point's partner counted at
       ts2 and taken out again) and count[b] the points with d2 < ts2; when mask is not NULL,
       mask[k] = (d2 < ts2) | (d2 < t2) << 1. NULL: msac calls residuals */
    void (*score_block)(const double *m, const double *x1, const double *x2, size_t len,
                        size_t block, double ts2, double t2, unsigned char *mask, double *cost,
                        size_t *count);
    /* the search scores its samples, and local optimisation's rounds compare their refits, on
       the first lo_span points only (the engine's random order); a refinement's last refit is
       scored on all, continuing the rounds' score; rounded down to a multiple of 64, the
       engine's scoring chunk; 0 (or below 64): all points */
    size_t lo_span;
    /* once the search has ended, this many samples of twice sample_size points drawn from the
       best model's inliers (within the inlier threshold), each fitted by fit and refined by
       local optimisation, the better result replacing the best model (inner RANSAC); 0: none */
    int inner_trials;
} tvg__model;

/* The state of one call. Models read it; only the engine writes it. */
struct tvg__consensus {
    const tvg__model *model;
    const void *model_ctx; /* the model's own parameters (refit options) */
    const double *p1, *p2; /* the caller's points, pixels, in the caller's order (order[]) */
    size_t *order;         /* order[k]: the caller's index of point k */
    size_t *pool;          /* scratch: n indices (inner RANSAC's inliers) */
    size_t n;
    double f0;            /* x = p / f0 */
    double *x1, *x2;      /* the normalised points */
    double *g1, *g2;      /* scratch for tvg__consensus_gather (2 n each, g2 = g1 + 2 n) */
    double *d2;           /* scratch: n squared distances */
    unsigned char *mask;  /* scratch: n flags */
    unsigned char *mask2; /* scratch: n more flags */
    /* msac's flags of best over all n points: bit 0 within the scoring threshold, bit 1 within
       the inlier threshold */
    unsigned char *best_mask;
    double scale2;  /* mean squared distance of x1 from its centroid */
    double t2, ts2; /* squared thresholds (normalised): inlier, scoring */
    double confidence;
    int max_trials;
    uint64_t rng[4]; /* xoshiro256** state */
    /* the best locally optimised model so far */
    double best[TVG__MODEL_MAX];
    double best_cost;  /* its MSAC cost */
    double best_gain;  /* the largest MSAC gain (n T^2 - cost) of a raw sample */
    size_t best_count; /* its points within the scoring threshold */
    double need;       /* trials needed for the confidence at the best inlier ratio */
    /* during the final refit: NULL in its first round, else the previous round's refit (the
       model as returned to the caller), from which an iterative refit may start */
    const double *refit_prev;
    /* during the final refit: the settled basin's model (normalised, as residuals takes it),
       from which an iterative refit may start its first round */
    const double *refit_start;
    /* 1 while the basin of the final model is settled (its fits want every flagged point), 0
       during the search (where a fit may use a subset) */
    int fit_all;
    /* during the final refit: 1 in the last round the engine allows (its result is returned even
       if its inlier set differs from the one fitted), else 0 */
    int refit_last;
    /* the SPRT (src/consensus.c): good and bad inlier ratios, the log steps, the log threshold */
    double sprt_eps, sprt_delta, sprt_models, sprt_log_in, sprt_log_out, sprt_log_a;
    /* PROSAC (src/consensus.c), when the caller gave qualities; else rank is NULL. rank[k]: the
       point of rank k (by decreasing quality); the samples come from the first prosac_n ranks;
       T_n and T'_n of the growth function; prosac_need: the trials the best model's ratio within
       a top-ranked set needs (computed for the model of cost prosac_cost) */
    size_t *rank;
    size_t prosac_n;
    double prosac_tn, prosac_tn_prime, prosac_need, prosac_cost;
};

/* Copies the pixel points of mask into c->g1, c->g2; returns how many. */
size_t tvg__consensus_gather(const tvg__consensus *c, const unsigned char *mask);

/* The points of mask as normalised pairs (x1, y1, x2, y2) = (p1, p2) / f0, four doubles a pair,
   into c->g1 (which has room for 4 n with c->g2); returns how many. */
size_t tvg__consensus_gather_pairs(const tvg__consensus *c, const unsigned char *mask);

typedef struct tvg__consensus_result {
    int trials;
    size_t n_inliers;
    double inlier_rms; /* pixels */
} tvg__consensus_result;

/* Robust estimation of model from the n validated correspondences p1, p2 (pixels) with scale f0:
   out (the refit's model), mask_out (n bytes, may be NULL) and res are written on TVG_OK only.
   TVG_EINVAL when o->quality holds a NaN/Inf; TVG_EDEGENERATE when no model reaches
   min_support; TVG_ENOMEM; or the refit's failure. */
int tvg__consensus_run(const tvg__model *model, const void *model_ctx, const double *p1,
                       const double *p2, size_t n, double f0, const tvg__ropt *o, double *out,
                       unsigned char *mask_out, tvg__consensus_result *res);

#endif /* TVG_CONSENSUS_H */
