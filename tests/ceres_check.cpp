// SPDX-License-Identifier: MIT
// Ceres (libceres-dev) verifies that tvg's optimal correction is the minimum of the reprojection
// error: for cameras consistent with F, Ceres minimises the reprojection error over the 3-D point
// from the DLT start, and the minimum must equal tvg's (E to 1e-9 relative, the reprojected
// points to 1e-6 px). Ceres is used only here, in the tests.
#include <cmath>
#include <cstdio>
#include <vector>

#include <ceres/ceres.h>

#include "sim.h"
#include "tvg.h"

namespace {

struct Reprojection {
    const double *P1, *P2, *x1, *x2;
    template <class T> bool operator()(const T *X, T *r) const
    {
        const double *P[2] = {P1, P2}, *x[2] = {x1, x2};
        for (int v = 0; v < 2; v++) {
            const double *p = P[v];
            const T w = p[8] * X[0] + p[9] * X[1] + p[10] * X[2] + p[11];
            r[2 * v] = (p[0] * X[0] + p[1] * X[1] + p[2] * X[2] + p[3]) / w - x[v][0];
            r[2 * v + 1] = (p[4] * X[0] + p[5] * X[1] + p[6] * X[2] + p[7]) / w - x[v][1];
        }
        return true;
    }
};

} // namespace

int main()
{
    const double sigmas[] = {0.5, 1, 2, 5, 10};
    int checked = 0, failed = 0;
    double worst_rel = 0, worst_px = 0;
    for (int cfg = 0; cfg < 2; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        double F[9];
        if (tvg_fundamental_from_cameras(s.P1, s.P2, F) != TVG_OK)
            return 1;
        sim_rng r;
        sim_seed(&r, 100 + (uint64_t)cfg);
        for (double sigma : sigmas) {
            std::vector<double> p1(2 * SIM_N), p2(2 * SIM_N), q1(2 * SIM_N), q2(2 * SIM_N),
                e(SIM_N), X(4 * SIM_N);
            sim_noise(&r, s.p1, p1.data(), SIM_N, sigma);
            sim_noise(&r, s.p2, p2.data(), SIM_N, sigma);
            if (tvg_correct_matches(F, p1.data(), p2.data(), SIM_N, TVG_CORRECT_OPTIMAL, nullptr,
                                    q1.data(), q2.data(), e.data(), nullptr, nullptr) != TVG_OK ||
                tvg_triangulate_dlt(s.P1, s.P2, p1.data(), p2.data(), SIM_N, X.data()) != TVG_OK)
                return 1;
            for (int i = 0; i < SIM_N; i++) {
                double Xi[3] = {X[4 * i] / X[4 * i + 3], X[4 * i + 1] / X[4 * i + 3],
                                X[4 * i + 2] / X[4 * i + 3]};
                ceres::Problem problem;
                problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 4, 3>(
                                             new Reprojection{s.P1, s.P2, &p1[2 * i], &p2[2 * i]}),
                                         nullptr, Xi);
                ceres::Solver::Options opt;
                opt.linear_solver_type = ceres::DENSE_QR;
                opt.max_num_iterations = 200;
                opt.function_tolerance = 1e-20;
                opt.gradient_tolerance = 1e-20;
                opt.parameter_tolerance = 1e-20;
                opt.logging_type = ceres::SILENT;
                ceres::Solver::Summary sum;
                ceres::Solve(opt, &problem, &sum);
                const double Ec = 2 * sum.final_cost; // Ceres minimises 1/2 sum r^2
                const double H[4] = {Xi[0], Xi[1], Xi[2], 1};
                double c1[2], c2[2];
                sim_project(s.P1, H, c1);
                sim_project(s.P2, H, c2);
                const double px = std::fmax(std::fmax(std::fabs(c1[0] - q1[2 * i]),
                                                      std::fabs(c1[1] - q1[2 * i + 1])),
                                            std::fmax(std::fabs(c2[0] - q2[2 * i]),
                                                      std::fabs(c2[1] - q2[2 * i + 1])));
                // E is a sum of squared differences of coordinates of ~400 px, so either side
                // evaluates it only to about 2 sqrt(E) * 4 * eps * 400 px^2 absolute: for a pair
                // that nearly satisfies the constraint (E ~ 1e-8 px^2) that floor, not the
                // method, decides. The test is 1e-9 relative above that rounding floor.
                const double floor = 8 * std::sqrt(e[i]) * 4 * 2.220446049250313e-16 * 400;
                const double rel = std::fabs(Ec - e[i]) / std::fmax(e[i], 1e-300);
                worst_rel = std::fmax(worst_rel, rel);
                worst_px = std::fmax(worst_px, px);
                checked++;
                if (!(std::fabs(Ec - e[i]) <= 1e-9 * e[i] + floor) || !(px <= 1e-6)) {
                    if (failed++ < 10)
                        std::printf("cfg %d sigma %g point %d: E tvg %.17g Ceres %.17g (rel %.2g), "
                                    "points differ by %.2g px\n",
                                    cfg, sigma, i, e[i], Ec, rel, px);
                }
            }
        }
    }
    std::printf("ceres_check: %d points, %d off; worst relative E difference %.2g (rounding floor "
                "included), worst point difference %.2g px\n",
                checked, failed, worst_rel, worst_px);
    return (failed == 0 && checked >= 1000) ? 0 : 1;
}
