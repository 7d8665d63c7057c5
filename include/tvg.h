/* SPDX-License-Identifier: MIT */
/*
 * tvg: two-view geometry at the accuracy limit.
 *
 * Homographies from point correspondences by the estimators of Niitsuma, Rangarajan and Kanatani,
 * "High Accuracy Homography Computation without Iterations" (LS, Taubin, HyperLS), with Hartley's
 * normalised DLT, multi-constraint FNS (maximum likelihood) and the KCR lower bound.
 * Triangulation from two views by Kanatani, Sugaya and Niitsuma, "Triangulation from Two Views:
 * Hartley-Sturm vs. Optimal Correction": optimal correction to the epipolar constraint (first
 * order, and iterated to the exact minimum of the reprojection error), the Hartley-Sturm sextic
 * method, and 3-D points.
 *
 * Conventions (all functions):
 *  - A point list is `const double *p` holding n points interleaved: p[2*i] = x, p[2*i+1] = y, in
 *    pixels. This is the layout of a C-contiguous n x 2 array and of std::vector<cv::Point2d>.
 *  - Matrices are row-major double arrays: 3x3 is double[9], 3x4 is double[12].
 *  - H maps image 1 to image 2 in pixel homogeneous coordinates, (x2, y2, 1) ~ H (x1, y1, 1), the
 *    convention of cv::findHomography(p1, p2). A returned H has unit Frobenius norm and H[8] >= 0
 *    (if H[8] == 0, its first nonzero entry is positive).
 *  - F satisfies (x2, y2, 1) F (x1, y1, 1)^T = 0, the convention of OpenCV and Hartley-Zisserman
 *    (the paper uses the transpose; the library converts inside). Camera matrices P are 3x4 with
 *    x ~ P X. Homogeneous 3-D points are double[4] per point, unit norm, last coordinate >= 0.
 *  - f0 is the papers' scale constant in pixels, about the image size. Computations are done in
 *    f0-normalised coordinates (x/f0, y/f0, 1) and results returned in pixels. In the options
 *    structs f0 = 0, the default since 0.2 (0.1: 600), means "chosen from the data of the call":
 *    f0 = 2 max(r1, r2), r_k = sqrt(sum_i (x_i^2 + y_i^2) / (2n)) the RMS coordinate of image k
 *    about its pixel origin (1 if both are 0). For points spread over a W x H image with the
 *    origin at a corner that is 2 sqrt((W^2 + H^2) / 6), about the larger side (5900 for 6000 x
 *    4000). Measured on HyperLS, whose accuracy depends on f0: within 2 % of the best fixed f0 on
 *    the paper's 600 px configuration A and on a 6000 x 4000 camera, where the old 600 lost a
 *    factor 1.7 (not on a small patch under strong perspective, the paper's configuration C,
 *    where a smaller f0 is better); FNS, the correction and the triangulation reach the same
 *    minima whatever f0. The automatic f0 depends on the points of each call: set f0 (to the
 *    image size) for results that must not depend on how the points are split into calls, for
 *    the papers' f0 = 600, and for a small patch far from the origin (the automatic f0 grows
 *    with the offset, and a patch small against it does not determine H: TVG_EDEGENERATE). A
 *    negative or non-finite f0 is TVG_EINVAL, and so are, with the automatic f0, coordinates
 *    beyond 1e140 px (where sums of their squares could overflow). tvg_homography_kcr and tvg_homography_error take
 *    f0 explicitly (> 0): their measure is defined by it.
 *  - Options structs start with uint32_t struct_size; *_options_init() fills the defaults and sets
 *    struct_size = sizeof. NULL options mean the defaults. A struct_size below the first released
 *    size gives TVG_ESIZE. Result structs follow the same rule; a NULL result means "not wanted".
 *  - Outputs are caller-allocated; the library keeps no pointer to them after the call.
 *
 * Status rule (every function that returns int):
 *  - TVG_OK (0) is success; anything else is a tvg_status, and tvg_strerror() describes it.
 *  - A call-level failure is detected before any output is written, and then nothing is written,
 *    neither the outputs nor the result struct: TVG_EINVAL, TVG_ESIZE and TVG_ENOMEM always, and
 *    TVG_EDEGENERATE and TVG_ELAPACK when the input as a whole is at fault (points that do not
 *    determine H, cameras of rank < 3, LAPACK failing on the call's matrices).
 *  - The one exception: TVG_ENOCONVERGE from tvg_homography_estimate writes the last iterate.
 *  - Per-point functions (tvg_correct_matches, tvg_triangulate_optimal) process every point once
 *    the call is accepted. A point that cannot be done gets its own status in point_status and
 *    q = p; the call then writes every output and returns the first point's status (TVG_OK if
 *    none failed). Point statuses are TVG_EDEGENERATE (HARTLEY_STURM: a point at its epipole) and
 *    TVG_ENOCONVERGE (an iteration limit); no per-point work calls LAPACK, so TVG_ELAPACK is only
 *    ever call-level. The same value can also be a call-level failure; to tell
 *    them apart, pass a result struct (tvg_correct_result_init sets n_failed = 0): it is written
 *    exactly when the points were processed, so a failed call leaves n_failed == 0 and failed
 *    points make it > 0. point_status is likewise written only when the points were processed.
 *
 * Threads: all functions are reentrant; concurrent calls are safe if they do not share output
 * buffers, and give bit-identical results to serial calls, on any LAPACK/BLAS backend. There is
 * no global mutable state but one guard for the backend: the first LAPACK call of the process
 * looks up (once, through pthread_once and dlsym) whether the LAPACK/BLAS it runs on is an
 * OpenBLAS other than its pthreads build (openblas_get_parallel() != 1: the serial build, which
 * claims its work buffers without a lock, and, as a precaution, the OpenMP build); with such a backend the
 * library's LAPACK calls take turns on one process-wide mutex, with any other (reference LAPACK,
 * ATLAS, the pthreads OpenBLAS) there is no lock. The mutex orders only this library's calls:
 * a program whose threads also call such an OpenBLAS, directly or through another library, while
 * tvg runs must serialise those calls itself.
 * The LAPACK/BLAS backend may run its own threads.
 */
