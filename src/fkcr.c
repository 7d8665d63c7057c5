/* SPDX-License-Identifier: MIT */
/* The KCR lower bound of F (Kanatani's statistical framework, one constraint, rank 2): the
   Fisher information of theta for iid noise of standard deviation sigma / f0 on the normalised
   coordinates is Mbar / (sigma / f0)^2 with Mbar = sum xi xi^T / (theta, V0[xi] theta) at the
   true data; theta is confined to the unit sphere and to det = 0, whose normals at theta are
   theta and the cofactor vector, so the bound is the rank-7 pseudo-inverse of Mbar restricted to
   the orthogonal complement of both. */
#include <math.h>

#include "fkcr.h"
#include "fmatrix.h"
#include "linalg.h"
#include "small.h"
#include "tvg.h"

/* The unit normal g of det = 0 orthogonal to theta; 0 when theta has rank < 2 (g vanishes). */
static int det_normal(const double t[9], double g[9])
{
    double d = 0;
    int i;
    tvg__cofactor3(t, g);
    for (i = 0; i < 9; i++)
        d += g[i] * t[i];
    for (i = 0; i < 9; i++)
        g[i] -= d * t[i];
    return tvg__unit_norm(g, 9) > 0;
}

int tvg__fundamental_kcr(const double *p1, const double *p2, size_t n, const double theta[9],
                         double f0, double *rms, double *cov)
{
    double Mb[81], Q[81], QM[81], A[81], w[9], Z[81], g[9], tr = 0;
    int i, j, st;
    if (!det_normal(theta, g))
        return TVG_EDEGENERATE;
    tvg__fundamental_weighted_m(p1, p2, n, f0, theta, Mb);
    for (i = 0; i < 81; i++)
        Mb[i] *= (double)n;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            Q[9 * i + j] = (i == j ? 1.0 : 0.0) - theta[i] * theta[j] - g[i] * g[j];
    tvg__matmul(Q, Mb, 9, 9, 9, QM);
    tvg__matmul(QM, Q, 9, 9, 9, A);
    for (i = 0; i < 9; i++) /* exactly symmetric for dsyevr's upper triangle */
        for (j = 0; j < i; j++)
            A[9 * i + j] = A[9 * j + i];
    st = tvg__sym9_eig(A, w, Z);
    if (st != TVG_OK)
        return st;
    if (!(w[8] > 0) || !(w[2] > TVG__F_DETERMINED * w[8]))
        return TVG_EDEGENERATE;
    for (i = 2; i < 9; i++)
        tr += 1.0 / w[i];
    *rms = sqrt(tr) / f0;
    if (cov) {
        tvg__sym9_pinv(w, Z, 2, cov);
        for (i = 0; i < 81; i++)
            cov[i] /= f0 * f0;
    }
    return TVG_OK;
}
