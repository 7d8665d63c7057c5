/* SPDX-License-Identifier: MIT */
/* The rank-2 pseudo-inverse of the 3x3 covariance of a point's three homography constraints
   (FNS weights, SPEC.md section 1). It runs once per point per FNS iteration, so the usual case
   is inline, branch-free over two points at a time (src/simd.h) and cheap: no square root, no
   eigenvector iteration, a few divisions. Lanes it cannot settle are flagged and redone by the
   Jacobi method of src/sym3.c. Packed symmetric layout (s00, s01, s02, s11, s12, s22). */
#ifndef TVG_SYM3_H
#define TVG_SYM3_H

#include "simd.h"

#define SYM3_FN(name) name
#include "sym3_kernel.h"
#undef SYM3_FN

#endif /* TVG_SYM3_H */