#ifndef TVG_H
#define TVG_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- export ----------------------------------------------------------------------------------- */
#ifndef TVG_API
#  if defined(_WIN32) && !defined(TVG_STATIC)
#    ifdef TVG_BUILDING
#      define TVG_API __declspec(dllexport)
#    else
#      define TVG_API __declspec(dllimport)
#    endif
#  elif defined(__GNUC__) && __GNUC__ >= 4
#    define TVG_API __attribute__((visibility("default")))
#  else
#    define TVG_API
#  endif
#endif

#ifndef TVG_RESTRICT
#  ifdef __cplusplus
#    define TVG_RESTRICT __restrict
#  else
#    define TVG_RESTRICT restrict
#  endif
#endif

/* ---- version ---------------------------------------------------------------------------------- */
#define TVG_VERSION_MAJOR 0
#define TVG_VERSION_MINOR 2
#define TVG_VERSION_PATCH 0
#define TVG_VERSION_NUMBER (TVG_VERSION_MAJOR * 10000 + TVG_VERSION_MINOR * 100 + TVG_VERSION_PATCH)
#define TVG_VERSION_STRING "0.2.0"

/** Runtime version, major*10000 + minor*100 + patch. Thread-safe. Since 0.1. */
TVG_API unsigned tvg_version_number(void);
/** Runtime version as "major.minor.patch", a static string. Thread-safe. Since 0.1. */
TVG_API const char *tvg_version_string(void);

/* ---- status codes (values pinned forever; append only) ---------------------------------------- */
enum tvg_status {
    TVG_OK = 0,
    TVG_EINVAL = 1,      /* NULL where not allowed, n too small, NaN/Inf input, unknown method */
    TVG_ESIZE = 2,       /* struct_size too small */
    TVG_EDEGENERATE = 3, /* data do not determine the answer: collinear/coincident points, rank
                            loss, a point at an epipole for a method that cannot handle it */
    TVG_ENOCONVERGE = 4, /* iteration limit reached */
    TVG_ELAPACK = 5,     /* LAPACK reported a failure */
    TVG_ENOMEM = 6
};

/** Message for a status code: a static string, never NULL ("unknown error" for unknown codes).
    Thread-safe. Since 0.1. */
TVG_API const char *tvg_strerror(int status);

/* ---- sizes ------------------------------------------------------------------------------------ */
#define TVG_HOMOGRAPHY_LEN 9  /* doubles in H */
#define TVG_FUNDAMENTAL_LEN 9 /* doubles in F */
#define TVG_CAMERA_LEN 12     /* doubles in a 3x4 camera matrix P */
#define TVG_POINT3_LEN 4      /* doubles per homogeneous 3-D point */

/* ---- homography ------------------------------------------------------------------------------- */
enum tvg_homography_method {
    TVG_HOMOGRAPHY_LS = 0,      /* algebraic least squares, ||h|| = 1 (paper eq. 10) */
    TVG_HOMOGRAPHY_DLT = 1,     /* Hartley-normalised DLT (the usual baseline) */
    TVG_HOMOGRAPHY_TAUBIN = 2,  /* Taubin approximation, N = N_T (paper eq. 37) */
    TVG_HOMOGRAPHY_HYPERLS = 3, /* hyper-accurate LS (paper eq. 41): the recommended default */
    TVG_HOMOGRAPHY_FNS = 4,     /* multi-constraint FNS, maximum likelihood (iterative) */
    TVG_HOMOGRAPHY_ONESTEP = 5  /* HyperLS followed by exactly one FNS step: fixed cost */
};

/** Options of tvg_homography_estimate. Fill with tvg_homography_options_init(). */
typedef struct tvg_homography_options {
    uint32_t struct_size; /* sizeof(tvg_homography_options), set by the init function */
    int32_t max_iter;     /* FNS iteration limit, >= 1; default 100 */
    double f0;            /* scale constant in pixels, finite and >= 0; default 0: chosen from
                             the data (the rule above; 0.1's default was 600) */
    double tol;           /* FNS stops when ||h - h_prev|| < tol (unit h, signs aligned), >= 0;
                             default 1e-10 */
    int32_t fns_init;     /* the non-iterative method whose estimate starts FNS:
                             TVG_HOMOGRAPHY_HYPERLS (default), _LS, _DLT or _TAUBIN. The paper
                             started from LS, which fails to converge under strong perspective. */
    int32_t reserved;     /* must be 0 */
} tvg_homography_options;

/** Fill opt with the defaults and set opt->struct_size. opt must not be NULL. Since 0.1. */
TVG_API void tvg_homography_options_init(tvg_homography_options *opt);

/** Optional details of a tvg_homography_estimate call. */
typedef struct tvg_homography_result {
    uint32_t struct_size; /* sizeof(tvg_homography_result), set by the init function */
    int32_t iterations;   /* FNS iterations used (1 for ONESTEP), 0 for the non-iterative methods */
    double residual_rms;  /* RMS Sampson distance of the correspondences from H, pixels (the
                             first-order joint distance to an exactly consistent pair, both
                             images' displacements counted) */
} tvg_homography_result;

/** Fill res with zeros and set res->struct_size. res must not be NULL. Since 0.1. */
TVG_API void tvg_homography_result_init(tvg_homography_result *res);

