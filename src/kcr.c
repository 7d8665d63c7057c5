/* SPDX-License-Identifier: MIT */
/* The KCR lower bound: the covariance of any unbiased estimator of h is at least
   (1/N) (Mbar)^-_8 with Mbar the FNS moment matrix of the true data (its smallest eigenvalue,
   zero at the truth, dropped). */
#include <math.h>

#include "fns.h"
#include "hyperls.h"
#include "kcr.h"
#include "linalg.h"
#include "small.h"
#include "tvg.h"

int tvg__homography_kcr(const double *p1, const double *p2, size_t n, const double hn[9], double f0,
                        double *rms, double *cov)
{
    double M[81], w[9], Z[81], tr = 0;
    int i, k, st;
    tvg__fns_accumulate(p1, p2, n, f0, hn, 0, M, NULL, NULL);
    for (i = 0; i < 81; i++)
        M[i] /= (double)n;
    st = tvg__sym9_eig(M, w, Z);
    if (st != TVG_OK)
        return st;
    if (!(w[8] > 0) || !(w[1] > TVG__H_DETERMINED * w[8]))
        return TVG_EDEGENERATE;
    for (k = 1; k < 9; k++)
        tr += 1.0 / w[k];
    *rms = sqrt(tr / (double)n) / f0;
    if (cov) {
        const double s = 1.0 / ((double)n * f0 * f0);
        tvg__sym9_pinv(w, Z, 1, cov);
        for (i = 0; i < 81; i++)
            cov[i] *= s;
    }
    return TVG_OK;
}
