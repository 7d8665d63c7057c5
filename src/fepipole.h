/* SPDX-License-Identifier: MIT */
/* The global search of ML over the epipole (src/fepipole.c): starts of tvg__fundamental_ml in the
   valleys of the Sampson cost's epipole profile. */
#ifndef TVG_FEPIPOLE_H
#define TVG_FEPIPOLE_H

#include <stddef.h>

/* The profile is evaluated on a grid of TVG__EPIPOLE_GRID epipoles of the half sphere and at each
   pair's point in either image (image 1's by the transposed problem); the TVG__EPIPOLE_STARTS
   starts are the lowest valleys of the grid, apart, and the TVG__EPIPOLE_DIPS lowest of the
   points. */
#ifndef TVG__EPIPOLE_GRID
#  define TVG__EPIPOLE_GRID 256
#endif
#ifndef TVG__EPIPOLE_DIPS
#  define TVG__EPIPOLE_DIPS 6
#endif
#ifndef TVG__EPIPOLE_STARTS
#  define TVG__EPIPOLE_STARTS (6 + TVG__EPIPOLE_DIPS)
#endif

/* The TVG__EPIPOLE_STARTS starts (unit normalised theta, 9 doubles each) in the lowest
   valleys of J*(e) = min J over F^T e = 0, for the n pairs q normalised by f0, (x1, y1, x2, y2)
   = (p1, p2) / f0 each (those of tvg__fundamental_ml_pairs): M is their mean moment matrix
   (1/n) sum xi xi^T (9x9), t0 any unit theta near the estimates (the start of the inverse
   iterations). TVG_OK, TVG_ENOMEM. */
int tvg__epipole_starts(const double *q, size_t n, const double M[81], const double t0[9],
                        double *starts);

#endif /* TVG_FEPIPOLE_H */
