// SPDX-License-Identifier: MIT
// tvg from C++ with OpenCV types: std::vector<cv::Point2d> has the interleaved x, y layout tvg
// reads, and cv::Mat_<double> wraps H and F without copies. Built against an installed tvg through
// pkg-config by `make test`.
#include <cstddef>
#include <cstdio>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <tvg.h>

int main()
{
    // A plane seen by two cameras: points of image 1 and their images under a known H, with noise.
    const cv::Matx33d Ht(1.05, 0.08, 30, -0.04, 1.1, 12, 1.5e-4, 1e-4, 1);
    std::vector<cv::Point2d> p1, p2;
    cv::RNG rng(7);
    for (int i = 0; i < 50; i++) {
        const cv::Point2d a(rng.uniform(0.0, 800.0), rng.uniform(0.0, 600.0));
        const cv::Vec3d b = Ht * cv::Vec3d(a.x, a.y, 1);
        p1.push_back(a + cv::Point2d(rng.gaussian(0.5), rng.gaussian(0.5)));
        p2.push_back(cv::Point2d(b[0] / b[2], b[1] / b[2]) +
                     cv::Point2d(rng.gaussian(0.5), rng.gaussian(0.5)));
    }
    cv::Mat_<double> H(3, 3);
    int st = tvg_homography_estimate(&p1[0].x, &p2[0].x, p1.size(), TVG_HOMOGRAPHY_ONESTEP, nullptr,
                                     H[0], nullptr);
    if (st != TVG_OK) {
        std::fprintf(stderr, "tvg: %s\n", tvg_strerror(st));
        return 1;
    }
    const cv::Mat Hcv = cv::findHomography(p1, p2, 0);
    double err_tvg, err_cv;
    tvg_homography_error(H[0], Ht.val, 600, &err_tvg);
    tvg_homography_error(Hcv.ptr<double>(), Ht.val, 600, &err_cv);
    std::printf("H (tvg ONESTEP): [%.6f %.6f %.6f; %.6f %.6f %.6f; %.3g %.3g %.6f]\n", H(0, 0),
                H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2));
    std::printf("error against the truth: tvg %.3g, cv::findHomography %.3g\n", err_tvg, err_cv);

    // Two cameras, a correspondence corrected onto the epipolar constraint, triangulated.
    const cv::Matx34d P1(1200, 0, 200, 0, 0, 1200, 200, 0, 0, 0, 1, 0);
    const cv::Matx34d P2(1200, 0, 200, -2400, 0, 1200, 200, 0, 0, 0, 1, 0);
    cv::Mat_<double> F(3, 3);
    tvg_fundamental_from_cameras(P1.val, P2.val, F[0]);
    std::vector<cv::Point2d> x1{{320.3, 260.2}}, x2{{80.4, 259.6}}, q1(1), q2(1);
    double X[4], e;
    st = tvg_correct_matches(F[0], &x1[0].x, &x2[0].x, 1, TVG_CORRECT_OPTIMAL, nullptr, &q1[0].x,
                             &q2[0].x, &e, nullptr, nullptr);
    if (st == TVG_OK)
        st = tvg_triangulate_optimal(P1.val, P2.val, &x1[0].x, &x2[0].x, 1, TVG_CORRECT_OPTIMAL,
                                     nullptr, X, nullptr, nullptr);
    std::printf("corrected (%.4f, %.4f) (%.4f, %.4f), E = %.4g px^2, X = (%.4f, %.4f, %.4f)\n",
                q1[0].x, q1[0].y, q2[0].x, q2[0].y, e, X[0] / X[3], X[1] / X[3], X[2] / X[3]);
    return st == TVG_OK ? 0 : 1;
}
