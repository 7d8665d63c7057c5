/* SPDX-License-Identifier: MIT */
/* The roots of a real polynomial of degree at most 6 as the eigenvalues of its companion matrix,
   without LAPACK (src/poly_roots.c): balancing, then the Francis double-shift QR algorithm on the
   upper Hessenberg companion. Hartley-Sturm calls tvg__poly_real_roots once per point. */
#ifndef TVG_POLY_ROOTS_H
#define TVG_POLY_ROOTS_H

#define TVG__POLY_MAX_DEG 6

/* The roots re[k] + i im[k], k < deg, of sum_k a[k] t^k (lowest degree first, 1 <= deg <= 6,
   a[deg] != 0), a complex pair as two consecutive entries. Returns TVG_OK, TVG_EINVAL (deg out
   of range, a[deg] == 0, a coefficient or a ratio a[k] / a[deg] not finite) or TVG_ENOCONVERGE
   (the QR iteration limit was reached: re, im are then undefined). */
int tvg__poly_roots(const double *a, int deg, double *re, double *im);

/* Starting points for the real roots of the same polynomial, in t[0 .. *count - 1]: the real
   roots, when a Sturm sequence certifies how many there are (the iteration then stops once it has
   them) and the real eigenvalues match that count; otherwise the real parts of every root (a real
   pair split by rounding into a complex one must not be lost). Same statuses as
   tvg__poly_roots; *count is 0 on failure. */
int tvg__poly_real_roots(const double *a, int deg, double *t, int *count);

#endif /* TVG_POLY_ROOTS_H */
