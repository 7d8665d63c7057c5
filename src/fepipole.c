/* SPDX-License-Identifier: MIT */
/* The global search of ML over the epipole. Every rank-2 F has a left null vector e (the epipole
   of image 2), and for fixed e the F with F^T e = 0 are F = [b1 b2] C (b1, b2 a basis of e's
   orthogonal complement, C 2x3): a linear six-parameter family, on which the Sampson cost J is a
   well-behaved single-constraint problem. Its minimum J*(e) is the profile of J over the
   epipole; the global minimum of J is the lowest valley of J*. In near-planar scenes J* is
   rugged: a pair whose second point lies at e has its epipolar line through e, so J* dips by
   that pair's share of J at every x2, and by the same argument on F^T the profile over the
   epipole of image 1 at every x1 (measured, shallow scene of SPEC section 8: the lowest minimum
   had its epipoles within 25 px of one pair's points in 12 of 14 cases where the algebraic
   starts missed it; random points are 35 px from the nearest). The profile is evaluated on a
   spiral of the half sphere concentrated around the points' centroid and at every pair's point
   in either image, at each e by the least-algebraic-error C and one FNS step (Chojnacki, Brooks,
   van den Hengel and Gawley, "On the fitting of surfaces to data with covariances", PAMI 2000)
   in the six dimensions; the lowest grid valleys, apart, and the lowest dips start
   Levenberg-Marquardt in all seven (src/fml.c), which descends into the minimum of J nearby. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fepipole.h"
#include "fmatrix.h"
#include "fmoments.h"
#include "small.h"
#include "tvg.h"

/* Grid points more than this angle apart (radians) count as different valleys. */
#define EPIPOLE_APART 0.05
/* Inverse-iteration steps for the algebraic C and for the FNS step (whose wanted eigenvalue is
   near 0 and the next of order 1, so that each step gains orders of magnitude). */
#define ALGEBRAIC_STEPS 4
#define FNS_STEPS 2
/* The profile uses at most this many pairs (evenly spaced in the input order), LM all of them;
   dips are looked for at the DIP_PAIRS pairs of largest Sampson distance from t0 (a dip is as
   deep as its pair's share of J). */
#ifndef PROFILE_PAIRS
#  define PROFILE_PAIRS 1024
#endif
#define DIP_PAIRS 128
#define GOLDEN_ANGLE 2.399963229728653

/* The problem, and the same problem with the images swapped (J(F; x1, x2) = J(F^T; x2, x1)),
   searching whose image-2 epipole is searching the image-1 epipole. u1 and u2 point at the first
   pair's point in image 1 and in image 2 of the normalised pairs (x1, y1, x2, y2), a pair's
   points 4 doubles apart; the swapped view reads the same pairs with u1 at x2 and u2 at x1 (no
   swapped copy) and has M and t0 transposed. */
typedef struct view {
    const double *u1, *u2;
    double M[81], t0[9];
} view;

/* A basis b1, b2 (b[0..2], b[3..5]) of the orthogonal complement of the unit e: the F with
   F^T e = 0 are F = [b1 b2] C, C 2x3. */
static void epipole_basis(const double e[3], double b[6])
{
    double a[3] = {0, 0, 0};
    a[fabs(e[0]) < fabs(e[1]) ? (fabs(e[0]) < fabs(e[2]) ? 0 : 2)
                              : (fabs(e[1]) < fabs(e[2]) ? 1 : 2)] = 1;
    b[0] = e[1] * a[2] - e[2] * a[1]; /* b1 = e x a, b2 = e x b1 */
    b[1] = e[2] * a[0] - e[0] * a[2];
    b[2] = e[0] * a[1] - e[1] * a[0];
    tvg__unit_norm(b, 3);
    b[3] = e[1] * b[2] - e[2] * b[1];
    b[4] = e[2] * b[0] - e[0] * b[2];
    b[5] = e[0] * b[1] - e[1] * b[0];
    tvg__unit_norm(b + 3, 3);
}

/* The LU factors of the 6x6 A with partial pivoting (row exchanges in piv), in place; a zero
   pivot is replaced by a tiny one (inverse iteration wants the nearly singular direction). */
