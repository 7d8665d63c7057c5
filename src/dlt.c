/* SPDX-License-Identifier: MIT */
/* Hartley's normalised DLT: each image's points translated to their centroid and scaled to mean
   distance sqrt(2); the smallest right singular vector of the stacked 2N x 9 system; the
   normalisation undone. */
#include <math.h>
#include <stdlib.h>

#include "dlt.h"
#include "linalg.h"
#include "tvg.h"

typedef struct similarity {
    double s, cx, cy; /* normalised = s * (p - c) */
} similarity;

static similarity hartley_normalisation(const double *p, size_t n)
{
    similarity t = {1, 0, 0};
    double d = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        t.cx += p[2 * i];
        t.cy += p[2 * i + 1];
    }
    t.cx /= (double)n;
    t.cy /= (double)n;
    for (i = 0; i < n; i++)
        d += hypot(p[2 * i] - t.cx, p[2 * i + 1] - t.cy);
    d /= (double)n;
    t.s = d > 0 ? sqrt(2.0) / d : 1;
    return t;
}

int tvg__dlt(const double *p1, const double *p2, size_t n, double H[9])
{
    const similarity t1 = hartley_normalisation(p1, n), t2 = hartley_normalisation(p2, n);
    const size_t m = 2 * n;
    double hn[9], K[9], ratio;
    double *A;
    void *raw;
    size_t a, j;
    int i, st;
    raw = calloc(m * 9 * sizeof *A + 64, 1);
    if (!raw)
        return TVG_ENOMEM;
    A = tvg__align64(raw);
    for (a = 0; a < n; a++) {
        const double z[3] = {t1.s * (p1[2 * a] - t1.cx), t1.s * (p1[2 * a + 1] - t1.cy), 1};
        const double u = t2.s * (p2[2 * a] - t2.cx), v = t2.s * (p2[2 * a + 1] - t2.cy);
        const size_t r1 = 2 * a, r2 = 2 * a + 1;
        for (j = 0; j < 3; j++) { /* rows xi1 and xi2 of eq. 8 (column-major A) */
            A[(3 + j) * m + r1] = -z[j];
            A[(6 + j) * m + r1] = v * z[j];
            A[j * m + r2] = z[j];
            A[(6 + j) * m + r2] = -u * z[j];
        }
    }
    st = tvg__svd_smallest_right9(A, m, hn, &ratio);
    free(raw);
    if (st != TVG_OK)
        return st;
    /* A second small singular value: h is not determined (the counterpart of the second
       near-zero eigenvalue of M, whose square root this is). */
    if (!(ratio > 1e-6))
        return TVG_EDEGENERATE;
    /* H = T2^-1 Hn T1 with T = [[s, 0, -s cx], [0, s, -s cy], [0, 0, 1]]. */
    for (i = 0; i < 3; i++) {
        K[3 * i + 0] = hn[3 * i + 0] * t1.s;
        K[3 * i + 1] = hn[3 * i + 1] * t1.s;
        K[3 * i + 2] = hn[3 * i + 2] - t1.s * (hn[3 * i + 0] * t1.cx + hn[3 * i + 1] * t1.cy);
    }
    for (i = 0; i < 3; i++) {
        H[i] = K[i] / t2.s + t2.cx * K[6 + i];
        H[3 + i] = K[3 + i] / t2.s + t2.cy * K[6 + i];
        H[6 + i] = K[6 + i];
    }
    return TVG_OK;
}