/**
 * Estimate the homography of n correspondences p1[i] -> p2[i].
 *
 * @param[in]  p1, p2  n points each, interleaved x, y, pixels; finite.
 * @param[in]  n       number of correspondences, >= 4.
 * @param[in]  method  a tvg_homography_method.
 * @param[in]  opt     options, or NULL for the defaults.
 * @param[out] H       9 doubles, row-major, (x2, y2, 1) ~ H (x1, y1, 1), unit Frobenius norm,
 *                     H[8] >= 0.
 * @param[out] res     details, or NULL.
 * @return TVG_OK; TVG_EINVAL for NULL p1/p2/H, n < 4, NaN/Inf, an unknown method or a bad option;
 *         TVG_ESIZE for a too-small struct_size; TVG_EDEGENERATE when the points do not determine
 *         H (fewer than 4 distinct points, all points collinear in either image, a second
 *         near-zero eigenvalue of the moment matrix M); TVG_ENOCONVERGE when FNS reached max_iter
 *         (H and res then hold the last iterate: the one exception to "nothing written");
 *         TVG_ELAPACK; TVG_ENOMEM.
 * @note Cost: one pass over the points for LS, Taubin and HyperLS (moments of the data), plus one
 *       pass per FNS iteration. Thread-safe. Since 0.1.
 */
TVG_API int tvg_homography_estimate(const double *p1, const double *p2, size_t n, int method,
                                    const tvg_homography_options *opt, double H[9],
                                    tvg_homography_result *res);

/**
 * KCR lower bound (paper sec. 8) on the accuracy of any unbiased estimator of H.
 *
 * @param[in]  p1, p2  the TRUE (noise-free) points, n each, interleaved, pixels.
 * @param[in]  n       >= 4.
 * @param[in]  H       the TRUE homography, pixels, any nonzero scale.
 * @param[in]  f0      scale constant, pixels, > 0.
 * @param[out] rms     the bound on sqrt(E ||dh||^2) per unit pixel noise sigma (multiply by sigma),
 *                     for the paper's error measure dh = (I - hb hb^T) h on unit f0-normalised
 *                     9-vectors (see tvg_homography_error).
 * @param[out] cov     81 doubles (row-major 9x9), or NULL: the bound covariance per unit sigma^2,
 *                     (1/N) (Mbar)^-_8, in unit f0-normalised coordinates of h.
 * @return TVG_OK, TVG_EINVAL (NULL, n < 4, NaN/Inf, f0 <= 0, H zero), TVG_EDEGENERATE, TVG_ELAPACK,
 *         TVG_ENOMEM. Thread-safe. Since 0.1.
 */
TVG_API int tvg_homography_kcr(const double *p1, const double *p2, size_t n, const double H[9],
                               double f0, double *TVG_RESTRICT rms, double *TVG_RESTRICT cov);

/**
 * The paper's error measure (eq. 45) between an estimate and the truth.
 *
 * Both are converted to f0-normalised unit 9-vectors h, hb (hn = D^-1 H D, D = diag(f0, f0, 1)),
 * the sign of h aligned with hb, and *err = ||(I - hb hb^T) h||. The RMS of err over trials is the
 * paper's E (eq. 46).
 *
 * @param[in]  H, H_true  9 doubles each, pixels, any nonzero scale.
 * @param[in]  f0         > 0.
 * @param[out] err        the error, >= 0.
 * @return TVG_OK or TVG_EINVAL (NULL, NaN/Inf, zero matrix, f0 <= 0). Thread-safe. Since 0.1.
 */
TVG_API int tvg_homography_error(const double H[9], const double H_true[9], double f0, double *err);

/* ---- robust homography (real correspondences contain outliers) ------------------------------- */
/** Options of tvg_homography_robust. Fill with tvg_robust_options_init(). */
typedef struct tvg_robust_options {
    uint32_t struct_size;  /* sizeof(tvg_robust_options), set by the init function */
    int32_t max_trials;    /* minimal samples drawn at most, >= 1; default 2000
                              (tvg_fundamental_robust then draws 10 samples of its best model's
                              inliers: the inner RANSAC) */
    double threshold;      /* inlier if its Sampson distance from H (the joint first-order
                              distance, both images) is below this, pixels, > 0; default 3 */
    double confidence;     /* stop once this probability of an all-inlier sample is reached,
                              in (0, 1); default 0.999 */
    uint64_t seed;         /* random generator seed: the same seed and data give the same result */
    int32_t refine_method; /* TVG_HOMOGRAPHY_* fitted to the final inliers, default FNS */
    int32_t reserved;      /* must be 0 */
    /* ---- since 0.2 (a struct of 0.1's size, struct_size == offsetof(..., quality), is read as
       if this were NULL) ---- */
    /* Match qualities, n values in the caller's order, higher = more likely an inlier (for SIFT
       matches, e.g. minus the ratio of the best to the second-best descriptor distance; only
       their order matters), or NULL (default): uniform sampling. Given, the samples are drawn
       PROSAC's way (Chum and Matas, "Matching with PROSAC -- progressive sample consensus",
       CVPR 2005) from a growing set of the best-ranked matches (ties broken by index) that
       reaches all of them by the max_trials-th sample, and the search also stops once the best
       model's inlier ratio within a set of top-ranked matches, at a size where its support is
       not random, gives the confidence. Read during the call only, never kept; NaN/Inf values
       are TVG_EINVAL. The same for every function that takes these options. */
    const double *quality;
} tvg_robust_options;

/** Fill opt with the defaults and set opt->struct_size. Since 0.1. */
TVG_API void tvg_robust_options_init(tvg_robust_options *opt);

/** Optional details of a tvg_homography_robust call. */
typedef struct tvg_robust_result {
    uint32_t struct_size; /* sizeof(tvg_robust_result), set by the init function */
    int32_t trials;       /* minimal samples drawn */
    uint64_t n_inliers;
    double inlier_rms; /* RMS Sampson distance of the inliers, pixels */
} tvg_robust_result;

