/* SPDX-License-Identifier: MIT */
/* Statistical accuracy of the F estimators with fixed seeds: filled below. */
#include "testutil.h"

Suite *fundamental_stats_suite(void)
{
    Suite *s = suite_create("fundamental_stats");
    return s;
}
