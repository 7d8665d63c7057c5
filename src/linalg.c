/* SPDX-License-Identifier: MIT */
/* The LAPACKE calls. Column-major layout everywhere (row-major would make LAPACKE transpose into
   malloc'd copies), the _work variants with stack workspaces for the fixed 9x9 problems, and
   arguments validated before the call so that LAPACKE_xerbla never prints. Every call goes
   between lapack_enter and lapack_leave, the backend guard. */
#define _GNU_SOURCE /* RTLD_DEFAULT in <dlfcn.h> */
#include <dlfcn.h>
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "tvg.h"
#include "validate.h"

#define N9 9
#define LWORK 1024
#define LIWORK 128

/* The backend guard. An OpenBLAS other than its pthreads build (openblas_get_parallel() 0 for
   the serial build, 2 for OpenMP: not tested here, guarded as a precaution) is taken as unsafe
   for concurrent calls. Debian 12's serial OpenBLAS
   0.3.21 takes its allocation lock in blas_memory_alloc only around the first-call set-up, then
   claims a slot of its buffer pool (test "used", set it) unlocked, so that two threads entering
   at once can get the same buffer and overwrite each other's work in it: dtrsm and dsygst
   returned wrong results (dsygv, which calls both, in about 1 call in 100 when two threads
   called it on different 9x9 problems in a loop). With such a backend every LAPACK call of this
   library holds one mutex; with any other (reference LAPACK, ATLAS, the pthreads OpenBLAS, which
   lock themselves) there is no lock. The backend is looked up once per process, where the
   dynamic linker resolved LAPACK: RTLD_DEFAULT searches the scope of this library, so that it
   also finds an OpenBLAS that came in with libtvg through dlopen(RTLD_LOCAL) (Python's
   ctypes). */
static pthread_once_t guard_once = PTHREAD_ONCE_INIT;
static pthread_mutex_t guard_mutex = PTHREAD_MUTEX_INITIALIZER;
static int guard_needed; /* written once, by detect_unlocked_backend under guard_once */

static void detect_unlocked_backend(void)
{
    int (*get_parallel)(void) = NULL;
    void *sym = dlsym(RTLD_DEFAULT, "openblas_get_parallel");
    memcpy(&get_parallel, &sym, sizeof get_parallel); /* ISO C has no void* to function cast */
    guard_needed = get_parallel != NULL && get_parallel() != 1;
}

static void lapack_enter(void)
{
    pthread_once(&guard_once, detect_unlocked_backend);
    if (guard_needed)
        pthread_mutex_lock(&guard_mutex);
}

static void lapack_leave(void)
{
    if (guard_needed)
        pthread_mutex_unlock(&guard_mutex);
}

int tvg__lapack_serialised(void)
{
    pthread_once(&guard_once, detect_unlocked_backend);
    return guard_needed;
}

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

/* The symmetric 9x9 eigenproblems are solved as dsyevr solves them, Householder reduction to
   tridiagonal form and the MRRR algorithm (dstemr) for the wanted eigenpairs, but on packed
   storage: dsptrd instead of dsytrd, then dopmtr for Q z. dsytrd's unblocked kernel calls dsymv
   once per column, and the pthreads OpenBLAS hands every dsymv, even 9x9, to its thread pool
   (1.5-4 us each, against 50-100 ns for the other backends and for its own dspmv), so that one
   dsyevr took 9-28 us there against 3-4 us for dsptrd + dstemr. The arithmetic is dsyevr's: on
   reference LAPACK the null vectors of noise-free moment matrices came out the same to the last
   bit. */
#define NPACKED (N9 * (N9 + 1) / 2)
#define LWORK_STEMR (18 * N9)
#define LIWORK_STEMR (10 * N9)

/* The upper triangle of the column-major A, packed by columns. */
static void to_packed(const double A[81], double ap[NPACKED])
{
    int i, j, k = 0;
    for (j = 0; j < N9; j++)
        for (i = 0; i <= j; i++)
            ap[k++] = A[i + N9 * j];
}

/* A = Q T Q^T: the diagonal d and off-diagonal e of T, Q as reflectors in ap and tau. */
static int tridiagonalise(const double A[81], double ap[NPACKED], double d[9], double e[9],
                          double tau[9])
{
    lapack_int info;
    to_packed(A, ap);
    lapack_enter();
    info = LAPACKE_dsptrd_work(LAPACK_COL_MAJOR, 'U', N9, ap, d, e, tau);
    lapack_leave();
    e[N9 - 1] = 0; /* dstemr's workspace element */
    return info == 0 ? TVG_OK : TVG_ELAPACK;
}

