/* SPDX-License-Identifier: MIT */
/* The quick 8-point fit (Hartley, "In defense of the eight-point algorithm", PAMI 1997) of the
   local optimisation: A = sum r r^T, r = u2 (x) u1 of the normalised points, and its smallest
   eigenvector by inverse iteration from the starting model. The start is the model whose inliers
   are fitted, already close to the fit, so that the iteration converges in a few steps at the
   ratio of A's two smallest eigenvalues; a LAPACK eigen-decomposition of A cost more than the
   pass over the points for the few hundred points of a typical consensus. */
#include <math.h>
#include <string.h>

#include "avx2.h"
#include "fmatrix.h"
#include "fquick.h"
#include "linalg.h"
#include "simd.h"
#include "small.h"
#include "tvg.h"
#include "validate.h"

#if TVG__AVX2_BUILD
#  include <immintrin.h>
#endif

/* Inverse iteration stops once a step moves the eigenvector by at most this: the eigenvector is
   the fit itself here, not only a start, so to rounding. */
#define EIG_TOL 1e-15

/* Hartley's normalisation x' = s (x - c) of each image. */
typedef struct normaliser {
    double c1[2], s1, c2[2], s2;
} normaliser;

/* The first `limit` flagged points into pick; returns how many. One scan of the mask, whose
   unpredictable branch cost more than the arithmetic when each pass below scanned it, and
   without a branch: every index is written, and the next overwrites it unless it is flagged
   (m < limit and m <= i < n, so every write is within pick's min(n, limit)). */
static size_t picked(const unsigned char *mask, size_t n, size_t limit, size_t *pick)
{
    size_t i, m = 0;
    for (i = 0; i < n && m < limit; i++) {
        pick[m] = i;
        m += mask[i] != 0;
    }
    return m;
}

#if TVG__AVX2_BUILD
/* The sums of normalisation's distances from the centroids over the first m - m % 4 points, four
   square roots at a time (AVX2) added one by one in order: the same sums. Returns the points
   summed. */
__attribute__((target("avx2"))) static size_t distances_avx2(const normaliser *q, const double *x1,
                                                             const double *x2, const size_t *pick,
                                                             size_t m, double *d1, double *d2)
{
    const __m256d c1x = _mm256_set1_pd(q->c1[0]), c1y = _mm256_set1_pd(q->c1[1]);
    const __m256d c2x = _mm256_set1_pd(q->c2[0]), c2y = _mm256_set1_pd(q->c2[1]);
    double r1[4], r2[4];
    size_t k;
    int j;
    for (k = 0; k + 4 <= m; k += 4) {
        const size_t *p = pick + k;
        const __m256d a = _mm256_set_pd(x1[2 * p[3]], x1[2 * p[2]], x1[2 * p[1]], x1[2 * p[0]]) -
                          c1x;
        const __m256d b = _mm256_set_pd(x1[2 * p[3] + 1], x1[2 * p[2] + 1], x1[2 * p[1] + 1],
                                        x1[2 * p[0] + 1]) -
                          c1y;
        const __m256d c = _mm256_set_pd(x2[2 * p[3]], x2[2 * p[2]], x2[2 * p[1]], x2[2 * p[0]]) -
                          c2x;
        const __m256d d = _mm256_set_pd(x2[2 * p[3] + 1], x2[2 * p[2] + 1], x2[2 * p[1] + 1],
                                        x2[2 * p[0] + 1]) -
                          c2y;
        _mm256_storeu_pd(r1, _mm256_sqrt_pd(a * a + b * b));
        _mm256_storeu_pd(r2, _mm256_sqrt_pd(c * c + d * d));
        for (j = 0; j < 4; j++) {
            *d1 += r1[j];
            *d2 += r2[j];
        }
    }
    return k;
}
#endif

/* Hartley's normalisation of the m points pick (centroid c, scale s: mean distance sqrt(2) from
   c), as the 8-point algorithm's of OpenCV and of src/fmatrix.c; 1, or 0 when the points of an
   image coincide. One normalisation of all the points for every fit saved two passes but changed
   the search's course: with every inlier fitted, over seeds 0-39 of the demo's pairs, 279 right
   runs and 6 wrong against 283 and 6 with this one (run for run those of the LAPACK 8-point). */
