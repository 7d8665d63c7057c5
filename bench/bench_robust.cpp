// SPDX-License-Identifier: MIT
// make bench: tvg_homography_robust beside cv::findHomography(RANSAC, 3.0) and
// cv::findHomography(USAC_MAGSAC, 3.0) on the same data in the same run, single thread:
//  - graf1 -> graf3 of opencv-doc (SIFT, ratio test 0.8): time per call and the mean error
//    against the ground truth H1to3p over a 20x20 grid covering graf1 (tvg: every seed 0-10);
//  - synthetic planes, 1000 matches, 10-70 % outliers, sigma = 1 px in both images: time per
//    call, and the RMS over the true inliers of |H x - H_true x| at their true positions x, also
//    for FNS fitted to exactly the true inliers (the bound a robust estimator can reach), with
//    the recall and precision of the true inliers.
// Times are medians of interleaved rounds (every round times each candidate in turn), in CPU time
// of the calling thread (CLOCK_THREAD_CPUTIME_ID; all candidates run single-threaded), so that
// time the thread spends descheduled on a loaded machine is not counted.
//  - PROSAC: 1000 matches, 80 % outliers, sigma = 1 px, with synthetic match qualities (inliers
//    uniform in [0.5, 1.5), outliers in [0, 1)): tvg without and with them, RANSAC, USAC_MAGSAC,
//    and USAC_PROSAC on the matches sorted by decreasing quality (the order it expects).
//   bench_robust [DATA_DIR] [--only graf|SYN_PERCENT [--loop SECONDS] [--calls N] [--opencv]]
// --only prosac runs the PROSAC table alone; --only graf|SYN_PERCENT runs tvg alone (seeds 0-10 in turn) or cv::findHomography(RANSAC) on one data set, for a
// profiler (perf record -g, valgrind --tool=callgrind).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <time.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim.h"
#include "tvg.h"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int SEEDS = 11; // tvg runs cycle through seeds 0-10

double seconds_since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

double thread_seconds()
{
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Interleaved timing, as bench_homography: batches of ~5 ms, median over the rounds.
struct Timer {
    std::vector<std::function<void()>> fns;
    std::vector<int> reps;
    std::vector<std::vector<double>> samples;

    size_t add(std::function<void()> f)
    {
        int r = 1;
        for (;;) {
            const double t0 = thread_seconds();
            for (int i = 0; i < r; i++)
                f();
            if (thread_seconds() - t0 > 0.005)
                break;
            r *= 2;
        }
        fns.push_back(std::move(f));
        reps.push_back(r);
        samples.emplace_back();
        return fns.size() - 1;
    }

    void run(int rounds)
    {
        for (int k = 0; k < rounds; k++)
            for (size_t j = 0; j < fns.size(); j++) {
                const double t0 = thread_seconds();
                for (int i = 0; i < reps[j]; i++)
                    fns[j]();
                samples[j].push_back((thread_seconds() - t0) * 1e6 / reps[j]);
            }
    }

    double median_us(size_t j) const
    {
        std::vector<double> t = samples[j];
        std::sort(t.begin(), t.end());
        return t[t.size() / 2];
    }
};

struct Data {
    std::vector<double> p1, p2; // interleaved pixels
    std::vector<double> t1;     // true positions in image 1 (synthetic)
    std::vector<unsigned char> truth;
    double Ht[9];
};

std::vector<cv::Point2d> points(const std::vector<double> &p)
{
    std::vector<cv::Point2d> q(p.size() / 2);
    for (size_t i = 0; i < q.size(); i++)
        q[i] = cv::Point2d(p[2 * i], p[2 * i + 1]);
    return q;
}

bool load_graf(const std::string &dir, Data *d, cv::Size *size)
{
    const cv::Mat a = cv::imread(dir + "/graf1.png"), b = cv::imread(dir + "/graf3.png");
    cv::FileStorage fs(dir + "/H1to3p.xml", cv::FileStorage::READ);
    cv::Mat Hgt;
    if (fs.isOpened())
        fs["H13"] >> Hgt;
    if (a.empty() || b.empty() || Hgt.empty())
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
            const cv::Point2f u = ka[k[0].queryIdx].pt, v = kb[k[0].trainIdx].pt;
            d->p1.insert(d->p1.end(), {u.x, u.y});
            d->p2.insert(d->p2.end(), {v.x, v.y});
        }
    for (int i = 0; i < 9; i++)
        d->Ht[i] = Hgt.at<double>(i / 3, i % 3);
    *size = a.size();
    return true;
}

