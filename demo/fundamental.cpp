// SPDX-License-Identifier: MIT
// make demo: the pipeline from raw images to 3-D points on real pairs (opencv-doc): SIFT matches,
// robust F, optimal correction, relative pose, triangulation, tvg beside OpenCV
// (findFundamentalMat FM_RANSAC and USAC_MAGSAC, correctMatches, recoverPose, triangulatePoints).
//  - aloeL / aloeR: a rectified Middlebury pair: the true F is [0 0 0; 0 0 -1; 0 1 0].
//  - leuvenA / leuvenB: the camera matrix of essential_mat_data.txt (no true F).
//  - left01..14 / right01..14: OpenCV's stereo-calibration pairs (13), a chessboard in front of a
//    nearly rectified rig: a dominant plane. Their true F, K1, K2 and distortion come from
//    cv::stereoCalibrate on the chessboard corners of all 13 pairs (independent of the matches);
//    the SIFT matches are undistorted with them.
// Error of an F against the truth: the RMS distance, in image 2, between points of the true
// epipolar lines of a 10 x 10 grid of image 1 and the estimated lines (px). Wrong: above 10 px.
// Usage: fundamental DATA_DIR OUT_DIR [SEEDS]: with SEEDS, tvg also runs with seeds 0..SEEDS-1 on
// every pair with a true F, and the counts over all runs are printed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tvg.h"

namespace {

const double THRESHOLD = 1.0; // pixels, for every estimator
const double WRONG_PX = 10.0;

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
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(da, db, knn, 2);
    Matches m;
    for (const auto &k : knn)
        if (k.size() == 2 && k[0].distance < 0.8f * k[1].distance) {
            m.p1.push_back(ka[k[0].queryIdx].pt);
            m.p2.push_back(kb[k[0].trainIdx].pt);
        }
    return m;
}

cv::Matx33d to_matx(const double *F)
{
    return cv::Matx33d(F[0], F[1], F[2], F[3], F[4], F[5], F[6], F[7], F[8]);
}

// RMS distance of points of the true epipolar lines from the estimated ones, image 2, pixels.
double f_error(const cv::Matx33d &F, const cv::Matx33d &Ft, cv::Size size)
{
    double sum = 0;
    int count = 0;
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++) {
            const cv::Vec3d x1((j + 0.5) * size.width / 10.0, (i + 0.5) * size.height / 10.0, 1);
            const cv::Vec3d lt = Ft * x1, le = F * x1;
            for (int k = 0; k < 5; k++) {
                // a point of the true line: at x across the image (lines are not vertical here)
                const double x = (k + 0.5) * size.width / 5.0;
                if (std::fabs(lt[1]) < 1e-12)
                    continue;
                const cv::Vec3d x2(x, -(lt[0] * x + lt[2]) / lt[1], 1);
                const double d = le.dot(x2) / std::hypot(le[0], le[1]);
                sum += d * d;
                count++;
            }
        }
    return count ? std::sqrt(sum / count) : HUGE_VAL;
}

std::string epipole(const cv::Matx33d &F)
{
    cv::SVD svd(cv::Mat(F.t()), cv::SVD::FULL_UV); // F^T e2 = 0
    const cv::Mat e = svd.vt.row(2);
    const double x = e.at<double>(0), y = e.at<double>(1), w = e.at<double>(2);
    char buf[64];
    if (std::fabs(w) < 1e-9 * std::hypot(x, y))
        std::snprintf(buf, sizeof buf, "(inf)");
    else
        std::snprintf(buf, sizeof buf, "(%.0f, %.0f)", x / w, y / w);
    return buf;
}

struct Camera {
    cv::Matx33d K;
    cv::Mat dist;
};

struct Pair {
    std::string name, a, b;
    bool has_truth = false, has_k = false, undistort = false;
    cv::Matx33d Ft;
    Camera c1, c2;
};

