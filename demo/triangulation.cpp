// SPDX-License-Identifier: MIT
// make demo: Figs. 3-5 of Kanatani, Sugaya and Niitsuma, "Triangulation from Two Views:
// Hartley-Sturm vs. Optimal Correction" (2008), for both camera set-ups of docs/SPEC.md section 6,
// every tvg method beside OpenCV (cv::correctMatches, cv::triangulatePoints), and a table of the
// epipole cases. Tables on stdout; build/demo/tri_*.dat for demo/triangulation.gp.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

// The papers' f0 = 600 for every correction (the default chooses f0 from the data of each call).
tvg_correct_options paper_options()
{
    tvg_correct_options o;
    tvg_correct_options_init(&o);
    o.f0 = SIM_STEREO_F0;
    return o;
}
const tvg_correct_options PAPER = paper_options();

const char *CFG_NAME[2] = {"lateral", "forward"};

struct Noisy {
    std::vector<double> p1, p2;
};

Noisy noisy(const sim_stereo &s, sim_rng *r, double sigma, int trials)
{
    Noisy d;
    d.p1.resize(2 * SIM_N * trials);
    d.p2.resize(2 * SIM_N * trials);
    for (int t = 0; t < trials; t++) {
        sim_noise(r, s.p1, &d.p1[2 * SIM_N * t], SIM_N, sigma);
        sim_noise(r, s.p2, &d.p2[2 * SIM_N * t], SIM_N, sigma);
    }
    return d;
}

// OpenCV's correction of the same points; E per point.
void cv_correct(const double F[9], const std::vector<double> &p1, const std::vector<double> &p2,
                std::vector<double> &q1, std::vector<double> &q2)
{
    const int n = (int)(p1.size() / 2);
    cv::Mat Fm(3, 3, CV_64F, const_cast<double *>(F));
    cv::Mat m1(1, n, CV_64FC2, const_cast<double *>(p1.data()));
    cv::Mat m2(1, n, CV_64FC2, const_cast<double *>(p2.data()));
    cv::Mat c1, c2;
    cv::correctMatches(Fm, m1, m2, c1, c2);
    q1.assign(c1.ptr<double>(), c1.ptr<double>() + 2 * n);
    q2.assign(c2.ptr<double>(), c2.ptr<double>() + 2 * n);
}

double sq(double x)
{
    return x * x;
}

// Fig. 3: RMS reprojection error against sigma.
void fig3(const char *dir)
{
    const double sigmas[] = {0.5, 1, 2, 4, 6, 8, 10};
    const int trials = 1000;
    std::printf("\nFig. 3: RMS reprojection error (px), sqrt(mean |p-q|^2 over both images), "
                "%d trials x %d points\n",
                trials, SIM_N);
    for (int cfg = 0; cfg < 2; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        double F[9];
        tvg_fundamental_from_cameras(s.P1, s.P2, F);
        const std::string path = std::string(".") + "/tri_fig3_" + CFG_NAME[cfg] + ".dat";
        FILE *f = std::fopen(path.c_str(), "w");
        std::fprintf(f, "# sigma OPTIMAL FIRST_ORDER HARTLEY_STURM OpenCV\n");
        if (cfg == 0)
            std::printf("(cv::correctMatches' RMS is over its finite points only; 'cv below min': "
                        "points where OpenCV's E is below tvg's (never, if tvg is the minimum); "
                        "NaN: points OpenCV returned as NaN)\n");
        std::printf("%s: %6s %10s %12s %14s %16s %26s %11s %6s\n", CFG_NAME[cfg], "sigma",
                    "OPTIMAL", "FIRST_ORDER", "HARTLEY_STURM", "cv::correctMatches",
                    "cv > 1e-6 px from the min", "cv below min", "NaN");
        sim_rng r;
        sim_seed(&r, 300 + (uint64_t)cfg);
        for (double sigma : sigmas) {
            Noisy d = noisy(s, &r, sigma, trials);
            const size_t n = d.p1.size() / 2;
            std::vector<double> q1(2 * n), q2(2 * n), e(n), cv1, cv2;
            double rms[4];
            std::vector<double> opt1, opt2, emin;
            for (int m = 0; m < 3; m++) {
                tvg_correct_matches(F, d.p1.data(), d.p2.data(), n, m, &PAPER, q1.data(), q2.data(),
                                    e.data(), nullptr, nullptr);
                double sum = 0;
                for (double v : e)
                    sum += v;
                rms[m] = std::sqrt(sum / (double)n);
                if (m == 0) {
                    opt1 = q1;
                    opt2 = q2;
                    emin = e;
                }
            }
            cv_correct(F, d.p1, d.p2, cv1, cv2);
            double sum = 0;
            size_t off = 0, nans = 0, below = 0;
            for (size_t i = 0; i < n; i++) {
                const double ei = sq(cv1[2 * i] - d.p1[2 * i]) +
                                  sq(cv1[2 * i + 1] - d.p1[2 * i + 1]) +
                                  sq(cv2[2 * i] - d.p2[2 * i]) +
                                  sq(cv2[2 * i + 1] - d.p2[2 * i + 1]);
                if (std::isfinite(ei))
                    sum += ei;
                else
                    nans++;
                below += ei < emin[i] * (1 - 1e-9) - 1e-12; /* OpenCV below tvg's minimum */
                const double dev = std::fmax(std::fmax(std::fabs(cv1[2 * i] - opt1[2 * i]),
                                                       std::fabs(cv1[2 * i + 1] - opt1[2 * i + 1])),
                                             std::fmax(std::fabs(cv2[2 * i] - opt2[2 * i]),
                                                       std::fabs(cv2[2 * i + 1] -
                                                                 opt2[2 * i + 1])));
                off += !(dev <= 1e-6);
            }
            rms[3] = std::sqrt(sum / (double)(n - nans));
            std::printf("%*s  %6.1f %10.6f %12.6f %14.6f %16.6f %18zu (%.2f%%) %11zu %6zu\n",
                        (int)std::string(CFG_NAME[cfg]).size(), "", sigma, rms[0], rms[1], rms[2],
                        rms[3], off, 100.0 * (double)off / (double)n, below, nans);
            std::fprintf(f, "%g %.9g %.9g %.9g %.9g\n", sigma, rms[0], rms[1], rms[2], rms[3]);
        }
        std::fclose(f);
    }
}

