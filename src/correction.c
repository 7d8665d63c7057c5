/* SPDX-License-Identifier: MIT */
/* Optimal correction of a correspondence to the epipolar constraint (Kanatani, Sugaya and
   Niitsuma, eqs. 40-47; SPEC.md section 3) in 3x3 form.
   In the convention x2^T F x1 = 0 (normalised), with the corrected points xh = x - xt, one pass
   linearises the constraint at xh and moves both points the least distance onto it:
     num = xh2^T F xh1 + xt2 . (F xh1) + xt1 . (F^T xh2),   den = |Pk F^T xh2|^2 + |Pk F xh1|^2,
     xt1 = (num / den) Pk F^T xh2,   xt2 = (num / den) Pk F xh1.
   Iterated, it converges to the exact minimum of the reprojection error; one pass is Kanatani's
   first approximation. */
#include <float.h>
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

/* Points per group: SLOTS independent vector chains of TVG__LANES points. A pass is a chain of
   dependent operations (2x2 products, a dot product, a division), so one point alone leaves the
   processor mostly waiting; interleaving several keeps it busy. */
#define SLOTS 2
#define GROUP (SLOTS * TVG__LANES)

/* The data enter a pass only through their epipolar lines and residual, evaluated once per point
   (load_slot): with t the displacements (x - corrected point, zero third component), F2 the
   upper-left 2x2 block of F, l2 = (F x1)_{1,2}, l1 = (F^T x2)_{1,2} and r0 = x2^T F x1,
     (F h1)_{1,2} = l2 - F2 t1,   (F^T h2)_{1,2} = l1 - F2^T t2,
     num = h2^T F h1 + t2 . (F h1) + t1 . (F^T h2) = r0 - t2 . (F2 t1)
   exactly, so a pass is free of the data's magnitudes: only F2 and the small t meet in it, and
   its rounding is relative to r0 and t. All the care for digits is in l1, l2, r0. At the limit
   t1 = c (F^T h2)_{1,2}, t2 = c (F h1)_{1,2} with c = num / den, and expanding h2^T F h1 the same
   way gives num - c den = 0: the limit is on the constraint, to the rounding of r0 and t. */
typedef struct group {
    tvg__vec l1[SLOTS][2], l2[SLOTS][2], r0[SLOTS];
    tvg__vec lim2[SLOTS]; /* squared step below which a lane may stop: tolerance or rounding */
    tvg__vec t[SLOTS][4]; /* displacements t1, t2 (normalised) */
    size_t first;         /* the index of the group's first point */
    int count;            /* its points; spare lanes repeat the last */
} group;

/* A move below ~1e-17 (normalised) is rounding, not geometry: at both epipoles num and den
   vanish together and their ratio is noise. */
TVG__INLINE tvg__vec pass_coefficient(tvg__vec num, tvg__vec den)
{
    return TVG__SELECT(TVG__LT(TVG__VDUP(0.0), den) & TVG__LT(1e-34 * den, num * num), num / den);
}

/* One pass (eq. 45) from the displacements t: the new t (struct group has the algebra). */
TVG__INLINE void correction_pass(const double *F, const tvg__vec l1[2], const tvg__vec l2[2],
                                 tvg__vec r0, tvg__vec t[4])
{
    const tvg__vec u0 = F[0] * t[0] + F[1] * t[1], u1 = F[3] * t[0] + F[4] * t[1]; /* F2 t1 */
    const tvg__vec v0 = F[0] * t[2] + F[3] * t[3], v1 = F[1] * t[2] + F[4] * t[3]; /* F2^T t2 */
    const tvg__vec a0 = l1[0] - v0, a1 = l1[1] - v1, b0 = l2[0] - u0, b1 = l2[1] - u1;
    const tvg__vec c = pass_coefficient(r0 - (t[2] * u0 + t[3] * u1),
                                        a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1);
    t[0] = c * a0;
    t[1] = c * a1;
    t[2] = c * b0;
    t[3] = c * b1;
}

