# SPDX-License-Identifier: MIT
"""pytest for the ctypes bindings: the same numbers as the raw C calls, the mathematics on
noise-free data, bad input, and a prototype for every exported symbol."""
import ctypes
import subprocess

import numpy as np
import pytest

import tvg
from tvg import _lib

HN = np.array([[0.431, 0.260, -0.433], [0.260, 0.431, -0.433], [0.209, 0.209, -0.178]])
F0 = 600.0


def config_a():
    """SPEC configuration A: an 11x11 grid on [400, 780]^2 and its image under the true H."""
    D = np.diag([F0, F0, 1.0])
    H = D @ HN @ np.linalg.inv(D)
    g = np.arange(11) * 38.0 + 400.0
    p1 = np.array([(x, y) for y in g for x in g])
    h = np.c_[p1, np.ones(len(p1))] @ H.T
    return p1, h[:, :2] / h[:, 2:], H


def stereo():
    """Two cameras (lateral motion) and a grid of 3-D points."""
    K = np.array([[1200.0, 0, 200], [0, 1200, 200], [0, 0, 1]])
    a = np.radians(-11)
    R = np.array([[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]])
    C = np.array([2.0, 0.2, 0.3])
    P1 = np.c_[K, np.zeros(3)]
    P2 = K @ R @ np.c_[np.eye(3), -C]
    g = np.linspace(-1.2, 1.2, 11)
    X = np.array([(x, y, 10 + 0.1 * x, 1.0) for y in g for x in g])
    x1, x2 = X @ P1.T, X @ P2.T
    return P1, P2, X, x1[:, :2] / x1[:, 2:], x2[:, :2] / x2[:, 2:]


def canon(H):
    H = H / np.linalg.norm(H)
    return H if H[2, 2] >= 0 else -H


def test_version_and_structs():
    assert tvg.version() == tvg.__version__
    assert _lib.lib.tvg_version_number() // 10000 == _lib.MAJOR
    for make, struct in [(_lib.homography_options, _lib.HomographyOptions),
                         (_lib.robust_options, _lib.RobustOptions),
                         (_lib.robust_result, _lib.RobustResult),
                         (_lib.homography_result, _lib.HomographyResult),
                         (_lib.correct_options, _lib.CorrectOptions),
                         (_lib.correct_result, _lib.CorrectResult)]:
        assert make().struct_size == ctypes.sizeof(struct)
    assert _lib.homography_options().f0 == 0 and _lib.correct_options().f0 == 0  # automatic


def test_every_exported_symbol_has_a_prototype():
    out = subprocess.run(["nm", "-D", "--defined-only", _lib.path], capture_output=True,
                         text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines()
                if len(line.split()) == 3 and line.split()[1] in "TDBRV"}
    assert exported == set(_lib.PROTOTYPES)


@pytest.mark.parametrize("method", list(tvg.HOMOGRAPHY_METHODS))
def test_homography_same_numbers_as_c(method):
    p1, p2, _ = config_a()
    rng = np.random.default_rng(1)
    q1, q2 = p1 + rng.normal(0, 1, p1.shape), p2 + rng.normal(0, 1, p2.shape)
    H_raw = np.empty((3, 3))
    st = _lib.lib.tvg_homography_estimate(np.ascontiguousarray(q1), np.ascontiguousarray(q2),
                                          len(q1), tvg.HOMOGRAPHY_METHODS[method], None, H_raw,
                                          None)
    assert st == 0
    H, iters, rms = tvg.homography(q1, q2, method=method, full_output=True)
    assert np.array_equal(H, H_raw)
    assert rms > 0 and iters >= 0
    # lists and float32 are converted
    assert np.allclose(tvg.homography(q1.tolist(), q2.astype(np.float32), method=method), H,
                       atol=1e-5)


@pytest.mark.parametrize("method", list(tvg.HOMOGRAPHY_METHODS))
def test_homography_noise_free(method):
    p1, p2, H = config_a()
    assert np.abs(canon(tvg.homography(p1, p2, method=method)) - canon(H)).max() < 1e-9
    assert tvg.homography_error(tvg.homography(p1, p2, method=method), H) < 1e-9


