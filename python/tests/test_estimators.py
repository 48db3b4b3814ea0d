"""The scikit-learn-style estimators, with and without scikit-learn."""
import numpy as np
import pytest

import nullspace


def test_params_round_trip_and_refuse_unknown_names():
    est = nullspace.PotentialRegressor(width=0.5)
    params = est.get_params()
    assert params["width"] == 0.5 and params["projection"] == "auto"
    again = type(est)(**params)
    assert again.get_params() == params
    assert est.set_params(centres=30) is est and est.centres == 30
    with pytest.raises(ValueError, match="has no parameter 'widht'"):
        est.set_params(widht=1)


def test_estimator_is_fit(seed_train, seed_test):
    est = nullspace.PotentialRegressor(projection="known").fit(
        seed_train["x"], seed_train["u"], N=seed_train["N"])
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          projection="known")
    x = seed_test["x"]
    assert np.array_equal(est.predict(x), model.predict(x))
    assert np.array_equal(est.potential(x), model.potential(x))
    assert est.n_features_in_ == 3
    assert est.hyperparameters_ == model.hyperparameters
    # Noise-free data: the learnt policy explains the observed motion.
    assert est.score(x, seed_test["u"], N=seed_test["N"]) > 1 - 1e-6
    assert est.score(x, seed_test["u"]) > 1 - 1e-6
    # A wrong policy does not.
    wrong = nullspace.PolicyRegressor().fit(seed_train["x"], -seed_train["u"])
    assert wrong.score(x, seed_test["u"]) < 0


def test_unfitted_estimator_says_so():
    with pytest.raises(ValueError, match="not fitted yet"):
        nullspace.PolicyRegressor().predict(np.zeros((2, 3)))


def test_options_errors_pass_through(seed_train):
    with pytest.raises(ValueError, match="'model.width' must be a length"):
        nullspace.PotentialRegressor(width=-1).fit(seed_train["x"],
                                                   seed_train["u"])


def test_cross_validation_with_sklearn(seed_train):
    sklearn = pytest.importorskip("sklearn")
    from sklearn.base import clone
    from sklearn.model_selection import GridSearchCV, KFold, cross_val_score

    est = nullspace.PotentialRegressor(projection="unknown", centres=40)
    copy = clone(est)
    assert copy.get_params() == est.get_params() and copy is not est
    x, u = seed_train["x"], seed_train["u"]
    # Contiguous folds keep trajectories together.
    scores = cross_val_score(est, x, u, cv=KFold(3))
    assert scores.shape == (3,)
    assert np.all(scores > 0.99), scores
    search = GridSearchCV(
        nullspace.PolicyRegressor(projection="unknown", width=1.0,
                                  regularization=1e-6),
        {"centres": [5, 60]}, cv=KFold(3)).fit(x, u)
    assert search.best_params_["centres"] in (5, 60)
    assert np.all(np.isfinite(search.cv_results_["mean_test_score"]))
    assert sklearn.__version__
