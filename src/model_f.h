/* SPDX-License-Identifier: MIT */
/* The fundamental matrix as a model of the sample consensus (src/model_f.c). */
#ifndef TVG_MODEL_F_H
#define TVG_MODEL_F_H

#include <stddef.h>
#include <stdint.h>

#include "consensus.h"
#include "degensac.h"
#include "options.h"

/* The model's own state in a call, written through the const context: the dominant-plane
   analysis (run once, at the first refit, on the consensus of the best model; its verdict is
   TVG__DG_PENDING until then), and the last refitted model with the inliers it is refitted on. */
typedef struct tvg__model_f_state {
    tvg__degensac dg;
    double last[9];        /* normalised */
    double last_pixels[9]; /* the same, as returned */
    int refits;            /* ML fits so far */
    double damping;        /* Levenberg-Marquardt's damping where the last ML fit ended */
    unsigned char *mask;   /* n flags: the matches of this refit */
    unsigned char *prev;   /* n flags: those of the last ML fit */
    size_t *pick;          /* n indices: scratch of the quick fit */
} tvg__model_f_state;

/* A tvg status: TVG_OK or TVG_ENOMEM. tvg__model_f_state_free accepts what init left. */
int tvg__model_f_state_init(tvg__model_f_state *s, size_t n);
void tvg__model_f_state_free(tvg__model_f_state *s);

/* model_ctx of tvg__model_fundamental. */
typedef struct tvg__model_f_ctx {
    tvg__fopt fopt; /* f0 resolved */
    uint64_t seed;
    tvg__model_f_state *state;
} tvg__model_f_ctx;

extern const tvg__model tvg__model_fundamental;

#endif /* TVG_MODEL_F_H */