def test_robust_same_as_c_and_finds_outliers():
    p1, p2, H = config_a()
    rng = np.random.default_rng(3)
    q2 = p2 + rng.normal(0, 0.5, p2.shape)
    bad = rng.random(len(q2)) < 0.3
    q2[bad] = rng.uniform(0, 800, (bad.sum(), 2))
    Hr, mask, (trials, n_in, rms) = tvg.homography_robust(p1, q2, seed=7, full_output=True)
    opt = _lib.robust_options()
    opt.seed = 7
    H_raw, m_raw = np.empty((3, 3)), np.zeros(len(p1), dtype=np.uint8)
    assert _lib.lib.tvg_homography_robust(p1, q2, len(p1), ctypes.byref(opt), None, H_raw,
                                          m_raw.ctypes.data_as(ctypes.c_void_p), None) == 0
    assert np.array_equal(Hr, H_raw) and np.array_equal(mask, m_raw.astype(bool))
    assert n_in == mask.sum() and (mask == ~bad).mean() > 0.97
    assert tvg.homography_error(Hr, H) < 1e-3
    with pytest.raises(tvg.TvgError):
        tvg.homography_robust(p1, rng.uniform(0, 800, p1.shape))


def test_robust_quality_prosac():
    """Qualities that rank the inliers first need far fewer trials for the same inliers; the
    result equals the raw C call with the same qualities; a NaN quality or a wrong length is
    refused."""
    rng = np.random.default_rng(11)
    n = 1000
    D = np.diag([F0, F0, 1.0])
    H = D @ HN @ np.linalg.inv(D)
    p1 = rng.uniform(400, 780, (n, 2))
    h = np.c_[p1, np.ones(n)] @ H.T
    p2 = h[:, :2] / h[:, 2:] + rng.normal(0, 0.5, (n, 2))
    bad = rng.random(n) < 0.8
    p2[bad] = rng.uniform(0, 800, (bad.sum(), 2))
    q = rng.random(n) + 0.5 * ~bad
    Hq, mq, (tq, _, _) = tvg.homography_robust(p1, p2, seed=1, quality=q, full_output=True)
    Hu, mu, (tu, _, _) = tvg.homography_robust(p1, p2, seed=1, full_output=True)
    assert (mq == ~bad).mean() > 0.99 and (mu == ~bad).mean() > 0.99
    assert 20 * tq <= tu
    assert tvg.homography_error(Hq, H) < 1e-3
    opt = _lib.robust_options()
    opt.seed = 1
    qc = np.ascontiguousarray(q)
    opt.quality = qc.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    H_raw = np.empty((3, 3))
    assert _lib.lib.tvg_homography_robust(p1, p2, n, ctypes.byref(opt), None, H_raw, None,
                                          None) == 0
    assert np.array_equal(Hq, H_raw)
    q[5] = np.nan
    with pytest.raises(tvg.TvgError):
        tvg.homography_robust(p1, p2, quality=q)
    with pytest.raises(ValueError):
        tvg.homography_robust(p1, p2, quality=q[:-1])


def test_kcr():
    p1, p2, H = config_a()
    rms, cov = tvg.homography_kcr(p1, p2, H, cov=True)
    assert rms == tvg.homography_kcr(p1, p2, H)
    assert abs(rms - np.sqrt(np.trace(cov))) < 1e-12 * rms
    assert np.allclose(cov, cov.T)


@pytest.mark.parametrize("method", list(tvg.CORRECT_METHODS))
def test_correct_same_numbers_as_c(method):
    P1, P2, X, x1, x2 = stereo()
    F = tvg.fundamental_from_cameras(P1, P2)
    rng = np.random.default_rng(2)
    p1, p2 = x1 + rng.normal(0, 1, x1.shape), x2 + rng.normal(0, 1, x2.shape)
    q1r, q2r, er = np.empty_like(p1), np.empty_like(p2), np.empty(len(p1))
    st = _lib.lib.tvg_correct_matches(F, p1, p2, len(p1), tvg.CORRECT_METHODS[method], None, q1r,
                                      q2r, er.ctypes.data_as(_lib._d), None, None)
    assert st == 0
    q1, q2, e = tvg.correct_matches(F, p1, p2, method=method)
    assert np.array_equal(q1, q1r) and np.array_equal(q2, q2r) and np.array_equal(e, er)
    if method != "first_order":
        h1 = np.c_[q1, np.ones(len(q1))]
        h2 = np.c_[q2, np.ones(len(q2))]
        assert np.abs(np.einsum("ij,jk,ik->i", h2, F, h1)).max() < 1e-9


