// SPDX-License-Identifier: MIT
// make bench: tvg_fundamental_robust against cv::findFundamentalMat(FM_RANSAC) and
// (USAC_MAGSAC) on the same SIFT matches (opencv-doc), threshold 1 px: milliseconds per call,
// median of 9 interleaved rounds, and on aloe (rectified: the true F is [0 0 0; 0 0 -1; 0 1 0])
// the error of each F: the RMS distance in image 2 between the true and the estimated epipolar
// lines of a 10 x 10 grid of image 1.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tvg.h"

namespace {

struct Matches {
    std::vector<cv::Point2d> p1, p2;
    cv::Size size;
};

bool sift_matches(const std::string &a_path, const std::string &b_path, Matches &m)
{
    const cv::Mat a = cv::imread(a_path), b = cv::imread(b_path);
    if (a.empty() || b.empty())
        return false;
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    sift->detectAndCompute(a, cv::noArray(), ka, da);
    sift->detectAndCompute(b, cv::noArray(), kb, db);
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(da, db, knn, 2);
    for (const auto &k : knn)
        if (k.size() == 2 && k[0].distance < 0.8f * k[1].distance) {
            m.p1.push_back(ka[k[0].queryIdx].pt);
            m.p2.push_back(kb[k[0].trainIdx].pt);
        }
    m.size = a.size();
    return true;
}

double f_error(const cv::Matx33d &F, const cv::Matx33d &Ft, cv::Size size)
{
    double sum = 0;
    int count = 0;
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++) {
            const cv::Vec3d x1((j + 0.5) * size.width / 10.0, (i + 0.5) * size.height / 10.0, 1);
            const cv::Vec3d lt = Ft * x1, le = F * x1;
            for (int k = 0; k < 5; k++) {
                const double x = (k + 0.5) * size.width / 5.0;
                const cv::Vec3d x2(x, -(lt[0] * x + lt[2]) / lt[1], 1);
                const double d = le.dot(x2) / std::hypot(le[0], le[1]);
                sum += d * d;
                count++;
            }
        }
    return std::sqrt(sum / count);
}

double ms_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char **argv)
{
    const std::string data = argc > 1 ? argv[1] : "/usr/share/doc/opencv-doc/examples/data";
    const struct {
        const char *name, *a, *b;
        bool truth;
    } pairs[] = {{"aloe", "aloeL.jpg", "aloeR.jpg", true},
                 {"leuven", "leuvenA.jpg", "leuvenB.jpg", false},
                 {"stereo 01", "left01.jpg", "right01.jpg", false}};
    const cv::Matx33d Ft(0, 0, 0, 0, 0, -1, 0, 1, 0);
    std::printf("robust F, threshold 1 px, ms per call (median of 9 interleaved rounds)\n");
    std::printf("  %-10s %6s %12s %12s %12s %9s %9s\n", "pair", "n", "tvg", "FM_RANSAC",
                "USAC_MAGSAC", "tvg/RANS", "tvg/MAGS");
    for (const auto &p : pairs) {
        Matches m;
        if (!sift_matches(data + "/" + p.a, data + "/" + p.b, m) || m.p1.size() < 8)
            continue;
        const size_t n = m.p1.size();
        std::vector<unsigned char> mask(n);
        std::vector<double> tt, tr, tm;
        double F[9] = {0};
        cv::Mat Fr, Fm;
        int st = TVG_OK;
        for (int r = 0; r < 9; r++) {
            tvg_robust_options o;
            tvg_robust_options_init(&o);
            o.threshold = 1.0;
            o.seed = (uint64_t)r;
            auto t0 = std::chrono::steady_clock::now();
            st = tvg_fundamental_robust(&m.p1[0].x, &m.p2[0].x, n, &o, nullptr, F, mask.data(),
                                        nullptr);
            tt.push_back(ms_since(t0));
            t0 = std::chrono::steady_clock::now();
            Fr = cv::findFundamentalMat(m.p1, m.p2, cv::FM_RANSAC, 1.0, 0.999);
            tr.push_back(ms_since(t0));
            t0 = std::chrono::steady_clock::now();
            Fm = cv::findFundamentalMat(m.p1, m.p2, cv::USAC_MAGSAC, 1.0, 0.999);
            tm.push_back(ms_since(t0));
        }
        std::printf("  %-10s %6zu %12.2f %12.2f %12.2f %9.2f %9.2f\n", p.name, n, median(tt),
                    median(tr), median(tm), median(tt) / median(tr), median(tt) / median(tm));
        if (p.truth && st == TVG_OK && Fr.rows == 3 && Fm.rows == 3)
            std::printf("  %-10s error against the true F: tvg %.2f px, FM_RANSAC %.2f px, "
                        "USAC_MAGSAC %.2f px\n",
                        p.name, f_error(cv::Matx33d(F), Ft, m.size),
                        f_error(cv::Matx33d((double *)Fr.ptr()), Ft, m.size),
                        f_error(cv::Matx33d((double *)Fm.ptr()), Ft, m.size));
    }
    return 0;
}
