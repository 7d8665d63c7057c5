# SPDX-License-Identifier: MIT
"""The Python API of tvg: numpy arrays in and out, TvgError on any status but TVG_OK.

Point lists are what OpenCV takes: (n, 2), (n, 1, 2) or (1, n, 2) arrays of any real dtype, or
sequences of (x, y) pairs, in pixels; they are converted to C-contiguous float64 (n, 2) once, in
_points. Outputs are float64 numpy arrays: points (n, 2), matrices (3, 3), 3-D points (n, 4).
"""
from __future__ import annotations

import ctypes
from typing import Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _lib
from ._lib import CorrectMethod, FundamentalMethod, HomographyMethod, Status

# The module-level names of the statuses, kept for code written before Status.
OK, EINVAL, ESIZE = Status.OK, Status.EINVAL, Status.ESIZE
EDEGENERATE, ENOCONVERGE, ELAPACK, ENOMEM = (Status.EDEGENERATE, Status.ENOCONVERGE,
                                             Status.ELAPACK, Status.ENOMEM)

# The f0 of the papers (Niitsuma, Rangarajan and Kanatani; Kanatani, Sugaya and Niitsuma), the
# scale of the error measure and of the KCR bound when none is given: those C functions take f0
# explicitly and have no default of their own.
PAPER_F0 = 600.0

Array = NDArray[np.float64]
HomographyMethodLike = Union[str, HomographyMethod]
CorrectMethodLike = Union[str, CorrectMethod]


def _names(kind):
    """The string names of an enum's members: the lower-case suffixes of the C names."""
    return {m.name.lower(): m for m in kind}


HOMOGRAPHY_METHODS = _names(HomographyMethod)
CORRECT_METHODS = _names(CorrectMethod)
# "8point" is the lower-case suffix of TVG_FUNDAMENTAL_8POINT; "eightpoint" is accepted too.
FUNDAMENTAL_METHODS = dict(_names(FundamentalMethod), **{"8point": FundamentalMethod.EIGHTPOINT})


class TvgError(Exception):
    """A tvg status other than TVG_OK.

    Attributes:
        status: the code, a Status member (or the int of a code newer than these bindings).
    str() is the library's tvg_strerror text.
    """

    def __init__(self, status: int):
        try:
            self.status = Status(status)
        except ValueError:
            self.status = int(status)
        super().__init__(_lib.lib.tvg_strerror(int(status)).decode())


def _check(status):
    if status != OK:
        raise TvgError(status)


def _points(p, name):
    """p as a C-contiguous float64 (n, 2) array: the one conversion of every point list.

    Accepts what cv2 accepts: (n, 2), (n, 1, 2) and (1, n, 2) arrays of any real dtype (integers,
    float32, float64, ...) and sequences of (x, y) pairs; an empty sequence is n = 0. Anything
    else (other shapes, complex, bool, object arrays) raises ValueError naming the argument."""
    try:
        a = np.asarray(p)
    except ValueError as e:  # ragged sequences
        raise ValueError("%s must be a point array or a sequence of (x, y) pairs: %s"
                         % (name, e)) from None
    if a.dtype.kind not in "iuf":
        raise ValueError("%s must hold real numbers, got dtype %s" % (name, a.dtype))
    if a.size == 0 and a.ndim <= 2:
        a = a.reshape(0, 2)
    elif a.ndim == 3 and a.shape[2] == 2 and 1 in a.shape[:2]:
        a = a.reshape(-1, 2)  # OpenCV's (n, 1, 2) and (1, n, 2)
    elif a.ndim != 2 or a.shape[1] != 2:
        raise ValueError("%s must have shape (n, 2), (n, 1, 2) or (1, n, 2), got %s"
                         % (name, a.shape))
    return np.ascontiguousarray(a, dtype=np.float64)


def _matrix(m, shape, name):
    a = np.asarray(m)
    if a.dtype.kind not in "iuf":
        raise ValueError("%s must hold real numbers, got dtype %s" % (name, a.dtype))
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.shape != shape:
        raise ValueError("%s must have shape %s, got %s" % (name, shape, a.shape))
    return a


