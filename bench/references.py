#!/usr/bin/env python3
"""scipy / scikit-learn timings of the work idcal's benchmarks do, on the same machine.

Prints one JSON object: {"name": seconds, ...} (medians), or {"skipped": reason} when numpy,
scipy or scikit-learn is missing. Used by scripts/bench_ratios.sh; run by hand:
    python3 bench/references.py [--repeats N] [--only NAME[,NAME]]

What each reference does (single-threaded, as idcal's single-thread figures):
  calibrate_dh_60      scipy.optimize.least_squares(method="lm", default 2-point Jacobian) of
                       idcal's "dh" model of the UR10 (base correction, theta, d, a, alpha per
                       joint, tool point: 33 parameters, 25 identifiable; LM's damping copes)
                       on the 60 shipped poses, from the nominal parameters.
  gbdt_fit_42          GradientBoostingRegressor() defaults, one model per axis, 42 rows.
  gbdt_fit_107         the same on 42 rows + 65 ID-DE virtual rows (mu = 0.99), weighted.
  paper_mode_run       the whole process `python3 references.py --paper-mode-run` (start-up and
                       imports included): 30 random 42/18 splits of the data set's residual
                       columns, GBDT per axis without and with ID-DE (65 virtual rows,
                       mu = 0.99), test errors per split written to a CSV. idcal's run of
                       bench/configs/paper_mode_gbdt.yaml does this and also writes its tables
                       and figures.
ID-DE follows ../shared/PAPER.md as summarised in the fixtures' README: normal membership,
Sigma = sum (v - mean)^2 / (m (m - 1)), skew by counts below/above the mean, shift
sqrt(-2 Sigma ln mu); the 65 of the 2m candidates are drawn at random (a timing reference: the
work per fit is the same as idcal's, the virtual rows need not be identical).
"""
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "ur10", "ur10_laser_tracker.csv")


def load():
    import numpy as np
    table = np.genfromtxt(DATA, delimiter=",", names=True)
    q = np.column_stack([table["q%d" % i] for i in range(1, 7)])
    meas = np.column_stack([table["meas_" + c] for c in "xyz"])
    residual = np.column_stack([table["residual_" + c] for c in "xyz"])
    return q, meas, residual


def rot(axis, angle):
    import numpy as np
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def dh_positions(theta, q):
    """Base Trans(t) Rz Ry Rx (theta[0:6]), the UR10 DH chain Rz(q + t) Tz(d) Tx(a) Rx(alpha)
    per joint (theta[6:30]), then the tool point (theta[30:33]): idcal's "dh" model."""
    import numpy as np
    m = q.shape[0]
    base = rot(2, theta[5]) @ rot(1, theta[4]) @ rot(0, theta[3])
    R = np.tile(base, (m, 1, 1))
    p = np.tile(theta[0:3], (m, 1))
    theta = theta[6:]
    for i in range(6):
        t, d, a, al = theta[4 * i:4 * i + 4]
        ang = q[:, i] + t
        c, s = np.cos(ang), np.sin(ang)
        ca, sa = np.cos(al), np.sin(al)
        L = np.zeros((m, 3, 3))
        L[:, 0, 0], L[:, 0, 1], L[:, 0, 2] = c, -s * ca, s * sa
        L[:, 1, 0], L[:, 1, 1], L[:, 1, 2] = s, c * ca, -c * sa
        L[:, 2, 1], L[:, 2, 2] = sa, ca
        offset = np.column_stack([a * c, a * s, np.full(m, d)])
        p = p + np.einsum("mij,mj->mi", R, offset)
        R = np.einsum("mij,mjk->mik", R, L)
    return p + np.einsum("mij,j->mi", R, theta[24:27])


def calibrate_dh(q, meas):
    import numpy as np
    from scipy.optimize import least_squares
    d = [127.3, 0, 0, 163.941, 115.7, 92.2]
    a = [0, -612.0, -572.3, 0, 0, 0]
    alpha = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]
    x0 = []
    for i in range(6):
        x0 += [0.0, d[i], a[i], alpha[i]]
    x0 = np.array([0.0] * 6 + x0 + [-122.5, 0.0, 87.0])
    fun = lambda x: (dh_positions(x, q) - meas).ravel()
    return least_squares(fun, x0, method="lm")


