/* SPDX-License-Identifier: MIT */
/* Polynomial roots as companion-matrix eigenvalues, by hand: per point a LAPACK call (dgebal +
   dhseqr) cost more than the arithmetic, most of it in the backend's call overhead (dnrm2, lsame,
   dlamch), 6x more on ATLAS than on reference LAPACK. The algorithm is the classical one for a
   small dense Hessenberg matrix, eigenvalues only: the balancing of Parlett and Reinsch
   ("Balancing a matrix for calculation of eigenvalues and eigenvectors", Numer. Math. 13, 1969),
   then the Francis double-shift QR iteration with deflation on small subdiagonal entries and
   exceptional shifts (Golub and Van Loan, "Matrix Computations", algorithms 7.5.1-7.5.2; the
   shape of EISPACK's hqr, Martin, Peters and Wilkinson, Numer. Math. 14, 1970). For
   Hartley-Sturm, which needs the real roots only, a Sturm sequence counts them first (on the
   polynomial with its roots scaled by a power of 2 to a geometric mean near 1) and the iteration
   stops once it has that many (tvg__poly_real_roots). */
#include <float.h>
#include <math.h>

#include "poly_roots.h"
#include "tvg.h"
#include "validate.h"

#define N_MAX TVG__POLY_MAX_DEG

/* Iterations allowed per eigenvalue (EISPACK's budget) and the iterations after which a stalled
   eigenvalue gets an exceptional shift, to break the cycles that fixed-point shifts can fall
   into. (Overridable only so that tests/roots_fail.c can exhaust it.) */
#ifndef ITER_PER_ROOT
#  define ITER_PER_ROOT 30
#endif
#define EXCEPTIONAL_AT_1 10
#define EXCEPTIONAL_AT_2 20
/* Balancing sweeps: each one changes scalings by powers of 2 only, and the process converges in
   a few sweeps; the cap only bounds pathological inputs. */
#define BALANCE_SWEEPS 64
/* A scaling is kept only if it reduces the row plus column norm by this factor (Parlett and
   Reinsch's 0.95). */
#define BALANCE_GAIN 0.95
/* Scale factors stay within 2^-BALANCE_EXP .. 2^BALANCE_EXP, so that no entry can overflow or
   underflow through balancing. */
#define BALANCE_EXP 400

typedef struct hessenberg {
    double h[N_MAX][N_MAX];
    int n;
} hessenberg;

/* The companion matrix of a, monic form: first row -a[n-1] / a[n], ..., -a[0] / a[n], ones on the
   subdiagonal; its characteristic polynomial is a / a[n]. */
static int companion(const double *a, int n, hessenberg *H)
{
    int i, j;
    H->n = n;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            H->h[i][j] = (i == j + 1) ? 1.0 : 0.0;
    for (j = 0; j < n; j++)
        H->h[0][j] = -a[n - 1 - j] / a[n];
    for (j = 0; j < n; j++)
        if (!isfinite(H->h[0][j]))
            return 0;
    return 1;
}

/* Off-diagonal norms of row and column i (1-norms, as Parlett and Reinsch). */
static void row_col_norms(const hessenberg *H, int i, double *r, double *c)
{
    int j;
    *r = 0;
    *c = 0;
    for (j = 0; j < H->n; j++)
        if (j != i) {
            *r += fabs(H->h[i][j]);
            *c += fabs(H->h[j][i]);
        }
}

/* D^-1 H D with D diagonal of powers of 2 (exact in floating point), chosen so that each row and
   its column have comparable norms: the eigenvalues are unchanged, and their computed values no
   longer suffer from the companion's wildly different row and column scales. */
static void balance(hessenberg *H)
{
    const double lo = ldexp(1.0, -BALANCE_EXP), hi = ldexp(1.0, BALANCE_EXP);
    double dsc[N_MAX];
    int sweep, i, j, changed = 1;
    for (i = 0; i < H->n; i++)
        dsc[i] = 1;
    for (sweep = 0; sweep < BALANCE_SWEEPS && changed; sweep++) {
        changed = 0;
        for (i = 0; i < H->n; i++) {
            double r, c, f = 1, s;
            row_col_norms(H, i, &r, &c);
            if (c == 0 || r == 0)
                continue;
            s = c + r;
            /* f is the power of 2 nearest to sqrt(r / c): c f^2 then lies within a factor 2 of
               r. */
            while (c < r / 2 && dsc[i] * f < hi) {
                f *= 2;
                c *= 4;
            }
            while (c > r * 2 && dsc[i] * f > lo) {
                f /= 2;
                c /= 4;
            }
            /* after scaling the norms are c f and r / f; c now holds c f^2 */
            if (f != 1 && (c + r) / f < BALANCE_GAIN * s) {
                dsc[i] *= f;
                changed = 1;
                for (j = 0; j < H->n; j++)
                    H->h[i][j] *= 1 / f; /* exact: f is a power of 2 */
                for (j = 0; j < H->n; j++)
                    H->h[j][i] *= f;
            }
        }
    }
}