def _method(kind, method):
    """The member of kind for a name ("hyperls") or a member. Other ints are refused, as a
    member of the other method enum would be: an IntEnum compares equal to any int."""
    if isinstance(method, kind):
        return method
    table = FUNDAMENTAL_METHODS if kind is FundamentalMethod else _names(kind)
    if isinstance(method, str) and method in table:
        return table[method]
    raise ValueError("unknown method %r; a %s or one of %s"
                     % (method, kind.__name__, ", ".join(table)))


def _pair(p1, p2):
    a, b = _points(p1, "p1"), _points(p2, "p2")
    if a.shape != b.shape:
        raise ValueError("p1 and p2 must hold the same number of points, got %d and %d"
                         % (a.shape[0], b.shape[0]))
    return a, b


def _options(make, **given):
    """An options struct from its C *_options_init (make), then the fields the caller gave. None
    means "the library's default", so that no default is repeated in Python."""
    opt = make()
    for name, value in given.items():
        if value is not None:
            setattr(opt, name, value)
    return opt


def _optional_method(kind, method):
    return None if method is None else _method(kind, method)


def _measure_f0(f0):
    """f0 of the error measure and the KCR bound, which the C functions take explicitly."""
    return PAPER_F0 if f0 is None else f0


def version() -> str:
    """The library's version string, "major.minor.patch" (tvg_version_string)."""
    return _lib.lib.tvg_version_string().decode()


def homography(p1: ArrayLike, p2: ArrayLike, method: HomographyMethodLike = "hyperls",
               f0: Optional[float] = None, max_iter: Optional[int] = None,
               tol: Optional[float] = None, fns_init: Optional[HomographyMethodLike] = None,
               full_output: bool = False) -> Union[Array, Tuple[Array, int, float]]:
    """Homography H of n >= 4 correspondences (tvg_homography_estimate).

    Args:
        p1, p2: points in image 1 and image 2, pixels: (n, 2), (n, 1, 2) or (1, n, 2) arrays of
            any real dtype, or sequences of (x, y) pairs.
        method: "hyperls" (default: no iterations, the fastest good answer), "onestep"
            (HyperLS + one FNS step: the KCR bound at a fixed cost), "fns" (maximum likelihood,
            iterative), "ls", "taubin", "dlt", or a HomographyMethod.
        f0: scale constant, pixels; None or 0: chosen from the data (tvg.h gives the rule).
        max_iter, tol: FNS's iteration limit and stopping tolerance (None: the library's).
        fns_init: the method that starts FNS (None: HyperLS).
        full_output: also return FNS's iterations and the RMS Sampson residual.

    Returns:
        H, (3, 3) float64 with (x2, y2, 1) ~ H (x1, y1, 1), unit Frobenius norm, H[2, 2] >= 0
        (OpenCV's convention); with full_output, (H, iterations, residual_rms in pixels).

    Raises:
        ValueError: shapes, dtypes or method names. TvgError: a status, e.g. EINVAL for n < 4
        or NaN, EDEGENERATE for collinear points.
    """
    a, b = _pair(p1, p2)
    opt = _options(_lib.homography_options, f0=f0, max_iter=max_iter, tol=tol,
                   fns_init=_optional_method(HomographyMethod, fns_init))
    res = _lib.homography_result()
    H = np.empty((3, 3))
    st = _lib.lib.tvg_homography_estimate(a, b, a.shape[0], _method(HomographyMethod, method),
                                          ctypes.byref(opt), H, ctypes.byref(res))
    _check(st)
    return (H, res.iterations, res.residual_rms) if full_output else H


def _quality(quality, n):
    """The (n,) float64 qualities as a C-contiguous array (kept alive by the caller), or None."""
    if quality is None:
        return None
    q = np.ascontiguousarray(quality, dtype=np.float64).reshape(-1)
    if q.shape[0] != n:
        raise ValueError("quality must hold one value per match (%d), got %d" % (n, q.shape[0]))
    return q


