/* SPDX-License-Identifier: MIT */
/* The 7-point algorithm (Hartley and Zisserman, Multiple View Geometry, 2nd ed., sec. 11.1.2):
   seven pairs leave a two-dimensional family F1 + a F2 of solutions of the linear epipolar system,
   and det F = 0 is a cubic in a. Each sample is first normalised (Hartley: centroid at the origin,
   mean distance sqrt(2)) so that the null space is well conditioned whatever the coordinates. */
#include <math.h>
#include <string.h>

#include "seven_point.h"
#include "small.h"

#define NPTS 7
/* The 7x9 system has rank 7 when every Householder pivot exceeds this fraction of its norm. */
#define RANK_TOL 1e-10
/* A leading coefficient below this fraction of the largest lowers the cubic's degree. */
#define LEAD_TOL 1e-14
#define NEWTON_STEPS 2

/* ---- cubic ------------------------------------------------------------------------------------ */
static double horner(const double *c, int deg, double t)
{
    double v = c[deg];
    int k;
    for (k = deg - 1; k >= 0; k--)
        v = v * t + c[k];
    return v;
}

/* Newton steps on the polynomial itself remove the rounding of the closed forms. */
static double polish(const double *c, int deg, double t)
{
    double d[3];
    int k, step;
    for (k = 1; k <= deg; k++)
        d[k - 1] = (double)k * c[k];
    for (step = 0; step < NEWTON_STEPS; step++) {
        const double dv = horner(d, deg - 1, t);
        if (dv == 0)
            break;
        t -= horner(c, deg, t) / dv;
    }
    return t;
}

static int quadratic_roots(double a, double b, double c, double *t)
{
    const double disc = b * b - 4 * a * c;
    double q;
    if (disc < 0)
        return 0;
    /* the root of the larger magnitude first, the other from the product: no cancellation */
    q = -0.5 * (b + (b >= 0 ? sqrt(disc) : -sqrt(disc)));
    if (q == 0) {
        t[0] = 0;
        return 1;
    }
    t[0] = q / a;
    t[1] = c / q;
    return 2;
}

/* t^3 + b t^2 + c t + d = 0 by the depressed cubic s^3 + p s + q (t = s - b/3): Cardano's form for
   one real root, the trigonometric form for three. */
static int monic_cubic_roots(double b, double c, double d, double *t)
{
    const double p = c - b * b / 3, q = 2 * b * b * b / 27 - b * c / 3 + d;
    const double disc = q * q / 4 + p * p * p / 27;
    if (disc > 0) {
        const double u = cbrt(-q / 2 - (q >= 0 ? 1.0 : -1.0) * sqrt(disc));
        t[0] = (u != 0 ? u - p / (3 * u) : 0) - b / 3;
        return 1;
    } else {
        const double r = sqrt(-p / 3), x = r > 0 ? -q / (2 * r * r * r) : 0;
        const double phi = acos(x > 1 ? 1 : x < -1 ? -1 : x) / 3;
        int k;
        for (k = 0; k < 3; k++)
            t[k] = 2 * r * cos(phi - 2.0943951023931957 * k) - b / 3;
        return 3;
    }
}

int tvg__cubic_roots(const double c[4], double t[3])
{
    double big = 0;
    int k, deg = 3, count;
    for (k = 0; k < 4; k++)
        big = fabs(c[k]) > big ? fabs(c[k]) : big;
    if (!(big > 0) || !isfinite(big))
        return 0;
    while (deg > 0 && fabs(c[deg]) <= LEAD_TOL * big)
        deg--;
    if (deg == 0)
        return 0;
    if (deg == 1) {
        t[0] = -c[0] / c[1];
        return 1;
    }
    count = deg == 2 ? quadratic_roots(c[2], c[1], c[0], t)
                     : monic_cubic_roots(c[2] / c[3], c[1] / c[3], c[0] / c[3], t);
    for (k = 0; k < count; k++)
        t[k] = polish(c, deg, t[k]);
    return count;
}

/* ---- the null space of the 7x9 system --------------------------------------------------------- */
/* T (3x3, row-major) moving the seven points to centroid 0 and mean distance sqrt(2), and the
   moved points y. Returns 0 when the points coincide. */
static int normalise(const double *x, double *y, double T[9])
{
    double mx = 0, my = 0, d = 0, s;
    int i;
    for (i = 0; i < NPTS; i++) {
        mx += x[2 * i];
        my += x[2 * i + 1];
    }
    mx /= NPTS;
    my /= NPTS;
    for (i = 0; i < NPTS; i++)
        d += sqrt((x[2 * i] - mx) * (x[2 * i] - mx) + (x[2 * i + 1] - my) * (x[2 * i + 1] - my));
    if (!(d > 0))
        return 0;
    s = 1.4142135623730951 * NPTS / d;
    for (i = 0; i < NPTS; i++) {
        y[2 * i] = s * (x[2 * i] - mx);
        y[2 * i + 1] = s * (x[2 * i + 1] - my);
    }
    memset(T, 0, 9 * sizeof *T);
    T[0] = T[4] = s;
    T[2] = -s * mx;
    T[5] = -s * my;
    T[8] = 1;
    return 1;
}

/* The transposed system At (9x7, At[9 j + r] = row j of the system, entry r): column j is the
   epipolar constraint (y2 kron y1) of pair j. */
