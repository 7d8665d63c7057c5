/* SPDX-License-Identifier: MIT */
/* Optimal correction of a correspondence to the epipolar constraint (Kanatani, Sugaya and
   Niitsuma, eqs. 40-47; SPEC.md section 3) in 3x3 form.
   In the convention x2^T F x1 = 0 (normalised), with the corrected points xh = x - xt, one pass
   linearises the constraint at xh and moves both points the least distance onto it:
     num = xh2^T F xh1 + xt2 . (F xh1) + xt1 . (F^T xh2),   den = |Pk F^T xh2|^2 + |Pk F xh1|^2,
     xt1 = (num / den) Pk F^T xh2,   xt2 = (num / den) Pk F xh1.
   Iterated, it converges to the exact minimum of the reprojection error; one pass is Kanatani's
   first approximation. The passes run in src/correction_kernel.h (in the displacements alone,
   vectorised over points, once per instruction set); this file holds the call's validation,
   Hartley-Sturm point by point, the per-point writing and the choice of kernel. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "correction.h"
#include "avx2.h"
#include "simd.h"
#include "tvg.h"
#include "validate.h"

/* Passes after which a still-moving point is finished exactly by the sextic (SPEC.md section 3:
   realistic inliers take 3-6, grossly mismatched forward pairs up to thousands). 30, not 20: in
   forward motion near the epipoles at sigma 2 px, 221 of 100 000 points were still moving after 20
   passes and 147 of them converged by 30, each a sextic (some us) saved for ten passes (some ns)
   of its group. */
#define SLOW_PASSES 30

/* Per-point results, ready to write (pixels). */
typedef struct lane_out {
    double q1[2], q2[2], sq_err;
    int status, passes, exact;
} lane_out;

/* Point a's outputs from its lane; a failed point keeps q = p (a no-op in place). */
static void write_point(const tvg__correction *c, size_t a, lane_out *r, double *q1, double *q2,
                        double *sq_err, int *point_status, tvg__point_stats *stats)
{
    const double *p1 = c->p1, *p2 = c->p2;
    if (r->passes > stats->max_passes)
        stats->max_passes = r->passes;
    stats->n_exact += (uint64_t)r->exact;
    if (r->status == TVG_OK &&
        !(isfinite(r->q1[0]) && isfinite(r->q1[1]) && isfinite(r->q2[0]) && isfinite(r->q2[1])))
        r->status = TVG_EDEGENERATE;
    if (r->status != TVG_OK) {
        stats->n_failed++;
        if (stats->first == TVG_OK)
            stats->first = r->status;
        q1[2 * a] = p1[2 * a];
        q1[2 * a + 1] = p1[2 * a + 1];
        q2[2 * a] = p2[2 * a];
        q2[2 * a + 1] = p2[2 * a + 1];
        if (sq_err)
            sq_err[a] = 0;
    } else {
        if (sq_err)
            sq_err[a] = r->sq_err;
        q1[2 * a] = r->q1[0];
        q1[2 * a + 1] = r->q1[1];
        q2[2 * a] = r->q2[0];
        q2[2 * a + 1] = r->q2[1];
    }
    if (point_status)
        point_status[a] = r->status;
}

/* ---- the kernel, once per instruction set ------------------------------------------------- */
/* Groups in flight, each of TVG__LANES points: 3, measured (thread CPU time, fwd-near at sigma
   2 px, AVX2: 48 ns per point with 3, 51 with 2, 58 with 4). */
#define KFN(name) name##_sse2
#define KSLOTS 3
#include "correction_kernel.h"
#undef KSLOTS
#undef KFN

/* AVX2 where the compiler can target it (GCC, Clang on x86), chosen per call when the processor
   and the system support it: four lanes instead of two, the same results. */
#if TVG__AVX2_BUILD
#  include "avx2_begin.h"
#  define KFN(name) name##_avx2
#  define KSLOTS 3
#  include "correction_kernel.h"
#  undef KSLOTS
#  undef KFN
#  include "avx2_end.h"
#endif

int tvg__correct_method_ok(int m)
{
    return m == TVG_CORRECT_OPTIMAL || m == TVG_CORRECT_FIRST_ORDER ||
           m == TVG_CORRECT_HARTLEY_STURM;
}