// The truth of the stereo-calibration pairs: chessboard corners (9 x 6) of every pair,
// each camera calibrated, then the pair with the intrinsics fixed.
bool stereo_truth(const std::string &data, const std::vector<std::string> &ids, Camera &c1,
                  Camera &c2, cv::Matx33d &F)
{
    const cv::Size board(9, 6);
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> i1, i2;
    cv::Size size;
    for (const auto &id : ids) {
        const cv::Mat a = cv::imread(data + "/left" + id + ".jpg", cv::IMREAD_GRAYSCALE);
        const cv::Mat b = cv::imread(data + "/right" + id + ".jpg", cv::IMREAD_GRAYSCALE);
        std::vector<cv::Point2f> ca, cb;
        if (a.empty() || b.empty() || !cv::findChessboardCorners(a, board, ca) ||
            !cv::findChessboardCorners(b, board, cb))
            continue;
        const cv::TermCriteria tc(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01);
        cv::cornerSubPix(a, ca, cv::Size(11, 11), cv::Size(-1, -1), tc);
        cv::cornerSubPix(b, cb, cv::Size(11, 11), cv::Size(-1, -1), tc);
        std::vector<cv::Point3f> o;
        for (int y = 0; y < board.height; y++)
            for (int x = 0; x < board.width; x++)
                o.emplace_back((float)x, (float)y, 0.f);
        obj.push_back(o);
        i1.push_back(ca);
        i2.push_back(cb);
        size = a.size();
    }
    if (obj.size() < 5)
        return false;
    cv::Mat K1, K2, d1, d2, R, T, E, Fm;
    std::vector<cv::Mat> rv, tv;
    cv::calibrateCamera(obj, i1, size, K1, d1, rv, tv);
    cv::calibrateCamera(obj, i2, size, K2, d2, rv, tv);
    const double rms = cv::stereoCalibrate(obj, i1, i2, K1, d1, K2, d2, size, R, T, E, Fm,
                                           cv::CALIB_FIX_INTRINSIC);
    std::printf("stereo truth: %zu pairs of chessboard corners, stereoCalibrate RMS %.3f px\n",
                obj.size(), rms);
    c1 = {cv::Matx33d((double *)K1.ptr()), d1};
    c2 = {cv::Matx33d((double *)K2.ptr()), d2};
    F = cv::Matx33d((double *)Fm.ptr());
    return true;
}

std::vector<cv::Point2d> undistorted(const std::vector<cv::Point2d> &p, const Camera &c)
{
    std::vector<cv::Point2d> q;
    cv::undistortPoints(p, q, cv::Mat(c.K), c.dist, cv::noArray(), cv::Mat(c.K));
    return q;
}

struct Outcome {
    int status = -1; // tvg status, or 0 / 1 for OpenCV (found or not)
    size_t inliers = 0;
    double error = HUGE_VAL;
    cv::Matx33d F;
    std::vector<unsigned char> mask;
};

void report(const char *who, const Outcome &o, const Pair &pr, cv::Size size, int &right,
            int &wrong, int &refused)
{
    if (o.status != TVG_OK) {
        std::printf("    %-22s %s\n", who,
                    o.status == TVG_EDEGENERATE ? "TVG_EDEGENERATE" : "failed");
        refused++;
        return;
    }
    std::printf("    %-22s inliers %4zu  epipole %-18s", who, o.inliers, epipole(o.F).c_str());
    if (pr.has_truth) {
        const bool bad = o.error > WRONG_PX;
        std::printf("  error %8.2f px%s", o.error, bad ? "  WRONG" : "");
        (bad ? wrong : right)++;
    }
    std::printf("\n");
    (void)size;
}

Outcome run_tvg(const Matches &m, uint64_t seed = 0)
{
    Outcome o;
    double F[9];
    tvg_robust_options opt;
    tvg_robust_result res;
    tvg_robust_options_init(&opt);
    tvg_robust_result_init(&res);
    opt.threshold = THRESHOLD;
    opt.seed = seed;
    o.mask.resize(m.p1.size());
    o.status = tvg_fundamental_robust(&m.p1[0].x, &m.p2[0].x, m.p1.size(), &opt, nullptr, F,
                                      o.mask.data(), &res);
    if (o.status == TVG_OK) {
        o.F = to_matx(F);
        o.inliers = res.n_inliers;
    }
    return o;
}

