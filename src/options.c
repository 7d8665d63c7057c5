/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "tvg_internal.h"

/* The first released layout ends after tol (API.md); later fields are read only when the caller's
   struct_size covers them, so that callers built against 0.1 headers keep working. */
#define HOPT_V1_SIZE (offsetof(tvg_homography_options, tol) + sizeof(double))
#define HRES_V1_SIZE (offsetof(tvg_homography_result, residual_rms) + sizeof(double))
#define FITS(s, type, field) ((s) >= offsetof(type, field) + sizeof(((type *)0)->field))

void tvg_homography_options_init(tvg_homography_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_iter = 100;
    opt->f0 = 600.0;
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

/* The iteration options shared by the homography and correction structs. */
static int iteration_ok(int32_t max_iter, double f0, double tol)
{
    return max_iter >= 1 && isfinite(f0) && f0 > 0 && isfinite(tol) && tol >= 0;
}

/* The read functions start from the init function's defaults, so that those live in one place. */
int tvg__homography_options_read(const tvg_homography_options *opt, tvg__hopt *out)
{
    tvg_homography_options d;
    tvg_homography_options_init(&d);
    if (!opt)
        opt = &d;
    else if (opt->struct_size < HOPT_V1_SIZE)
        return TVG_ESIZE;
    if (!iteration_ok(opt->max_iter, opt->f0, opt->tol))
        return TVG_EINVAL;
    out->max_iter = opt->max_iter;
    out->f0 = opt->f0;
    out->tol = opt->tol;
    out->fns_init = d.fns_init;
    if (FITS(opt->struct_size, tvg_homography_options, fns_init)) {
        const int m = opt->fns_init;
        if (m != TVG_HOMOGRAPHY_LS && m != TVG_HOMOGRAPHY_DLT && m != TVG_HOMOGRAPHY_TAUBIN &&
            m != TVG_HOMOGRAPHY_HYPERLS)
            return TVG_EINVAL;
        out->fns_init = m;
    }
    if (FITS(opt->struct_size, tvg_homography_options, reserved) && opt->reserved != 0)
        return TVG_EINVAL;
    return TVG_OK;
}

int tvg__homography_result_check(const tvg_homography_result *res)
{
    return (!res || res->struct_size >= HRES_V1_SIZE) ? TVG_OK : TVG_ESIZE;
}

void tvg__homography_result_write(tvg_homography_result *res, int iterations, double rms)
{
    if (!res)
        return;
    res->iterations = iterations;
    res->residual_rms = rms;
}

#define COPT_V1_SIZE (offsetof(tvg_correct_options, tol) + sizeof(double))
#define CRES_V1_SIZE (offsetof(tvg_correct_result, n_failed) + sizeof(uint64_t))

void tvg_correct_options_init(tvg_correct_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->struct_size = (uint32_t)sizeof *opt;
    opt->max_iter = 100;
    opt->f0 = 600.0;
    opt->tol = 1e-9;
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
    tvg_correct_options_init(&d);
    if (!opt)
        opt = &d;
    else if (opt->struct_size < COPT_V1_SIZE)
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
    return (!res || res->struct_size >= CRES_V1_SIZE) ? TVG_OK : TVG_ESIZE;
}

void tvg__correct_result_write(tvg_correct_result *res, int max_iterations, uint64_t n_failed,
                               uint64_t n_exact)
{
    if (!res)
        return;
    res->max_iterations = max_iterations;
    res->n_failed = n_failed;
    if (FITS(res->struct_size, tvg_correct_result, n_exact))
        res->n_exact = n_exact;
}

#define ROPT_V1_SIZE (offsetof(tvg_robust_options, reserved) + sizeof(int32_t))
#define RRES_V1_SIZE (offsetof(tvg_robust_result, inlier_rms) + sizeof(double))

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
}

void tvg_robust_result_init(tvg_robust_result *res)
{
    if (!res)
        return;
    memset(res, 0, sizeof *res);
    res->struct_size = (uint32_t)sizeof *res;
}

int tvg__robust_options_read(const tvg_robust_options *opt, tvg__ropt *out)
{
    tvg_robust_options d;
    tvg_robust_options_init(&d);
    if (!opt)
        opt = &d;
    else if (opt->struct_size < ROPT_V1_SIZE)
        return TVG_ESIZE;
    if (opt->max_trials < 1 || !isfinite(opt->threshold) || !(opt->threshold > 0) ||
        !(opt->confidence > 0 && opt->confidence < 1) || opt->refine_method < TVG_HOMOGRAPHY_LS ||
        opt->refine_method > TVG_HOMOGRAPHY_ONESTEP || opt->reserved != 0)
        return TVG_EINVAL;
    out->max_trials = opt->max_trials;
    out->threshold = opt->threshold;
    out->confidence = opt->confidence;
    out->seed = opt->seed;
    out->refine_method = opt->refine_method;
    return TVG_OK;
}

int tvg__robust_result_check(const tvg_robust_result *res)
{
    return (!res || res->struct_size >= RRES_V1_SIZE) ? TVG_OK : TVG_ESIZE;
}

void tvg__robust_result_write(tvg_robust_result *res, int trials, size_t n_inliers, double rms)
{
    if (!res)
        return;
    res->trials = trials;
    res->n_inliers = (uint64_t)n_inliers;
    res->inlier_rms = rms;
}
