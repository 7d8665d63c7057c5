/* SPDX-License-Identifier: MIT */
/* Optimal correction of a correspondence to the epipolar constraint (paper 001, eqs. 40-47;
   SPEC.md section 3) in 3x3 form, and the public tvg_correct_matches.
   In the convention x2^T F x1 = 0 (normalised), with the corrected points xh = x - xt, one pass
   linearises the constraint at xh and moves both points the least distance onto it:
     num = xh2^T F xh1 + xt2 . (F xh1) + xt1 . (F^T xh2),   den = |Pk F^T xh2|^2 + |Pk F xh1|^2,
     xt1 = (num / den) Pk F^T xh2,   xt2 = (num / den) Pk F xh1.
   Iterated, it converges to the exact minimum of the reprojection error; one pass is Kanatani's
   first approximation. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "tvg_internal.h"

/* Passes after which a still-moving point is finished exactly by the sextic (SPEC.md section 3:
   realistic inliers take 3-6, grossly mismatched forward pairs up to thousands). */
#define SLOW_PASSES 20

/* F x and F^T y with the epipoles subtracted first when finite: F (x - e1) = F x exactly, but
   near the epipole it keeps its relative accuracy (without it, pairs at both epipoles oscillate). */
static void pencil(const tvg__epipolar *ep, const double h1[2], const double h2[2], double fx[3],
                   double fty[3])
{
    const double d1[3] = {h1[0] - ep->e1f[0], h1[1] - ep->e1f[1], 1 - ep->e1f[2]};
    const double d2[3] = {h2[0] - ep->e2f[0], h2[1] - ep->e2f[1], 1 - ep->e2f[2]};
    const double *F = ep->F;
    int i;
    for (i = 0; i < 3; i++) {
        fx[i] = F[3 * i] * d1[0] + F[3 * i + 1] * d1[1] + F[3 * i + 2] * d1[2];
        fty[i] = F[i] * d2[0] + F[3 + i] * d2[1] + F[6 + i] * d2[2];
    }
}

/* One pass (eq. 45) from the corrected points h = x - t: the new displacements t1, t2 (zero when
   the data already satisfy the constraint linearised at h, to rounding). */
static void correction_pass(const tvg__epipolar *ep, const double x1[2], const double x2[2],
                            double t1[2], double t2[2])
{
    const double h1[2] = {x1[0] - t1[0], x1[1] - t1[1]}, h2[2] = {x2[0] - t2[0], x2[1] - t2[1]};
    const double d2[3] = {h2[0] - ep->e2f[0], h2[1] - ep->e2f[1], 1 - ep->e2f[2]};
    double fx[3], fty[3], num, den, scale, c;
    pencil(ep, h1, h2, fx, fty);
    /* (h2 - e2)^T F (h1 - e1) = h2^T F h1, since e2^T F = 0 = F e1. */
    num = d2[0] * fx[0] + d2[1] * fx[1] + d2[2] * fx[2] + t2[0] * fx[0] + t2[1] * fx[1] +
          t1[0] * fty[0] + t1[1] * fty[1];
    den = fty[0] * fty[0] + fty[1] * fty[1] + fx[0] * fx[0] + fx[1] * fx[1];
    /* The move is |num| / sqrt(den); below ~1e-17 (normalised) it is rounding, not geometry: at
       both epipoles num and den vanish together and their ratio is noise. */
    scale = sqrt(den);
    c = (den > 0 && fabs(num) > 1e-17 * scale) ? num / den : 0;
    t1[0] = c * fty[0];
    t1[1] = c * fty[1];
    t2[0] = c * fx[0];
    t2[1] = c * fx[1];
}

/* OPTIMAL for one pair (normalised); *passes gets the passes made, *exact 1 when the sextic
   finished the point. */
static int correct_optimal(const tvg__epipolar *ep, const double x1[2], const double x2[2],
                           int max_iter, double tol, double q1[2], double q2[2], int *passes,
                           int *exact)
{
    double t1[2] = {0, 0}, t2[2] = {0, 0}, prev = HUGE_VAL;
    int it;
    *exact = 0;
    for (it = 1; it <= max_iter; it++) {
        const double o1[2] = {t1[0], t1[1]}, o2[2] = {t2[0], t2[1]};
        double step, rate;
        correction_pass(ep, x1, x2, t1, t2);
        step = sqrt((t1[0] - o1[0]) * (t1[0] - o1[0]) + (t1[1] - o1[1]) * (t1[1] - o1[1]) +
                    (t2[0] - o2[0]) * (t2[0] - o2[0]) + (t2[1] - o2[1]) * (t2[1] - o2[1]));
        /* The convergence is linear: with rate r the points are still about step r / (1 - r)
           from the limit, which in a flat minimum (r near 1) is far more than the step. Stop only
           when both the step and that estimate are below tol. */
        rate = step / prev;
        prev = step;
        if (step < tol && (step == 0 || (rate < 1 && step * rate < tol * (1 - rate)))) {
            *passes = it;
            q1[0] = x1[0] - t1[0];
            q1[1] = x1[1] - t1[1];
            q2[0] = x2[0] - t2[0];
            q2[1] = x2[1] - t2[1];
            return TVG_OK;
        }
        if (it == SLOW_PASSES && tvg__hartley_sturm(ep, x1, x2, q1, q2) == TVG_OK) {
            *passes = it;
            *exact = 1;
            return TVG_OK;
        }
    }
    *passes = max_iter;
    return TVG_ENOCONVERGE;
}

