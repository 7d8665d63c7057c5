/* SPDX-License-Identifier: MIT */
/* The fundamental matrix as a model of the sample consensus: 7-point samples (up to three F
   each), the Sampson distance for scoring, the 8-point algorithm for local optimisation, and
   maximum likelihood for the final refit, preceded once by the dominant-plane analysis of
   src/degensac.c. Models are f0-normalised F (x2n^T F x1n = 0, xn = (x / f0, y / f0, 1)). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "consensus.h"
#include "degensac.h"
#include "fmatrix.h"
#include "fml.h"
#include "fquick.h"
#include "linalg.h"
#include "model_f.h"
#include "sampson_f.h"
#include "seven_point.h"
#include "small.h"
#include "tvg.h"

/* A model has at least this many inliers: twice a minimal sample, as for the homography. */
#define MIN_SUPPORT 14
/* Two points of a sample closer than this (squared, relative to the points' mean squared spread)
   coincide: the seven constraints are then dependent. */
#define SAMPLE_COINCIDE 1e-12
/* The search of F is twice as long as the confidence needs, and refines every near-best
   sample, also those whose inliers are mostly the best model's: at 77 % inliers (aloe) the right
   basin and a tilted one share most inliers, and with the engine's defaults the search of seeds 0
   and 3 ended in the tilted basin (MSAC cost 2626 and 2749 against 2362-2377 in units of the
   squared scoring threshold, the final fits 16.7 and 22.7 px off the true F). With both, every
   seed's settled basin cost 2358-2366.
   Measured again with the quick fit of local optimisation (src/fquick.c), seeds 0-39 of the
   demo's 15 pairs (600 runs, right / wrong / refused): it is the refinement of every near-best
   sample that keeps aloe out of the tilted basin (aloe alone with the confidence's trials: 37 / 0
   / 3 with it, 30 / 6 / 4 with the engine's same-basin rule); the factor on the trials buys right
   runs on the small stereo pairs, whose searches end at max_trials or a few hundred trials:
   factor 1, 1.5, 2, 3: 275 / 6 / 279, 279 / 5 / 276, 282 / 5 / 273, 282 / 5 / 273, and on seeds
   0-9 63 / 1 / 76, 64 / 0 / 76, 67 / 0 / 73, 68 / 0 / 72.
   With the plane analysis that refines the full F of every improving sample (src/degensac.c),
   seeds 0-59 of the demo's 14 pairs with a true F (840 runs): factor 2 and 3 both 595 / 0 / 245,
   run for run the same letters; factor 1 589 / 1 / 250 (stereo 09, seed 0, wrong). So 2: a
   quarter to a third less time on the small pairs, about 5 % on aloe. */
#define TRIALS_FACTOR 2.0
#define SAME_BASIN_F 2.0
/* Inner RANSAC after the search (src/consensus.c): samples of 14 of the best model's inliers.
   On the demo's stereo 08 (294 matches, a chessboard holding 40 % of the consensus) the search
   ended, on 34 of seeds 0-199, in a wrong basin that shares the plane and most off-plane matches
   with the true one (107 inliers and an MSAC cost of 229 against 120-122 and 210, in units of the
   squared scoring threshold, for seed 138; its epipole at x = 4200 px, the true one at -34000),
   and the plane analysis caught all but one (seed 138, 16 px of line error, accepted: its plane,
   refitted on 53 matches, was tilted, and in its family [e]x H the true epipole's refinement
   stopped at 35 off-plane matches where the true F has 48). Without the plane analysis (every
   consensus kept: a build for the measurement), seeds 0-199 gave 14 wrong runs (above 10 px) on
   stereo 08 and 1 on stereo 09; with 10 inner trials 1 (14.3 px), with 30 none, the largest
   errors 25.1 -> 14.3 -> 2.4 px (stereo 08), 10.7 -> 9.0 -> 4.0 (09), 6.4 -> 1.6 -> 1.6 (01).
   With the plane analysis
   (TVG__PLANE_DOMINANT 0.2), seeds 0-599 of the 14 pairs (8400 runs), right / wrong / refused:
   none 5967 / 4 / 2429 (the previous version, with 0.3 as well: stereo 08 seed 138, 09 seed 401,
   05 seeds 262 and 444; with 0.2 and no inner RANSAC 5967 / 2 / 2431, stereo 08 seed 138 and 09
   seed 401 still wrong), 3 trials 5976 / 1 / 2423,
   5 trials 5986 / 0 / 2414 (22 runs above 5 px of line error), 10 trials 5987 / 0 / 2413 (15),
   20 trials 5986 / 0 / 2414 (9). 10 for the cost: 9 % more instructions on aloe (callgrind,
   seeds 0-4; its errors unchanged), 2-4 % on the small pairs; 20 would double it for fewer
   imprecise runs, none of them wrong. */