/* Whether the subdiagonal entry h[k][k-1] of the block ending at row nn is negligible. The usual
   test compares it with its diagonal neighbours (or, where both are zero, as on a companion
   matrix, with the next entries along the subdiagonal: a comparison with the whole matrix's norm
   would deflate a graded matrix at once and lose its small eigenvalues). The second test, of Ahues
   and Tisseur (LAPACK Working Note 122, 1997; LAPACK's dlahqr), deflates only when the product of
   the two off-diagonal entries is also negligible against the diagonal gap: that keeps small
   eigenvalues of graded matrices accurate relative to their size. */
static int negligible(const hessenberg *H, int k, int nn)
{
    const double smallnum = DBL_MIN * ((double)H->n / DBL_EPSILON);
    const double sub = fabs(H->h[k][k - 1]);
    double tst = fabs(H->h[k - 1][k - 1]) + fabs(H->h[k][k]), ab, ba, aa, bb, s;
    if (sub <= smallnum)
        return 1;
    if (tst == 0) {
        if (k >= 2)
            tst += fabs(H->h[k - 1][k - 2]);
        if (k + 1 <= nn)
            tst += fabs(H->h[k + 1][k]);
    }
    if (!(sub <= DBL_EPSILON * tst))
        return 0;
    {
        const double sup = fabs(H->h[k - 1][k]), dk = fabs(H->h[k][k]);
        const double gap = fabs(H->h[k - 1][k - 1] - H->h[k][k]);
        double lim;
        ab = sub > sup ? sub : sup;
        ba = sub > sup ? sup : sub;
        aa = dk > gap ? dk : gap;
        bb = dk > gap ? gap : dk;
        s = aa + ab;
        lim = DBL_EPSILON * (bb * (aa / s));
        return ba * (ab / s) <= (lim > smallnum ? lim : smallnum);
    }
}

/* The largest l <= nn whose subdiagonal entry h[l][l-1] is negligible (set to zero then), or 0:
   rows l..nn form the active unreduced block. */
static int active_block_start(hessenberg *H, int nn)
{
    int l;
    for (l = nn; l >= 1; l--)
        if (negligible(H, l, nn)) {
            H->h[l][l - 1] = 0;
            return l;
        }
    return 0;
}

/* The eigenvalues of the trailing 2x2 block [[y, h01], [h10, x]], w = h01 h10, plus the
   accumulated exceptional shift: real ones by the cancellation-free form of the quadratic
   formula. */
static void block2_roots(double x, double y, double w, double shift, double *re, double *im)
{
    const double p = 0.5 * (y - x), q = p * p + w, z = sqrt(fabs(q));
    x += shift;
    if (q >= 0) {
        const double zz = p + copysign(z, p);
        re[0] = re[1] = x + zz;
        if (zz != 0)
            re[1] = x - w / zz;
        im[0] = im[1] = 0;
    } else {
        re[0] = re[1] = x + p;
        im[0] = -z;
        im[1] = z;
    }
}

/* The first column (p, q, r) of (H - s1 I)(H - s2 I) at row m, the shifts s1, s2 being the
   eigenvalues of the trailing 2x2 block (x + y their sum, x y - w their product), scaled to unit
   1-norm. Starts at the lowest m >= l for which the bulge the shift creates at h[m][m-1] is
   negligible, which spares the part of the block above it (GVL section 7.5.3). */
static int francis_start(const hessenberg *H, int l, int nn, double x, double y, double w,
                         double v[3])
{
    int m;
    v[0] = v[1] = v[2] = 0;
    for (m = nn - 2; m >= l; m--) {
        const double z = H->h[m][m], r = x - z, s = y - z;
        double p = (r * s - w) / H->h[m + 1][m] + H->h[m][m + 1];
        double q = H->h[m + 1][m + 1] - z - r - s, rr = H->h[m + 2][m + 1];
        const double isc = 1 / (fabs(p) + fabs(q) + fabs(rr));
        p *= isc;
        q *= isc;
        rr *= isc;
        v[0] = p;
        v[1] = q;
        v[2] = rr;
        if (m == l)
            break;
        {
            const double u = fabs(H->h[m][m - 1]) * (fabs(q) + fabs(rr));
            const double vv = fabs(p) *
                              (fabs(H->h[m - 1][m - 1]) + fabs(z) + fabs(H->h[m + 1][m + 1]));
            if (u <= DBL_EPSILON * vv)
                break;
        }
    }
    return m;
}