// Fig. 4: RMS of the inverse depth rho = 1/Z (camera 1) against sigma.
void fig4()
{
    const int trials = 500;
    std::printf("\nFig. 4: RMS inverse-depth error (1/Z, true 1/Z ~ 0.1), %d trials x %d points\n",
                trials, SIM_N);
    for (int cfg = 0; cfg < 2; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        const std::string path = std::string("tri_fig4_") + CFG_NAME[cfg] + ".dat";
        FILE *f = std::fopen(path.c_str(), "w");
        std::fprintf(f,
                     "# sigma OPTIMAL FIRST_ORDER HARTLEY_STURM DLT OpenCV_corrected OpenCV_raw\n");
        std::printf("%s: %6s %10s %12s %14s %10s %18s %14s\n", CFG_NAME[cfg], "sigma", "OPTIMAL",
                    "FIRST_ORDER", "HARTLEY_STURM", "DLT (raw)", "cv correct+triang",
                    "cv triang (raw)");
        sim_rng r;
        sim_seed(&r, 400 + (uint64_t)cfg);
        cv::Mat P1m(3, 4, CV_64F, s.P1), P2m(3, 4, CV_64F, s.P2);
        double F[9];
        tvg_fundamental_from_cameras(s.P1, s.P2, F);
        for (int k = 1; k <= 10; k++) {
            const double sigma = 0.05 * k;
            Noisy d = noisy(s, &r, sigma, trials);
            const size_t n = d.p1.size() / 2;
            std::vector<double> X(4 * n);
            double rms[6];
            auto rho_err = [&](const double *Xh, size_t stride, size_t i) {
                const double *Xt = s.X + 4 * (i % SIM_N);
                const double rho = Xh[3 * stride] / Xh[2 * stride], rho_t = 1 / Xt[2];
                return sq(rho - rho_t);
            };
            for (int m = 0; m < 4; m++) {
                if (m < 3)
                    tvg_triangulate_optimal(s.P1, s.P2, d.p1.data(), d.p2.data(), n, m, &PAPER,
                                            X.data(), nullptr, nullptr);
                else
                    tvg_triangulate_dlt(s.P1, s.P2, d.p1.data(), d.p2.data(), n, X.data());
                double sum = 0;
                for (size_t i = 0; i < n; i++)
                    sum += rho_err(&X[4 * i], 1, i);
                rms[m] = std::sqrt(sum / (double)n);
            }
            for (int c = 0; c < 2; c++) {
                std::vector<double> a = d.p1, b = d.p2;
                if (c == 0)
                    cv_correct(F, d.p1, d.p2, a, b);
                cv::Mat t1(2, (int)n, CV_64F), t2(2, (int)n, CV_64F), X4;
                for (size_t i = 0; i < n; i++) {
                    t1.at<double>(0, (int)i) = a[2 * i];
                    t1.at<double>(1, (int)i) = a[2 * i + 1];
                    t2.at<double>(0, (int)i) = b[2 * i];
                    t2.at<double>(1, (int)i) = b[2 * i + 1];
                }
                cv::triangulatePoints(P1m, P2m, t1, t2, X4);
                double sum = 0;
                size_t finite = 0;
                for (size_t i = 0; i < n; i++) {
                    const double v = rho_err(X4.ptr<double>(0) + i, n, i);
                    if (std::isfinite(v)) {
                        sum += v;
                        finite++;
                    }
                }
                rms[4 + c] = std::sqrt(sum / (double)finite);
            }
            std::printf("%*s  %6.2f %10.3e %12.3e %14.3e %10.3e %18.3e %14.3e\n",
                        (int)std::string(CFG_NAME[cfg]).size(), "", sigma, rms[0], rms[1], rms[2],
                        rms[3], rms[4], rms[5]);
            std::fprintf(f, "%g %.6g %.6g %.6g %.6g %.6g %.6g\n", sigma, rms[0], rms[1], rms[2],
                         rms[3], rms[4], rms[5]);
        }
        std::fclose(f);
    }
}

