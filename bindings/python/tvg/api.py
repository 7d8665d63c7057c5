# SPDX-License-Identifier: MIT
"""The Python API of tvg: numpy arrays in and out, TvgError on any status but TVG_OK."""
import ctypes

import numpy as np

from . import _lib
from ._lib import CorrectMethod, FundamentalMethod, HomographyMethod, Status

# The module-level names of the statuses, kept for code written before Status.
OK, EINVAL, ESIZE = Status.OK, Status.EINVAL, Status.ESIZE
EDEGENERATE, ENOCONVERGE, ELAPACK, ENOMEM = (Status.EDEGENERATE, Status.ENOCONVERGE,
                                             Status.ELAPACK, Status.ENOMEM)


def _names(kind):
    """The string names of an enum's members: the lower-case suffixes of the C names."""
    return {m.name.lower(): m for m in kind}


HOMOGRAPHY_METHODS = _names(HomographyMethod)
CORRECT_METHODS = _names(CorrectMethod)
# "8point" is the lower-case suffix of TVG_FUNDAMENTAL_8POINT; "eightpoint" is accepted too.
FUNDAMENTAL_METHODS = dict(_names(FundamentalMethod), **{"8point": FundamentalMethod.EIGHTPOINT})


class TvgError(Exception):
    """A tvg status other than TVG_OK: .status holds the code (a Status member, or the int for a
    code newer than these bindings), str() the tvg_strerror text."""

    def __init__(self, status):
        try:
            self.status = Status(status)
        except ValueError:
            self.status = int(status)
        super().__init__(_lib.lib.tvg_strerror(int(status)).decode())


def _check(status):
    if status != OK:
        raise TvgError(status)