/* One implicit double-shift QR step on rows and columns l..nn, started at row m with the first
   column v: Householder reflections of order 3 (order 2 for the last) chase the bulge down the
   subdiagonal (GVL algorithm 7.5.1). Eigenvalues only: the reflections are applied to the active
   block, not to the rest of the matrix. */
static void francis_sweep(hessenberg *H, int l, int m, int nn, const double v[3])
{
    double p = v[0], q = v[1], r = v[2];
    int i, j, k;
    /* entries below the subdiagonal left by the previous sweep's bulge */
    for (i = m + 2; i <= nn; i++) {
        H->h[i][i - 2] = 0;
        if (i != m + 2)
            H->h[i][i - 3] = 0;
    }
    for (k = m; k <= nn - 1; k++) {
        const int three = (k != nn - 1);
        double scale = 1, s, x, y, z;
        if (k != m) {
            p = H->h[k][k - 1];
            q = H->h[k + 1][k - 1];
            r = three ? H->h[k + 2][k - 1] : 0;
            scale = fabs(p) + fabs(q) + fabs(r);
            if (scale == 0)
                continue;
            /* scaled only where p^2 + q^2 + r^2 could overflow or underflow (EISPACK always
               scales): a division less per reflector, and the same reflector */
            if (!(scale > 0x1p-450 && scale < 0x1p450)) {
                const double inv = 1 / scale;
                p *= inv;
                q *= inv;
                r *= inv;
            } else {
                scale = 1;
            }
        }
        s = copysign(sqrt(p * p + q * q + r * r), p);
        if (s == 0)
            continue;
        if (k == m) {
            /* the reflection flips the sign of a negligible, not zeroed, entry above the block */
            if (l != m)
                H->h[k][k - 1] = -H->h[k][k - 1];
        } else {
            H->h[k][k - 1] = -s * scale;
        }
        /* The reflector I - u u^T / (u1 s), u = (p + s, q, r), in the factored form of EISPACK:
           x, y, z = u / s and q, r = u2 / u1, u3 / u1. */
        p += s;
        {
            const double is = 1 / s, ip = 1 / p;
            x = p * is;
            y = q * is;
            z = r * is;
            q *= ip;
            r *= ip;
        }
        for (j = k; j <= nn; j++) {
            double t = H->h[k][j] + q * H->h[k + 1][j];
            if (three) {
                t += r * H->h[k + 2][j];
                H->h[k + 2][j] -= t * z;
            }
            H->h[k + 1][j] -= t * y;
            H->h[k][j] -= t * x;
        }
        for (i = l; i <= (nn < k + 3 ? nn : k + 3); i++) {
            double t = x * H->h[i][k] + y * H->h[i][k + 1];
            if (three) {
                t += z * H->h[i][k + 2];
                H->h[i][k + 2] -= t * r;
            }
            H->h[i][k + 1] -= t * q;
            H->h[i][k] -= t;
        }
    }
}

/* Rows 0..l-1 above the active block that are 1x1 blocks already split off by exact zeros on the
   subdiagonal: real eigenvalues, not yet reported. */
static int isolated_rows_above(const hessenberg *H, int l)
{
    int i, count = 0;
    for (i = 0; i < l; i++)
        count += (i == 0 || H->h[i][i - 1] == 0) && H->h[i + 1][i] == 0;
    return count;
}

/* Reports the eigenvalues of the isolated rows above l and marks everything else unresolved
   (NaN): the early end once all `want_real` real eigenvalues are known. */
static void report_isolated_rows(const hessenberg *H, int l, int nn, double shift, double *re,
                                 double *im)
{
    int i;
    for (i = 0; i <= nn; i++) {
        const int isolated = i < l && (i == 0 || H->h[i][i - 1] == 0) && H->h[i + 1][i] == 0;
        re[i] = isolated ? H->h[i][i] + shift : (double)NAN;
        im[i] = isolated ? 0 : (double)NAN;
    }
}

/* All eigenvalues of the upper Hessenberg H (destroyed), from the bottom up: deflate one real
   eigenvalue or a 2x2 block whenever a subdiagonal entry becomes negligible, and otherwise apply
   a Francis step to the active block. With want_real >= 0 (the number of real eigenvalues, known
   from a Sturm sequence) it stops as soon as that many real ones are known: what is left is
   complex, and in forward motion it is two close complex pairs, the slowest part of the
   iteration. Their entries are then NaN. */