#define INNER_TRIALS 10

static int coincide(const double *s, double scale2)
{
    int a, b;
    for (a = 0; a < 7; a++)
        for (b = a + 1; b < 7; b++) {
            const double dx = s[2 * a] - s[2 * b], dy = s[2 * a + 1] - s[2 * b + 1];
            if (!(dx * dx + dy * dy > SAMPLE_COINCIDE * scale2))
                return 1;
        }
    return 0;
}

static int degenerate(const tvg__consensus *c, const double *s1, const double *s2)
{
    return coincide(s1, c->scale2) || coincide(s2, c->scale2);
}

static int solve(const double *s1, const double *s2, double *models)
{
    return tvg__seven_point(s1, s2, models);
}

static void residuals(const double *F, const double *x1, const double *x2, size_t n, double *d2)
{
    tvg__sampson_f_all(F, x1, x2, n, d2);
}

/* ---- fused scoring (tvg__model.score_block): the Sampson distance and msac's sums together ---- */
#if TVG__LANES == 2
/* An odd last point's distance is the scalar one, as tvg__sampson_f_all gives it. */
#  define KDIST(F, x, y, u, v) tvg__sampson_f2(F, x, y, u, v)
#  define KDIST_LAST(F, a, b) tvg__vset(tvg__sampson_f(F, a, b), HUGE_VAL)
#  include "score_block_kernel.h"
#  undef KDIST_LAST
#  undef KDIST

/* Four points at a time with AVX2 where the compiler can target it, the same sums. */
#  if TVG__AVX2_BUILD
#    include "avx2_begin.h"
#    define KDIST(F, x, y, u, v) tvg__sampson_f4(F, x, y, u, v)
#    include "score_block_kernel.h"
#    undef KDIST
#    include "avx2_end.h"
#  endif
#  define SCORE_BLOCK score_block
#else
#  define SCORE_BLOCK NULL /* one lane: msac's residuals path */
#endif

/* Local optimisation fits at most this many of its inliers: the first ones, a random subset
   since the engine keeps the points in a random order (as the homography's LO_POINTS); the
   basin's settling fits all of them, and the final refit is the accurate one. Measured over seeds
   0-39 of the demo's 15 pairs (600 runs), right / wrong / refused: every inlier 283 / 6 / 271
   (the runs of the LAPACK 8-point fit before: the same inliers, trials and errors), 1000 points
   282 / 5 / 273 and on seeds 0-9 the runs of every inlier, 256 points 285 / 5 / 270 but 66 / 0 /
   74 on seeds 0-9 (stereo 01 and 06, whose 442 and 478 matches it subsamples). On aloe (6950
   inliers) 1000 points take 38 % fewer instructions than all (callgrind, five seeds), 256 points
   44 %. 512 points, with the scoring on LO_SPAN_F points: the demo's 840 runs (seeds 0-59 of
   the 14 pairs with a true F) give the letters of 1000 points run for run (595 / 0 / 245; no
   pair but aloe has 512 inliers, so only aloe's runs can change). */