static int is_method(int m)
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

int tvg_correct_matches(const double F[9], const double *p1, const double *p2, size_t n,
                        int method, const tvg_correct_options *opt, double *q1, double *q2,
                        double *sq_err, int *point_status, tvg_correct_result *res)
{
    tvg__copt o;
    tvg__epipolar ep;
    uint64_t failed = 0, exact = 0;
    int st, first = TVG_OK, max_passes = 0;
    size_t i;
    if (!F || !p1 || !p2 || !q1 || !q2 || !is_method(method))
        return TVG_EINVAL;
    st = tvg__correct_options_read(opt, &o);
    if (st == TVG_OK)
        st = tvg__correct_result_check(res);
    if (st != TVG_OK)
        return st;
    if (n > SIZE_MAX / 16)
        return TVG_EINVAL;
    {
        const size_t pb = 2 * n * sizeof(double);
        const void *outs[4] = {q1, q2, sq_err, point_status};
        const size_t out_bytes[4] = {pb, pb, n * sizeof(double), n * sizeof(int)};
        int a, b;
        for (a = 0; a < 4; a++) {
            if (bad_overlap(outs[a], out_bytes[a], p1, pb) ||
                bad_overlap(outs[a], out_bytes[a], p2, pb) ||
                (a >= 2 && outs[a] && (outs[a] == (const void *)p1 || outs[a] == (const void *)p2)))
                return TVG_EINVAL;
            for (b = 0; b < a; b++)
                if (outs[a] && outs[b] && (outs[a] == outs[b] ||
                                           bad_overlap(outs[a], out_bytes[a], outs[b], out_bytes[b])))
                    return TVG_EINVAL;
        }
    }
    if (!tvg__all_finite(p1, 2 * n) || !tvg__all_finite(p2, 2 * n))
        return TVG_EINVAL;
    st = tvg__epipolar_init(F, o.f0, &ep);
    if (st != TVG_OK)
        return st;
    for (i = 0; i < n; i++) {
        const double s = 1.0 / o.f0;
        const double x1[2] = {p1[2 * i] * s, p1[2 * i + 1] * s};
        const double x2[2] = {p2[2 * i] * s, p2[2 * i + 1] * s};
        double c1[2], c2[2];
        int passes = 0, ex = 0;
        if (method == TVG_CORRECT_HARTLEY_STURM) {
            st = tvg__hartley_sturm(&ep, x1, x2, c1, c2);
        } else if (method == TVG_CORRECT_FIRST_ORDER) {
            double t1[2] = {0, 0}, t2[2] = {0, 0};
            correction_pass(&ep, x1, x2, t1, t2);
            c1[0] = x1[0] - t1[0];
            c1[1] = x1[1] - t1[1];
            c2[0] = x2[0] - t2[0];
            c2[1] = x2[1] - t2[1];
            passes = 1;
            st = TVG_OK;
        } else {
            st = correct_optimal(&ep, x1, x2, o.max_iter, o.tol * s, c1, c2, &passes, &ex);
        }
        if (passes > max_passes)
            max_passes = passes;
        exact += (uint64_t)ex;
        if (st == TVG_OK && !(tvg__all_finite(c1, 2) && tvg__all_finite(c2, 2)))
            st = TVG_EDEGENERATE;
        if (st != TVG_OK) {
            failed++;
            if (first == TVG_OK)
                first = st;
            q1[2 * i] = p1[2 * i]; /* q = p: a no-op in place */
            q1[2 * i + 1] = p1[2 * i + 1];
            q2[2 * i] = p2[2 * i];
            q2[2 * i + 1] = p2[2 * i + 1];
            if (sq_err)
                sq_err[i] = 0;
        } else {
            const double d1x = c1[0] - x1[0], d1y = c1[1] - x1[1];
            const double d2x = c2[0] - x2[0], d2y = c2[1] - x2[1];
            if (sq_err)
                sq_err[i] = o.f0 * o.f0 * (d1x * d1x + d1y * d1y + d2x * d2x + d2y * d2y);
            q1[2 * i] = c1[0] * o.f0;
            q1[2 * i + 1] = c1[1] * o.f0;
            q2[2 * i] = c2[0] * o.f0;
            q2[2 * i + 1] = c2[1] * o.f0;
        }
        if (point_status)
            point_status[i] = st;
    }
    tvg__correct_result_write(res, max_passes, failed, exact);
    return first;
}