/* The first pass, from t = 0: Kanatani's first approximation. */
TVG__INLINE void first_pass(const tvg__vec l1[2], const tvg__vec l2[2], tvg__vec r0, tvg__vec t[4])
{
    const tvg__vec c = pass_coefficient(r0, l1[0] * l1[0] + l1[1] * l1[1] + l2[0] * l2[0] +
                                                l2[1] * l2[1]);
    t[0] = c * l1[0];
    t[1] = c * l1[1];
    t[2] = c * l2[0];
    t[3] = c * l2[1];
}

/* The point (x, y, 1) less its epipole e (x, y, 1) where the epipole is finite and nearer to it
   than the origin is (|x - e| < |x|), else the point itself: the two are equal under F, and the
   shorter keeps more digits of F x. Near the epipole F x vanishes and only the difference keeps
   its relative accuracy (without it, pairs at both epipoles oscillate; SPEC.md section 3); far
   from it (a lateral pair's epipole can be 1e7 px away) the difference would cancel F x's digits
   against F e = 0, which holds only to the rounding of e (issue 14: 1e-9 px lost). */
TVG__INLINE void epipole_shifted(tvg__vec x, tvg__vec y, const double e[3], int finite,
                                 tvg__vec out[3])
{
    const tvg__vec dx = x - e[0], dy = y - e[1];
    tvg__mask near;
    if (!finite) {
        out[0] = x;
        out[1] = y;
        out[2] = TVG__VDUP(1.0);
        return;
    }
    near = TVG__LT(dx * dx + dy * dy, x * x + y * y + 1);
    out[0] = x - TVG__SELECT(near, TVG__VDUP(e[0]));
    out[1] = y - TVG__SELECT(near, TVG__VDUP(e[1]));
    out[2] = TVG__SELECT(TVG__NOT(near), TVG__VDUP(1.0));
}

/* The larger of a and b in each lane (b where a is NaN). */
TVG__INLINE tvg__vec vmax(tvg__vec a, tvg__vec b)
{
    return TVG__BLEND(TVG__LT(b, a), a, b);
}

/* Slot j's lines and residual from its data x (x1, y1, x2, y2, normalised), t = 0, and its
   stopping threshold: tol2, or the squared step that is rounding of the coordinates (16 units in
   the last place of |x|) if larger, so that tol = 0 iterates to rounding and stops there. */
static void load_slot(const tvg__epipolar *ep, const tvg__vec x[4], double tol2, group *g, int j)
{
    const double *F = ep->F, ulp2 = 256 * DBL_EPSILON * DBL_EPSILON;
    tvg__vec a[3], b[3], f2;
    epipole_shifted(x[0], x[1], ep->e1f, ep->e1_finite, a);
    epipole_shifted(x[2], x[3], ep->e2f, ep->e2_finite, b);
    g->l2[j][0] = F[0] * a[0] + F[1] * a[1] + F[2] * a[2];
    g->l2[j][1] = F[3] * a[0] + F[4] * a[1] + F[5] * a[2];
    f2 = F[6] * a[0] + F[7] * a[1] + F[8] * a[2];
    g->l1[j][0] = F[0] * b[0] + F[3] * b[1] + F[6] * b[2];
    g->l1[j][1] = F[1] * b[0] + F[4] * b[1] + F[7] * b[2];
    /* (x2 - s2)^T F (x1 - s1) = x2^T F x1 for shifts s that are epipoles or 0 */
    g->r0[j] = b[0] * g->l2[j][0] + b[1] * g->l2[j][1] + b[2] * f2;
    g->lim2[j] = vmax(ulp2 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + 2),
                      TVG__VDUP(tol2));
    g->t[j][0] = g->t[j][1] = g->t[j][2] = g->t[j][3] = TVG__VDUP(0.0);
}

/* The points first .. first + count - 1 into g (normalised); a short last group repeats its last
   point in the spare lanes. Each vector is built from its lanes in registers: stored lane by lane
   and read back whole, it would stall on store forwarding. */
