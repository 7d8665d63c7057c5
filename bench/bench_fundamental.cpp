// SPDX-License-Identifier: MIT
// make bench: microseconds per call of tvg's fundamental-matrix estimators and of OpenCV's
// cv::findFundamentalMat(FM_8POINT) on the same data in the same run, n = 100 and n = 1000.
// Data: the forward scene of tests/sim.h (both epipoles inside the images), sigma = 1 px. Each
// figure is the median of 21 rounds; every round times a batch of each candidate in turn.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

using Clock = std::chrono::steady_clock;

// Interleaved timing: every round times one batch of each candidate in turn, so that a slow
// phase of the machine hits all of them alike; the figure is the median over the rounds.
struct Timer {
    std::vector<std::function<void()>> fns;
    std::vector<int> reps;
    std::vector<std::vector<double>> samples;

    size_t add(std::function<void()> f)
    {
        int r = 1;
        for (;;) { // a batch of ~5 ms
            const auto t0 = Clock::now();
            for (int i = 0; i < r; i++)
                f();
            if (std::chrono::duration<double>(Clock::now() - t0).count() > 0.005)
                break;
            r *= 2;
        }
        fns.push_back(std::move(f));
        reps.push_back(r);
        samples.emplace_back();
        return fns.size() - 1;
    }

    void run(int rounds)
    {
        for (int k = 0; k < rounds; k++)
            for (size_t j = 0; j < fns.size(); j++) {
                const auto t0 = Clock::now();
                for (int i = 0; i < reps[j]; i++)
                    fns[j]();
                samples[j].push_back(std::chrono::duration<double>(Clock::now() - t0).count() *
                                     1e6 / reps[j]);
            }
    }

    double median_us(size_t j) const
    {
        std::vector<double> t = samples[j];
        std::sort(t.begin(), t.end());
        return t[t.size() / 2];
    }
};

struct Method {
    const char *name;
    int id;
};

} // namespace

int main()
{
    const Method methods[] = {{"8POINT", TVG_FUNDAMENTAL_8POINT},
                              {"LS", TVG_FUNDAMENTAL_LS},
                              {"HYPERLS", TVG_FUNDAMENTAL_HYPERLS},
                              {"ML", TVG_FUNDAMENTAL_ML}};
    const size_t nm = sizeof methods / sizeof *methods;
    std::printf("tvg %s fundamental-matrix benchmark: us per call (median of 21 interleaved "
                "rounds), forward scene, sigma = 1 px\n",
                tvg_version_string());
    std::printf("%-26s %12s %12s\n", "method", "n = 100", "n = 1000");
    const size_t sizes[2] = {100, 1000};
    std::vector<double> times[2];
    double cv_time[2];
    int iters[2][8];
    static double F[9];
    for (int s = 0; s < 2; s++) {
        const size_t n = sizes[s];
        sim_fscene sc;
        sim_fscene_config(SIM_F_FORWARD, &sc);
        sim_rng r;
        sim_seed(&r, 42 + (uint64_t)s);
        std::vector<double> t1(2 * n), t2(2 * n), p1(2 * n), p2(2 * n);
        sim_fscene_points(&sc, &r, n, t1.data(), t2.data());
        sim_noise(&r, t1.data(), p1.data(), n, 1.0);
        sim_noise(&r, t2.data(), p2.data(), n, 1.0);
        Timer timer;
        for (size_t k = 0; k < nm; k++) {
            tvg_fundamental_result res;
            tvg_fundamental_result_init(&res);
            if (tvg_fundamental_estimate(p1.data(), p2.data(), n, methods[k].id, nullptr, F,
                                         &res) != TVG_OK) {
                std::fprintf(stderr, "%s failed\n", methods[k].name);
                return 1;
            }
            iters[s][k] = res.iterations;
            const double *a = p1.data(), *b = p2.data();
            const int id = methods[k].id;
            timer.add(
                [a, b, n, id] { tvg_fundamental_estimate(a, b, n, id, nullptr, F, nullptr); });
        }
        // OpenCV takes the same interleaved doubles as Point2d vectors (the API layout).
        std::vector<cv::Point2d> c1(n), c2(n);
        for (size_t i = 0; i < n; i++) {
            c1[i] = cv::Point2d(p1[2 * i], p1[2 * i + 1]);
            c2[i] = cv::Point2d(p2[2 * i], p2[2 * i + 1]);
        }
        const size_t cv_slot = timer.add(
            [&c1, &c2] { cv::Mat f = cv::findFundamentalMat(c1, c2, cv::FM_8POINT); });
        timer.run(21);
        for (size_t k = 0; k < cv_slot; k++)
            times[s].push_back(timer.median_us(k));
        cv_time[s] = timer.median_us(cv_slot);
    }
    for (size_t k = 0; k < nm; k++) {
        char label[64];
        if (methods[k].id == TVG_FUNDAMENTAL_ML)
            std::snprintf(label, sizeof label, "tvg ML (%d/%d it)", iters[0][k], iters[1][k]);
        else
            std::snprintf(label, sizeof label, "tvg %s", methods[k].name);
        std::printf("%-26s %12.1f %12.1f\n", label, times[0][k], times[1][k]);
    }
    std::printf("%-26s %12.1f %12.1f\n", "OpenCV FM_8POINT", cv_time[0], cv_time[1]);
    std::printf(
        "\nratio tvg / OpenCV findFundamentalMat(FM_8POINT)   (goal: HYPERLS <= 1, ML <= 3)\n");
    for (size_t k = 0; k < nm; k++)
        std::printf("%-26s %12.2f %12.2f\n", methods[k].name, times[0][k] / cv_time[0],
                    times[1][k] / cv_time[1]);
    return 0;
}
