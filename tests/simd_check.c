/* SPDX-License-Identifier: MIT */
/* The results must not depend on the processor: every public function with SIMD paths (AVX2 where
   the processor has it, else SSE2) is called on fixed synthetic data, and the bits of its outputs
   are printed as one FNV-1a hash a call. make simd-check links this program with the library and
   with a second build of it compiled with -DTVG_NO_AVX2, runs both on this machine and compares
   the two outputs byte for byte. The first line says whether the library runs its AVX2 code here
   (it must for the library, and must not for the second build; on a processor without AVX2 the
   comparison is skipped). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "correction.h"
#include "sim.h"
#include "tvg.h"

#define NMAX 4000

typedef struct hash {
    uint64_t h;
} hash;

static void hash_init(hash *s)
{
    s->h = 0xcbf29ce484222325ULL;
}

static void hash_bytes(hash *s, const void *p, size_t len)
{
    const unsigned char *b = p;
    size_t i;
    for (i = 0; i < len; i++) {
        s->h ^= b[i];
        s->h *= 0x100000001b3ULL;
    }
}

static void report(const char *what, int status, const hash *s)
{
    printf("%-44s status %3d  %016llx\n", what, status, (unsigned long long)s->h);
}

/* p1 + N(0, sigma^2), p2 + N(0, sigma^2) in place. */
static void add_noise(sim_rng *r, double *p1, double *p2, size_t n, double sigma)
{
    size_t i;
    for (i = 0; i < 2 * n; i++) {
        p1[i] += sigma * sim_gauss(r);
        p2[i] += sigma * sim_gauss(r);
    }
}

/* ---- homography: FNS and the robust estimate ------------------------------------------------- */
/* n points of image 1 uniform in [0, 1000] x [0, 800], mapped by H, with noise; the last n_out
   replaced by random pairs (outliers). */
static void plane_matches(sim_rng *r, const double H[9], size_t n, size_t n_out, double sigma,
                          double *p1, double *p2)
{
    size_t i;
    for (i = 0; i < n; i++) {
        p1[2 * i] = 1000 * sim_uniform(r);
        p1[2 * i + 1] = 800 * sim_uniform(r);
        sim_apply(H, p1[2 * i], p1[2 * i + 1], &p2[2 * i], &p2[2 * i + 1]);
    }
    add_noise(r, p1, p2, n, sigma);
    for (i = n - n_out; i < n; i++) {
        p2[2 * i] = 1000 * sim_uniform(r);
        p2[2 * i + 1] = 800 * sim_uniform(r);
    }
}

static void homography_fns(const char *what, const double *p1, const double *p2, size_t n)
{
    double H[9] = {0};
    tvg_homography_result res;
    hash s;
    int st;
    tvg_homography_result_init(&res);
    st = tvg_homography_estimate(p1, p2, n, TVG_HOMOGRAPHY_FNS, NULL, H, &res);
    hash_init(&s);
    hash_bytes(&s, H, sizeof H);
    hash_bytes(&s, &res, sizeof res);
    report(what, st, &s);
}

static void homographies(void)
{
    static double p1[2 * NMAX], p2[2 * NMAX];
    double H[9];
    sim_rng r;
    size_t n;
    unsigned seed;
    char what[64];
    sim_seed(&r, 1);
    n = sim_config_A(p1, p2, H);
    add_noise(&r, p1, p2, n, 1.0);
    homography_fns("homography FNS, configuration A", p1, p2, n);
    n = sim_config_C(p1, p2, H);
    add_noise(&r, p1, p2, n, 1.0);
    homography_fns("homography FNS, configuration C", p1, p2, n);
    sim_h_pixels(SIM_HN, SIM_F0, H);
    plane_matches(&r, H, 1001, 0, 1.0, p1, p2);
    homography_fns("homography FNS, 1001 points", p1, p2, 1001);
    plane_matches(&r, H, 1503, 500, 1.0, p1, p2);
    for (seed = 0; seed < 3; seed++) {
        tvg_robust_options opt;
        tvg_robust_result res;
        unsigned char mask[NMAX] = {0};
        double Hr[9] = {0};
        hash s;
        int st;
        tvg_robust_options_init(&opt);
        tvg_robust_result_init(&res);
        opt.seed = seed;
        st = tvg_homography_robust(p1, p2, 1503, &opt, NULL, Hr, mask, &res);
        hash_init(&s);
        hash_bytes(&s, Hr, sizeof Hr);
        hash_bytes(&s, mask, 1503);
        hash_bytes(&s, &res, sizeof res);
        snprintf(what, sizeof what, "homography robust, 1503 matches, seed %u", seed);
        report(what, st, &s);
    }
}