// Fig. 5: iterations of OPTIMAL per point, and how far one pass (FIRST_ORDER) is from the minimum.
void fig5()
{
    const double sigmas[] = {0.5, 1, 2, 4, 6, 8, 10};
    const int trials = 100;
    std::printf("\nFig. 5: OPTIMAL iterations per point (mean, max; %d trials x %d points) and the "
                "distance of FIRST_ORDER from the minimum (RMS, max px)\n",
                trials, SIM_N);
    for (int cfg = 0; cfg < 2; cfg++) {
        sim_stereo s;
        sim_stereo_config(cfg, &s);
        double F[9];
        tvg_fundamental_from_cameras(s.P1, s.P2, F);
        const std::string path = std::string("tri_fig5_") + CFG_NAME[cfg] + ".dat";
        FILE *f = std::fopen(path.c_str(), "w");
        std::fprintf(f, "# sigma mean_iterations max_iterations first_order_rms first_order_max\n");
        std::printf("%s: %6s %10s %6s %18s %18s\n", CFG_NAME[cfg], "sigma", "mean it", "max",
                    "1st-order RMS px", "1st-order max px");
        sim_rng r;
        sim_seed(&r, 500 + (uint64_t)cfg);
        for (double sigma : sigmas) {
            Noisy d = noisy(s, &r, sigma, trials);
            const size_t n = d.p1.size() / 2;
            long total = 0;
            int maxit = 0;
            double sum = 0, dmax = 0;
            for (size_t i = 0; i < n; i++) {
                double o1[2], o2[2], a1[2], a2[2];
                tvg_correct_result res;
                tvg_correct_result_init(&res);
                tvg_correct_matches(F, &d.p1[2 * i], &d.p2[2 * i], 1, TVG_CORRECT_OPTIMAL, &PAPER,
                                    o1, o2, nullptr, nullptr, &res);
                total += res.max_iterations;
                maxit = std::max(maxit, (int)res.max_iterations);
                tvg_correct_matches(F, &d.p1[2 * i], &d.p2[2 * i], 1, TVG_CORRECT_FIRST_ORDER,
                                    &PAPER, a1, a2, nullptr, nullptr, nullptr);
                const double dd = std::sqrt(sq(a1[0] - o1[0]) + sq(a1[1] - o1[1]) +
                                            sq(a2[0] - o2[0]) + sq(a2[1] - o2[1]));
                sum += dd * dd;
                dmax = std::fmax(dmax, dd);
            }
            const double mean = (double)total / (double)n, frms = std::sqrt(sum / (double)n);
            std::printf("%*s  %6.1f %10.2f %6d %18.3e %18.3e\n",
                        (int)std::string(CFG_NAME[cfg]).size(), "", sigma, mean, maxit, frms, dmax);
            std::fprintf(f, "%g %g %d %g %g\n", sigma, mean, maxit, frms, dmax);
        }
        std::fclose(f);
    }
}