// n matches of a random plane homography of a 1000 x 1000 image, a fraction `out` of them
// outliers (image 2 point uniform), inliers with sigma px of Gaussian noise in both images.
Data synthetic(uint64_t seed, size_t n, double out, double sigma)
{
    sim_rng r;
    sim_seed(&r, seed);
    Data d;
    double *H = d.Ht;
    H[0] = 1 + 0.3 * (sim_uniform(&r) - 0.5);
    H[1] = 0.3 * (sim_uniform(&r) - 0.5);
    H[2] = 100 * (sim_uniform(&r) - 0.5);
    H[3] = 0.3 * (sim_uniform(&r) - 0.5);
    H[4] = 1 + 0.3 * (sim_uniform(&r) - 0.5);
    H[5] = 100 * (sim_uniform(&r) - 0.5);
    H[6] = 4e-4 * (sim_uniform(&r) - 0.5);
    H[7] = 4e-4 * (sim_uniform(&r) - 0.5);
    H[8] = 1;
    // exactly round(out * n) outliers, at random places
    const size_t n_out = (size_t)std::lround(out * (double)n);
    d.truth.assign(n, 1);
    for (size_t k = 0; k < n_out;) {
        const size_t i = (size_t)(sim_uniform(&r) * (double)n);
        if (d.truth[i]) {
            d.truth[i] = 0;
            k++;
        }
    }
    for (size_t i = 0; i < n; i++) {
        const double x = 1000 * sim_uniform(&r), y = 1000 * sim_uniform(&r);
        double u, v;
        sim_apply(H, x, y, &u, &v);
        d.t1.insert(d.t1.end(), {x, y});
        if (d.truth[i]) {
            d.p1.insert(d.p1.end(), {x + sigma * sim_gauss(&r), y + sigma * sim_gauss(&r)});
            d.p2.insert(d.p2.end(), {u + sigma * sim_gauss(&r), v + sigma * sim_gauss(&r)});
        } else {
            d.p1.insert(d.p1.end(), {x, y});
            d.p2.insert(d.p2.end(), {1000 * sim_uniform(&r), 1000 * sim_uniform(&r)});
        }
    }
    return d;
}

// RMS over the true inliers of |H x - H_true x| at their true positions x, pixels.
double transfer_rms(const double *H, const Data &d)
{
    double sum = 0;
    size_t m = 0;
    for (size_t i = 0; i < d.truth.size(); i++)
        if (d.truth[i]) {
            double u, v, ut, vt;
            sim_apply(H, d.t1[2 * i], d.t1[2 * i + 1], &u, &v);
            sim_apply(d.Ht, d.t1[2 * i], d.t1[2 * i + 1], &ut, &vt);
            sum += (u - ut) * (u - ut) + (v - vt) * (v - vt);
            m++;
        }
    return std::sqrt(sum / (double)m);
}

// Mean distance between H-mapped and truth-mapped points of a 20x20 grid over image 1.
double grid_error(const double *H, const double *Ht, cv::Size size)
{
    double sum = 0;
    for (int i = 0; i < 20; i++)
        for (int j = 0; j < 20; j++) {
            const double x = (size.width - 1) * j / 19.0, y = (size.height - 1) * i / 19.0;
            double u, v, ut, vt;
            sim_apply(H, x, y, &u, &v);
            sim_apply(Ht, x, y, &ut, &vt);
            sum += std::hypot(u - ut, v - vt);
        }
    return sum / 400;
}