#define LO_POINTS 512
/* Samples are scored, and local optimisation's rounds compare their refits, on the first this
   many points (a random subset, as for LO_POINTS: twice LO_POINTS, so that a fit still finds its
   LO_POINTS inliers there at an inlier ratio of a half); only each refinement's last fit is
   scored on all points, given up once it costs more than the best model: the full passes of
   every sample that passed the SPRT and of every round were most of the scoring's time on aloe
   (8801 matches). Aloe, seeds 0-59: errors 1.20-3.99 px, mean 2.41 px (main before: 2.57 px),
   inliers 6951-6957; callgrind over seeds 0-4 with LO_SPAN of src/degensac.c: 389 M instructions
   against 441 M with the rounds alone on the span, 498 M with neither, 539 M with neither and
   1000 LO_POINTS; the demo's 840 runs the same letters run for run. Below this many matches
   nothing changes. */
#define LO_SPAN_F (2 * LO_POINTS)

/* Local optimisation's quick 8-point fit (src/fquick.c) on the normalised points in place, from
   the model m whose inliers mask flags. */
static int fit(const tvg__consensus *c, const unsigned char *mask, double *m)
{
    const tvg__model_f_ctx *ctx = c->model_ctx;
    return tvg__fquick_fit(c->x1, c->x2, c->n, mask, c->fit_all ? c->n : LO_POINTS,
                           ctx->state->pick, m);
}

int tvg__model_f_state_init(tvg__model_f_state *s, size_t n)
{
    int st;
    memset(s, 0, sizeof *s);
    s->mask = malloc(2 * n);
    s->prev = s->mask ? s->mask + n : NULL;
    s->pick = malloc(n * sizeof *s->pick);
    s->damping = tvg__fundamental_ml_damping();
    st = tvg__degensac_init(&s->dg, n);
    if (st == TVG_OK && (!s->mask || !s->pick))
        st = TVG_ENOMEM;
    return st;
}

void tvg__model_f_state_free(tvg__model_f_state *s)
{
    tvg__degensac_free(&s->dg);
    free(s->mask);
    free(s->pick);
    s->mask = s->prev = NULL;
    s->pick = NULL;
}

/* The nearest rank-2 F (Frobenius), F - F v3 v3^T for the smallest right singular vector v3: the
   plane analysis needs the epipole, and a sample's 7-point F is of rank 2 only to rounding. */
static int rank2(const double Fin[9], double F[9])
{
    double s[3], vt[9], Fv[3];
    int i, j, st = tvg__svd_small(Fin, 3, 3, s, vt);
    if (st != TVG_OK)
        return st;
    for (i = 0; i < 3; i++)
        Fv[i] = Fin[3 * i] * vt[6] + Fin[3 * i + 1] * vt[7] + Fin[3 * i + 2] * vt[8];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            F[3 * i + j] = Fin[3 * i + j] - Fv[i] * vt[6 + j];
    return TVG_OK;
}

/* Maximum likelihood on the points of mask from the one start Fs (normalised): the refit's model
   is already in the right basin (the consensus's, then the previous round's), so the estimator's
   own starts (HyperLS, and on near-planar points four more) are not needed. Measured on the
   demo's 15 pairs, seeds 0-9: the same outcomes and errors against the truth as with the
   estimator's starts, aloe (6950 inliers) 6 % faster. */
static int ml_from(const tvg__consensus *c, const unsigned char *mask, const double Fs[9],
                   double F[9], double Fn[9])
{
    const tvg__model_f_ctx *ctx = c->model_ctx;
    const size_t m = tvg__consensus_gather_pairs(c, mask);
    double start[9], t[9];
    int st, it = 0;
    if (m < 8)
        return TVG_EDEGENERATE;
    st = rank2(Fs, start);
    if (st != TVG_OK)
        return st;
    if (!(tvg__unit_norm(start, 9) > 0))
        return TVG_EDEGENERATE;
    st = tvg__fundamental_ml_warm(c->g1, m, ctx->fopt.max_iter, ctx->fopt.tol, start,
                                  &ctx->state->damping, t, &it);
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    if (!tvg__f_to_pixels(t, c->f0, F))
        return TVG_EDEGENERATE;
    return tvg__f_to_normalised(F, c->f0, Fn) ? TVG_OK : TVG_EDEGENERATE;
}

