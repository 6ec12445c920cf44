"""idcal's residual learners as scikit-learn-compatible estimators.

One class per learner of the C++ factory (``learner_names()``), generated from the learner's own
parameter declarations, so the keyword arguments, their defaults and their checks are those of a
config file's ``learners`` entry. The classes follow scikit-learn's estimator protocol
(``fit(X, y, sample_weight=None)``, ``predict``, ``score``, ``get_params`` / ``set_params``,
parameters stored unchanged by ``__init__``) without importing scikit-learn, so ``clone``,
``Pipeline``, ``GridSearchCV`` and ``cross_val_score`` work on them where scikit-learn is installed.
A 1-D ``y`` trains one learner; a 2-D ``y`` (m x k) one independent copy per column, as the
pipeline does for the three residual axes.
"""

import inspect
import re

import numpy as np

from . import _idcal


def as_matrix(x, name, columns=None):
    """x as a 2-D float64 array (a DataFrame through to_numpy; a 1-D vector of `columns` values
    as one row). No copy when x already is a 2-D float64 array."""
    if hasattr(x, "to_numpy"):
        x = x.to_numpy(dtype=np.float64)
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1 and columns is not None and a.shape[0] == columns:
        a = a.reshape(1, -1)
    if a.ndim != 2:
        raise _idcal.InputError(f"{name}: expected a 2-D array, got shape {a.shape}")
    if columns is not None and a.shape[1] != columns:
        raise _idcal.InputError(f"{name}: {a.shape[1]} columns, expected {columns}")
    return a


def _default_value(field):
    """A parameter's default (YAML scalar text) as a Python value."""
    text = field["default"]
    if text in ("", "null", "~"):
        return None
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    if text in ("true", "false"):
        return text == "true"
    if text.startswith("[") and text.endswith("]"):
        import json
        try:
            return json.loads(text)  # a list of numbers (or quoted names)
        except ValueError:
            return text
    if re.fullmatch(r"[-+]?[0-9]+", text):
        return int(text)
    try:
        return float(text)
    except ValueError:
        return text


def _clone(estimator):
    """An unfitted copy with the same parameters (sklearn.base.clone without scikit-learn)."""
    try:
        from sklearn.base import clone
        return clone(estimator)
    except ImportError:
        return type(estimator)(**estimator.get_params(deep=False))


def _r2(y, pred, sample_weight):
    y = np.asarray(y, dtype=np.float64)
    y2 = y.reshape(len(y), -1)
    p2 = np.asarray(pred, dtype=np.float64).reshape(len(y), -1)
    w = np.ones(len(y)) if sample_weight is None else np.asarray(sample_weight, dtype=np.float64)
    mean = np.average(y2, axis=0, weights=w)
    ss_res = (w[:, None] * (y2 - p2) ** 2).sum(axis=0)
    ss_tot = (w[:, None] * (y2 - mean) ** 2).sum(axis=0)
    scores = np.where(ss_tot > 0, 1 - ss_res / np.where(ss_tot > 0, ss_tot, 1),
                      np.where(ss_res > 0, 0.0, 1.0))
    return float(np.mean(scores))


class _EstimatorProtocol:
    """get_params / set_params / score / repr of scikit-learn's BaseEstimator and RegressorMixin."""

    _estimator_type = "regressor"

    @classmethod
    def _get_param_names(cls):
        signature = inspect.signature(cls.__init__)
        return sorted(p.name for p in signature.parameters.values() if p.name != "self")

    def get_params(self, deep=True):
        out = {}
        for name in self._get_param_names():
            value = getattr(self, name)
            if deep and hasattr(value, "get_params") and not isinstance(value, type):
                for k, v in value.get_params(deep=True).items():
                    out[f"{name}__{k}"] = v
            out[name] = value
        return out

    def set_params(self, **params):
        valid = self._get_param_names()
        nested = {}
        for key, value in params.items():
            name, sep, rest = key.partition("__")
            if name not in valid:
                raise ValueError(f"invalid parameter {name!r} for estimator {type(self).__name__} "
                                 f"(valid: {', '.join(valid)})")
            if sep:
                nested.setdefault(name, {})[rest] = value
            else:
                setattr(self, name, value)
        for name, sub in nested.items():
            getattr(self, name).set_params(**sub)
        return self

    def score(self, X, y, sample_weight=None):
        """R^2 of the predictions (averaged over the outputs), as scikit-learn's regressors."""
        return _r2(y, self.predict(X), sample_weight)

    def __repr__(self):
        init = inspect.signature(type(self).__init__).parameters
        changed = []
        for name in self._get_param_names():
            value = getattr(self, name)
            default = init[name].default
            if isinstance(value, np.ndarray) or value is not default and value != default:
                changed.append(f"{name}={value!r}")
        return f"{type(self).__name__}({', '.join(changed)})"


