// SPDX-License-Identifier: MIT
// make bench: nanoseconds per point of tvg's corrections and OpenCV's cv::correctMatches and
// cv::triangulatePoints on the same 100 000 points in the same run, for the camera set-ups of
// docs/SPEC.md section 6 (lateral, forward) and the forward scene near the epipoles of tests/sim.h
// (fwd-near), at sigma 0.5 and 2 px; and on how many points OpenCV is off the minimum: its
// reprojection error above tvg's OPTIMAL (exact to ~1e-9 relative, tests/ceres_check.cpp) by more
// than 1e-8 and 1e-6 relative.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

using Clock = std::chrono::steady_clock;

// Median over interleaved rounds (every round runs each candidate once), in ns per point.
std::vector<double> time_interleaved(const std::vector<std::function<void()>> &fns, int rounds,
                                     size_t n)
{
    std::vector<std::vector<double>> t(fns.size());
    for (int r = 0; r < rounds; r++)
        for (size_t j = 0; j < fns.size(); j++) {
            const auto t0 = Clock::now();
            fns[j]();
            t[j].push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e9 /
                           (double)n);
        }
    std::vector<double> med;
    for (auto &v : t) {
        std::sort(v.begin(), v.end());
        med.push_back(v[v.size() / 2]);
    }
    return med;
}

} // namespace

int main()
{
    const size_t n = 100000;
    std::printf("tvg %s triangulation benchmark: ns per point, %zu points, median of 5 rounds\n",
                tvg_version_string(), n);
    std::printf("%-9s %5s %9s %9s %9s %11s %11s %9s | %8s %8s | %s\n", "config", "sigma", "OPTIMAL",
                "1ST_ORDER", "H-S", "cv::correct", "cv::triang", "tvg DLT", "cv/OPT", "cv/H-S",
                "OpenCV off the minimum: E > (1+1e-8) / (1+1e-6) E_min");
    for (int cfg = 0; cfg < SIM_N_STEREO; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        double F[9];
        tvg_fundamental_from_cameras(s.P1, s.P2, F);
        for (double sigma : {0.5, 2.0}) {
            sim_rng r;
            sim_seed(&r, 9 + (uint64_t)cfg);
            std::vector<double> p1(2 * n), p2(2 * n), q1(2 * n), q2(2 * n), X(4 * n);
            for (size_t i = 0; i < n; i++) { // random true points of the scene
                double W[4], a[2], b[2];
                sim_stereo_random_point(&s, &r, W);
                sim_project(s.P1, W, a);
                sim_project(s.P2, W, b);
                p1[2 * i] = a[0] + sigma * sim_gauss(&r);
                p1[2 * i + 1] = a[1] + sigma * sim_gauss(&r);
                p2[2 * i] = b[0] + sigma * sim_gauss(&r);
                p2[2 * i + 1] = b[1] + sigma * sim_gauss(&r);
            }
            cv::Mat Fm(3, 3, CV_64F, F), P1m(3, 4, CV_64F, s.P1), P2m(3, 4, CV_64F, s.P2);
            cv::Mat m1(1, (int)n, CV_64FC2, p1.data()), m2(1, (int)n, CV_64FC2, p2.data());
            cv::Mat c1, c2, t1(2, (int)n, CV_64F), t2(2, (int)n, CV_64F), X4;
            for (size_t i = 0; i < n; i++) {
                t1.at<double>(0, (int)i) = p1[2 * i];
                t1.at<double>(1, (int)i) = p1[2 * i + 1];
                t2.at<double>(0, (int)i) = p2[2 * i];
                t2.at<double>(1, (int)i) = p2[2 * i + 1];
            }
            auto corr = [&](int m) {
                return [&, m] {
                    tvg_correct_matches(F, p1.data(), p2.data(), n, m, nullptr, q1.data(),
                                        q2.data(), nullptr, nullptr, nullptr);
                };
            };
            const std::vector<std::function<void()>> fns = {
                corr(TVG_CORRECT_OPTIMAL),
                corr(TVG_CORRECT_FIRST_ORDER),
                corr(TVG_CORRECT_HARTLEY_STURM),
                [&] { cv::correctMatches(Fm, m1, m2, c1, c2); },
                [&] { cv::triangulatePoints(P1m, P2m, t1, t2, X4); },
                [&] { tvg_triangulate_dlt(s.P1, s.P2, p1.data(), p2.data(), n, X.data()); }};
            const std::vector<double> t = time_interleaved(fns, 5, n);
            // Accuracy of OpenCV against tvg's minimum on the same points: the reprojection
            // error of each, with a floor for points already on the constraint.
            std::vector<double> e(n);
            tvg_correct_matches(F, p1.data(), p2.data(), n, TVG_CORRECT_OPTIMAL, nullptr, q1.data(),
                                q2.data(), e.data(), nullptr, nullptr);
            cv::correctMatches(Fm, m1, m2, c1, c2);
            size_t off8 = 0, off6 = 0;
            const double *o1 = c1.ptr<double>(), *o2 = c2.ptr<double>();
            for (size_t i = 0; i < n; i++) {
                double ec = 0;
                for (size_t k = 2 * i; k < 2 * i + 2; k++)
                    ec += (o1[k] - p1[k]) * (o1[k] - p1[k]) + (o2[k] - p2[k]) * (o2[k] - p2[k]);
                off8 += !(ec <= e[i] * (1 + 1e-8) + 1e-12);
                off6 += !(ec <= e[i] * (1 + 1e-6) + 1e-12);
            }
            std::printf(
                "%-9s %5.1f %9.1f %9.1f %9.1f %11.1f %11.1f %9.1f | %8.0f %8.2f | %5.1f%% / "
                "%5.1f%%\n",
                sim_stereo_name(cfg), sigma, t[0], t[1], t[2], t[3], t[4], t[5], t[3] / t[0],
                t[3] / t[2], 100.0 * (double)off8 / (double)n, 100.0 * (double)off6 / (double)n);
        }
    }
    std::printf(
        "(cv/OPT: how many times faster tvg OPTIMAL is than cv::correctMatches; goal >= 100, "
        "and OPTIMAL <= 40 ns; cv/H-S >= 3: Hartley-Sturm at most 1/3 of OpenCV's time)\n");
    return 0;
}
