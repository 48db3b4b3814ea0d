"""nullspace: learn null-space policies from constrained demonstrations.

    import nullspace
    model = nullspace.fit(X, U, N=N)          # the problem file's keys as options
    A = model.predict(X_new)                  # (n, D) policy a(x)
    phi = model.potential(X_new)              # (n,) potential, where there is one
    model.save("model.json")                  # the model file of `nullspace solve`
    model = nullspace.load("model.json")

See docs/python.md.
"""
from ._nullspace import Model, from_json, load, ncpe, nupe, potential_error
from ._fit import evaluate, fit
from ._simulators import generate, simulate
from .estimators import PolicyRegressor, PotentialRegressor

__all__ = [
    "Model", "PolicyRegressor", "PotentialRegressor", "evaluate", "fit", "from_json",
    "generate", "load", "ncpe", "nupe", "potential_error", "simulate",
]
