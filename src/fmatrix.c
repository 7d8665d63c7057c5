/* SPDX-License-Identifier: MIT */
/* The fundamental matrix: Hartley's normalised 8-point algorithm, LS, Taubin and HyperLS for the
   one constraint (xi, theta) = 0 (Kanatani and Rangarajan's single-constraint HyperLS; its
   second-order bias vector is zero for F because the two images' noise is independent), the
   optimal a-posteriori rank-2 correction, and the choice of method. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fepipole.h"
#include "fmatrix.h"
#include "fml.h"
#include "fmoments.h"
#include "linalg.h"
#include "simd.h"
#include "small.h"
#include "spd9.h"
#include "tvg.h"
#include "validate.h"

/* The rank-2 correction converges quadratically; it stops once det theta is at rounding. */
#define RANK2_MAX_STEPS 20
#define RANK2_DET_TOL 1e-15
/* The power iteration of Taubin and HyperLS; M counts as singular (exact data) below this
   fraction of its largest eigenvalue. */
#define M_SINGULAR 1e-24
#define GEN_MAX_STEPS 100
#define GEN_TOL 1e-15
/* Inverse iteration stops once a step moves the eigenvector by at most EIG_TOL; the 8-point
   matrix's only serves as a start and for the determinacy test, which an error e in it changes
   by e^2 relative (see eight_point_clear), so CLEAR_TOL suffices there. */
#define EIG_TOL 1e-15
#define CLEAR_TOL 1e-6

int tvg__fundamental_method_ok(int m)
{
    return m >= TVG_FUNDAMENTAL_8POINT && m <= TVG_FUNDAMENTAL_ML;
}

void tvg__fundamental_canonical(double F[9])
{
    int i, k = 0;
    if (tvg__unit_norm(F, 9) == 0)
        return;
    for (i = 1; i < 9; i++)
        if (fabs(F[i]) > fabs(F[k]))
            k = i;
    if (F[k] < 0)
        for (i = 0; i < 9; i++)
            F[i] = -F[i];
}

double tvg__fundamental_sampson2(const double F[9], const double *a, const double *b)
{
    const double fa0 = F[0] * a[0] + F[1] * a[1] + F[2], fa1 = F[3] * a[0] + F[4] * a[1] + F[5];
    const double fa2 = F[6] * a[0] + F[7] * a[1] + F[8];
    const double fb0 = F[0] * b[0] + F[3] * b[1] + F[6], fb1 = F[1] * b[0] + F[4] * b[1] + F[7];
    const double e = b[0] * fa0 + b[1] * fa1 + fa2;
    const double g = fa0 * fa0 + fa1 * fa1 + fb0 * fb0 + fb1 * fb1;
    return g > 0 ? e * e / g : 0;
}

/* out_ij = in_ij d_i d_j with d = (s, s, 1), canonically scaled. */
static int scale_diag(const double in[9], double s, double out[9])
{
    const double d[3] = {s, s, 1};
    double tmp[9];
    int i, j;
    memcpy(tmp, in, sizeof tmp);
    if (tvg__scale_by_max(tmp, 9) == 0)
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            out[3 * i + j] = tmp[3 * i + j] * d[i] * d[j];
    if (tvg__scale_by_max(out, 9) == 0)
        return 0;
    tvg__fundamental_canonical(out);
    return 1;
}

int tvg__f_to_normalised(const double F[9], double f0, double theta[9])
{
    return scale_diag(F, f0, theta);
}

int tvg__f_to_pixels(const double theta[9], double f0, double F[9])
{
    return scale_diag(theta, 1.0 / f0, F);
}

/* ---- the 8-point algorithm ------------------------------------------------------------------- */

/* Hartley's normalisation as OpenCV's FM_8POINT does it: the centroid c and the scale s that
   makes the mean (not RMS) distance from it sqrt(2). */
static void hartley_scale(double d, size_t n, double *s)
{
    d /= (double)n;
    *s = d > 0 ? sqrt(2.0) / d : 0;
}

#if TVG__LANES == 2
#  if defined(__SSE2__)
#    define tvg__vsqrt(v) ((tvg__vec)_mm_sqrt_pd(v))
#  else
static inline tvg__vec tvg__vsqrt(tvg__vec v)
{
    return tvg__vset(sqrt(TVG__LANE(v, 0)), sqrt(TVG__LANE(v, 1)));
}
#  endif
/* Both images at once, image 1 in lane 0 and image 2 in lane 1: each lane's sums in the order of
   the one-image loop, so the same values, with one vector square root a pair. */
