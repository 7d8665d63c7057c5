// SPDX-License-Identifier: MIT
// Real images: SIFT matches (OpenCV, ratio test 0.8) between graf1 and graf3 of Debian's
// opencv-doc data, tvg_homography_robust beside cv::findHomography(RANSAC, 3.0), the error of each
// against the ground truth H1to3p over a grid covering graf1, and the panorama (graf1 warped onto
// graf3) as a PNG; then box.png found in box_in_scene.png (no ground truth: inliers and the
// outlined box).
//   panorama DATA_DIR OUT_DIR [--check] [--seeds K]
// --check exits non-zero unless tvg's mean ground-truth error is <= 1 px for every seed tried.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <tvg.h>

namespace {

struct Matches {
    std::vector<cv::Point2d> p1, p2;
};

Matches sift_matches(const cv::Mat &a, const cv::Mat &b)
{
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    sift->detectAndCompute(a, cv::noArray(), ka, da);
    sift->detectAndCompute(b, cv::noArray(), kb, db);
    cv::BFMatcher matcher(cv::NORM_L2);
    std::vector<std::vector<cv::DMatch>> knn;
    matcher.knnMatch(da, db, knn, 2);
    Matches m;
    for (const auto &k : knn)
        if (k.size() == 2 && k[0].distance < 0.8f * k[1].distance) {
            m.p1.push_back(ka[k[0].queryIdx].pt);
            m.p2.push_back(kb[k[0].trainIdx].pt);
        }
    return m;
}

cv::Point2d apply(const cv::Matx33d &H, double x, double y)
{
    const cv::Vec3d v = H * cv::Vec3d(x, y, 1);
    return cv::Point2d(v[0] / v[2], v[1] / v[2]);
}

// Mean and max distance between H-mapped and truth-mapped points of a 20x20 grid over image 1.
void grid_error(const cv::Matx33d &H, const cv::Matx33d &Ht, cv::Size size, double *mean,
                double *max)
{
    double sum = 0, mx = 0;
    int count = 0;
    for (int i = 0; i < 20; i++)
        for (int j = 0; j < 20; j++) {
            const double x = (size.width - 1) * j / 19.0, y = (size.height - 1) * i / 19.0;
            const double d = cv::norm(apply(H, x, y) - apply(Ht, x, y));
            sum += d;
            mx = std::max(mx, d);
            count++;
        }
    *mean = sum / count;
    *max = mx;
}

cv::Matx33d to_matx(const double *H)
{
    return cv::Matx33d(H[0], H[1], H[2], H[3], H[4], H[5], H[6], H[7], H[8]);
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s DATA_DIR OUT_DIR [--check] [--seeds K]\n", argv[0]);
        return 2;
    }
    const std::string data = argv[1], out = argv[2];
    bool check = false;
    int seeds = 1;
    for (int i = 3; i < argc; i++) {
        if (!std::strcmp(argv[i], "--check"))
            check = true;
        else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
            seeds = std::atoi(argv[++i]);
    }
    const cv::Mat g1 = cv::imread(data + "/graf1.png"), g3 = cv::imread(data + "/graf3.png");
    cv::FileStorage fs(data + "/H1to3p.xml", cv::FileStorage::READ);
    cv::Mat Hgt;
    fs["H13"] >> Hgt;
    if (g1.empty() || g3.empty() || Hgt.empty()) {
        std::fprintf(stderr, "panorama: cannot read graf1.png, graf3.png, H1to3p.xml in %s\n",
                     data.c_str());
        return 2;
    }
    const cv::Matx33d Ht(Hgt);
    const Matches m = sift_matches(g1, g3);
    const size_t n = m.p1.size();
    std::printf("graf1 -> graf3: %zu SIFT matches (ratio test 0.8)\n", n);

