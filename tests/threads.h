/* SPDX-License-Identifier: MIT */
#ifndef TVG_TEST_THREADS_H
#define TVG_TEST_THREADS_H
#include "tvg.h"
/* Runs the concurrency check with nthreads (<= 16) threads; returns the number of mismatches. */
int tvg_test_threads(int nthreads);
/* The same with rounds calls per thread (each on its own seed, all threads running at once):
   returns the number of the nthreads * rounds calls whose results differ from serial ones. */
int tvg_test_threads_rounds(int nthreads, int rounds);
/* nthreads threads each making calls homography estimates (Taubin and HyperLS in turn, on its own
   small point set) at once: returns how many of the nthreads * calls results differ from serial ones. */
int tvg_test_threads_hammer(int nthreads, int calls);
#endif