static void lu6(double a[36], int piv[6])
{
    double big = 0;
    int i, j, k;
    for (i = 0; i < 36; i++)
        big = fmax(big, fabs(a[i]));
    for (k = 0; k < 6; k++) {
        const double tiny = 1e-300 + 1e-18 * big;
        int p = k;
        for (i = k + 1; i < 6; i++)
            if (fabs(a[6 * i + k]) > fabs(a[6 * p + k]))
                p = i;
        piv[k] = p;
        if (p != k)
            for (j = 0; j < 6; j++) {
                const double t = a[6 * k + j];
                a[6 * k + j] = a[6 * p + j];
                a[6 * p + j] = t;
            }
        if (fabs(a[7 * k]) < tiny)
            a[7 * k] = a[7 * k] < 0 ? -tiny : tiny;
        for (i = k + 1; i < 6; i++) {
            const double f = a[6 * i + k] /= a[7 * k];
            for (j = k + 1; j < 6; j++)
                a[6 * i + j] -= f * a[6 * k + j];
        }
    }
}

/* x = A^-1 y from lu6's factors. */
static void lu6_solve(const double a[36], const int piv[6], const double y[6], double x[6])
{
    int i, j;
    memcpy(x, y, 6 * sizeof *x);
    for (i = 0; i < 6; i++) {
        double s;
        if (piv[i] != i) {
            s = x[i];
            x[i] = x[piv[i]];
            x[piv[i]] = s;
        }
        s = x[i];
        for (j = 0; j < i; j++)
            s -= a[6 * i + j] * x[j];
        x[i] = s;
    }
    for (i = 5; i >= 0; i--) {
        double s = x[i];
        for (j = i + 1; j < 6; j++)
            s -= a[6 * i + j] * x[j];
        x[i] = s / a[7 * i];
    }
}

/* steps of inverse iteration on A from c (unit, in place): the eigenvector of A's eigenvalue
   nearest 0, signed along the start. */
static void inverse_iterate(const double A[36], int steps, double c[6])
{
    double a[36], x[6], d;
    int s, k, piv[6];
    memcpy(a, A, sizeof a);
    lu6(a, piv);
    for (s = 0; s < steps; s++) {
        lu6_solve(a, piv, c, x);
        if (tvg__unit_norm(x, 6) == 0)
            return;
        d = 0;
        for (k = 0; k < 6; k++)
            d += x[k] * c[k];
        for (k = 0; k < 6; k++)
            c[k] = d < 0 ? -x[k] : x[k];
    }
}

/* M6[(k, j), (l, m)] = sum_{i, q} b_k[i] b_l[q] M[(i, j), (q, m)]: M in the six dimensions. */
static void project_moments(const double M[81], const double b[6], double M6[36])
{
    double T[2][27]; /* T[k][(j, q, m)] = sum_i b_k[i] M[(i, j), (q, m)] */
    int i, j, k, l, m, q;
    for (k = 0; k < 2; k++)
        for (j = 0; j < 3; j++)
            for (q = 0; q < 9; q++)
                T[k][9 * j + q] = b[3 * k] * M[9 * j + q] + b[3 * k + 1] * M[9 * (3 + j) + q] +
                                  b[3 * k + 2] * M[9 * (6 + j) + q];
    for (k = 0; k < 2; k++)
        for (j = 0; j < 3; j++)
            for (l = 0; l < 2; l++)
                for (m = 0; m < 3; m++) {
                    double v = 0;
                    for (i = 0; i < 3; i++)
                        v += b[3 * l + i] * T[k][9 * j + 3 * i + m];
                    M6[6 * (3 * k + j) + 3 * l + m] = v;
                }
}

/* J of F = [b1 b2] C over the pairs of w and, for X, the FNS matrix
   X = sum xi6 xi6^T / g - sum (e / g)^2 V0_6 of the six-dimensional problem: xi6 = v (x) u1 with
   v = (b1.u2, b2.u2), e = v^T C u1, g = |P B C u1|^2 + |P C^T v|^2, and
   V0_6 = (v v^T) (x) P + (B^T P B) (x) (u1 u1^T) (V0 in the basis). */
