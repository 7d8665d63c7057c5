/* SPDX-License-Identifier: MIT */
/* Correction of correspondences to the epipolar constraint (src/correction.c), shared by
   tvg_correct_matches and tvg_triangulate_optimal. A call is split in two so that its two kinds
   of failure stay apart: tvg__correction_init validates F and prepares everything and returns the
   call's status (nothing written); tvg__correction_run then processes every point and cannot fail
   as a whole, reporting the points' statuses in tvg__point_stats. */
#ifndef TVG_CORRECTION_H
#define TVG_CORRECTION_H

#include <stddef.h>
#include <stdint.h>

#include "epipolar.h"
#include "options.h"

typedef struct tvg__correction {
    tvg__epipolar ep;
    tvg__copt o;
    const double *p1, *p2; /* pixels */
    size_t n;
    int method;
    int avx2; /* 1: the 4-lane AVX2 kernel (set by init where available; tests may clear it) */
} tvg__correction;

typedef struct tvg__point_stats {
    int first;         /* TVG_OK, or the status of the first point that failed */
    uint64_t n_failed; /* points whose status is not TVG_OK */
    uint64_t n_exact;  /* OPTIMAL points finished by the sextic */
    int max_passes;    /* the most correction passes over the points */
} tvg__point_stats;

/* 1 for a tvg_correct_method. */
int tvg__correct_method_ok(int method);
/* TVG_EINVAL unless the outputs (any may be NULL) avoid the inputs p1, p2 of n points and each
   other; q1, q2 may be p1, p2 exactly (in place). */
int tvg__correction_check_buffers(const double *p1, const double *p2, size_t n, const double *q1,
                                  const double *q2, const double *sq_err, const int *point_status);
/* Validates F and prepares the call for points the entry point has checked (tvg__check_points)
   and an f0 it has resolved (> 0): TVG_OK, or TVG_EINVAL (F) or TVG_ELAPACK; nothing is written
   but c. */
int tvg__correction_init(tvg__correction *c, const double F[9], const double *p1, const double *p2,
                         size_t n, int method, const tvg__copt *o);
/* 1 when this build has the AVX2 kernel and the processor runs it. */
int tvg__correction_simd_avx2(void);
/* Corrects every point: q1, q2 (2n doubles each, pixels; q = p for a point that failed), sq_err
   and point_status (n each, may be NULL). */
void tvg__correction_run(const tvg__correction *c, double *q1, double *q2, double *sq_err,
                         int *point_status, tvg__point_stats *stats);

#endif /* TVG_CORRECTION_H */
