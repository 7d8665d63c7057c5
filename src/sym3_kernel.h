/* SPDX-License-Identifier: MIT */
/* The body of src/sym3.h, written for any lane count of src/simd.h and included once per
   instruction set: the includer defines SYM3_FN(name), the name each function gets (src/sym3.h:
   the plain names; src/fns.c's AVX2 region: name_avx2). No include guard. */
/* Adjugate of the packed symmetric s; symmetric too. */
static inline void SYM3_FN(tvg__adjugate_sym)(const tvg__vec s[6], tvg__vec c[6])
{
    c[0] = s[3] * s[5] - s[4] * s[4];
    c[1] = s[2] * s[4] - s[1] * s[5];
    c[2] = s[1] * s[4] - s[2] * s[3];
    c[3] = s[0] * s[5] - s[2] * s[2];
    c[4] = s[1] * s[2] - s[0] * s[4];
    c[5] = s[0] * s[3] - s[1] * s[1];
}

/* W = V^-_2 for each lane; returns the lanes that need the exact fallback. */
static inline tvg__mask SYM3_FN(tvg__sym3_pinv2_fast)(const tvg__vec v[6], tvg__vec W[6])
{
    const tvg__vec t = v[0] + v[3] + v[5];
    tvg__vec c[6], A[6], k[6], kc[6], c0, c1, lambda, step, tau, det, s, a, b;
    tvg__mask bad;
    int i;
    /* The smallest eigenvalue lambda_3 by Newton's method on the characteristic polynomial
       p(l) = c0 - c1 l + t l^2 - l^3 from l = 0, which approaches the smallest root monotonically
       (all roots are real and >= 0). The convergence is quadratic at rate lambda_3 / lambda_2:
       three steps settle the nearly rank-2 V of real data; a lane still moving is flagged. */
    SYM3_FN(tvg__adjugate_sym)(v, c);
    c0 = v[0] * c[0] + v[1] * c[1] + v[2] * c[2];
    c1 = c[0] + c[3] + c[5];
    bad = TVG__NOT_GT(t, TVG__VDUP(0.0)) | TVG__NOT_GT(c1, 1e-20 * t * t);
    lambda = TVG__VDUP(0.0);
    step = lambda;
    for (i = 0; i < 3; i++) {
        const tvg__vec p = c0 - lambda * (c1 - lambda * (t - lambda));
        const tvg__vec dp = lambda * (2 * t - 3 * lambda) - c1;
        step = p / dp;
        lambda -= step;
    }
    bad |= TVG__NOT_GT(1e-12 * t, tvg__vabs(step));
    /* adj(V - lambda_3 I) = (lambda_1 - lambda_3)(lambda_2 - lambda_3) n n^T for the unit
       eigenvector n of lambda_3, and its trace tau is that product. */
    for (i = 0; i < 6; i++)
        k[i] = v[i];
    k[0] -= lambda;
    k[3] -= lambda;
    k[5] -= lambda;
    SYM3_FN(tvg__adjugate_sym)(k, A);
    tau = A[0] + A[3] + A[5];
    bad |= TVG__NOT_GT(tau, 1e-12 * t * t);
    /* K = V + (t - lambda) n n^T keeps V's other eigenpairs and moves lambda to t, so
       K^-1 - n n^T / t is the pseudo-inverse with lambda dropped. */
    s = (t - lambda) / tau;
    for (i = 0; i < 6; i++)
        k[i] = v[i] + s * A[i];
    SYM3_FN(tvg__adjugate_sym)(k, kc);
    det = k[0] * kc[0] + k[1] * kc[1] + k[2] * kc[2];
    bad |= TVG__NOT_GT(det, 1e-14 * t * t * t);
    a = 1.0 / det;
    b = 1.0 / (t * tau);
    for (i = 0; i < 6; i++)
        W[i] = kc[i] * a - A[i] * b;
    return bad;
}
