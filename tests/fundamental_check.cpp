// SPDX-License-Identifier: MIT
// The fundamental-matrix estimators checked against OpenCV and Ceres (libopencv-dev,
// libceres-dev; used only here, in the tests):
//  - TVG_FUNDAMENTAL_8POINT equals cv::findFundamentalMat(FM_8POINT) to 1e-9 on
//    float32-representable points (OpenCV rounds its input to float32), or to 1000 eps times the
//    sensitivity of the 8-point problem where that is larger;
//  - TVG_FUNDAMENTAL_ML's F is a minimum of the Sampson cost J on the rank-2 manifold: Ceres,
//    minimising J over a different parametrisation (F = [c_i, c_j, a c_i + b c_j], automatic
//    derivatives), neither lowers J from tvg's F by more than 1e-9 relative nor finds a lower J
//    from starts perturbed around it.
#include <cmath>
#include <cstdio>
#include <vector>

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

// How much rounding of relative size eps moves the 8-point estimate, in units of eps: the
// sensitivity of the smallest eigenvector of the Hartley-normalised moment matrix,
// lambda_max / (lambda_2 - lambda_1), times that of its rank-2 truncation,
// sigma_1 / (sigma_2 - sigma_3), whichever is larger.
double eight_point_sensitivity(const std::vector<cv::Point2f> &c1,
                               const std::vector<cv::Point2f> &c2)
{
    const size_t n = c1.size();
    double m[2][2] = {{0, 0}, {0, 0}}, sc[2] = {0, 0};
    const std::vector<cv::Point2f> *c[2] = {&c1, &c2};
    for (int im = 0; im < 2; im++) {
        for (size_t a = 0; a < n; a++) {
            m[im][0] += (*c[im])[a].x / (double)n;
            m[im][1] += (*c[im])[a].y / (double)n;
        }
        for (size_t a = 0; a < n; a++)
            sc[im] += std::hypot((*c[im])[a].x - m[im][0], (*c[im])[a].y - m[im][1]) / (double)n;
        sc[im] = std::sqrt(2.0) / sc[im];
    }
    cv::Matx<double, 9, 9> A = cv::Matx<double, 9, 9>::zeros();
    for (size_t a = 0; a < n; a++) {
        const double x1 = (c1[a].x - m[0][0]) * sc[0], y1 = (c1[a].y - m[0][1]) * sc[0];
        const double x2 = (c2[a].x - m[1][0]) * sc[1], y2 = (c2[a].y - m[1][1]) * sc[1];
        const cv::Vec<double, 9> r(x2 * x1, x2 * y1, x2, y2 * x1, y2 * y1, y2, x1, y1, 1);
        A += r * r.t();
    }
    cv::Vec<double, 9> w;
    cv::Matx<double, 9, 9> V;
    cv::eigen(A, w, V); // descending
    const cv::Matx33d G(V.val + 72);
    cv::Mat s;
    cv::SVD::compute(cv::Mat(G), s);
    const double e = w[0] / (w[7] - w[8]);
    const double t = s.at<double>(0) / (s.at<double>(1) - s.at<double>(2));
    return std::fmax(e, t);
}

void canon(const double *F, double *out)
{
    double s = 0, big = 0;
    for (int i = 0; i < 9; i++) {
        s += F[i] * F[i];
        if (std::fabs(F[i]) > std::fabs(big))
            big = F[i];
    }
    s = std::sqrt(s) * (big < 0 ? -1 : 1);
    for (int i = 0; i < 9; i++)
        out[i] = F[i] / s;
}

// The signed Sampson residual of one pair for the pixel F of the column parametrisation.
struct Sampson {
    double x1, y1, x2, y2;
    int i, j, k;
    template <class T> bool operator()(const T *p, T *r) const
    {
        T F[9];
        for (int row = 0; row < 3; row++) {
            F[3 * row + i] = p[row];
            F[3 * row + j] = p[3 + row];
            F[3 * row + k] = p[6] * p[row] + p[7] * p[3 + row];
        }
        const T a0 = F[0] * x1 + F[1] * y1 + F[2], a1 = F[3] * x1 + F[4] * y1 + F[5];
        const T a2 = F[6] * x1 + F[7] * y1 + F[8];
        const T b0 = F[0] * x2 + F[3] * y2 + F[6], b1 = F[1] * x2 + F[4] * y2 + F[7];
        const T e = x2 * a0 + y2 * a1 + a2;
        r[0] = e / ceres::sqrt(a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1);
        return true;
    }
};