def _points(p, name):
    a = np.ascontiguousarray(p, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError("%s must have shape (n, 2), got %s" % (name, a.shape))
    return a


def _matrix(m, shape, name):
    a = np.ascontiguousarray(m, dtype=np.float64)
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
        raise ValueError("p1 and p2 must have the same shape, got %s and %s" % (a.shape, b.shape))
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


def _f0(f0):
    """f0 as given, else the default of tvg_homography_options_init (the functions taking f0 as
    an argument have no options struct)."""
    return _lib.homography_options().f0 if f0 is None else f0


def version():
    return _lib.lib.tvg_version_string().decode()


def homography(p1, p2, method="hyperls", f0=None, max_iter=None, tol=None, fns_init=None,
               full_output=False):
    """H (3, 3), (x2, y2, 1) ~ H (x1, y1, 1), unit norm, H[2, 2] >= 0, from (n, 2) point arrays.
    Options left None take the library's defaults. With full_output, returns (H, iterations,
    residual_rms)."""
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


def homography_robust(p1, p2, threshold=None, confidence=None, max_trials=None, seed=None,
                      refine=None, f0=None, full_output=False, quality=None):
    """Robust H (3, 3) and the inlier mask (n,) bool; with full_output also (trials, n_inliers,
    inlier_rms). Options left None take the library's defaults. quality: n match qualities,
    higher = more likely an inlier (e.g. minus the SIFT ratio), for PROSAC's sampling order;
    None: uniform sampling."""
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


def homography_kcr(p1, p2, H, f0=None, cov=False):
    """KCR bound per unit pixel sigma for TRUE points and TRUE H (float); with cov, also the 9x9
    bound covariance per unit sigma^2."""
    a, b = _pair(p1, p2)
    Hm = _matrix(H, (3, 3), "H")
    rms = ctypes.c_double()
    c = np.empty((9, 9)) if cov else None
    st = _lib.lib.tvg_homography_kcr(a, b, a.shape[0], Hm, _f0(f0), ctypes.byref(rms),
                                     c.ctypes.data_as(_lib._d) if cov else None)
    _check(st)
    return (rms.value, c) if cov else rms.value


def homography_error(H, H_true, f0=None):
    """The paper's error measure (eq. 45) between an estimate and the truth."""
    err = ctypes.c_double()
    _check(_lib.lib.tvg_homography_error(_matrix(H, (3, 3), "H"),
                                         _matrix(H_true, (3, 3), "H_true"), _f0(f0),
                                         ctypes.byref(err)))
    return err.value


def correct_matches(F, p1, p2, method="optimal", f0=None, max_iter=None, tol=None,
                    full_output=False):
    """Moves each pair the least distance onto x2^T F x1 = 0; options left None take the
    library's defaults. Returns (q1, q2, sq_err). Raises TvgError if the call failed (bad F,
    options, ...) or, unless full_output, if any point failed; with full_output, when the points
    were processed, returns (q1, q2, sq_err, status): each point's status, a failed point's q
    being its p."""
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


def fundamental_from_cameras(P1, P2):
    F = np.empty((3, 3))
    _check(_lib.lib.tvg_fundamental_from_cameras(_matrix(P1, (3, 4), "P1"),
                                                 _matrix(P2, (3, 4), "P2"), F))
    return F


def triangulate(P1, P2, p1, p2, method="optimal", f0=None):
    """Homogeneous 3-D points (n, 4), unit norm, last coordinate >= 0. method: "dlt" or one of
    the correction methods ("optimal", "first_order", "hartley_sturm"). f0 None is the library's
    default."""
    A, B = _matrix(P1, (3, 4), "P1"), _matrix(P2, (3, 4), "P2")
    a, b = _pair(p1, p2)
    n = a.shape[0]
    X = np.empty((n, 4))
    if method == "dlt":
        _check(_lib.lib.tvg_triangulate_dlt(A, B, a, b, n, X))
        return X
    opt = _options(_lib.correct_options, f0=f0)
    _check(_lib.lib.tvg_triangulate_optimal(A, B, a, b, n, _method(CorrectMethod, method),
                                            ctypes.byref(opt), X, None, None))
    return X


# ---- robust fundamental matrix and relative pose (tvg 0.2) ----
def fundamental_robust(p1, p2, threshold=None, confidence=None, max_trials=None, seed=None, f0=None,
                       max_iter=None, full_output=False):
    """Robust F (3, 3), (x2, y2, 1) F (x1, y1, 1)^T = 0, rank 2, unit norm, and the inlier mask
    (n,) bool, from (n, 2) point arrays (n >= 8); threshold in pixels of Sampson distance. None
    is the C library's default, that of tvg_robust_options_init: 3 px, chosen for homographies;
    pass about 1 px for SIFT matches (threshold=1.0, as in the documented example). Raises
    TvgError(EDEGENERATE) when the data do not decide F (a dominant plane without parallax, or two
    epipoles with comparable support: see tvg.h). With full_output also (trials, n_inliers,
    inlier_rms). Options left None take the library's defaults (f0 None: chosen from the
    data)."""
    a, b = _pair(p1, p2)
    opt = _options(_lib.robust_options, threshold=threshold, confidence=confidence,
                   max_trials=max_trials, seed=seed)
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


def relative_pose(F, K1, K2, p1, p2, full_output=False):
    """(E, R, t) of calibrated cameras from F and the camera matrices K1, K2 (3, 3): E (3, 3) =
    [t]x R / sqrt(2), R (3, 3) a rotation, t (3,) unit, with P1 = K1 [I | 0], P2 = K2 [R | t] the
    decomposition that puts the most of the (optimally corrected) matches p1, p2 in front of both
    cameras. With full_output also that count."""
    a, b = _pair(p1, p2)
    E, R, t = np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    n_front = ctypes.c_size_t(0)
    _check(_lib.lib.tvg_relative_pose(_matrix(F, (3, 3), "F"), _matrix(K1, (3, 3), "K1"),
                                      _matrix(K2, (3, 3), "K2"), a, b, a.shape[0], E, R, t,
                                      ctypes.byref(n_front)))
    return (E, R, t, n_front.value) if full_output else (E, R, t)
def fundamental(p1, p2, method="ml", f0=None, max_iter=None, tol=None, full_output=False):
    """F (3, 3) with (x2, y2, 1) F (x1, y1, 1)^T = 0 from (n, 2) point arrays, n >= 8: rank 2,
    unit norm, entry of largest magnitude positive. method: "8point", "ls", "taubin", "hyperls"
    or "ml" (or a FundamentalMethod). f0 None: chosen from the data; other options left None take
    the library's defaults. With full_output, returns (F, iterations, residual_rms, cost)."""
    a, b = _pair(p1, p2)
    opt = _options(_lib.fundamental_options, f0=f0, max_iter=max_iter, tol=tol)
    res = _lib.fundamental_result()
    F = np.empty((3, 3))
    _check(_lib.lib.tvg_fundamental_estimate(a, b, a.shape[0], _method(FundamentalMethod, method),
                                             ctypes.byref(opt), F, ctypes.byref(res)))
    return (F, res.iterations, res.residual_rms, res.cost) if full_output else F


def fundamental_kcr(p1, p2, F, f0, cov=False):
    """KCR bound of F with the rank constraint per unit pixel sigma, for TRUE points and TRUE F
    (float); with cov, also the 9x9 bound covariance per unit sigma^2. f0 (pixels, > 0) defines
    the error measure and must be given."""
    a, b = _pair(p1, p2)
    Fm = _matrix(F, (3, 3), "F")
    rms = ctypes.c_double()
    c = np.empty((9, 9)) if cov else None
    _check(_lib.lib.tvg_fundamental_kcr(a, b, a.shape[0], Fm, float(f0), ctypes.byref(rms),
                                        c.ctypes.data_as(_lib._d) if cov else None))
    return (rms.value, c) if cov else rms.value


def fundamental_error(F, F_true, f0):
    """||(I - tb tb^T) t|| for the unit f0-normalised F (t) and F_true (tb)."""
    err = ctypes.c_double()
    _check(_lib.lib.tvg_fundamental_error(_matrix(F, (3, 3), "F"),
                                          _matrix(F_true, (3, 3), "F_true"), float(f0),
                                          ctypes.byref(err)))
    return err.value
