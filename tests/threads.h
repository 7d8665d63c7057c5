/* SPDX-License-Identifier: MIT */
#ifndef TVG_TEST_THREADS_H
#define TVG_TEST_THREADS_H
#include "tvg.h"
/* Runs the concurrency check with nthreads (<= 16) threads; returns the number of mismatches. */
int tvg_test_threads(int nthreads);
#endif
