# SPDX-License-Identifier: MIT
"""pytest for tvg.fundamental, tvg.fundamental_kcr and tvg.fundamental_error: noise-free recovery
of every method, the same F as the C call, the properties of a returned F, the error measure, the
bound, and bad input."""
import ctypes

import numpy as np
import pytest

import tvg
from tvg import _lib

METHODS = ["8point", "ls", "taubin", "hyperls", "ml"]


def scene(seed=1, n=60):
    """Two cameras converging on random points 6-14 units away (800x600 images)."""
    rng = np.random.default_rng(seed)
    K = np.array([[800.0, 0, 400], [0, 800, 300], [0, 0, 1]])
    s = 3 / np.sqrt(90.0)
    c = np.sqrt(1 - s * s)
    R = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])
    C = np.array([3.0, 0.3, 1.0])
    t = -R @ C
    X = np.c_[rng.uniform(-2, 2, n), rng.uniform(-1.5, 1.5, n), rng.uniform(6, 14, n)]
    x1 = X @ K.T
    x2 = (X @ R.T + t) @ K.T
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    Ki = np.linalg.inv(K)
    F = Ki.T @ tx @ R @ Ki
    return x1[:, :2] / x1[:, 2:], x2[:, :2] / x2[:, 2:], F / np.linalg.norm(F)


def canon(F):
    F = F / np.linalg.norm(F)
    return F if F.flat[np.argmax(np.abs(F))] > 0 else -F


@pytest.mark.parametrize("method", METHODS)
def test_noise_free_recovery(method):
    p1, p2, F = scene()
    E = tvg.fundamental(p1, p2, method=method)
    assert np.abs(E - canon(F)).max() < 1e-9
    assert tvg.fundamental_error(E, F, 600.0) < 1e-9


@pytest.mark.parametrize("method", METHODS)
def test_returned_f_rank_norm_sign_and_c_agreement(method):
    p1, p2, _ = scene(seed=2)
    rng = np.random.default_rng(5)
    q1, q2 = p1 + rng.normal(0, 1, p1.shape), p2 + rng.normal(0, 1, p2.shape)
    F, iters, rms, cost = tvg.fundamental(q1, q2, method=method, full_output=True)
    s = np.linalg.svd(F, compute_uv=False)
    assert s[2] <= 1e-12 * s[0]
    assert abs(np.linalg.norm(F) - 1) < 1e-14
    assert F.flat[np.argmax(np.abs(F))] > 0
    assert (iters > 0) == (method == "ml")
    x1, x2 = np.c_[q1, np.ones(len(q1))], np.c_[q2, np.ones(len(q2))]
    e = np.sum(x2 * (x1 @ F.T), axis=1)
    a, b = x1 @ F.T, x2 @ F
    J = np.sum(e * e / (a[:, 0] ** 2 + a[:, 1] ** 2 + b[:, 0] ** 2 + b[:, 1] ** 2))
    assert abs(cost - J) <= 1e-10 * J and abs(rms - np.sqrt(J / len(q1))) <= 1e-10 * rms
    G = np.empty((3, 3))
    opt = _lib.fundamental_options()
    st = _lib.lib.tvg_fundamental_estimate(np.ascontiguousarray(q1), np.ascontiguousarray(q2),
                                           len(q1), tvg.FUNDAMENTAL_METHODS[method],
                                           ctypes.byref(opt), G, None)
    assert st == 0 and np.array_equal(F, G)


def test_ml_cost_not_above_other_methods():
    p1, p2, _ = scene(seed=3, n=100)
    rng = np.random.default_rng(9)
    q1, q2 = p1 + rng.normal(0, 1, p1.shape), p2 + rng.normal(0, 1, p2.shape)
    costs = {m: tvg.fundamental(q1, q2, method=m, full_output=True)[3] for m in METHODS}
    assert all(costs["ml"] <= c * (1 + 1e-12) for c in costs.values())


