/* SPDX-License-Identifier: MIT */
/* Hartley-Sturm triangulation (Kanatani, Sugaya and Niitsuma, appendix; SPEC.md section 4) in the
   convention x2^T F x1 = 0 of Hartley and Zisserman (their algorithm 12.1), in f0-normalised
   coordinates. Each image is translated so that its point is at the origin and rotated so that its
   epipole is (1, 0, f); the epipolar lines through (0, t, 1) then form a pencil in t and the
   reprojection error is s(t) of eq. 55, whose stationary points are the roots of the sextic
   g(t). */
#include <math.h>
#include <string.h>

#include "epipolar.h"
#include "poly_roots.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

/* Polynomials, lowest degree first. r = p q. */
static void poly_mul(const double *p, int dp, const double *q, int dq, double *r)
{
    int i, j;
    for (i = 0; i <= dp + dq; i++)
        r[i] = 0;
    for (i = 0; i <= dp; i++)
        for (j = 0; j <= dq; j++)
            r[i + j] += p[i] * q[j];
}

/* g(t) = t ((at+b)^2 + f'^2 (ct+d)^2)^2 - (ad-bc) (1 + f^2 t^2)^2 (at+b)(ct+d), the numerator of
   ds/dt. Expanded by polynomial products rather than from printed coefficients (the printed a4
   has a wrong factor 2; SPEC.md section 4). */
void tvg__hs_sextic(double a, double b, double c, double d, double f, double fp, double g[7])
{
    const double p1[3] = {b * b + fp * fp * d * d, 2 * (a * b + fp * fp * c * d),
                          a * a + fp * fp * c * c};
    const double q1[3] = {1, 0, f * f}, lin1[2] = {b, a}, lin2[2] = {d, c};
    double p2[5], q2[5], l12[3], rhs[7];
    const double k = a * d - b * c;
    int i;
    poly_mul(p1, 2, p1, 2, p2);
    poly_mul(q1, 2, q1, 2, q2);
    poly_mul(lin1, 1, lin2, 1, l12);
    poly_mul(q2, 4, l12, 2, rhs);
    g[0] = -k * rhs[0];
    for (i = 1; i <= 6; i++)
        g[i] = (i <= 5 ? p2[i - 1] : 0) - k * rhs[i];
}

/* g(t) and g'(t) from the factored form g = t p^2 - k q^2 m l, p = m^2 + f'^2 l^2,
   q = 1 + f^2 t^2, m = at + b, l = ct + d: near a root it cancels far less than the expanded
   coefficients, which is what the Newton polish needs. */
static double sextic_factored(double t, double a, double b, double c, double d, double f, double fp,
                              double *dg)
{
    const double m = a * t + b, l = c * t + d, k = a * d - b * c;
    const double p = m * m + fp * fp * l * l, dp = 2 * (a * m + fp * fp * c * l);
    const double q = 1 + f * f * t * t, dq = 2 * f * f * t;
    *dg = p * p + 2 * t * p * dp - k * (2 * q * dq * m * l + q * q * (a * l + c * m));
    return t * p * p - k * q * q * m * l;
}

/* s(t) of eq. 55; +inf where a denominator vanishes. */
static double cost(double t, double a, double b, double c, double d, double f, double fp)
{
    const double l = c * t + d, m = a * t + b, den2 = m * m + fp * fp * l * l;
    return t * t / (1 + f * f * t * t) + (den2 > 0 ? l * l / den2 : HUGE_VAL);
}

/* T e for the translation T taking the point x to the origin, scaled so that its first two
   coordinates have unit norm: the rotation of step 2. Returns 0 at the epipole. */
static int rotated_epipole(const double e[3], const double x[2], double r[3])
{
    double n;
    r[0] = e[0] - x[0] * e[2];
    r[1] = e[1] - x[1] * e[2];
    r[2] = e[2];
    n = hypot(r[0], r[1]);
    if (!(n > 1e-14 * (fabs(r[0]) + fabs(r[1]) + fabs(r[2]))))
        return 0;
    r[0] /= n;
    r[1] /= n;
    r[2] /= n;
    return 1;
}

/* The coefficients of the pencil after both points are moved to the origin and both epipoles
   rotated onto the x axis: a, b, c, d of the rotated F and the epipole coordinates f, f'. */
typedef struct pencil {
    double a, b, c, d, f, fp;
} pencil;

/* Fr = R2 T2^-T F T1^-1 R1^T: F with both points moved to the origin, then rotated with
   R = [[r0, r1, 0], [-r1, r0, 0], [0, 0, 1]] (steps 1-2 of the appendix). */