def homography_robust(p1: ArrayLike, p2: ArrayLike, threshold: Optional[float] = None,
                      confidence: Optional[float] = None, max_trials: Optional[int] = None,
                      seed: Optional[int] = None, refine: Optional[HomographyMethodLike] = None,
                      f0: Optional[float] = None, full_output: bool = False,
                      quality: Optional[ArrayLike] = None
                      ) -> Union[Tuple[Array, NDArray[np.bool_]],
                                 Tuple[Array, NDArray[np.bool_], Tuple[int, int, float]]]:
    """Homography of matches with outliers by sample consensus (tvg_homography_robust).

    Args:
        p1, p2: n >= 4 matches, pixels, shapes as for homography().
        threshold: inlier threshold, pixels of Sampson distance (None: 3.0).
        confidence, max_trials, seed: the consensus's stopping rule and its random seed (None:
            the library's 0.999, 2000, 0). The same seed gives the same result.
        refine: the refit of the inliers (None: "fns").
        f0: scale constant of the refit, pixels; None or 0: chosen from the data.
        full_output: also return (trials, n_inliers, inlier_rms in pixels).
        quality: n match qualities, higher = more likely an inlier (e.g. minus the SIFT ratio),
            for PROSAC's sampling order (only their order matters); None: uniform sampling.

    Returns:
        (H, mask): H (3, 3) float64 as homography(), mask (n,) bool, True for the inliers; with
        full_output, (H, mask, (trials, n_inliers, inlier_rms)).
    """
    a, b = _pair(p1, p2)
    q = _quality(quality, a.shape[0])
    opt = _options(_lib.robust_options, threshold=threshold, confidence=confidence,
                   max_trials=max_trials, seed=seed,
                   refine_method=_optional_method(HomographyMethod, refine))
    if q is not None:
        opt.quality = q.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    hopt = _options(_lib.homography_options, f0=f0)
    res = _lib.robust_result()
    H = np.empty((3, 3))
    mask = np.zeros(a.shape[0], dtype=np.uint8)
    _check(_lib.lib.tvg_homography_robust(a, b, a.shape[0], ctypes.byref(opt), ctypes.byref(hopt),
                                          H, mask.ctypes.data_as(ctypes.c_void_p),
                                          ctypes.byref(res)))
    if full_output:
        return H, mask.astype(bool), (res.trials, res.n_inliers, res.inlier_rms)
    return H, mask.astype(bool)


def homography_kcr(p1: ArrayLike, p2: ArrayLike, H: ArrayLike, f0: Optional[float] = None,
                   cov: bool = False) -> Union[float, Tuple[float, Array]]:
    """KCR lower bound on the error of any unbiased estimate of H (tvg_homography_kcr).

    Args:
        p1, p2: the TRUE (noise-free) points, pixels, n >= 4, shapes as for homography().
        H: the TRUE homography, (3, 3).
        f0: the scale of the measure, pixels (None: 600, the papers'); compare with
            homography_error() at the same f0.
        cov: also return the bound's covariance.

    Returns:
        The RMS bound per unit pixel sigma (float): multiply by sigma for the bound on
        homography_error(); with cov, (rms, V) with V (9, 9) per unit sigma^2, in unit
        f0-normalised coordinates of h.
    """
    a, b = _pair(p1, p2)
    Hm = _matrix(H, (3, 3), "H")
    rms = ctypes.c_double()
    c = np.empty((9, 9)) if cov else None
    st = _lib.lib.tvg_homography_kcr(a, b, a.shape[0], Hm, _measure_f0(f0), ctypes.byref(rms),
                                     c.ctypes.data_as(_lib._d) if cov else None)
    _check(st)
    return (rms.value, c) if cov else rms.value


def homography_error(H: ArrayLike, H_true: ArrayLike, f0: Optional[float] = None) -> float:
    """The paper's error measure (eq. 45) between an estimate and the truth.

    Args:
        H, H_true: (3, 3) homographies (any scale and sign).
        f0: the scale of the measure, pixels (None: 600, the papers').

    Returns:
        ||(I - hb hb^T) h|| for the unit f0-normalised 9-vectors h of H and hb of H_true
        (dimensionless).
    """
    err = ctypes.c_double()
    _check(_lib.lib.tvg_homography_error(_matrix(H, (3, 3), "H"),
                                         _matrix(H_true, (3, 3), "H_true"), _measure_f0(f0),
                                         ctypes.byref(err)))
    return err.value


