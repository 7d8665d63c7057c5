/* SPDX-License-Identifier: MIT */
/* The README's C example: estimate a homography from noisy correspondences with HyperLS and FNS.
   Built against an installed tvg through pkg-config by `make test`. */
#include <stdio.h>
#include <tvg.h>

int main(void)
{
    /* Eight points of a plane seen in two images (pixels), rounded to 0.1 px, with up to 0.6 px of
       noise. */
    const double p1[] = {100, 100, 700, 120, 680, 650, 90,  600,
                         400, 380, 250, 500, 560, 240, 420, 610};
    const double p2[] = {139.8, 114.7, 694.0, 103.9, 681.9, 600.3, 160.2, 622.3,
                         437.9, 377.2, 305.1, 507.9, 575.2, 228.4, 462.2, 593.1};
    double H[9];
    tvg_homography_result res;
    int st, i;

    tvg_homography_result_init(&res);
    st = tvg_homography_estimate(p1, p2, 8, TVG_HOMOGRAPHY_HYPERLS, NULL, H, &res);
    if (st != TVG_OK) {
        fprintf(stderr, "tvg: %s\n", tvg_strerror(st));
        return 1;
    }
    printf("HyperLS H (unit norm):");
    for (i = 0; i < 9; i++)
        printf(" %.6f", H[i]);
    printf("\nRMS Sampson distance %.3f px\n", res.residual_rms);

    st = tvg_homography_estimate(p1, p2, 8, TVG_HOMOGRAPHY_FNS, NULL, H, &res);
    printf("FNS: %s after %d iterations, RMS %.3f px\n", tvg_strerror(st), res.iterations,
           res.residual_rms);
    return st == TVG_OK ? 0 : 1;
}