double sampson_cost(const double *F, const std::vector<double> &q1, const std::vector<double> &q2)
{
    double J = 0;
    for (size_t a = 0; a < q1.size() / 2; a++) {
        const double x1 = q1[2 * a], y1 = q1[2 * a + 1], x2 = q2[2 * a], y2 = q2[2 * a + 1];
        const double a0 = F[0] * x1 + F[1] * y1 + F[2], a1 = F[3] * x1 + F[4] * y1 + F[5];
        const double a2 = F[6] * x1 + F[7] * y1 + F[8];
        const double b0 = F[0] * x2 + F[3] * y2 + F[6], b1 = F[1] * x2 + F[4] * y2 + F[7];
        const double e = x2 * a0 + y2 * a1 + a2;
        J += e * e / (a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1);
    }
    return J;
}

// Ceres from the column parametrisation of F (pixels; column 2 dependent, F[:,2] = a c0 + b c1,
// valid for the scenes here, whose right null vector has its largest entry last).
double ceres_minimum(const double *F0, const std::vector<double> &q1, const std::vector<double> &q2,
                     double *F)
{
    const cv::Matx33d M(F0);
    cv::SVD svd(cv::Mat(M), cv::SVD::FULL_UV);
    const double v0 = svd.vt.at<double>(2, 0), v1 = svd.vt.at<double>(2, 1),
                 v2 = svd.vt.at<double>(2, 2);
    double p[8] = {F0[0], F0[3], F0[6], F0[1], F0[4], F0[7], -v0 / v2, -v1 / v2};
    ceres::Problem problem;
    for (size_t a = 0; a < q1.size() / 2; a++)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Sampson, 1, 8>(
                                     new Sampson{q1[2 * a], q1[2 * a + 1], q2[2 * a], q2[2 * a + 1],
                                                 0, 1, 2}),
                                 nullptr, p);
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = 500;
    opt.function_tolerance = 1e-16;
    opt.gradient_tolerance = 1e-30;
    opt.parameter_tolerance = 1e-16;
    opt.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(opt, &problem, &sum);
    for (int row = 0; row < 3; row++) {
        F[3 * row] = p[row];
        F[3 * row + 1] = p[3 + row];
        F[3 * row + 2] = p[6] * p[row] + p[7] * p[3 + row];
    }
    return sampson_cost(F, q1, q2);
}

int check_opencv(int *checked)
{
    int failed = 0;
    double worst = 0;
    for (int scene = 0; scene < 3; scene++)
        for (int trial = 0; trial < 10; trial++) {
            const size_t n = trial < 2 ? 8 : trial < 5 ? 30 : 200;
            sim_fscene s;
            sim_fscene_config(scene, &s);
            sim_rng r;
            sim_seed(&r, 900 + 10 * (uint64_t)scene + (uint64_t)trial);
            std::vector<double> p1(2 * n), p2(2 * n), q1(2 * n), q2(2 * n);
            sim_fscene_points(&s, &r, n, p1.data(), p2.data());
            sim_noise(&r, p1.data(), q1.data(), n, 1.0);
            sim_noise(&r, p2.data(), q2.data(), n, 1.0);
            std::vector<cv::Point2f> c1(n), c2(n);
            for (size_t a = 0; a < n; a++) { // float32-representable input for both
                c1[a] = cv::Point2f((float)q1[2 * a], (float)q1[2 * a + 1]);
                c2[a] = cv::Point2f((float)q2[2 * a], (float)q2[2 * a + 1]);
            }
            for (size_t a = 0; a < n; a++) { // a second loop: fused with the first, g++ 12 -O2
                                             // handed tvg values 1 float ulp off OpenCV's

                q1[2 * a] = (double)c1[a].x;
                q1[2 * a + 1] = (double)c1[a].y;
                q2[2 * a] = (double)c2[a].x;
                q2[2 * a + 1] = (double)c2[a].y;
            }
            const cv::Mat Fc = cv::findFundamentalMat(c1, c2, cv::FM_8POINT);
            double F[9], A[9], B[9];
            if (Fc.rows != 3 ||
                tvg_fundamental_estimate(q1.data(), q2.data(), n, TVG_FUNDAMENTAL_8POINT, nullptr,
                                         F, nullptr) != TVG_OK)
                return -1;
            canon(F, A);
            canon(Fc.ptr<double>(), B);
            double d = 0;
            for (int i = 0; i < 9; i++)
                d = std::fmax(d, std::fabs(A[i] - B[i]));
            worst = std::fmax(worst, d);
            (*checked)++;
            // 1e-9, or what the problem's own sensitivity allows where that is larger (the
            // shallow scene, nearly planar: kappa ~ 5e5)
            const double tol = std::fmax(1e-9, 1000 * 2.220446049250313e-16 *
                                                   eight_point_sensitivity(c1, c2));
            if (!(d <= tol) && failed++ < 5)
                std::printf("scene %d trial %d n %zu: tvg and OpenCV FM_8POINT differ by %.3g "
                            "(tolerance %.3g)\n",
                            scene, trial, n, d, tol);
        }
    std::printf("fundamental_check: 8POINT = OpenCV FM_8POINT, worst difference %.2g (unit F)\n",
                worst);
    return failed;
}