/** Fill res with zeros and set res->struct_size. Since 0.1. */
TVG_API void tvg_robust_result_init(tvg_robust_result *res);

/**
 * Robust homography: sample consensus over minimal 4-point samples (samples with three collinear
 * points in either image, or whose orientations disagree between the images, are rejected),
 * scored by MSAC on the Sampson distance at half the threshold, bad models rejected early by a
 * sequential probability ratio test, with the trial count adapted to the confidence; near-best
 * samples are locally refined. Then the correspondences within threshold of the best model are
 * refitted with refine_method and re-evaluated until that set is stable.
 *
 * The returned H is the refine_method fit of exactly the returned inliers (for FNS: the same
 * minimum as tvg_homography_estimate on them with the same f0, to its tolerance hopt->tol; with
 * hopt->f0 = 0 this call takes the automatic f0 of all n correspondences, and FNS's minimum moves
 * slightly with f0: by up to about 1e-8 in the error of tvg_homography_error), and the returned
 * inliers are the correspondences within threshold of H (should the set still change after 8
 * refits: of the previous refit). res->inlier_rms is their RMS Sampson distance from H.
 *
 * @param[in]  p1,p2  n points each, interleaved, pixels; n >= 4.
 * @param[in]  opt    robust options, or NULL for the defaults.
 * @param[in]  hopt   options of the refit (f0, FNS iterations), or NULL for the defaults.
 * @param[out] H      9 doubles as in tvg_homography_estimate.
 * @param[out] inlier_mask  n bytes (1 = inlier), or NULL.
 * @param[out] res    details, or NULL.
 * @return TVG_OK; TVG_EINVAL (NULL, n < 4, NaN/Inf points or qualities, bad options); TVG_ESIZE;
 *         TVG_EDEGENERATE when
 *         no model is supported by at least 8 correspondences (no inliers, all-degenerate data);
 *         TVG_ENOMEM. Deterministic for a given seed (the seed also sets the order in which the
 *         points are scored); no global state. Thread-safe. Since 0.1.
 */
TVG_API int tvg_homography_robust(const double *p1, const double *p2, size_t n,
                                  const tvg_robust_options *opt, const tvg_homography_options *hopt,
                                  double H[9], unsigned char *inlier_mask, tvg_robust_result *res);

/* ---- correction to the epipolar constraint and triangulation --------------------------------- */
enum tvg_correct_method {
    TVG_CORRECT_OPTIMAL = 0,      /* optimal correction iterated to the exact minimum (sec. 5-6) */
    TVG_CORRECT_FIRST_ORDER = 1,  /* one pass: Kanatani's first approximation */
    TVG_CORRECT_HARTLEY_STURM = 2 /* sextic method (appendix), roots by companion-matrix
                                     eigenvalues */
};

/** Options of tvg_correct_matches and tvg_triangulate_optimal. Fill with
    tvg_correct_options_init(). */
typedef struct tvg_correct_options {
    uint32_t struct_size; /* sizeof(tvg_correct_options), set by the init function */
    int32_t max_iter;     /* OPTIMAL iteration limit per point, >= 1; default 100 */
    double f0;            /* scale constant in pixels, finite and >= 0; default 0: chosen from
                             the data (the rule above; 0.1's default was 600) */
    double tol;           /* OPTIMAL stops a point when its step, and the step extrapolated at
                             the observed linear rate of convergence, are below tol pixels (then
                             it is within about tol of the minimum), or when the step is rounding
                             of its coordinates (tol = 0: iterate to rounding); >= 0; default
                             1e-11 (a test on E alone stalls at rounding) */
} tvg_correct_options;

/** Fill opt with the defaults and set opt->struct_size. Since 0.1. */
TVG_API void tvg_correct_options_init(tvg_correct_options *opt);

/** Optional summary of a tvg_correct_matches call. */
typedef struct tvg_correct_result {
    uint32_t struct_size;   /* sizeof(tvg_correct_result), set by the init function */
    int32_t max_iterations; /* the largest iteration count over the points (OPTIMAL; 1 for
                               FIRST_ORDER, 0 for HARTLEY_STURM) */
    uint64_t n_failed;      /* points whose status is not TVG_OK */
    uint64_t n_exact;       /* OPTIMAL: points whose iteration was slow (still moving after 30
                               passes: grossly mismatched pairs in flat minima) and that were
                               finished exactly by the sextic method */
} tvg_correct_result;

/** Fill res with zeros and set res->struct_size. Since 0.1. */
TVG_API void tvg_correct_result_init(tvg_correct_result *res);