def enhance(X, Y, mu, samples, rng):
    """ID-DE candidates (normal membership, count skew) of the rows [X Y]; `samples` of them."""
    import numpy as np
    V = np.hstack([X, Y])
    m = V.shape[0]
    mean = V.mean(axis=0)
    sigma = ((V - mean) ** 2).sum(axis=0) / (m * (m - 1))
    below = (V < mean).sum(axis=0).astype(float)
    above = (V > mean).sum(axis=0).astype(float)
    skew_lower, skew_upper = below / (below + above), above / (below + above)
    shift = np.sqrt(-2.0 * sigma * np.log(mu))
    candidates = np.vstack([V - skew_lower * shift, V + skew_upper * shift])
    chosen = candidates[rng.permutation(2 * m)[:samples]]
    d = X.shape[1]
    Xe = np.vstack([X, chosen[:, :d]])
    Ye = np.vstack([Y, chosen[:, d:]])
    w = np.concatenate([np.ones(m), np.full(samples, mu)])
    return Xe, Ye, w


def fit_gbdt(X, Y, w=None):
    from sklearn.ensemble import GradientBoostingRegressor
    return [GradientBoostingRegressor(random_state=0).fit(X, Y[:, k], sample_weight=w)
            for k in range(Y.shape[1])]


def paper_mode_run(out_csv):
    import numpy as np
    q, _, residual = load()
    rng = np.random.RandomState(0)
    rows = []
    for split in range(30):
        order = rng.permutation(q.shape[0])
        train, test = order[:42], order[42:]
        for enhanced in (False, True):
            X, Y, w = q[train], residual[train], None
            if enhanced:
                X, Y, w = enhance(X, Y, 0.99, 65, rng)
            models = fit_gbdt(X, Y, w)
            pred = np.column_stack([mdl.predict(q[test]) for mdl in models])
            err = np.linalg.norm(residual[test] - pred, axis=1)
            rows.append((split, int(enhanced), err.mean(), err.max()))
    with open(out_csv, "w") as f:
        f.write("split,enhanced,mean_mm,max_mm\n")
        for r in rows:
            f.write("%d,%d,%.9g,%.9g\n" % r)


def median_seconds(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    return times[len(times) // 2]


def main(argv):
    if "--paper-mode-run" in argv:
        paper_mode_run(argv[argv.index("--paper-mode-run") + 1])
        return 0
    repeats = int(argv[argv.index("--repeats") + 1]) if "--repeats" in argv else 11
    only = argv[argv.index("--only") + 1].split(",") if "--only" in argv else None
    try:
        import numpy as np
        import scipy
        import sklearn
    except ImportError as e:
        print(json.dumps({"skipped": "Python reference not run: %s" % e}))
        return 0
    q, meas, residual = load()
    X42, Y42 = q[:42], residual[:42]
    Xe, Ye, we = enhance(X42, Y42, 0.99, 65, np.random.RandomState(0))
    cases = {
        "calibrate_dh_60": lambda: calibrate_dh(q, meas),
        "gbdt_fit_42": lambda: fit_gbdt(X42, Y42),
        "gbdt_fit_107": lambda: fit_gbdt(Xe, Ye, we),
        "paper_mode_run": lambda: subprocess.run(
            [sys.executable, os.path.abspath(__file__), "--paper-mode-run", os.devnull],
            check=True),
    }
    result = {"versions": {"numpy": np.__version__, "scipy": scipy.__version__,
                           "sklearn": sklearn.__version__}}
    fit = calibrate_dh(q, meas)
    result["calibrate_dh_60_mean_mm"] = float(
        np.linalg.norm(dh_positions(fit.x, q) - meas, axis=1).mean())
    result["calibrate_dh_60_evaluations"] = int(fit.nfev)
    for name, fn in cases.items():
        if only is not None and name not in only:
            continue
        reps = max(3, repeats // 4) if name == "paper_mode_run" else repeats
        result[name] = median_seconds(fn, reps)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    sys.exit(main(sys.argv[1:]))
