/* SPDX-License-Identifier: MIT */
/* The rank-2 pseudo-inverse for one matrix: the fast path of src/sym3.h, else cyclic Jacobi. */
#include <math.h>
#include <string.h>

#include "tvg_internal.h"

/* Cyclic Jacobi: eigenvalues d, eigenvectors in the columns of e (row-major). */
static void jacobi3(const double V[9], double d[3], double e[9])
{
    double a[9];
    int sweep, p, q, k;
    memcpy(a, V, sizeof a);
    memset(e, 0, 9 * sizeof *e);
    e[0] = e[4] = e[8] = 1;
    for (sweep = 0; sweep < 30; sweep++) {
        const double off = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
        const double diag = a[0] * a[0] + a[4] * a[4] + a[8] * a[8];
        if (off <= 1e-36 * diag || off == 0)
            break;
        for (p = 0; p < 2; p++) {
            for (q = p + 1; q < 3; q++) {
                const double apq = a[3 * p + q];
                double theta, t, c, s;
                if (apq == 0)
                    continue;
                theta = (a[3 * q + q] - a[3 * p + p]) / (2 * apq);
                t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                c = 1 / sqrt(t * t + 1);
                s = t * c;
                for (k = 0; k < 3; k++) { /* columns p, q of A */
                    const double akp = a[3 * k + p], akq = a[3 * k + q];
                    a[3 * k + p] = c * akp - s * akq;
                    a[3 * k + q] = s * akp + c * akq;
                }
                for (k = 0; k < 3; k++) { /* rows p, q of A */
                    const double apk = a[3 * p + k], aqk = a[3 * q + k];
                    a[3 * p + k] = c * apk - s * aqk;
                    a[3 * q + k] = s * apk + c * aqk;
                }
                for (k = 0; k < 3; k++) {
                    const double ekp = e[3 * k + p], ekq = e[3 * k + q];
                    e[3 * k + p] = c * ekp - s * ekq;
                    e[3 * k + q] = s * ekp + c * ekq;
                }
            }
        }
    }
    d[0] = a[0];
    d[1] = a[4];
    d[2] = a[8];
}

static int pinv2_jacobi(const double v[6], double W[6])
{
    const double V[9] = {v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]};
    static const int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
    double d[3], e[9];
    int i, k, lo = 0;
    jacobi3(V, d, e);
    for (k = 1; k < 3; k++)
        if (d[k] < d[lo])
            lo = k;
    memset(W, 0, 6 * sizeof *W);
    for (k = 0; k < 3; k++) {
        if (k == lo)
            continue;
        if (!(d[k] > 1e-14 * (fabs(d[0]) + fabs(d[1]) + fabs(d[2])))) {
            memset(W, 0, 6 * sizeof *W);
            return -1;
        }
        for (i = 0; i < 6; i++)
            W[i] += e[3 * row[i] + k] * e[3 * col[i] + k] / d[k];
    }
    return 0;
}


int tvg__sym3_pinv2(const double v[6], double W[6])
{
    tvg__vec vv[6], ww[6];
    int i;
    for (i = 0; i < 6; i++)
        vv[i] = TVG__VDUP(v[i]);
    if (TVG__ANY(tvg__sym3_pinv2_fast(vv, ww)))
        return pinv2_jacobi(v, W);
    for (i = 0; i < 6; i++)
        W[i] = TVG__LANE(ww[i], 0);
    return 0;
}
