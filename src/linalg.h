/* SPDX-License-Identifier: MIT */
/* The LAPACKE calls on small dense matrices (src/linalg.c). Column-major; symmetric inputs need
   only their upper triangle. Every function returns a tvg status: TVG_EINVAL for a non-finite
   operand (LAPACK may loop on one), TVG_ELAPACK when LAPACK reports a failure. */
#ifndef TVG_LINALG_H
#define TVG_LINALG_H

#include <stddef.h>
#include <stdint.h>

/* Arrays handed to LAPACK/BLAS are 64-byte aligned: the kernels pick code paths (and so the order
   of summation, and the last bits) by the alignment of their operands, and results must not
   depend on which thread or stack depth made the call. */
#if defined(__GNUC__) || defined(__clang__)
#  define TVG__ALIGN64 __attribute__((aligned(64)))
#else
#  define TVG__ALIGN64
#endif

/* The first 64-byte boundary in a block malloc'd with 64 bytes to spare. */
static inline double *tvg__align64(void *p)
{
    return (double *)(((uintptr_t)p + 63) & ~(uintptr_t)63);
}

/* 1 when the LAPACK/BLAS this process runs on is not safe for concurrent calls (an OpenBLAS
   other than its pthreads build) and the calls below therefore hold one process-wide mutex. */
int tvg__lapack_serialised(void);
/* All eigenpairs of a symmetric 9x9 matrix: w ascending, eigenvector j in Z[9*j .. 9*j+8]. */
int tvg__sym9_eig(const double A[81], double w[9], double Z[81]);
/* The unit eigenvector of the smallest eigenvalue of a symmetric 9x9 matrix (lambda may be
   NULL). */
int tvg__sym9_smallest(const double A[81], double *lambda, double z[9]);
/* N h = mu M h with M positive definite (dsygv's reduction: dpotrf, dsygst, then one eigenpair):
   unit h of the largest |mu|. TVG_ELAPACK when M is not positive definite to rounding, so that the
   caller can fall back to dggev. */
int tvg__sygv9_largest(const double N[81], const double M[81], double h[9]);
/* M h = lambda N h by the QZ algorithm (dggev): unit h of the smallest |lambda|. */
int tvg__ggev9_smallest(const double M[81], const double N[81], double h[9]);
/* Unit right singular vector of the smallest singular value of the m x 9 column-major A; *ratio
   gets the second smallest singular value over the largest (how well h is determined). */
int tvg__svd_smallest_right9(double *A, size_t m, double h[9], double *ratio);
/* Singular values (descending) and right singular vectors (rows of vt, row-major) of the m x k
   row-major A, m, k <= 4. */
int tvg__svd_small(const double *A, int m, int k, double *s, double *vt);

#endif /* TVG_LINALG_H */