static int normalisation(const double *x1, const double *x2, const size_t *pick, size_t m,
                         normaliser *q)
{
    double s1[2] = {0, 0}, s2[2] = {0, 0}, d1 = 0, d2 = 0;
    size_t k;
    for (k = 0; k < m; k++) {
        const size_t i = pick[k];
        s1[0] += x1[2 * i];
        s1[1] += x1[2 * i + 1];
        s2[0] += x2[2 * i];
        s2[1] += x2[2 * i + 1];
    }
    q->c1[0] = s1[0] / (double)m;
    q->c1[1] = s1[1] / (double)m;
    q->c2[0] = s2[0] / (double)m;
    q->c2[1] = s2[1] / (double)m;
    k = 0;
#if TVG__AVX2_BUILD
    if (tvg__avx2_runs())
        k = distances_avx2(q, x1, x2, pick, m, &d1, &d2);
#endif
    for (; k < m; k++) {
        const size_t i = pick[k];
        const double a = x1[2 * i] - q->c1[0], b = x1[2 * i + 1] - q->c1[1];
        const double c = x2[2 * i] - q->c2[0], d = x2[2 * i + 1] - q->c2[1];
        d1 += sqrt(a * a + b * b);
        d2 += sqrt(c * c + d * d);
    }
    q->s1 = sqrt(2.0) * (double)m / d1;
    q->s2 = sqrt(2.0) * (double)m / d2;
    return isfinite(q->s1) && isfinite(q->s2) && d1 > 0 && d2 > 0;
}

/* The moments of the first m - m % 4 points in lanes, each lane summing every fourth point
   (src/fquick_kernel.h: the same sums with AVX2 and without; the products of a point written as
   scalars and read back as vectors by tvg__add_products9 stalled on store forwarding). */
#define FQ_GROUP 4
#define KFN(name) name##_base
#include "fquick_kernel.h"
#undef KFN
#if TVG__AVX2_BUILD
static size_t moments_lanes_avx2(const normaliser *q, const double *x1, const double *x2,
                                 const size_t *pick, size_t m, double sums[44]);
#endif

/* A (full 9x9) of the m points pick. */
static void moments(const normaliser *q, const double *x1, const double *x2, const size_t *pick,
                    size_t m, double A[81])
{
    double r[TVG__BLOCK * 9], sums[44];
    size_t k;
    int nb = 0, j, l, h;
    memset(A, 0, 81 * sizeof *A);
#if TVG__AVX2_BUILD
    k = tvg__avx2_runs() ? moments_lanes_avx2(q, x1, x2, pick, m, sums)
                         : moments_lanes_base(q, x1, x2, pick, m, sums);
#else
    k = moments_lanes_base(q, x1, x2, pick, m, sums);
#endif
    for (j = 0, h = 0; j < 8; j++)
        for (l = j; l < 9; l++)
            A[9 * j + l] = sums[h++];
    A[80] = (double)k; /* sum of v[8] v[8] = 1 */
    for (; k < m; k++) {
        const size_t i = pick[k];
        double *v = r + 9 * nb;
        const double a = (x1[2 * i] - q->c1[0]) * q->s1, b = (x1[2 * i + 1] - q->c1[1]) * q->s1;
        const double c = (x2[2 * i] - q->c2[0]) * q->s2, d = (x2[2 * i + 1] - q->c2[1]) * q->s2;
        v[0] = c * a, v[1] = c * b, v[2] = c, v[3] = d * a, v[4] = d * b, v[5] = d;
        v[6] = a, v[7] = b, v[8] = 1;
        if (++nb == TVG__BLOCK) {
            tvg__add_products9(A, r, r, nb);
            nb = 0;
        }
    }
    if (nb > 0)
        tvg__add_products9(A, r, r, nb);
    for (j = 0; j < 9; j++)
        for (l = j + 1; l < 9; l++)
            A[9 * l + j] = A[9 * j + l];
}

