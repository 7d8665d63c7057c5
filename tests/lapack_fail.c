/* SPDX-License-Identifier: MIT */
/* The status rule when LAPACK fails before any point is processed. This program defines
   LAPACKE_dgesvd_work itself, failing for 3x3 matrices (the SVD of the normalised F) and passing
   everything else to LAPACK's dgesvd, so that the camera checks succeed and the call fails at
   tvg__epipolar_init. The rule of tvg.h: a call-level failure writes nothing, not X, sq_err,
   point_status or the result struct. (Before 0.1's status rule was written down,
   tvg_triangulate_optimal went on to triangulate from an unwritten buffer here.) */
#include <lapacke.h>
#include <stdio.h>
#include <string.h>

#include "sim.h"
#include "tvg.h"

lapack_int LAPACKE_dgesvd_work(int layout, char jobu, char jobvt, lapack_int m, lapack_int n,
                               double *a, lapack_int lda, double *s, double *u, lapack_int ldu,
                               double *vt, lapack_int ldvt, double *work, lapack_int lwork)
{
    lapack_int info = 0;
    if (m == 3 && n == 3)
        return 1; /* "the QR iteration did not converge" */
    if (layout != LAPACK_COL_MAJOR)
        return -1;
    LAPACK_dgesvd(&jobu, &jobvt, &m, &n, a, &lda, s, u, &ldu, vt, &ldvt, work, &lwork, &info);
    return info;
}

static int failures;

static void expect(int cond, const char *what)
{
    if (!cond) {
        printf("lapack_fail: FAILED: %s\n", what);
        failures++;
    }
}

static int all_bytes(const void *p, size_t size, unsigned char b)
{
    const unsigned char *c = p;
    size_t i;
    for (i = 0; i < size; i++)
        if (c[i] != b)
            return 0;
    return 1;
}

int main(void)
{
    static sim_stereo s;
    static double X[4 * SIM_N], e[SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], F[9];
    static int ps[SIM_N];
    tvg_correct_result res;
    int st;
    sim_stereo_config(SIM_LATERAL, &s);
    st = tvg_fundamental_from_cameras(s.P1, s.P2, F);
    expect(st == TVG_OK, "F from the cameras (no 3x3 SVD) succeeds");

    memset(X, 0xab, sizeof X);
    memset(e, 0xab, sizeof e);
    memset(ps, 0xab, sizeof ps);
    st = tvg_triangulate_optimal(s.P1, s.P2, s.p1, s.p2, SIM_N, TVG_CORRECT_OPTIMAL, NULL, X, e,
                                 ps);
    expect(st == TVG_ELAPACK, "tvg_triangulate_optimal returns TVG_ELAPACK");
    expect(all_bytes(X, sizeof X, 0xab), "X untouched");
    expect(all_bytes(e, sizeof e, 0xab), "sq_err untouched");
    expect(all_bytes(ps, sizeof ps, 0xab), "point_status untouched");

    memset(q1, 0xab, sizeof q1);
    memset(q2, 0xab, sizeof q2);
    tvg_correct_result_init(&res);
    st = tvg_correct_matches(F, s.p1, s.p2, SIM_N, TVG_CORRECT_OPTIMAL, NULL, q1, q2, e, ps, &res);
    expect(st == TVG_ELAPACK, "tvg_correct_matches returns TVG_ELAPACK");
    expect(all_bytes(q1, sizeof q1, 0xab) && all_bytes(q2, sizeof q2, 0xab), "q untouched");
    expect(all_bytes(e, sizeof e, 0xab) && all_bytes(ps, sizeof ps, 0xab),
           "sq_err and point_status untouched");
    expect(res.n_failed == 0 && res.max_iterations == 0, "result struct untouched");
    if (failures == 0)
        printf("lapack_fail: a LAPACK failure before any point writes nothing\n");
    return failures != 0;
}