Outcome run_cv(const Matches &m, int method)
{
    Outcome o;
    cv::Mat mask;
    const cv::Mat F = cv::findFundamentalMat(m.p1, m.p2, method, THRESHOLD, 0.999, mask);
    o.status = F.rows == 3 ? TVG_OK : 1;
    if (o.status == TVG_OK) {
        o.F = cv::Matx33d((double *)F.ptr());
        o.inliers = (size_t)cv::countNonZero(mask);
        o.mask.assign(mask.begin<unsigned char>(), mask.end<unsigned char>());
    }
    return o;
}

// Reprojection RMS (px, both images) of X (4 x n homogeneous) in P1, P2, and the points in front.
void reprojection(const cv::Matx34d &P1, const cv::Matx34d &P2, const std::vector<cv::Vec4d> &X,
                  const std::vector<cv::Point2d> &p1, const std::vector<cv::Point2d> &p2,
                  double &rms, size_t &front)
{
    double sum = 0;
    front = 0;
    for (size_t i = 0; i < X.size(); i++) {
        const cv::Vec3d a = P1 * X[i], b = P2 * X[i];
        sum += std::pow(a[0] / a[2] - p1[i].x, 2) + std::pow(a[1] / a[2] - p1[i].y, 2) +
               std::pow(b[0] / b[2] - p2[i].x, 2) + std::pow(b[1] / b[2] - p2[i].y, 2);
        front += a[2] * X[i][3] > 0 && b[2] * X[i][3] > 0;
    }
    rms = std::sqrt(sum / (2.0 * (double)X.size()));
}

void select(const Matches &m, const std::vector<unsigned char> &mask, Matches &in)
{
    for (size_t i = 0; i < m.p1.size(); i++)
        if (mask[i]) {
            in.p1.push_back(m.p1[i]);
            in.p2.push_back(m.p2[i]);
        }
}

// tvg: correct, relative pose, triangulate; OpenCV: correctMatches, recoverPose (normalised
// points), triangulatePoints.
void pipelines(const Pair &pr, const Matches &m, const Outcome &t, const Outcome &c)
{
    if (t.status == TVG_OK) {
        Matches in;
        select(m, t.mask, in);
        const size_t n = in.p1.size();
        double F[9], E[9], R[9], tr[3], P1[12], P2[12];
        size_t front = 0;
        std::vector<cv::Point2d> q1(n), q2(n);
        for (int i = 0; i < 9; i++)
            F[i] = t.F.val[i];
        tvg_correct_matches(F, &in.p1[0].x, &in.p2[0].x, n, TVG_CORRECT_OPTIMAL, nullptr, &q1[0].x,
                            &q2[0].x, nullptr, nullptr, nullptr);
        if (tvg_relative_pose(F, pr.c1.K.val, pr.c2.K.val, &q1[0].x, &q2[0].x, n, E, R, tr,
                              &front) == TVG_OK) {
            const cv::Matx33d Rm(R);
            const cv::Matx34d P1m = pr.c1.K * cv::Matx34d::eye();
            const cv::Matx34d P2m = pr.c2.K * cv::Matx34d(R[0], R[1], R[2], tr[0], R[3], R[4], R[5],
                                                          tr[1], R[6], R[7], R[8], tr[2]);
            std::vector<cv::Vec4d> X(n);
            for (int i = 0; i < 12; i++) {
                P1[i] = P1m.val[i];
                P2[i] = P2m.val[i];
            }
            tvg_triangulate_optimal(P1, P2, &in.p1[0].x, &in.p2[0].x, n, TVG_CORRECT_OPTIMAL,
                                    nullptr, X[0].val, nullptr, nullptr);
            double rms;
            size_t fr;
            reprojection(P1m, P2m, X, in.p1, in.p2, rms, fr);
            std::printf(
                "    tvg pipeline:    %4zu points, %4zu in front, reprojection RMS %.3f px, "
                "t = (%.3f, %.3f, %.3f)\n",
                n, fr, rms, tr[0], tr[1], tr[2]);
            (void)Rm;
        }
    }
    if (c.status == TVG_OK) {
        Matches in;
        select(m, c.mask, in);
        const size_t n = in.p1.size();
        std::vector<cv::Point2d> q1, q2, n1, n2;
        cv::correctMatches(cv::Mat(c.F), in.p1, in.p2, q1, q2);
        const cv::Matx33d E = pr.c2.K.t() * c.F * pr.c1.K;
        cv::undistortPoints(q1, n1, cv::Mat(pr.c1.K), cv::noArray());
        cv::undistortPoints(q2, n2, cv::Mat(pr.c2.K), cv::noArray());
        cv::Mat R, tv;
        const int fr0 = cv::recoverPose(cv::Mat(E), n1, n2, cv::Mat::eye(3, 3, CV_64F), R, tv);
        const cv::Matx33d Rm((double *)R.ptr());
        const cv::Vec3d tm((double *)tv.ptr());
        const cv::Matx34d P1m = pr.c1.K * cv::Matx34d::eye();
        const cv::Matx34d P2m = pr.c2.K * cv::Matx34d(Rm(0, 0), Rm(0, 1), Rm(0, 2), tm[0], Rm(1, 0),
                                                      Rm(1, 1), Rm(1, 2), tm[1], Rm(2, 0), Rm(2, 1),
                                                      Rm(2, 2), tm[2]);
        cv::Mat X4;
        cv::triangulatePoints(cv::Mat(P1m), cv::Mat(P2m), q1, q2, X4);
        std::vector<cv::Vec4d> X(n);
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 4; k++)
                X[i][k] = X4.at<double>(k, (int)i);
        double rms;
        size_t fr;
        reprojection(P1m, P2m, X, in.p1, in.p2, rms, fr);
        std::printf("    OpenCV pipeline: %4zu points, %4zu in front, reprojection RMS %.3f px, "
                    "t = (%.3f, %.3f, %.3f) (recoverPose: %d)\n",
                    n, fr, rms, tm[0], tm[1], tm[2], fr0);
    }
}

