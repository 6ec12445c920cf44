"""Shared fixtures: the repository, the idcal executable (for parity with the CLI), and outputs
of the CLI on the shipped UR10 data, made once per session."""
import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
UR10 = ROOT / "data" / "ur10" / "ur10_laser_tracker.csv"


def cli_path():
    path = os.environ.get("IDCAL_CLI") or str(ROOT / "build" / "idcal")
    if not os.path.exists(path):
        pytest.skip(f"the idcal executable is not at {path} (set IDCAL_CLI)")
    return path


def run_cli(*args, cwd=ROOT):
    """Runs `idcal ARGS`; returns the completed process (stdout and stderr as text)."""
    return subprocess.run([cli_path(), *map(str, args)], cwd=cwd, capture_output=True, text=True)


def read_table(path):
    """A CSV as (header, rows of strings)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def column(path, name):
    header, rows = read_table(path)
    k = header.index(name)
    return np.array([float(r[k]) if r[k] != "" else np.nan for r in rows])


@pytest.fixture(scope="session")
def cli_calibration(tmp_path_factory):
    """`idcal calibrate` (MCPC) on the first 42 UR10 poses, tested on the other 18."""
    import idcal
    work = tmp_path_factory.mktemp("calibrate")
    poses = idcal.load_poses(UR10)
    train, test = work / "train.csv", work / "test.csv"
    train.write_text(poses.subset(list(range(42))).to_csv())
    test.write_text(poses.subset(list(range(42, 60))).to_csv())
    out = work / "out"
    r = run_cli("calibrate", "--train", train, "--test", test, "--model", "mcpc", "--out", out)
    assert r.returncode == 0, r.stderr
    return {"dir": out, "train": train, "test": test, "stdout": r.stdout}


@pytest.fixture(scope="session")
def cli_bundle(tmp_path_factory):
    """`idcal fit configs/ur10_paper.yaml` (MCPC + GBDT with ID-DE) on the 60 UR10 poses."""
    out = tmp_path_factory.mktemp("bundle") / "paper"
    r = run_cli("fit", "configs/ur10_paper.yaml", "--out", out)
    assert r.returncode == 0, r.stderr
    return out