def test_fundamental_and_triangulate():
    P1, P2, X, x1, x2 = stereo()
    F = tvg.fundamental_from_cameras(P1, P2)
    h1, h2 = np.c_[x1, np.ones(len(x1))], np.c_[x2, np.ones(len(x2))]
    assert np.abs(np.einsum("ij,jk,ik->i", h2, F, h1)).max() < 1e-12
    Xn = X / np.linalg.norm(X, axis=1, keepdims=True)
    for method in ["dlt", "optimal", "first_order", "hartley_sturm"]:
        Y = tvg.triangulate(P1, P2, x1, x2, method=method)
        assert Y.shape == (len(X), 4) and np.abs(Y - Xn).max() < 1e-9


def test_bad_input_raises():
    p1, p2, H = config_a()
    with pytest.raises(ValueError):
        tvg.homography(p1[:, :1], p2)
    with pytest.raises(ValueError):
        tvg.homography(p1, p2[:-1])
    with pytest.raises(ValueError):
        tvg.homography(p1, p2, method="magic")
    with pytest.raises(tvg.TvgError) as e:
        tvg.homography(p1[:3], p2[:3])
    assert e.value.status == 1 and "invalid" in str(e.value)
    bad = p1.copy()
    bad[3, 0] = np.nan
    with pytest.raises(tvg.TvgError) as e:
        tvg.homography(bad, p2)
    assert e.value.status == 1
    line = np.c_[np.arange(20.0), 2 * np.arange(20.0)]
    with pytest.raises(tvg.TvgError) as e:
        tvg.homography(line, line)
    assert e.value.status == 3
    P1, P2, X, x1, x2 = stereo()
    F = tvg.fundamental_from_cameras(P1, P2)
    with pytest.raises(tvg.TvgError) as e:
        tvg.correct_matches(F + np.eye(3), x1, x2)  # rank 3
    assert e.value.status == 1
    with pytest.raises(ValueError):
        tvg.correct_matches(F[:2], x1, x2)
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental_from_cameras(P1, P1)
    assert e.value.status == 3
    # a point at its epipole: Hartley-Sturm reports it, the others are still corrected
    e1 = P1 @ np.r_[np.linalg.svd(P2)[2][-1]]
    p = x1.copy()
    p[0] = e1[:2] / e1[2]
    q1, q2, err, status = tvg.correct_matches(F, p, x2, method="hartley_sturm", full_output=True)
    assert status[0] == 3 and (status[1:] == 0).all() and np.array_equal(q1[0], p[0])
    with pytest.raises(tvg.TvgError):
        tvg.correct_matches(F, p, x2, method="hartley_sturm")


def test_method_names_and_enums():
    # the string names users write stay those of the first bindings
    assert list(tvg.HOMOGRAPHY_METHODS) == ["ls", "dlt", "taubin", "hyperls", "fns", "onestep"]
    assert list(tvg.CORRECT_METHODS) == ["optimal", "first_order", "hartley_sturm"]
    assert tvg.HOMOGRAPHY_METHODS["hyperls"] is tvg.HomographyMethod.HYPERLS
    p1, p2, _ = config_a()
    assert np.array_equal(tvg.homography(p1, p2, method=tvg.HomographyMethod.FNS),
                          tvg.homography(p1, p2, method="fns"))
    P1, P2, X, x1, x2 = stereo()
    assert np.array_equal(tvg.triangulate(P1, P2, x1, x2, method=tvg.CorrectMethod.FIRST_ORDER),
                          tvg.triangulate(P1, P2, x1, x2, method="first_order"))
    # a member of the other enum, or a bare int, is a mistake: IntEnums equal any int
    for wrong in [tvg.CorrectMethod.FIRST_ORDER, 1, "HYPERLS"]:
        with pytest.raises(ValueError):
            tvg.homography(p1, p2, method=wrong)
    with pytest.raises(ValueError):
        tvg.triangulate(P1, P2, x1, x2, method=tvg.HomographyMethod.DLT)