def correct_matches(F: ArrayLike, p1: ArrayLike, p2: ArrayLike,
                    method: CorrectMethodLike = "optimal", f0: Optional[float] = None,
                    max_iter: Optional[int] = None, tol: Optional[float] = None,
                    full_output: bool = False
                    ) -> Union[Tuple[Array, Array, Array], Tuple[Array, Array, Array, NDArray]]:
    """Moves each pair the least distance onto x2^T F x1 = 0 (tvg_correct_matches).

    Args:
        F: (3, 3) fundamental matrix of rank 2, (x2, y2, 1) F (x1, y1, 1)^T = 0.
        p1, p2: n >= 0 matches, pixels, shapes as for homography().
        method: "optimal" (default: the exact minimum of the reprojection error),
            "first_order" (one pass), "hartley_sturm" (the sextic), or a CorrectMethod.
        f0: scale constant, pixels; None or 0: chosen from the data. The corrected points do
            not depend on it beyond rounding.
        max_iter, tol: OPTIMAL's iteration limit and tolerance in pixels (None: the library's).
        full_output: return the points' statuses instead of raising when only points failed.

    Returns:
        (q1, q2, sq_err): corrected points, float64 (n, 2) each, pixels, and the squared
        distance moved per pair, (n,) pixels^2. With full_output, (q1, q2, sq_err, status),
        status (n,) int: each point's tvg status (a failed point keeps q = p).

    Raises:
        TvgError: the call failed (bad F or options: nothing computed), or, unless full_output,
        a point failed.
    """
    Fm = _matrix(F, (3, 3), "F")
    a, b = _pair(p1, p2)
    n = a.shape[0]
    opt = _options(_lib.correct_options, f0=f0, max_iter=max_iter, tol=tol)
    q1, q2, e = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    ps = np.empty(n, dtype=np.intc)
    res = _lib.correct_result()
    st = _lib.lib.tvg_correct_matches(Fm, a, b, n, _method(CorrectMethod, method),
                                      ctypes.byref(opt), q1, q2, e.ctypes.data_as(_lib._d),
                                      ps.ctypes.data_as(_lib._i), ctypes.byref(res))
    if full_output and _points_processed(st, res):
        return q1, q2, e, ps
    _check(st)
    return q1, q2, e


def _points_processed(st, res):
    """Whether tvg_correct_matches processed the points, writing every output. The status alone
    cannot tell: a point's status and a call-level failure share codes (ELAPACK, ...). A call that
    fails writes nothing, so res keeps the n_failed = 0 of tvg_correct_result_init; otherwise it
    returns OK, or the first point's failure with n_failed > 0."""
    return st == OK or res.n_failed > 0


def fundamental_from_cameras(P1: ArrayLike, P2: ArrayLike) -> Array:
    """The fundamental matrix of two cameras (tvg_fundamental_from_cameras).

    Args:
        P1, P2: (3, 4) camera matrices, x ~ P X.

    Returns:
        F, (3, 3) float64, rank 2, unit Frobenius norm, with (x2, y2, 1) F (x1, y1, 1)^T = 0.
    """
    F = np.empty((3, 3))
    _check(_lib.lib.tvg_fundamental_from_cameras(_matrix(P1, (3, 4), "P1"),
                                                 _matrix(P2, (3, 4), "P2"), F))
    return F


def triangulate(P1: ArrayLike, P2: ArrayLike, p1: ArrayLike, p2: ArrayLike,
                method: Union[str, CorrectMethod] = "optimal",
                f0: Optional[float] = None) -> Array:
    """3-D points from two views (tvg_triangulate_optimal, or tvg_triangulate_dlt).

    Args:
        P1, P2: (3, 4) camera matrices, x ~ P X.
        p1, p2: n >= 0 matches, pixels, shapes as for homography().
        method: "optimal" (default: the pairs corrected to the exact reprojection-error minimum,
            then triangulated), "first_order", "hartley_sturm", or "dlt" (linear, uncorrected).
        f0: scale constant of the correction, pixels; None or 0: chosen from the data.

    Returns:
        X, (n, 4) float64 homogeneous points, unit norm, last coordinate >= 0.
    """
    A, B = _matrix(P1, (3, 4), "P1"), _matrix(P2, (3, 4), "P2")
    a, b = _pair(p1, p2)
    n = a.shape[0]
    X = np.empty((n, 4))
    if isinstance(method, str) and method == "dlt":
        _check(_lib.lib.tvg_triangulate_dlt(A, B, a, b, n, X))
        return X
    opt = _options(_lib.correct_options, f0=f0)
    _check(_lib.lib.tvg_triangulate_optimal(A, B, a, b, n, _method(CorrectMethod, method),
                                            ctypes.byref(opt), X, None, None))
    return X


