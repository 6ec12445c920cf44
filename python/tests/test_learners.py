"""The learners as scikit-learn estimators, ID-DE, and parity with scikit-learn itself."""
import numpy as np
import pytest

import idcal
from conftest import ROOT, UR10

FIXTURES = ROOT / "tests" / "fixtures" / "sklearn"  # copies of ../shared/fixtures


def ur10_split():
    poses = idcal.load_poses(UR10)
    return poses.q[:42], poses.residual[:42], poses.q[42:], poses.residual[42:]


@pytest.mark.parametrize("name", idcal.learner_names())
def test_every_learner_fits_predicts_and_clones(name):
    X, Y, Xt, _ = ur10_split()
    cls = idcal.LEARNER_CLASSES[name]
    est = idcal.make_learner(name)
    assert type(est) is cls and est._learner == name
    params = est.get_params()
    assert set(params) == set(cls._get_param_names())
    again = cls(**params)
    assert again.get_params() == params
    small = {"n_estimators": 10, "max_iter": 50, "max_iterations": 50}
    est.set_params(**{k: v for k, v in small.items() if k in params})
    est.fit(X, Y[:, 0])
    p = est.predict(Xt)
    assert p.shape == (18,) and np.all(np.isfinite(p))
    est.fit(X, Y)
    assert est.predict(Xt).shape == (18, 3) and est.n_outputs_ == 3
    assert np.isfinite(est.score(X, Y)) and est.score(X, Y) <= 1.0


def test_idcal_gbdt_equals_scikit_learn_on_the_ur10_residuals():
    """The fixture was made by scikit-learn 1.2.1; the installed scikit-learn is compared too."""
    X, Y, _, _ = ur10_split()
    table = np.loadtxt(FIXTURES / "gbdt_train_predictions.csv", delimiter=",", skiprows=1)
    try:
        from sklearn.ensemble import GradientBoostingRegressor
    except ImportError:
        GradientBoostingRegressor = None
    for axis in range(3):
        ours = idcal.GBDTRegressor(n_estimators=100, learning_rate=0.1, max_depth=3, seed=0)
        pred = ours.fit(X, Y[:, axis]).predict(X)
        np.testing.assert_allclose(pred, table[:, 1 + axis], rtol=0, atol=1e-12)
        if GradientBoostingRegressor is not None:
            ref = GradientBoostingRegressor(n_estimators=100, learning_rate=0.1, max_depth=3,
                                            random_state=0).fit(X, Y[:, axis])
            np.testing.assert_allclose(pred, ref.predict(X), rtol=0, atol=1e-12)


def test_bayesian_ridge_and_svr_equal_scikit_learn_on_held_out_poses():
    pytest.importorskip("sklearn")
    from sklearn.linear_model import BayesianRidge
    from sklearn.preprocessing import StandardScaler
    from sklearn.svm import SVR
    X, Y, Xt, _ = ur10_split()
    ours = idcal.BayesianRidgeRegressor().fit(X, Y).predict(Xt)
    ref = np.column_stack([BayesianRidge().fit(X, Y[:, a]).predict(Xt) for a in range(3)])
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12)
    scaler = StandardScaler().fit(X)  # idcal's svr standardises its inputs itself
    ours = idcal.SVRRegressor(C=1.0, epsilon=0.1).fit(X, Y).predict(Xt)
    ref = np.column_stack([SVR(C=1.0, epsilon=0.1).fit(scaler.transform(X), Y[:, a])
                           .predict(scaler.transform(Xt)) for a in range(3)])
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12)