static void load_group(const tvg__correction *c, size_t first, int count, double tol2, group *g)
{
    const double s = 1.0 / c->o.f0, *p1 = c->p1, *p2 = c->p2;
    int j;
    g->first = first;
    g->count = count;
    for (j = 0; j < SLOTS; j++) {
        const int k = j * TVG__LANES;
        const size_t a = first + (size_t)(k < count ? k : count - 1);
        const size_t b = first + (size_t)(k + 1 < count ? k + 1 : count - 1);
        tvg__vec x[4];
        (void)b;
        x[0] = tvg__vset(p1[2 * a], p1[2 * b]) * s;
        x[1] = tvg__vset(p1[2 * a + 1], p1[2 * b + 1]) * s;
        x[2] = tvg__vset(p2[2 * a], p2[2 * b]) * s;
        x[3] = tvg__vset(p2[2 * a + 1], p2[2 * b + 1]) * s;
        load_slot(&c->ep, x, tol2, g, j);
    }
}

/* Per-lane state of a group after its passes. */
typedef struct group_state {
    tvg__mask done[SLOTS];  /* converged (or finished by the sextic) */
    tvg__mask exact[SLOTS]; /* finished by the sextic */
    tvg__vec npass[SLOTS];  /* passes until converged */
} group_state;

static size_t lane_point(const group *g, int k)
{
    return g->first + (size_t)(k < g->count ? k : g->count - 1);
}

/* Lane k of a slow point finished by the sextic: its displacements from the sextic's corrected
   points (normalised), 1 on success. */
static int lane_sextic(const tvg__correction *c, group *g, int k)
{
    const double s = 1.0 / c->o.f0;
    const size_t a = lane_point(g, k);
    const double x1[2] = {c->p1[2 * a] * s, c->p1[2 * a + 1] * s};
    const double x2[2] = {c->p2[2 * a] * s, c->p2[2 * a + 1] * s};
    double q1[2], q2[2];
    tvg__vec *t = g->t[k / TVG__LANES];
    const int l = k % TVG__LANES;
    if (tvg__hartley_sturm(&c->ep, x1, x2, q1, q2) != TVG_OK)
        return 0;
    TVG__LANE(t[0], l) = x1[0] - q1[0];
    TVG__LANE(t[1], l) = x1[1] - q1[1];
    TVG__LANE(t[2], l) = x2[0] - q2[0];
    TVG__LANE(t[3], l) = x2[1] - q2[1];
    return 1;
}

/* The sextic's points are the minimum but on the constraint only to its own rounding; one pass
   from them moves them onto it (a pass ends on the constraint linearised where it starts, which
   is exact to second order in the sextic's error) and keeps them at the minimum (a fixed point
   there). Only the lanes in m change. */
static void polish_lanes(const double *F, group *g, int j, tvg__mask m)
{
    tvg__vec t[4];
    int i;
    memcpy(t, g->t[j], sizeof t);
    correction_pass(F, g->l1[j], g->l2[j], g->r0[j], t);
    for (i = 0; i < 4; i++)
        g->t[j][i] = TVG__BLEND(m, t[i], g->t[j][i]);
}

/* OPTIMAL for the lanes of g: iterate until every lane has converged. A lane that has converged
   keeps iterating with the others (within rounding of its limit, so harmlessly) and the test for
   the whole group is one mask per pass. */