static pencil rotated_pencil(const double F[9], const double x1[2], const double x2[2],
                             const double r1[3], const double r2[3])
{
    const double R1[9] = {r1[0], r1[1], 0, -r1[1], r1[0], 0, 0, 0, 1};
    const double R2[9] = {r2[0], r2[1], 0, -r2[1], r2[0], 0, 0, 0, 1};
    double Ft[9], tmp[9], Fr[9];
    pencil p;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double v = F[3 * i + j];
            if (j == 2)
                v += F[3 * i] * x1[0] + F[3 * i + 1] * x1[1];
            Ft[3 * i + j] = v;
        }
    for (j = 0; j < 3; j++)
        Ft[6 + j] += Ft[j] * x2[0] + Ft[3 + j] * x2[1];
    tvg__matmul_bt(Ft, R1, 3, 3, 3, tmp);
    tvg__matmul(R2, tmp, 3, 3, 3, Fr);
    p.f = r1[2];
    p.fp = r2[2];
    p.a = Fr[4];
    p.b = Fr[5];
    p.c = Fr[7];
    p.d = Fr[8];
    return p;
}

/* Newton on g itself (not on E: SPEC.md section 4), to convergence, from an eigenvalue: those are
   accurate to ~1e-7 px at worst, and the real part of a complex pair is only a start. An
   unconverged iterate in a flat minimum can tie with the true root in E to rounding and be
   chosen instead of it. */
#define NEWTON_STEPS 40

static double polish_root(const pencil *p, double t)
{
    int k;
    for (k = 0; k < NEWTON_STEPS; k++) {
        double dg, v = sextic_factored(t, p->a, p->b, p->c, p->d, p->f, p->fp, &dg), step;
        if (!(dg != 0) || !isfinite(v / dg))
            break;
        step = v / dg;
        t -= step;
        if (fabs(step) <= 1e-15 * (1 + fabs(t)))
            break;
    }
    return t;
}

/* The real root of the sextic with the least cost s(t): *best = +inf when there is none. */
static int best_root(const pencil *p, double *best_t, double *best)
{
    double g[7], t0[6], gmax = 0;
    int count;
    int i, deg;
    *best = HUGE_VAL;
    *best_t = 0;
    tvg__hs_sextic(p->a, p->b, p->c, p->d, p->f, p->fp, g);
    if (!tvg__all_finite(g, 7))
        return TVG_EDEGENERATE; /* overflow: coordinates far beyond f0 */
    for (i = 0; i <= 6; i++)
        gmax = fmax(gmax, fabs(g[i]));
    /* Drop the degree while the leading coefficients are negligible (a6 ~ 0 for exact forward
       motion, for instance). */
    for (deg = 6; deg > 0 && !(fabs(g[deg]) > 1e-13 * gmax); deg--)
        ;
    if (deg >= 1) {
        const int st = tvg__poly_real_roots(g, deg, t0, &count);
        if (st != TVG_OK)
            return st;
        for (i = 0; i < count; i++) {
            const double t = polish_root(p, t0[i]);
            const double s = cost(t, p->a, p->b, p->c, p->d, p->f, p->fp);
            if (s < *best) {
                *best = s;
                *best_t = t;
            }
        }
    }
    return TVG_OK;
}

int tvg__hartley_sturm(const tvg__epipolar *ep, const double x1[2], const double x2[2],
                       double q1[2], double q2[2])
{
    double r1[3], r2[3], best_t, best, inf_cost, p1[2], p2[2];
    pencil p;
    int st, best_inf;
    if (!rotated_epipole(ep->e1, x1, r1) || !rotated_epipole(ep->e2, x2, r2))
        return TVG_EDEGENERATE;
    p = rotated_pencil(ep->F, x1, x2, r1, r2);
    st = best_root(&p, &best_t, &best);
    if (st != TVG_OK)
        return st;
    {
        const double a = p.a, c = p.c, f = p.f, fp = p.fp;
        inf_cost = (f != 0 ? 1 / (f * f) : HUGE_VAL) +
                   ((a * a + fp * fp * c * c) > 0 ? c * c / (a * a + fp * fp * c * c) : HUGE_VAL);
    }
    best_inf = !(best <= inf_cost);
    if (best_inf && !(inf_cost < HUGE_VAL))
        return TVG_EDEGENERATE; /* no finite cost: F and the pair are inconsistent */
    /* The feet of the perpendiculars from the origin onto the chosen epipolar lines. */
    if (!best_inf) {
        const double t = best_t, l = p.c * t + p.d, m = p.a * t + p.b;
        const double den2 = m * m + p.fp * p.fp * l * l;
        p1[0] = t * t * p.f / (1 + p.f * p.f * t * t);
        p1[1] = t / (1 + p.f * p.f * t * t);
        p2[0] = p.fp * l * l / den2;
        p2[1] = -m * l / den2;
    } else {
        const double den2 = p.a * p.a + p.fp * p.fp * p.c * p.c;
        p1[0] = 1 / p.f;
        p1[1] = 0;
        p2[0] = p.fp * p.c * p.c / den2;
        p2[1] = -p.a * p.c / den2;
    }
    /* Back: x = T^-1 R^T p. */
    q1[0] = x1[0] + r1[0] * p1[0] - r1[1] * p1[1];
    q1[1] = x1[1] + r1[1] * p1[0] + r1[0] * p1[1];
    q2[0] = x2[0] + r2[0] * p2[0] - r2[1] * p2[1];
    q2[1] = x2[1] + r2[1] * p2[0] + r2[0] * p2[1];
    return TVG_OK;
}