static int hessenberg_eigenvalues(hessenberg *H, int want_real, double *re, double *im)
{
    double shift = 0; /* accumulated exceptional shifts, subtracted from the whole diagonal */
    int nn = H->n - 1, budget = ITER_PER_ROOT * H->n, found = 0;
    while (nn >= 0) {
        int its = 0;
        for (;;) {
            const int l = active_block_start(H, nn);
            double x = H->h[nn][nn], y, w, v[3];
            int i;
            if (l == nn) {
                re[nn] = x + shift;
                im[nn] = 0;
                found += 1;
                nn -= 1;
                break;
            }
            y = H->h[nn - 1][nn - 1];
            w = H->h[nn][nn - 1] * H->h[nn - 1][nn];
            if (l == nn - 1) {
                block2_roots(x, y, w, shift, re + nn - 1, im + nn - 1);
                found += 2 * (im[nn] == 0);
                nn -= 2;
                break;
            }
            if (want_real >= 0 && found + isolated_rows_above(H, l) == want_real) {
                report_isolated_rows(H, l, nn, shift, re, im);
                return TVG_OK;
            }
            if (budget-- == 0)
                return TVG_ENOCONVERGE;
            if (its == EXCEPTIONAL_AT_1 || its == EXCEPTIONAL_AT_2) {
                /* Wilkinson's ad-hoc shift, from the size of the last two subdiagonal entries
                   (EISPACK hqr) */
                const double s = fabs(H->h[nn][nn - 1]) + fabs(H->h[nn - 1][nn - 2]);
                shift += x;
                for (i = 0; i <= nn; i++)
                    H->h[i][i] -= x;
                x = y = 0.75 * s;
                w = -0.4375 * s * s;
            }
            its++;
            francis_sweep(H, l, francis_start(H, l, nn, x, y, w, v), nn, v);
        }
    }
    return TVG_OK;
}

/* ---- the number of real roots, by a Sturm sequence ------------------------------------------ */
/* A chain member's leading coefficient (and each remainder's largest coefficient) must exceed its
   running rounding-error bound by this factor for the count to be trusted. The bound adds the
   worst case at every operation and overestimates the error by orders of magnitude; with 1e3 the
   forward-motion sextics, whose close complex pairs make the last remainders small, were
   certified half as often (47 % against 82 % with 10). */
#define STURM_MARGIN 10

/* p divided by its largest magnitude; err (an absolute error bound of p) likewise. */
static void sturm_normalise(double *p, int d, double *err)
{
    double m = 0;
    int j;
    for (j = 0; j <= d; j++)
        m = fabs(p[j]) > m ? fabs(p[j]) : m; /* not fmax: a library call per coefficient */
    m = 1 / m;
    for (j = 0; j <= d; j++)
        p[j] *= m;
    *err *= m;
}

/* Sign changes of the chain's leading coefficients at +inf and -inf. */
static void count_signs(double lead, int d, int *last_pos, int *last_neg, int *vpos, int *vneg)
{
    const int sp = lead > 0 ? 1 : -1, sn = (d % 2) ? -sp : sp;
    *vpos += (*last_pos != 0 && sp != *last_pos);
    *vneg += (*last_neg != 0 && sn != *last_neg);
    *last_pos = sp;
    *last_neg = sn;
}

/* The number of distinct real roots of a (degree deg, a[deg] != 0) by Sturm's theorem: the sign
   changes of the chain p0 = a, p1 = a', p_{k+1} = -rem(p_{k-1}, p_k) at -inf minus those at
   +inf. Returns 1 with *count, or 0 when rounding could have decided a sign or a degree of the
   chain (close or multiple roots): the running error bound of each member must stay well below
   its leading coefficient. */
