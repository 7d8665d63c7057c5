# SPDX-License-Identifier: MIT
"""pytest for tvg.fundamental_robust and tvg.relative_pose: the mathematics on synthetic cameras
whose F, R and t are known, the dominant-plane rule, bad input."""
import numpy as np
import pytest

import tvg

K = np.array([[1000.0, 0, 500], [0, 1000, 400], [0, 0, 1]])


def rot_y(a):
    return np.array([[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]])


def scene(rng, n_plane, n_off, n_out, sigma=0.5):
    """Camera 2 at X2 = R X1 + t; matches on the plane Z = 8 + 0.3 X + 0.2 Y and in the volume in
    front of it, seen in both 1000 x 800 images; uniform outliers."""
    R, C = rot_y(-0.08), np.array([1.0, 0.1, 0.15])
    t = -R @ C
    pts = []
    while len(pts) < n_plane + n_off:
        plane = len(pts) < n_plane
        x, y = rng.uniform(-3, 3), rng.uniform(-2.5, 2.5)
        z = 8 + 0.3 * x + 0.2 * y if plane else rng.uniform(4, 10)
        X = np.array([x, y, z]) if plane else np.array([x * z / 8, y * z / 8, z])
        a, b = K @ X, K @ (R @ X + t)
        a, b = a[:2] / a[2], b[:2] / b[2]
        if 0 < a[0] < 1000 and 0 < a[1] < 800 and 0 < b[0] < 1000 and 0 < b[1] < 800:
            pts.append((a, b, plane))
    t1 = np.array([p[0] for p in pts])
    t2 = np.array([p[1] for p in pts])
    on_plane = np.array([p[2] for p in pts])
    p1 = np.r_[t1 + sigma * rng.standard_normal(t1.shape), rng.uniform([0, 0], [1000, 800],
                                                                       (n_out, 2))]
    p2 = np.r_[t2 + sigma * rng.standard_normal(t2.shape), rng.uniform([0, 0], [1000, 800],
                                                                       (n_out, 2))]
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    F = np.linalg.inv(K).T @ tx @ R @ np.linalg.inv(K)
    return p1, p2, t1, t2, on_plane, F / np.linalg.norm(F), R, t / np.linalg.norm(t)


def sampson(F, a, b):
    ah, bh = np.c_[a, np.ones(len(a))], np.c_[b, np.ones(len(b))]
    fa, fb = ah @ F.T, bh @ F
    e = np.sum(bh * fa, axis=1)
    return np.abs(e) / np.sqrt(fa[:, 0]**2 + fa[:, 1]**2 + fb[:, 0]**2 + fb[:, 1]**2)


def test_fundamental_robust_general_scene():
    rng = np.random.default_rng(1)
    p1, p2, t1, t2, _, F_true, _, _ = scene(rng, 0, 200, 100)
    F, mask, (trials, n_inliers, rms) = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=3,
                                                               full_output=True)
    assert F.shape == (3, 3) and mask.shape == (300,) and mask.dtype == bool
    assert abs(np.linalg.norm(F) - 1) < 1e-12
    assert np.linalg.svd(F, compute_uv=False)[2] < 1e-12
    # the noise-free matches within a fraction of the noise (sigma 0.5 px) of F
    assert np.sqrt(np.mean(sampson(F, t1, t2)**2)) < 0.25
    assert mask[:200].mean() > 0.9 and mask[200:].mean() < 0.05
    assert n_inliers == mask.sum() and 1 <= trials <= 2000 and 0 < rms < 1
    F2, mask2 = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=3)
    assert np.array_equal(F, F2) and np.array_equal(mask, mask2)


def test_fundamental_robust_with_qualities():
    """PROSAC order from qualities: informative ones (the true matches first) need fewer
    samples than uniform sampling and give F as accurate; a NaN quality is refused."""
    rng = np.random.default_rng(2)
    p1, p2, t1, t2, _, _, _, _ = scene(rng, 0, 120, 180)
    quality = np.r_[rng.uniform(1, 2, 120), rng.uniform(0, 1.5, 180)]
    F, mask, (trials, _, _) = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=0,
                                                     quality=quality, full_output=True)
    _, _, (trials_uniform, _, _) = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=0,
                                                          full_output=True)
    assert trials < trials_uniform
    assert np.sqrt(np.mean(sampson(F, t1, t2)**2)) < 0.25
    assert mask[:120].mean() > 0.9 and mask[120:].mean() < 0.05
    quality[5] = np.nan
    with pytest.raises(tvg.TvgError):
        tvg.fundamental_robust(p1, p2, threshold=1.0, quality=quality)