class IdcalRegressor(_EstimatorProtocol):
    """Base of the generated learner classes: ``_learner`` is the factory name."""

    _learner = None

    def _cpp_params(self):
        return {name: getattr(self, name) for name in self._get_param_names()
                if getattr(self, name) is not None}

    def _new_model(self, per_axis):
        return _idcal._create_regressor(self._learner, self._cpp_params(), per_axis)

    def supports_weights(self):
        """Whether fit honours non-uniform sample weights (else they must all be 1)."""
        return self._new_model(False).supports_weights

    def fit(self, X, y, sample_weight=None):
        if hasattr(X, "columns"):
            self.feature_names_in_ = np.asarray([str(c) for c in X.columns], dtype=object)
        X = as_matrix(X, "X")
        y = np.asarray(y.to_numpy() if hasattr(y, "to_numpy") else y, dtype=np.float64)
        if y.ndim not in (1, 2):
            raise _idcal.InputError(f"y: expected a 1-D or 2-D array, got shape {y.shape}")
        Y = y.reshape(-1, 1) if y.ndim == 1 else y
        w = np.empty(0) if sample_weight is None else np.asarray(sample_weight, dtype=np.float64)
        model = self._new_model(per_axis=y.ndim == 2)
        model.train(X, Y, w)
        self.model_ = model
        self.n_features_in_ = X.shape[1]
        self.n_outputs_ = Y.shape[1]
        self._y_1d = y.ndim == 1
        return self

    def _check_fitted(self):
        if not hasattr(self, "model_"):
            try:
                from sklearn.exceptions import NotFittedError
            except ImportError:
                NotFittedError = AttributeError
            raise NotFittedError(f"this {type(self).__name__} is not fitted yet: call fit first")

    def predict(self, X, return_std=False):
        """Predictions (n, or n x k for a 2-D y); with return_std=True (learners with a
        predictive variance: gpr) also their standard deviations."""
        self._check_fitted()
        X = as_matrix(X, "X", columns=self.n_features_in_)
        pred = self.model_.predict(X)
        std = np.sqrt(self.model_.predict_variance(X)) if return_std else None
        if self._y_1d:
            pred = pred[:, 0]
            std = None if std is None else std[:, 0]
        return (pred, std) if return_std else pred


_CLASS_NAMES = {
    "gbdt": "GBDTRegressor", "xgboost": "XGBoostRegressor",
    "random_forest": "RandomForestRegressor", "bayesian_ridge": "BayesianRidgeRegressor",
    "sgd": "SGDRegressor", "svr": "SVRRegressor", "mlp": "MLPRegressor", "gpr": "GPRRegressor",
    "kernel_ridge": "KernelRidgeRegressor", "ensemble": "EnsembleRegressor",
}


