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
#include "avx2.h"
#include "simd.h"
#include "small.h"
#include "sym3.h"
#include "tvg.h"

/* Index of the pair (i, j), i <= j, of a symmetric 3x3 matrix. */
static const int PAIR[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* V_a, two points at a time */
#define KFN(name) name##_sse2
#include "fns_kernel.h"
#undef KFN
#define add_cross_gram add_cross_gram_sse2
#define add_outer_sym add_outer_sym_sse2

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
    q->x = tvg__vset(p1[2 * a], p1[2 * b]) * s;
    q->y = tvg__vset(p1[2 * a + 1], p1[2 * b + 1]) * s;
    q->u = tvg__vset(p2[2 * a], p2[2 * b]) * s;
    q->v = tvg__vset(p2[2 * a + 1], p2[2 * b + 1]) * s;
    q->wt = tvg__vset(1.0, b == a ? 0.0 : 1.0);
    covariance_sse2(q->x, q->y, q->u, q->v, hn, q->hz, q->e, q->V);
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

/* The lane pairs of points a to a + 2 PAIRS_PER_STEP - 1 (those below n) with their V_a and
   pseudo-inverses, and the points of each pair's lanes; returns how many pairs. */
static int pairs_sse2(const double *p1, const double *p2, size_t n, size_t a, double s,
                      const double hn[9], lane_pair *pr, size_t *first, size_t *second)
{
    int k, npairs = 0;
    for (k = 0; k < PAIRS_PER_STEP && a + (size_t)k * TVG__LANES < n; k++) {
        first[k] = a + (size_t)k * TVG__LANES;
        second[k] = TVG__LANES > 1 && first[k] + 1 < n ? first[k] + 1 : first[k];
        pair_covariance(p1, p2, first[k], second[k], s, hn, &pr[k]);
        npairs++;
    }
    for (k = 0; k < npairs; k++)
        pair_pinv(&pr[k]);
    return npairs;
}

/* The same with four lanes: the pairs' values to the last bit (each lane's are), half the
   instructions (AVX2, src/fns.c's end). */
#if TVG__LANES == 2 && TVG__AVX2_BUILD
#  define FNS_AVX2 1
static int pairs_avx2(const double *p1, const double *p2, size_t n, size_t a, double s,
                      const double hn[9], lane_pair *pr, size_t *first, size_t *second);
#else
#  define FNS_AVX2 0
#endif

void tvg__fns_accumulate(const double *p1, const double *p2, size_t n, double f0,
                         const double hn[9], int want_l, double X[81], double *sampson,
                         double *d2_each)
{
    tvg__vec acc[6][6], accr[6], d2 = TVG__VDUP(0.0);
    const double s = 1.0 / f0;
#if FNS_AVX2
    const int avx2 = tvg__avx2_runs();
#endif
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
        int k, npairs;
#if FNS_AVX2
        if (avx2)
            npairs = pairs_avx2(p1, p2, n, a, s, hn, pr, first, second);
        else
#endif
            npairs = pairs_sse2(p1, p2, n, a, s, hn, pr, first, second);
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

#if FNS_AVX2
/* ---- four lanes with AVX2 ------------------------------------------------------------------ */
typedef tvg__vec tvg__vec2; /* the name of two lanes where AVX2 renames tvg__vec */
typedef tvg__mask tvg__mask2;
#  include "avx2_begin.h"
#  define KFN(name) name##_avx2
#  include "fns_kernel.h"
#  undef KFN
/* The pseudo-inverse of sym3.h once more, for four lanes (tvg__sym3_pinv2_fast_avx2). */
#  define SYM3_FN(name) name##_avx2
#  define tvg__vabs(x) ((tvg__vec)((tvg__mask)(x) & ~(tvg__mask)TVG__VDUP(-0.0)))
#  include "sym3_kernel.h"
#  undef tvg__vabs
#  undef SYM3_FN

TVG__INLINE tvg__vec2 low2(tvg__vec v)
{
    return (tvg__vec2)_mm256_castpd256_pd128((__m256d)v);
}

TVG__INLINE tvg__vec2 high2(tvg__vec v)
{
    return (tvg__vec2)_mm256_extractf128_pd((__m256d)v, 1);
}

/* Lanes 2 h, 2 h + 1 of the four-lane values as the lane pair q. */
#  define PART(v, h) ((h) ? high2(v) : low2(v))
TVG__INLINE void split_pair(tvg__vec x, tvg__vec y, tvg__vec u, tvg__vec v, tvg__vec wt,
                            const tvg__vec *e, const tvg__vec *V, const tvg__vec *W, int h,
                            lane_pair *q)
{
    int i;
    q->x = PART(x, h);
    q->y = PART(y, h);
    q->u = PART(u, h);
    q->v = PART(v, h);
    q->wt = PART(wt, h);
    for (i = 0; i < 3; i++)
        q->e[i] = PART(e[i], h);
    for (i = 0; i < 6; i++) {
        q->V[i] = PART(V[i], h);
        q->W[i] = PART(W[i], h);
    }
}

static int pairs_avx2(const double *p1, const double *p2, size_t n, size_t a, double s,
                      const double hn[9], lane_pair *pr, size_t *first, size_t *second)
{
    int k, npairs = 0;
    for (k = 0; k < PAIRS_PER_STEP / 2 && a + 4 * (size_t)k < n; k++) {
        const size_t i0 = a + 4 * (size_t)k, i1 = i0 + 1 < n ? i0 + 1 : i0;
        const size_t i2 = i0 + 2 < n ? i0 + 2 : i0, i3 = i0 + 3 < n ? i0 + 3 : i2;
        const size_t idx[4] = {i0, i1, i2, i3};
        tvg__vec x, y, u, v, wt, hz[3], e[3], V[6], W[6];
        int bad, h;
        x = TVG__GATHER(p1, idx, 0) * s;
        y = TVG__GATHER(p1, idx, 1) * s;
        u = TVG__GATHER(p2, idx, 0) * s;
        v = TVG__GATHER(p2, idx, 1) * s;
        wt = (tvg__vec){1.0, i1 == i0 ? 0.0 : 1.0, 1.0, i3 == i2 ? 0.0 : 1.0};
        covariance_avx2(x, y, u, v, hn, hz, e, V);
        bad = _mm256_movemask_pd((__m256d)tvg__sym3_pinv2_fast_avx2(V, W));
        for (h = 0; h < 2 && (h == 0 || i0 + 2 < n); h++) {
            lane_pair *q = &pr[npairs];
            split_pair(x, y, u, v, wt, e, V, W, h, q);
            first[npairs] = idx[2 * h];
            second[npairs] = idx[2 * h + 1];
            if (bad >> 2 * h & 3) {
                tvg__mask2 m = {bad >> 2 * h & 1 ? -1 : 0, bad >> 2 * h & 2 ? -1 : 0};
                pinv2_fix_lanes(q->V, q->W, m);
            }
            npairs++;
        }
    }
    return npairs;
}
#  include "avx2_end.h"
#endif
