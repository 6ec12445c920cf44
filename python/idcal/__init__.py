"""idcal from Python: calibration, residual learners, ID-DE, experiments and model bundles.

The numbers come from the same C++ code as the ``idcal`` command line (the module ``_idcal`` is
built from this project's libraries), so a calibration, a learner or an experiment run from
Python gives the same numbers as the CLI on the same data.

Arrays are NumPy float64: the arrays of a :class:`Poses` are read-only views of the C++ data (no
copy); inputs are converted once (``numpy.asarray(x, dtype=float64)``, no copy when they already
are) and copied into the C++ matrices; results are new arrays. pandas DataFrames are accepted
wherever a table is expected. Bad input raises :class:`InputError` (a ``ValueError``) with the
message the CLI prints, and its ``file``, ``line``, ``field`` and ``message``.
"""

import json
import os
import tempfile

import numpy as np

from . import _idcal
from ._idcal import InputError, Poses, Robot, CalibrationResult  # noqa: F401
from ._idcal import learner_names, describe_learner, describe_learner_briefly  # noqa: F401
from ._idcal import describe_diffusion, describe_pipeline  # noqa: F401
from ._estimators import declared_defaults  # noqa: F401
from ._estimators import (  # noqa: F401
    IdcalRegressor, IDDERegressor, make_learner, LEARNER_CLASSES,
    GBDTRegressor, XGBoostRegressor, RandomForestRegressor, BayesianRidgeRegressor,
    SGDRegressor, SVRRegressor, MLPRegressor, GPRRegressor, KernelRidgeRegressor,
    EnsembleRegressor, as_matrix,
)

__version__ = _idcal.__version__

__all__ = [
    "InputError", "Poses", "Robot", "Calibration", "CompensationModel", "ExperimentResult",
    "load_poses", "poses_from_arrays", "poses_from_frame", "calibrate", "diffuse",
    "run_experiment", "resolved_config", "learner_names", "describe_learner",
    "describe_diffusion", "make_learner", "IdcalRegressor", "IDDERegressor",
] + sorted(cls.__name__ for cls in LEARNER_CLASSES.values())


# --- poses ------------------------------------------------------------------------------------

def load_poses(path, dialect=None):
    """The poses of a pose table: idcal's pose CSV, or any layout with a data dialect (YAML)."""
    return _idcal._load_poses(os.fspath(path), os.fspath(dialect) if dialect else "")


def _poses_from_columns(names, columns, source):
    """Poses from named columns, read by the pose CSV's rules without going through CSV text:
    numeric columns as numbers, integer columns as integers, anything else as text (which a
    column with a role, such as q1 or meas_x, may not be)."""
    given = []
    for name, values in zip(names, columns):
        a = np.asarray(values)
        if a.ndim != 1:
            raise InputError(f"{source}: column '{name}' has shape {a.shape}, expected one value per row")
        if a.dtype.kind in "iu" and (a.size == 0 or (a.min() >= -2**63 and a.max() < 2**63)):
            given.append((name, "i", a.astype(np.int64).tolist(), str(a.dtype)))
        elif a.dtype.kind == "f":
            given.append((name, "f", a.astype(np.float64).tolist(), str(a.dtype)))
        else:
            given.append((name, "t", ["" if v is None else str(v) for v in a.tolist()], str(a.dtype)))
    return _idcal._poses_from_columns(given, source)


def poses_from_arrays(q, measured, ids=None, extra=None, source="<arrays>"):
    """Poses from joint angles q (m x n, rad) and measured points (m x 3, mm).

    ``ids`` default to 1..m; ``extra`` is a dict of further numeric columns (temperature, ...).
    The columns are read by the pose CSV reader's rules (unique integer ids, finite numbers,
    ...) without going through CSV text; in messages line k + 2 is row k.
    """
    q = as_matrix(q, "q")
    measured = as_matrix(measured, "measured")
    m = q.shape[0]
    if measured.shape != (m, 3):
        raise InputError(f"{source}: measured has shape {measured.shape}, expected ({m}, 3)")
    ids = np.arange(1, m + 1) if ids is None else np.asarray(ids)
    if ids.shape != (m,):
        raise InputError(f"{source}: ids has shape {ids.shape}, expected ({m},)")
    names = ["id"] + [f"q{j + 1}" for j in range(q.shape[1])] + ["meas_x", "meas_y", "meas_z"]
    columns = [ids] + [q[:, j] for j in range(q.shape[1])] + [measured[:, c] for c in range(3)]
    for name, values in (extra or {}).items():
        values = np.asarray(values, dtype=np.float64)
        if values.shape != (m,):
            raise InputError(f"{source}: extra column '{name}' has shape {values.shape}, expected ({m},)")
        names.append(str(name))
        columns.append(values)
    return _poses_from_columns(names, columns, source)