def _make_class(learner):
    fields = [f for f in _idcal.describe_learner(learner) if f["name"].isidentifier()]
    defaults = {f["name"]: _default_value(f) for f in fields}
    members = learner == "ensemble"  # its per-member keys "svr.C" are not identifiers
    if members:
        defaults["member_params"] = None
    parameters = [inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)]
    parameters += [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=value)
                   for name, value in defaults.items()]

    def __init__(self, **kwargs):
        unknown = sorted(set(kwargs) - set(defaults))
        if unknown:
            raise TypeError(f"{type(self).__name__}: unknown parameter(s) {', '.join(unknown)} "
                            f"(valid: {', '.join(defaults)})")
        for name, value in defaults.items():
            setattr(self, name, kwargs.get(name, value))

    __init__.__signature__ = inspect.Signature(parameters)
    namespace = {"__init__": __init__, "_learner": learner, "__module__": "idcal"}
    doc = [f"{_idcal.describe_learner_briefly(learner)} (idcal learner '{learner}').", "",
           "Parameters (as the keys of a config's learners entry):"]
    for f in fields:
        doc.append(f"    {f['name']} ({f['kind']}, default {f['default'] or 'null'}): "
                   f"{f['description']}")
    if members:
        doc.append("    member_params (dict): the members' own keys, e.g. {'svr.C': 3}")

        def _cpp_params(self):
            params = IdcalRegressor._cpp_params(self)
            params.pop("member_params", None)
            params.update(self.member_params or {})
            return params
        namespace["_cpp_params"] = _cpp_params
    namespace["__doc__"] = "\n".join(doc)
    return type(_CLASS_NAMES.get(learner, learner.title() + "Regressor"), (IdcalRegressor,),
                namespace)


LEARNER_CLASSES = {name: _make_class(name) for name in _idcal.learner_names()}
globals().update({cls.__name__: cls for cls in LEARNER_CLASSES.values()})


def make_learner(name, **params):
    """The estimator of factory name `name` ("gbdt", "svr", ...) with the given parameters."""
    if name not in LEARNER_CLASSES:
        raise _idcal.InputError(f"unknown learner '{name}' (valid: {', '.join(LEARNER_CLASSES)})")
    return LEARNER_CLASSES[name](**params)


def declared_defaults(fields):
    """{key: default as a Python value} of described fields (describe_diffusion(),
    describe_pipeline(), ...)."""
    return {f["name"]: _default_value(f) for f in fields}


_DIFFUSION = declared_defaults(_idcal.describe_diffusion())


class IDDERegressor(_EstimatorProtocol):
    """ID-DE in front of any regressor: ``fit`` enhances the training set (idcal.diffuse, on the
    data it is given only: inside cross-validation, on each training fold) and fits a clone of
    ``estimator`` on it, with the ID-DE weights when ``weights`` is on and the estimator takes
    sample weights (as the pipeline does)."""

    # The defaults are the declared ones of the config keys diffusion.* (not restated here).
    def __init__(self, estimator=None, *, membership=_DIFFUSION["membership"],
                 skew=_DIFFUSION["skew"], mu=tuple(_DIFFUSION["mu"]),
                 samples=_DIFFUSION["samples"], weights=_DIFFUSION["weights"],
                 printed_eq7=_DIFFUSION["printed_eq7"],
                 plateau_fraction=_DIFFUSION["plateau_fraction"], seed=0):
        self.estimator = estimator
        self.membership = membership
        self.skew = skew
        self.mu = mu
        self.samples = samples
        self.weights = weights
        self.printed_eq7 = printed_eq7
        self.plateau_fraction = plateau_fraction
        self.seed = seed

    def _takes_weights(self, estimator):
        if isinstance(estimator, IdcalRegressor):
            return estimator.supports_weights()
        try:
            return "sample_weight" in inspect.signature(estimator.fit).parameters
        except (TypeError, ValueError):
            return False

    def fit(self, X, y):
        from . import diffuse
        estimator = _clone(self.estimator if self.estimator is not None else
                           LEARNER_CLASSES["gbdt"]())
        Xe, Ye, w = diffuse(as_matrix(X, "X"), y, membership=self.membership, skew=self.skew,
                            mu=self.mu, samples=self.samples, weights=self.weights,
                            printed_eq7=self.printed_eq7, plateau_fraction=self.plateau_fraction,
                            seed=self.seed)
        if self.weights and self._takes_weights(estimator):
            estimator.fit(Xe, Ye, sample_weight=w)
        else:
            estimator.fit(Xe, Ye)
        self.estimator_ = estimator
        self.n_features_in_ = Xe.shape[1]
        self.n_training_rows_ = Xe.shape[0]
        return self

    def predict(self, X):
        if not hasattr(self, "estimator_"):
            raise AttributeError("this IDDERegressor is not fitted yet: call fit first")
        return self.estimator_.predict(X)