/* The model the final refit starts from: the engine's settled basin (its best model before). */
static const double *start_model(const tvg__consensus *c)
{
    return c->refit_start ? c->refit_start : c->best;
}

/* The dominant-plane analysis decides, once, whether the consensus of the best model stands, is
   replaced by the plane-and-parallax consensus, or the data do not decide F (TVG_EDEGENERATE). */
static int plane_check(const tvg__consensus *c, tvg__model_f_state *s)
{
    const tvg__model_f_ctx *ctx = c->model_ctx;
    tvg__degensac *dg = &s->dg;
    double F[9];
    size_t i;
    int st = rank2(start_model(c), F);
    if (st != TVG_OK)
        return st;
    tvg__degensac_analyse(dg, c->x1, c->x2, c->n, F, s->mask, sqrt(c->t2), ctx->seed);
    if (dg->verdict == TVG__DG_NO_PARALLAX || dg->verdict == TVG__DG_AMBIGUOUS)
        return TVG_EDEGENERATE;
    if (dg->verdict == TVG__DG_REPLACED)
        for (i = 0; i < c->n; i++)
            s->mask[i] = tvg__sampson_f(dg->F, c->x1 + 2 * i, c->x2 + 2 * i) < c->t2;
    return TVG_OK;
}

/* The refit is on the matches within the full threshold of the previous model (the engine's
   settled basin at first), not on the engine's tighter scoring set: maximum likelihood on a set truncated at about
   one noise sigma confirms the model it was cut by (measured on the dominant-plane scenes of the
   tests, 1 px threshold and sigma 0.5 px: the off-plane matches that disagreed with the epipole
   were dropped, and the epipole stayed off). The engine's mask decides only when to stop. */
static int refit(const tvg__consensus *c, const unsigned char *mask, double *F, double *d2)
{
    const tvg__model_f_ctx *ctx = c->model_ctx;
    tvg__model_f_state *s = ctx->state;
    double Fp[9], Fn[9];
    size_t i;
    int st = TVG_OK;
    (void)mask;
    residuals(s->refits == 0 ? start_model(c) : s->last, c->x1, c->x2, c->n, d2);
    for (i = 0; i < c->n; i++)
        s->mask[i] = d2[i] < c->t2;
    if (s->refits == 0)
        st = plane_check(c, s);
    if (st != TVG_OK)
        return st;
    /* the same matches as the last refit give the same ML fit: reuse it */
    if (s->refits > 0 && memcmp(s->mask, s->prev, c->n) == 0) {
        residuals(s->last, c->x1, c->x2, c->n, d2);
        memcpy(F, s->last_pixels, sizeof s->last_pixels);
        return TVG_OK;
    }
    st = ml_from(c, s->mask,
                 s->refits > 0                       ? s->last
                 : s->dg.verdict == TVG__DG_REPLACED ? s->dg.F
                                                     : start_model(c),
                 Fp, Fn);
    s->refits++;
    if (st != TVG_OK)
        return st;
    residuals(Fn, c->x1, c->x2, c->n, d2);
    memcpy(s->prev, s->mask, c->n);
    memcpy(s->last, Fn, sizeof Fn);
    memcpy(s->last_pixels, Fp, sizeof Fp);
    memcpy(F, Fp, sizeof Fp);
    return TVG_OK;
}

/* Designated: fields the engine may add later keep their defaults. */
const tvg__model tvg__model_fundamental = {.sample_size = 7,
                                           .min_support = MIN_SUPPORT,
                                           .degenerate = degenerate,
                                           .solve = solve,
                                           .residuals = residuals,
                                           .fit = fit,
                                           .refit = refit,
                                           .trials_factor = TRIALS_FACTOR,
                                           .same_basin = SAME_BASIN_F,
                                           .lo_span = LO_SPAN_F,
                                           .inner_trials = INNER_TRIALS,
                                           .score_block = SCORE_BLOCK};
