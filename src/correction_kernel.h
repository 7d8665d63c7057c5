/* SPDX-License-Identifier: MIT */
/* The vector kernel of OPTIMAL and FIRST_ORDER (src/correction.c), written once for any lane
   count and included by correction.c once per instruction set: SSE2 (2 lanes, every x86-64) and,
   where the compiler can target it, AVX2 (4 lanes, chosen at run time). The includer defines
   tvg__vec, tvg__mask, TVG__LANES and the TVG__ lane operations of simd.h (with TVG__GATHER),
   KSLOTS (groups in flight), KFN(name) for the names of this instance, and lane_out, write_point
   and SLOW_PASSES. No FMA: every instance rounds the same operations in the same order, so that
   the results are bit-identical whichever runs. */

/* Groups of TVG__LANES points. A pass is a chain of dependent operations (2x2 products, a dot
   product, a division), so one group alone leaves the processor mostly waiting; SLOTS (the
   includer's KSLOTS) groups are in flight at once, each with its own points and its own pass
   count, and a group that has converged is written and replaced by the next at once. Every lane
   of a group waits for its slowest, but no group waits for another: in forward motion near the
   epipoles at sigma 2 px (7.2 passes per point on average) the slowest of 8 points took 10.6
   passes, of 4 points 9.4. */
#define SLOTS KSLOTS

/* The data enter a pass only through their epipolar lines and residual, evaluated once per point
   (load_lines): with t the displacements (x - corrected point, zero third component), F2 the
   upper-left 2x2 block of F, l2 = (F x1)_{1,2}, l1 = (F^T x2)_{1,2} and r0 = x2^T F x1,
     (F h1)_{1,2} = l2 - F2 t1,   (F^T h2)_{1,2} = l1 - F2^T t2,
     num = h2^T F h1 + t2 . (F h1) + t1 . (F^T h2) = r0 - t2 . (F2 t1)
   exactly, so a pass is free of the data's magnitudes: only F2 and the small t meet in it, and
   its rounding is relative to r0 and t. All the care for digits is in l1, l2, r0. At the limit
   t1 = c (F^T h2)_{1,2}, t2 = c (F h1)_{1,2} with c = num / den, and expanding h2^T F h1 the same
   way gives num - c den = 0: the limit is on the constraint, to the rounding of r0 and t. */
typedef struct {
    tvg__vec l1[2], l2[2], r0;
    tvg__vec lim2;         /* squared step below which a lane may stop: tolerance or rounding */
    tvg__vec t[4];         /* displacements t1, t2 (normalised) */
    tvg__vec prev;         /* the previous squared step */
    tvg__vec npass;        /* passes until converged */
    tvg__mask done, exact; /* converged (or finished by the sextic); finished by the sextic */
    size_t first;          /* the index of the group's first point */
    int count;             /* its points; spare lanes repeat the last */
    int it;                /* passes done */
} KFN(group);

/* A move below ~1e-17 (normalised) is rounding, not geometry: at both epipoles num and den
   vanish together and their ratio is noise. */
TVG__INLINE tvg__vec KFN(pass_coefficient)(tvg__vec num, tvg__vec den)
{
    return TVG__SELECT(TVG__LT(TVG__VDUP(0.0), den) & TVG__LT(1e-34 * den, num * num), num / den);
}

/* One pass (eq. 45) from the displacements t: the new t (the group struct has the algebra). */
TVG__INLINE void KFN(correction_pass)(const double *F, const tvg__vec l1[2], const tvg__vec l2[2],
                                      tvg__vec r0, tvg__vec t[4])
{
    const tvg__vec u0 = F[0] * t[0] + F[1] * t[1], u1 = F[3] * t[0] + F[4] * t[1]; /* F2 t1 */
    const tvg__vec v0 = F[0] * t[2] + F[3] * t[3], v1 = F[1] * t[2] + F[4] * t[3]; /* F2^T t2 */
    const tvg__vec a0 = l1[0] - v0, a1 = l1[1] - v1, b0 = l2[0] - u0, b1 = l2[1] - u1;
    const tvg__vec c = KFN(pass_coefficient)(r0 - (t[2] * u0 + t[3] * u1),
                                             a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1);
    t[0] = c * a0;
    t[1] = c * a1;
    t[2] = c * b0;
    t[3] = c * b1;
}

