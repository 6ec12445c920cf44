#!/usr/bin/env python3
"""idcal from Python on the shipped UR10 data: calibrate, learn the residual, compensate.

    PYTHONPATH=build/python python3 examples/python/calibrate_and_compensate.py [--out DIR]

1. MCPC calibration on 42 random poses, tested on the other 18;
2. the residual left after it learnt by GBDT on an ID-DE-enhanced training set (and, when
   scikit-learn is installed, the same with scikit-learn's GradientBoostingRegressor);
3. a model of the same pipeline fitted on the training poses, asked for the joint command that
   reaches a held-out pose's measured point (from the nearest training pose, and from the joints
   the robot reached that point with);
4. a figure of the test errors (matplotlib, when installed) in DIR.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

import idcal

ROOT = pathlib.Path(__file__).resolve().parents[2]


def errors(measured, predicted):
    e = np.linalg.norm(measured - predicted, axis=1)
    return f"mean {e.mean():.3f} mm, max {e.max():.3f} mm"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None, help="directory for the figure")
    args = parser.parse_args()

    poses = idcal.load_poses(ROOT / "data" / "ur10" / "ur10_laser_tracker.csv")
    order = np.random.default_rng(0).permutation(len(poses))
    train, test = poses.subset(order[:42].tolist()), poses.subset(order[42:].tolist())
    print(f"{poses}: {len(train)} training, {len(test)} test poses")

    # 1. Geometric calibration.
    start = time.perf_counter()
    calibration = idcal.calibrate(train, model="mcpc", robot="ur10")
    wall = time.perf_counter() - start
    ident = calibration.identifiability
    print(f"MCPC: {calibration.iterations} iterations, solver {calibration.seconds * 1e3:.1f} ms "
          f"(call {wall * 1e3:.1f} ms); {ident['free']} of {ident['parameters']} parameters free")
    nominal = calibration.nominal_positions(test)
    geometric = calibration.positions(test.q)
    print(f"  test, nominal kinematics:    {errors(test.measured, nominal)}")
    print(f"  test, calibrated kinematics: {errors(test.measured, geometric)}")

    # 2. The residual, learnt from the joint angles on an ID-DE-enhanced training set.
    residuals = calibration.residuals()
    learner = idcal.IDDERegressor(idcal.GBDTRegressor(n_estimators=100, max_depth=3),
                                  mu=[0.99], samples=65, seed=0).fit(train.q, residuals)
    compensated = geometric + learner.predict(test.q)
    print(f"  test, + ID-GBDT residual:    {errors(test.measured, compensated)} "
          f"({learner.n_training_rows_} training rows)")
    try:
        from sklearn.ensemble import GradientBoostingRegressor
        from sklearn.multioutput import MultiOutputRegressor
        ref = idcal.IDDERegressor(MultiOutputRegressor(GradientBoostingRegressor(random_state=0)),
                                  mu=[0.99], samples=65, seed=0).fit(train.q, residuals)
        gap = np.abs(ref.predict(test.q) - learner.predict(test.q)).max()
        print(f"  scikit-learn's GBDT on the same enhanced set: largest difference {gap:.2e} mm")
    except ImportError:
        print("  (scikit-learn not installed: no comparison)")

    # 3. The whole pipeline as a model on the robot: which command reaches a wanted point?
    model = idcal.CompensationModel.fit(ROOT / "configs" / "ur10_paper.yaml", poses=train)
    target = test.measured[:1]
    result = model.compensate(target)  # seeded with the nearest training pose
    print(f"compensate target {np.round(target[0], 3).tolist()} mm: {result['status'][0]}, "
          f"predicted error {result['error_mm'][0]:.2e} mm after {result['iterations'][0]} rounds")
    print(f"  command q = {np.round(result['q'][0], 4).tolist()} rad")
    print(f"  send to a nominal controller: {np.round(result['nominal_target'][0], 3).tolist()} mm")
    # Position-only targets leave a 6-joint arm redundant: seeded with the joints the robot
    # reached this point with, the command should come out close to them.
    near = model.compensate(target, seeds=test.q[:1])
    gap = np.abs(near["q"][0] - test.q[0]).max()
    print(f"  seeded with the measured pose's joints: {near['status'][0]}, largest joint "
          f"difference to them {gap * 1e3:.3f} mrad")

    # 4. A figure, when matplotlib is there.
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib not installed: no figure)")
        return 0
    out = pathlib.Path(args.out or os.getcwd())
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for label, pred in (("nominal", nominal), ("calibrated", geometric), ("+ ID-GBDT", compensated)):
        ax.plot(np.linalg.norm(test.measured - pred, axis=1), marker="o", label=label)
    ax.set_xlabel("test pose")
    ax.set_ylabel("position error [mm]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "test_errors.png", dpi=120)
    print(f"wrote {out / 'test_errors.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