def test_scikit_learn_tools_work_on_the_estimators():
    model_selection = pytest.importorskip("sklearn.model_selection")
    from sklearn.base import clone, is_regressor
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    X, Y, _, _ = ur10_split()
    est = idcal.SVRRegressor(C=3.0, epsilon=0.05)
    c = clone(est)
    assert c is not est and c.get_params() == est.get_params() and is_regressor(c)
    scores = model_selection.cross_val_score(idcal.GBDTRegressor(n_estimators=20), X, Y[:, 0], cv=3)
    assert scores.shape == (3,) and np.all(np.isfinite(scores))
    pipe = make_pipeline(StandardScaler(), idcal.KernelRidgeRegressor())
    pipe.fit(X, Y)
    assert pipe.predict(X).shape == (42, 3)
    grid = model_selection.GridSearchCV(idcal.GBDTRegressor(n_estimators=10),
                                        {"max_depth": [1, 2]}, cv=3)
    grid.fit(X, Y[:, 1])
    assert grid.best_params_["max_depth"] in (1, 2)
    idde = idcal.IDDERegressor(idcal.GBDTRegressor(n_estimators=10), mu=(0.99,), samples=20)
    assert clone(idde).get_params()["estimator__n_estimators"] == 10
    scores = model_selection.cross_val_score(idde, X, Y[:, 2], cv=3)
    assert np.all(np.isfinite(scores))


def test_parameters_are_checked_by_the_learners_declarations():
    X, Y, _, _ = ur10_split()
    with pytest.raises(idcal.InputError, match="n_estimators"):
        idcal.GBDTRegressor(n_estimators=0).fit(X, Y[:, 0])
    with pytest.raises(idcal.InputError, match="loss"):
        idcal.GBDTRegressor(loss="cubic").fit(X, Y[:, 0])
    with pytest.raises(TypeError, match="unknown parameter"):
        idcal.GBDTRegressor(depth=3)
    svr = idcal.SVRRegressor()
    assert not svr.supports_weights() and idcal.GBDTRegressor().supports_weights()
    svr.fit(X, Y[:, 0], sample_weight=np.ones(42))
    with pytest.raises(ValueError, match="weight"):
        svr.fit(X, Y[:, 0], sample_weight=np.linspace(0.5, 1, 42))
    with pytest.raises(ValueError):
        idcal.GBDTRegressor().fit(X, Y[:5, 0])
    ens = idcal.EnsembleRegressor(members="svr,kernel_ridge", member_params={"svr.C": 3})
    assert ens.fit(X, Y).predict(X).shape == (42, 3)


def test_diffuse_is_eq_4_to_9_and_matches_the_numpy_fixture():
    X, Y, _, _ = ur10_split()
    Xe, Ye, w, info = idcal.diffuse(X, Y, mu=[0.99], samples=-1, return_info=True)
    assert Xe.shape == (42 + 84, 6) and Ye.shape == (126, 3) and info["num_real"] == 42
    np.testing.assert_array_equal(Xe[:42], X)
    np.testing.assert_array_equal(w[:42], 1.0)
    np.testing.assert_array_equal(w[42:], 0.99)
    # Eq. 4 and the shift sqrt(-2 sigma ln mu), computed here: the lower and upper candidate of
    # a sample are one shift apart (the skew splits it), on every feature.
    V = np.hstack([X, Y])
    sigma = ((V - V.mean(axis=0)) ** 2).sum(axis=0) / (42 * 41)
    shift = np.sqrt(-2 * sigma * np.log(0.99))
    Ve = np.hstack([Xe, Ye])
    lower, upper = np.where(info["side"] == -1)[0], np.where(info["side"] == 1)[0]
    np.testing.assert_array_equal(info["source"][lower], info["source"][upper])
    np.testing.assert_allclose(Ve[upper] - Ve[lower], np.broadcast_to(shift, (42, 9)),
                               rtol=1e-12, atol=0)
    table = np.loadtxt(FIXTURES / "idde_candidates_mu_0.99.csv", delimiter=",", skiprows=1,
                       usecols=range(3, 12))
    np.testing.assert_allclose(Ve[42:], table, rtol=0, atol=1e-12)
    Xs, Ys, ws = idcal.diffuse(X, Y[:, 0], samples=10, seed=3)
    assert Xs.shape == (52, 6) and Ys.shape == (52,)
    with pytest.raises(idcal.InputError, match="membership"):
        idcal.diffuse(X, Y, membership="gaussian")