static int sturm_real_count(const double *a, int deg, int *count)
{
    double p[N_MAX + 1], q[N_MAX + 1], ep = 0, eq = 0;
    int dp = deg, dq = deg - 1, j, k, last_pos = 0, last_neg = 0, vpos = 0, vneg = 0;
    for (j = 0; j <= deg; j++)
        p[j] = a[j];
    for (j = 0; j < deg; j++)
        q[j] = (j + 1) * a[j + 1];
    sturm_normalise(p, dp, &ep);
    sturm_normalise(q, dq, &eq);
    ep = DBL_EPSILON; /* relative to the largest coefficient, now 1 */
    eq = deg * DBL_EPSILON;
    count_signs(p[dp], dp, &last_pos, &last_neg, &vpos, &vneg);
    for (;;) {
        double csum = 0, er, ilead;
        if (!(fabs(q[dq]) > STURM_MARGIN * (eq + DBL_EPSILON)))
            return 0;
        count_signs(q[dq], dq, &last_pos, &last_neg, &vpos, &vneg);
        if (dq == 0)
            break;
        /* p mod q by long division; q's quotient coefficients amplify q's error */
        ilead = 1 / q[dq];
        for (k = dp - dq; k >= 0; k--) {
            const double c = p[k + dq] * ilead;
            csum += fabs(c);
            for (j = 0; j <= dq; j++)
                p[k + j] -= c * q[j];
        }
        er = ep + csum * eq + 4 * DBL_EPSILON * (1 + csum) * (dq + 1);
        /* the remainder, degree dq - 1, negated, becomes q; q becomes p */
        for (j = 0; j < dq; j++) {
            const double t = q[j];
            q[j] = -p[j];
            p[j] = t;
        }
        p[dq] = q[dq]; /* not overwritten above: the old leading coefficient of q */
        {
            double m = 0;
            for (j = 0; j < dq; j++)
                m = fabs(q[j]) > m ? fabs(q[j]) : m;
            if (!(m > STURM_MARGIN * er))
                return 0; /* the remainder is rounding: a (nearly) common root of p and p' */
        }
        dp = dq;
        ep = eq;
        dq -= 1;
        eq = er;
        sturm_normalise(q, dq, &eq);
    }
    *count = vneg - vpos;
    return 1;
}

int tvg__poly_roots(const double *a, int deg, double *re, double *im)
{
    hessenberg H;
    if (deg < 1 || deg > N_MAX || !tvg__all_finite(a, (size_t)deg + 1) || a[deg] == 0)
        return TVG_EINVAL;
    if (!companion(a, deg, &H))
        return TVG_EINVAL;
    balance(&H);
    return hessenberg_eigenvalues(&H, -1, re, im);
}

/* The scale of the roots as a power of 2, sigma ~ |a[k] / a[deg]|^(1 / (deg - k)) for the lowest
   nonzero a[k] (the geometric mean of the roots other than those at 0), and b[j] = a[j] sigma^j,
   whose roots are those of a divided by sigma, exactly (powers of 2) unless b over- or
   underflows: then sigma = 1 and b = a. In forward motion near the epipoles the sextic's roots
   lie between 1e-3 and 1 and its coefficients span ten orders of magnitude; the Sturm chain's
   error bound, relative to the largest coefficient, then exceeded the small remainders that the
   two close complex pairs leave, and no count was certified (0 of 100 000 points of the bench's
   fwd-near scene, all of them after scaling). */
static double root_scaled(const double *a, int deg, double *b)
{
    int k = 0, j, e;
    double sigma, sk = 1;
    while (k < deg && a[k] == 0)
        k++;
    for (j = 0; j <= deg; j++)
        b[j] = a[j];
    if (k == deg)
        return 1;
    e = (ilogb(a[k]) - ilogb(a[deg])) / (deg - k);
    if (e > 256 || e < -256)
        return 1;
    sigma = ldexp(1.0, e);
    for (j = 0; j <= deg; j++, sk *= sigma) {
        b[j] = a[j] * sk;
        if (!isfinite(b[j]) || (a[j] != 0 && !(fabs(b[j]) >= DBL_MIN))) {
            for (j = 0; j <= deg; j++)
                b[j] = a[j];
            return 1;
        }
    }
    return sigma;
}

int tvg__poly_real_roots(const double *a, int deg, double *t, int *count)
{
    hessenberg H;
    double re[N_MAX], im[N_MAX], b[N_MAX + 1], sigma;
    int want = -1, st, k, real = 0;
    *count = 0;
    if (deg < 1 || deg > N_MAX || !tvg__all_finite(a, (size_t)deg + 1) || a[deg] == 0)
        return TVG_EINVAL;
    sigma = root_scaled(a, deg, b);
    if (!companion(b, deg, &H))
        return TVG_EINVAL;
    if (!sturm_real_count(b, deg, &want))
        want = -1;
    balance(&H);
    st = hessenberg_eigenvalues(&H, want, re, im);
    if (st != TVG_OK)
        return st;
    /* With a certified count that the real eigenvalues match, the complex ones are not needed;
       otherwise every real part is a starting point. */
    for (k = 0; k < deg; k++)
        real += im[k] == 0;
    for (k = 0; k < deg; k++)
        if (want < 0 || real != want || im[k] == 0)
            t[(*count)++] = re[k] * sigma;
    return TVG_OK;
}
