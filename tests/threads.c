/* SPDX-License-Identifier: MIT */
/* Every public function called from several threads at once on different data; the results must
   be bit-identical to serial calls on the same data. Used by the Check suite and, built with
   -fsanitize=thread, by make test's ThreadSanitizer run. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"
#include "threads.h"

#define NOUT 4096

typedef struct job {
    uint64_t seed;
    double out[NOUT];
    int status[64];
} job;

static void work(job *jb)
{
    double p1[2 * SIM_N], p2[2 * SIM_N], q1[2 * SIM_N], q2[2 * SIM_N], H[9], Ht[9], v;
    double *o = jb->out;
    int *s = jb->status, m;
    sim_stereo st;
    sim_rng r;
    tvg_homography_options ho;
    tvg_homography_result hr;
    tvg_correct_options co;
    tvg_correct_result cr;
    sim_seed(&r, jb->seed);
    sim_config_A(q1, q2, Ht);
    sim_noise(&r, q1, p1, SIM_N, 1.0);
    sim_noise(&r, q2, p2, SIM_N, 1.0);
    tvg_homography_options_init(&ho);
    tvg_homography_result_init(&hr);
    for (m = TVG_HOMOGRAPHY_LS; m <= TVG_HOMOGRAPHY_ONESTEP; m++) {
        *s++ = tvg_homography_estimate(p1, p2, SIM_N, m, &ho, H, &hr);
        memcpy(o, H, sizeof H);
        o += 9;
        *o++ = hr.residual_rms;
        *s++ = tvg_homography_error(H, Ht, SIM_F0, &v);
        *o++ = v;
    }
    {
        tvg_robust_options ro;
        tvg_robust_result rr;
        unsigned char mask[SIM_N];
        tvg_robust_options_init(&ro);
        tvg_robust_result_init(&rr);
        ro.seed = jb->seed;
        *s++ = tvg_homography_robust(p1, p2, SIM_N, &ro, &ho, H, mask, &rr);
        memcpy(o, H, sizeof H);
        o += 9;
        *o++ = rr.inlier_rms + (double)rr.n_inliers + rr.trials;
    }
    *s++ = tvg_homography_kcr(q1, q2, SIM_N, Ht, SIM_F0, &v, o + 1);
    *o = v;
    o += 82;
    sim_stereo_config((int)(jb->seed % 2), &st);
    sim_noise(&r, st.p1, p1, SIM_N, 1.5);
    sim_noise(&r, st.p2, p2, SIM_N, 1.5);
    *s++ = tvg_fundamental_from_cameras(st.P1, st.P2, H);
    memcpy(o, H, sizeof H);
    o += 9;
    tvg_correct_options_init(&co);
    tvg_correct_result_init(&cr);
    for (m = TVG_CORRECT_OPTIMAL; m <= TVG_CORRECT_HARTLEY_STURM; m++) {
        *s++ = tvg_correct_matches(H, p1, p2, SIM_N, m, &co, q1, q2, o + 4 * SIM_N, NULL, &cr);
        memcpy(o, q1, sizeof q1);
        memcpy(o + 2 * SIM_N, q2, sizeof q2);
        o += 5 * SIM_N;
        *s++ = (int)cr.n_failed + 100 * cr.max_iterations;
    }
    *s++ = tvg_triangulate_dlt(st.P1, st.P2, p1, p2, SIM_N, o);
    o += 4 * SIM_N;
    *s++ = tvg_triangulate_optimal(st.P1, st.P2, p1, p2, SIM_N, TVG_CORRECT_OPTIMAL, &co, o, NULL,
                                   NULL);
    o += 4 * SIM_N;
    {
        double g1[2 * SIM_N], g2[2 * SIM_N], e1[2 * SIM_N], e2[2 * SIM_N];
        tvg_fundamental_options fo;
        tvg_fundamental_result fr;
        sim_fscene fs;
        sim_fscene_config((int)(jb->seed % 3), &fs);
        sim_fscene_points(&fs, &r, SIM_N, g1, g2);
        sim_noise(&r, g1, e1, SIM_N, 1.0);
        sim_noise(&r, g2, e2, SIM_N, 1.0);
        tvg_fundamental_options_init(&fo);
        tvg_fundamental_result_init(&fr);
        for (m = TVG_FUNDAMENTAL_8POINT; m <= TVG_FUNDAMENTAL_ML; m++) {
            *s++ = tvg_fundamental_estimate(e1, e2, SIM_N, m, &fo, H, &fr);
            memcpy(o, H, sizeof H);
            o += 9;
            *o++ = fr.cost + fr.residual_rms + fr.iterations;
            *s++ = tvg_fundamental_error(H, fs.F, SIM_F0, o++);
        }
        *s++ = tvg_fundamental_kcr(g1, g2, SIM_N, fs.F, SIM_F0, o, o + 1);
        o += 82;
    }
    *s++ = (int)strlen(tvg_strerror((int)(jb->seed % 8))) + (int)tvg_version_number();
    *o++ = (double)strlen(tvg_version_string());
}

/* One thread's share: rounds calls of work() on its own seeds, each compared with the serial
   result computed before any thread started. */