/* G = T2^-T F T1^-1: F in the normalised coordinates x' = T x (T = [s 0 -s c; 0 s -s c; 0 0 1]). */
static void to_hartley(const normaliser *q, const double F[9], double G[9])
{
    double M[9];
    int i;
    for (i = 0; i < 3; i++) { /* M = F T1^-1 */
        M[3 * i] = F[3 * i] / q->s1;
        M[3 * i + 1] = F[3 * i + 1] / q->s1;
        M[3 * i + 2] = F[3 * i] * q->c1[0] + F[3 * i + 1] * q->c1[1] + F[3 * i + 2];
    }
    for (i = 0; i < 3; i++) { /* G = T2^-T M */
        G[i] = M[i] / q->s2;
        G[3 + i] = M[3 + i] / q->s2;
        G[6 + i] = q->c2[0] * M[i] + q->c2[1] * M[3 + i] + M[6 + i];
    }
}

/* F = T2^T G T1. */
static void from_hartley(const normaliser *q, const double G[9], double F[9])
{
    double M[9];
    int i;
    for (i = 0; i < 3; i++) { /* M = G T1 */
        M[3 * i] = q->s1 * G[3 * i];
        M[3 * i + 1] = q->s1 * G[3 * i + 1];
        M[3 * i + 2] = G[3 * i + 2] - q->s1 * (q->c1[0] * G[3 * i] + q->c1[1] * G[3 * i + 1]);
    }
    for (i = 0; i < 3; i++) { /* F = T2^T M */
        F[i] = q->s2 * M[i];
        F[3 + i] = q->s2 * M[3 + i];
        F[6 + i] = M[6 + i] - q->s2 * (q->c2[0] * M[i] + q->c2[1] * M[3 + i]);
    }
}

/* The nearest rank-2 G (Frobenius): G (I - v v^T) for the eigenvector v of the smallest eigenvalue
   of G^T G. The rank matters even for a quick fit: with a dominant plane the unconstrained fit of
   the plane and a few matches off it is a rank-3 matrix that explains both without a common
   epipole, and its consensus beat the true F's on 4 of the demo's stereo pairs (refits 165-195 px
   off the true F). */
static void rank2(double G[9])
{
    double S[9], d[3], e[9], v[3], Gv[3];
    int i, j, k, lo = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            S[3 * i + j] = G[i] * G[j] + G[3 + i] * G[3 + j] + G[6 + i] * G[6 + j];
    tvg__jacobi3(S, d, e);
    for (k = 1; k < 3; k++)
        lo = d[k] < d[lo] ? k : lo;
    for (i = 0; i < 3; i++)
        v[i] = e[3 * i + lo];
    for (i = 0; i < 3; i++)
        Gv[i] = G[3 * i] * v[0] + G[3 * i + 1] * v[1] + G[3 * i + 2] * v[2];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] -= Gv[i] * v[j];
}

int tvg__fquick_fit(const double *x1, const double *x2, size_t n, const unsigned char *mask,
                    size_t limit, size_t *pick, double F[9])
{
    normaliser nq;
    const normaliser *q = &nq;
    double A[81], z[9];
    const size_t m = picked(mask, n, limit, pick);
    int i;
    if (m < 8 || !normalisation(x1, x2, pick, m, &nq))
        return TVG_EDEGENERATE;
    moments(q, x1, x2, pick, m, A);
    to_hartley(q, F, z);
    if (!(tvg__unit_norm(z, 9) > 0))
        for (i = 0; i < 9; i++)
            z[i] = 1.0 / 3.0;
    if (!tvg__f_smallest_clear(A, 0, EIG_TOL, z)) { /* the test of TVG__F_DETERMINED */
        double w[9], Z[81];
        const int st = tvg__sym9_eig(A, w, Z);
        if (st != TVG_OK)
            return st;
        if (!(w[8] > 0 && w[1] > TVG__F_DETERMINED * w[8]))
            return TVG_EDEGENERATE;
        memcpy(z, Z, sizeof z);
    }
    rank2(z);
    from_hartley(q, z, F);
    return tvg__unit_norm(F, 9) > 0 && tvg__all_finite(F, 9) ? TVG_OK : TVG_EDEGENERATE;
}

#if TVG__AVX2_BUILD
/* ---- four lanes with AVX2 (after everything else: the region renames tvg__vec) ------------- */
#  include "avx2_begin.h"
#  define KFN(name) name##_avx2
#  include "fquick_kernel.h"
#  undef KFN
#  include "avx2_end.h"
#endif
