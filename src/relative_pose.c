/* SPDX-License-Identifier: MIT */
/* Entry point of the relative pose: validation, the essential matrix and its candidates
   (src/pose.c), the optimal correction of the pairs to the essential matrix's F
   (src/correction.c), and the cheirality count on the corrected pairs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "correction.h"
#include "options.h"
#include "pose.h"
#include "scale.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

/* F of the essential matrix U diag(1, 1, 0) V^T: K2^-T E K1^-1. */
static void essential_f(const double U[9], const double V[9], const double K1i[9],
                        const double K2i[9], double F[9])
{
    double E[9], K2it[9], tmp[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            E[3 * i + j] = U[3 * i] * V[3 * j] + U[3 * i + 1] * V[3 * j + 1];
            K2it[3 * i + j] = K2i[3 * j + i];
        }
    tvg__matmul(K2it, E, 3, 3, 3, tmp);
    tvg__matmul(tmp, K1i, 3, 3, 3, F);
    tvg__unit_norm(F, 9);
}

/* Rays K^-1 (x, y, 1) of n pixel points. */
static void rays(const double Ki[9], const double *q, size_t n, double *r)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const double x = q[2 * i], y = q[2 * i + 1];
        r[3 * i] = Ki[0] * x + Ki[1] * y + Ki[2];
        r[3 * i + 1] = Ki[3] * x + Ki[4] * y + Ki[5];
        r[3 * i + 2] = Ki[6] * x + Ki[7] * y + Ki[8];
    }
}

/* The candidate with the most corrected pairs in front of both cameras; its count, 0 if none. */
static size_t choose(const double U[9], const double V[9], const double *a, const double *b,
                     size_t n, double R[9], double t[3])
{
    size_t best = 0;
    int k;
    for (k = 0; k < 4; k++) {
        double Rk[9], tk[3];
        size_t count;
        tvg__pose_candidate(U, V, k, Rk, tk);
        count = tvg__pose_in_front(Rk, tk, a, b, n);
        if (count > best) {
            best = count;
            memcpy(R, Rk, sizeof Rk);
            memcpy(t, tk, sizeof tk);
        }
    }
    return best;
}

static int inputs_ok(const double F[9], const double K1[9], const double K2[9], double K1i[9],
                     double K2i[9])
{
    double Fc[9];
    memcpy(Fc, F, sizeof Fc);
    return tvg__all_finite(F, 9) && tvg__scale_by_max(Fc, 9) > 0 && tvg__all_finite(K1, 9) &&
           tvg__all_finite(K2, 9) && tvg__inv3(K1, K1i) && tvg__inv3(K2, K2i) &&
           tvg__all_finite(K1i, 9) && tvg__all_finite(K2i, 9);
}

/* Corrects the pairs to Fe and counts the candidates' pairs in front. */
static int pose_from(const double U[9], const double V[9], const double Fe[9], const double K1i[9],
                     const double K2i[9], const double *p1, const double *p2, size_t n, double R[9],
                     double t[3], size_t *count)
{
    tvg__copt o;
    tvg__correction c;
    tvg__point_stats stats;
    double *q = malloc(10 * n * sizeof *q);
    int st;
    if (!q)
        return TVG_ENOMEM;
    st = tvg__correct_options_read(NULL, &o);
    if (st == TVG_OK) {
        o.f0 = tvg__resolve_f0(o.f0, p1, p2, n);
        st = tvg__correction_init(&c, Fe, p1, p2, n, TVG_CORRECT_OPTIMAL, &o);
    }
    if (st == TVG_OK) {
        tvg__correction_run(&c, q, q + 2 * n, NULL, NULL, &stats);
        rays(K1i, q, n, q + 4 * n);
        rays(K2i, q + 2 * n, n, q + 7 * n);
        *count = choose(U, V, q + 4 * n, q + 7 * n, n, R, t);
    }
    free(q);
    return st;
}

int tvg_relative_pose(const double F[9], const double K1[9], const double K2[9], const double *p1,
                      const double *p2, size_t n, double E[9], double R[9], double t[3],
                      size_t *n_front)
{
    double K1i[9], K2i[9], U[9], V[9], Fe[9], Rb[9] = {0}, tb[3] = {0};
    size_t count = 0;
    int st, i, j;
    if (!F || !K1 || !K2 || !E || !R || !t)
        return TVG_EINVAL;
    st = tvg__check_points(p1, p2, n, 1, 1.0);
    if (st != TVG_OK)
        return st;
    if (!inputs_ok(F, K1, K2, K1i, K2i))
        return TVG_EINVAL;
    st = tvg__essential(F, K1, K2, U, V);
    if (st != TVG_OK)
        return st;
    essential_f(U, V, K1i, K2i, Fe);
    st = pose_from(U, V, Fe, K1i, K2i, p1, p2, n, Rb, tb, &count);
    if (st != TVG_OK)
        return st;
    if (count == 0)
        return TVG_EDEGENERATE;
    /* E = [t]x R, of Frobenius norm sqrt(2) for the unit t: divided by it */
    for (j = 0; j < 3; j++) {
        E[j] = (tb[1] * Rb[6 + j] - tb[2] * Rb[3 + j]) / sqrt(2.0);
        E[3 + j] = (tb[2] * Rb[j] - tb[0] * Rb[6 + j]) / sqrt(2.0);
        E[6 + j] = (tb[0] * Rb[3 + j] - tb[1] * Rb[j]) / sqrt(2.0);
    }
    for (i = 0; i < 9; i++)
        R[i] = Rb[i];
    for (i = 0; i < 3; i++)
        t[i] = tb[i];
    if (n_front)
        *n_front = count;
    return TVG_OK;
}