void picture(const cv::Mat &a, const cv::Mat &b, const Matches &m, const Outcome &o,
             const std::string &path)
{
    if (o.status != TVG_OK)
        return;
    cv::Mat canvas;
    cv::hconcat(a, b, canvas);
    if (canvas.channels() == 1)
        cv::cvtColor(canvas, canvas, cv::COLOR_GRAY2BGR);
    int drawn = 0;
    for (size_t i = 0; i < m.p1.size() && drawn < 30; i += 7)
        if (o.mask[i]) {
            const cv::Scalar col(50 + 97 * drawn % 200, 255 - 53 * drawn % 200, 40 * drawn % 255);
            const cv::Vec3d l2 = o.F * cv::Vec3d(m.p1[i].x, m.p1[i].y, 1);
            const cv::Vec3d l1 = o.F.t() * cv::Vec3d(m.p2[i].x, m.p2[i].y, 1);
            const double w = a.cols;
            cv::line(canvas, cv::Point2d(0, -l1[2] / l1[1]),
                     cv::Point2d(w, -(l1[0] * w + l1[2]) / l1[1]), col, 1, cv::LINE_AA);
            cv::line(canvas, cv::Point2d(w, -l2[2] / l2[1]),
                     cv::Point2d(2 * w, -(l2[0] * w + l2[2]) / l2[1]), col, 1, cv::LINE_AA);
            cv::circle(canvas, m.p1[i], 4, col, 2);
            cv::circle(canvas, m.p2[i] + cv::Point2d(w, 0), 4, col, 2);
            drawn++;
        }
    cv::imwrite(path, canvas);
}

} // namespace