int tvg_run(const Data &d, uint64_t seed, double *H, unsigned char *mask, double threshold = 3.0)
{
    tvg_robust_options o;
    tvg_robust_options_init(&o);
    o.seed = seed;
    o.threshold = threshold;
    return tvg_homography_robust(d.p1.data(), d.p2.data(),
                                 d.truth.empty() ? d.p1.size() / 2 : d.truth.size(), &o, nullptr, H,
                                 mask, nullptr);
}

void cv_run(const std::vector<cv::Point2d> &a, const std::vector<cv::Point2d> &b, int method,
            double *H, std::vector<unsigned char> *mask, double threshold = 3.0)
{
    cv::Mat m;
    const cv::Mat Hc = cv::findHomography(a, b, method, threshold, m);
    if (Hc.empty()) {
        std::fill(H, H + 9, 0.0);
        mask->assign(a.size(), 0);
        return;
    }
    for (int i = 0; i < 9; i++)
        H[i] = Hc.at<double>(i / 3, i % 3);
    mask->assign(m.ptr<unsigned char>(), m.ptr<unsigned char>() + a.size());
}

void loop(const Data &d, double secs, long max_calls, bool opencv)
{
    std::vector<unsigned char> mask(d.p1.size() / 2);
    const auto a = points(d.p1), b = points(d.p2);
    double H[9];
    const double t0 = thread_seconds();
    long calls = 0;
    while (thread_seconds() - t0 < secs && calls < max_calls) {
        if (opencv)
            cv_run(a, b, cv::RANSAC, H, &mask);
        else
            tvg_run(d, (uint64_t)(calls % SEEDS), H, mask.data());
        calls++;
    }
    std::printf("%ld calls, %.1f us per call (thread CPU time)\n", calls,
                (thread_seconds() - t0) * 1e6 / (double)calls);
}

void bench_graf(const Data &d, cv::Size size)
{
    const size_t n = d.p1.size() / 2;
    const auto a = points(d.p1), b = points(d.p2);
    std::vector<unsigned char> mask(n), cmask;
    double H[9], worst = 0, best = HUGE_VAL;
    size_t in_lo = n, in_hi = 0;
    for (int s = 0; s < SEEDS; s++) {
        if (tvg_run(d, (uint64_t)s, H, mask.data()) != TVG_OK) {
            std::printf("tvg failed for seed %d\n", s);
            continue;
        }
        const double e = grid_error(H, d.Ht, size);
        const size_t k = (size_t)std::count(mask.begin(), mask.end(), 1);
        worst = std::max(worst, e);
        best = std::min(best, e);
        in_lo = std::min(in_lo, k);
        in_hi = std::max(in_hi, k);
    }
    double Hr[9], Hm[9];
    cv_run(a, b, cv::RANSAC, Hr, &cmask);
    const size_t in_r = (size_t)std::count(cmask.begin(), cmask.end(), 1);
    cv_run(a, b, cv::USAC_MAGSAC, Hm, &cmask);
    const size_t in_m = (size_t)std::count(cmask.begin(), cmask.end(), 1);

    Timer t;
    long call = 0;
    const size_t jt = t.add([&] { tvg_run(d, (uint64_t)(call++ % SEEDS), H, mask.data()); });
    const size_t jr = t.add([&] { cv_run(a, b, cv::RANSAC, Hr, &cmask); });
    const size_t jm = t.add([&] { cv_run(a, b, cv::USAC_MAGSAC, Hm, &cmask); });
    t.run(21);
    const double tr = t.median_us(jr);
    std::printf("graf1 -> graf3, %zu SIFT matches (error: mean px over a 20x20 grid against "
                "H1to3p)\n",
                n);
    std::printf("  %-36s %10s %8s %12s %14s\n", "", "us/call", "/ RANSAC", "grid err px",
                "inliers");
    std::printf("  %-36s %10.1f %8.2f  %.3f-%.3f %8zu-%zu\n", "tvg_homography_robust, seeds 0-10",
                t.median_us(jt), t.median_us(jt) / tr, best, worst, in_lo, in_hi);
    std::printf("  %-36s %10.1f %8.2f  %11.3f %14zu\n", "cv::findHomography(RANSAC, 3.0)", tr, 1.0,
                grid_error(Hr, d.Ht, size), in_r);
    std::printf("  %-36s %10.1f %8.2f  %11.3f %14zu\n", "cv::findHomography(USAC_MAGSAC, 3.0)",
                t.median_us(jm), t.median_us(jm) / tr, grid_error(Hm, d.Ht, size), in_m);
}

