# SPDX-License-Identifier: MIT
"""Two-view geometry at the accuracy limit: ctypes bindings of the tvg C library.

Homographies by HyperLS, FNS and the other estimators of Niitsuma, Rangarajan and Kanatani, with
their KCR lower bound; correction of matches to the epipolar constraint and triangulation by
Kanatani, Sugaya and Niitsuma (the exact minimum of the reprojection error).

    import numpy as np, tvg
    H = tvg.homography(p1, p2)                             # (n, 2) points -> (3, 3), HyperLS
    H, mask = tvg.homography_robust(p1, p2, threshold=3.0, seed=0)
    q1, q2, sq_err = tvg.correct_matches(F, p1, p2)        # the exact reprojection-error minimum
    X = tvg.triangulate(P1, P2, p1, p2)                    # (n, 4) homogeneous 3-D points
    F = tvg.fundamental(p1, p2, method="ml")               # rank 2, at the accuracy bound

Conventions:
    Points are pixels, in any layout cv2 takes: (n, 2), (n, 1, 2) or (1, n, 2) arrays of any real
    dtype (float32 included), or sequences of (x, y) pairs. Outputs are float64: points (n, 2),
    H and F (3, 3), cameras P (3, 4) with x ~ P X, 3-D points (n, 4).
    H maps image 1 to image 2, (x2, y2, 1) ~ H (x1, y1, 1); F satisfies
    (x2, y2, 1) F (x1, y1, 1)^T = 0: OpenCV's conventions.
    f0, the scale constant, is chosen from the data when None (the default); set it (pixels, e.g.
    the image size) for results that must not depend on how points are split between calls.
    Methods are names ("hyperls", "optimal", ...) or members of HomographyMethod and
    CorrectMethod. Any status but TVG_OK raises TvgError, whose .status is a Status.
    Calls release the GIL (ctypes) and the library is reentrant: threads run them in parallel.

The shared library is the one built into this package at install; the environment variable
TVG_LIBRARY (a path) overrides it. tvg.__version__ is the package's version, tvg.version() the
library's.
"""
from importlib import metadata

from .api import (CORRECT_METHODS, HOMOGRAPHY_METHODS, PAPER_F0, CorrectMethod, HomographyMethod,
                  Status, TvgError, correct_matches, fundamental_from_cameras, homography,
                  homography_error, homography_kcr, homography_robust, triangulate, version)
from .api import fundamental_robust, relative_pose
from .api import FUNDAMENTAL_METHODS, FundamentalMethod, fundamental, fundamental_error, \
    fundamental_kcr


def _installed_version():
    """The version pip recorded at install, which setup.py read from include/tvg.h: the one
    source of the version, not repeated here."""
    try:
        return metadata.version("tvg")
    except metadata.PackageNotFoundError:  # imported from a source tree never built or installed
        return "0+unknown"


__version__ = _installed_version()

__all__ = ["TvgError", "Status", "HomographyMethod", "CorrectMethod", "homography",
           "homography_robust", "homography_kcr", "homography_error", "correct_matches",
           "fundamental_from_cameras", "triangulate", "version", "HOMOGRAPHY_METHODS",
           "CORRECT_METHODS", "PAPER_F0", "__version__", "FundamentalMethod",
           "FUNDAMENTAL_METHODS", "fundamental", "fundamental_kcr", "fundamental_error"]
__all__ += ["fundamental_robust", "relative_pose"]