int check_ceres(int *checked)
{
    const double sigmas[] = {0.5, 1, 2};
    int failed = 0;
    double worst_drop = 0, worst_back = 0;
    for (int scene = 0; scene < 3; scene++)
        for (double sigma : sigmas)
            for (int trial = 0; trial < 3; trial++) {
                const size_t n = 100;
                sim_fscene s;
                sim_fscene_config(scene, &s);
                sim_rng r;
                sim_seed(&r, 700 + 10 * (uint64_t)scene + (uint64_t)trial);
                std::vector<double> p1(2 * n), p2(2 * n), q1(2 * n), q2(2 * n);
                sim_fscene_points(&s, &r, n, p1.data(), p2.data());
                sim_noise(&r, p1.data(), q1.data(), n, sigma);
                sim_noise(&r, p2.data(), q2.data(), n, sigma);
                double F[9], G[9];
                tvg_fundamental_result res;
                tvg_fundamental_result_init(&res);
                if (tvg_fundamental_estimate(q1.data(), q2.data(), n, TVG_FUNDAMENTAL_ML, nullptr,
                                             F, &res) != TVG_OK)
                    return -1;
                const double J = sampson_cost(F, q1, q2);
                // from tvg's F: Ceres must not find a descent
                const double Jc = ceres_minimum(F, q1, q2, G);
                const double drop = (J - Jc) / J;
                worst_drop = std::fmax(worst_drop, drop);
                (*checked)++;
                if (!(drop <= 1e-9) && failed++ < 5)
                    std::printf("scene %d sigma %g trial %d: Ceres lowered J from %.17g to %.17g\n",
                                scene, sigma, trial, J, Jc);
                // from perturbed starts: Ceres must come back to tvg's J (a minimum, no saddle)
                for (int k = 0; k < 2; k++) {
                    double P[9];
                    for (int i = 0; i < 9; i++)
                        P[i] = F[i] * (1 + 1e-4 * (sim_uniform(&r) - 0.5));
                    const double Jp = ceres_minimum(P, q1, q2, G);
                    const double back = std::fabs(Jp - J) / J;
                    worst_back = std::fmax(worst_back, back);
                    (*checked)++;
                    if (!(Jp >= J * (1 - 1e-9)) && failed++ < 5)
                        std::printf("scene %d sigma %g trial %d: Ceres from a perturbed start "
                                    "found J %.17g below tvg's %.17g\n",
                                    scene, sigma, trial, Jp, J);
                }
            }
    std::printf("fundamental_check: ML a minimum of J: Ceres lowered it by at most %.2g "
                "(relative); from perturbed starts Ceres returned to within %.2g of it\n",
                worst_drop, worst_back);
    return failed;
}

} // namespace

int main()
{
    int checked = 0;
    const int a = check_opencv(&checked), b = check_ceres(&checked);
    std::printf("fundamental_check: %d checks, %d failed\n", checked,
                (a < 0 ? 1 : a) + (b < 0 ? 1 : b));
    return (a == 0 && b == 0 && checked >= 80) ? 0 : 1;
}