static void hartley2(const double *p1, const double *p2, size_t n, double c1[2], double *s1,
                     double c2[2], double *s2)
{
    tvg__vec mx = TVG__VDUP(0.0), my = TVG__VDUP(0.0), d = TVG__VDUP(0.0), cx, cy;
    const tvg__vec nv = TVG__VDUP((double)n);
    size_t i;
    for (i = 0; i < n; i++) {
        mx += tvg__vset(p1[2 * i], p2[2 * i]);
        my += tvg__vset(p1[2 * i + 1], p2[2 * i + 1]);
    }
    cx = mx / nv;
    cy = my / nv;
    for (i = 0; i < n; i++) {
        const tvg__vec dx = tvg__vset(p1[2 * i], p2[2 * i]) - cx;
        const tvg__vec dy = tvg__vset(p1[2 * i + 1], p2[2 * i + 1]) - cy;
        d += tvg__vsqrt(dx * dx + dy * dy); /* not hypot: OpenCV's rounding, and 5x faster */
    }
    c1[0] = TVG__LANE(cx, 0), c1[1] = TVG__LANE(cy, 0);
    c2[0] = TVG__LANE(cx, 1), c2[1] = TVG__LANE(cy, 1);
    hartley_scale(TVG__LANE(d, 0), n, s1);
    hartley_scale(TVG__LANE(d, 1), n, s2);
}
#else
static void hartley(const double *p, size_t n, double c[2], double *s)
{
    double mx = 0, my = 0, d = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        mx += p[2 * i];
        my += p[2 * i + 1];
    }
    c[0] = mx / (double)n;
    c[1] = my / (double)n;
    for (i = 0; i < n; i++) {
        const double dx = p[2 * i] - c[0], dy = p[2 * i + 1] - c[1];
        d += sqrt(dx * dx + dy * dy); /* not hypot: OpenCV's rounding, and 5x faster */
    }
    hartley_scale(d, n, s);
}

static void hartley2(const double *p1, const double *p2, size_t n, double c1[2], double *s1,
                     double c2[2], double *s2)
{
    hartley(p1, n, c1, s1);
    hartley(p2, n, c2, s2);
}
#endif

/* ---- moment matrices by monomial ------------------------------------------------------------ */

/* sum w xi xi^T for xi = u2 (x) u1, u = (x, y, 1), has only 36 distinct entries: xi_(ij) xi_(pq)
   = (u2_i u2_p)(u1_j u1_q), a product of one degree-2 monomial (1, x, y, x^2, xy, y^2) of each
   image. The passes accumulate the 6x6 table of those products, TVG__FBLOCK pairs at a time so
   that each sum is loaded and stored once per block, and expand it once. */
#define NMONO TVG__FMONO2

typedef struct mono_acc {
    double S[NMONO * NMONO];
    double m2[TVG__FBLOCK * NMONO], m1[TVG__FBLOCK * NMONO];
    int nb;
} mono_acc;

static void mono_init(mono_acc *acc)
{
    memset(acc->S, 0, sizeof acc->S);
    acc->nb = 0;
}

static void mono_flush(mono_acc *acc)
{
    tvg__fmono_add_block(acc->S, NMONO, NMONO, NMONO, acc->m2, acc->m1, NMONO, acc->nb);
    acc->nb = 0;
}

/* The pair (x1, y1), (x2, y2) with weight w. */
static inline void mono_add(mono_acc *acc, double x1, double y1, double x2, double y2, double w)
{
    double *m2 = acc->m2 + NMONO * acc->nb, *m1 = acc->m1 + NMONO * acc->nb;
    const double wx = w * x2, wy = w * y2;
    m2[0] = w, m2[1] = wx, m2[2] = wy, m2[3] = wx * x2, m2[4] = wx * y2, m2[5] = wy * y2;
    m1[0] = 1, m1[1] = x1, m1[2] = y1, m1[3] = x1 * x1, m1[4] = x1 * y1, m1[5] = y1 * y1;
    if (++acc->nb == TVG__FBLOCK)
        mono_flush(acc);
}

/* A = scale sum w xi xi^T (full 9x9, exactly symmetric). */
static void mono_expand(mono_acc *acc, double scale, double A[81])
{
    int i, j, p, q;
    if (acc->nb > 0)
        mono_flush(acc);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (p = 0; p < 3; p++)
                for (q = 0; q < 3; q++)
                    A[9 * (3 * i + j) + 3 * p + q] =
                        acc->S[NMONO * tvg__fmono2_of[3 * i + p] + tvg__fmono2_of[3 * j + q]] *
                        scale;
}