// Squared Sampson distance of (x1, x2) from H: the first-order geometric distance the robust
// estimator thresholds, r^T (J J^T)^-1 r for the two residuals r of x2 ~ H x1 (inhomogeneous)
// and their Jacobian J in (x, y, u, v).
double sampson_h(const double *H, const double *x1, const double *x2)
{
    const double x = x1[0], y = x1[1], u = x2[0], v = x2[1];
    const double h1 = H[0] * x + H[1] * y + H[2], h2 = H[3] * x + H[4] * y + H[5],
                 h3 = H[6] * x + H[7] * y + H[8];
    const double r1 = h1 - u * h3, r2 = h2 - v * h3;
    const double a1 = H[0] - u * H[6], b1 = H[1] - u * H[7];
    const double a2 = H[3] - v * H[6], b2 = H[4] - v * H[7];
    const double c11 = a1 * a1 + b1 * b1 + h3 * h3, c22 = a2 * a2 + b2 * b2 + h3 * h3,
                 c12 = a1 * a2 + b1 * b2;
    const double det = c11 * c22 - c12 * c12;
    return (c22 * r1 * r1 - 2 * c12 * r1 * r2 + c11 * r2 * r2) / det;
}

// FNS fitted to the true inliers (all of them, or those within threshold px of the true H), and
// the square of its transfer RMS.
double fns_true_rms2(const Data &d, double threshold)
{
    std::vector<double> g1, g2;
    for (size_t i = 0; i < d.truth.size(); i++)
        if (d.truth[i] && (threshold <= 0 ||
                           sampson_h(d.Ht, &d.p1[2 * i], &d.p2[2 * i]) < threshold * threshold)) {
            g1.insert(g1.end(), {d.p1[2 * i], d.p1[2 * i + 1]});
            g2.insert(g2.end(), {d.p2[2 * i], d.p2[2 * i + 1]});
        }
    double H[9];
    tvg_homography_estimate(g1.data(), g2.data(), g1.size() / 2, TVG_HOMOGRAPHY_FNS, nullptr, H,
                            nullptr);
    const double e = transfer_rms(H, d);
    return e * e;
}

struct Accuracy {
    double rms = 0, recall = 0, precision = 0;
};

void score(const double *H, const unsigned char *mask, const Data &d, Accuracy *a, int reps)
{
    size_t tp = 0, fp = 0, fn = 0;
    for (size_t i = 0; i < d.truth.size(); i++) {
        tp += mask[i] && d.truth[i];
        fp += mask[i] && !d.truth[i];
        fn += !mask[i] && d.truth[i];
    }
    const double e = transfer_rms(H, d);
    a->rms += e * e / reps;
    a->recall += (double)tp / (double)(tp + fn) / reps;
    a->precision += tp + fp ? (double)tp / (double)(tp + fp) / reps : 0;
}