typedef struct share {
    job *par, *ser;
    int rounds, bad;
} share;

static void *run(void *arg)
{
    share *sh = arg;
    int r;
    for (r = 0; r < sh->rounds; r++) {
        job *p = &sh->par[r], *q = &sh->ser[r];
        work(p);
        if (memcmp(p->out, q->out, sizeof p->out) || memcmp(p->status, q->status, sizeof p->status))
            sh->bad++;
    }
    return NULL;
}

int tvg_test_threads_rounds(int nthreads, int rounds)
{
    job *par, *ser;
    share sh[16];
    pthread_t tid[16];
    const size_t njobs = (size_t)nthreads * (size_t)rounds;
    size_t k;
    int t, bad = 0;
    if (nthreads < 1 || nthreads > 16 || rounds < 1)
        return -1;
    par = calloc(njobs, sizeof *par);
    ser = calloc(njobs, sizeof *ser);
    if (!par || !ser) {
        free(par);
        free(ser);
        return -1;
    }
    for (k = 0; k < njobs; k++) {
        par[k].seed = ser[k].seed = 1000 + (uint64_t)k;
        work(&ser[k]);
    }
    for (t = 0; t < nthreads; t++) {
        sh[t].par = par + (size_t)t * (size_t)rounds;
        sh[t].ser = ser + (size_t)t * (size_t)rounds;
        sh[t].rounds = rounds;
        sh[t].bad = 0;
    }
    for (t = 0; t < nthreads; t++)
        if (pthread_create(&tid[t], NULL, run, &sh[t]) != 0) {
            sh[t].bad = rounds; /* not run: counts as failed */
            tid[t] = pthread_self();
        }
    for (t = 0; t < nthreads; t++) {
        if (!pthread_equal(tid[t], pthread_self()))
            pthread_join(tid[t], NULL);
        bad += sh[t].bad;
    }
    free(par);
    free(ser);
    return bad;
}

/* The hammer: each thread estimates H again and again by Taubin's method and HyperLS on its own
   10 noisy points, so that the LAPACK calls of different threads (dsptrd, dstemr, dpotrf, dsygst)
   overlap as often as they can. With Debian's serial OpenBLAS and no serialisation, dsygst (and
   dtrsm, which the library used to call) returned wrong results this way. */
#define HAMMER_N 10
#define HAMMER_METHODS 2
static const int hammer_method[HAMMER_METHODS] = {TVG_HOMOGRAPHY_TAUBIN, TVG_HOMOGRAPHY_HYPERLS};

typedef struct hammer {
    double p1[2 * HAMMER_N], p2[2 * HAMMER_N];
    double ref[HAMMER_METHODS][9];
    int ref_status[HAMMER_METHODS];
    int calls, bad;
} hammer;

static int hammer_estimate(const hammer *hm, int method, double H[9])
{
    tvg_homography_options ho;
    tvg_homography_options_init(&ho);
    memset(H, 0, 9 * sizeof *H);
    return tvg_homography_estimate(hm->p1, hm->p2, HAMMER_N, hammer_method[method], &ho, H, NULL);
}

static void *hammer_run(void *arg)
{
    hammer *hm = arg;
    double H[9];
    int k;
    for (k = 0; k < hm->calls; k++) {
        const int m = k % HAMMER_METHODS, st = hammer_estimate(hm, m, H);
        if (st != hm->ref_status[m] || memcmp(H, hm->ref[m], sizeof H))
            hm->bad++;
    }
    return NULL;
}

int tvg_test_threads_hammer(int nthreads, int calls)
{
    double q1[2 * SIM_N], q2[2 * SIM_N], Ht[9];
    hammer hm[16];
    pthread_t tid[16];
    int t, m, bad = 0;
    if (nthreads < 1 || nthreads > 16 || calls < 1)
        return -1;
    sim_config_A(q1, q2, Ht);
    for (t = 0; t < nthreads; t++) {
        sim_rng r;
        sim_seed(&r, 2000 + (uint64_t)t);
        sim_noise(&r, q1, hm[t].p1, HAMMER_N, 2.0);
        sim_noise(&r, q2, hm[t].p2, HAMMER_N, 2.0);
        for (m = 0; m < HAMMER_METHODS; m++)
            hm[t].ref_status[m] = hammer_estimate(&hm[t], m, hm[t].ref[m]);
        hm[t].calls = calls;
        hm[t].bad = 0;
    }
    for (t = 0; t < nthreads; t++)
        if (pthread_create(&tid[t], NULL, hammer_run, &hm[t]) != 0) {
            hm[t].bad = calls; /* not run: counts as failed */
            tid[t] = pthread_self();
        }
    for (t = 0; t < nthreads; t++) {
        if (!pthread_equal(tid[t], pthread_self()))
            pthread_join(tid[t], NULL);
        bad += hm[t].bad;
    }
    return bad;
}

int tvg_test_threads(int nthreads)
{
    return tvg_test_threads_rounds(nthreads, 1);
}
