/* SPDX-License-Identifier: MIT */
/* The LAPACKE calls. Column-major layout everywhere (row-major would make LAPACKE transpose into
   malloc'd copies), the _work variants with stack workspaces for the fixed 9x9 problems, and
   arguments validated before the call so that LAPACKE_xerbla never prints. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "tvg.h"
#include "validate.h"

#define N9 9
#define LWORK 1024
#define LIWORK 128

static void normalise9(double h[9])
{
    double s = 0;
    int i;
    for (i = 0; i < N9; i++)
        s += h[i] * h[i];
    s = 1.0 / sqrt(s);
    for (i = 0; i < N9; i++)
        h[i] *= s;
}

/* LAPACK routines may loop without end on NaN or infinite input (seen in fuzzing): every wrapper
   refuses such a matrix. It arises only from data so large that the arithmetic overflowed. */
#define REQUIRE_FINITE(a, count)                                                                   \
  do {                                                                                             \
    if (!tvg__all_finite((a), (count)))                                                            \
      return TVG_EINVAL;                                                                           \
  } while (0)

int tvg__sym9_eig(const double A[81], double w[9], double Z[81])
{
    double a[81] TVG__ALIGN64;
    double work[LWORK] TVG__ALIGN64;
    lapack_int iwork[LIWORK] TVG__ALIGN64;
    lapack_int isuppz[2 * N9] TVG__ALIGN64;
    lapack_int m = 0, info;
    double wl[N9] TVG__ALIGN64;
    double zl[81] TVG__ALIGN64;
    REQUIRE_FINITE(A, 81);
    memcpy(a, A, sizeof a);
    info = LAPACKE_dsyevr_work(LAPACK_COL_MAJOR, 'V', 'A', 'U', N9, a, N9, 0.0, 0.0, 0, 0, 0.0, &m,
                               wl, zl, N9, isuppz, work, LWORK, iwork, LIWORK);
    if (info != 0 || m != N9)
        return TVG_ELAPACK;
    memcpy(w, wl, sizeof wl);
    memcpy(Z, zl, sizeof zl);
    return TVG_OK;
}

int tvg__sym9_smallest(const double A[81], double *lambda, double z[9])
{
    double a[81] TVG__ALIGN64;
    double w[N9] TVG__ALIGN64;
    double work[LWORK] TVG__ALIGN64;
    lapack_int iwork[LIWORK] TVG__ALIGN64;
    lapack_int isuppz[2] TVG__ALIGN64;
    lapack_int m = 0, info;
    double zl[N9] TVG__ALIGN64;
    REQUIRE_FINITE(A, 81);
    memcpy(a, A, sizeof a);
    info = LAPACKE_dsyevr_work(LAPACK_COL_MAJOR, 'V', 'I', 'U', N9, a, N9, 0.0, 0.0, 1, 1, 0.0, &m,
                               w, zl, N9, isuppz, work, LWORK, iwork, LIWORK);
    if (info != 0 || m != 1)
        return TVG_ELAPACK;
    memcpy(z, zl, sizeof zl);
    if (lambda)
        *lambda = w[0];
    normalise9(z);
    return TVG_OK;
}

int tvg__sygv9_largest(const double N[81], const double M[81], double h[9])
{
    double a[81] TVG__ALIGN64;
    double b[81] TVG__ALIGN64;
    double w[N9] TVG__ALIGN64;
    double work[LWORK] TVG__ALIGN64;
    lapack_int info;
    int j;
    REQUIRE_FINITE(N, 81);
    REQUIRE_FINITE(M, 81);
    memcpy(a, N, sizeof a);
    memcpy(b, M, sizeof b);
    info = LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'V', 'U', N9, a, N9, b, N9, w, work, LWORK);
    if (info != 0)
        return TVG_ELAPACK; /* info > 9: M is not positive definite to rounding */
    j = fabs(w[0]) > fabs(w[N9 - 1]) ? 0 : N9 - 1;
    memcpy(h, a + N9 * j, N9 * sizeof *h);
    normalise9(h);
    return TVG_OK;
}