static double pass(const view *w, size_t n, size_t stride, const double b[6], const double c[6],
                   double *X)
{
    double S[3][6], A2[3] = {0, 0, 0}, A1[6] = {0, 0, 0, 0, 0, 0}, J = 0;
    size_t a;
    int k, l, j, m;
    memset(S, 0, sizeof S);
    for (a = 0; a < n; a += stride) {
        const double x1 = w->u1[4 * a], y1 = w->u1[4 * a + 1];
        const double x2 = w->u2[4 * a], y2 = w->u2[4 * a + 1];
        const double v0 = b[0] * x2 + b[1] * y2 + b[2], v1 = b[3] * x2 + b[4] * y2 + b[5];
        const double w0 = c[0] * x1 + c[1] * y1 + c[2], w1 = c[3] * x1 + c[4] * y1 + c[5];
        const double f0 = b[0] * w0 + b[3] * w1, f1 = b[1] * w0 + b[4] * w1;
        const double h0 = c[0] * v0 + c[3] * v1, h1 = c[1] * v0 + c[4] * v1;
        const double e = v0 * w0 + v1 * w1, g = f0 * f0 + f1 * f1 + h0 * h0 + h1 * h1;
        double ig, kk, k2, vv[3], mono[6];
        if (!(g > 0))
            continue;
        ig = 1.0 / g;
        kk = e * ig;
        J += e * kk;
        if (!X)
            continue;
        k2 = kk * kk;
        mono[0] = 1, mono[1] = x1, mono[2] = y1, mono[3] = x1 * x1, mono[4] = x1 * y1;
        mono[5] = y1 * y1;
        vv[0] = v0 * v0, vv[1] = v0 * v1, vv[2] = v1 * v1;
        for (k = 0; k < 3; k++) {
            const double wv = ig * vv[k];
            A2[k] += k2 * vv[k];
            for (j = 0; j < 6; j++)
                S[k][j] += wv * mono[j];
        }
        for (j = 0; j < 6; j++)
            A1[j] += k2 * mono[j];
    }
    if (!X)
        return J;
    for (k = 0; k < 2; k++)
        for (l = 0; l < 2; l++) {
            const double bpb = b[3 * k] * b[3 * l] + b[3 * k + 1] * b[3 * l + 1];
            for (j = 0; j < 3; j++)
                for (m = 0; m < 3; m++) {
                    const int mo = tvg__fmono2_of[3 * j + m]; /* u1's monomial of u1_j u1_m */
                    X[6 * (3 * k + j) + 3 * l + m] = S[k + l][mo] - bpb * A1[mo] -
                                                     (j == m && j < 2 ? A2[k + l] : 0.0);
                }
        }
    return J;
}

/* J*(e), approximately: the least-algebraic-error C (inverse iteration on M6 from t0's
   projection), then one FNS step; the lower J of the two, its C in c and the basis in b. */
static double profile(const view *w, size_t n, size_t stride, const double e[3], double b[6],
                      double c[6])
{
    double M6[36], X[36], c1[6], J0, J1;
    int i, j, k;
    epipole_basis(e, b);
    project_moments(w->M, b, M6);
    for (k = 0; k < 2; k++)
        for (j = 0; j < 3; j++)
            c[3 * k + j] = b[3 * k] * w->t0[j] + b[3 * k + 1] * w->t0[3 + j] +
                           b[3 * k + 2] * w->t0[6 + j];
    if (tvg__unit_norm(c, 6) < 1e-3)
        for (i = 0; i < 6; i++)
            c[i] = i == 0 || i == 4 ? sqrt(0.5) : 0.0;
    inverse_iterate(M6, ALGEBRAIC_STEPS, c);
    J0 = pass(w, n, stride, b, c, X);
    memcpy(c1, c, sizeof c1);
    inverse_iterate(X, FNS_STEPS, c1);
    J1 = pass(w, n, stride, b, c1, NULL);
    if (J1 < J0) {
        memcpy(c, c1, sizeof c1);
        return J1;
    }
    return J0;
}

/* theta = vec([b1 b2] C), unit. */
static void theta_of(const double b[6], const double c[6], double t[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] = b[i] * c[j] + b[3 + i] * c[3 + j];
    tvg__unit_norm(t, 9);
}

/* Grid point k of G: a Fibonacci spiral of the half sphere around the pole ax[2] (ax[0], ax[1]
   complete the frame), with z = cos(angle to the pole) = sqrt((k + 1/2) / G): twice the density
   of the uniform spiral at the pole, where the epipoles of near-planar pairs are looked for. */
static void grid_point(const double ax[9], int k, int G, double e[3])
{
    const double z = sqrt(((double)k + 0.5) / G), r = sqrt(1 - z * z);
    const double l0 = r * cos(GOLDEN_ANGLE * k), l1 = r * sin(GOLDEN_ANGLE * k);
    int i;
    for (i = 0; i < 3; i++)
        e[i] = l0 * ax[i] + l1 * ax[3 + i] + z * ax[6 + i];
}

/* The index of the lowest J[k], from <= k < to, not taken and more than acos(apart) from every
   taken one (E: the epipoles; apart > 1 for no distance test); -1 when none is left. */
static int lowest_apart(const double *J, const double *E, int from, int to, const int *taken,
                        int ntaken, double apart)
{
    int k, r, best = -1;
    for (k = from; k < to; k++) {
        int far = 1;
        for (r = 0; r < ntaken && far; r++) {
            const double *u = E + 3 * k, *v = E + 3 * taken[r];
            far = taken[r] != k && fabs(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) < apart;
        }
        if (far && (best < 0 || J[k] < J[best]))
            best = k;
    }
    return best;
}

