/* SPDX-License-Identifier: MIT */
/* Multi-constraint FNS (Niitsuma, Rangarajan and Kanatani, ref. 14; SPEC.md section 1) in 3x3
   form.
   With z = (x, y, 1), w = (x', y', 1) (normalised) and A = [w]x, the constraint vectors are
   xi_k = a_k (x) z (a_k the rows of A) and V0^(kl) = a_k a_l^T (x) P + [e_k]x P [e_l]x^T (x) z z^T,
   P = diag(1, 1, 0). So per point
     V_a = [(h, V0^(kl) h)] = sum_m (w x H e_m)(w x H e_m)^T + [Hz]x^T P [Hz]x,
     M_a = (A^T W A) (x) z z^T,   L_a = (A^T v)(A^T v)^T (x) P + [v]x P [v]x^T (x) z z^T,
   with W the rank-2 pseudo-inverse of V_a, residuals e = (xi_k, h) = w x Hz and v = W e. Only 3x3
   products are formed per point and the Kronecker factors are expanded once at the end. */
#include <math.h>
#include <string.h>

#include "fns.h"
#include "linalg.h"
#include "simd.h"
#include "small.h"
#include "sym3.h"
#include "tvg.h"

/* Index of the pair (i, j), i <= j, of a symmetric 3x3 matrix. */
static const int PAIR[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* Adds s [y]x^T P [y]x (packed symmetric): the Gram matrix of the first two rows of [y]x. */
static inline void add_cross_gram(const tvg__vec y[3], double s, tvg__vec V[6])
{
    V[0] += s * y[2] * y[2];
    V[2] -= s * y[0] * y[2];
    V[3] += s * y[2] * y[2];
    V[4] -= s * y[1] * y[2];
    V[5] += s * (y[0] * y[0] + y[1] * y[1]);
}

static inline void add_outer_sym(const tvg__vec g[3], tvg__vec V[6])
{
    V[0] += g[0] * g[0];
    V[1] += g[0] * g[1];
    V[2] += g[0] * g[2];
    V[3] += g[1] * g[1];
    V[4] += g[1] * g[2];
    V[5] += g[2] * g[2];
}

/* S = [w]x^T W [w]x for w = (u, v, 1) and the packed symmetric W, written out: S_ij = c_i^T W c_j
   with c_0 = (0, 1, -v), c_1 = (-1, 0, u), c_2 = (v, -u, 0). */
static inline void skew_congruence(const tvg__vec W[6], tvg__vec u, tvg__vec v, tvg__vec S[6])
{
    const tvg__vec uv = u * v;
    S[0] = W[3] - 2 * v * W[4] + v * v * W[5];
    S[1] = -W[1] + u * W[4] + v * W[2] - uv * W[5];
    S[2] = v * W[1] - u * W[3] - v * v * W[2] + uv * W[4];
    S[3] = W[0] - 2 * u * W[2] + u * u * W[5];
    S[4] = -v * W[0] + u * W[1] + uv * W[2] - u * u * W[4];
    S[5] = v * v * W[0] - 2 * uv * W[1] + u * u * W[3];
}

/* Redo the lanes the fast pseudo-inverse flagged, one matrix at a time. */
static void pinv2_fix_lanes(const tvg__vec V[6], tvg__vec W[6], tvg__mask bad)
{
    int lane, i;
    for (lane = 0; lane < TVG__LANES; lane++) {
        double v1[6], w1[6];
        if (!TVG__LANE(bad, lane))
            continue;
        for (i = 0; i < 6; i++)
            v1[i] = TVG__LANE(V[i], lane);
        tvg__sym3_pinv2(v1, w1); /* rank < 2 only for a degenerate H: the point weighs 0 */
        for (i = 0; i < 6; i++)
            TVG__LANE(W[i], lane) = w1[i];
    }
}

/* Lane pairs per step of the accumulation loop (one pair per step took 30 % longer, 2-4 about
   the same; measured with the thread's CPU time). */
#define PAIRS_PER_STEP 4

/* One lane pair of points in normalised coordinates, weight wt (0 for a lane past the last point),
   with Hz, the residual e = w x Hz and V_a (packed symmetric), then its pseudo-inverse W. */
typedef struct lane_pair {
    tvg__vec x, y, u, v, wt, hz[3], e[3], V[6], W[6];
} lane_pair;

/* Points a and b (b == a: the second lane repeats a with weight 0) and their V_a. */
TVG__INLINE void pair_covariance(const double *p1, const double *p2, size_t a, size_t b, double s,
                                 const double hn[9], lane_pair *q)
{
    tvg__vec x, y, u, v, g0[3], g1[3];
    int i;
    q->x = x = tvg__vset(p1[2 * a], p1[2 * b]) * s;
    q->y = y = tvg__vset(p1[2 * a + 1], p1[2 * b + 1]) * s;
    q->u = u = tvg__vset(p2[2 * a], p2[2 * b]) * s;
    q->v = v = tvg__vset(p2[2 * a + 1], p2[2 * b + 1]) * s;
    q->wt = tvg__vset(1.0, b == a ? 0.0 : 1.0);
    q->hz[0] = hn[0] * x + hn[1] * y + hn[2];
    q->hz[1] = hn[3] * x + hn[4] * y + hn[5];
    q->hz[2] = hn[6] * x + hn[7] * y + hn[8];
    /* e = w x Hz; g_m = w x (column m of H), m = 0, 1 */
    q->e[0] = v * q->hz[2] - q->hz[1];
    q->e[1] = q->hz[0] - u * q->hz[2];
    q->e[2] = u * q->hz[1] - v * q->hz[0];
    g0[0] = v * hn[6] - hn[3];
    g0[1] = hn[0] - u * hn[6];
    g0[2] = u * hn[3] - v * hn[0];
    g1[0] = v * hn[7] - hn[4];
    g1[1] = hn[1] - u * hn[7];
    g1[2] = u * hn[4] - v * hn[1];
    for (i = 0; i < 6; i++)
        q->V[i] = TVG__VDUP(0.0);
    add_outer_sym(g0, q->V);
    add_outer_sym(g1, q->V);
    add_cross_gram(q->hz, 1, q->V);
}

TVG__INLINE void pair_pinv(lane_pair *q)
{
    const tvg__mask bad = tvg__sym3_pinv2_fast(q->V, q->W);
    if (TVG__ANY(bad))
        pinv2_fix_lanes(q->V, q->W, bad);
}

/* The weight congruence S of the pair (with L's term when want_l) added to the Kronecker
   accumulators; returns each point's squared Sampson distance. */
TVG__INLINE tvg__vec pair_accumulate(const lane_pair *q, int want_l, tvg__vec acc[6][6],
                                     tvg__vec accr[6])
{
    const tvg__vec x = q->x, y = q->y, u = q->u, v = q->v, wt = q->wt;
    const tvg__vec zz[5] = {x * x, x * y, x, y * y, y};
    const tvg__vec *W = q->W, *e = q->e;
    tvg__vec vw[3], S[6], di;
    int p, k;
    vw[0] = W[0] * e[0] + W[1] * e[1] + W[2] * e[2];
    vw[1] = W[1] * e[0] + W[3] * e[1] + W[4] * e[2];
    vw[2] = W[2] * e[0] + W[4] * e[1] + W[5] * e[2];
    di = e[0] * vw[0] + e[1] * vw[1] + e[2] * vw[2];
    skew_congruence(W, u, v, S);
    if (want_l) {
        const tvg__vec rv[3] = {wt * (vw[1] - vw[2] * v), wt * (vw[2] * u - vw[0]),
                                wt * (vw[0] * v - vw[1] * u)}; /* A^T v = v x w */
        add_cross_gram(vw, -1, S);
        add_outer_sym(rv, accr);
    }
    for (p = 0; p < 6; p++) {
        const tvg__vec sp = wt * S[p];
        for (k = 0; k < 5; k++)
            acc[p][k] += sp * zz[k];
        acc[p][5] += sp;
    }
    return di;
}

/* X from the accumulated Kronecker factors, both lanes summed. */
static void expand_kronecker(tvg__vec acc[6][6], const tvg__vec accr[6], int want_l, double X[81])
{
    int i, j, r, t;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (r = 0; r < 3; r++)
                for (t = 0; t < 3; t++) {
                    const int pi = PAIR[i][j], pr = PAIR[r][t];
                    double xv = 0;
                    int lane;
                    for (lane = 0; lane < TVG__LANES; lane++) {
                        xv += TVG__LANE(acc[pi][pr], lane);
                        if (want_l && r == t && r < 2)
                            xv -= TVG__LANE(accr[pi], lane);
                    }
                    X[9 * (3 * i + r) + 3 * j + t] = xv;
                }
}

void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson,
                         double *d2_each)
{
    tvg__vec acc[6][6], accr[6], d2 = TVG__VDUP(0.0);
    const double s = 1.0 / f0;
    size_t a;
    int p, q;
    for (p = 0; p < 6; p++) {
        accr[p] = TVG__VDUP(0.0);
        for (q = 0; q < 6; q++)
            acc[p][q] = TVG__VDUP(0.0);
    }
    /* PAIRS_PER_STEP lane pairs per step, their pseudo-inverses next to each other in the
       instruction stream: each is a chain of dependent divisions (Newton's method, sym3.h), and
       the processor overlaps such chains only when they are that close. The pairs are still
       accumulated in order, so that X is the same to the last bit. */
    for (a = 0; a < n; a += PAIRS_PER_STEP * TVG__LANES) {
        lane_pair pr[PAIRS_PER_STEP];
        size_t first[PAIRS_PER_STEP], second[PAIRS_PER_STEP];
        int k, npairs = 0;
        for (k = 0; k < PAIRS_PER_STEP && a + (size_t)k * TVG__LANES < n; k++) {
            first[k] = a + (size_t)k * TVG__LANES;
            second[k] = TVG__LANES > 1 && first[k] + 1 < n ? first[k] + 1 : first[k];
            pair_covariance(p1, p2, first[k], second[k], s, hn, &pr[k]);
            npairs++;
        }
        for (k = 0; k < npairs; k++)
            pair_pinv(&pr[k]);
        for (k = 0; k < npairs; k++) {
            const tvg__vec di = pair_accumulate(&pr[k], want_l, acc, accr);
            d2 += pr[k].wt * di;
            if (d2_each) {
                d2_each[first[k]] = TVG__LANE(di, 0);
                if (second[k] != first[k])
                    d2_each[second[k]] = TVG__LANE(di, TVG__LANES - 1);
            }
        }
    }
    expand_kronecker(acc, accr, want_l, X);
    if (sampson) {
        double sum = 0;
        int lane;
        for (lane = 0; lane < TVG__LANES; lane++)
            sum += TVG__LANE(d2, lane);
        *sampson = sum;
    }
}

