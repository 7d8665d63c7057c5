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

// The minimum of the reprojection error over the 3-D point from the homogeneous start X0: the
// error and the reprojected points c1, c2.
double ceres_minimum(const sim_stereo &s, const double *x1, const double *x2, const double *X0,
                     double c1[2], double c2[2])
{
    double Xi[3] = {X0[0] / X0[3], X0[1] / X0[3], X0[2] / X0[3]};
    ceres::Problem problem;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 4, 3>(
                                 new Reprojection{s.P1, s.P2, x1, x2}),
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
    const double H[4] = {Xi[0], Xi[1], Xi[2], 1};
    sim_project(s.P1, H, c1);
    sim_project(s.P2, H, c2);
    return 2 * sum.final_cost; // Ceres minimises 1/2 sum r^2
}

} // namespace

int main(int, char **argv)
{
    // Ceres reports, through glog, the starts at which it stops on invalid steps (a start at a
    // minimum already): not failures, and the check prints its own verdict.
    google::InitGoogleLogging(argv[0]);
    FLAGS_minloglevel = 3;
    const double sigmas[] = {0.5, 1, 2, 5, 10};
    int checked = 0, failed = 0;
    double worst_rel = 0, worst_px = 0;
    for (int cfg = 0; cfg < SIM_N_STEREO; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        double F[9];
        if (tvg_fundamental_from_cameras(s.P1, s.P2, F) != TVG_OK)
            return 1;
        sim_rng r;
        sim_seed(&r, 100 + (uint64_t)cfg);
        for (double sigma : sigmas) {
            // q, e: OPTIMAL's points and errors, then Hartley-Sturm's, each checked against the
            // same Ceres minimum.
            std::vector<double> p1(2 * SIM_N), p2(2 * SIM_N), q(8 * SIM_N), e(2 * SIM_N),
                X(4 * SIM_N);
            sim_noise(&r, s.p1, p1.data(), SIM_N, sigma);
            sim_noise(&r, s.p2, p2.data(), SIM_N, sigma);
            double big = 0; // the coordinates' magnitude, for the rounding floor below
            for (int k = 0; k < 2 * SIM_N; k++)
                big = std::fmax(big, std::fmax(std::fabs(p1[k]), std::fabs(p2[k])));
            // At the set-ups' f0 (600): the tolerances below were set there. With the automatic
            // f0 (2085 in fwd-near) one HARTLEY_STURM point of 3630 ends 1.8e-8 relative
            // (7e-15 px^2) below Ceres's minimum, outside the 1e-9 criterion.
            tvg_correct_options o;
            tvg_correct_options_init(&o);
            o.f0 = SIM_STEREO_F0;
            for (int m = 0; m < 2; m++)
                if (tvg_correct_matches(F, p1.data(), p2.data(), SIM_N,
                                        m == 0 ? TVG_CORRECT_OPTIMAL : TVG_CORRECT_HARTLEY_STURM,
                                        &o, &q[4 * SIM_N * m], &q[4 * SIM_N * m + 2 * SIM_N],
                                        &e[SIM_N * m], nullptr, nullptr) != TVG_OK)
                    return 1;
            if (tvg_triangulate_dlt(s.P1, s.P2, p1.data(), p2.data(), SIM_N, X.data()) != TVG_OK)
                return 1;
            // Ceres from two starts: the DLT of the noisy pair, and the DLT of tvg's corrected
            // pair. Near the epipoles (fwd-near) the reprojection error can have several
            // minima and the first start alone sometimes ends in a higher one; the lower of the
            // two is the reference, and tvg must reach it (a start at tvg's answer that Ceres
            // could still improve would fail the test just the same).
            std::vector<double> Xq(4 * SIM_N);
            if (tvg_triangulate_dlt(s.P1, s.P2, &q[0], &q[2 * SIM_N], SIM_N, Xq.data()) != TVG_OK)
                return 1;
            for (int i = 0; i < SIM_N; i++) {
                double c1[2], c2[2], Ec = HUGE_VAL;
                for (const double *Xs : {&X[4 * i], &Xq[4 * i]}) {
                    double d1[2], d2[2];
                    const double E = ceres_minimum(s, &p1[2 * i], &p2[2 * i], Xs, d1, d2);
                    if (E < Ec) {
                        Ec = E;
                        c1[0] = d1[0], c1[1] = d1[1], c2[0] = d2[0], c2[1] = d2[1];
                    }
                }
                for (int m = 0; m < 2; m++) {
                    const double *q1 = &q[4 * SIM_N * m], *q2 = q1 + 2 * SIM_N;
                    const double ei = e[SIM_N * m + i];
                    const double px = std::fmax(std::fmax(std::fabs(c1[0] - q1[2 * i]),
                                                          std::fabs(c1[1] - q1[2 * i + 1])),
                                                std::fmax(std::fabs(c2[0] - q2[2 * i]),
                                                          std::fabs(c2[1] - q2[2 * i + 1])));
                    // E is a sum of squared differences of coordinates of `big` px, so either
                    // side evaluates it only to about 2 sqrt(E) * 4 * eps * big px^2 absolute:
                    // for a pair that nearly satisfies the constraint (E ~ 1e-8 px^2) that
                    // floor, not the method, decides. The test is 1e-9 relative above that
                    // rounding floor.
                    const double floor = 8 * std::sqrt(ei) * 4 * 2.220446049250313e-16 * big;
                    const double rel = std::fabs(Ec - ei) / std::fmax(ei, 1e-300);
                    worst_rel = std::fmax(worst_rel, rel);
                    worst_px = std::fmax(worst_px, px);
                    checked++;
                    // The points must agree too, unless tvg's error is the lower one (to rounding): near the
                    // epipoles the valley is so flat that Ceres's point (reprojected from an
                    // ill-conditioned 3-D point) can stay 1e-6 px away at a higher error.
                    if (!(std::fabs(Ec - ei) <= 1e-9 * ei + floor) ||
                        !(px <= 1e-6 || ei <= Ec + floor)) {
                        if (failed++ < 10)
                            std::printf("%s cfg %d sigma %g point %d: E tvg %.17g Ceres %.17g "
                                        "(rel %.2g), points differ by %.2g px\n",
                                        m == 0 ? "OPTIMAL" : "HARTLEY_STURM", cfg, sigma, i, ei, Ec,
                                        rel, px);
                    }
                }
            }
        }
    }
    std::printf("ceres_check: %d results (OPTIMAL and HARTLEY_STURM), %d off; worst relative E "
                "difference %.2g (rounding floor "
                "included), worst point difference %.2g px\n",
                checked, failed, worst_rel, worst_px);
    return (failed == 0 && checked >= 1000) ? 0 : 1;
}