/* ---- correction and triangulation ------------------------------------------------------------ */
static void correct_all(const char *scene, const double F[9], const double P1[12],
                        const double P2[12], const double *p1, const double *p2, size_t n)
{
    static double q1[2 * NMAX], q2[2 * NMAX], err[NMAX], X[4 * NMAX];
    static int status[NMAX];
    static const char *name[3] = {"OPTIMAL", "FIRST_ORDER", "HARTLEY_STURM"};
    char what[80];
    int method;
    for (method = 0; method < 3; method++) {
        tvg_correct_result res;
        hash s;
        int st;
        memset(q1, 0, 2 * n * sizeof *q1);
        memset(q2, 0, 2 * n * sizeof *q2);
        memset(err, 0, n * sizeof *err);
        memset(status, 0, n * sizeof *status);
        tvg_correct_result_init(&res);
        st = tvg_correct_matches(F, p1, p2, n, method, NULL, q1, q2, err, status, &res);
        hash_init(&s);
        hash_bytes(&s, q1, 2 * n * sizeof *q1);
        hash_bytes(&s, q2, 2 * n * sizeof *q2);
        hash_bytes(&s, err, n * sizeof *err);
        hash_bytes(&s, status, n * sizeof *status);
        hash_bytes(&s, &res, sizeof res);
        snprintf(what, sizeof what, "correct %s, %s", name[method], scene);
        report(what, st, &s);
        memset(X, 0, 4 * n * sizeof *X);
        memset(err, 0, n * sizeof *err);
        memset(status, 0, n * sizeof *status);
        st = tvg_triangulate_optimal(P1, P2, p1, p2, n, method, NULL, X, err, status);
        hash_init(&s);
        hash_bytes(&s, X, 4 * n * sizeof *X);
        hash_bytes(&s, err, n * sizeof *err);
        hash_bytes(&s, status, n * sizeof *status);
        snprintf(what, sizeof what, "triangulate %s, %s", name[method], scene);
        report(what, st, &s);
    }
}

static void corrections(void)
{
    static double p1[2 * NMAX], p2[2 * NMAX];
    static sim_stereo st;
    const int scenes[3] = {SIM_LATERAL, SIM_FORWARD, SIM_FORWARD_NEAR};
    sim_rng r;
    char what[64];
    int k;
    sim_seed(&r, 2);
    for (k = 0; k < 3; k++) {
        double F[9];
        size_t i, n = 1003;
        sim_stereo_config(scenes[k], &st);
        if (tvg_fundamental_from_cameras(st.P1, st.P2, F) != TVG_OK)
            printf("fundamental_from_cameras failed\n");
        memcpy(p1, st.p1, sizeof st.p1);
        memcpy(p2, st.p2, sizeof st.p2);
        for (i = SIM_N; i < n; i++) {
            double X[4];
            sim_stereo_random_point(&st, &r, X);
            sim_project(st.P1, X, p1 + 2 * i);
            sim_project(st.P2, X, p2 + 2 * i);
        }
        add_noise(&r, p1, p2, n, 1.0);
        for (i = n - 50; i < n; i++) { /* gross mismatches: the slow and exact paths */
            p2[2 * i] = p2[2 * i] + 300 * (sim_uniform(&r) - 0.5);
            p2[2 * i + 1] = p2[2 * i + 1] + 300 * (sim_uniform(&r) - 0.5);
        }
        snprintf(what, sizeof what, "%s, %zu pairs", sim_stereo_name(scenes[k]), n);
        correct_all(what, F, st.P1, st.P2, p1, p2, n);
    }
}

/* ---- fundamental matrix: every method, and the robust estimate -------------------------------- */
static void fundamental_all(const char *scene, const double *p1, const double *p2, size_t n)
{
    static const char *name[5] = {"8POINT", "LS", "TAUBIN", "HYPERLS", "ML"};
    char what[80];
    int method;
    for (method = 0; method < 5; method++) {
        tvg_fundamental_result res;
        double F[9] = {0};
        hash s;
        int st;
        tvg_fundamental_result_init(&res);
        st = tvg_fundamental_estimate(p1, p2, n, method, NULL, F, &res);
        hash_init(&s);
        hash_bytes(&s, F, sizeof F);
        hash_bytes(&s, &res, sizeof res);
        snprintf(what, sizeof what, "fundamental %s, %s", name[method], scene);
        report(what, st, &s);
    }
}

