/* SPDX-License-Identifier: MIT */
/* Status strings, version, options and result structs. */
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "threads.h"

START_TEST(test_strerror)
{
    int s;
    for (s = -3; s < 12; s++) {
        const char *m = tvg_strerror(s);
        ck_assert_ptr_nonnull(m);
        ck_assert_int_gt((int)strlen(m), 0);
    }
    ck_assert_str_eq(tvg_strerror(99), "unknown error");
    ck_assert_str_ne(tvg_strerror(TVG_EINVAL), tvg_strerror(TVG_EDEGENERATE));
    /* Pinned values: tvg.h says they never change (append only). */
    ck_assert_int_eq(TVG_OK, 0);
    ck_assert_int_eq(TVG_EINVAL, 1);
    ck_assert_int_eq(TVG_ESIZE, 2);
    ck_assert_int_eq(TVG_EDEGENERATE, 3);
    ck_assert_int_eq(TVG_ENOCONVERGE, 4);
    ck_assert_int_eq(TVG_ELAPACK, 5);
    ck_assert_int_eq(TVG_ENOMEM, 6);
}
END_TEST

START_TEST(test_version)
{
    char buf[32];
    const unsigned v = tvg_version_number();
    ck_assert_uint_eq(v, TVG_VERSION_NUMBER);
    ck_assert_str_eq(tvg_version_string(), TVG_VERSION_STRING);
    snprintf(buf, sizeof buf, "%u.%u.%u", v / 10000, v / 100 % 100, v % 100);
    ck_assert_str_eq(buf, tvg_version_string());
}
END_TEST

/* The init functions of the options and result structs: struct_size == sizeof, the defaults
   documented in tvg.h, the result structs all zero, whatever the memory held before (filled with
   two different byte patterns), and a NULL argument ignored. tvg.h says opt "must not be NULL"
   for the homography options; the init functions must still not crash on it. */
START_TEST(test_options_init)
{
    tvg_homography_options o;
    tvg_homography_result r;
    int fill;
    for (fill = 0; fill < 2; fill++) {
        const int byte = fill == 0 ? 0xab : 0x5c;
        memset(&o, byte, sizeof o);
        tvg_homography_options_init(&o);
        ck_assert_msg(o.struct_size == sizeof o, "fill %#x: struct_size %u", byte,
                      (unsigned)o.struct_size);
        ck_assert_msg(o.max_iter == 100, "fill %#x: max_iter %d", byte, (int)o.max_iter);
        ck_assert_msg(o.f0 == 0, "fill %#x: f0 %g (0: automatic)", byte, o.f0);
        ck_assert_msg(o.tol == 1e-10, "fill %#x: tol %g", byte, o.tol);
        ck_assert_msg(o.fns_init == TVG_HOMOGRAPHY_HYPERLS, "fill %#x: fns_init %d", byte,
                      (int)o.fns_init);
        ck_assert_msg(o.reserved == 0, "fill %#x: reserved %d", byte, (int)o.reserved);
        memset(&r, byte, sizeof r);
        tvg_homography_result_init(&r);
        ck_assert_msg(r.struct_size == sizeof r, "fill %#x: result struct_size %u", byte,
                      (unsigned)r.struct_size);
        ck_assert_msg(r.iterations == 0 && r.residual_rms == 0, "fill %#x: result not zeroed",
                      byte);
    }
    tvg_homography_options_init(NULL); /* documented as not allowed; must still not crash */
    tvg_homography_result_init(NULL);
}
END_TEST

START_TEST(test_correct_options_init)
{
    tvg_correct_options o;
    tvg_correct_result r;
    int fill;
    for (fill = 0; fill < 2; fill++) {
        const int byte = fill == 0 ? 0xab : 0x5c;
        memset(&o, byte, sizeof o);
        tvg_correct_options_init(&o);
        ck_assert_msg(o.struct_size == sizeof o, "fill %#x: struct_size %u", byte,
                      (unsigned)o.struct_size);
        ck_assert_msg(o.max_iter == 100, "fill %#x: max_iter %d", byte, (int)o.max_iter);
        ck_assert_msg(o.f0 == 0, "fill %#x: f0 %g (0: automatic)", byte, o.f0);
        ck_assert_msg(o.tol == 1e-11, "fill %#x: tol %g", byte, o.tol);
        memset(&r, byte, sizeof r);
        tvg_correct_result_init(&r);
        ck_assert_msg(r.struct_size == sizeof r, "fill %#x: result struct_size %u", byte,
                      (unsigned)r.struct_size);
        ck_assert_msg(r.max_iterations == 0 && r.n_failed == 0 && r.n_exact == 0,
                      "fill %#x: result not zeroed", byte);
    }
    tvg_correct_options_init(NULL);
    tvg_correct_result_init(NULL);
}
END_TEST

START_TEST(test_robust_options_init)
{
    tvg_robust_options o;
    tvg_robust_result r;
    uint64_t seed[2] = {0, 0};
    int fill;
    for (fill = 0; fill < 2; fill++) {
        const int byte = fill == 0 ? 0xab : 0x5c;
        memset(&o, byte, sizeof o);
        tvg_robust_options_init(&o);
        ck_assert_msg(o.struct_size == sizeof o, "fill %#x: struct_size %u", byte,
                      (unsigned)o.struct_size);
        ck_assert_msg(o.max_trials == 2000, "fill %#x: max_trials %d", byte, (int)o.max_trials);
        ck_assert_msg(o.threshold == 3.0, "fill %#x: threshold %g", byte, o.threshold);
        ck_assert_msg(o.confidence == 0.999, "fill %#x: confidence %g", byte, o.confidence);
        ck_assert_msg(o.refine_method == TVG_HOMOGRAPHY_FNS, "fill %#x: refine_method %d", byte,
                      (int)o.refine_method);
        ck_assert_msg(o.reserved == 0, "fill %#x: reserved %d", byte, (int)o.reserved);
        seed[fill] = o.seed;
        memset(&r, byte, sizeof r);
        tvg_robust_result_init(&r);
        ck_assert_msg(r.struct_size == sizeof r, "fill %#x: result struct_size %u", byte,
                      (unsigned)r.struct_size);
        ck_assert_msg(r.trials == 0 && r.n_inliers == 0 && r.inlier_rms == 0,
                      "fill %#x: result not zeroed", byte);
    }
    /* tvg.h documents no default seed, only that a seed makes the result reproducible: the
       default must not depend on what the memory held. */
    ck_assert(seed[0] == seed[1]);
    tvg_robust_options_init(NULL);
    tvg_robust_result_init(NULL);
}
END_TEST

START_TEST(test_concurrent_calls_bit_identical)
{
    ck_assert_int_eq(tvg_test_threads(4), 0);
    /* LAPACK calls of two threads overlapping as often as they can (the serial OpenBLAS got some
       of these wrong before src/linalg.c serialised its calls; make backends-check runs more) */
    ck_assert_int_eq(tvg_test_threads_hammer(2, 2000), 0);
}
END_TEST

Suite *core_suite(void)
{
    Suite *s = suite_create("core");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_strerror);
    tcase_add_test(tc, test_version);
    tcase_add_test(tc, test_options_init);
    tcase_add_test(tc, test_correct_options_init);
    tcase_add_test(tc, test_robust_options_init);
    tcase_add_test(tc, test_concurrent_calls_bit_identical);
    suite_add_tcase(s, tc);
    return s;
}