# ---- robust fundamental matrix and relative pose (tvg 0.2) ----
def fundamental_robust(p1: ArrayLike, p2: ArrayLike, threshold: Optional[float] = None,
                       confidence: Optional[float] = None, max_trials: Optional[int] = None,
                       seed: Optional[int] = None, f0: Optional[float] = None,
                       max_iter: Optional[int] = None, full_output: bool = False,
                       quality: Optional[ArrayLike] = None
                       ) -> Union[Tuple[Array, NDArray[np.bool_]],
                                  Tuple[Array, NDArray[np.bool_], Tuple[int, int, float]]]:
    """Fundamental matrix of matches with outliers by sample consensus (tvg_fundamental_robust).

    Args:
        p1, p2: n >= 8 matches, pixels, shapes as for homography().
        threshold: inlier threshold, pixels of Sampson distance (None: the C default of
            tvg_robust_options_init, 3 px, chosen for homographies; about 1 px suits SIFT
            matches).
        confidence, max_trials, seed: the consensus's stopping rule and its random seed (None:
            the library's). The same seed gives the same result.
        f0: scale constant of the ML refit, pixels; None or 0: chosen from the data.
        max_iter: the ML refit's iteration limit (None: the library's).
        full_output: also return (trials, n_inliers, inlier_rms in pixels).
        quality: n match qualities, higher = more likely an inlier, for PROSAC's sampling order
            (only their order matters); None: uniform sampling.

    Returns:
        (F, mask): F (3, 3) float64 with (x2, y2, 1) F (x1, y1, 1)^T = 0, rank 2, unit norm;
        mask (n,) bool, True for the inliers; with full_output, (F, mask, (trials, n_inliers,
        inlier_rms)).

    Raises:
        TvgError: status EDEGENERATE when the data do not decide F (a dominant plane without
            parallax, or two epipoles with comparable support; the rule is in tvg.h).
    """
    a, b = _pair(p1, p2)
    q = _quality(quality, a.shape[0])
    opt = _options(_lib.robust_options, threshold=threshold, confidence=confidence,
                   max_trials=max_trials, seed=seed)
    if q is not None:
        opt.quality = q.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    fopt = _options(_lib.fundamental_options, f0=f0, max_iter=max_iter)
    res = _lib.robust_result()
    F = np.empty((3, 3))
    mask = np.zeros(a.shape[0], dtype=np.uint8)
    _check(_lib.lib.tvg_fundamental_robust(a, b, a.shape[0], ctypes.byref(opt),
                                           ctypes.byref(fopt), F,
                                           mask.ctypes.data_as(ctypes.c_void_p),
                                           ctypes.byref(res)))
    if full_output:
        return F, mask.astype(bool), (res.trials, res.n_inliers, res.inlier_rms)
    return F, mask.astype(bool)