def test_status_enum_and_old_names():
    from tvg import api
    assert api.OK is tvg.Status.OK and api.EDEGENERATE == 3 and api.ENOMEM is tvg.Status.ENOMEM
    p1, p2, _ = config_a()
    with pytest.raises(tvg.TvgError) as e:
        tvg.homography(p1[:3], p2[:3])
    assert e.value.status is tvg.Status.EINVAL
    unknown = tvg.TvgError(99)  # a code newer than the bindings stays an int
    assert unknown.status == 99 and not isinstance(unknown.status, tvg.Status)
    assert str(unknown) == _lib.lib.tvg_strerror(99).decode()


def test_defaults_are_the_librarys():
    # no option default is written in Python: each is None ("the library's"), a method name or a
    # flag, so that the *_options_init functions are the one source
    import inspect
    for name in tvg.__all__:
        f = getattr(tvg, name)
        if inspect.isfunction(f):
            for p in inspect.signature(f).parameters.values():
                if p.default is not inspect.Parameter.empty:
                    assert p.default is None or isinstance(p.default, (bool, str)), (name, p)
    # and the defaults give the C calls with NULL options
    p1, p2, H = config_a()
    rng = np.random.default_rng(4)
    q2 = p2 + rng.normal(0, 0.5, p2.shape)
    H_raw = np.empty((3, 3))
    assert _lib.lib.tvg_homography_robust(p1, q2, len(p1), None, None, H_raw, None, None) == 0
    assert np.array_equal(tvg.homography_robust(p1, q2)[0], H_raw)
    # the error measure and the bound take f0 explicitly in C; None is the papers' 600
    assert tvg.homography_kcr(p1, p2, H) == tvg.homography_kcr(p1, p2, H, f0=600.0)
    assert tvg.homography_error(H_raw, H) == tvg.homography_error(H_raw, H, f0=600.0)


def test_given_options_override_only_their_fields():
    from tvg import api
    default, opt = _lib.correct_options(), api._options(_lib.correct_options, tol=1e-3, f0=None)
    assert opt.tol == 1e-3 and (opt.f0, opt.max_iter) == (default.f0, default.max_iter)
    ropt = api._options(_lib.robust_options, seed=5, refine_method=tvg.HomographyMethod.DLT)
    assert (ropt.seed, ropt.refine_method) == (5, 1)
    assert ropt.threshold == _lib.robust_options().threshold
    # an option given through the API reaches the library: one FNS iteration cannot converge
    p1, p2, _ = config_a()
    rng = np.random.default_rng(5)
    with pytest.raises(tvg.TvgError) as e:
        tvg.homography(p1 + rng.normal(0, 1, p1.shape), p2, method="fns", max_iter=1)
    assert e.value.status is tvg.Status.ENOCONVERGE


def epipole_case():
    """F of stereo() and its points, the first moved onto the epipole of image 1."""
    P1, P2, X, x1, x2 = stereo()
    F = tvg.fundamental_from_cameras(P1, P2)
    e1 = P1 @ np.linalg.svd(P2)[2][-1]  # the image of P2's centre
    p = x1.copy()
    p[0] = e1[:2] / e1[2]
    return F, p, x2


def test_correct_full_output_raises_on_call_failures():
    # full_output reports the points' statuses, never hides a failure of the call itself
    F, p, x2 = epipole_case()
    rank1 = np.outer([1.0, 2.0, 3.0], [1e-3, -2e-3, 1.0])
    for bad_F in [F + np.eye(3), rank1]:
        with pytest.raises(tvg.TvgError) as e:
            tvg.correct_matches(bad_F, p, x2, method="hartley_sturm", full_output=True)
        assert e.value.status is tvg.Status.EINVAL
    with pytest.raises(tvg.TvgError) as e:
        tvg.correct_matches(F, p, x2, tol=-1.0, full_output=True)
    assert e.value.status is tvg.Status.EINVAL


def test_correct_full_output_reports_point_failures():
    F, p, x2 = epipole_case()
    q1, q2, err, status = tvg.correct_matches(F, p, x2, method="hartley_sturm", full_output=True)
    assert status[0] == tvg.Status.EDEGENERATE and (status[1:] == tvg.Status.OK).all()
    assert np.array_equal(q1[0], p[0]) and np.array_equal(q2[0], x2[0]) and err[0] == 0
    with pytest.raises(tvg.TvgError) as e:
        tvg.correct_matches(F, p, x2, method="hartley_sturm")
    assert e.value.status is tvg.Status.EDEGENERATE
    # optimal correction has no singularity at the epipole
    assert (tvg.correct_matches(F, p, x2, full_output=True)[3] == tvg.Status.OK).all()