static void transpose3(const double a[9], double b[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            b[3 * j + i] = a[3 * i + j];
}

static void make_views(const double *q, const double M[81], const double t0[9], view v[2])
{
    int i, j;
    v[0].u1 = v[1].u2 = q;
    v[0].u2 = v[1].u1 = q + 2;
    memcpy(v[0].M, M, sizeof v[0].M);
    memcpy(v[0].t0, t0, sizeof v[0].t0);
    for (i = 0; i < 9; i++) /* xi = u2 (x) u1 at 3 i + j becomes u1 (x) u2 at 3 j + i */
        for (j = 0; j < 9; j++)
            v[1].M[9 * (3 * (i % 3) + i / 3) + 3 * (j % 3) + j / 3] = M[9 * i + j];
    transpose3(t0, v[1].t0);
}

/* The np pairs of largest Sampson distance from t0 in pick (all n when n <= np), by insertion
   into a list ordered by decreasing distance (r: np doubles of scratch). */
static void dip_pairs(const double *q, size_t n, const double t0[9], int np, int *pick, double *r)
{
    size_t a;
    int got = 0, k;
    for (a = 0; a < n; a++) {
        const double d = (size_t)np >= n ? 0
                                         : tvg__fundamental_sampson2(t0, q + 4 * a, q + 4 * a + 2);
        if (got == np && d <= r[np - 1])
            continue;
        k = got < np ? got++ : np - 1;
        for (; k > 0 && r[k - 1] < d; k--) {
            r[k] = r[k - 1];
            pick[k] = pick[k - 1];
        }
        r[k] = d;
        pick[k] = (int)a;
    }
}

int tvg__epipole_starts(const double *q, size_t n, const double M[81], const double t0[9],
                        double *starts)
{
    enum { count = TVG__EPIPOLE_STARTS };
    enum { G = TVG__EPIPOLE_GRID };
    const size_t stride = n > PROFILE_PAIRS ? (n + PROFILE_PAIRS - 1) / PROFILE_PAIRS : 1;
    const int np = n > DIP_PAIRS ? DIP_PAIRS : (int)n, total = G + 2 * np;
    double ax[9], *J, *E, *BC, mx = 0, my = 0, t[9];
    view v[2];
    int k, s, chosen[TVG__EPIPOLE_STARTS], *pick;
    size_t a;
    J = malloc(16 * (size_t)total * sizeof *J);
    pick = malloc((size_t)np * sizeof *pick);
    if (!J || !pick) {
        free(J);
        free(pick);
        return TVG_ENOMEM;
    }
    E = J + total;
    BC = E + 3 * (size_t)total; /* b and c of each profile, 12 doubles */
    make_views(q, M, t0, v);
    dip_pairs(q, n, t0, np, pick, E); /* E as scratch until the grid is made */
    for (a = 0; a < n; a++) {
        mx += q[4 * a + 2];
        my += q[4 * a + 3];
    }
    ax[6] = mx / (double)n, ax[7] = my / (double)n, ax[8] = 1;
    tvg__unit_norm(ax + 6, 3);
    epipole_basis(ax + 6, ax);
    for (k = 0; k < G; k++)
        grid_point(ax, k, G, E + 3 * k);
    for (k = 0; k < 2 * np; k++) { /* the dips: e at a pair's point in image 2, then image 1 */
        const double *u = v[k >= np].u2 + 4 * (size_t)pick[k % np];
        double *e = E + 3 * (G + k);
        e[0] = u[0], e[1] = u[1], e[2] = 1;
        tvg__unit_norm(e, 3);
    }
    for (k = 0; k < total; k++) {
        const view *w = v + (k >= G + np);
        J[k] = profile(w, n, stride, E + 3 * k, BC + 12 * k, BC + 12 * k + 6);
    }
    for (s = 0; s < count; s++) { /* the grid's valleys apart, then the lowest dips */
        const view *w;
        k = s < count - TVG__EPIPOLE_DIPS ? lowest_apart(J, E, 0, G, chosen, s, cos(EPIPOLE_APART))
                                          : lowest_apart(J, E, G, total, chosen, s, 2.0);
        chosen[s] = k < 0 ? s : k;
        k = chosen[s];
        w = v + (k >= G + np);
        theta_of(BC + 12 * k, BC + 12 * k + 6, t);
        if (w == v)
            memcpy(starts + 9 * s, t, sizeof t);
        else
            transpose3(t, starts + 9 * s);
    }
    free(J);
    free(pick);
    return TVG_OK;
}