int tvg__ggev9_smallest(const double M[81], const double N[81], double h[9])
{
    double a[81] TVG__ALIGN64;
    double b[81] TVG__ALIGN64;
    double ar[N9] TVG__ALIGN64;
    double ai[N9] TVG__ALIGN64;
    double be[N9] TVG__ALIGN64;
    double vr[81] TVG__ALIGN64;
    double vl[1] TVG__ALIGN64;
    double work[LWORK] TVG__ALIGN64;
    double best = HUGE_VAL;
    lapack_int info;
    int j, jbest = -1;
    REQUIRE_FINITE(M, 81);
    REQUIRE_FINITE(N, 81);
    memcpy(a, M, sizeof a);
    memcpy(b, N, sizeof b);
    info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', N9, a, N9, b, N9, ar, ai, be, vl, 1, vr,
                              N9, work, LWORK);
    if (info != 0)
        return TVG_ELAPACK;
    /* |lambda| = |alpha| / |beta|, compared without dividing: beta may be 0 (infinite lambda). */
    for (j = 0; j < N9; j++) {
        const double num = hypot(ar[j], ai[j]), den = fabs(be[j]);
        if (ai[j] != 0 || den == 0)
            continue; /* the wanted eigenvalue is real and finite */
        if (jbest < 0 || num < best * den) {
            best = num / den;
            jbest = j;
        }
    }
    if (jbest < 0)
        return TVG_ELAPACK;
    memcpy(h, vr + N9 * jbest, N9 * sizeof *h);
    normalise9(h);
    return TVG_OK;
}

int tvg__svd_smallest_right9(double *A, size_t m, double h[9], double *ratio)
{
    double s[N9] TVG__ALIGN64;
    double vt[81] TVG__ALIGN64;
    double u[1] TVG__ALIGN64;
    double wq, *work;
    void *raw;
    lapack_int info, lwork, lm;
    int i;
    if (m > (size_t)0x7fffffff || !tvg__all_finite(A, 9 * m))
        return TVG_EINVAL;
    lm = (lapack_int)m;
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', lm, N9, A, lm, s, u, 1, vt, N9, &wq, -1);
    if (info != 0)
        return TVG_ELAPACK;
    lwork = (lapack_int)wq;
    raw = malloc((size_t)lwork * sizeof(double) + 64);
    if (!raw)
        return TVG_ENOMEM;
    work = tvg__align64(raw);
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', lm, N9, A, lm, s, u, 1, vt, N9, work,
                               lwork);
    free(raw);
    if (info != 0)
        return TVG_ELAPACK;
    for (i = 0; i < N9; i++)
        h[i] = vt[N9 * i + (N9 - 1)]; /* last row of V^T, column-major */
    normalise9(h);
    /* sigma_8 / sigma_1 (sigma_8 = 0 when fewer than 8 rows) */
    *ratio = m >= 8 && s[0] > 0 ? s[7] / s[0] : 0;
    return TVG_OK;
}

int tvg__svd_small(const double *A, int m, int k, double *s, double *vt)
{
    double a[16] TVG__ALIGN64;
    double v[16] TVG__ALIGN64;
    double u[1] TVG__ALIGN64;
    double work[LWORK] TVG__ALIGN64;
    double sl[4] TVG__ALIGN64;
    lapack_int info;
    int i, j;
    if (m < 1 || k < 1 || m > 4 || k > 4 || !tvg__all_finite(A, (size_t)(m * k)))
        return TVG_EINVAL;
    for (i = 0; i < m; i++)
        for (j = 0; j < k; j++)
            a[i + m * j] = A[k * i + j];
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', m, k, a, m, sl, u, 1, v, k, work, LWORK);
    if (info != 0)
        return TVG_ELAPACK;
    memcpy(s, sl, (size_t)(m < k ? m : k) * sizeof *s);
    for (i = 0; i < k; i++)
        for (j = 0; j < k; j++)
            vt[k * i + j] = v[i + k * j];
    return TVG_OK;
}