void bench_synthetic(double sigma, double threshold)
{
    static const int percents[] = {10, 30, 50, 60, 70};
    const size_t n = 1000;
    const int sets = 5; // data sets per outlier fraction: accuracy over all, time on the first
    std::printf("synthetic plane, %zu matches, sigma = %.2f px in both images, threshold %.0f px; "
                "accuracy over %d data sets x seeds 0-10 (tvg)\n",
                n, sigma, threshold, sets);
    std::printf("  RMS: over the true inliers of |H x - H_true x| at their true positions, px; "
                "FNS(true): FNS fitted to exactly the true inliers;\n  FNS(t): FNS fitted to the "
                "true inliers within the threshold (Sampson distance) of the true H\n");
    std::printf("  %-4s %9s %9s %9s %6s %6s | %7s %7s %7s %7s %8s %7s %8s | %6s %6s\n", "out",
                "tvg us", "RANSAC us", "MAGSAC us", "tvg/R", "tvg/M", "RMS tvg", "RANSAC", "MAGSAC",
                "FNS(tr)", "tvg/FNS", "FNS(t)", "tvg/FNSt", "recall", "prec");
    for (int pc : percents) {
        Accuracy at, ar, am;
        double fns2 = 0, fnst2 = 0;
        std::vector<Data> data;
        for (int s = 0; s < sets; s++)
            data.push_back(
                synthetic(1000 + 100 * (uint64_t)pc + (uint64_t)s, n, pc / 100.0, sigma));
        std::vector<unsigned char> mask(n), cmask;
        double H[9];
        for (const Data &d : data) {
            fns2 += fns_true_rms2(d, 0) / sets;
            fnst2 += fns_true_rms2(d, threshold) / sets;
            for (int s = 0; s < SEEDS; s++) {
                if (tvg_run(d, (uint64_t)s, H, mask.data(), threshold) != TVG_OK)
                    std::fill(mask.begin(), mask.end(), 0);
                score(H, mask.data(), d, &at, sets * SEEDS);
            }
            const auto a = points(d.p1), b = points(d.p2);
            cv_run(a, b, cv::RANSAC, H, &cmask, threshold);
            score(H, cmask.data(), d, &ar, sets);
            cv_run(a, b, cv::USAC_MAGSAC, H, &cmask, threshold);
            score(H, cmask.data(), d, &am, sets);
        }
        const Data &d = data[0];
        const auto a = points(d.p1), b = points(d.p2);
        Timer t;
        long call = 0;
        const size_t jt = t.add(
            [&] { tvg_run(d, (uint64_t)(call++ % SEEDS), H, mask.data(), threshold); });
        const size_t jr = t.add([&] { cv_run(a, b, cv::RANSAC, H, &cmask, threshold); });
        const size_t jm = t.add([&] { cv_run(a, b, cv::USAC_MAGSAC, H, &cmask, threshold); });
        t.run(15);
        const double tt = t.median_us(jt), tr = t.median_us(jr), tm = t.median_us(jm);
        std::printf("  %3d%% %9.1f %9.1f %9.1f %6.2f %6.2f | %7.3f %7.3f %7.3f %7.3f %8.3f %7.3f "
                    "%8.3f | %6.4f %6.4f\n",
                    pc, tt, tr, tm, tt / tr, tt / tm, std::sqrt(at.rms), std::sqrt(ar.rms),
                    std::sqrt(am.rms), std::sqrt(fns2), std::sqrt(at.rms / fns2), std::sqrt(fnst2),
                    std::sqrt(at.rms / fnst2), at.recall, at.precision);
    }
}

// The qualities of bench_prosac: overlapping distributions, inliers higher.
std::vector<double> qualities(const Data &d, uint64_t seed)
{
    sim_rng r;
    sim_seed(&r, seed);
    std::vector<double> q(d.truth.size());
    for (size_t i = 0; i < q.size(); i++)
        q[i] = sim_uniform(&r) + (d.truth[i] ? 0.5 : 0.0);
    return q;
}

int tvg_run_q(const Data &d, uint64_t seed, const double *q, double *H, unsigned char *mask,
              int *trials)
{
    tvg_robust_options o;
    tvg_robust_result res;
    tvg_robust_options_init(&o);
    tvg_robust_result_init(&res);
    o.seed = seed;
    o.quality = q;
    const int st = tvg_homography_robust(d.p1.data(), d.p2.data(), d.truth.size(), &o, nullptr, H,
                                         mask, &res);
    *trials = st == TVG_OK ? res.trials : o.max_trials;
    return st;
}

