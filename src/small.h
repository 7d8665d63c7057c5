/* SPDX-License-Identifier: MIT */
/* Small dense linear algebra without LAPACK (src/small.c): 3x3 cofactors and inverse, the rank-2
   pseudo-inverse of a symmetric 3x3 matrix, the null vector of a 4x4 system, the pseudo-inverse of
   a symmetric 9x9 matrix from its eigenpairs, and the two scalings every module uses. Row-major
   unless stated. */
#ifndef TVG_SMALL_H
#define TVG_SMALL_H

/* The cofactor matrix c of a (row-major): c_ij = the cofactor of entry ij, so that
   (c, a) = 3 det a and c is the gradient of det at a; det(a + b) expands in it. */
void tvg__cofactor3(const double a[9], double c[9]);

/* The eigen-decomposition of the symmetric 3x3 V by cyclic Jacobi rotations: eigenvalues d
   (unordered), eigenvectors in the columns of e (row-major). */
void tvg__jacobi3(const double V[9], double d[3], double e[9]);

/* inv = a^-1: returns 1, or 0 when det(a) is zero (inv untouched) or not finite. */
int tvg__inv3(const double a[9], double inv[9]);

/* c = a b for the m x k a and the k x n b (c m x n); c = a b^T for the n x k b. c must not alias a
   or b. */
void tvg__matmul(const double *a, const double *b, int m, int k, int n, double *c);
void tvg__matmul_bt(const double *a, const double *b, int m, int k, int n, double *c);

/* W = the rank-2 pseudo-inverse of the symmetric positive semi-definite 3x3 V (V with its smallest
   eigenvalue dropped), both packed as (s00, s01, s02, s11, s12, s22). Returns 1, or 0 (W zeroed)
   when V has rank < 2. */
int tvg__sym3_pinv2(const double V[6], double W[6]);

/* The right singular vector of the smallest singular value of the 4x4 A, unit norm, X[3] >= 0. */
void tvg__null_vector4(const double A[16], double X[4]);

/* G = sum_{k >= drop} Z_k Z_k^T / w_k: the pseudo-inverse of the symmetric 9x9 matrix with
   eigenvalues w (ascending) and eigenvectors Z_k = Z[9k .. 9k+8], its `drop` smallest eigenvalues
   dropped. */
void tvg__sym9_pinv(const double w[9], const double Z[81], int drop, double G[81]);

/* A += sum_k a_k b_k^T on the upper triangle of the 9x9 A, for count <= TVG__BLOCK vectors a_k,
   b_k (rows of the count x 9 a and b): each entry of A is loaded and stored once per block rather
   than once per vector, which is what bounds a pass over the points otherwise. */
#define TVG__BLOCK 4
void tvg__add_products9(double A[81], const double *a, const double *b, int count);

/* v divided by its largest magnitude, which is returned; 0 (v untouched) when v is zero or not
   finite. Keeps products of entries near the overflow or underflow threshold representable. */
double tvg__scale_by_max(double *v, int count);
/* v divided by its Euclidean norm, which is returned; 0 (v untouched) when the norm is zero or not
   finite. */
double tvg__unit_norm(double *v, int count);

#endif /* TVG_SMALL_H */
