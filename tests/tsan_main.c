/* SPDX-License-Identifier: MIT */
/* The concurrency check alone, for the ThreadSanitizer build. */
#include <stdio.h>

#include "threads.h"

int main(void)
{
    const int bad = tvg_test_threads(4);
    printf("threads: 4 threads, every public function, %s\n",
           bad ? "MISMATCH with serial calls" : "bit-identical to serial calls");
    return bad != 0;
}
