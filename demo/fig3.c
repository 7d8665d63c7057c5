/* SPDX-License-Identifier: MIT */
/* make demo: Fig. 3 of Niitsuma, Rangarajan and Kanatani, "High Accuracy Homography Computation
   without Iterations" (SSII 2010), for the configurations A and C of docs/SPEC.md.
   For each sigma, 1000 noisy copies of the true correspondences; E of eq. 46 for every method
   against the KCR lower bound. Prints the tables and writes build/demo/fig3_<cfg>.dat for
   demo/fig3.gp. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim.h"
#include "tvg.h"

#define TRIALS 1000
#define NM 7

typedef struct method {
    const char *name;
    int method, fns_init;
} method;

static const method METHODS[NM] = {
    {"LS", TVG_HOMOGRAPHY_LS, 0},
    {"DLT", TVG_HOMOGRAPHY_DLT, 0},
    {"Taubin", TVG_HOMOGRAPHY_TAUBIN, 0},
    {"HyperLS", TVG_HOMOGRAPHY_HYPERLS, 0},
    {"FNS(LS)", TVG_HOMOGRAPHY_FNS, TVG_HOMOGRAPHY_LS},
    {"FNS(Hyp)", TVG_HOMOGRAPHY_FNS, TVG_HOMOGRAPHY_HYPERLS},
    {"ONESTEP", TVG_HOMOGRAPHY_ONESTEP, 0},
};

typedef size_t (*config_fn)(double *, double *, double *);

static int run_config(const char *name, config_fn cfg, const double *sigmas, int ns,
                      const char *dir)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], Ht[9], H[9], kcr, err;
    char path[512];
    FILE *f;
    sim_rng r;
    int k, t, m;
    cfg(p1, p2, Ht);
    if (tvg_homography_kcr(p1, p2, SIM_N, Ht, SIM_F0, &kcr, NULL) != TVG_OK)
        return 1;
    snprintf(path, sizeof path, "%s/fig3_%s.dat", dir, name);
    f = fopen(path, "w");
    if (!f) {
        perror(path);
        return 1;
    }
    fprintf(f, "# sigma KCR");
    for (m = 0; m < NM; m++)
        fprintf(f, " %s", METHODS[m].name);
    fprintf(f, "\n");
    printf("\nConfiguration %s: E (eq. 46, x1e-3) and E/KCR, %d trials per sigma, N = %d\n", name,
           TRIALS, SIM_N);
    printf("%5s %7s", "sigma", "KCR");
    for (m = 0; m < NM; m++)
        printf(" %17s", METHODS[m].name);
    printf("\n");
    double ratio_sum[NM] = {0};
    int fail_total[NM] = {0};
    for (k = 0; k < ns; k++) {
        double sum[NM] = {0}, E[NM];
        int fail[NM] = {0};
        const double sigma = sigmas[k];
        sim_seed(&r, 1000u + (uint64_t)k);
        for (t = 0; t < TRIALS; t++) {
            sim_noise(&r, p1, q1, SIM_N, sigma);
            sim_noise(&r, p2, q2, SIM_N, sigma);
            for (m = 0; m < NM; m++) {
                tvg_homography_options o;
                tvg_homography_options_init(&o);
                o.f0 = SIM_F0; /* the paper's f0 (the default chooses it from the data) */
                if (METHODS[m].method == TVG_HOMOGRAPHY_FNS)
                    o.fns_init = METHODS[m].fns_init;
                if (tvg_homography_estimate(q1, q2, SIM_N, METHODS[m].method, &o, H, NULL) !=
                    TVG_OK) {
                    fail[m]++;
                    continue;
                }
                tvg_homography_error(H, Ht, SIM_F0, &err);
                sum[m] += err * err;
            }
        }
        printf("%5.2f %7.3f", sigma, 1e3 * kcr * sigma);
        fprintf(f, "%g %g", sigma, kcr * sigma);
        for (m = 0; m < NM; m++) {
            fail_total[m] += fail[m];
            E[m] = fail[m] < TRIALS ? sqrt(sum[m] / (TRIALS - fail[m])) : (double)NAN;
            if (fail[m])
                printf(" %7.3f %5.2f f%-3d", 1e3 * E[m], E[m] / (kcr * sigma), fail[m]);
            else
                printf(" %7.3f %5.2f     ", 1e3 * E[m], E[m] / (kcr * sigma));
            ratio_sum[m] += E[m] / (kcr * sigma);
            /* A method that failed in some trials is plotted only where it always converged. */
            if (fail[m])
                fprintf(f, " NaN");
            else
                fprintf(f, " %g", E[m]);
        }
        printf("\n");
        fprintf(f, "\n");
    }
    fclose(f);
    printf("(fN: FNS did not converge in N of %d trials; E is then over the converged ones)\n",
           TRIALS);
    printf("mean E/KCR over sigma:");
    for (m = 0; m < NM; m++)
        printf(" %s %.2f%s", METHODS[m].name, ratio_sum[m] / ns,
               fail_total[m] ? " (non-converged trials excluded)" : "");
    printf("\n");
    if (ratio_sum[3] / ns < 1.10)
        printf("=> %s: HyperLS reaches the KCR bound (within %.0f%%), without iterations.\n", name,
               100 * (ratio_sum[3] / ns - 1));
    else
        printf("=> %s: HyperLS stays at %.1fx the KCR bound (strong perspective, unequal noise "
               "weights); only FNS and ONESTEP reach it (%.2f, %.2f).\n",
               name, ratio_sum[3] / ns, ratio_sum[5] / ns, ratio_sum[6] / ns);
    return 0;
}

int main(int argc, char **argv)
{
    static const double sa[] = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0};
    static const double sc[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8,
                                0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5};
    const char *dir = argc > 1 ? argv[1] : ".";
    printf("tvg %s: Fig. 3 of Niitsuma, Rangarajan, Kanatani (docs/SPEC.md section 2)\n",
           tvg_version_string());
    printf("A: origin top-left, mild perspective. C: origin at the image centre, strong "
           "perspective.\n");
    if (run_config("A", sim_config_A, sa, (int)(sizeof sa / sizeof *sa), dir) ||
        run_config("C", sim_config_C, sc, (int)(sizeof sc / sizeof *sc), dir))
        return EXIT_FAILURE;
    return EXIT_SUCCESS;
}