@pytest.mark.parametrize("bad", [False, True])
def test_correct_result_rule(bad):
    """The C rule the binding relies on: a call that fails leaves the result struct as
    tvg_correct_result_init made it; a processed call counts its failed points."""
    F, p, x2 = epipole_case()
    F = F + np.eye(3) if bad else F
    res = _lib.correct_result()
    q1, q2 = np.empty_like(p), np.empty_like(x2)
    st = _lib.lib.tvg_correct_matches(F, p, x2, len(p), tvg.CorrectMethod.HARTLEY_STURM, None,
                                      q1, q2, None, None, ctypes.byref(res))
    if bad:
        assert st == tvg.Status.EINVAL and res.n_failed == 0 and res.max_iterations == 0
    else:
        assert st == tvg.Status.EDEGENERATE and res.n_failed == 1


def test_points_processed_by_n_failed_not_by_status():
    # the codes a point can fail with are also call-level codes; n_failed decides
    from tvg import api
    res = _lib.correct_result()
    for st in [tvg.Status.ELAPACK, tvg.Status.EDEGENERATE, tvg.Status.ENOCONVERGE]:
        res.n_failed = 0
        assert not api._points_processed(st, res)
        res.n_failed = 1
        assert api._points_processed(st, res)
    res.n_failed = 0
    assert api._points_processed(tvg.Status.OK, res)


# ---- OpenCV's point layouts, the automatic f0, the packaged library, the documentation --------
def opencv_layouts(p):
    """The layouts cv2 accepts for the float64 (n, 2) points p, each holding the same values."""
    p32 = p.astype(np.float32)
    return {"float32 (n, 1, 2)": p32.reshape(-1, 1, 2), "float32 (1, n, 2)": p32.reshape(1, -1, 2),
            "float32 (n, 2)": p32, "list of tuples": [tuple(map(float, q)) for q in p32],
            "float64 (n, 1, 2) non-contiguous": np.asfortranarray(p32.astype(np.float64))
            .reshape(-1, 1, 2)}


def test_opencv_float32_gives_the_same_h():
    p1, p2, _ = config_a()
    rng = np.random.default_rng(7)
    q1, q2 = p1 + rng.normal(0, 1, p1.shape), p2 + rng.normal(0, 1, p2.shape)
    # the float64 (n, 2) reference holds exactly the float32 values
    r1, r2 = q1.astype(np.float32).astype(np.float64), q2.astype(np.float32).astype(np.float64)
    for method in ["hyperls", "fns", "dlt"]:
        H = tvg.homography(r1, r2, method=method)
        for (name, a), b in zip(opencv_layouts(q1).items(), opencv_layouts(q2).values()):
            assert np.array_equal(tvg.homography(a, b, method=method), H), (method, name)
    Hr, mask = tvg.homography_robust(r1, r2, seed=3)
    a, b = q1.astype(np.float32).reshape(-1, 1, 2), q2.astype(np.float32).reshape(-1, 1, 2)
    H2, mask2 = tvg.homography_robust(a, b, seed=3)
    assert np.array_equal(Hr, H2) and np.array_equal(mask, mask2)
    pi, qi = np.rint(p1).astype(np.int32), np.rint(p2).astype(np.int64)  # integer pixels
    assert np.array_equal(tvg.homography(pi.reshape(-1, 1, 2), qi),
                          tvg.homography(pi.astype(float), qi.astype(float)))


def test_opencv_layouts_everywhere():
    P1, P2, X, x1, x2 = stereo()
    F = tvg.fundamental_from_cameras(P1, P2)
    r1, r2 = x1.astype(np.float32).astype(np.float64), x2.astype(np.float32).astype(np.float64)
    q1, q2, e = tvg.correct_matches(F, r1, r2)
    Xr = tvg.triangulate(P1, P2, r1, r2)
    Xd = tvg.triangulate(P1, P2, r1, r2, method="dlt")
    p1, p2, H = config_a()
    kcr = tvg.homography_kcr(p1, p2, H)
    for (name, a), b in zip(opencv_layouts(x1).items(), opencv_layouts(x2).values()):
        c1, c2, ce = tvg.correct_matches(F, a, b)
        assert c1.shape == (len(x1), 2) and c1.dtype == np.float64, name
        assert np.array_equal(c1, q1) and np.array_equal(c2, q2) and np.array_equal(ce, e), name
        assert np.array_equal(tvg.triangulate(P1, P2, a, b), Xr), name
        assert np.array_equal(tvg.triangulate(P1, P2, a, b, method="dlt"), Xd), name
    assert tvg.homography_kcr(p1.reshape(1, -1, 2), list(map(tuple, p2)), H) == kcr
    # an empty list is n = 0, valid for the correction
    e1, e2, ee = tvg.correct_matches(F, [], np.zeros((0, 1, 2), np.float32))
    assert e1.shape == (0, 2) and ee.shape == (0,)