def poses_from_frame(frame, source="<DataFrame>"):
    """Poses from a pandas DataFrame with the pose CSV's columns (id, q1..qn, meas_x/y/z, ...)."""
    names = [str(c) for c in frame.columns]
    columns = [frame.iloc[:, k].to_numpy() for k in range(len(names))]
    return _poses_from_columns(names, columns, source)


def _as_poses(data):
    if isinstance(data, Poses):
        return data
    if isinstance(data, (str, os.PathLike)):
        return load_poses(data)
    if hasattr(data, "columns") and hasattr(data, "to_numpy"):
        return poses_from_frame(data)
    if isinstance(data, tuple) and len(data) == 2:
        return poses_from_arrays(*data)
    raise TypeError("expected idcal.Poses, a path, a pandas DataFrame or a (q, measured) tuple, "
                    f"got {type(data).__name__}")


# --- robots ---------------------------------------------------------------------------------

def _robot_from_yaml(path):
    """A robot file (YAML; robots/*.yaml shows the keys)."""
    return Robot._from_yaml(os.fspath(path))


def _robot_from_urdf(path, base="base_link", tip="tool0"):
    """The chain from link `base` to link `tip` of a URDF file, as a DH table."""
    return Robot._from_urdf(os.fspath(path), base, tip)


def _robot_load(name_or_path, base="base_link", tip="tool0"):
    """A preset name, a robot YAML file or a URDF file (as a config's calibration.robot)."""
    return Robot._load(os.fspath(name_or_path), base, tip)


Robot.from_yaml = staticmethod(_robot_from_yaml)
Robot.from_urdf = staticmethod(_robot_from_urdf)
Robot.load = staticmethod(_robot_load)


# --- calibration ------------------------------------------------------------------------------

class Parameter:
    """One parameter of a calibrated model."""

    __slots__ = ("name", "unit", "nominal", "value", "stddev", "fixed")

    def __init__(self, name, unit, nominal, value, stddev, fixed):
        self.name, self.unit, self.nominal = name, unit, nominal
        self.value, self.stddev, self.fixed = value, stddev, fixed

    @property
    def delta(self):
        return self.value - self.nominal

    def __repr__(self):
        state = "fixed" if self.fixed else f"+- {self.stddev:.3g}"
        return f"<{self.name} = {self.value:.6g} {self.unit} ({state})>"


