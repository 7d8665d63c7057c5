/* SPDX-License-Identifier: MIT */
/* The concurrency check alone, for the ThreadSanitizer build and for the run under each
   LAPACK/BLAS backend: `threads [NTHREADS [ROUNDS [HAMMER_CALLS [SERIALISED]]]]` (defaults 4, 1,
   0) runs every public function ROUNDS times in each of NTHREADS threads, then, if HAMMER_CALLS
   > 0, that many homography estimates per thread at once. It prints the file that LAPACK's dsyevr
   came from (so that make can check which backend LD_LIBRARY_PATH selected) and whether the
   library serialises its LAPACK calls, which must equal SERIALISED (0 or 1) when given. Exit
   status 0 only if every result is bit-identical to a serial call's. */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "threads.h"

void dsyevr_(void); /* only its address is taken */

static const char *lapack_file(void)
{
    Dl_info info;
    void (*f)(void) = dsyevr_;
    void *p;
    memcpy(&p, &f, sizeof p);
    return dladdr(p, &info) && info.dli_fname ? info.dli_fname : "(unknown)";
}

int main(int argc, char **argv)
{
    const int nthreads = argc > 1 ? atoi(argv[1]) : 4, rounds = argc > 2 ? atoi(argv[2]) : 1;
    const int calls = argc > 3 ? atoi(argv[3]) : 0, expect = argc > 4 ? atoi(argv[4]) : -1;
    const int serialised = tvg__lapack_serialised();
    const int bad = tvg_test_threads_rounds(nthreads, rounds);
    const int hbad = calls > 0 ? tvg_test_threads_hammer(nthreads, calls) : 0;
    if (bad < 0 || hbad < 0 || calls < 0) {
        fprintf(stderr, "threads: bad arguments (1-16 threads, >= 1 round) or out of memory\n");
        return 2;
    }
    printf("threads: lapack %s, calls serialised: %s\n", lapack_file(), serialised ? "yes" : "no");
    printf("threads: %d threads x %d rounds of every public function: %d of %d calls differ from "
           "serial ones\n",
           nthreads, rounds, bad, nthreads * rounds);
    if (calls > 0)
        printf("threads: %d threads x %d homography estimates at once: %d differ\n", nthreads,
               calls, hbad);
    if (expect >= 0 && serialised != expect)
        printf("threads: the LAPACK calls should%s be serialised with this backend\n",
               expect ? "" : " not");
    return bad != 0 || hbad != 0 || (expect >= 0 && serialised != expect);
}