/* Eigenpairs il..iu (1-based, ascending) of Q T Q^T: w[0 .. iu-il], vectors in the columns of Z
   (9 x (iu-il+1), column-major). d and e are overwritten. */
static int tridiagonal_eig(double d[9], double e[9], const double ap[NPACKED], const double tau[9],
                           int il, int iu, double *w, double *Z)
{
    double work[LWORK_STEMR] TVG__ALIGN64;
    lapack_int iwork[LIWORK_STEMR] TVG__ALIGN64;
    lapack_int isuppz[2 * N9] TVG__ALIGN64;
    const lapack_int nv = iu - il + 1;
    lapack_int m = 0, tryrac = 1, info;
    lapack_enter();
    info = LAPACKE_dstemr_work(LAPACK_COL_MAJOR, 'V', nv == N9 ? 'A' : 'I', N9, d, e, 0.0, 0.0, il,
                               iu, &m, w, Z, N9, nv, isuppz, &tryrac, work, LWORK_STEMR, iwork,
                               LIWORK_STEMR);
    if (info == 0 && m == nv)
        info = LAPACKE_dopmtr_work(LAPACK_COL_MAJOR, 'L', 'U', 'N', N9, nv, ap, tau, Z, N9, work);
    lapack_leave();
    return info == 0 && m == nv ? TVG_OK : TVG_ELAPACK;
}

int tvg__sym9_eig(const double A[81], double w[9], double Z[81])
{
    double ap[NPACKED] TVG__ALIGN64;
    double d[N9] TVG__ALIGN64;
    double e[N9] TVG__ALIGN64;
    double tau[N9] TVG__ALIGN64;
    double wl[N9] TVG__ALIGN64;
    double zl[81] TVG__ALIGN64;
    int st;
    REQUIRE_FINITE(A, 81);
    st = tridiagonalise(A, ap, d, e, tau);
    if (st == TVG_OK)
        st = tridiagonal_eig(d, e, ap, tau, 1, N9, wl, zl);
    if (st != TVG_OK)
        return st;
    memcpy(w, wl, sizeof wl);
    memcpy(Z, zl, sizeof zl);
    return TVG_OK;
}

/* The selected eigenpair of Q T Q^T: the smallest eigenvalue, or the one of largest magnitude.
   Bisection (dstebz) to the absolute accuracy eps * |T| (abstol 0) and inverse iteration
   (dstein), as dspevx does, rather than dstemr: the smallest eigenvalue of FNS's X tends to 0 as
   the iteration converges, and dstemr's bisection to relative accuracy then ran to hundreds of
   steps (dlaebz took 46 % of FNS's time on OpenBLAS's LAPACK). Inverse iteration needs only the
   absolute accuracy to give the vector to full accuracy. */
enum { SMALLEST, LARGEST_MAGNITUDE };

static int tridiagonal_select(const double d[9], const double e[9], const double ap[NPACKED],
                              const double tau[9], int which, double *lambda, double z[9])
{
    double w[2] TVG__ALIGN64;
    double work[5 * N9] TVG__ALIGN64;
    lapack_int iblock[2 * N9] TVG__ALIGN64;
    lapack_int isplit[N9] TVG__ALIGN64;
    lapack_int iwork[5 * N9] TVG__ALIGN64;
    lapack_int ifail[N9] TVG__ALIGN64;
    lapack_int m = 0, mlast = 1, nsplit = 0, info;
    int k = 0;
    lapack_enter();
    info = LAPACKE_dstebz_work('I', 'E', N9, 0.0, 0.0, 1, 1, 0.0, d, e, &m, &nsplit, w, iblock,
                               isplit, work, iwork);
    if (info == 0 && m == 1 && which == LARGEST_MAGNITUDE) {
        info = LAPACKE_dstebz_work('I', 'E', N9, 0.0, 0.0, N9, N9, 0.0, d, e, &mlast, &nsplit,
                                   w + 1, iblock + 1, isplit, work, iwork);
        k = fabs(w[0]) > fabs(w[1]) ? 0 : 1;
    }
    if (info == 0 && m == 1 && mlast == 1)
        info = LAPACKE_dstein_work(LAPACK_COL_MAJOR, N9, d, e, 1, w + k, iblock + k, isplit, z, N9,
                                   work, iwork, ifail);
    if (info == 0 && m == 1 && mlast == 1)
        info = LAPACKE_dopmtr_work(LAPACK_COL_MAJOR, 'L', 'U', 'N', N9, 1, ap, tau, z, N9, work);
    lapack_leave();
    if (info != 0 || m != 1 || mlast != 1)
        return TVG_ELAPACK;
    if (lambda)
        *lambda = w[k];
    return TVG_OK;
}