class Calibration:
    """A geometric calibration (:func:`calibrate`): the parameters, the solver's outcome,
    the identifiability analysis, and the calibrated kinematics."""

    def __init__(self, result, poses):
        self._result = result
        self.poses = poses

    def __getattr__(self, name):  # model_name, values, stddev, fixed, usable, iterations, ...
        return getattr(self._result, name)

    @property
    def parameters(self):
        """Every parameter (name, unit, nominal, value, stddev, fixed) in the model's order."""
        r = self._result
        return [Parameter(*row) for row in zip(r.parameter_names, r.units, r.nominal.tolist(),
                                                r.values.tolist(), r.stddev.tolist(),
                                                r.fixed.tolist())]

    def parameter_table(self):
        """The parameters as a pandas DataFrame (pandas needed)."""
        import pandas as pd
        r = self._result
        return pd.DataFrame({"name": r.parameter_names, "unit": r.units, "nominal": r.nominal,
                             "value": r.values, "delta": r.values - r.nominal,
                             "stddev": r.stddev, "fixed": r.fixed})

    @property
    def identifiability(self):
        """rank, free and fixed parameters, condition number, observability indices O1-O4 and
        the singular values (as in calibrate's metrics.json)."""
        return json.loads(self._result._identifiability_json())

    @property
    def outliers(self):
        return json.loads(self._result._outliers_json())

    @property
    def registration(self):
        text = self._result._registration_json()
        return None if text is None else json.loads(text)

    def positions(self, q):
        """Calibrated positions [mm, base frame] of joint vectors q (m x n, rad)."""
        return self._result.positions(as_matrix(q, "q"))

    def residuals(self, poses=None):
        """measured - calibrated [mm, base frame] of each pose (default: the calibration's)."""
        return self._result.residuals(self.poses if poses is None else _as_poses(poses))

    def nominal_positions(self, poses=None):
        return self._result.nominal_positions(self.poses if poses is None else _as_poses(poses))

    def metrics(self, test=None):
        """calibrate's metrics.json as a dict: errors on the training (and test) poses,
        identifiability, solver."""
        return json.loads(self._result._metrics_json(None if test is None else _as_poses(test)))

    def to_yaml(self):
        """calibration.yaml as ``idcal calibrate`` writes it."""
        return self._result.to_yaml()

    def residuals_csv(self, test=None):
        return self._result.residuals_csv(None if test is None else _as_poses(test))

    def _repr_html_(self):
        """The summary of ``idcal report`` (same C++ renderer), for Jupyter."""
        return _idcal._calibration_summary_html(self._result._metrics_json(None), self.to_yaml())

    def __repr__(self):
        r = self._result
        return (f"<idcal.Calibration {r.model_name} on {r.num_poses} poses: "
                f"{'usable' if r.usable else 'NOT usable'}, {r.iterations} iterations, "
                f"{int(np.sum(~r.fixed))} of {len(r.parameter_names)} parameters free>")


_PIPELINE = declared_defaults(_idcal.describe_pipeline())
_DIFFUSION = declared_defaults(_idcal.describe_diffusion())


# The defaults of model and robot are the declared ones of calibration.model and
# calibration.robot (not restated here).
def calibrate(poses, model=_PIPELINE["calibration.model"], robot=_PIPELINE["calibration.robot"],
              *, frame=None, loss=None, settings=None, **keys):
    """Geometric calibration of a kinematic error model, as ``idcal calibrate`` does it.

    poses: :class:`Poses`, a path, a DataFrame or a (q, measured) tuple.
    model: dh, mdh, poe, cpc, mcpc.  robot: a preset name, a robot file (YAML, URDF) or a
    :class:`Robot`.  frame: "base" or "instrument" (data.frame).  loss: "none", "huber:0.5", ...
    Every other keyword is a key of the config's ``calibration`` section (``solver``,
    ``max_iterations``, ``fix``, ``rank_tolerance``, ``tool_point``, ``terms``, ...), and
    ``settings`` a dict of any dotted config keys. Values are checked by the same declarations
    as a config file; errors name the keyword.
    """
    data = _as_poses(poses)
    overrides = [("calibration.model", model, "model")]
    robot_object = robot if isinstance(robot, Robot) else None
    if robot_object is None:
        overrides.append(("calibration.robot", os.fspath(robot), "robot"))
    if frame is not None:
        overrides.append(("data.frame", frame, "frame"))
    if loss is not None:
        overrides.append(("calibration.loss", loss, "loss"))
    for key, value in keys.items():
        overrides.append(("calibration." + key, value, key))
    for key, value in (settings or {}).items():
        overrides.append((key, value, f"settings[{key}]"))
    return Calibration(_idcal._calibrate(data, overrides, robot_object), data)


# --- ID-DE ------------------------------------------------------------------------------------