static void optimal_group(const tvg__correction *c, group *g, group_state *st)
{
    const double *F = c->ep.F;
    const int max_iter = c->o.max_iter;
    tvg__vec prev[SLOTS]; /* the previous squared step */
    int it, j, k, any_exact = 0;
    for (j = 0; j < SLOTS; j++) {
        prev[j] = TVG__VDUP(HUGE_VAL);
        st->npass[j] = TVG__VDUP(0.0);
        st->done[j] = st->exact[j] = TVG__LT(TVG__VDUP(1.0), TVG__VDUP(0.0)); /* all clear */
    }
    for (it = 1; it <= max_iter; it++) {
        tvg__mask all = st->done[0];
        for (j = 0; j < SLOTS; j++) {
            const tvg__vec o0 = g->t[j][0], o1 = g->t[j][1], o2 = g->t[j][2], o3 = g->t[j][3];
            tvg__vec step2, d0, d1, d2, d3;
            if (it == 1)
                first_pass(g->l1[j], g->l2[j], g->r0[j], g->t[j]);
            else
                correction_pass(F, g->l1[j], g->l2[j], g->r0[j], g->t[j]);
            d0 = g->t[j][0] - o0;
            d1 = g->t[j][1] - o1;
            d2 = g->t[j][2] - o2;
            d3 = g->t[j][3] - o3;
            step2 = d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
            st->npass[j] += TVG__SELECT(TVG__NOT(st->done[j]), TVG__VDUP(1.0));
            /* The convergence is linear: with rate r = step / prev the points are still about
               step r / (1 - r) from the limit, which in a flat minimum (r near 1) is far more
               than the step. A lane stops when the step is below its limit and, with r < 1/2 (so
               that r / (1 - r) < 2 r), 2 r step is too; squared, so that no root is needed. */
            st->done[j] |= TVG__LT(step2, g->lim2[j]) &
                           (TVG__EQ(step2, TVG__VDUP(0.0)) |
                            (TVG__LT(4 * step2, prev[j]) &
                             TVG__LT(4 * step2 * step2, g->lim2[j] * prev[j])));
            prev[j] = step2;
            all &= st->done[j];
        }
        if (TVG__MASK_ALL(all))
            break;
        if (it == SLOW_PASSES)
            for (k = 0; k < GROUP; k++) {
                const int jj = k / TVG__LANES, l = k % TVG__LANES;
                if (!TVG__LANE(st->done[jj], l) && lane_sextic(c, g, k)) {
                    TVG__MASK_SET(st->exact[jj], l);
                    TVG__MASK_SET(st->done[jj], l);
                    TVG__LANE(st->npass[jj], l) = SLOW_PASSES;
                    any_exact = 1;
                }
            }
    }
    if (any_exact)
        for (j = 0; j < SLOTS; j++)
            if (TVG__MASK_ANY(st->exact[j]))
                polish_lanes(F, g, j, st->exact[j]);
}

static void first_order_group(group *g, group_state *st)
{
    int j;
    for (j = 0; j < SLOTS; j++) {
        first_pass(g->l1[j], g->l2[j], g->r0[j], g->t[j]);
        st->npass[j] = TVG__VDUP(1.0);
        st->exact[j] = TVG__LT(TVG__VDUP(1.0), TVG__VDUP(0.0));
        st->done[j] = TVG__NOT(st->exact[j]);
    }
}

/* Per-point results, ready to write (pixels). */
typedef struct lane_out {
    double q1[2], q2[2], sq_err;
    int status, passes, exact;
} lane_out;

/* Lane k's corrected points q = p - f0 t, in pixels from the exact data, and its squared
   displacement. */
static void lane_result(const tvg__correction *c, const group *g, const group_state *st, int k,
                        lane_out *o)
{
    const int j = k / TVG__LANES, l = k % TVG__LANES;
    const tvg__vec *t = g->t[j];
    const size_t a = lane_point(g, k);
    const double f0 = c->o.f0;
    const double t1x = TVG__LANE(t[0], l), t1y = TVG__LANE(t[1], l);
    const double t2x = TVG__LANE(t[2], l), t2y = TVG__LANE(t[3], l);
    o->q1[0] = c->p1[2 * a] - f0 * t1x;
    o->q1[1] = c->p1[2 * a + 1] - f0 * t1y;
    o->q2[0] = c->p2[2 * a] - f0 * t2x;
    o->q2[1] = c->p2[2 * a + 1] - f0 * t2y;
    o->sq_err = f0 * f0 * (t1x * t1x + t1y * t1y + t2x * t2x + t2y * t2y);
    o->status = TVG__LANE(st->done[j], l) ? TVG_OK : TVG_ENOCONVERGE;
    o->passes = (int)TVG__LANE(st->npass[j], l);
    o->exact = TVG__LANE(st->exact[j], l) != 0;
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
    const int st = tvg__check_points(p1, p2, n, 0, o->f0);
    if (st != TVG_OK)
        return st;
    c->o = *o;
    c->p1 = p1;
    c->p2 = p2;
    c->n = n;
    c->method = method;
    return tvg__epipolar_init(F, o->f0, &c->ep);
}