// cv::findHomography(USAC_PROSAC) on the matches sorted by decreasing quality (perm), the mask
// put back in the caller's order.
void cv_prosac(const std::vector<cv::Point2d> &a, const std::vector<cv::Point2d> &b,
               const std::vector<size_t> &perm, double *H, std::vector<unsigned char> *mask)
{
    std::vector<cv::Point2d> sa(a.size()), sb(b.size());
    for (size_t k = 0; k < perm.size(); k++) {
        sa[k] = a[perm[k]];
        sb[k] = b[perm[k]];
    }
    std::vector<unsigned char> sm;
    cv_run(sa, sb, cv::USAC_PROSAC, H, &sm);
    mask->assign(a.size(), 0);
    for (size_t k = 0; k < perm.size(); k++)
        (*mask)[perm[k]] = sm[k];
}

void bench_prosac()
{
    const size_t n = 1000;
    const int sets = 5, pc = 80;
    const double sigma = 1.0;
    std::printf("PROSAC: synthetic plane, %zu matches, %d %% outliers, sigma = %.2f px, threshold "
                "3 px, qualities: inliers U[0.5, 1.5), outliers U[0, 1); accuracy over %d data "
                "sets x seeds 0-10 (tvg)\n",
                n, pc, sigma, sets);
    std::vector<Data> data;
    std::vector<std::vector<double>> q;
    std::vector<std::vector<size_t>> perm;
    for (int s = 0; s < sets; s++) {
        data.push_back(synthetic(5000 + (uint64_t)s, n, pc / 100.0, sigma));
        q.push_back(qualities(data.back(), 6000 + (uint64_t)s));
        std::vector<size_t> p(n);
        for (size_t i = 0; i < n; i++)
            p[i] = i;
        const std::vector<double> &qs = q.back();
        std::stable_sort(p.begin(), p.end(), [&](size_t x, size_t y) { return qs[x] > qs[y]; });
        perm.push_back(p);
    }
    const char *names[] = {"tvg, no qualities", "tvg, qualities (PROSAC)",
                           "cv::findHomography(RANSAC, 3.0)", "cv::findHomography(USAC_MAGSAC)",
                           "cv::findHomography(USAC_PROSAC)"};
    // accuracy over the calls that returned a model (got[j] of them), right: RMS < 1 px
    Accuracy acc[5];
    double fns2 = 0, trials[2] = {0, 0};
    int right[5] = {0, 0, 0, 0, 0}, got[5] = {0, 0, 0, 0, 0};
    std::vector<unsigned char> mask(n), cmask;
    double H[9];
    auto judge = [&](int j, const Data &d, const unsigned char *m, bool ok) {
        if (!ok)
            return;
        score(H, m, d, &acc[j], 1);
        got[j]++;
        right[j] += transfer_rms(H, d) < 1.0;
    };
    auto has_model = [&] { return std::any_of(H, H + 9, [](double v) { return v != 0; }); };
    for (int s = 0; s < sets; s++) {
        const Data &d = data[s];
        std::vector<double> g1, g2;
        for (size_t i = 0; i < n; i++)
            if (d.truth[i]) {
                g1.insert(g1.end(), {d.p1[2 * i], d.p1[2 * i + 1]});
                g2.insert(g2.end(), {d.p2[2 * i], d.p2[2 * i + 1]});
            }
        tvg_homography_estimate(g1.data(), g2.data(), g1.size() / 2, TVG_HOMOGRAPHY_FNS, nullptr, H,
                                nullptr);
        const double e = transfer_rms(H, d);
        fns2 += e * e / sets;
        for (int w = 0; w < 2; w++)
            for (int seed = 0; seed < SEEDS; seed++) {
                int tr;
                const int st = tvg_run_q(d, (uint64_t)seed, w ? q[s].data() : nullptr, H,
                                         mask.data(), &tr);
                trials[w] += (double)tr / (sets * SEEDS);
                judge(w, d, mask.data(), st == TVG_OK);
            }
        const auto a = points(d.p1), b = points(d.p2);
        cv_run(a, b, cv::RANSAC, H, &cmask);
        judge(2, d, cmask.data(), has_model());
        cv_run(a, b, cv::USAC_MAGSAC, H, &cmask);
        judge(3, d, cmask.data(), has_model());
        cv_prosac(a, b, perm[s], H, &cmask);
        judge(4, d, cmask.data(), has_model());
    }
    const Data &d = data[0];
    const auto a = points(d.p1), b = points(d.p2);
    Timer t;
    long call = 0;
    int tr;
    size_t j[5];
    j[0] = t.add([&] { tvg_run_q(d, (uint64_t)(call++ % SEEDS), nullptr, H, mask.data(), &tr); });
    j[1] = t.add(
        [&] { tvg_run_q(d, (uint64_t)(call++ % SEEDS), q[0].data(), H, mask.data(), &tr); });
    j[2] = t.add([&] { cv_run(a, b, cv::RANSAC, H, &cmask); });
    j[3] = t.add([&] { cv_run(a, b, cv::USAC_MAGSAC, H, &cmask); });
    j[4] = t.add([&] { cv_prosac(a, b, perm[0], H, &cmask); });
    t.run(15);
    const double tref = t.median_us(j[2]);
    std::printf("  %-34s %9s %8s %8s %8s %7s %6s %6s\n", "", "us/call", "/ RANSAC", "trials",
                "RMS px", "/FNS(tr)", "recall", "prec");
    for (int k = 0; k < 5; k++) {
        const int calls = k < 2 ? sets * SEEDS : sets;
        char tcol[16] = "";
        if (k < 2)
            std::snprintf(tcol, sizeof tcol, "%.0f", trials[k]);
        const double g = got[k] ? got[k] : 1;
        std::printf("  %-34s %9.1f %8.2f %8s %8.3f %7.3f %6.4f %6.4f  (right %d of %d)\n", names[k],
                    t.median_us(j[k]), t.median_us(j[k]) / tref, tcol, std::sqrt(acc[k].rms / g),
                    std::sqrt(acc[k].rms / g / fns2), acc[k].recall / g, acc[k].precision / g,
                    right[k], calls);
    }
    std::printf("  (accuracy over the calls that returned a model; FNS fitted to the true "
                "inliers: RMS %.3f px; right: RMS < 1 px)\n",
                std::sqrt(fns2));
}

} // namespace

