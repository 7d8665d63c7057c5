// SPDX-License-Identifier: MIT
// make bench: microseconds per call of every tvg homography method and of OpenCV's
// cv::findHomography(src, dst, 0) on the same data in the same run, N = 100 and N = 1000.
// Data: the plane of SPEC configuration A (image 1 grid region [400, 780]^2 sampled at random),
// sigma = 1 px. Each figure is the median of 21 rounds; every round times a batch of each
// candidate in turn. Time is the process's CPU time (CLOCK_PROCESS_CPUTIME_ID), which also counts
// any threads of the LAPACK/BLAS backend and of OpenCV, and does not count the time the process
// waits for a core: on a machine shared with other jobs, wall-clock medians of the same run
// varied by 2x and more.
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

double cpu_seconds()
{
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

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
            const double t0 = cpu_seconds();
            for (int i = 0; i < r; i++)
                f();
            if ((cpu_seconds() - t0) > 0.005)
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
                const double t0 = cpu_seconds();
                for (int i = 0; i < reps[j]; i++)
                    fns[j]();
                samples[j].push_back((cpu_seconds() - t0) * 1e6 / reps[j]);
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
    const Method methods[] = {{"LS", TVG_HOMOGRAPHY_LS},
                              {"DLT", TVG_HOMOGRAPHY_DLT},
                              {"Taubin", TVG_HOMOGRAPHY_TAUBIN},
                              {"HyperLS", TVG_HOMOGRAPHY_HYPERLS},
                              {"FNS", TVG_HOMOGRAPHY_FNS},
                              {"ONESTEP", TVG_HOMOGRAPHY_ONESTEP}};
    std::printf("tvg %s homography benchmark: us of CPU time per call (median of 21 interleaved "
                "rounds), sigma = 1 px\n",
                tvg_version_string());
    std::printf("%-22s %12s %12s\n", "method", "N = 100", "N = 1000");
    double H[9], Ht[9];
    sim_h_pixels(SIM_HN, SIM_F0, Ht);
    std::vector<double> times[2];
    double cv_time[2];
    std::vector<int> iters[2];
    const size_t sizes[2] = {100, 1000};
    std::vector<double> p1s[2], p2s[2];
    for (int s = 0; s < 2; s++) {
        const size_t n = sizes[s];
        sim_rng r;
        sim_seed(&r, 42 + (uint64_t)s);
        std::vector<double> p1(2 * n), p2(2 * n);
        for (size_t i = 0; i < n; i++) {
            double x = 400 + 380 * sim_uniform(&r), y = 400 + 380 * sim_uniform(&r), u, v;
            sim_apply(Ht, x, y, &u, &v);
            p1[2 * i] = x + sim_gauss(&r);
            p1[2 * i + 1] = y + sim_gauss(&r);
            p2[2 * i] = u + sim_gauss(&r);
            p2[2 * i + 1] = v + sim_gauss(&r);
        }
        Timer timer;
        for (const Method &m : methods) {
            tvg_homography_result res;
            tvg_homography_result_init(&res);
            if (tvg_homography_estimate(p1.data(), p2.data(), n, m.id, nullptr, H, &res) !=
                TVG_OK) {
                std::fprintf(stderr, "%s failed\n", m.name);
                return 1;
            }
            iters[s].push_back(res.iterations);
            const double *a = p1.data(), *b = p2.data();
            const int id = m.id;
            timer.add(
                [a, b, n, id, &H] { tvg_homography_estimate(a, b, n, id, nullptr, H, nullptr); });
        }
        // OpenCV takes the same interleaved doubles as Point2d vectors (the API layout).
        std::vector<cv::Point2d> c1(n), c2(n);
        for (size_t i = 0; i < n; i++) {
            c1[i] = cv::Point2d(p1[2 * i], p1[2 * i + 1]);
            c2[i] = cv::Point2d(p2[2 * i], p2[2 * i + 1]);
        }
        const size_t cv_slot = timer.add([&c1, &c2] { cv::Mat h = cv::findHomography(c1, c2, 0); });
        timer.run(21);
        for (size_t k = 0; k < cv_slot; k++)
            times[s].push_back(timer.median_us(k));
        cv_time[s] = timer.median_us(cv_slot);
    }
    for (size_t k = 0; k < sizeof methods / sizeof *methods; k++) {
        char label[64];
        std::snprintf(label, sizeof label, "tvg %s%s", methods[k].name,
                      methods[k].id == TVG_HOMOGRAPHY_FNS ? " (iter)" : "");
        if (methods[k].id == TVG_HOMOGRAPHY_FNS)
            std::snprintf(label, sizeof label, "tvg FNS (%d/%d it)", iters[0][k], iters[1][k]);
        std::printf("%-22s %12.1f %12.1f\n", label, times[0][k], times[1][k]);
    }
    std::printf("%-22s %12.1f %12.1f\n", "OpenCV findHomography", cv_time[0], cv_time[1]);
    std::printf("\nratio tvg / OpenCV findHomography(0)   (goal: HyperLS <= 0.4, FNS <= 0.8)\n");
    for (size_t k = 0; k < sizeof methods / sizeof *methods; k++)
        std::printf("%-22s %12.2f %12.2f\n", methods[k].name, times[0][k] / cv_time[0],
                    times[1][k] / cv_time[1]);

    // Accuracy on the same data: E (eq. 46) / KCR over 300 trials, SPEC configurations A and C.
    std::printf("\naccuracy, E/KCR over 300 trials (1.00 = the bound)\n");
    std::printf("%-8s %6s %10s %10s %10s %10s\n", "config", "sigma", "OpenCV", "HyperLS", "ONESTEP",
                "FNS");
    for (int c = 0; c < 2; c++) {
        double q1[2 * SIM_N], q2[2 * SIM_N], r1[2 * SIM_N], r2[2 * SIM_N], Hc[9], kcr, err;
        if (c == 0)
            sim_config_A(q1, q2, Hc);
        else
            sim_config_C(q1, q2, Hc);
        tvg_homography_kcr(q1, q2, SIM_N, Hc, SIM_F0, &kcr, nullptr);
        const double sigma = c == 0 ? 1.0 : 0.5;
        const int ids[3] = {TVG_HOMOGRAPHY_HYPERLS, TVG_HOMOGRAPHY_ONESTEP, TVG_HOMOGRAPHY_FNS};
        double sum[4] = {0, 0, 0, 0};
        sim_rng r;
        sim_seed(&r, 7 + (uint64_t)c);
        for (int t = 0; t < 300; t++) {
            sim_noise(&r, q1, r1, SIM_N, sigma);
            sim_noise(&r, q2, r2, SIM_N, sigma);
            std::vector<cv::Point2d> c1(SIM_N), c2(SIM_N);
            for (int i = 0; i < SIM_N; i++) {
                c1[i] = cv::Point2d(r1[2 * i], r1[2 * i + 1]);
                c2[i] = cv::Point2d(r2[2 * i], r2[2 * i + 1]);
            }
            cv::Mat h = cv::findHomography(c1, c2, 0);
            double Hcv[9];
            for (int i = 0; i < 9; i++)
                Hcv[i] = h.at<double>(i / 3, i % 3);
            tvg_homography_error(Hcv, Hc, SIM_F0, &err);
            sum[0] += err * err;
            for (int k = 0; k < 3; k++) {
                tvg_homography_estimate(r1, r2, SIM_N, ids[k], nullptr, H, nullptr);
                tvg_homography_error(H, Hc, SIM_F0, &err);
                sum[k + 1] += err * err;
            }
        }
        std::printf("%-8s %6.1f", c == 0 ? "A" : "C", sigma);
        for (int k = 0; k < 4; k++)
            std::printf(" %10.2f", std::sqrt(sum[k] / 300) / (kcr * sigma));
        std::printf("\n");
    }
    return 0;
}
