"""Estimators in scikit-learn's style (get_params, set_params, fit, predict,
score), usable with sklearn.model_selection without depending on sklearn.

    from sklearn.model_selection import cross_val_score
    est = nullspace.PotentialRegressor(projection="unknown")
    scores = cross_val_score(est, X, U, cv=5)

The target is U, the observed null-space actions. `score(X, U, N=None)` is
the fraction of the observed motion the learnt policy â explains:
1 − Σ r_n² / Σ‖u_n‖², with r_n = N_n â(x_n) − u_n when N is given, else the
projection-free residual r_n = û_nᵀ â(x_n) − ‖u_n‖ (û_n = u_n/‖u_n‖, which
holds for any orthogonal projection, so it needs no N). 1 is a perfect fit,
0 is no better than â = 0.
"""
import inspect

import numpy as np

from ._fit import fit as _fit


class _Regressor:
    _estimator_type = "regressor"
    _method = None

    @classmethod
    def _param_names(cls):
        signature = inspect.signature(cls.__init__)
        return [p for p in signature.parameters if p != "self"]

    def get_params(self, deep=True):
        return {name: getattr(self, name) for name in self._param_names()}

    def set_params(self, **params):
        names = self._param_names()
        for name, value in params.items():
            if name not in names:
                raise ValueError("%s has no parameter %r (it has %s)"
                                 % (type(self).__name__, name,
                                    ", ".join(names)))
            setattr(self, name, value)
        return self

    def __repr__(self):
        return "%s(%s)" % (type(self).__name__, ", ".join(
            "%s=%r" % item for item in self.get_params().items()))

    # Parameter → (section, key) of the problem file; the rest are
    # top-level keys (projection, seed).
    _SECTIONS = {
        "model_type": ("model", "type"), "centres": ("model", "centres"),
        "width": ("model", "width"),
        "regularization": ("model", "regularization"),
        "penalty": ("model", "penalty"), "loss": ("solver", "loss"),
        "loss_scale": ("solver", "loss_scale"),
        "max_iterations": ("solver", "max_iterations"),
        "threads": ("solver", "threads"),
        "linear_solver": ("solver", "linear_solver"),
    }

    def _options(self):
        """fit's options (the problem file's keys) from the parameters."""
        options = {"model": {}, "solver": {}}
        for name, value in self.get_params().items():
            if value is None:
                continue
            if name in self._SECTIONS:
                section, key = self._SECTIONS[name]
                options[section][key] = value
            else:
                options[name] = value
        return options

    def fit(self, X, U, N=None):
        """Learns from states X (n, D), actions U (n, D), projections N."""
        self.model_ = _fit(X, U, N=N, method=self._method, **self._options())
        self.n_features_in_ = self.model_.dim
        self.hyperparameters_ = self.model_.hyperparameters
        return self

    def _model(self):
        model = getattr(self, "model_", None)
        if model is None:
            raise ValueError("%s is not fitted yet: call fit(X, U) first"
                             % type(self).__name__)
        return model

    def predict(self, X):
        """The learnt policy a(x) at the rows of X, (n, D)."""
        return self._model().predict(X)

    def score(self, X, U, N=None):
        """The fraction of the observed motion U explained (see the module)."""
        U = np.asarray(U, dtype=float)
        A = self.predict(X)
        if U.shape != A.shape:
            raise ValueError("U: must have shape (n, D) = %r, not %r"
                             % (A.shape, U.shape))
        if N is not None:
            r = np.einsum("nij,nj->ni", np.asarray(N, dtype=float), A) - U
            residual = float(np.sum(r * r))
        else:
            norms = np.linalg.norm(U, axis=1)
            moving = norms > 0
            directions = U[moving] / norms[moving, None]
            r = np.einsum("ni,ni->n", directions, A[moving]) - norms[moving]
            residual = float(np.sum(r * r))
        total = float(np.sum(U * U))
        if total == 0:
            raise ValueError("U: every action is zero: nothing to score")
        return 1.0 - residual / total


class PotentialRegressor(_Regressor):
    """A potential φ with a = ∇φ (method potential), e.g.
    PotentialRegressor(projection="unknown", width=0.5).

    Parameters are the problem file's keys (docs/interface.md): projection,
    model.centres/width/regularization/penalty, solver.loss/loss_scale/
    max_iterations/threads/linear_solver and seed; "auto" as there.
    """
    _method = "potential"

    def __init__(self, projection="auto", centres="auto", width="auto",
                 regularization="auto", penalty="auto", loss="none",
                 loss_scale=1.0, max_iterations=100, threads=0,
                 linear_solver="auto", seed=1):
        self.projection = projection
        self.centres = centres
        self.width = width
        self.regularization = regularization
        self.penalty = penalty
        self.loss = loss
        self.loss_scale = loss_scale
        self.max_iterations = max_iterations
        self.threads = threads
        self.linear_solver = linear_solver
        self.seed = seed


    def potential(self, X):
        """The learnt potential φ(x) at the rows of X, (n,)."""
        return self._model().potential(X)


class PolicyRegressor(_Regressor):
    """A general policy a(x) (method policy), e.g.
    PolicyRegressor(model_type="local_linear").

    Parameters as PotentialRegressor's, with model_type (model.type: rbf |
    local_linear) instead of penalty.
    """
    _method = "policy"

    def __init__(self, projection="auto", model_type="rbf", centres="auto",
                 width="auto", regularization="auto", loss="none",
                 loss_scale=1.0, max_iterations=100, threads=0,
                 linear_solver="auto", seed=1):
        self.projection = projection
        self.model_type = model_type
        self.centres = centres
        self.width = width
        self.regularization = regularization
        self.loss = loss
        self.loss_scale = loss_scale
        self.max_iterations = max_iterations
        self.threads = threads
        self.linear_solver = linear_solver
        self.seed = seed