/* A = sum r r^T (full 9x9), r = u2 (x) u1 of the normalised points. */
static void eight_point_moments(const double *p1, const double *p2, size_t n, const double c1[2],
                                double s1, const double c2[2], double s2, double A[81])
{
    mono_acc acc;
    size_t a;
    mono_init(&acc);
    for (a = 0; a < n; a++)
        mono_add(&acc, (p1[2 * a] - c1[0]) * s1, (p1[2 * a + 1] - c1[1]) * s1,
                 (p2[2 * a] - c2[0]) * s2, (p2[2 * a + 1] - c2[1]) * s2, 1.0);
    mono_expand(&acc, 1.0, A);
}

/* The eigen-decomposition of the 8-point matrix and the determinacy test on it. */
/* The Hartley normalisation and the 8-point matrix A. */
static int eight_point_matrix(const double *p1, const double *p2, size_t n, double c1[2],
                              double *s1, double c2[2], double *s2, double A[81])
{
    hartley2(p1, p2, n, c1, s1, c2, s2);
    if (!(*s1 > 0) || !(*s2 > 0) || !isfinite(*s1) || !isfinite(*s2))
        return TVG_EDEGENERATE; /* all points of an image coincide */
    eight_point_moments(p1, p2, n, c1, *s1, c2, *s2, A);
    return TVG_OK;
}

/* The tests on A's eigenvalues w without its eigen-decomposition, where they are clear: 1 when
   A is positive definite, inverse iteration finds its smallest eigenpair (lambda, z) and
   A + c z z^T - tau I, c = tr A, tau = max(TVG__F_DETERMINED c, planar lambda), has a Cholesky
   factor. The rank-one update raises all but one eigenvalue of A, so its smallest eigenvalue is
   at most w_1 (whatever z), and the factor shows w_1 > tau: determined (tr A >= w_8) and, for
   planar > 0, w_2 >= w_1 > planar w_0 (lambda >= w_0). 0 when unclear: the eigenvalues decide. */
int tvg__f_smallest_clear(const double A[81], double planar, double tol, double z[9])
{
    double L[81], B[81], lambda, c = 0, tau;
    int i, j;
    if (!tvg__spd9_cholesky(A, L))
        return 0;
    for (i = 0; i < 9; i++)
        c += A[10 * i];
    if (!tvg__spd9_smallest(A, L, tol, z, &lambda))
        return 0;
    tau = fmax(TVG__F_DETERMINED * c, planar * lambda);
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            B[9 * i + j] = A[9 * i + j] + c * z[i] * z[j] - (i == j ? tau : 0);
    return tvg__spd9_cholesky(B, L);
}

/* The same from the start z = (1/3, ..., 1/3), to CLEAR_TOL (z is a start or a test's). */
static int eight_point_clear(const double A[81], double planar, double z[9])
{
    int i;
    for (i = 0; i < 9; i++)
        z[i] = 1.0 / 3.0;
    return tvg__f_smallest_clear(A, planar, CLEAR_TOL, z);
}

static int eight_point_eig(const double *p1, const double *p2, size_t n, double c1[2], double *s1,
                           double c2[2], double *s2, double w[9], double Z[81])
{
    double A[81];
    int st = eight_point_matrix(p1, p2, n, c1, s1, c2, s2, A);
    if (st != TVG_OK)
        return st;
    st = tvg__sym9_eig(A, w, Z);
    if (st != TVG_OK)
        return st;
    return (w[8] > 0 && w[1] > TVG__F_DETERMINED * w[8]) ? TVG_OK : TVG_EDEGENERATE;
}

int tvg__fundamental_determined(const double *p1, const double *p2, size_t n)
{
    double c1[2], c2[2], s1, s2, w[9], Z[81];
    return eight_point_eig(p1, p2, n, c1, &s1, c2, &s2, w, Z);
}

/* The nearest rank-2 matrix (Frobenius): t (I - v v^T) with v the right null vector. */
static int svd_truncate(double t[9])
{
    double s[3], vt[9], tv[3];
    int i, j, st = tvg__svd_small(t, 3, 3, s, vt);
    if (st != TVG_OK)
        return st;
    for (i = 0; i < 3; i++)
        tv[i] = t[3 * i] * vt[6] + t[3 * i + 1] * vt[7] + t[3 * i + 2] * vt[8];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] -= tv[i] * vt[6 + j];
    return TVG_OK;
}