/* The first pass, from t = 0: Kanatani's first approximation. */
TVG__INLINE void KFN(first_pass)(const tvg__vec l1[2], const tvg__vec l2[2], tvg__vec r0,
                                 tvg__vec t[4])
{
    const tvg__vec c = KFN(pass_coefficient)(r0, l1[0] * l1[0] + l1[1] * l1[1] + l2[0] * l2[0] +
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
   against F e = 0, which holds only to the rounding of e (up to 2.7e-6 px lost at 1e8 px). */
TVG__INLINE void KFN(epipole_shifted)(tvg__vec x, tvg__vec y, const double e[3], int finite,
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
TVG__INLINE tvg__vec KFN(vmax)(tvg__vec a, tvg__vec b)
{
    return TVG__BLEND(TVG__LT(b, a), a, b);
}

/* Lines and residual of the group's points from their data x (x1, y1, x2, y2, normalised), t = 0,
   and the stopping threshold: tol2, or the squared step that is rounding of the coordinates (16
   units in the last place of |x|) if larger, so that tol = 0 iterates to rounding and stops
   there. */
static void KFN(load_lines)(const tvg__epipolar *ep, const tvg__vec x[4], double tol2,
                            KFN(group) * g)
{
    const double *F = ep->F, ulp2 = 256 * DBL_EPSILON * DBL_EPSILON;
    tvg__vec a[3], b[3], f2;
    KFN(epipole_shifted)(x[0], x[1], ep->e1f, ep->e1_finite, a);
    KFN(epipole_shifted)(x[2], x[3], ep->e2f, ep->e2_finite, b);
    g->l2[0] = F[0] * a[0] + F[1] * a[1] + F[2] * a[2];
    g->l2[1] = F[3] * a[0] + F[4] * a[1] + F[5] * a[2];
    f2 = F[6] * a[0] + F[7] * a[1] + F[8] * a[2];
    g->l1[0] = F[0] * b[0] + F[3] * b[1] + F[6] * b[2];
    g->l1[1] = F[1] * b[0] + F[4] * b[1] + F[7] * b[2];
    /* (x2 - s2)^T F (x1 - s1) = x2^T F x1 for shifts s that are epipoles or 0 */
    g->r0 = b[0] * g->l2[0] + b[1] * g->l2[1] + b[2] * f2;
    g->lim2 = KFN(vmax)(ulp2 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + 2),
                        TVG__VDUP(tol2));
    g->t[0] = g->t[1] = g->t[2] = g->t[3] = TVG__VDUP(0.0);
}

/* The points first .. first + count - 1 into g (normalised), no pass done; a short group repeats
   its last point in the spare lanes. */
static void KFN(load_group)(const tvg__correction *c, size_t first, int count, double tol2,
                            KFN(group) * g)
{
    const double s = 1.0 / c->o.f0, *p1 = c->p1, *p2 = c->p2;
    size_t a[TVG__LANES]; /* the lanes' points */
    tvg__vec x[4];
    int l;
    g->first = first;
    g->count = count;
    for (l = 0; l < TVG__LANES; l++)
        a[l] = first + (size_t)(l < count ? l : count - 1);
    /* straight from the data: lanes stored one by one and read back whole would stall on store
       forwarding */
    x[0] = TVG__GATHER(p1, a, 0) * s;
    x[1] = TVG__GATHER(p1, a, 1) * s;
    x[2] = TVG__GATHER(p2, a, 0) * s;
    x[3] = TVG__GATHER(p2, a, 1) * s;
    KFN(load_lines)(&c->ep, x, tol2, g);
    g->prev = TVG__VDUP(HUGE_VAL);
    g->npass = TVG__VDUP(0.0);
    g->done = g->exact = TVG__LT(TVG__VDUP(1.0), TVG__VDUP(0.0)); /* all clear */
    g->it = 0;
}

static size_t KFN(lane_point)(const KFN(group) * g, int k)
{
    return g->first + (size_t)(k < g->count ? k : g->count - 1);
}

/* Lane l of a slow point finished by the sextic: its displacements from the sextic's corrected
   points (normalised), 1 on success. */
static int KFN(lane_sextic)(const tvg__correction *c, KFN(group) * g, int l)
{
    const double s = 1.0 / c->o.f0;
    const size_t a = KFN(lane_point)(g, l);
    const double x1[2] = {c->p1[2 * a] * s, c->p1[2 * a + 1] * s};
    const double x2[2] = {c->p2[2 * a] * s, c->p2[2 * a + 1] * s};
    double q1[2], q2[2];
    if (tvg__hartley_sturm(&c->ep, x1, x2, q1, q2) != TVG_OK)
        return 0;
    TVG__LANE(g->t[0], l) = x1[0] - q1[0];
    TVG__LANE(g->t[1], l) = x1[1] - q1[1];
    TVG__LANE(g->t[2], l) = x2[0] - q2[0];
    TVG__LANE(g->t[3], l) = x2[1] - q2[1];
    return 1;
}

/* The sextic's points are the minimum but on the constraint only to its own rounding; one pass
   from them moves them onto it (a pass ends on the constraint linearised where it starts, which
   is exact to second order in the sextic's error) and keeps them at the minimum (a fixed point
   there). Only the lanes in m change. */
static void KFN(polish_lanes)(const double *F, KFN(group) * g, tvg__mask m)
{
    tvg__vec t[4];
    int i;
    memcpy(t, g->t, sizeof t);
    KFN(correction_pass)(F, g->l1, g->l2, g->r0, t);
    for (i = 0; i < 4; i++)
        g->t[i] = TVG__BLEND(m, t[i], g->t[i]);
}

/* One OPTIMAL pass of g; returns 1 when the group is finished (every lane converged, or the
   iteration limit). A lane that has converged passes on with the others but keeps its
   displacements: each point's result is then its own, whatever its neighbours in the group (and
   so whatever the lane count). */
static int KFN(optimal_pass)(const tvg__correction *c, KFN(group) * g)
{
    const double *F = c->ep.F;
    const tvg__vec o0 = g->t[0], o1 = g->t[1], o2 = g->t[2], o3 = g->t[3];
    tvg__vec step2, d0, d1, d2, d3;
    int l, any_exact = 0;
    if (++g->it == 1)
        KFN(first_pass)(g->l1, g->l2, g->r0, g->t);
    else
        KFN(correction_pass)(F, g->l1, g->l2, g->r0, g->t);
    g->t[0] = TVG__BLEND(g->done, o0, g->t[0]);
    g->t[1] = TVG__BLEND(g->done, o1, g->t[1]);
    g->t[2] = TVG__BLEND(g->done, o2, g->t[2]);
    g->t[3] = TVG__BLEND(g->done, o3, g->t[3]);
    d0 = g->t[0] - o0;
    d1 = g->t[1] - o1;
    d2 = g->t[2] - o2;
    d3 = g->t[3] - o3;
    step2 = d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
    g->npass += TVG__SELECT(TVG__NOT(g->done), TVG__VDUP(1.0));
    /* The convergence is linear: with rate r = step / prev the points are still about
       step r / (1 - r) from the limit, which in a flat minimum (r near 1) is far more than the
       step. A lane stops when the step is below its limit and, with r < 1/2 (so that
       r / (1 - r) < 2 r), 2 r step is too; squared, so that no root is needed. */
    g->done |= TVG__LT(step2, g->lim2) &
               (TVG__EQ(step2, TVG__VDUP(0.0)) |
                (TVG__LT(4 * step2, g->prev) & TVG__LT(4 * step2 * step2, g->lim2 * g->prev)));
    g->prev = step2;
    if (TVG__MASK_ALL(g->done))
        return 1;
    if (g->it == SLOW_PASSES) {
        for (l = 0; l < TVG__LANES; l++)
            if (!TVG__LANE(g->done, l) && KFN(lane_sextic)(c, g, l)) {
                TVG__MASK_SET(g->exact, l);
                TVG__MASK_SET(g->done, l);
                TVG__LANE(g->npass, l) = SLOW_PASSES;
                any_exact = 1;
            }
        if (any_exact)
            KFN(polish_lanes)(F, g, g->exact);
        if (TVG__MASK_ALL(g->done))
            return 1;
    }
    return g->it >= c->o.max_iter;
}

static void KFN(first_order_pass)(KFN(group) * g)
{
    KFN(first_pass)(g->l1, g->l2, g->r0, g->t);
    g->npass = TVG__VDUP(1.0);
    g->exact = TVG__LT(TVG__VDUP(1.0), TVG__VDUP(0.0));
    g->done = TVG__NOT(g->exact);
}

/* Lane l's corrected points q = p - f0 t, in pixels from the exact data, and its squared
   displacement. */
static void KFN(lane_result)(const tvg__correction *c, const KFN(group) * g, int l, lane_out *o)
{
    const tvg__vec *t = g->t;
    const size_t a = KFN(lane_point)(g, l);
    const double f0 = c->o.f0;
    const double t1x = TVG__LANE(t[0], l), t1y = TVG__LANE(t[1], l);
    const double t2x = TVG__LANE(t[2], l), t2y = TVG__LANE(t[3], l);
    o->q1[0] = c->p1[2 * a] - f0 * t1x;
    o->q1[1] = c->p1[2 * a + 1] - f0 * t1y;
    o->q2[0] = c->p2[2 * a] - f0 * t2x;
    o->q2[1] = c->p2[2 * a + 1] - f0 * t2y;
    o->sq_err = f0 * f0 * (t1x * t1x + t1y * t1y + t2x * t2x + t2y * t2y);
    o->status = TVG__LANE(g->done, l) ? TVG_OK : TVG_ENOCONVERGE;
    o->passes = (int)TVG__LANE(g->npass, l);
    o->exact = TVG__LANE(g->exact, l) != 0;
}

/* 1 when every lane of a full group converged to finite displacements: then the group is
   written whole (write_group), else point by point. */
static int KFN(group_regular)(const KFN(group) * g)
{
    tvg__mask ok = g->done;
    int i;
    if (g->count != TVG__LANES)
        return 0;
    for (i = 0; i < 4; i++)
        ok &= TVG__EQ(g->t[i] * 0.0, TVG__VDUP(0.0)); /* NaN for NaN and +-Inf */
    return TVG__MASK_ALL(ok);
}

/* The group's points written. */
static void KFN(write_group)(const tvg__correction *c, const KFN(group) * g, double *q1, double *q2,
                             double *sq_err, int *point_status, tvg__point_stats *stats)
{
    const double f0 = c->o.f0, *p1 = c->p1, *p2 = c->p2;
    const tvg__vec *t = g->t;
    int l;
    if (!KFN(group_regular)(g)) {
        for (l = 0; l < g->count; l++) {
            lane_out out;
            KFN(lane_result)(c, g, l, &out);
            TVG__LEAVE_AVX(); /* write_point is compiled without AVX */
            write_point(c, g->first + (size_t)l, &out, q1, q2, sq_err, point_status, stats);
        }
        return;
    }
    {
        const tvg__vec e = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]) * (f0 * f0);
        for (l = 0; l < TVG__LANES; l++) {
            const size_t a = g->first + (size_t)l;
            const int n = (int)TVG__LANE(g->npass, l);
            q1[2 * a] = p1[2 * a] - f0 * TVG__LANE(t[0], l);
            q1[2 * a + 1] = p1[2 * a + 1] - f0 * TVG__LANE(t[1], l);
            q2[2 * a] = p2[2 * a] - f0 * TVG__LANE(t[2], l);
            q2[2 * a + 1] = p2[2 * a + 1] - f0 * TVG__LANE(t[3], l);
            if (sq_err)
                sq_err[a] = TVG__LANE(e, l);
            if (point_status)
                point_status[a] = TVG_OK;
            if (n > stats->max_passes)
                stats->max_passes = n;
            stats->n_exact += TVG__LANE(g->exact, l) != 0;
        }
    }
}