// The epipole cases (forward motion, both epipoles inside the images).
void epipoles()
{
    sim_stereo s;
    sim_stereo_config(SIM_FORWARD, &s);
    double F[9];
    tvg_fundamental_from_cameras(s.P1, s.P2, F);
    const char *names[] = {"point 1 at its epipole", "point 2 at its epipole",
                           "both at their epipoles", "both within 1e-8 px",
                           "point 1 within 1e-3 px", "ordinary pair"};
    std::vector<double> p1(12), p2(12);
    for (int i = 0; i < 6; i++) {
        p1[2 * i] = s.p1[2 * (40 + i)] + 0.7;
        p1[2 * i + 1] = s.p1[2 * (40 + i) + 1] - 0.4;
        p2[2 * i] = s.p2[2 * (40 + i)] - 0.5;
        p2[2 * i + 1] = s.p2[2 * (40 + i) + 1] + 0.9;
    }
    p1[0] = s.e1[0], p1[1] = s.e1[1];
    p2[2] = s.e2[0], p2[3] = s.e2[1];
    p1[4] = s.e1[0], p1[5] = s.e1[1], p2[4] = s.e2[0], p2[5] = s.e2[1];
    p1[6] = s.e1[0] + 1e-8, p1[7] = s.e1[1] - 1e-8, p2[6] = s.e2[0] - 1e-8, p2[7] = s.e2[1];
    p1[8] = s.e1[0] + 1e-3, p1[9] = s.e1[1];
    std::vector<double> q1(12), q2(12), e(6), h1(12), h2(12), eh(6), c1, c2;
    std::vector<int> so(6), sh(6);
    tvg_correct_matches(F, p1.data(), p2.data(), 6, TVG_CORRECT_OPTIMAL, &PAPER, q1.data(),
                        q2.data(), e.data(), so.data(), nullptr);
    tvg_correct_matches(F, p1.data(), p2.data(), 6, TVG_CORRECT_HARTLEY_STURM, &PAPER, h1.data(),
                        h2.data(), eh.data(), sh.data(), nullptr);
    cv_correct(F, p1, p2, c1, c2);
    std::printf("\nEpipole cases (forward motion; E in px^2; residual = |x2^T F x1| normalised)\n");
    std::printf("%-24s | %-26s | %-26s | %-34s\n", "case", "tvg OPTIMAL", "tvg HARTLEY_STURM",
                "cv::correctMatches");
    auto resid = [&](const double *a, const double *b) {
        const double f0 = 600, d[3] = {f0, f0, 1};
        const double x[3] = {a[0] / f0, a[1] / f0, 1}, y[3] = {b[0] / f0, b[1] / f0, 1};
        double r = 0, nn = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                const double v = F[3 * i + j] * d[i] * d[j];
                r += y[i] * v * x[j];
                nn += v * v;
            }
        return std::fabs(r) / std::sqrt(nn);
    };
    for (int i = 0; i < 6; i++) {
        const double ec = sq(c1[2 * i] - p1[2 * i]) + sq(c1[2 * i + 1] - p1[2 * i + 1]) +
                          sq(c2[2 * i] - p2[2 * i]) + sq(c2[2 * i + 1] - p2[2 * i + 1]);
        char a[64], b[64], c[64];
        std::snprintf(a, sizeof a, "%s E %.3g r %.0e", so[i] ? "FAIL" : "ok", e[i],
                      resid(&q1[2 * i], &q2[2 * i]));
        if (sh[i] == TVG_OK)
            std::snprintf(b, sizeof b, "ok E %.3g r %.0e", eh[i], resid(&h1[2 * i], &h2[2 * i]));
        else
            std::snprintf(b, sizeof b, "%s, q = p",
                          sh[i] == TVG_EDEGENERATE ? "EDEGENERATE" : "failed");
        if (std::isfinite(ec))
            std::snprintf(c, sizeof c, "E %.3g r %.0e (%+.2g vs min)", ec,
                          resid(&c1[2 * i], &c2[2 * i]), ec - e[i]);
        else
            std::snprintf(c, sizeof c, "NaN");
        std::printf("%-24s | %-26s | %-26s | %-34s\n", names[i], a, b, c);
    }
}

} // namespace

int main()
{
    std::printf("tvg %s: Figs. 3-5 of Kanatani, Sugaya, Niitsuma (docs/SPEC.md section 6)\n",
                tvg_version_string());
    std::printf(
        "400x400 images, f = 1200 px, f0 = 600, an 11x11 planar grid ~10 units away; lateral "
        "(stable) and forward (unstable, both epipoles inside the grid) motion\n");
    fig3(".");
    fig4();
    fig5();
    epipoles();
    return 0;
}
