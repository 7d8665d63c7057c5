/* SPDX-License-Identifier: MIT */
/* Optimal correction of a correspondence to the epipolar constraint (Kanatani, Sugaya and
   Niitsuma, eqs. 40-47; SPEC.md section 3) in 3x3 form.
   In the convention x2^T F x1 = 0 (normalised), with the corrected points xh = x - xt, one pass
   linearises the constraint at xh and moves both points the least distance onto it:
     num = xh2^T F xh1 + xt2 . (F xh1) + xt1 . (F^T xh2),   den = |Pk F^T xh2|^2 + |Pk F xh1|^2,
     xt1 = (num / den) Pk F^T xh2,   xt2 = (num / den) Pk F xh1.
   Iterated, it converges to the exact minimum of the reprojection error; one pass is Kanatani's
   first approximation. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "correction.h"
#include "simd.h"
#include "tvg.h"
#include "validate.h"

/* Passes after which a still-moving point is finished exactly by the sextic (SPEC.md section 3:
   realistic inliers take 3-6, grossly mismatched forward pairs up to thousands). */
#define SLOW_PASSES 20

/* Points per group: two independent vector chains of TVG__LANES points. A pass is a chain of
   dependent operations (a 3x3 product, a dot product, a division), so one point alone leaves the
   processor mostly waiting; interleaving four keeps it busy. */
#define SLOTS 2
#define GROUP (SLOTS * TVG__LANES)

typedef struct group {
    tvg__vec x[SLOTS][4]; /* data x1, y1, x2, y2 of each lane (normalised) */
    tvg__vec t[SLOTS][4]; /* displacements, x - (corrected point) */
} group;

/* One pass (eq. 45) from the corrected points h = x - t: the new displacements t (zero when the
   data already satisfy the constraint linearised at h, to rounding). F h1 and F^T h2 are
   evaluated as F (h1 - e1) and F^T (h2 - e2) when the epipoles are finite: equal in exact
   arithmetic, but near an epipole the difference keeps its relative accuracy (without it, pairs
   at both epipoles oscillate; SPEC.md section 3). */
TVG__INLINE void correction_pass(const tvg__epipolar *ep, const tvg__vec x[4], tvg__vec t[4])
{
    const double *F = ep->F;
    const tvg__vec d1x = x[0] - t[0] - ep->e1f[0], d1y = x[1] - t[1] - ep->e1f[1];
    const tvg__vec d2x = x[2] - t[2] - ep->e2f[0], d2y = x[3] - t[3] - ep->e2f[1];
    const double d1z = 1 - ep->e1f[2], d2z = 1 - ep->e2f[2];
    const tvg__vec fx0 = F[0] * d1x + F[1] * d1y + F[2] * d1z;
    const tvg__vec fx1 = F[3] * d1x + F[4] * d1y + F[5] * d1z;
    const tvg__vec fx2 = F[6] * d1x + F[7] * d1y + F[8] * d1z;
    const tvg__vec fty0 = F[0] * d2x + F[3] * d2y + F[6] * d2z;
    const tvg__vec fty1 = F[1] * d2x + F[4] * d2y + F[7] * d2z;
    /* (h2 - e2)^T F (h1 - e1) = h2^T F h1, since e2^T F = 0 = F e1 */
    const tvg__vec num = d2x * fx0 + d2y * fx1 + d2z * fx2 + t[2] * fx0 + t[3] * fx1 + t[0] * fty0 +
                         t[1] * fty1;
    const tvg__vec den = fty0 * fty0 + fty1 * fty1 + fx0 * fx0 + fx1 * fx1;
    /* The move is |num| / sqrt(den); below ~1e-17 (normalised) it is rounding, not geometry: at
       both epipoles num and den vanish together and their ratio is noise. */
    const tvg__vec c = TVG__SELECT((den > 0) & (num * num > 1e-34 * den), num / den);
    t[0] = c * fty0;
    t[1] = c * fty1;
    t[2] = c * fx0;
    t[3] = c * fx1;
}

/* Per-lane results of a group. */
typedef struct lane_out {
    double q1[2], q2[2];
    int status, passes, exact;
} lane_out;