static void hartley_sturm_points(const tvg__correction *c, size_t i, size_t count,
                                 lane_out out[GROUP])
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

/* 1 when every lane of a full group converged to finite displacements: then the group is
   written whole (write_group_fast), else point by point. */
static int group_regular(const group *g, const group_state *st)
{
    tvg__mask ok;
    int j, i;
    if (g->count != GROUP)
        return 0;
    ok = st->done[0];
    for (j = 0; j < SLOTS; j++) {
        ok &= st->done[j];
        for (i = 0; i < 4; i++)
            ok &= TVG__EQ(g->t[j][i] * 0.0, TVG__VDUP(0.0)); /* NaN for NaN and +-Inf */
    }
    return TVG__MASK_ALL(ok);
}

#if TVG__LANES == 2
/* The two points of each slot at once: a slot's lanes are consecutive points, so each output
   pair (x, y) is a vector of the lanes' x and y. */
static void write_group_fast(const tvg__correction *c, const group *g, const group_state *st,
                             double *q1, double *q2, double *sq_err, int *point_status,
                             tvg__point_stats *stats)
{
    const double f0 = c->o.f0;
    int j, l;
    for (j = 0; j < SLOTS; j++) {
        const tvg__vec *t = g->t[j];
        const size_t a = g->first + (size_t)(j * TVG__LANES);
        const tvg__vec e = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]) * (f0 * f0);
        tvg__vec p[4], q[4];
        memcpy(p, c->p1 + 2 * a, 2 * sizeof *p);
        memcpy(p + 2, c->p2 + 2 * a, 2 * sizeof *p);
        q[0] = p[0] - f0 * tvg__vset(t[0][0], t[1][0]);
        q[1] = p[1] - f0 * tvg__vset(t[0][1], t[1][1]);
        q[2] = p[2] - f0 * tvg__vset(t[2][0], t[3][0]);
        q[3] = p[3] - f0 * tvg__vset(t[2][1], t[3][1]);
        memcpy(q1 + 2 * a, q, 2 * sizeof *q);
        memcpy(q2 + 2 * a, q + 2, 2 * sizeof *q);
        if (sq_err)
            memcpy(sq_err + a, &e, sizeof e);
        for (l = 0; l < TVG__LANES; l++) {
            const int n = (int)TVG__LANE(st->npass[j], l);
            if (point_status)
                point_status[a + (size_t)l] = TVG_OK;
            if (n > stats->max_passes)
                stats->max_passes = n;
            stats->n_exact += TVG__LANE(st->exact[j], l) != 0;
        }
    }
}
#endif

void tvg__correction_run(const tvg__correction *c, double *q1, double *q2, double *sq_err,
                         int *point_status, tvg__point_stats *stats)
{
    const double tol = c->o.tol / c->o.f0;
    size_t i;
    int k;
    stats->first = TVG_OK;
    stats->n_failed = stats->n_exact = 0;
    stats->max_passes = 0;
    for (i = 0; i < c->n; i += GROUP) {
        const int count = c->n - i < GROUP ? (int)(c->n - i) : GROUP;
        lane_out out[GROUP];
        if (c->method == TVG_CORRECT_HARTLEY_STURM)
            hartley_sturm_points(c, i, (size_t)count, out);
        else {
            group g;
            group_state st;
            load_group(c, i, count, tol * tol, &g);
            if (c->method == TVG_CORRECT_FIRST_ORDER)
                first_order_group(&g, &st);
            else
                optimal_group(c, &g, &st);
#if TVG__LANES == 2
            if (group_regular(&g, &st)) {
                write_group_fast(c, &g, &st, q1, q2, sq_err, point_status, stats);
                continue;
            }
#endif
            for (k = 0; k < count; k++)
                lane_result(c, &g, &st, k, &out[k]);
        }
        for (k = 0; k < count; k++)
            write_point(c, i + (size_t)k, &out[k], q1, q2, sq_err, point_status, stats);
    }
}