# The defaults are the declared ones of the config keys diffusion.* (not restated here).
def diffuse(X, Y, membership=_DIFFUSION["membership"], skew=_DIFFUSION["skew"],
            mu=tuple(_DIFFUSION["mu"]), samples=_DIFFUSION["samples"],
            weights=_DIFFUSION["weights"], printed_eq7=_DIFFUSION["printed_eq7"],
            plateau_fraction=_DIFFUSION["plateau_fraction"], seed=0, return_info=False):
    """Information-diffusion data enhancement of a training set (X m x d, Y m x k or m).

    Returns (X_enhanced, Y_enhanced, weights): the m real rows first (weight 1), then the kept
    virtual rows. With return_info=True also a dict with each row's source sample, side
    (-1 lower, 0 real, +1 upper) and membership value. The options are the config keys
    diffusion.*; ``seed`` draws the subset when samples < 2 m g.
    """
    X = as_matrix(X, "X")
    Y_in = np.asarray(Y, dtype=np.float64)
    Y2 = Y_in.reshape(-1, 1) if Y_in.ndim == 1 else as_matrix(Y_in, "Y")
    options = {"membership": membership, "skew": skew, "mu": [float(v) for v in np.ravel(mu)],
               "samples": int(samples), "weights": bool(weights), "printed_eq7": bool(printed_eq7),
               "plateau_fraction": float(plateau_fraction)}
    out = _idcal._diffuse(X, Y2, options, int(seed))
    Y_out = out["Y"][:, 0] if Y_in.ndim == 1 else out["Y"]
    if not return_info:
        return out["X"], Y_out, out["weights"]
    info = {"source": np.asarray(out["source"]), "side": np.asarray(out["side"]),
            "mu": np.asarray(out["mu"]), "num_real": out["num_real"]}
    return out["X"], Y_out, out["weights"], info


# --- experiments ------------------------------------------------------------------------------

class ExperimentResult(dict):
    """metrics.json of a run as a dict, with the run's ``run_dir``, ``seconds``, ``summary``
    (the main table as Markdown) and ``warnings``."""

    def __init__(self, metrics, report):
        super().__init__(metrics)
        self.run_dir = report["run_dir"]
        self.seconds = report["seconds"]
        self.summary = report["summary"]
        self.warnings = list(report["warnings"])

    def _repr_html_(self):
        """The summary of ``idcal report`` on the run directory (same C++ renderer), for Jupyter."""
        return _idcal._report_summary_html(self.run_dir)


class _ConfigFile:
    """A config given as a path, or as a dict written to a temporary YAML file."""

    def __init__(self, config):
        self._dir = None
        if isinstance(config, dict):
            self._dir = tempfile.TemporaryDirectory(prefix="idcal-config-")
            # A fixed name: the experiment's name is the config's business (and checked there).
            self.path = os.path.join(self._dir.name, "config.yaml")
            with open(self.path, "w", encoding="utf-8") as f:
                json.dump(config, f, indent=1, allow_nan=False)  # JSON is YAML (flow style)
                f.write("\n")
        elif config is None:
            self.path = ""
        else:
            self.path = os.fspath(config)

    def __enter__(self):
        return self.path

    def __exit__(self, *exc):
        if self._dir is not None:
            self._dir.cleanup()


def run_experiment(config, overrides=None, out=None, force=False, progress=False):
    """Runs an experiment config (a path, or a dict with the keys of a config file) as
    ``idcal run`` does, into a new run directory (``out``, default results/<experiment>/<time>),
    and returns its metrics. ``overrides``: {dotted key: value}, like ``--set``. Relative data
    paths are taken from the current directory."""
    with _ConfigFile(config) as path:
        report = _idcal._run_experiment(path, overrides, os.fspath(out) if out else "", bool(force),
                                        bool(progress), "idcal.run_experiment (Python)")
    with open(os.path.join(report["run_dir"], "metrics.json"), encoding="utf-8") as f:
        metrics = json.load(f)
    return ExperimentResult(metrics, report)


def resolved_config(config, overrides=None):
    """The effective configuration (every default filled in) as YAML, after checking it all."""
    with _ConfigFile(config) as path:
        return _idcal._resolved_config(path, overrides)


# --- model bundles ----------------------------------------------------------------------------