/**
 * Move each pair (p1[i], p2[i]) the least distance (the sum of squared pixel displacements in both
 * images, the reprojection error) onto the epipolar constraint of F.
 *
 * @param[in]  F      9 doubles, row-major, (x2, y2, 1) F (x1, y1, 1)^T = 0, rank 2, any scale.
 * @param[in]  p1,p2  n points each, interleaved x, y, pixels; finite.
 * @param[in]  n      number of pairs; 0 is valid (TVG_OK, nothing to do, res zeroed).
 * @param[in]  method a tvg_correct_method.
 * @param[in]  opt    options, or NULL for the defaults.
 * @param[out] q1,q2  2n doubles each: the corrected points, pixels. They may be the same arrays as
 *                    p1/p2 (in place); any other overlap with the inputs is TVG_EINVAL.
 * @param[out] sq_err n doubles or NULL: |p1-q1|^2 + |p2-q2|^2 per point, pixels^2.
 * @param[out] point_status n ints or NULL: each point's status.
 * @param[out] res    summary, or NULL.
 * @return TVG_OK when every point was corrected. A point that cannot be corrected keeps q = p
 *         (sq_err 0) and its status says why: TVG_EDEGENERATE (HARTLEY_STURM: a point at its
 *         epipole, where the method's rotation is undefined; OPTIMAL has no such singularity),
 *         TVG_ENOCONVERGE (the sextic's root finder, a companion-matrix QR iteration, reached its
 *         limit: never on the tests' data; a test forces it); the call then returns the first such
 *         status, having still processed every point. Before any point is processed: TVG_EINVAL
 *         for NULL F/p1/p2/q1/q2, NaN/Inf in F or the points, an F that is zero, of rank 1 or of
 *         rank 3 (its smallest singular value above 1e-10 of its largest, taken on the
 *         f0-normalised F diag(f0, f0, 1) F diag(f0, f0, 1): enforce rank 2 first), an unknown
 *         method, bad options or overlapping buffers; TVG_ESIZE; TVG_ELAPACK; then nothing is
 *         written.
 * @note Precision (OPTIMAL, FIRST_ORDER), wherever the epipoles are (near, 1e8 px away or at
 *       infinity): OPTIMAL's pairs are on the constraint to rounding, a normalised residual
 *       |x2^T Fn x1| / (|Fn| |x1| |x2|) of a few 1e-16, with x = (qx / f0, qy / f0, 1),
 *       Fn = diag(f0, f0, 1) F diag(f0, f0, 1), Euclidean and Frobenius norms; FIRST_ORDER is its
 *       exact one-pass formula to about 1e-13 px (tests/check_precision.c measures both against
 *       a long-double evaluation). Each point's result depends on its own data only (not on
 *       the other points of the call) and is bit-identical whether the SSE2 or the AVX2 code
 *       runs (chosen at run time on x86; no FMA).
 * @note Thread-safe. Since 0.1.
 */
TVG_API int tvg_correct_matches(const double F[9], const double *p1, const double *p2, size_t n,
                                int method, const tvg_correct_options *opt, double *q1, double *q2,
                                double *sq_err, int *point_status, tvg_correct_result *res);

/**
 * Linear (DLT) triangulation: for each pair, the homogeneous X minimising the algebraic error of
 * x1 ~ P1 X, x2 ~ P2 X (rows normalised; smallest singular vector). Exact when the rays meet, e.g.
 * on points corrected by tvg_correct_matches.
 *
 * @param[in]  P1,P2  12 doubles each, row-major 3x4, x ~ P X, rank 3.
 * @param[in]  p1,p2  n points each, interleaved, pixels.
 * @param[out] X      4n doubles: unit-norm homogeneous points, X[4i+3] >= 0 (0 = at infinity).
 * @return TVG_OK; TVG_EINVAL (NULL, NaN/Inf); TVG_EDEGENERATE (a camera of rank < 3).
 *         n = 0 is TVG_OK. Thread-safe. Since 0.1.
 */
TVG_API int tvg_triangulate_dlt(const double P1[12], const double P2[12], const double *p1,
                                const double *p2, size_t n, double *TVG_RESTRICT X);

/**
 * Optimal triangulation: F from P1, P2 (tvg_fundamental_from_cameras), then tvg_correct_matches
 * with method, then DLT on the corrected points (which is then exact).
 *
 * @param[out] X      4n doubles as in tvg_triangulate_dlt. A point whose correction failed is
 *                    triangulated from its uncorrected pair; its point_status says why.
 * @param[out] sq_err, point_status  as in tvg_correct_matches (may be NULL).
 * @return as tvg_correct_matches, plus the call-level TVG_EDEGENERATE for cameras of rank < 3 or
 *         with the same centre, and TVG_ENOMEM. On a call-level failure neither X nor sq_err nor
 *         point_status is written (a point_status filled with -1 beforehand tells the two
 *         meanings of TVG_EDEGENERATE apart). Thread-safe. Since 0.1.
 */
TVG_API int tvg_triangulate_optimal(const double P1[12], const double P2[12], const double *p1,
                                    const double *p2, size_t n, int method,
                                    const tvg_correct_options *opt, double *TVG_RESTRICT X,
                                    double *TVG_RESTRICT sq_err, int *TVG_RESTRICT point_status);

/**
 * The fundamental matrix of two cameras, F = [e2]x P2 P1^+ with e2 = P2 C1 (C1 the centre of P1),
 * so that (x2, y2, 1) F (x1, y1, 1)^T = 0; unit Frobenius norm, sign such that the entry of
 * largest magnitude is positive.
 *
 * @return TVG_OK; TVG_EINVAL (NULL, NaN/Inf); TVG_EDEGENERATE (a camera of rank < 3, or both
 *         centres equal so that F vanishes). Thread-safe. Since 0.1.
 */
TVG_API int tvg_fundamental_from_cameras(const double P1[12], const double P2[12], double F[9]);

/* ---- fundamental matrix ----------------------------------------------------------------------- */
/* F from n >= 8 correspondences, (x2, y2, 1) F (x1, y1, 1)^T = 0. The estimators work on the
   unit f0-normalised theta = vec(D F D) / |.| (row-major, D = diag(f0, f0, 1)), for which each
   correspondence gives one constraint (xi, theta) = 0, xi = u2 (x) u1, u = (x / f0, y / f0, 1).
   Every returned F has rank 2 exactly (its smallest singular value at most 1e-12 of its largest),
   unit Frobenius norm, and the sign that makes its entry of largest magnitude positive. */
