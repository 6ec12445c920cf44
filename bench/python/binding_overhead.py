#!/usr/bin/env python3
"""What a call through the Python module costs on top of the C++ work it starts.

    PYTHONPATH=build/python python3 bench/python/binding_overhead.py [--repeats N]

Medians of N runs (default 21), single-threaded, on the shipped UR10 data:
  calibrate   idcal.calibrate (60 poses, MCPC) wall time against the solver time and the whole
              C++ Calibrate time it reports, and against `idcal calibrate` (a process: start-up,
              reading, writing three files);
  learners    GBDTRegressor.fit (3 axes, 42 rows) against scikit-learn's GradientBoostingRegressor
              (when installed), and predict of 1 row (the per-call overhead);
  bundle      CompensationModel.predict of 1 and of 1000 joint vectors.
Never part of the tests (timings are not checked anywhere).
"""
import argparse
import os
import pathlib
import re
import statistics
import subprocess
import tempfile
import time

import numpy as np

import idcal

ROOT = pathlib.Path(__file__).resolve().parents[2]
UR10 = ROOT / "data" / "ur10" / "ur10_laser_tracker.csv"


def median_ms(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--cli", default=os.environ.get("IDCAL_CLI", str(ROOT / "build" / "idcal")))
    args = parser.parse_args()
    n = args.repeats
    poses = idcal.load_poses(UR10)

    results = []
    solver, total = [], []

    def calibrate():
        r = idcal.calibrate(poses, model="mcpc")
        solver.append(r.seconds * 1e3)
        total.append(r.total_seconds * 1e3)
    wall = median_ms(calibrate, n)
    results.append(("idcal.calibrate, 60 poses, MCPC (wall)", wall))
    results.append(("  of which C++ Calibrate (reported total_seconds)", statistics.median(total)))
    results.append(("  of which the Ceres solve (reported seconds)", statistics.median(solver)))
    load = median_ms(lambda: idcal.load_poses(UR10), n)
    results.append(("idcal.load_poses, 60 poses", load))

    with tempfile.TemporaryDirectory() as tmp:
        cli_solver = []
        k = [0]

        def cli():
            k[0] += 1
            r = subprocess.run([args.cli, "calibrate", "--train", str(UR10), "--model", "mcpc",
                                "--out", f"{tmp}/c{k[0]}"], capture_output=True, text=True,
                               check=True)
            cli_solver.append(float(re.search(r"iterations, ([0-9.]+) ms", r.stdout).group(1)))
        results.append(("idcal calibrate (CLI process, wall)", median_ms(cli, n)))
        results.append(("  its reported solver time", statistics.median(cli_solver)))

    X, Y = poses.q[:42], poses.residual[:42]
    est = idcal.GBDTRegressor(n_estimators=100, max_depth=3)
    results.append(("GBDTRegressor.fit, 42 rows x 3 axes", median_ms(lambda: est.fit(X, Y), n)))
    try:
        from sklearn.ensemble import GradientBoostingRegressor

        def sk():
            for axis in range(3):
                GradientBoostingRegressor(random_state=0).fit(X, Y[:, axis])
        results.append(("scikit-learn GradientBoostingRegressor, 3 axes", median_ms(sk, n)))
    except ImportError:
        pass
    one = X[:1]
    results.append(("GBDTRegressor.predict, 1 row", median_ms(lambda: est.predict(one), n * 10)))

    model = idcal.CompensationModel.fit(ROOT / "configs" / "ur10_paper.yaml")
    q1000 = np.repeat(poses.q, 17, axis=0)[:1000]
    results.append(("CompensationModel.predict, 1 pose", median_ms(lambda: model.predict(poses.q[:1]), n * 10)))
    results.append(("CompensationModel.predict, 1000 poses", median_ms(lambda: model.predict(q1000), n)))

    width = max(len(name) for name, _ in results)
    print(f"| {'call'.ljust(width)} | median ms |")
    print(f"|{'-' * (width + 2)}|----------:|")
    for name, ms in results:
        print(f"| {name.ljust(width)} | {ms:9.3f} |")


if __name__ == "__main__":
    main()
