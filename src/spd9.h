/* SPDX-License-Identifier: MIT */
/* Symmetric positive definite 9x9 matrices without an eigen-decomposition (src/spd9.c): the
   Cholesky factor, solves with it, and the smallest eigenpair and the rank-8 pseudo-inverse of
   a nearly singular one from them, for the moment matrices of the fundamental matrix. */
#ifndef TVG_SPD9_H
#define TVG_SPD9_H

/* The factors of A = L D L^T (L unit lower, D diagonal: the square-root-free Cholesky
   factorisation), stored for the solves: row-major 9x9 with 1 / D_ii on the diagonal, L below it
   and L^T above it. 1, or 0 when A is not numerically positive definite (a pivot D_ii not
   positive; L then undefined). */
int tvg__spd9_cholesky(const double A[81], double L[81]);

/* x = A^-1 b for the factors L of A (x may be b). */
void tvg__spd9_solve(const double L[81], const double b[9], double x[9]);

/* The unit eigenvector z of the smallest eigenvalue of A = L L^T by inverse iteration from the
   unit z (in place, sign kept towards the start), and that eigenvalue (*lambda, the Rayleigh
   quotient). Converges at the ratio of the two smallest eigenvalues per step; 1 once a step
   moves z by at most tol, 0 when it did not within 100 steps. */
int tvg__spd9_smallest(const double A[81], const double L[81], double tol, double z[9],
                       double *lambda);

/* G = the pseudo-inverse of A without its smallest eigenpair (lambda, z unit):
   (A + c z z^T)^-1 - z z^T / (c + lambda) with c = tr A, which equals
   Z diag(0, 1 / w_1, ..., 1 / w_8) Z^T of the eigen-decomposition and is as well conditioned as
   it (c shifts the smallest eigenvalue above the others). 1, or 0 when the shifted A is not
   positive definite. */
int tvg__spd9_pinv_deflated(const double A[81], const double z[9], double lambda, double G[81]);

#endif /* TVG_SPD9_H */