def test_fundamental_robust_threshold_none_is_the_c_default():
    # None leaves tvg_robust_options_init's threshold (3 px): the same call as threshold=3.0
    rng = np.random.default_rng(4)
    p1, p2, _, _, _, _, _, _ = scene(rng, 0, 200, 100)
    F, mask = tvg.fundamental_robust(p1, p2, seed=5)
    F3, mask3 = tvg.fundamental_robust(p1, p2, threshold=3.0, seed=5)
    F1, mask1 = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=5)
    assert np.array_equal(F, F3) and np.array_equal(mask, mask3)
    assert mask.sum() > mask1.sum()


def test_fundamental_robust_dominant_plane_is_right_or_refused():
    rng = np.random.default_rng(2)
    p1, p2, t1, t2, on_plane, _, _, _ = scene(rng, 240, 60, 100)
    try:
        F, mask = tvg.fundamental_robust(p1, p2, threshold=1.0, seed=0)
    except tvg.TvgError as e:
        assert e.status == tvg.Status.EDEGENERATE
        return
    off = ~on_plane
    assert np.sqrt(np.mean(sampson(F, t1[off], t2[off])**2)) < 0.5


def test_fundamental_robust_planar_scene_is_degenerate():
    rng = np.random.default_rng(3)
    p1, p2, *_ = scene(rng, 300, 0, 50)
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental_robust(p1, p2, threshold=1.0)
    assert e.value.status == tvg.Status.EDEGENERATE


def test_fundamental_robust_bad_input():
    rng = np.random.default_rng(4)
    p1, p2, *_ = scene(rng, 0, 50, 0)
    with pytest.raises(tvg.TvgError) as e:
        tvg.fundamental_robust(p1[:7], p2[:7])
    assert e.value.status == tvg.Status.EINVAL
    with pytest.raises(ValueError):
        tvg.fundamental_robust(p1, p2[:10])
    with pytest.raises(tvg.TvgError):
        tvg.fundamental_robust(p1, p2, threshold=0)
    q = p1.copy()
    q[3, 1] = np.nan
    with pytest.raises(tvg.TvgError):
        tvg.fundamental_robust(q, p2)


def test_relative_pose_noise_free():
    rng = np.random.default_rng(5)
    _, _, t1, t2, _, F, R_true, t_true = scene(rng, 0, 40, 0)
    E, R, t, n_front = tvg.relative_pose(F, K, K, t1, t2, full_output=True)
    assert n_front == 40
    assert np.max(np.abs(R - R_true)) < 1e-9 and np.max(np.abs(t - t_true)) < 1e-9
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    assert np.max(np.abs(E - tx @ R / np.sqrt(2))) < 1e-15
    # the cameras triangulate the matches in front of both
    P1, P2 = K @ np.c_[np.eye(3), np.zeros(3)], K @ np.c_[R, t]
    X = tvg.triangulate(P1, P2, t1, t2)
    assert np.all(X[:, 2] * X[:, 3] > 0) and np.all((X @ P2.T)[:, 2] * X[:, 3] > 0)


def test_relative_pose_bad_input():
    rng = np.random.default_rng(6)
    _, _, t1, t2, _, F, _, _ = scene(rng, 0, 20, 0)
    with pytest.raises(ValueError):
        tvg.relative_pose(F[:2], K, K, t1, t2)
    with pytest.raises(tvg.TvgError) as e:
        tvg.relative_pose(F, np.zeros((3, 3)), K, t1, t2)
    assert e.value.status == tvg.Status.EINVAL
    with pytest.raises(tvg.TvgError) as e:
        tvg.relative_pose(F, K, K, t1[:0], t2[:0])
    assert e.value.status == tvg.Status.EINVAL
