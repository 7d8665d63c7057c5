/* SPDX-License-Identifier: MIT */
/* Dominant planes in the robust fundamental matrix (src/degensac.c), after Chum, Werner and
   Matas, "Two-view geometry estimation unaffected by a dominant plane" (CVPR 2005). When most of
   a consensus lies on one plane, any F compatible with that plane's homography H explains most
   of it, and the score cannot tell a wrong epipole from the right one. The epipole is then
   searched in the plane-and-parallax family F = [e2]x H, supported by the matches off the plane
   only, the promising epipoles refined as full F, and the data are judged ambiguous when nothing
   off the plane supports an epipole, or when a second epipole, supported by other off-plane
   matches, has comparable support. All points and
   thresholds are f0-normalised. */
#ifndef TVG_DEGENSAC_H
#define TVG_DEGENSAC_H

#include <stddef.h>
#include <stdint.h>

/* The rule (documented in tvg.h; the tests check it). Plane membership is judged by the transfer
   distance |x2 - H x1| in image 2, against t, the caller's threshold. */
/* On the plane: transfer distance below 2 t. */
#define TVG__PLANE_FACTOR 2.0
/* Off the plane: transfer distance of at least 16 t (a smaller parallax fits a wide fan of
   epipoles within t). */
#define TVG__PARALLAX_FACTOR 16.0
/* When the planes compatible with the consensus's F hold less than this fraction of it, planes
   through four matches are sought too (src/degensac.c, find_plane). */
#define TVG__PLANE_FOUR_POINT 0.3
/* A consensus is plane-dominated, and analysed, when at least this fraction of it is on one
   plane. 0.3 before: on the demo's stereo 05 (206 matches, 60 of them the true F's inliers) a
   consensus with 15 of its 51 matches on the chessboard (29 %) was a wrong F (243 px of line
   error) returned as not plane-dominated (seed 184, with the inner RANSAC of src/model_f.c);
   analysed, it is refused as ambiguous. The analysis can also refuse or replace a right
   consensus, but in the measured runs a lower bound cost time and changed no count: seeds 0-199
   of the demo's 14 pairs with a true F gave the same counts, pair by pair, with 0.25, 0.2, 0.1
   and 0 (every consensus with a plane of four matches analysed). 0.2 keeps a margin below the
   29 % of that wrong consensus without analysing consensus sets that no plane dominates. */
#define TVG__PLANE_DOMINANT 0.2
/* The fewest off-plane matches that an epipole needs. */
#define TVG__OFF_MIN 10
/* Two image points closer than this times t (in x and in y) are one point: matches that share a
   point in either image are one piece of evidence, and supports are counted in distinct points
   (the fewer of the distinct points in image 1 and in image 2). A keypoint of one image matched
   by a row of keypoints of the other (an edge, repeated texture) otherwise supports every
   epipolar line through that row: on a stereo-calibration pair of the demo such rows gave a
   wrong epipole twice the off-plane support of the true one. */
#define TVG__SAME_POINT 0.1
/* Ambiguous when a rival has at least this fraction of the support of the best epipole ... */
#define TVG__RIVAL_RATIO 0.5
/* ... or when the two supports S > R are not apart by this many standard deviations of their
   difference as counts, S - R < z sqrt(S + R) (the difference of two Poisson counts): on the
   demo's stereo pairs, a rival made of mismatches that happen to agree (a keypoint matched by a
   row of keypoints) had R = 15-30 % of S in right answers and the wrong epipoles won by S = 21-23
   against R = 10-14. With the search of the full F (seeds 0-9): right answers z = 2.96-14.9 (the
   2.96 refused, stereo 08), the wrong epipoles of stereo 02-05 z = 0-2.88. McNemar's test on
   the matches only one of the two supports (b - c >= z sqrt(b + c), below) is the sharper test,
   but both supports are the best of a search, and it accepted stereo 03's wrong epipole on 6 of
   200 seeds; this one on none. The paired test decides only whether the parallax's F replaces a
   consensus that is the same answer (most of its off-plane support shared). */
#define TVG__RIVAL_Z 3.0