/* OPTIMAL or FIRST_ORDER for the points first .. first + n - 1, SLOTS groups in flight. */
static void KFN(correct_points)(const tvg__correction *c, size_t first, size_t n, double *q1,
                                double *q2, double *sq_err, int *point_status,
                                tvg__point_stats *stats)
{
    const double tol = c->o.tol / c->o.f0, tol2 = tol * tol;
    const size_t end = first + n;
    KFN(group) g[SLOTS];
    int live[SLOTS], j, any = 1;
    size_t next = first;
    for (j = 0; j < SLOTS; j++) {
        live[j] = next < end;
        if (live[j]) {
            const int count = end - next < TVG__LANES ? (int)(end - next) : TVG__LANES;
            KFN(load_group)(c, next, count, tol2, &g[j]);
            next += (size_t)count;
        }
    }
    while (any) {
        any = 0;
        for (j = 0; j < SLOTS; j++) {
            int finished;
            if (!live[j])
                continue;
            if (c->method == TVG_CORRECT_FIRST_ORDER) {
                KFN(first_order_pass)(&g[j]);
                finished = 1;
            } else {
                finished = KFN(optimal_pass)(c, &g[j]);
            }
            if (finished) {
                KFN(write_group)(c, &g[j], q1, q2, sq_err, point_status, stats);
                live[j] = next < end;
                if (live[j]) {
                    const int count = end - next < TVG__LANES ? (int)(end - next) : TVG__LANES;
                    KFN(load_group)(c, next, count, tol2, &g[j]);
                    next += (size_t)count;
                }
            }
            any |= live[j];
        }
    }
}

#undef SLOTS
