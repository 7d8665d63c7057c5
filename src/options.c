/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "correction.h"
#include "homography_fit.h"
#include "options.h"

void tvg_homography_options_init(tvg_homography_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_iter = 100;
    opt->f0 = 0; /* automatic: chosen from the data by each call (src/scale.c) */
    opt->tol = 1e-10;
    opt->fns_init = TVG_HOMOGRAPHY_HYPERLS;
    opt->reserved = 0;
}

void tvg_homography_result_init(tvg_homography_result *res)
{
    if (!res)
        return;
    memset(res, 0, sizeof *res);
    res->struct_size = (uint32_t)sizeof *res;
}

/* The iteration options shared by the homography and correction structs; f0 == 0 is "automatic",
   resolved by the entry points once the points are checked. */
static int iteration_ok(int32_t max_iter, double f0, double tol)
{
    return max_iter >= 1 && isfinite(f0) && f0 >= 0 && isfinite(tol) && tol >= 0;
}

static int fns_init_ok(int m)
{
    return m == TVG_HOMOGRAPHY_LS || m == TVG_HOMOGRAPHY_DLT || m == TVG_HOMOGRAPHY_TAUBIN ||
           m == TVG_HOMOGRAPHY_HYPERLS;
}

/* NULL options are the init function's defaults, so that those live in one place. Every field
   exists since the first release (0.1.0), so a smaller struct_size is TVG_ESIZE; fields added
   later will be read only when struct_size covers them. */
int tvg__homography_options_read(const tvg_homography_options *opt, tvg__hopt *out)
{
    tvg_homography_options d;
    if (!opt) {
        tvg_homography_options_init(&d);
        opt = &d;
    } else if (opt->struct_size < sizeof *opt)
        return TVG_ESIZE;
    if (!iteration_ok(opt->max_iter, opt->f0, opt->tol) || !fns_init_ok(opt->fns_init) ||
        opt->reserved != 0)
        return TVG_EINVAL;
    out->max_iter = opt->max_iter;
    out->f0 = opt->f0;
    out->tol = opt->tol;
    out->fns_init = opt->fns_init;
    return TVG_OK;
}

int tvg__homography_result_check(const tvg_homography_result *res)
{
    return (!res || res->struct_size >= sizeof *res) ? TVG_OK : TVG_ESIZE;
}

void tvg__homography_result_write(tvg_homography_result *res, int iterations, double rms)
{
    if (!res)
        return;
    res->iterations = iterations;
    res->residual_rms = rms;
}

void tvg_correct_options_init(tvg_correct_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_iter = 100;
    opt->f0 = 0; /* automatic: chosen from the data by each call (src/scale.c) */
    opt->tol = 1e-11;
}

void tvg_correct_result_init(tvg_correct_result *res)
{
    if (!res)
        return;
    memset(res, 0, sizeof *res);
    res->struct_size = (uint32_t)sizeof *res;
}

int tvg__correct_options_read(const tvg_correct_options *opt, tvg__copt *out)
{
    tvg_correct_options d;
    if (!opt) {
        tvg_correct_options_init(&d);
        opt = &d;
    } else if (opt->struct_size < sizeof *opt)
        return TVG_ESIZE;
    if (!iteration_ok(opt->max_iter, opt->f0, opt->tol))
        return TVG_EINVAL;
    out->max_iter = opt->max_iter;
    out->f0 = opt->f0;
    out->tol = opt->tol;
    return TVG_OK;
}

int tvg__correct_result_check(const tvg_correct_result *res)
{
    return (!res || res->struct_size >= sizeof *res) ? TVG_OK : TVG_ESIZE;
}

void tvg__correct_result_write(tvg_correct_result *res, const struct tvg__point_stats *stats)
{
    if (!res)
        return;
    res->max_iterations = stats->max_passes;
    res->n_failed = stats->n_failed;
    res->n_exact = stats->n_exact;
}

void tvg_robust_options_init(tvg_robust_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_trials = 2000;
    opt->threshold = 3.0;
    opt->confidence = 0.999;
    opt->seed = 0;
    opt->refine_method = TVG_HOMOGRAPHY_FNS;
    opt->reserved = 0;
    opt->quality = NULL;
}

void tvg_robust_result_init(tvg_robust_result *res)
{
    if (!res)
        return;
    memset(res, 0, sizeof *res);
    res->struct_size = (uint32_t)sizeof *res;
}

/* The size of tvg_robust_options in 0.1: quality (0.2) is the first field after it. */
#define ROBUST_OPTIONS_0_1 offsetof(tvg_robust_options, quality)

/* A 0.1 caller's struct ends before quality: it is not read then (NULL, uniform sampling). The
   qualities themselves need n and are checked by the engine (tvg__consensus_run). */
int tvg__robust_options_read(const tvg_robust_options *opt, tvg__ropt *out)
{
    tvg_robust_options d;
    if (!opt) {
        tvg_robust_options_init(&d);
        opt = &d;
    } else if (opt->struct_size < ROBUST_OPTIONS_0_1)
        return TVG_ESIZE;
    if (opt->max_trials < 1 || !isfinite(opt->threshold) || !(opt->threshold > 0) ||
        !(opt->confidence > 0 && opt->confidence < 1) ||
        !tvg__homography_method_ok(opt->refine_method) || opt->reserved != 0)
        return TVG_EINVAL;
    out->max_trials = opt->max_trials;
    out->threshold = opt->threshold;
    out->confidence = opt->confidence;
    out->seed = opt->seed;
    out->refine_method = opt->refine_method;
    out->quality = opt->struct_size >= sizeof *opt ? opt->quality : NULL;
    return TVG_OK;
}

int tvg__robust_result_check(const tvg_robust_result *res)
{
    return (!res || res->struct_size >= sizeof *res) ? TVG_OK : TVG_ESIZE;
}

void tvg__robust_result_write(tvg_robust_result *res, int trials, size_t n_inliers, double rms)
{
    if (!res)
        return;
    res->trials = trials;
    res->n_inliers = (uint64_t)n_inliers;
    res->inlier_rms = rms;
}

void tvg_fundamental_options_init(tvg_fundamental_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_iter = 100;
    opt->f0 = 0.0;
    opt->tol = 1e-10;
}

void tvg_fundamental_result_init(tvg_fundamental_result *res)
{
    if (!res)
        return;
    memset(res, 0, sizeof *res);
    res->struct_size = (uint32_t)sizeof *res;
}

/* f0 == 0 is valid here (chosen from the data); negative or non-finite f0 is not. */
int tvg__fundamental_options_read(const tvg_fundamental_options *opt, tvg__fopt *out)
{
    tvg_fundamental_options d;
    if (!opt) {
        tvg_fundamental_options_init(&d);
        opt = &d;
    } else if (opt->struct_size < sizeof *opt)
        return TVG_ESIZE;
    if (opt->max_iter < 1 || !isfinite(opt->f0) || opt->f0 < 0 || !isfinite(opt->tol) ||
        opt->tol < 0)
        return TVG_EINVAL;
    out->max_iter = opt->max_iter;
    out->f0 = opt->f0;
    out->tol = opt->tol;
    return TVG_OK;
}

int tvg__fundamental_result_check(const tvg_fundamental_result *res)
{
    return (!res || res->struct_size >= sizeof *res) ? TVG_OK : TVG_ESIZE;
}

void tvg__fundamental_result_write(tvg_fundamental_result *res, int iterations, double rms,
                                   double cost)
{
    if (!res)
        return;
    res->iterations = iterations;
    res->residual_rms = rms;
    res->cost = cost;
}