enum tvg__degensac_verdict {
    TVG__DG_PENDING = -1,    /* not analysed yet (set by tvg__degensac_init) */
    TVG__DG_FREE = 0,        /* the consensus is not plane-dominated */
    TVG__DG_AGREE = 1,       /* plane-dominated; the consensus's F is the parallax's answer, and
                                not clearly worse supported */
    TVG__DG_REPLACED = 2,    /* plane-dominated; the parallax's F is clearly better supported,
                                and replaces it */
    TVG__DG_NO_PARALLAX = 3, /* plane-dominated, and no epipole has TVG__OFF_MIN off-plane
                                matches */
    TVG__DG_AMBIGUOUS = 4    /* plane-dominated, and a rival epipole has comparable support */
};

/* Which off-plane matches share a point in one image (within TVG__SAME_POINT t), for counting
   support in distinct points. */
typedef struct tvg__dg_points {
    size_t *group;         /* per off-plane match: the first off-plane match at its point */
    unsigned char *single; /* per off-plane match: 1 when no other shares its point */
    size_t *multi;         /* scratch of the counts: the groups seen */
    unsigned char *seen;   /* per group: scratch of the counts, left clear */
} tvg__dg_points;

/* Scratch and findings of one analysis; tvg__degensac_init allocates the scratch for n points. */
typedef struct tvg__degensac {
    size_t n;
    unsigned char *plane, *support, *rival; /* n flags each */
    size_t *off;                            /* indices of the off-plane matches */
    double *lines;                          /* 3 per off-plane match: x2 x (H x1), unit normal */
    double *d2;                             /* n: squared distances of all the matches */
    /* 4 (n + 4): the coordinates x1, y1, x2, y2 of the off-plane matches as four contiguous
       rows of stride n + 4 (during the plane search: of the consensus matches it scores), so
       that the kernels load four points at a time instead of gathering them */
    double *soa;
    double *quad; /* 6 (n + 4): the off-plane matches' quadratic forms in the epipole (quad_fill) */
    float *quadf; /* 7 (n + 8): the same in single precision, and their error bounds */
    tvg__dg_points points1, points2; /* the off-plane matches' points in images 1 and 2 */
    unsigned char *in;               /* n flags: scratch of the counts */
    unsigned char *cand, *trial;     /* n flags each: scratch of the search */
    struct tvg__keyed *keys;         /* 2 n: scratch of the grouping */
    int verdict;                     /* a tvg__degensac_verdict */
    size_t n_consensus, n_plane, n_off, n_support, n_rival;
    size_t n_cons_support; /* the consensus's F's off-plane support, counted as the others */
    double H[9];           /* the plane, normalised */
    double F[9];           /* the parallax's F (from [e2]x H, refined), normalised, unit norm */
    double e2[3];          /* its epipole in image 2, unit */
} tvg__degensac;

/* A tvg status: TVG_OK or TVG_ENOMEM. tvg__degensac_free accepts a zeroed struct. */
int tvg__degensac_init(tvg__degensac *d, size_t n);
void tvg__degensac_free(tvg__degensac *d);

/* Analyses the consensus (flags cons) of the normalised F over the n normalised pairs x1, x2 with
   the caller's threshold t (normalised), drawing from the generator seeded by seed. Sets
   d->verdict and the counts, and d->F for TVG__DG_AGREE and TVG__DG_REPLACED. Returns TVG_OK (a
   plane that cannot be fitted is no plane). */
int tvg__degensac_analyse(tvg__degensac *d, const double *x1, const double *x2, size_t n,
                          const double F[9], const unsigned char *cons, double t, uint64_t seed);

/* Squared Sampson distance of x1 -> x2 from F (normalised), (x2^T F x1)^2 / ((F x1)_1^2 +
   (F x1)_2^2 + (F^T x2)_1^2 + (F^T x2)_2^2): the first-order joint distance of the pair to the
   nearest pair that satisfies F exactly. HUGE_VAL when F x1 and F^T x2 both vanish. */
double tvg__sampson_f(const double F[9], const double *x1, const double *x2);
/* d2[i] = tvg__sampson_f(F, x1 + 2 i, x2 + 2 i) for the n pairs, the same values, several at a
   time (src/sampson_f.h). */
void tvg__sampson_f_all(const double F[9], const double *x1, const double *x2, size_t n,
                        double *d2);

#endif /* TVG_DEGENSAC_H */
