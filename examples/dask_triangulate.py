#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Millions of correspondences corrected and triangulated in blocks: one process, threads, or
Dask workers (a LocalCluster by default, any Dask cluster with --scheduler), with identical
results.

    python3 examples/dask_triangulate.py                    # 2e6 points, 2 local workers
    python3 examples/dask_triangulate.py --scheduler tcp://host:8786 -n 50000000
    python3 examples/dask_triangulate.py -n 20000 --block 2000 --check    # make dask-check

Each block is made where it is processed: load_block(i) draws block i of a synthetic two-camera
scene from its own seed, as a real job would read block i from storage, so that only block
numbers travel to the workers and (n, 4) results travel back. Every block is corrected to the
exact minimum of the reprojection error (tvg.correct_matches) and triangulated (tvg.triangulate):
tvg is reentrant and ctypes releases the GIL, so threads run blocks in parallel too.

Results do not depend on the partition because f0 is fixed (F0 below): with f0=None tvg chooses
f0 from the points of each call, so that another block size would change the last bits.
"""
import argparse
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import tvg

# Two 1920x1080 cameras 1.2 units apart, looking at points 6-14 units away.
WIDTH, HEIGHT, FOCAL = 1920.0, 1080.0, 1500.0
F0 = 1920.0  # fixed f0 (the image width): results independent of the block partition
SIGMA = 1.0  # pixel noise
SEED = 2024


def cameras():
    """P1, P2 (3, 4) and F (3, 3) of the scene."""
    K = np.array([[FOCAL, 0, WIDTH / 2], [0, FOCAL, HEIGHT / 2], [0, 0, 1]])
    a = np.radians(-5.0)
    R = np.array([[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]])
    C = np.array([1.2, 0.1, 0.2])
    P1 = np.c_[K, np.zeros(3)]
    P2 = K @ R @ np.c_[np.eye(3), -C]
    return P1, P2, tvg.fundamental_from_cameras(P1, P2)


def load_block(i, block, n, P1, P2):
    """Block i (at most `block` of the n points): noisy projections p1, p2, float64 (m, 2) px."""
    m = min(block, n - i * block)
    rng = np.random.default_rng([SEED, i])
    X = np.c_[rng.uniform(-4, 4, m), rng.uniform(-2.5, 2.5, m), rng.uniform(6, 14, m), np.ones(m)]
    x1, x2 = X @ P1.T, X @ P2.T
    p1 = x1[:, :2] / x1[:, 2:] + rng.normal(0, SIGMA, (m, 2))
    p2 = x2[:, :2] / x2[:, 2:] + rng.normal(0, SIGMA, (m, 2))
    return p1, p2


def run_block(i, block, n, f0=F0):
    """Block i corrected and triangulated: X (m, 4) homogeneous, sq_err (m,) px^2."""
    P1, P2, F = cameras()
    p1, p2 = load_block(i, block, n, P1, P2)
    q1, q2, sq_err = tvg.correct_matches(F, p1, p2, f0=f0)
    X = tvg.triangulate(P1, P2, q1, q2, method="dlt")  # exact: q1, q2 satisfy the constraint
    return X, sq_err


def blocks_of(n, block):
    return range((n + block - 1) // block)


def serial(n, block, f0):
    return [run_block(i, block, n, f0) for i in blocks_of(n, block)]


def threads(n, block, f0, k):
    with ThreadPoolExecutor(max_workers=k) as pool:
        return list(pool.map(lambda i: run_block(i, block, n, f0), blocks_of(n, block)))


def with_dask(client, n, block, f0):
    futures = client.map(run_block, list(blocks_of(n, block)), block=block, n=n, f0=f0,
                         pure=False)
    return client.gather(futures)


def whole(n, block, f0):
    """Everything in one call per function: the reference for the blockwise runs."""
    P1, P2, F = cameras()
    parts = [load_block(i, block, n, P1, P2) for i in blocks_of(n, block)]
    p1, p2 = np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    q1, q2, sq_err = tvg.correct_matches(F, p1, p2, f0=f0)
    return [(tvg.triangulate(P1, P2, q1, q2, method="dlt"), sq_err)]


def joined(results):
    return (np.concatenate([r[0] for r in results]), np.concatenate([r[1] for r in results]))


def run(fn, reference=None):
    """(seconds, results, bit-identical to reference or None)."""
    t = time.perf_counter()
    X, e = joined(fn())
    dt = time.perf_counter() - t
    same = None if reference is None else (np.array_equal(X, reference[0])
                                           and np.array_equal(e, reference[1]))
    return dt, (X, e), same


def report(label, times, n, rms, same):
    dt = float(np.median(times))
    print("%-22s %8.3f s  %7.1f ns/point  RMS displacement %.4f px%s"
          % (label, dt, 1e9 * dt / n, rms,
             "" if same is None else ", bit-identical" if same else ", DIFFERENT"), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=2_000_000, help="correspondences (default 2e6)")
    ap.add_argument("--block", type=int, default=100_000, help="points per block (default 1e5)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                    help="threads of the threaded run (default: the CPU count)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: start a "
                    "LocalCluster); its workers need numpy and tvg")
    ap.add_argument("--no-dask", action="store_true", help="one process and threads only")
    ap.add_argument("--f0", type=float, default=F0, help="f0 of the correction, pixels (default "
                    "%g); 0: automatic, which makes the last bits depend on the blocks" % F0)
    ap.add_argument("--rounds", type=int, default=1, help="timing rounds (median; default 1)")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every run is "
                    "bit-identical to the single call")
    args = ap.parse_args(argv)
    print("%d correspondences, blocks of %d, f0 = %s, tvg %s; median of %d interleaved rounds"
          % (args.n, args.block, args.f0 or "automatic", tvg.version(), args.rounds))
    f0 = args.f0 or None
    runs = {"one call": lambda: whole(args.n, args.block, f0),
            "blocks, one thread": lambda: serial(args.n, args.block, f0),
            "blocks, %d threads" % args.threads:
                lambda: threads(args.n, args.block, f0, args.threads)}
    client = cluster = None
    if not args.no_dask:
        from dask.distributed import Client, LocalCluster
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        client.run(lambda: __import__("tvg").version())  # import tvg on every worker first
        workers = len(client.scheduler_info()["workers"])
        runs["Dask, %d workers" % workers] = lambda: with_dask(client, args.n, args.block, f0)
    times = {label: [] for label in runs}
    same = {label: True for label in runs}
    ref = rms = None
    try:
        for _ in range(args.rounds):
            for label, fn in runs.items():
                dt, res, ok = run(fn, ref)
                if ref is None:
                    ref, rms = res, float(np.sqrt(res[1].mean() / 2))
                times[label].append(dt)
                same[label] &= ok is not False
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    for label in runs:
        report(label, times[label], args.n, rms, None if label == "one call" else same[label])
    ok = all(same.values())
    if args.check and not ok:
        print("dask_triangulate: results differ from the single call", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