/* svd_truncate for t of rank 2 to rounding without the SVD: t's cofactor matrix is then
   s1 s2 u3 v3^T up to rounding, so its row of largest norm is v3 with the accuracy of the SVD's
   (eps s1 / s2 either way). 0 where that row is not clearly nonzero (s2 small): the SVD then. */
#define NULL_ROW_MIN 1e-6
static int null_row_truncate(double t[9])
{
    double c[9], tv[3], best = 0, r;
    int i, j, k = 0;
    tvg__cofactor3(t, c);
    for (i = 0; i < 3; i++) {
        r = c[3 * i] * c[3 * i] + c[3 * i + 1] * c[3 * i + 1] + c[3 * i + 2] * c[3 * i + 2];
        if (r > best) {
            best = r;
            k = i;
        }
    }
    if (!(best >= NULL_ROW_MIN * NULL_ROW_MIN) || !isfinite(best))
        return 0;
    r = 1.0 / sqrt(best);
    for (i = 0; i < 3; i++)
        c[i] = c[3 * k + i] * r;
    for (i = 0; i < 3; i++)
        tv[i] = t[3 * i] * c[0] + t[3 * i + 1] * c[1] + t[3 * i + 2] * c[2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            t[3 * i + j] -= tv[i] * c[j];
    return 1;
}

/* Pixel F by the 8-point algorithm: the smallest eigenvector of A, rank 2 by SVD truncation,
   then F = T2^T F T1; w gets the eigenvalues of A (ascending). */
/* F = T2^T G T1: the pixel F of G for the Hartley-normalised points. */
static void hartley_to_pixels(const double G[9], const double c1[2], double s1, const double c2[2],
                              double s2, double F[9])
{
    double T1[9], T2[9], tmp[9];
    int i, j;
    memset(T1, 0, sizeof T1);
    T1[0] = T1[4] = s1;
    T1[2] = -s1 * c1[0];
    T1[5] = -s1 * c1[1];
    T1[8] = 1;
    memset(T2, 0, sizeof T2);
    T2[0] = T2[4] = s2;
    T2[2] = -s2 * c2[0];
    T2[5] = -s2 * c2[1];
    T2[8] = 1;
    tvg__matmul(G, T1, 3, 3, 3, tmp);
    for (i = 0; i < 3; i++) /* F = T2^T tmp */
        for (j = 0; j < 3; j++)
            F[3 * i + j] = T2[i] * tmp[j] + T2[3 + i] * tmp[3 + j] + T2[6 + i] * tmp[6 + j];
}

static int eight_point(const double *p1, const double *p2, size_t n, double F[9], double w[9])
{
    double c1[2], c2[2], s1, s2, Z[81], G[9];
    int st = eight_point_eig(p1, p2, n, c1, &s1, c2, &s2, w, Z);
    if (st != TVG_OK)
        return st;
    memcpy(G, Z, sizeof G);
    st = svd_truncate(G);
    if (st != TVG_OK)
        return st;
    hartley_to_pixels(G, c1, s1, c2, s2, F);
    tvg__fundamental_canonical(F);
    return tvg__all_finite(F, 9) ? TVG_OK : TVG_EDEGENERATE;
}

/* The determinacy test of the 8-point algorithm and its unconstrained estimate as a unit
   normalised theta (start), near the LS solution. */
static int eight_point_start(const double *p1, const double *p2, size_t n, double f0,
                             double start[9])
{
    double c1[2], c2[2], s1, s2, w[9], Z[81], F[9], A[81];
    int st = eight_point_matrix(p1, p2, n, c1, &s1, c2, &s2, A);
    if (st != TVG_OK)
        return st;
    if (!eight_point_clear(A, 0, Z)) {
        st = tvg__sym9_eig(A, w, Z);
        if (st != TVG_OK)
            return st;
        if (!(w[8] > 0 && w[1] > TVG__F_DETERMINED * w[8]))
            return TVG_EDEGENERATE;
    }
    hartley_to_pixels(Z, c1, s1, c2, s2, F);
    if (!tvg__f_to_normalised(F, f0, start))
        memset(start, 0, 9 * sizeof *start); /* no start: M's eigen-decomposition then */
    tvg__unit_norm(start, 9);
    return TVG_OK;
}

/* ---- LS, Taubin, HyperLS in f0-normalised coordinates ---------------------------------------- */

void tvg__v0_kron(const double S2[9], const double S1[9], double V[81])
{
    int i, j, k, l;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                for (l = 0; l < 3; l++)
                    V[9 * (3 * i + j) + 3 * k + l] = (j == l && j < 2 ? S2[3 * i + k] : 0) +
                                                     (i == k && i < 2 ? S1[3 * j + l] : 0);
}

/* M = (1/n) sum xi xi^T and the mean second moments S1, S2 of u1, u2 (M's entries at u2's or
   u1's monomial 1). */
static void first_moments(const double *p1, const double *p2, size_t n, double f0, double M[81],
                          double S1[9], double S2[9])
{
    mono_acc acc;
    const double s = 1.0 / f0;
    size_t a;
    int i;
    mono_init(&acc);
    for (a = 0; a < n; a++)
        mono_add(&acc, p1[2 * a] * s, p1[2 * a + 1] * s, p2[2 * a] * s, p2[2 * a + 1] * s, 1.0);
    mono_expand(&acc, 1.0 / (double)n, M);
    for (i = 0; i < 9; i++) {
        S1[i] = M[9 * (6 + i / 3) + 6 + i % 3]; /* u2 = (.., .., 1) row block 2, column block 2 */
        S2[i] = M[9 * (3 * (i / 3) + 2) + 3 * (i % 3) + 2];
    }
}

/* The 3x3 partial traces of G over the P factor: tr(G V0[xi]) = u2^T A2 u2 + u1^T A1 u1. */
static void partial_traces(const double G[81], double A2[9], double A1[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++) {
            A2[3 * i + k] = A1[3 * i + k] = 0;
            for (j = 0; j < 2; j++) {
                A2[3 * i + k] += G[9 * (3 * i + j) + 3 * k + j];
                A1[3 * i + k] += G[9 * (3 * j + i) + 3 * j + k];
            }
        }
}

/* tvg__unit_norm of a 9-vector by one division and nine products (the iterations' steps). */
static double unit9(double v[9])
{
    double s = 0, r;
    int i;
    for (i = 0; i < 9; i++)
        s += v[i] * v[i];
    s = sqrt(s);
    if (!(s > 0) || !isfinite(s))
        return 0;
    r = 1.0 / s;
    for (i = 0; i < 9; i++)
        v[i] *= r;
    return s;
}

/* N theta = mu M theta for the largest |mu| (Taubin, HyperLS: M theta = lambda N theta for the
   smallest |lambda|) by power iteration on M^-1 N, with M^-1 from its eigenpairs w, Z: the wanted
   |mu| is of order 1 / sigma^2 and the next of order 1, so the iteration converges in a few
   steps from the LS solution t (in place), and with no Cholesky factor of the nearly singular M
   (dsygv's loses up to half the digits on nearly exact data). Returns 1 once converged, 0 when
   it did not within GEN_MAX_STEPS. */
static int power_generalised(const double N[81], const double w[9], const double Z[81],
                             const double *L, double t[9])
{
    int it, i, j;
    for (it = 0; it < GEN_MAX_STEPS; it++) {
        double Nt[9], c[9], y[9], dot = 0, d2 = 0;
        for (i = 0; i < 9; i++) {
            Nt[i] = 0;
            for (j = 0; j < 9; j++)
                Nt[i] += N[9 * i + j] * t[j];
        }
        if (L)
            tvg__spd9_solve(L, Nt, y);
        else {
            for (i = 0; i < 9; i++) { /* c = W^-1 Z^T N t */
                c[i] = 0;
                for (j = 0; j < 9; j++)
                    c[i] += Z[9 * i + j] * Nt[j];
                c[i] /= w[i];
            }
            for (j = 0; j < 9; j++) {
                y[j] = 0;
                for (i = 0; i < 9; i++)
                    y[j] += Z[9 * i + j] * c[i];
            }
        }
        if (unit9(y) == 0)
            return 0;
        for (i = 0; i < 9; i++)
            dot += y[i] * t[i];
        for (i = 0; i < 9; i++) {
            const double v = dot < 0 ? -y[i] : y[i];
            d2 += (v - t[i]) * (v - t[i]);
            t[i] = v;
        }
        if (d2 <= GEN_TOL * GEN_TOL)
            return 1;
    }
    return 0;
}

/* M's smallest eigenpair (lambda, z) and, for HYPERLS, G = M^-_8, without an eigen-decomposition:
   inverse iteration from start (the 8-point estimate, near z) on M's Cholesky factor L. 0 where
   that does not apply (M not numerically positive definite, the iteration unsettled, or lambda
   small enough for the exact-data test below, which the eigenvalues then decide). */
static int moments_by_cholesky(const double M[81], const double start[9], int method, double L[81],
                               double z[9], double G[81])
{
    double lambda, trace = 0;
    int i;
    if (!tvg__spd9_cholesky(M, L))
        return 0;
    memcpy(z, start, 9 * sizeof *z);
    if (!tvg__spd9_smallest(M, L, EIG_TOL, z, &lambda))
        return 0;
    for (i = 0; i < 9; i++)
        trace += M[10 * i];
    if (!(lambda > M_SINGULAR * trace)) /* tr M >= the largest eigenvalue */
        return 0;
    return method != TVG_FUNDAMENTAL_HYPERLS || tvg__spd9_pinv_deflated(M, z, lambda, G);
}

/* Unconstrained unit theta by LS, TAUBIN or HYPERLS; start (unit normalised theta near the LS
   solution; zero for none) lets it do without an eigen-decomposition of M. Mout (or NULL) gets
   the mean moment matrix M. */
static int algebraic(const double *p1, const double *p2, size_t n, double f0, int method,
                     const double *start, double t[9], double *Mout)
{
    double M[81], S1[9], S2[9], N[81], w[9], Z[81], G[81], C[81], L[81], A2[9], A1[9];
    const double *chol = L;
    tvg__fmoments mo;
    int st, i;
    if (method == TVG_FUNDAMENTAL_HYPERLS) { /* the one pass over the pairs */
        tvg__fmoments_accumulate(p1, p2, n, f0, &mo);
        tvg__fmoments_first(&mo, M, S1, S2);
    } else
        first_moments(p1, p2, n, f0, M, S1, S2);
    if (Mout)
        memcpy(Mout, M, sizeof M);
    if (n > 8 && moments_by_cholesky(M, start, method, L, t, G)) {
        if (method == TVG_FUNDAMENTAL_LS)
            return TVG_OK;
    } else {
        chol = NULL;
        st = tvg__sym9_eig(M, w, Z);
        if (st != TVG_OK)
            return st;
        memcpy(t, Z, 9 * sizeof *t); /* LS */
        if (method == TVG_FUNDAMENTAL_LS || n <= 8 || w[0] <= M_SINGULAR * w[8])
            return TVG_OK; /* eight pairs or exact data: the null vector of M, for every method */
        if (method == TVG_FUNDAMENTAL_HYPERLS)
            tvg__sym9_pinv(w, Z, 1, G);
    }
    tvg__v0_kron(S2, S1, N);
    if (method == TVG_FUNDAMENTAL_HYPERLS) {
        partial_traces(G, A2, A1);
        tvg__fmoments_bracket(&mo, G, A2, A1, C);
        for (i = 0; i < 81; i++)
            N[i] -= C[i] / ((double)n * (double)n);
    }
    memcpy(C, t, 9 * sizeof *t); /* the LS solution, should the iteration fail */
    if (power_generalised(N, w, Z, chol, t))
        return TVG_OK;
    if (tvg__sygv9_largest(N, M, t) != TVG_OK && tvg__ggev9_smallest(M, N, t) != TVG_OK)
        memcpy(t, C, 9 * sizeof *t);
    return TVG_OK;
}

/* ---- the optimal rank-2 correction ----------------------------------------------------------- */

/* (theta, V0[xi] theta) = |P F u1|^2 + |P F^T u2|^2 for the 3x3 F of theta. */
static double v0_form(const double t[9], const double u1[2], const double u2[2])
{
    const double a0 = t[0] * u1[0] + t[1] * u1[1] + t[2], a1 = t[3] * u1[0] + t[4] * u1[1] + t[5];
    const double b0 = t[0] * u2[0] + t[3] * u2[1] + t[6], b1 = t[1] * u2[0] + t[4] * u2[1] + t[7];
    return a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
}

/* B = P A P, P = I - t t^T (t unit). */
static void project_both(const double A[81], const double t[9], double B[81])
{
    double At[9], tAt = 0;
    int i, j;
    for (i = 0; i < 9; i++) {
        double s = 0;
        for (j = 0; j < 9; j++)
            s += A[9 * i + j] * t[j];
        At[i] = s;
        tAt += s * t[i];
    }
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            B[9 * i + j] = A[9 * i + j] - At[i] * t[j] - t[i] * At[j] + tAt * t[i] * t[j];
}

void tvg__fundamental_weighted_m(const double *p1, const double *p2, size_t n, double f0,
                                 const double t[9], double Mw[81])
{
    mono_acc acc;
    const double s = 1.0 / f0;
    size_t a;
    mono_init(&acc);
    for (a = 0; a < n; a++) {
        const double u1[2] = {p1[2 * a] * s, p1[2 * a + 1] * s};
        const double u2[2] = {p2[2 * a] * s, p2[2 * a + 1] * s};
        const double g = v0_form(t, u1, u2);
        if (g > 0)
            mono_add(&acc, u1[0], u1[1], u2[0], u2[1], 1.0 / g);
    }
    mono_expand(&acc, 1.0 / (double)n, Mw);
}

/* G = (Mw)^-_8, *has_g = 0 when Mw's second smallest eigenvalue is not positive. The smallest
   eigenvector of Mw is close to t, so that inverse iteration from t finds it in a few steps and
   the deflated inverse gives G without an eigen-decomposition; the LAPACK one where Mw is not
   positive definite or the iteration does not settle. */
static int weighted_pinv(const double Mw[81], const double t[9], double G[81], int *has_g)
{
    double L[81], z[9], lambda, w[9], Z[81];
    int st;
    memcpy(z, t, sizeof z);
    if (tvg__spd9_cholesky(Mw, L) && tvg__spd9_smallest(Mw, L, EIG_TOL, z, &lambda) &&
        tvg__spd9_pinv_deflated(Mw, z, lambda, G)) {
        *has_g = 1;
        return TVG_OK;
    }
    st = tvg__sym9_eig(Mw, w, Z);
    if (st != TVG_OK)
        return st;
    *has_g = w[1] > 0;
    if (*has_g)
        tvg__sym9_pinv(w, Z, 1, G);
    return TVG_OK;
}

/* theta <- N[theta - (theta_dag, theta) V theta_dag / (3 (theta_dag, V theta_dag))], V <- P V P,
   with V = P (Mw)^-_8 P the first-order covariance of the unconstrained theta (up to scale), until
   det theta vanishes to rounding; then exactly rank 2 by SVD truncation. */
static int rank2_correct(const double *p1, const double *p2, size_t n, double f0, double t[9])
{
    double Mw[81], G[81], V[81], Vn[81];
    int st, k, i, j, has_g, rank2 = 0;
    tvg__fundamental_weighted_m(p1, p2, n, f0, t, Mw);
    st = weighted_pinv(Mw, t, G, &has_g);
    if (st != TVG_OK)
        return st;
    if (has_g) {
        project_both(G, t, V);
        for (k = 0; k < RANK2_MAX_STEPS; k++) {
            double c[9], Vc[9], det3 = 0, cVc = 0;
            tvg__cofactor3(t, c);
            for (i = 0; i < 9; i++) {
                double s = 0;
                for (j = 0; j < 9; j++)
                    s += V[9 * i + j] * c[j];
                Vc[i] = s;
                det3 += c[i] * t[i];
                cVc += c[i] * s;
            }
            rank2 = fabs(det3) <= RANK2_DET_TOL;
            if (rank2 || !(cVc > 0))
                break;
            for (i = 0; i < 9; i++)
                t[i] -= det3 * Vc[i] / (3 * cVc);
            if (unit9(t) == 0)
                return TVG_EDEGENERATE;
            project_both(V, t, Vn);
            memcpy(V, Vn, sizeof V);
        }
    }
    if (!rank2 || !null_row_truncate(t)) {
        st = svd_truncate(t);
        if (st != TVG_OK)
            return st;
    }
    return tvg__unit_norm(t, 9) > 0 ? TVG_OK : TVG_EDEGENERATE;
}

/* ---- the choice of method -------------------------------------------------------------------- */

/* Pairs are nearly explained by one homography when the third smallest eigenvalue of the 8-point
   matrix is below this multiple of the smallest (measured, n = 100: 2-16 in the shallow scene of
   SPEC section 8 at sigma 0.5-2 px, 20-4000 in the forward and converging ones). J then has
   several minima, one per valley of the epipole, and the algebraic starts all fall into one. */
#define NEAR_PLANAR 25.0
/* The starts of ML: the algebraic ones and those of the epipole search (src/fepipole.c). */
#define ML_STARTS (3 + TVG__EPIPOLE_STARTS)

/* The starts of ML (unit normalised rank-2 theta): HyperLS + correction; when the pairs are
   nearly explained by one homography (where J has several minima) also HyperLS + SVD truncation,
   the 8-point estimate and the epipole starts. *count gets their number. Away from that case the
   other starts were measured to reach the same minimum (SPEC section 8 scenes, 600 trials). The
   8-point matrix makes the determinacy and near-planarity tests (by eight_point_clear where it
   is clear, by its eigenvalues otherwise). q: the pairs normalised, for the epipole search. */
static int ml_starts(const double *p1, const double *p2, const double *q, size_t n, double f0,
                     double starts[9 * ML_STARTS], int *count)
{
    double F8[9], w[9], t8[9], A[81], M[81], c1[2], c2[2], s1, s2;
    int st = eight_point_matrix(p1, p2, n, c1, &s1, c2, &s2, A), clear;
    if (st != TVG_OK)
        return st;
    clear = eight_point_clear(A, NEAR_PLANAR, t8); /* determined and not near-planar */
    if (clear)
        hartley_to_pixels(t8, c1, s1, c2, s2, F8);
    else
        st = eight_point(p1, p2, n, F8, w);
    if (st == TVG_OK) {
        if (!tvg__f_to_normalised(F8, f0, t8))
            memset(t8, 0, sizeof t8); /* no start: M's eigen-decomposition then */
        tvg__unit_norm(t8, 9);
        st = algebraic(p1, p2, n, f0, TVG_FUNDAMENTAL_HYPERLS, t8, starts, M);
    }
    if (st != TVG_OK)
        return st;
    memcpy(starts + 9, starts, 9 * sizeof *starts);
    st = rank2_correct(p1, p2, n, f0, starts);
    *count = 1;
    if (clear)
        return st;
    if (st != TVG_OK || !(w[2] < NEAR_PLANAR * w[0]))
        return st;
    st = svd_truncate(starts + 9);
    if (st != TVG_OK)
        return st;
    tvg__unit_norm(starts + 9, 9);
    if (!tvg__f_to_normalised(F8, f0, starts + 18))
        return TVG_EDEGENERATE;
    *count = ML_STARTS;
    return tvg__epipole_starts(q, n, M, starts, starts + 27);
}

/* The sum of squared Sampson distances of the pixel F, pixels^2. */
static double pixel_cost(const double *p1, const double *p2, size_t n, const double F[9])
{
    double J = 0;
    size_t a;
    for (a = 0; a < n; a++)
        J += tvg__fundamental_sampson2(F, p1 + 2 * a, p2 + 2 * a);
    return J;
}

/* ML from its starts; the pairs normalised once, for the epipole search and ML's passes. */
static int estimate_ml(const double *p1, const double *p2, size_t n, const tvg__fopt *o,
                       double t[9], int *iters)
{
    double starts[9 * ML_STARTS], small[4 * TVG__ML_SMALL_PAIRS];
    double *q = tvg__fundamental_ml_pairs(p1, p2, n, o->f0, small);
    int st, count = 0;
    if (!q)
        return TVG_ENOMEM;
    st = ml_starts(p1, p2, q, n, o->f0, starts, &count);
    if (st == TVG_OK)
        st = tvg__fundamental_ml(q, n, o->max_iter, o->tol, starts, count, t, iters);
    if (q != small)
        free(q);
    return st;
}

static int estimate_normalised(const double *p1, const double *p2, size_t n, int method,
                               const tvg__fopt *o, double t[9], int *iters)
{
    double start[9];
    int st;
    if (method == TVG_FUNDAMENTAL_ML)
        return estimate_ml(p1, p2, n, o, t, iters);
    st = eight_point_start(p1, p2, n, o->f0, start);
    if (st == TVG_OK)
        st = algebraic(p1, p2, n, o->f0, method, start, t, NULL);
    if (st == TVG_OK)
        st = rank2_correct(p1, p2, n, o->f0, t);
    return st;
}

int tvg__fundamental_fit(const double *p1, const double *p2, size_t n, int method,
                         const tvg__fopt *o, double F[9], int *iterations, double *cost)
{
    double t[9], Fp[9];
    int st, iters = 0;
    if (method == TVG_FUNDAMENTAL_8POINT) {
        double w[9];
        st = eight_point(p1, p2, n, Fp, w);
    } else {
        st = estimate_normalised(p1, p2, n, method, o, t, &iters);
        if ((st == TVG_OK || st == TVG_ENOCONVERGE) && !tvg__f_to_pixels(t, o->f0, Fp))
            st = TVG_EDEGENERATE;
    }
    if (st != TVG_OK && st != TVG_ENOCONVERGE)
        return st;
    memcpy(F, Fp, sizeof Fp);
    if (iterations)
        *iterations = iters;
    if (cost)
        *cost = pixel_cost(p1, p2, n, Fp);
    return st;
}