static void lane_data(const group *g, int k, double x1[2], double x2[2])
{
    x1[0] = TVG__LANE(g->x[k / TVG__LANES][0], k % TVG__LANES);
    x1[1] = TVG__LANE(g->x[k / TVG__LANES][1], k % TVG__LANES);
    x2[0] = TVG__LANE(g->x[k / TVG__LANES][2], k % TVG__LANES);
    x2[1] = TVG__LANE(g->x[k / TVG__LANES][3], k % TVG__LANES);
}

static void lane_result(const group *g, int k, lane_out *o)
{
    double x1[2], x2[2];
    const tvg__vec *t = g->t[k / TVG__LANES];
    const int l = k % TVG__LANES;
    lane_data(g, k, x1, x2);
    o->q1[0] = x1[0] - TVG__LANE(t[0], l);
    o->q1[1] = x1[1] - TVG__LANE(t[1], l);
    o->q2[0] = x2[0] - TVG__LANE(t[2], l);
    o->q2[1] = x2[1] - TVG__LANE(t[3], l);
    o->status = TVG_OK;
}

/* OPTIMAL for the GROUP lanes of g: iterate until every lane has converged. A lane that has
   converged keeps iterating with the others (within rounding of its limit, so harmlessly) and
   the test for the whole group is one mask per pass. */
static void optimal_group(const tvg__epipolar *ep, group *g, int max_iter, double tol,
                          lane_out out[GROUP])
{
    const double tol2 = tol * tol;
    tvg__vec prev[SLOTS], npass[SLOTS]; /* the previous squared step; passes until converged */
    tvg__mask done[SLOTS];
    int exact[GROUP] = {0}, it, j, k;
    for (j = 0; j < SLOTS; j++) {
        prev[j] = TVG__VDUP(HUGE_VAL);
        npass[j] = TVG__VDUP(0.0);
        done[j] = TVG__NOT_GT(TVG__VDUP(1.0), TVG__VDUP(0.0)); /* all clear */
    }
    for (it = 1; it <= max_iter; it++) {
        tvg__mask all = done[0];
        for (j = 0; j < SLOTS; j++) {
            const tvg__vec o0 = g->t[j][0], o1 = g->t[j][1], o2 = g->t[j][2], o3 = g->t[j][3];
            tvg__vec step2, d0, d1, d2, d3;
            correction_pass(ep, g->x[j], g->t[j]);
            d0 = g->t[j][0] - o0;
            d1 = g->t[j][1] - o1;
            d2 = g->t[j][2] - o2;
            d3 = g->t[j][3] - o3;
            step2 = d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
            npass[j] += TVG__SELECT(TVG__NOT(done[j]), TVG__VDUP(1.0));
            /* The convergence is linear: with rate r = step / prev the points are still about
               step r / (1 - r) from the limit, which in a flat minimum (r near 1) is far more
               than the step. A lane stops when the step is below tol and, with r < 1/2 (so that
               r / (1 - r) < 2 r), 2 r step < tol too; squared, so that no root is needed. */
            done[j] |= (step2 < tol2) & ((step2 == 0) | ((4 * step2 < prev[j]) &
                                                         (4 * step2 * step2 < tol2 * prev[j])));
            prev[j] = step2;
            all &= done[j];
        }
        if (TVG__ALL(all))
            break;
        if (it == SLOW_PASSES)
            for (k = 0; k < GROUP; k++) {
                double x1[2], x2[2];
                if (TVG__LANE(done[k / TVG__LANES], k % TVG__LANES))
                    continue;
                lane_data(g, k, x1, x2);
                if (tvg__hartley_sturm(ep, x1, x2, out[k].q1, out[k].q2) == TVG_OK) {
                    exact[k] = 1;
                    TVG__MASK_SET(done[k / TVG__LANES], k % TVG__LANES);
                }
            }
    }
    for (k = 0; k < GROUP; k++) {
        const int j2 = k / TVG__LANES, l = k % TVG__LANES;
        if (!exact[k])
            lane_result(g, k, &out[k]);
        out[k].status = TVG__LANE(done[j2], l) ? TVG_OK : TVG_ENOCONVERGE;
        out[k].passes = exact[k] ? SLOW_PASSES : (int)TVG__LANE(npass[j2], l);
        out[k].exact = exact[k];
    }
}

