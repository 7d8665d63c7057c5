// SPDX-License-Identifier: MIT
// make bench: tvg_homography_robust against cv::findHomography(RANSAC, 3.0) on the same SIFT
// matches of graf1 -> graf3 (opencv-doc), microseconds per call (median of 15 interleaved rounds).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tvg.h"

int main(int argc, char **argv)
{
    const std::string data = argc > 1 ? argv[1] : "/usr/share/doc/opencv-doc/examples/data";
    const cv::Mat a = cv::imread(data + "/graf1.png"), b = cv::imread(data + "/graf3.png");
    if (a.empty() || b.empty()) {
        std::fprintf(stderr, "bench_robust: no graf images in %s\n", data.c_str());
        return 1;
    }
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    sift->detectAndCompute(a, cv::noArray(), ka, da);
    sift->detectAndCompute(b, cv::noArray(), kb, db);
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(da, db, knn, 2);
    std::vector<cv::Point2d> p1, p2;
    for (const auto &k : knn)
        if (k.size() == 2 && k[0].distance < 0.8f * k[1].distance) {
            p1.push_back(ka[k[0].queryIdx].pt);
            p2.push_back(kb[k[0].trainIdx].pt);
        }
    const size_t n = p1.size();
    std::vector<unsigned char> mask(n);
    double H[9];
    using Clock = std::chrono::steady_clock;
    std::vector<double> t_tvg, t_cv;
    for (int r = 0; r < 15; r++) {
        auto t0 = Clock::now();
        for (int k = 0; k < 10; k++) {
            tvg_robust_options o;
            tvg_robust_options_init(&o);
            o.seed = (uint64_t)k;
            tvg_homography_robust(&p1[0].x, &p2[0].x, n, &o, nullptr, H, mask.data(), nullptr);
        }
        t_tvg.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e6 / 10);
        t0 = Clock::now();
        for (int k = 0; k < 10; k++)
            cv::findHomography(p1, p2, cv::RANSAC, 3.0);
        t_cv.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e6 / 10);
    }
    std::sort(t_tvg.begin(), t_tvg.end());
    std::sort(t_cv.begin(), t_cv.end());
    std::printf("robust homography, graf1 -> graf3, %zu SIFT matches: us per call\n", n);
    std::printf("  tvg_homography_robust (FNS refit)   %9.1f\n", t_tvg[7]);
    std::printf("  cv::findHomography(RANSAC, 3.0)     %9.1f\n", t_cv[7]);
    std::printf("  ratio tvg / OpenCV                  %9.2f\n", t_tvg[7] / t_cv[7]);
    return 0;
}
