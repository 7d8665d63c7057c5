/* SPDX-License-Identifier: MIT */
/* The optimal-correction iteration written literally from SPEC.md section 3 in the paper's
   convention: (x, Fp x') = 0 with Fp = D F^T D, the 9-vector xi of pixels, the 9x9 V0[xi] of the
   corrected eq. 38 and steps 1-5 (xi and V0 recomputed every pass). Slow on purpose: the library
   works in 3x3 form in the transposed convention, so agreement checks both. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static void xi_hat(const double h[4], const double t[4], double f0, double xi[9])
{
    const double x = h[0], y = h[1], xp = h[2], yp = h[3];
    const double tx = t[0], ty = t[1], txp = t[2], typ = t[3];
    xi[0] = x * xp + xp * tx + x * txp;
    xi[1] = x * yp + yp * tx + x * typ;
    xi[2] = f0 * (x + tx);
    xi[3] = y * xp + xp * ty + y * txp;
    xi[4] = y * yp + yp * ty + y * typ;
    xi[5] = f0 * (y + ty);
    xi[6] = f0 * (xp + txp);
    xi[7] = f0 * (yp + typ);
    xi[8] = f0 * f0;
}

/* V0[xi] at (x, y, x', y'): the upper-triangle nonzeros listed in SPEC.md section 3. */
static void v0_xi(const double h[4], double f0, double V[81])
{
    const double x = h[0], y = h[1], xp = h[2], yp = h[3];
    int i, j;
    memset(V, 0, 81 * sizeof *V);
#define SET(i, j, v) V[9 * ((i)-1) + (j)-1] = (v)
    SET(1, 1, x * x + xp * xp);
    SET(1, 2, xp * yp);
    SET(1, 3, f0 * xp);
    SET(1, 4, x * y);
    SET(1, 7, f0 * x);
    SET(2, 2, x * x + yp * yp);
    SET(2, 3, f0 * yp);
    SET(2, 5, x * y);
    SET(2, 8, f0 * x);
    SET(3, 3, f0 * f0);
    SET(4, 4, y * y + xp * xp);
    SET(4, 5, xp * yp);
    SET(4, 6, f0 * xp);
    SET(4, 7, f0 * y);
    SET(5, 5, y * y + yp * yp);
    SET(5, 6, f0 * yp);
    SET(5, 8, f0 * y);
    SET(6, 6, f0 * f0);
    SET(7, 7, f0 * f0);
    SET(8, 8, f0 * f0);
#undef SET
    for (i = 0; i < 9; i++)
        for (j = 0; j < i; j++)
            V[9 * i + j] = V[9 * j + i];
}

int ref_correct(const double F[9], double f0, const double p1[2], const double p2[2], int passes,
                double q1[2], double q2[2])
{
    const double d[3] = {f0, f0, 1};
    const double x[4] = {p1[0], p1[1], p2[0], p2[1]};
    double Fp[9], u[9], norm = 0, h[4], t[4] = {0, 0, 0, 0};
    int i, j, it;
    for (i = 0; i < 3; i++) /* Fp = D F^T D */
        for (j = 0; j < 3; j++)
            Fp[3 * i + j] = d[i] * F[3 * j + i] * d[j];
    for (i = 0; i < 9; i++)
        norm += Fp[i] * Fp[i];
    for (i = 0; i < 9; i++)
        u[i] = Fp[i] / sqrt(norm);
    memcpy(h, x, sizeof h);
    for (it = 1; it <= passes; it++) {
        double xi[9], V[81], num = 0, den = 0, c, nt[4];
        const double xn[3] = {h[0] / f0, h[1] / f0, 1}, xpn[3] = {h[2] / f0, h[3] / f0, 1};
        double step = 0;
        xi_hat(h, t, f0, xi);
        v0_xi(h, f0, V);
        for (i = 0; i < 9; i++) {
            double vu = 0;
            num += u[i] * xi[i];
            for (j = 0; j < 9; j++)
                vu += V[9 * i + j] * u[j];
            den += u[i] * vu;
        }
        c = num / den;
        for (i = 0; i < 2; i++) {
            nt[i] = f0 * c * (u[3 * i] * xpn[0] + u[3 * i + 1] * xpn[1] + u[3 * i + 2] * xpn[2]);
            nt[2 + i] = f0 * c * (u[i] * xn[0] + u[3 + i] * xn[1] + u[6 + i] * xn[2]);
        }
        for (i = 0; i < 4; i++) {
            step += (nt[i] - t[i]) * (nt[i] - t[i]);
            t[i] = nt[i];
            h[i] = x[i] - t[i];
        }
        if (passes > 1 && sqrt(step) < 1e-12)
            break;
    }
    q1[0] = h[0];
    q1[1] = h[1];
    q2[0] = h[2];
    q2[1] = h[3];
    return it;
}
