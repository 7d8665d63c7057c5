/* SPDX-License-Identifier: MIT */
/* The fused scoring of a model of the sample consensus (tvg__model.score_block, src/consensus.h):
   a model's squared distances and msac's sums over them in registers, written once for the
   models whose scoring differs only in the distance, the homography (src/model_h.c) and the
   fundamental matrix (src/model_f.c). Each includes it once per instruction set, as the other
   kernels: at two lanes (src/simd.h), for the block's sums, the points two at a time and
   score_block, which runs the AVX2 instance where the processor has it; and, where
   TVG__AVX2_BUILD (src/avx2.h), inside an AVX2 region (src/avx2_begin.h) at four lanes: four
   points at a time, their costs added to the two-lane sums as two pairs in order, the same sums in
   the same order, so that both instances give the same bits. The four-lane instance also gives
   its includer load4.
   The includer defines, for the lanes of each inclusion, KDIST(m, x, y, u, v), the squared
   distances of the lanes' points (x, y) -> (u, v) from model m, the values of the model's
   residuals; and for the two-lane one also KDIST_LAST(m, a, b), the two lanes of an odd last point
   a -> b (interleaved x, y): its distance, as residuals gives it, in lane 0 and +inf (msac's pad)
   in lane 1. Before the two-lane inclusion: <math.h>, <stdint.h>, <string.h>, src/simd.h and
   src/avx2.h. No include guard: included once per instruction set. */

#if TVG__LANES == 2

/* The running sums of a block: the costs and the counts of the points alternately in lanes 0 and
   1, as msac forms them from residuals. */
typedef tvg__vec tvg__vec2; /* the name of two lanes where AVX2 renames tvg__vec */
typedef struct block_sums {
    tvg__vec2 cost, in;
} block_sums;

/* One pair of points: a point within ts2 at its distance, else at ts2. */
TVG__INLINE void add_pair(tvg__vec d, double ts2, block_sums *b)
{
    const tvg__vec vts2 = TVG__VDUP(ts2);
    const tvg__mask in = TVG__LT(d, vts2);
    b->cost += TVG__SELECT(in, d) + TVG__SELECT(TVG__NOT(in), vts2);
    b->in += TVG__SELECT(in, TVG__VDUP(1.0));
}

TVG__INLINE unsigned char flags_of(double d, double ts2, double t2)
{
    return (unsigned char)((d < ts2) | (d < t2) << 1);
}

/* Points k0 to len - 1 of the block two at a time into b. */
TVG__INLINE void score_pairs(const double *m, const double *x1, const double *x2, size_t k0,
                             size_t len, double ts2, double t2, unsigned char *mask, block_sums *b)
{
    size_t k;
    for (k = k0; k < len; k += 2) {
        const double *a = x1 + 2 * k, *c = x2 + 2 * k;
        const tvg__vec d = k + 1 < len ? KDIST(m, tvg__vset(a[0], a[2]), tvg__vset(a[1], a[3]),
                                               tvg__vset(c[0], c[2]), tvg__vset(c[1], c[3]))
                                       : KDIST_LAST(m, a, c);
        add_pair(d, ts2, b);
        if (mask) {
            mask[k] = flags_of(TVG__LANE(d, 0), ts2, t2);
            if (k + 1 < len)
                mask[k + 1] = flags_of(TVG__LANE(d, 1), ts2, t2);
        }
    }
}

static void block_result(const block_sums *b, size_t len, double ts2, double *cost, size_t *count)
{
    *count = (size_t)(TVG__LANE(b->in, 0) + TVG__LANE(b->in, 1));
    *cost = TVG__LANE(b->cost, 0) + TVG__LANE(b->cost, 1) - (double)(len % 2) * ts2;
}

static void score_block_sse2(const double *m, const double *x1, const double *x2, size_t len,
                             size_t block, double ts2, double t2, unsigned char *mask, double *cost,
                             size_t *count)
{
    size_t i, b;
    for (i = 0, b = 0; i < len; i += block, b++) {
        const size_t l = len - i < block ? len - i : block;
        block_sums s = {TVG__VDUP(0.0), TVG__VDUP(0.0)};
        score_pairs(m, x1 + 2 * i, x2 + 2 * i, 0, l, ts2, t2, mask ? mask + i : NULL, &s);
        block_result(&s, l, ts2, cost + b, count + b);
    }
}

