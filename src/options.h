/* SPDX-License-Identifier: MIT */
/* The caller's option structs, read once per call into plain internal copies, and the result
   structs written at the end (src/options.c). The read and check functions return a tvg status:
   TVG_ESIZE for a struct_size below the struct's size, TVG_EINVAL for a bad value. The defaults
   live in the public *_options_init functions only. */
#ifndef TVG_OPTIONS_H
#define TVG_OPTIONS_H

#include <stddef.h>
#include <stdint.h>

#include "tvg.h"

typedef struct tvg__hopt {
    int max_iter;
    double f0;
    double tol;
    int fns_init;
} tvg__hopt;
int tvg__homography_options_read(const tvg_homography_options *opt, tvg__hopt *out);
int tvg__homography_result_check(const tvg_homography_result *res);
void tvg__homography_result_write(tvg_homography_result *res, int iterations, double rms);

typedef struct tvg__copt {
    int max_iter;
    double f0;
    double tol;
} tvg__copt;
int tvg__correct_options_read(const tvg_correct_options *opt, tvg__copt *out);
int tvg__correct_result_check(const tvg_correct_result *res);
struct tvg__point_stats;
void tvg__correct_result_write(tvg_correct_result *res, const struct tvg__point_stats *stats);

typedef struct tvg__ropt {
    int max_trials;
    double threshold, confidence;
    uint64_t seed;
    int refine_method;
} tvg__ropt;
int tvg__robust_options_read(const tvg_robust_options *opt, tvg__ropt *out);
int tvg__robust_result_check(const tvg_robust_result *res);
void tvg__robust_result_write(tvg_robust_result *res, int trials, size_t n_inliers, double rms);

typedef struct tvg__fopt {
    int max_iter;
    double f0; /* 0: chosen from the data by the entry point (tvg__resolve_f0) */
    double tol;
} tvg__fopt;
int tvg__fundamental_options_read(const tvg_fundamental_options *opt, tvg__fopt *out);
int tvg__fundamental_result_check(const tvg_fundamental_result *res);
void tvg__fundamental_result_write(tvg_fundamental_result *res, int iterations, double rms,
                                   double cost);

#endif /* TVG_OPTIONS_H */