enum tvg_fundamental_method {
    TVG_FUNDAMENTAL_8POINT = 0,  /* Hartley-normalised 8-point (centroid, mean distance sqrt(2)),
                                    rank 2 by zeroing the smallest singular value: the usual
                                    baseline, the algorithm of OpenCV's FM_8POINT */
    TVG_FUNDAMENTAL_LS = 1,      /* algebraic least squares, then the optimal rank-2 correction */
    TVG_FUNDAMENTAL_TAUBIN = 2,  /* Taubin, then the optimal rank-2 correction */
    TVG_FUNDAMENTAL_HYPERLS = 3, /* HyperLS for one constraint, then the optimal rank-2
                                    correction: no iterations */
    TVG_FUNDAMENTAL_ML = 4       /* maximum likelihood: the minimum of the Sampson cost J over all
                                    rank-2 F (Newton / Levenberg-Marquardt on the orthonormal
                                    representation; for near-planar pairs, where J has many
                                    minima, from the valleys of a global search over the
                                    epipole: see tvg_fundamental_estimate) */
};

/** Options of tvg_fundamental_estimate. Fill with tvg_fundamental_options_init(). */
typedef struct tvg_fundamental_options {
    uint32_t struct_size; /* sizeof(tvg_fundamental_options), set by the init function */
    int32_t max_iter;     /* ML iteration limit per start, >= 1; default 100 */
    double f0;            /* scale constant in pixels, finite and >= 0; 0 (the default) = chosen
                             from the data: currently twice the larger of the two images' RMS
                             coordinate, so that x / f0 is of order 1/2 */
    double tol;           /* ML stops when the decrease of J that a Newton step still promises
                             is below tol J (near the minimum: the remaining gap), >= 0; default
                             1e-10 */
} tvg_fundamental_options;

/** Fill opt with the defaults and set opt->struct_size. Thread-safe. Since 0.2. */
TVG_API void tvg_fundamental_options_init(tvg_fundamental_options *opt);

/** Optional details of a tvg_fundamental_estimate call. */
typedef struct tvg_fundamental_result {
    uint32_t struct_size; /* sizeof(tvg_fundamental_result), set by the init function */
    int32_t iterations;   /* ML: iterations summed over the starts; 0 for the non-iterative
                             methods */
    double residual_rms;  /* RMS Sampson distance of the correspondences from F, pixels */
    double cost;          /* J = the sum of the squared Sampson distances, pixels^2 (the Sampson
                             distance of a pair: |x2^T F x1| / sqrt((F x1)_1^2 + (F x1)_2^2 +
                             (F^T x2)_1^2 + (F^T x2)_2^2), the first-order distance of both points
                             to the nearest pair that satisfies F exactly) */
} tvg_fundamental_result;

/** Fill res with zeros and set res->struct_size. Thread-safe. Since 0.2. */
TVG_API void tvg_fundamental_result_init(tvg_fundamental_result *res);

/**
 * Estimate the fundamental matrix of n correspondences p1[i] <-> p2[i].
 *
 * @param[in]  p1, p2  n points each, interleaved x, y, pixels; finite.
 * @param[in]  n       number of correspondences, >= 8.
 * @param[in]  method  a tvg_fundamental_method.
 * @param[in]  opt     options, or NULL for the defaults.
 * @param[out] F       9 doubles, row-major, (x2, y2, 1) F (x1, y1, 1)^T = 0: rank 2, unit
 *                     Frobenius norm, entry of largest magnitude positive.
 * @param[out] res     details, or NULL.
 * @return TVG_OK; TVG_EINVAL (NULL p1/p2/F, n < 8, NaN/Inf, an unknown method, a bad option);
 *         TVG_ESIZE; TVG_EDEGENERATE when the points do not determine F: fewer than 8 distinct
 *         points, all points on one plane (related by one homography), or any other critical
 *         configuration, judged by the second smallest eigenvalue of the 8-point's moment matrix
 *         (Hartley-normalised) against 1e-12 of its largest, the same test for every method;
 *         TVG_ENOCONVERGE (ML only: the start that gave the lowest J reached max_iter; F and res
 *         hold its last iterate); TVG_ELAPACK; TVG_ENOMEM. Nothing is written on any other status.
 * @note 8POINT equals OpenCV's findFundamentalMat(FM_8POINT) on float32-representable input
 *       (OpenCV rounds the points to float32; this does not). The optimal rank-2 correction
 *       (Kanatani's a-posteriori correction) moves the unconstrained estimate along the
 *       covariance of its first-order error until det F = 0. ML minimises
 *       J = sum (xi, theta)^2 / (theta, V0[xi] theta) over F = U diag(cos phi, sin phi, 0) V^T
 *       (Bartoli and Sturm, "Nonlinear estimation of the fundamental matrix with minimal
 *       parameters", PAMI 2004) with the exact Hessian, from HyperLS + the correction. J has
 *       many minima when the pairs are nearly explained by one homography (the third
 *       smallest eigenvalue of the 8-point matrix below 25x the smallest): then ML searches
 *       the epipole globally and returns the lowest minimum found. For each epipole e of image
 *       2 the F with F^T e = 0 are a linear six-parameter family; the minimum of J over it,
 *       J*(e) (least-algebraic-error F, then one FNS step), is evaluated on a 256-point spiral of
 *       the half sphere around the points' centroid and at every pair's point in either image
 *       (of the 128 pairs farthest from the HyperLS F when n > 128; J* dips there by that
 *       pair's share of J: its epipolar line passes through the epipole,
 *       and the lowest minimum of J had its epipoles within 25 px of one pair's points in 12 of
 *       14 cases examined, where random points are 35 px from the nearest).
 *       Levenberg-Marquardt runs from the 6 lowest grid valleys (0.05 rad apart), the 6 lowest
 *       dips, HyperLS + SVD truncation and the 8-point estimate as well. Measured in the
 *       shallow scene of SPEC section 8 (n = 100): at sigma 1 and 2 px ML was at the lowest
 *       minimum of an independent global search (the tests: image 1's epipole, Nelder-Mead) in
 *       80 of 80 fixed seeds, and at that of a dense search in 240 of 240 others (the former
 *       algebraic grid of epipoles: above it in 37 of 240, by up to 16 %); at n = 300 and
 *       1000 (sigma 2 px) in 54 of 54 (the former starts: 12 above, up to 4.5 %). It costs
 *       2.8-4.2x the former starts there (n = 100: 2.5 ms instead of 0.8-0.9; n = 1000: 19
 *       instead of 4.5) and in a forward scene at sigma >= 2 px, which the near-planarity test
 *       also flags (2.0 ms instead of 0.5); pairs not near-planar take no time for it. The
 *       results are bit-identical whether the SSE2 or the AVX2 code runs (chosen at run time on
 *       x86; no FMA). Thread-safe. Since 0.2.
 */