int main(int argc, char **argv)
{
    std::string dir = "/usr/share/doc/opencv-doc/examples/data", only;
    double secs = 10;
    long calls = 1L << 40;
    bool opencv = false;
    for (int i = 1; i < argc; i++) {
        if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
            only = argv[++i];
        else if (!std::strcmp(argv[i], "--loop") && i + 1 < argc)
            secs = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--opencv"))
            opencv = true;
        else if (!std::strcmp(argv[i], "--calls") && i + 1 < argc)
            calls = std::atol(argv[++i]);
        else
            dir = argv[i];
    }
    cv::setNumThreads(1);
    Data graf;
    cv::Size size;
    const bool have_graf = (only.empty() || only == "graf") && load_graf(dir, &graf, &size);
    if (only == "prosac") {
        bench_prosac();
        return 0;
    }
    if (!only.empty()) {
        if (only == "graf" && have_graf)
            loop(graf, secs, calls, opencv);
        else if (only != "graf")
            loop(synthetic(1000 + 100 * (uint64_t)std::atoi(only.c_str()), 1000,
                           std::atoi(only.c_str()) / 100.0, 1.0),
                 secs, calls, opencv);
        return 0;
    }
    if (have_graf)
        bench_graf(graf, size);
    else
        std::fprintf(stderr, "bench_robust: no graf1.png, graf3.png, H1to3p.xml in %s\n",
                     dir.c_str());
    std::printf("\n");
    bench_synthetic(1.0, 3.0);
    std::printf("\n");
    bench_synthetic(1.0, 4.0);
    std::printf("\n");
    bench_synthetic(0.75, 3.0);
    std::printf("\n");
    bench_prosac();
    return have_graf ? 0 : 1;
}