/* Output and input buffers may coincide exactly (in place) but not overlap otherwise. */
static int bad_overlap(const void *out, size_t out_bytes, const void *in, size_t in_bytes)
{
    const uintptr_t o = (uintptr_t)out, i = (uintptr_t)in;
    if (!out || !in || o == i)
        return 0;
    return o < i + in_bytes && i < o + out_bytes;
}

int tvg__correction_check_buffers(const double *p1, const double *p2, size_t n, const double *q1,
                                  const double *q2, const double *sq_err, const int *point_status)
{
    const size_t pb = 2 * n * sizeof(double);
    const void *outs[4] = {q1, q2, sq_err, point_status};
    const size_t out_bytes[4] = {pb, pb, n * sizeof(double), n * sizeof(int)};
    int a, b;
    if (n > TVG__MAX_POINTS)
        return TVG_EINVAL;
    for (a = 0; a < 4; a++) {
        if (bad_overlap(outs[a], out_bytes[a], p1, pb) ||
            bad_overlap(outs[a], out_bytes[a], p2, pb) ||
            (a >= 2 && outs[a] && (outs[a] == (const void *)p1 || outs[a] == (const void *)p2)))
            return TVG_EINVAL;
        for (b = 0; b < a; b++)
            if (outs[a] && outs[b] &&
                (outs[a] == outs[b] || bad_overlap(outs[a], out_bytes[a], outs[b], out_bytes[b])))
                return TVG_EINVAL;
    }
    return TVG_OK;
}

int tvg__correction_init(tvg__correction *c, const double F[9], const double *p1, const double *p2,
                         size_t n, int method, const tvg__copt *o)
{
    c->o = *o;
    c->p1 = p1;
    c->p2 = p2;
    c->n = n;
    c->method = method;
    c->avx2 = tvg__correction_simd_avx2();
    return tvg__epipolar_init(F, o->f0, &c->ep);
}

/* Hartley-Sturm points are processed in blocks of this many. */
#define HS_BLOCK 8

static void hartley_sturm_points(const tvg__correction *c, size_t i, size_t count,
                                 lane_out out[HS_BLOCK])
{
    const double f0 = c->o.f0, s = 1.0 / f0;
    size_t k;
    for (k = 0; k < count; k++) {
        const double x1[2] = {c->p1[2 * (i + k)] * s, c->p1[2 * (i + k) + 1] * s};
        const double x2[2] = {c->p2[2 * (i + k)] * s, c->p2[2 * (i + k) + 1] * s};
        double q1[2], q2[2], d1x, d1y, d2x, d2y;
        lane_out *o = &out[k];
        o->status = tvg__hartley_sturm(&c->ep, x1, x2, q1, q2);
        o->passes = o->exact = 0;
        d1x = q1[0] - x1[0];
        d1y = q1[1] - x1[1];
        d2x = q2[0] - x2[0];
        d2y = q2[1] - x2[1];
        o->sq_err = f0 * f0 * (d1x * d1x + d1y * d1y + d2x * d2x + d2y * d2y);
        o->q1[0] = q1[0] * f0;
        o->q1[1] = q1[1] * f0;
        o->q2[0] = q2[0] * f0;
        o->q2[1] = q2[1] * f0;
    }
}

int tvg__correction_simd_avx2(void)
{
    return tvg__avx2_runs();
}

void tvg__correction_run(const tvg__correction *c, double *q1, double *q2, double *sq_err,
                         int *point_status, tvg__point_stats *stats)
{
    size_t i, k;
    stats->first = TVG_OK;
    stats->n_failed = stats->n_exact = 0;
    stats->max_passes = 0;
    if (c->method != TVG_CORRECT_HARTLEY_STURM) {
#if TVG__AVX2_BUILD
        if (c->avx2) {
            correct_points_avx2(c, 0, c->n, q1, q2, sq_err, point_status, stats);
            return;
        }
#endif
        correct_points_sse2(c, 0, c->n, q1, q2, sq_err, point_status, stats);
        return;
    }
    for (i = 0; i < c->n; i += HS_BLOCK) {
        const size_t count = c->n - i < HS_BLOCK ? c->n - i : HS_BLOCK;
        lane_out out[HS_BLOCK];
        hartley_sturm_points(c, i, count, out);
        for (k = 0; k < count; k++)
            write_point(c, i + k, &out[k], q1, q2, sq_err, point_status, stats);
    }
}