TVG_API int tvg_fundamental_estimate(const double *p1, const double *p2, size_t n, int method,
                                     const tvg_fundamental_options *opt, double *TVG_RESTRICT F,
                                     tvg_fundamental_result *TVG_RESTRICT res);

/**
 * KCR lower bound of F with the rank constraint, for the TRUE points and the TRUE F.
 *
 * V = (Q Mbar Q)^-_7 / f0^2 with Mbar = sum xi xi^T / (theta, V0[xi] theta) over the true data,
 * Q = I - theta theta^T - g g^T (g: the cofactor vector of theta, the gradient of det, made
 * orthogonal to theta and unit), and ^-_7 the pseudo-inverse of rank 7. Any unbiased estimator of
 * the unit f0-normalised theta = vec(D F D) / |.| has covariance >= sigma^2 V for iid pixel noise
 * of standard deviation sigma on every coordinate of both images.
 *
 * @param[in]  p1, p2  the TRUE points, n each, interleaved, pixels.
 * @param[in]  n       >= 8.
 * @param[in]  F       the TRUE F, pixels, any nonzero scale, rank 2.
 * @param[in]  f0      scale constant, pixels, finite and > 0 (the error measure depends on it).
 * @param[out] rms     sqrt(tr V): the bound on the RMS of tvg_fundamental_error per unit sigma.
 * @param[out] cov     81 doubles (row-major 9x9) or NULL: V, per unit sigma^2.
 * @return TVG_OK; TVG_EINVAL (NULL p1/p2/F/rms, n < 8, NaN/Inf, f0 <= 0, F zero);
 *         TVG_EDEGENERATE (the points do not determine F: Q Mbar Q of rank < 7); TVG_ELAPACK.
 *         Thread-safe. Since 0.2.
 */
TVG_API int tvg_fundamental_kcr(const double *p1, const double *p2, size_t n, const double F[9],
                                double f0, double *TVG_RESTRICT rms, double *TVG_RESTRICT cov);

/**
 * Error measure of an estimate F against the truth: err = ||(I - tb tb^T) t|| for the unit
 * f0-normalised t = vec(D F D) / |.| and tb of F_true (the sign of t does not matter).
 *
 * @param[in]  F, F_true  9 doubles each, pixels, any nonzero scale.
 * @param[in]  f0         > 0.
 * @param[out] err        the error, >= 0.
 * @return TVG_OK or TVG_EINVAL (NULL, NaN/Inf, zero matrix, f0 <= 0). Thread-safe. Since 0.2.
 */
TVG_API int tvg_fundamental_error(const double F[9], const double F_true[9], double f0,
                                  double *err);