static void fundamentals(void)
{
    static double p1[2 * NMAX], p2[2 * NMAX];
    static const char *scene[3] = {"converging", "forward", "shallow"};
    static const size_t sizes[3] = {50, 257, 1003};
    sim_fscene fs;
    sim_rng r;
    char what[64];
    int k, j;
    sim_seed(&r, 3);
    for (k = 0; k < 3; k++) {
        sim_fscene_config(k, &fs);
        for (j = 0; j < 3; j++) {
            sim_fscene_points(&fs, &r, sizes[j], p1, p2);
            add_noise(&r, p1, p2, sizes[j], 1.0);
            snprintf(what, sizeof what, "%s, %zu pairs", scene[k], sizes[j]);
            fundamental_all(what, p1, p2, sizes[j]);
        }
    }
}

/* The converging cameras of sim_fscene_config, n_plane matches on the plane Z = 10 + 0.2 X of
   camera 1, n_off in the volume Z in [6, 14], sigma 0.5 px, and n_out random pairs, in a random
   order of kinds. */
static size_t plane_scene(sim_rng *r, int n_plane, int n_off, int n_out, double *p1, double *p2)
{
    sim_fscene fs;
    size_t n = 0;
    int total = n_plane + n_off + n_out;
    sim_fscene_config(SIM_F_CONVERGING, &fs);
    while (total > 0) {
        const double u = sim_uniform(r) * total;
        const double x = SIM_F_W * sim_uniform(r), y = SIM_F_H * sim_uniform(r);
        const double ray = (x - fs.K[2]) / fs.K[0];
        double z, X[4], q[2];
        if (u >= n_plane + n_off) {
            p1[2 * n] = x, p1[2 * n + 1] = y;
            p2[2 * n] = SIM_F_W * sim_uniform(r), p2[2 * n + 1] = SIM_F_H * sim_uniform(r);
            n++, n_out--, total--;
            continue;
        }
        z = u < n_plane ? 10 / (1 - 0.2 * ray) : 6 + 8 * sim_uniform(r);
        X[0] = ray * z, X[1] = (y - fs.K[5]) / fs.K[4] * z, X[2] = z, X[3] = 1;
        sim_project(fs.P2, X, q);
        if (!(q[0] > 0 && q[0] < SIM_F_W && q[1] > 0 && q[1] < SIM_F_H))
            continue;
        p1[2 * n] = x + 0.5 * sim_gauss(r), p1[2 * n + 1] = y + 0.5 * sim_gauss(r);
        p2[2 * n] = q[0] + 0.5 * sim_gauss(r), p2[2 * n + 1] = q[1] + 0.5 * sim_gauss(r);
        if (u < n_plane)
            n_plane--;
        else
            n_off--;
        n++, total--;
    }
    return n;
}

static void fundamentals_robust(void)
{
    static double p1[2 * NMAX], p2[2 * NMAX];
    static const int kinds[3][3] = {{420, 80, 250}, {150, 30, 20}, {2400, 400, 1200}};
    sim_rng r;
    char what[80];
    int k;
    unsigned seed;
    sim_seed(&r, 4);
    for (k = 0; k < 3; k++) {
        const size_t n = plane_scene(&r, kinds[k][0], kinds[k][1], kinds[k][2], p1, p2);
        for (seed = 0; seed < 3; seed++) {
            static unsigned char mask[NMAX];
            tvg_robust_options opt;
            tvg_robust_result res;
            double F[9] = {0};
            hash s;
            int st;
            tvg_robust_options_init(&opt);
            tvg_robust_result_init(&res);
            opt.threshold = 1.0;
            opt.seed = seed;
            memset(mask, 0, n);
            st = tvg_fundamental_robust(p1, p2, n, &opt, NULL, F, mask, &res);
            hash_init(&s);
            hash_bytes(&s, F, sizeof F);
            hash_bytes(&s, mask, n);
            hash_bytes(&s, &res, sizeof res);
            snprintf(what, sizeof what, "fundamental robust, %d+%d+%d, seed %u", kinds[k][0],
                     kinds[k][1], kinds[k][2], seed);
            report(what, st, &s);
        }
    }
}

int main(void)
{
    printf("AVX2 code runs: %s\n", tvg__correction_simd_avx2() ? "yes" : "no");
    homographies();
    corrections();
    fundamentals();
    fundamentals_robust();
    return 0;
}