class CompensationModel:
    """A fitted compensation pipeline (calibrated kinematics + residual learner) on the robot:
    where a joint command takes the tool (predict) and which command reaches a target
    (compensate). Load a bundle written by ``idcal fit``, or fit one here and save it."""

    def __init__(self, model):
        self._model = model

    @classmethod
    def load(cls, directory):
        """Loads and verifies a bundle directory (as ``idcal predict --model DIR``)."""
        return cls(_idcal._load_model(os.fspath(directory)))

    @classmethod
    def fit(cls, config=None, overrides=None, poses=None):
        """Fits the first model and learner of a config (a path, a dict, or None for the
        defaults) on every pose of data.train (+ data.test), or on ``poses``, as ``idcal fit``."""
        data = None if poses is None else _as_poses(poses)
        with _ConfigFile(config) as path:
            return cls(_idcal._fit_model(path, overrides, data))

    def save(self, directory, force=False):
        """Writes the bundle to a new directory (verified to load back); returns its path."""
        return self._model.save(os.fspath(directory), bool(force))

    def __getattr__(self, name):  # model_name, learner_name, robot, parameters, num_joints, ...
        return getattr(self._model, name)

    @property
    def config(self):
        """The pipeline configuration the bundle stores (dict)."""
        return json.loads(self._model._config_json())

    def predict(self, q, frame="base", joint_margin=0.05, max_std=0.0):
        """Predicted positions of joint vectors q (m x n, rad): dict of m x 3 arrays
        ``calibrated``, ``residual``, ``predicted`` (= compensated: where the robot goes),
        ``residual_std`` (learners with a variance, else None) and ``extrapolation`` (why a
        row leaves the training poses, "" when it does not). ``max_std`` > 0 flags a residual
        std-dev above that many mm; 0 (default) above half the training residual RMS."""
        q = as_matrix(q, "q", columns=self._model.num_joints)
        return self._model.predict(q, frame, float(joint_margin), float(max_std))

    def compensate(self, targets, seeds=None, tolerance=1e-3, frame="base", joint_margin=0.05,
                   max_std=0.0, orientations=None, orientation="keep"):
        """Joint commands whose predicted position reaches each target (m x 3, mm): dict with
        ``q`` (NaN rows where the status is not "ok"), ``predicted``, ``error_mm``,
        ``iterations``, ``status``, ``nominal_target`` (the Cartesian target for a controller
        with nominal kinematics; NaN where not ok), ``orientation_error_deg`` (NaN with
        ``orientation="free"``), ``joint_change_deg`` and ``extrapolation``. The tool keeps the
        orientation of ``orientations`` (m x 4 unit quaternions w, x, y, z, in ``frame``), else
        the nominal chain's at the seed joints; ``orientation="free"`` reaches the position only."""
        targets = as_matrix(targets, "targets", columns=3)
        if seeds is not None:
            seeds = as_matrix(seeds, "seeds", columns=self._model.num_joints)
        if orientations is not None:
            orientations = as_matrix(orientations, "orientations", columns=4)
        return self._model.compensate(targets, seeds, float(tolerance), frame, float(joint_margin),
                                      float(max_std), orientations, orientation)

    @property
    def support(self):
        """Where the training poses were (dict): per joint the range and 1 %/99 % quantiles, and
        the nearest-neighbour spacing the ``far`` flag compares with (``nn_typical``)."""
        return json.loads(self._model._support_json())

    def evaluate(self, poses, frame="base", register=0, register_ids=None, register_what="frame",
                 huber_mm=1.0, seed=0, joint_margin=0.05, far_ratio=3.0):
        """The bundle against measured poses, as ``idcal evaluate``: with ``register`` K > 0 (or
        ``register_ids``) the tracker frame (``register_what="frame_and_tool"``: the tool too) is
        re-registered on those poses and the others are evaluated. Returns a dict: ``metrics``
        (dict: statistics, re-registration with ``determined``, support shares, drift,
        warnings), m x 3 ``geometric_error`` and ``compensated_error`` (NaN on registration
        rows), ``registration``, ``outside`` (bool lists), ``remoteness`` and ``extrapolation``."""
        data = _as_poses(poses)
        ids = [] if register_ids is None else [int(i) for i in register_ids]
        out = self._model._evaluate(data, frame, int(register), ids, register_what,
                                    float(huber_mm), int(seed), float(joint_margin),
                                    float(far_ratio))
        out["metrics"] = json.loads(out["metrics"])
        return out

    def __repr__(self):
        return (f"<idcal.CompensationModel {self._model.model_name} + {self._model.learner_name}, "
                f"{self._model.num_joints} joints, {len(self._model.training_poses)} training poses>")
