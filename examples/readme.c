/* SPDX-License-Identifier: MIT */
/* The C example of README.md, verbatim; built and run by make test. */
#include <stdio.h>
#include <tvg.h>

int main(void)
{
    const double p1[] = {100, 100, 700, 120, 680, 650, 90, 600, 400, 380};    /* x, y, ... px */
    const double p2[] = {139.8, 114.7, 694.0, 103.9, 681.9, 600.3, 160.2, 622.3, 437.9, 377.2};
    double H[9]; /* row-major, (x2, y2, 1) ~ H (x1, y1, 1), unit Frobenius norm, H[8] >= 0 */
    int st = tvg_homography_estimate(p1, p2, 5, TVG_HOMOGRAPHY_HYPERLS, NULL, H, NULL);
    if (st != TVG_OK) {
        fprintf(stderr, "tvg: %s\n", tvg_strerror(st));
        return 1;
    }
    printf("%g %g %g\n%g %g %g\n%g %g %g\n", H[0], H[1], H[2], H[3], H[4], H[5], H[6], H[7], H[8]);
    return 0;
}