/* Iterations that shrink the step by at least this factor are taken as converging linearly (the
   FNS iteration near its limit: the step falls by 1e-2 to 1e-4 per iteration on graf1 -> graf3
   and on the synthetic sets of make bench) when predicting the steps to come. */
#define PREDICT_RATE 0.1

/* FNS from hn (in place). With predict (not NULL), the iteration also stops once the steps
   still to come, predicted from the last two as a geometric series s r / (1 - r) with
   r = s_k / s_{k-1}, sum below predict_tol, and sets *predict to 2: the iterate is then within
   about predict_tol of the limit (with predict_tol = tol: one iteration before a step below tol
   would have confirmed it). */
static int fns_iterate(const double *p1, const double *p2, size_t n, double f0, int max_iter,
                       double tol, int *predict, double predict_tol, double hn[9], int *iterations)
{
    double X[81], h[9], d2, dot, step, last = HUGE_VAL;
    int it, i, st;
    for (it = 1; it <= max_iter; it++) {
        tvg__fns_accumulate(p1, p2, n, f0, hn, 1, X, NULL, NULL);
        st = tvg__sym9_smallest(X, NULL, h);
        if (st != TVG_OK)
            return st;
        dot = 0;
        for (i = 0; i < 9; i++)
            dot += h[i] * hn[i];
        d2 = 0;
        for (i = 0; i < 9; i++) {
            const double hi = dot < 0 ? -h[i] : h[i];
            d2 += (hi - hn[i]) * (hi - hn[i]);
            hn[i] = hi;
        }
        *iterations = it;
        step = sqrt(d2);
        if (tol >= 0 && step < tol)
            return TVG_OK;
        if (tol >= 0 && predict && it > 1 && step < PREDICT_RATE * last) {
            const double r = step / last;
            if (step * r / (1 - r) < predict_tol) {
                *predict = 2;
                return TVG_OK;
            }
        }
        last = step;
    }
    return tol < 0 ? TVG_OK : TVG_ENOCONVERGE;
}

int tvg__fns(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
             double hn[9], int *iterations)
{
    return fns_iterate(p1, p2, n, f0, max_iter, tol, NULL, 0, hn, iterations);
}

int tvg__fns_warm(const double *p1, const double *p2, size_t n, double f0, int max_iter, double tol,
                  double predict_tol, double hn[9], int *iterations, int *predicted)
{
    int flag = 1;
    const int st = fns_iterate(p1, p2, n, f0, max_iter, tol, &flag, predict_tol, hn, iterations);
    *predicted = flag == 2;
    return st;
}
