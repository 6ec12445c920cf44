"""Pose tables and robot descriptions: idcal.load_poses, Poses, Robot."""
import numpy as np
import pytest

import idcal
from conftest import ROOT, UR10, read_table, run_cli


def test_load_poses_reads_the_csv_numbers_as_views():
    poses = idcal.load_poses(UR10)
    header, rows = read_table(UR10)
    table = np.array([[float(v) for v in r] for r in rows])
    assert len(poses) == poses.num_poses == 60 and poses.num_joints == 6
    np.testing.assert_array_equal(poses.q, table[:, 1:7])
    np.testing.assert_array_equal(poses.measured, table[:, 7:10])
    np.testing.assert_array_equal(poses.ids, table[:, 0].astype(np.int64))
    np.testing.assert_array_equal(poses.residual, table[:, header.index("residual_x"):][:, :3])
    assert poses.lines[0] == 2 and poses.source == str(UR10)
    # Views of the C++ data: float64, read-only, no copy on each access.
    q = poses.q
    assert q.dtype == np.float64 and not q.flags.writeable
    assert np.shares_memory(q, poses.q)
    with pytest.raises(ValueError):
        q[0, 0] = 1.0


def test_arrays_and_frames_round_trip_through_the_pose_csv():
    poses = idcal.load_poses(UR10)
    again = idcal.poses_from_arrays(poses.q, poses.measured, ids=poses.ids,
                                    extra={"temperature": np.linspace(20, 21, 60)})
    np.testing.assert_array_equal(again.q, poses.q)
    np.testing.assert_array_equal(again.measured, poses.measured)
    np.testing.assert_array_equal(again.extra["temperature"], np.linspace(20, 21, 60))
    text = poses.to_csv()
    parsed = idcal._idcal._parse_poses_csv(text, "text")
    np.testing.assert_array_equal(parsed.q, poses.q)
    np.testing.assert_array_equal(parsed.residual, poses.residual)
    sub = poses.subset([3, 1])
    np.testing.assert_array_equal(sub.ids, poses.ids[[3, 1]])
    with pytest.raises(IndexError):
        poses.subset([60])


def test_dataframes_are_accepted_where_a_table_is_expected():
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(UR10, float_precision="round_trip")
    poses = idcal.poses_from_frame(frame)
    np.testing.assert_array_equal(poses.q, idcal.load_poses(UR10).q)
    result = idcal.calibrate(frame, model="dh")
    assert result.usable


def test_frames_do_not_go_through_csv_text():
    """Issue 30: a text cell could add a pose ("x\\n999,<q>,<meas>,x" made 60 rows 61 poses) and
    a comma in a text column failed without naming the column."""
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(UR10, float_precision="round_trip")
    row = ",".join(str(v) for v in frame.iloc[0][["q1", "q2", "q3", "q4", "q5", "q6", "meas_x",
                                                     "meas_y", "meas_z"]])
    frame["note"] = ["x\n999," + row + ",x"] + ["a, b"] * 59
    poses = idcal.poses_from_frame(frame)
    assert poses.q.shape == (60, 6)
    assert 999 not in poses.ids
    np.testing.assert_array_equal(poses.q, idcal.load_poses(UR10).q)
    # A joint column of text is refused naming it and its dtype.
    bad = frame.copy()
    bad["q3"] = bad["q3"].astype(str)
    with pytest.raises(idcal.InputError) as e:
        idcal.poses_from_frame(bad)
    assert e.value.field == "q3" and "object" in str(e.value)
    # Extra column names that no pose CSV can hold are refused, not split.
    with pytest.raises(idcal.InputError, match="a comma in a column name"):
        idcal.poses_from_arrays(poses.q, poses.measured, extra={"t,x": np.ones(60)})
    with pytest.raises(idcal.InputError, match="control character"):
        idcal.poses_from_arrays(poses.q, poses.measured, extra={"t\n1": np.ones(60)})