int tvg__sym9_smallest(const double A[81], double *lambda, double z[9])
{
    double ap[NPACKED] TVG__ALIGN64;
    double d[N9] TVG__ALIGN64;
    double e[N9] TVG__ALIGN64;
    double tau[N9] TVG__ALIGN64;
    double zl[N9] TVG__ALIGN64;
    int st;
    REQUIRE_FINITE(A, 81);
    st = tridiagonalise(A, ap, d, e, tau);
    if (st == TVG_OK)
        st = tridiagonal_select(d, e, ap, tau, SMALLEST, lambda, zl);
    if (st != TVG_OK)
        return st;
    memcpy(z, zl, sizeof zl);
    normalise9(z);
    return TVG_OK;
}

/* x = U^{-1} y for the upper triangle of the column-major Cholesky factor U. */
static void upper_solve9(const double U[81], const double y[9], double x[9])
{
    int i, k;
    for (i = N9 - 1; i >= 0; i--) {
        double s = y[i];
        for (k = i + 1; k < N9; k++)
            s -= U[i + N9 * k] * x[k];
        x[i] = s / U[i + N9 * i];
    }
}

int tvg__sygv9_largest(const double N[81], const double M[81], double h[9])
{
    double a[81] TVG__ALIGN64;
    double b[81] TVG__ALIGN64;
    double ap[NPACKED] TVG__ALIGN64;
    double d[N9] TVG__ALIGN64;
    double e[N9] TVG__ALIGN64;
    double tau[N9] TVG__ALIGN64;
    double y[N9] TVG__ALIGN64;
    lapack_int info;
    int st;
    REQUIRE_FINITE(N, 81);
    REQUIRE_FINITE(M, 81);
    memcpy(a, N, sizeof a);
    memcpy(b, M, sizeof b);
    /* dsygv's reduction, M = U^T U and C = U^-T N U^-1 (dpotrf, dsygst); then only C's eigenpair
       of largest |mu| (dsygv's dsyev computed all nine), and h = U^-1 y */
    lapack_enter();
    info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', N9, b, N9);
    if (info == 0)
        info = LAPACKE_dsygst_work(LAPACK_COL_MAJOR, 1, 'U', N9, a, N9, b, N9);
    lapack_leave();
    if (info != 0)
        return TVG_ELAPACK; /* info > 0 from dpotrf: M is not positive definite to rounding */
    st = tridiagonalise(a, ap, d, e, tau);
    if (st == TVG_OK)
        st = tridiagonal_select(d, e, ap, tau, LARGEST_MAGNITUDE, NULL, y);
    if (st != TVG_OK)
        return st;
    upper_solve9(b, y, h);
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
    lapack_enter();
    info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', N9, a, N9, b, N9, ar, ai, be, vl, 1, vr,
                              N9, work, LWORK);
    lapack_leave();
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
    lapack_enter();
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', lm, N9, A, lm, s, u, 1, vt, N9, &wq, -1);
    lapack_leave();
    if (info != 0)
        return TVG_ELAPACK;
    lwork = (lapack_int)wq;
    raw = malloc((size_t)lwork * sizeof(double) + 64);
    if (!raw)
        return TVG_ENOMEM;
    work = tvg__align64(raw);
    lapack_enter();
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', lm, N9, A, lm, s, u, 1, vt, N9, work,
                               lwork);
    lapack_leave();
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
    lapack_enter();
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'A', m, k, a, m, sl, u, 1, v, k, work, LWORK);
    lapack_leave();
    if (info != 0)
        return TVG_ELAPACK;
    memcpy(s, sl, (size_t)(m < k ? m : k) * sizeof *s);
    for (i = 0; i < k; i++)
        for (j = 0; j < k; j++)
            vt[k * i + j] = v[i + k * j];
    return TVG_OK;
}