int main(int argc, char **argv)
{
    const std::string data = argc > 1 ? argv[1] : "/usr/share/doc/opencv-doc/examples/data";
    const std::string out = argc > 2 ? argv[2] : ".";
    std::vector<Pair> pairs;
    {
        Pair p;
        p.name = "aloe";
        p.a = "aloeL.jpg";
        p.b = "aloeR.jpg";
        p.has_truth = true;
        p.Ft = cv::Matx33d(0, 0, 0, 0, 0, -1, 0, 1, 0);
        pairs.push_back(p);
    }
    {
        Pair p;
        std::ifstream f(data + "/essential_mat_data.txt");
        std::string na, nb;
        double k[9];
        if (f >> na >> nb &&
            f >> k[0] >> k[1] >> k[2] >> k[3] >> k[4] >> k[5] >> k[6] >> k[7] >> k[8]) {
            p.name = "leuven";
            p.a = na;
            p.b = nb;
            p.has_k = true;
            p.c1.K = p.c2.K = cv::Matx33d(k);
            pairs.push_back(p);
        }
    }
    {
        const std::vector<std::string> ids = {"01", "02", "03", "04", "05", "06", "07",
                                              "08", "09", "11", "12", "13", "14"};
        Camera c1, c2;
        cv::Matx33d F;
        if (stereo_truth(data, ids, c1, c2, F))
            for (const auto &id : ids) {
                Pair p;
                p.name = "stereo " + id;
                p.a = "left" + id + ".jpg";
                p.b = "right" + id + ".jpg";
                p.has_truth = p.has_k = p.undistort = true;
                p.Ft = F;
                p.c1 = c1;
                p.c2 = c2;
                pairs.push_back(p);
            }
    }
    const int seeds = argc > 3 ? std::atoi(argv[3]) : 0;
    int right[3] = {0}, wrong[3] = {0}, refused[3] = {0}, sr = 0, sw = 0, sd = 0;
    const char *names[3] = {"tvg_fundamental_robust", "cv FM_RANSAC", "cv USAC_MAGSAC"};
    for (const auto &pr : pairs) {
        const cv::Mat a = cv::imread(data + "/" + pr.a), b = cv::imread(data + "/" + pr.b);
        if (a.empty() || b.empty())
            continue;
        Matches m = sift_matches(a, b);
        if (pr.undistort) {
            m.p1 = undistorted(m.p1, pr.c1);
            m.p2 = undistorted(m.p2, pr.c2);
        }
        std::printf("%s: %zu SIFT matches (ratio 0.8), threshold %.1f px\n", pr.name.c_str(),
                    m.p1.size(), THRESHOLD);
        Outcome o[3] = {run_tvg(m), run_cv(m, cv::FM_RANSAC), run_cv(m, cv::USAC_MAGSAC)};
        for (int k = 0; k < 3; k++) {
            if (o[k].status == TVG_OK && pr.has_truth)
                o[k].error = f_error(o[k].F, pr.Ft, a.size());
            report(names[k], o[k], pr, a.size(), right[k], wrong[k], refused[k]);
        }
        if (pr.has_k)
            pipelines(pr, m, o[0], o[1]);
        std::string per_seed;
        for (int k = 0; pr.has_truth && k < seeds; k++) {
            const Outcome t = run_tvg(m, (uint64_t)k);
            if (t.status != TVG_OK)
                sd++, per_seed += '-';
            else if (f_error(t.F, pr.Ft, a.size()) > WRONG_PX)
                sw++, per_seed += 'W';
            else
                sr++, per_seed += 'R';
        }
        if (!per_seed.empty())
            std::printf("    tvg seeds 0-%d (R right, W WRONG, - refused): %s\n", seeds - 1,
                        per_seed.c_str());
        if (pr.name == "aloe" || pr.name == "leuven" || pr.name == "stereo 01")
            picture(a, b, m, o[0],
                    out + "/fundamental_" + (pr.name == "stereo 01" ? "stereo01" : pr.name) +
                        ".png");
    }
    std::printf("\npairs with a true F: right (error <= %.0f px) / WRONG / refused or failed\n",
                WRONG_PX);
    for (int k = 0; k < 3; k++)
        std::printf("  %-22s %2d / %2d / %2d\n", names[k], right[k], wrong[k], refused[k]);
    if (seeds > 0)
        std::printf("  tvg_fundamental_robust, seeds 0-%d on every pair: %d / %d / %d\n", seeds - 1,
                    sr, sw, sd);
    return 0;
}