/* ---- robust fundamental matrix --------------------------------------------------------------- */
/**
 * Robust fundamental matrix: sample consensus over minimal 7-point samples (the cubic
 * det(F1 + a F2) = 0 of the sample's two-dimensional null space: one to three F per sample),
 * scored by MSAC on the Sampson distance with twice the trial count the confidence needs,
 * every near-best model locally refined by the 8-point algorithm on its inliers (also those whose
 * inliers are mostly the best model's: at a high inlier ratio a slightly tilted basin shares most
 * inliers with the right one; each fit on at most 512 of them and, above 1024 matches, samples
 * and refinement rounds scored on 1024 of the matches, only a refinement's last fit on all); at
 * the end of the search 10 more samples of 14 of the best model's inliers (within t), each
 * fitted and refined alike (the inner RANSAC of Chum, Matas and Kittler, "Locally optimized
 * RANSAC", DAGM 2003: refits alone can stop in a wrong basin that shares a plane and most
 * off-plane matches with the true one); then the inliers are refitted
 * by maximum likelihood (the cost of TVG_FUNDAMENTAL_ML, minimised from the consensus's model and
 * then from each previous fit, not from that method's own starts) and re-evaluated until the
 * inlier set is stable.
 *
 * Dominant planes (after Chum, Werner and Matas, "Two-view geometry estimation unaffected by a
 * dominant plane", CVPR 2005). When most matches lie on one plane, every F compatible with that
 * plane's homography H explains them, and a wrong epipole can collect as much support as the true
 * one. So the consensus of the best model is analysed before the refit, with t = opt->threshold:
 *  - the plane: the homography compatible with F through three consensus matches that carries the
 *    most consensus matches (transfer distance |x2 - H x1| below 2 t) or, when that is not 30 %
 *    of them, the homography through four (an F fitted to a small plane patch explains it
 *    without being compatible with its homography); refitted by the normalised DLT on all
 *    matches within 2 t of it while that keeps them. The consensus is plane-dominated when at
 *    least 20 % of it lies on that plane; otherwise it is kept as it is.
 *  - the parallax: the matches at least 16 t off the plane (a smaller parallax fits a wide fan
 *    of epipoles within t) each put the epipole e2 on the line through x2 and H x1. 1000 2-point
 *    samples of e2; every sample with more support than those before (Sampson distance of
 *    [e2]x H below t) is refined, e2 by least squares and then the full F by 8-point fits on
 *    all matches within t of it while its off-plane support grows (Chum, Matas and Kittler,
 *    "Locally optimized RANSAC", DAGM 2003: [e2]x H carries the error of H, which grows away
 *    from the plane's matches), and so is the consensus's F; the best-supported F has support
 *    S. Then the same search for a rival, supported mostly by other matches (at least half of
 *    its support not in S), gives the rival's support R; the consensus's F, when at least half
 *    of its off-plane support C is not in S, is a rival too (R = max(R, C)).
 *  - supports are counted in distinct points: matches whose points coincide (within 0.1 t in x
 *    and y) in image 1, or in image 2, are one piece of evidence, and a support is the smaller of
 *    its numbers of distinct points in image 1 and in image 2 (a keypoint matched by a row of
 *    keypoints of the other image otherwise supports every epipole on that row's line).
 *  - TVG_EDEGENERATE when S < 10 (nothing off the plane supports any F: a planar scene, a pure
 *    rotation), or when the rival is comparable: R >= S / 2, or S - R < 3 sqrt(S + R) (the two
 *    counts not apart by three standard deviations of their difference). Otherwise a consensus
 *    that is a rival is replaced by the best; one that is the same answer stands unless the
 *    best is clearly better supported by McNemar's test on the off-plane matches only one of
 *    the two supports (b of them the best's, c the consensus's: b - c >= 3 sqrt(b + c)) or has
 *    the lower MSAC cost sum min(d^2, t^2) over all matches. A replaced consensus becomes the
 *    matches within t of the best F. The refit follows, from the matches within t of that
 *    model.
 *
 * @param[in]  p1,p2  n points each, interleaved, pixels; n >= 8.
 * @param[in]  opt    robust options, or NULL for the defaults. threshold: pixels of Sampson
 *                    distance from F (the first-order joint distance, both images); the default
 *                    of tvg_robust_options_init (3 px) is meant for homographies, about 1 px
 *                    suits SIFT matches. refine_method is not used (the refit is ML) but must
 *                    still be a valid TVG_HOMOGRAPHY_* value, as the init function sets it.
 * @param[in]  fopt   options of the refit (f0, ML iterations), or NULL for the defaults; f0 = 0
 *                    chooses f0 from the data.
 * @param[out] F      9 doubles as in tvg_fundamental_estimate: rank 2, unit norm, the entry of
 *                    largest magnitude positive.
 * @param[out] inlier_mask  n bytes (1 = inlier: Sampson distance from F below threshold), or NULL.
 * @param[out] res    details, or NULL.
 * @return TVG_OK; TVG_EINVAL (NULL p1/p2/F, n < 8, NaN/Inf, bad options); TVG_ESIZE;
 *         TVG_EDEGENERATE when no model is supported by at least 14 correspondences, or by the
 *         dominant-plane rule above; TVG_ELAPACK; TVG_ENOMEM. Nothing is written unless TVG_OK.
 *         Deterministic for a given seed, and bit-identical whether the SSE2 or the AVX2 code
 *         runs (chosen at run time on x86; no FMA); no global state. Thread-safe. Since 0.2.
 */
TVG_API int tvg_fundamental_robust(const double *p1, const double *p2, size_t n,
                                   const tvg_robust_options *opt,
                                   const tvg_fundamental_options *fopt, double F[9],
                                   unsigned char *inlier_mask, tvg_robust_result *res);

/* ---- relative pose of calibrated cameras ----------------------------------------------------- */
/**
 * The relative pose of two calibrated cameras from their F: the essential matrix, and the
 * rotation R and translation direction t of camera 2, P1 = K1 [I | 0], P2 = K2 [R | t], so that
 * tvg_triangulate_optimal(P1, P2, ...) can follow.
 *
 * K2^T F K1 is projected onto the essential matrices (the nearest in the Frobenius norm up to
 * scale: singular values (1, 1, 0)); of its four decompositions (R = U W V^T or U W^T V^T,
 * t = +-u3; Hartley and Zisserman, Multiple View Geometry, 2nd ed., sec. 9.6) the one is
 * returned that puts the most pairs in front of both cameras, the pairs first moved optimally
 * (TVG_CORRECT_OPTIMAL, default options) onto the essential matrix's F = K2^-T E K1^-1, so that
 * their rays meet and each depth is exact. Pairs whose rays are parallel (at infinity, or on the
 * baseline) count for no candidate.
 *
 * @param[in]  F      9 doubles, (x2, y2, 1) F (x1, y1, 1)^T = 0, pixels, any scale, rank 2 (an F
 *                    of rank 3 is projected with E).
 * @param[in]  K1,K2  9 doubles each, row-major camera matrices (pixels), invertible.
 * @param[in]  p1,p2  n points each, interleaved, pixels: the matches that vote for a candidate.
 * @param[in]  n      >= 1.
 * @param[out] E      9 doubles: E = [t]x R / sqrt(2), unit Frobenius norm, x2n^T E x1n = 0 for
 *                    xn = K^-1 (x, y, 1).
 * @param[out] R      9 doubles, row-major rotation (det +1).
 * @param[out] t      3 doubles, unit norm: the translation direction (the scale is not
 *                    determined by two views); camera 2's centre is -R^T t.
 * @param[out] n_front  the pairs in front of both cameras for (R, t), or NULL.
 * @return TVG_OK; TVG_EINVAL (NULL F/K1/K2/p1/p2/E/R/t, n = 0, NaN/Inf, a singular K, a zero F);
 *         TVG_EDEGENERATE (K2^T F K1 of rank below 2, or no pair in front for any candidate);
 *         TVG_ELAPACK; TVG_ENOMEM. Nothing is written unless TVG_OK. Thread-safe. Since 0.2.
 */
TVG_API int tvg_relative_pose(const double F[9], const double K1[9], const double K2[9],
                              const double *p1, const double *p2, size_t n, double E[9],
                              double R[9], double t[3], size_t *n_front);

#ifdef __cplusplus
}
#endif

#endif /* TVG_H */