    cv::Mat cv_mask;
    const cv::Mat Hcv = cv::findHomography(m.p1, m.p2, cv::RANSAC, 3.0, cv_mask);
    double cmean, cmax;
    grid_error(cv::Matx33d(Hcv), Ht, g1.size(), &cmean, &cmax);
    std::printf("%-34s %8s %8s %9s\n", "", "mean px", "max px", "inliers");
    std::printf("%-34s %8.3f %8.3f %9d\n", "cv::findHomography(RANSAC, 3.0)", cmean, cmax,
                cv::countNonZero(cv_mask));

    double worst = 0, H[9];
    std::vector<unsigned char> mask(n);
    for (int seed = 0; seed < seeds; seed++) {
        tvg_robust_options opt;
        tvg_robust_options_init(&opt);
        opt.seed = (uint64_t)seed;
        tvg_robust_result res;
        tvg_robust_result_init(&res);
        const int st = tvg_homography_robust(&m.p1[0].x, &m.p2[0].x, n, &opt, nullptr, H,
                                             mask.data(), &res);
        if (st != TVG_OK) {
            std::fprintf(stderr, "tvg: %s\n", tvg_strerror(st));
            return 1;
        }
        double mean, mx;
        grid_error(to_matx(H), Ht, g1.size(), &mean, &mx);
        worst = std::max(worst, mean);
        char label[64];
        std::snprintf(label, sizeof label, "tvg_homography_robust (seed %d)", seed);
        std::printf("%-34s %8.3f %8.3f %9llu  (%d trials, inlier RMS %.2f px)\n", label, mean, mx,
                    (unsigned long long)res.n_inliers, res.trials, res.inlier_rms);
    }
    if (seeds > 1)
        std::printf("worst mean error over %d seeds: %.3f px\n", seeds, worst);

    // The panorama: graf1 warped onto graf3 with the last tvg H, blended.
    cv::Mat warped, pano;
    cv::warpPerspective(g1, warped, cv::Mat(to_matx(H)), g3.size());
    cv::addWeighted(g3, 0.5, warped, 0.5, 0, pano);
    cv::imwrite(out + "/panorama_graf.png", pano);

    // box.png in box_in_scene.png
    const cv::Mat b = cv::imread(data + "/box.png"), scene = cv::imread(data + "/box_in_scene.png");
    if (!b.empty() && !scene.empty()) {
        const Matches mb = sift_matches(b, scene);
        std::vector<unsigned char> mk(mb.p1.size());
        double Hb[9];
        tvg_robust_result res;
        tvg_robust_result_init(&res);
        const int st = tvg_homography_robust(&mb.p1[0].x, &mb.p2[0].x, mb.p1.size(), nullptr,
                                             nullptr, Hb, mk.data(), &res);
        cv::Mat cmask;
        cv::findHomography(mb.p1, mb.p2, cv::RANSAC, 3.0, cmask);
        std::printf("box -> box_in_scene: %zu matches; tvg %s, %llu inliers (RMS %.2f px); "
                    "OpenCV RANSAC %d inliers\n",
                    mb.p1.size(), tvg_strerror(st), (unsigned long long)res.n_inliers,
                    res.inlier_rms, cv::countNonZero(cmask));
        if (st == TVG_OK) {
            const cv::Matx33d Hm = to_matx(Hb);
            const cv::Point2d c[4] = {apply(Hm, 0, 0), apply(Hm, b.cols, 0),
                                      apply(Hm, b.cols, b.rows), apply(Hm, 0, b.rows)};
            cv::Mat shown = scene.clone();
            for (int k = 0; k < 4; k++)
                cv::line(shown, c[k], c[(k + 1) % 4], cv::Scalar(0, 255, 0), 3);
            cv::imwrite(out + "/box_in_scene.png", shown);
        }
    }
    std::printf("wrote %s/panorama_graf.png and %s/box_in_scene.png\n", out.c_str(), out.c_str());
    if (check && !(worst <= 1.0)) {
        std::printf("panorama: FAILED, tvg's mean ground-truth error %.3f px > 1 px\n", worst);
        return 1;
    }
    return 0;
}
