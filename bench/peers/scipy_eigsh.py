#!/usr/bin/python3
"""The peer of our eigen step (issue 11, target 2): SciPy's sparse shift-invert eigsh on the
K and M that `scole export-matrices` wrote, timed alone (the matrices already loaded).

    build/server/scole export-matrices --out /tmp/scole-mtx [SPEC.json]
    /usr/bin/python3 bench/peers/scipy_eigsh.py /tmp/scole-mtx [--count 20] [--repeat 20]

(Debian's python3, where python3-scipy installs.)

Prints one JSON line: the best and median wall and process CPU time of eigsh (ms) over the
repeats (CPU time is the fair figure on a loaded machine; ours is Google Benchmark's; each call
factorises K - sigma M, as ours does), and the largest relative difference between its
eigenvalues and ours (eigenvalues.txt, rigid-body zeros compared absolutely against the
stiffness scale). python3-scipy (Debian) is a bench-only dependency.
"""
import argparse
import json
import os
import statistics
import time

import numpy as np
import scipy
import scipy.io
import scipy.sparse.linalg as sla


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--shift", type=float, default=-0.1, help="(rad/s)^2, as ours (EigenOptions::shift)")
    ap.add_argument("--repeat", type=int, default=20)
    a = ap.parse_args()
    K = scipy.io.mmread(os.path.join(a.dir, "K.mtx")).tocsc()
    M = scipy.io.mmread(os.path.join(a.dir, "M.mtx")).tocsc()
    times, cpu = [], []
    vals = None
    for _ in range(a.repeat):
        t, c = time.perf_counter(), time.process_time()
        vals = sla.eigsh(K, k=a.count, M=M, sigma=a.shift, which="LM", return_eigenvectors=True)[0]
        times.append((time.perf_counter() - t) * 1e3)
        cpu.append((time.process_time() - c) * 1e3)
    vals = np.sort(vals)
    ours = np.loadtxt(os.path.join(a.dir, "eigenvalues.txt"))[: a.count]
    scale = abs(vals).max()
    rel = np.abs(vals - ours) / np.maximum(np.abs(ours), 1e-9 * scale)
    print(json.dumps({
        "dofs": K.shape[0], "count": a.count, "scipy": scipy.__version__,
        "eigsh_best_ms": round(min(times), 3), "eigsh_median_ms": round(statistics.median(times), 3),
        "eigsh_cpu_best_ms": round(min(cpu), 3), "eigsh_cpu_median_ms": round(statistics.median(cpu), 3),
        "max_rel_diff_vs_ours": float(rel.max()),
    }))


if __name__ == "__main__":
    main()
