// SPDX-License-Identifier: MIT
// make demo: the homography's Fig. 3 for the fundamental matrix. For a benign scene (converging
// cameras, epipoles far outside the images) and a forward-motion scene (both epipoles inside),
// n = 100 true correspondences of tests/sim.h, and for each sigma TRIALS noisy copies: E = the RMS
// of tvg_fundamental_error (f0 = 600) for tvg's 8POINT, HYPERLS and ML and for OpenCV's
// findFundamentalMat(FM_8POINT), against the KCR bound with the rank constraint. Prints the
// tables and writes build/demo/ffig_<scene>.dat for demo/fig_fundamental.gp.
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

constexpr int TRIALS = 500;
constexpr size_t NPTS = 100;
constexpr double F0 = 600.0;
constexpr int NM = 4;
const char *const NAMES[NM] = {"OpenCV 8pt", "tvg 8POINT", "tvg HYPERLS", "tvg ML"};

int run_scene(int scene, const char *name, const char *dir)
{
    const double sigmas[] = {0.25, 0.5, 1.0, 1.5, 2.0, 3.0};
    sim_fscene s;
    sim_fscene_config(scene, &s);
    sim_rng r;
    sim_seed(&r, 2026 + (uint64_t)scene);
    std::vector<double> p1(2 * NPTS), p2(2 * NPTS), q1(2 * NPTS), q2(2 * NPTS);
    sim_fscene_points(&s, &r, NPTS, p1.data(), p2.data());
    double kcr;
    if (tvg_fundamental_kcr(p1.data(), p2.data(), NPTS, s.F, F0, &kcr, nullptr) != TVG_OK)
        return 1;
    char path[512];
    std::snprintf(path, sizeof path, "%s/ffig_%s.dat", dir, name);
    FILE *f = std::fopen(path, "w");
    if (!f) {
        std::perror(path);
        return 1;
    }
    std::fprintf(f, "# sigma KCR opencv_8pt tvg_8point tvg_hyperls tvg_ml\n");
    std::printf("\n%s scene: E (x1e-3) and E/KCR, %d trials per sigma, n = %zu, f0 = %.0f\n", name,
                TRIALS, NPTS, F0);
    std::printf("%5s %7s", "sigma", "KCR");
    for (const char *m : NAMES)
        std::printf(" %18s", m);
    std::printf("\n");
    for (double sigma : sigmas) {
        double sum[NM] = {0, 0, 0, 0};
        int fail[NM] = {0, 0, 0, 0};
        for (int t = 0; t < TRIALS; t++) {
            sim_noise(&r, p1.data(), q1.data(), NPTS, sigma);
            sim_noise(&r, p2.data(), q2.data(), NPTS, sigma);
            std::vector<cv::Point2d> c1(NPTS), c2(NPTS);
            for (size_t i = 0; i < NPTS; i++) {
                c1[i] = cv::Point2d(q1[2 * i], q1[2 * i + 1]);
                c2[i] = cv::Point2d(q2[2 * i], q2[2 * i + 1]);
            }
            double F[9], err;
            const cv::Mat Fc = cv::findFundamentalMat(c1, c2, cv::FM_8POINT);
            if (Fc.rows == 3 && tvg_fundamental_error(Fc.ptr<double>(), s.F, F0, &err) == TVG_OK)
                sum[0] += err * err;
            else
                fail[0]++;
            const int ids[3] = {TVG_FUNDAMENTAL_8POINT, TVG_FUNDAMENTAL_HYPERLS,
                                TVG_FUNDAMENTAL_ML};
            for (int k = 0; k < 3; k++) {
                if (tvg_fundamental_estimate(q1.data(), q2.data(), NPTS, ids[k], nullptr, F,
                                             nullptr) == TVG_OK &&
                    tvg_fundamental_error(F, s.F, F0, &err) == TVG_OK)
                    sum[k + 1] += err * err;
                else
                    fail[k + 1]++;
            }
        }
        const double b = kcr * sigma;
        std::fprintf(f, "%g %.6e", sigma, b);
        std::printf("%5.2f %7.3f", sigma, 1e3 * b);
        for (int m = 0; m < NM; m++) {
            const double E = std::sqrt(sum[m] / (TRIALS - fail[m]));
            std::fprintf(f, " %.6e", E);
            std::printf("   %6.3f (%5.2f)%s", 1e3 * E, E / b, fail[m] ? "*" : " ");
        }
        std::fprintf(f, "\n");
        std::printf("\n");
        for (int m = 0; m < NM; m++)
            if (fail[m])
                std::printf("      * %s failed in %d trials (left out)\n", NAMES[m], fail[m]);
    }
    std::fclose(f);
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    return run_scene(SIM_F_CONVERGING, "converging", dir) ||
           run_scene(SIM_F_FORWARD, "forward", dir);
}