def relative_pose(F: ArrayLike, K1: ArrayLike, K2: ArrayLike, p1: ArrayLike, p2: ArrayLike,
                  full_output: bool = False
                  ) -> Union[Tuple[Array, Array, Array], Tuple[Array, Array, Array, int]]:
    """Relative pose of two calibrated cameras from F (tvg_relative_pose).

    Args:
        F: (3, 3) fundamental matrix, (x2, y2, 1) F (x1, y1, 1)^T = 0.
        K1, K2: (3, 3) camera matrices of images 1 and 2, pixels.
        p1, p2: n matches, pixels, shapes as for homography(): they choose, of the four
            decompositions, the one with the most (optimally corrected) matches in front of both
            cameras.
        full_output: also return that count.

    Returns:
        (E, R, t): E (3, 3) = [t]x R / sqrt(2), R (3, 3) a rotation, t (3,) a unit vector, with
        P1 = K1 [I | 0] and P2 = K2 [R | t] ready for triangulate(); with full_output,
        (E, R, t, n_front).
    """
    a, b = _pair(p1, p2)
    E, R, t = np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    n_front = ctypes.c_size_t(0)
    _check(_lib.lib.tvg_relative_pose(_matrix(F, (3, 3), "F"), _matrix(K1, (3, 3), "K1"),
                                      _matrix(K2, (3, 3), "K2"), a, b, a.shape[0], E, R, t,
                                      ctypes.byref(n_front)))
    return (E, R, t, n_front.value) if full_output else (E, R, t)


def fundamental(p1: ArrayLike, p2: ArrayLike, method: Union[str, FundamentalMethod] = "ml",
                f0: Optional[float] = None, max_iter: Optional[int] = None,
                tol: Optional[float] = None, full_output: bool = False
                ) -> Union[Array, Tuple[Array, int, float, float]]:
    """Fundamental matrix of n >= 8 correspondences (tvg_fundamental_estimate).

    Args:
        p1, p2: points in image 1 and image 2, pixels, shapes as for homography().
        method: "ml" (default: maximum likelihood), "hyperls", "taubin", "ls", "8point", or a
            FundamentalMethod.
        f0: scale constant, pixels; None or 0: chosen from the data.
        max_iter, tol: ML's iteration limit and tolerance (None: the library's).
        full_output: also return (iterations, residual_rms in pixels, cost in pixels^2).

    Returns:
        F, (3, 3) float64 with (x2, y2, 1) F (x1, y1, 1)^T = 0: rank 2, unit norm, entry of
        largest magnitude positive; with full_output, (F, iterations, residual_rms, cost).
    """
    a, b = _pair(p1, p2)
    opt = _options(_lib.fundamental_options, f0=f0, max_iter=max_iter, tol=tol)
    res = _lib.fundamental_result()
    F = np.empty((3, 3))
    _check(_lib.lib.tvg_fundamental_estimate(a, b, a.shape[0], _method(FundamentalMethod, method),
                                             ctypes.byref(opt), F, ctypes.byref(res)))
    return (F, res.iterations, res.residual_rms, res.cost) if full_output else F


def fundamental_kcr(p1: ArrayLike, p2: ArrayLike, F: ArrayLike, f0: float,
                    cov: bool = False) -> Union[float, Tuple[float, Array]]:
    """KCR lower bound of F with the rank constraint (tvg_fundamental_kcr).

    Args:
        p1, p2: the TRUE points, pixels, shapes as for homography().
        F: the TRUE fundamental matrix, (3, 3).
        f0: the scale of the measure, pixels, > 0 (required: it defines the measure).
        cov: also return the bound's covariance.

    Returns:
        The RMS bound per unit pixel sigma (float); with cov, (rms, V), V (9, 9) per unit
        sigma^2.
    """
    a, b = _pair(p1, p2)
    Fm = _matrix(F, (3, 3), "F")
    rms = ctypes.c_double()
    c = np.empty((9, 9)) if cov else None
    _check(_lib.lib.tvg_fundamental_kcr(a, b, a.shape[0], Fm, float(f0), ctypes.byref(rms),
                                        c.ctypes.data_as(_lib._d) if cov else None))
    return (rms.value, c) if cov else rms.value


def fundamental_error(F: ArrayLike, F_true: ArrayLike, f0: float) -> float:
    """The error measure of F against the truth (tvg_fundamental_error).

    Args:
        F, F_true: (3, 3) fundamental matrices (any scale and sign).
        f0: the scale of the measure, pixels, > 0.

    Returns:
        ||(I - tb tb^T) t|| for the unit f0-normalised 9-vectors t of F and tb of F_true.
    """
    err = ctypes.c_double()
    _check(_lib.lib.tvg_fundamental_error(_matrix(F, (3, 3), "F"),
                                          _matrix(F_true, (3, 3), "F_true"), float(f0),
                                          ctypes.byref(err)))
    return err.value