static void system_columns(const double *y1, const double *y2, double At[9 * NPTS])
{
    int j;
    for (j = 0; j < NPTS; j++) {
        const double u1 = y1[2 * j], v1 = y1[2 * j + 1], u2 = y2[2 * j], v2 = y2[2 * j + 1];
        double *a = At + 9 * j;
        a[0] = u2 * u1;
        a[1] = u2 * v1;
        a[2] = u2;
        a[3] = v2 * u1;
        a[4] = v2 * v1;
        a[5] = v2;
        a[6] = u1;
        a[7] = v1;
        a[8] = 1;
    }
}

/* Householder QR of the 9x7 At: the last two columns of Q span the null space of the system (its
   rows are At's columns). v[9 k + r] holds reflection k (entries r >= k). Returns 0 on rank < 7. */
static int householder(double At[9 * NPTS], double v[9 * NPTS], double vv[NPTS])
{
    int k, j, r;
    for (k = 0; k < NPTS; k++) {
        double *a = At + 9 * k, norm2 = 0, alpha, dot;
        for (r = k; r < 9; r++)
            norm2 += a[r] * a[r];
        alpha = a[k] >= 0 ? -sqrt(norm2) : sqrt(norm2);
        for (r = k; r < 9; r++)
            v[9 * k + r] = a[r];
        v[9 * k + k] -= alpha;
        vv[k] = 0;
        for (r = k; r < 9; r++)
            vv[k] += v[9 * k + r] * v[9 * k + r];
        /* columns of the normalised system have norms of about 2: an absolute test is relative */
        if (!(fabs(alpha) > RANK_TOL))
            return 0;
        for (j = k + 1; j < NPTS; j++) {
            double *b = At + 9 * j;
            dot = 0;
            for (r = k; r < 9; r++)
                dot += v[9 * k + r] * b[r];
            dot *= 2 / vv[k];
            for (r = k; r < 9; r++)
                b[r] -= dot * v[9 * k + r];
        }
    }
    return 1;
}

/* q = Q e_col = H_0 H_1 ... H_6 e_col. */
static void q_column(const double v[9 * NPTS], const double vv[NPTS], int col, double q[9])
{
    int k, r;
    memset(q, 0, 9 * sizeof *q);
    q[col] = 1;
    for (k = NPTS - 1; k >= 0; k--) {
        double dot = 0;
        for (r = k; r < 9; r++)
            dot += v[9 * k + r] * q[r];
        dot *= 2 / vv[k];
        for (r = k; r < 9; r++)
            q[r] -= dot * v[9 * k + r];
    }
}

/* ---- the cubic det(F1 + a F2) ------------------------------------------------------------------ */
static double dot9(const double *a, const double *b)
{
    double s = 0;
    int i;
    for (i = 0; i < 9; i++)
        s += a[i] * b[i];
    return s;
}

/* det(A + a B) = det A + a <cof A, B> + a^2 <cof B, A> + a^3 det B (the derivative of det is the
   cofactor matrix). */
static void det_cubic(const double A[9], const double B[9], double c[4])
{
    double cA[9], cB[9];
    tvg__cofactor3(A, cA);
    tvg__cofactor3(B, cB);
    c[0] = dot9(cA, A) / 3;
    c[1] = dot9(cA, B);
    c[2] = dot9(cB, A);
    c[3] = dot9(cB, B) / 3;
}

/* F = T2^T Fn T1: back from the normalised sample to the caller's coordinates. */
static void denormalise(const double Fn[9], const double T1[9], const double T2[9], double F[9])
{
    double tmp[9], T2t[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            T2t[3 * i + j] = T2[3 * j + i];
    tvg__matmul(T2t, Fn, 3, 3, 3, tmp);
    tvg__matmul(tmp, T1, 3, 3, 3, F);
}

int tvg__seven_point(const double *x1, const double *x2, double *F)
{
    double y1[2 * NPTS], y2[2 * NPTS], T1[9], T2[9], At[9 * NPTS], v[9 * NPTS], vv[NPTS];
    double A[9], B[9], c[4], roots[3];
    int k, count, out = 0, swap;
    if (!normalise(x1, y1, T1) || !normalise(x2, y2, T2))
        return 0;
    system_columns(y1, y2, At);
    if (!householder(At, v, vv))
        return 0;
    q_column(v, vv, 7, A);
    q_column(v, vv, 8, B);
    det_cubic(A, B, c);
    /* the parametrisation F = A + a B misses F = B (a at infinity); swapping A and B when det B
       is the smaller end keeps every root finite and the leading coefficient the larger */
    swap = fabs(c[3]) < fabs(c[0]);
    if (swap) {
        const double t0 = c[0], t1 = c[1];
        c[0] = c[3];
        c[1] = c[2];
        c[2] = t1;
        c[3] = t0;
    }
    count = tvg__cubic_roots(c, roots);
    for (k = 0; k < count; k++) {
        double Fn[9];
        int i;
        for (i = 0; i < 9; i++)
            Fn[i] = swap ? B[i] + roots[k] * A[i] : A[i] + roots[k] * B[i];
        denormalise(Fn, T1, T2, F + 9 * out);
        if (tvg__unit_norm(F + 9 * out, 9) > 0)
            out++;
    }
    return out;
}