#  if TVG__AVX2_BUILD
static void score_block_avx2(const double *m, const double *x1, const double *x2, size_t len,
                             size_t block, double ts2, double t2, unsigned char *mask, double *cost,
                             size_t *count);
#  endif

static void score_block(const double *m, const double *x1, const double *x2, size_t len,
                        size_t block, double ts2, double t2, unsigned char *mask, double *cost,
                        size_t *count)
{
#  if TVG__AVX2_BUILD
    if (tvg__avx2_runs()) {
        score_block_avx2(m, x1, x2, len, block, ts2, t2, mask, cost, count);
        return;
    }
#  endif
    score_block_sse2(m, x1, x2, len, block, ts2, t2, mask, cost, count);
}

#elif TVG__LANES == 4

/* Points k to k + 3 of interleaved p as x and y lanes in order. */
TVG__INLINE void load4(const double *p, tvg__vec *x, tvg__vec *y)
{
    const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)),
                                           _mm_loadu_pd(p + 4), 1);
    const __m256d b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 2)),
                                           _mm_loadu_pd(p + 6), 1);
    *x = (tvg__vec)_mm256_unpacklo_pd(a, b);
    *y = (tvg__vec)_mm256_unpackhi_pd(a, b);
}

/* One block of len points. */
TVG__INLINE void score_one_avx2(const double *m, const double *x1, const double *x2, size_t len,
                                double ts2, double t2, unsigned char *mask, double *cost,
                                size_t *count)
{
    const tvg__vec vts2 = TVG__VDUP(ts2), vt2 = TVG__VDUP(t2);
    __m128d sum_cost = _mm_setzero_pd(), sum_in = _mm_setzero_pd();
    block_sums b;
    size_t k;
    for (k = 0; k + 4 <= len; k += 4) {
        tvg__vec x, y, u, v, d, c, one;
        tvg__mask in;
        load4(x1 + 2 * k, &x, &y);
        load4(x2 + 2 * k, &u, &v);
        d = KDIST(m, x, y, u, v);
        in = TVG__LT(d, vts2);
        c = TVG__BLEND(in, d, vts2);
        one = TVG__SELECT(in, TVG__VDUP(1.0));
        sum_cost = _mm_add_pd(sum_cost, _mm256_castpd256_pd128((__m256d)c));
        sum_cost = _mm_add_pd(sum_cost, _mm256_extractf128_pd((__m256d)c, 1));
        sum_in = _mm_add_pd(sum_in, _mm256_castpd256_pd128((__m256d)one));
        sum_in = _mm_add_pd(sum_in, _mm256_extractf128_pd((__m256d)one, 1));
        if (mask) {
            const int s = _mm256_movemask_pd((__m256d)in);
            const int t = _mm256_movemask_pd((__m256d)TVG__LT(d, vt2));
            const uint32_t bytes = tvg__spread4(s) | tvg__spread4(t) << 1;
            memcpy(mask + k, &bytes, 4);
        }
    }
    b.cost = (tvg__vec2)sum_cost;
    b.in = (tvg__vec2)sum_in;
    if (k < len)
        score_pairs(m, x1, x2, k, len, ts2, t2, mask, &b);
    block_result(&b, len, ts2, cost, count);
}

static void score_block_avx2(const double *m, const double *x1, const double *x2, size_t len,
                             size_t block, double ts2, double t2, unsigned char *mask, double *cost,
                             size_t *count)
{
    size_t i, b;
    for (i = 0, b = 0; i < len; i += block, b++)
        score_one_avx2(m, x1 + 2 * i, x2 + 2 * i, len - i < block ? len - i : block, ts2, t2,
                       mask ? mask + i : NULL, cost + b, count + b);
    TVG__LEAVE_AVX(); /* the caller is SSE code (src/avx2.h) */
}

#endif