static void first_order_group(const tvg__epipolar *ep, group *g, lane_out out[GROUP])
{
    int j, k;
    for (j = 0; j < SLOTS; j++)
        correction_pass(ep, g->x[j], g->t[j]);
    for (k = 0; k < GROUP; k++) {
        lane_result(g, k, &out[k]);
        out[k].passes = 1;
        out[k].exact = 0;
    }
}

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
    return tvg__epipolar_init(F, o->f0, &c->ep);
}

/* The group of points i .. i + count - 1 (normalised); a short last group repeats its last point
   in the spare lanes. */
static void load_group(const tvg__correction *c, size_t i, size_t count, group *g)
{
    const double s = 1.0 / c->o.f0;
    int j, l;
    for (j = 0; j < SLOTS; j++)
        for (l = 0; l < TVG__LANES; l++) {
            const size_t k = (size_t)(j * TVG__LANES + l), kk = i + (k < count ? k : count - 1);
            TVG__LANE(g->x[j][0], l) = c->p1[2 * kk] * s;
            TVG__LANE(g->x[j][1], l) = c->p1[2 * kk + 1] * s;
            TVG__LANE(g->x[j][2], l) = c->p2[2 * kk] * s;
            TVG__LANE(g->x[j][3], l) = c->p2[2 * kk + 1] * s;
            TVG__LANE(g->t[j][0], l) = TVG__LANE(g->t[j][1], l) = 0;
            TVG__LANE(g->t[j][2], l) = TVG__LANE(g->t[j][3], l) = 0;
        }
}

static void hartley_sturm_points(const tvg__correction *c, size_t i, size_t count,
                                 lane_out out[GROUP])
{
    const double s = 1.0 / c->o.f0;
    size_t k;
    for (k = 0; k < count; k++) {
        const double x1[2] = {c->p1[2 * (i + k)] * s, c->p1[2 * (i + k) + 1] * s};
        const double x2[2] = {c->p2[2 * (i + k)] * s, c->p2[2 * (i + k) + 1] * s};
        out[k].status = tvg__hartley_sturm(&c->ep, x1, x2, out[k].q1, out[k].q2);
        out[k].passes = out[k].exact = 0;
    }
}

/* Point a's outputs in pixels from its lane; a failed point keeps q = p (a no-op in place). */
static void write_point(const tvg__correction *c, size_t a, lane_out *r, double *q1, double *q2,
                        double *sq_err, int *point_status, tvg__point_stats *stats)
{
    const double f0 = c->o.f0, s = 1.0 / f0, *p1 = c->p1, *p2 = c->p2;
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
        const double d1x = r->q1[0] - p1[2 * a] * s, d1y = r->q1[1] - p1[2 * a + 1] * s;
        const double d2x = r->q2[0] - p2[2 * a] * s, d2y = r->q2[1] - p2[2 * a + 1] * s;
        if (sq_err)
            sq_err[a] = f0 * f0 * (d1x * d1x + d1y * d1y + d2x * d2x + d2y * d2y);
        q1[2 * a] = r->q1[0] * f0;
        q1[2 * a + 1] = r->q1[1] * f0;
        q2[2 * a] = r->q2[0] * f0;
        q2[2 * a + 1] = r->q2[1] * f0;
    }
    if (point_status)
        point_status[a] = r->status;
}

void tvg__correction_run(const tvg__correction *c, double *q1, double *q2, double *sq_err,
                         int *point_status, tvg__point_stats *stats)
{
    size_t i, k;
    stats->first = TVG_OK;
    stats->n_failed = stats->n_exact = 0;
    stats->max_passes = 0;
    for (i = 0; i < c->n; i += GROUP) {
        const size_t count = c->n - i < GROUP ? c->n - i : GROUP;
        lane_out out[GROUP];
        if (c->method == TVG_CORRECT_HARTLEY_STURM)
            hartley_sturm_points(c, i, count, out);
        else {
            group g;
            load_group(c, i, count, &g);
            if (c->method == TVG_CORRECT_FIRST_ORDER)
                first_order_group(&c->ep, &g, out);
            else
                optimal_group(&c->ep, &g, c->o.max_iter, c->o.tol * (1.0 / c->o.f0), out);
        }
        for (k = 0; k < count; k++)
            write_point(c, i + k, &out[k], q1, q2, sq_err, point_status, stats);
    }
}