def test_method_names_and_enum():
    p1, p2, _ = scene()
    assert np.array_equal(tvg.fundamental(p1, p2, method=tvg.FundamentalMethod.EIGHTPOINT),
                          tvg.fundamental(p1, p2, method="8point"))
    assert np.array_equal(tvg.fundamental(p1, p2, method="eightpoint"),
                          tvg.fundamental(p1, p2, method="8point"))
    with pytest.raises(ValueError):
        tvg.fundamental(p1, p2, method="fns")
    with pytest.raises(ValueError):
        tvg.fundamental(p1, p2, method=tvg.HomographyMethod.LS)


def test_explicit_f0_and_default():
    p1, p2, F = scene()
    for f0 in (None, 600.0, 1000.0):
        assert tvg.fundamental_error(tvg.fundamental(p1, p2, f0=f0), F, 600.0) < 1e-9


def test_error_measure():
    _, _, F = scene()
    assert tvg.fundamental_error(-2 * F, F, 600.0) < 1e-15
    D = np.diag([600.0, 600.0, 1.0])
    tb = (D @ F @ D).ravel()
    tb /= np.linalg.norm(tb)
    v = np.zeros(9)
    v[4] = 1
    v -= tb * (tb @ v)
    v /= np.linalg.norm(v)
    t = np.cos(0.02) * tb + np.sin(0.02) * v
    G = np.linalg.inv(D) @ t.reshape(3, 3) @ np.linalg.inv(D)
    assert abs(tvg.fundamental_error(G, F, 600.0) - np.sin(0.02)) < 1e-14


def test_kcr_and_covariance():
    p1, p2, F = scene(n=80)
    rms, cov = tvg.fundamental_kcr(p1, p2, F, 600.0, cov=True)
    assert cov.shape == (9, 9) and np.allclose(cov, cov.T, atol=1e-18)
    assert abs(rms - np.sqrt(np.trace(cov))) <= 1e-12 * rms
    assert tvg.fundamental_kcr(p1, p2, F, 600.0) == rms
    D = np.diag([600.0, 600.0, 1.0])
    t = (D @ F @ D).ravel()
    t /= np.linalg.norm(t)
    # no variance along theta: to the rounding of the rank-7 eigenvectors, eps times the
    # condition of the projected Mbar (~1e4 here)
    assert np.abs(cov @ t).max() < 1e-10 * np.abs(cov).max()
    w = np.linalg.eigvalsh(cov)
    assert np.sum(w > 1e-12 * w.max()) == 7  # rank 7: scale and det = 0 removed


def test_bad_input():
    p1, p2, F = scene()
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental(p1[:7], p2[:7])
    assert e.value.status == tvg.Status.EINVAL
    q = p1.copy()
    q[3, 0] = np.nan
    with pytest.raises(tvg.TvgError):
        tvg.fundamental(q, p2)
    H = np.array([[1.1, 0.05, 20], [-0.03, 0.95, -10], [1e-4, 2e-4, 1]])
    h = np.c_[p1, np.ones(len(p1))] @ H.T
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental(p1, h[:, :2] / h[:, 2:], method="ml")
    assert e.value.status == tvg.Status.EDEGENERATE
    with pytest.raises(tvg.TvgError):
        tvg.fundamental(p1, p2, f0=-1.0)
    with pytest.raises(tvg.TvgError):
        tvg.fundamental(p1, p2, max_iter=0)
    with pytest.raises(ValueError):
        tvg.fundamental(p1, p2[:-1])
    with pytest.raises(tvg.TvgError):
        tvg.fundamental_kcr(p1, p2, F, 0.0)
    with pytest.raises(tvg.TvgError):
        tvg.fundamental_error(np.zeros((3, 3)), F, 600.0)
    with pytest.raises(ValueError):
        tvg.fundamental_error(F[:2], F, 600.0)


def test_iteration_limit_raises():
    p1, p2, _ = scene()
    rng = np.random.default_rng(2)
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental(p1 + rng.normal(0, 1, p1.shape), p2, method="ml", max_iter=1)
    assert e.value.status == tvg.Status.ENOCONVERGE