@pytest.mark.parametrize("bad", [np.zeros((5, 3)), np.zeros((2, 5, 2)), np.zeros(10),
                                 np.zeros((5, 2), complex), np.zeros((5, 2), bool),
                                 [(1, 2), (3,)], np.zeros((5, 2, 1))])
def test_other_layouts_are_refused(bad):
    p1, p2, _ = config_a()
    with pytest.raises(ValueError, match="p1"):
        tvg.homography(bad, p2[:5])


def test_f0_none_is_automatic():
    p1, p2, _ = config_a()
    rng = np.random.default_rng(8)
    q1, q2 = p1 + rng.normal(0, 1, p1.shape), p2 + rng.normal(0, 1, p2.shape)
    H_raw = np.empty((3, 3))
    assert _lib.lib.tvg_homography_estimate(q1, q2, len(q1), tvg.HomographyMethod.HYPERLS, None,
                                            H_raw, None) == 0
    assert np.array_equal(tvg.homography(q1, q2), H_raw)
    assert np.array_equal(tvg.homography(q1, q2, f0=0), H_raw)
    assert not np.array_equal(tvg.homography(q1, q2, f0=600), H_raw)  # HyperLS depends on f0
    for bad in [-1.0, np.nan, np.inf]:
        with pytest.raises(tvg.TvgError) as e:
            tvg.homography(q1, q2, f0=bad)
        assert e.value.status is tvg.Status.EINVAL


def test_library_is_inside_the_package_and_tvg_library_overrides(tmp_path):
    import os
    import pathlib
    import shutil
    import sys
    package = pathlib.Path(tvg.__file__).resolve().parent
    if "TVG_LIBRARY" not in os.environ:
        assert pathlib.Path(_lib.path).resolve().parent == package
    copy = tmp_path / "libtvg-copy.so"
    shutil.copy(_lib.path, copy)
    env = dict(os.environ, TVG_LIBRARY=str(copy))
    out = subprocess.run([sys.executable, "-c", "from tvg import _lib; print(_lib.path)"],
                         env=env, capture_output=True, text=True, check=True, cwd=tmp_path)
    assert out.stdout.strip() == str(copy)


def test_documentation():
    import inspect
    import pydoc
    text = pydoc.render_doc(tvg, renderer=pydoc.plaintext)
    assert "Conventions" in text and "(n, 1, 2)" in text
    for name in tvg.__all__:
        f = getattr(tvg, name)
        if inspect.isfunction(f):
            doc = inspect.getdoc(f)
            assert doc and "Returns" in doc or name == "version", name
            assert "return" in f.__annotations__, name


def test_opencv_layouts_fundamental():
    P1, P2, _, _, _ = stereo()
    rng = np.random.default_rng(9)
    X = np.c_[rng.uniform(-1.2, 1.2, (60, 2)), rng.uniform(8, 12, 60), np.ones(60)]
    x1, x2 = X @ P1.T, X @ P2.T
    p1 = x1[:, :2] / x1[:, 2:] + rng.normal(0, 0.5, (60, 2))
    p2 = x2[:, :2] / x2[:, 2:] + rng.normal(0, 0.5, (60, 2))
    r1, r2 = p1.astype(np.float32).astype(np.float64), p2.astype(np.float32).astype(np.float64)
    for method in ["8point", "hyperls", "ml"]:
        F = tvg.fundamental(r1, r2, method=method)
        for (name, a), b in zip(opencv_layouts(p1).items(), opencv_layouts(p2).values()):
            assert np.array_equal(tvg.fundamental(a, b, method=method), F), (method, name)
