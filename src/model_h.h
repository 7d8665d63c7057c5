/* SPDX-License-Identifier: MIT */
/* The homography as a model of the sample consensus (src/model_h.c). */
#ifndef TVG_MODEL_H_H
#define TVG_MODEL_H_H

#include "consensus.h"
#include "options.h"

/* model_ctx of tvg__model_homography: how the final inliers are refitted. */
typedef struct tvg__model_h_ctx {
    tvg__hopt hopt;
    int refine_method;
} tvg__model_h_ctx;

extern const tvg__model tvg__model_homography;

#endif /* TVG_MODEL_H_H */
