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

START_TEST(test_options_init)
{
    tvg_homography_options o;
    tvg_homography_result r;
    memset(&o, 0xab, sizeof o);
    tvg_homography_options_init(&o);
    ck_assert_uint_eq(o.struct_size, sizeof o);
    ck_assert_int_eq(o.max_iter, 100);
    ck_assert(o.f0 == 600.0 && o.tol == 1e-10);
    ck_assert_int_eq(o.fns_init, TVG_HOMOGRAPHY_HYPERLS);
    ck_assert_int_eq(o.reserved, 0);
    memset(&r, 0xab, sizeof r);
    tvg_homography_result_init(&r);
    ck_assert_uint_eq(r.struct_size, sizeof r);
    ck_assert_int_eq(r.iterations, 0);
    tvg_homography_options_init(NULL); /* documented as not allowed; must still not crash */
    tvg_homography_result_init(NULL);
}
END_TEST

START_TEST(test_concurrent_calls_bit_identical)
{
    ck_assert_int_eq(tvg_test_threads(4), 0);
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
    tcase_add_test(tc, test_concurrent_calls_bit_identical);
    suite_add_tcase(s, tc);
    return s;
}
