"""The example script runs and says what it did."""
import os
import subprocess
import sys

from conftest import ROOT


def test_the_example_runs(tmp_path):
    import idcal
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(idcal.__file__)))
    script = ROOT / "examples" / "python" / "calibrate_and_compensate.py"
    r = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)], env=env, cwd=tmp_path,
                       capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr
    out = r.stdout
    assert "MCPC:" in out and "calibrated kinematics" in out and "+ ID-GBDT residual" in out
    assert "compensate target" in out and ": ok," in out
