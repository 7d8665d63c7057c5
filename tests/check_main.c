/* SPDX-License-Identifier: MIT */
#include <stdlib.h>

#include "testutil.h"

int main(void)
{
    SRunner *sr = srunner_create(core_suite());
    int failed;
    srunner_add_suite(sr, homography_suite());
    srunner_add_suite(sr, homography_stats_suite());
    srunner_add_suite(sr, correct_suite());
    srunner_add_suite(sr, edges_suite());
    srunner_add_suite(sr, robust_suite());
    srunner_add_suite(sr, precision_suite());
    srunner_add_suite(sr, seven_point_suite());
    srunner_add_suite(sr, fundamental_robust_suite());
    srunner_add_suite(sr, pose_suite());
    srunner_add_suite(sr, fundamental_suite());
    srunner_add_suite(sr, fundamental_stats_suite());
    srunner_add_suite(sr, roots_suite());
    srunner_add_suite(sr, f0_suite());
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