def test_bad_tables_raise_input_errors_with_the_loaders_messages(tmp_path):
    with pytest.raises(idcal.InputError) as e:
        idcal.load_poses(tmp_path / "missing.csv")
    assert e.value.file == str(tmp_path / "missing.csv") and e.value.line == 0
    q = np.zeros((3, 6))
    with pytest.raises(idcal.InputError, match="duplicate id 1"):
        idcal.poses_from_arrays(q, np.zeros((3, 3)), ids=[1, 2, 1])
    with pytest.raises(idcal.InputError, match="expected \\(3, 3\\)"):
        idcal.poses_from_arrays(q, np.zeros((3, 2)))
    measured = np.zeros((3, 3))
    measured[1, 1] = np.nan
    with pytest.raises(idcal.InputError) as e:
        idcal.poses_from_arrays(q, measured)
    assert e.value.field == "meas_y" and e.value.line == 3
    assert isinstance(e.value, ValueError)


def test_errors_carry_the_message_the_cli_prints(tmp_path):
    bad = ROOT / "tests" / "data_files" / "missing_meas_z.csv"
    with pytest.raises(idcal.InputError) as e:
        idcal.load_poses(bad)
    assert e.value.line == 1 and e.value.field == "meas_z"
    assert e.value.message == "missing required column"
    r = run_cli("calibrate", "--train", bad, "--model", "mcpc", "--out", tmp_path / "x")
    assert r.returncode == 2 and r.stderr == f"idcal: error: {e.value}\n"


def test_a_dialect_reads_what_idcal_import_converts(tmp_path):
    dialect = ROOT / "configs" / "data" / "landgraf2021.yaml"
    raw = ROOT / "data" / "landgraf2021" / "Series_D" / "measurements_grid.csv"
    if not raw.exists():
        raw = next((ROOT / "data" / "landgraf2021").glob("*/*.csv"))
    out = tmp_path / "poses.csv"
    r = run_cli("import", "--dialect", dialect, "--in", raw, "--out", out)
    assert r.returncode == 0, r.stderr
    direct = idcal.load_poses(raw, dialect=dialect)
    converted = idcal.load_poses(out)
    np.testing.assert_array_equal(direct.q, converted.q)
    np.testing.assert_array_equal(direct.measured, converted.measured)
    # Quaternions are normalised on reading, so reading the normalised ones again may move
    # them by an ulp.
    np.testing.assert_allclose(direct.orientation, converted.orientation, rtol=0, atol=4e-16)
    assert direct.num_poses > 1000


def test_robots_from_presets_files_and_urdf_match_the_cli(tmp_path):
    ur10 = idcal.Robot.preset("ur10")
    assert "ur10" in idcal.Robot.presets() and ur10.num_joints == 6
    from_file = idcal.Robot.from_yaml(ROOT / "robots" / "ur10.yaml")
    np.testing.assert_array_equal(from_file.d, ur10.d)
    np.testing.assert_array_equal(from_file.alpha, ur10.alpha)
    r = run_cli("robot", "--show", "ur10")
    assert r.returncode == 0 and r.stdout == ur10.to_yaml()
    urdf = ROOT / "tests" / "data_files" / "urdf" / "ur5e.urdf"
    robot = idcal.Robot.from_urdf(urdf, "base_link", "tool0")
    r = run_cli("robot", "--show", urdf)
    assert r.returncode == 0 and r.stdout == robot.to_yaml()
    path = tmp_path / "copy.yaml"
    path.write_text(robot.to_yaml())
    copy = idcal.Robot.from_yaml(path)
    assert copy.to_yaml() == robot.to_yaml() and copy.joint_names == robot.joint_names
    with pytest.raises(idcal.InputError, match="ur10e"):
        idcal.Robot.preset("ur11")
    with pytest.raises(idcal.InputError, match="no_such_link"):
        idcal.Robot.from_urdf(str(urdf), "base_link", "no_such_link")
