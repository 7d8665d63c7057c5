# SPDX-License-Identifier: MIT
"""tvg: two-view geometry at the accuracy limit (ctypes bindings of the C library).

    import tvg
    H = tvg.homography(p1, p2, method="hyperls")          # (n, 2) arrays -> (3, 3)
    H, mask = tvg.homography_robust(p1, p2, threshold=3.0, seed=0)
    q1, q2, sq_err = tvg.correct_matches(F, p1, p2)        # the exact reprojection-error minimum
    X = tvg.triangulate(P1, P2, p1, p2, method="optimal")  # (n, 4) homogeneous
    F = tvg.fundamental(p1, p2, method="ml")               # rank 2, at the accuracy bound

Methods are names ("hyperls") or members of HomographyMethod and CorrectMethod; statuses are
Status members, the enums of tvg.h.
"""
from importlib import metadata

from .api import (CORRECT_METHODS, HOMOGRAPHY_METHODS, CorrectMethod, HomographyMethod, Status,
                  TvgError, correct_matches, fundamental_from_cameras, homography,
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
           "CORRECT_METHODS", "__version__", "FundamentalMethod", "FUNDAMENTAL_METHODS",
           "fundamental", "fundamental_kcr", "fundamental_error"]
__all__ += ["fundamental_robust", "relative_pose"]
