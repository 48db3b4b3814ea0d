"""fit(): the problem file's keys as keyword options, the arrays as its data.

The options are written out as a problem document (YAML) and parsed by the
same C++ parser as `nullspace solve PROBLEM.yaml`, so every key, value and
error message is the command line's.
"""
import json
import logging
import re
import time

import numpy as np

from . import _nullspace

_log = logging.getLogger("nullspace")

_PLAIN_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _scalar(value):
    """One option value as YAML text (exact for floats)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, str):
        return json.dumps(value)  # a YAML double-quoted scalar
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_scalar(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(
            _key(k) + ": " + _scalar(v) for k, v in value.items()
            if v is not None) + "}"
    raise ValueError("options: %r (a %s) is not a problem-file value"
                     % (value, type(value).__name__))


def _key(key):
    if not isinstance(key, str):
        raise ValueError("options: the key %r is not a name" % (key,))
    return key if _PLAIN_KEY.match(key) else json.dumps(key)


def problem_document(method, options):
    """The problem file that `options` describe, its data being "data".

    Sections (model, solver, …) are dicts; None means "not given".
    """
    if "data" in options:
        raise ValueError("options: 'data' is not an option of fit: the data "
                         "are the arrays X, U, N, traj, t")
    lines = ['data: "data"', "method: " + _scalar(method)]
    for key, value in options.items():
        if value is None:
            continue
        if isinstance(value, dict):
            lines.append(_key(key) + ":")
            lines.extend("  " + _key(k) + ": " + _scalar(v)
                         for k, v in value.items() if v is not None)
            if lines[-1].endswith(":"):
                lines[-1] += " {}"
        else:
            lines.append(_key(key) + ": " + _scalar(value))
    return "\n".join(lines) + "\n"


def fit(X, U, N=None, method="potential", traj=None, t=None, **options):
    """Learns a model from arrays, as `nullspace solve` does from a file.

    X, U: (n, D) states and observed null-space actions; N: optional
    (n, D, D) projections; traj: (n,) trajectory ids (method integrate);
    t: (n,) times. options: the problem file's keys (docs/interface.md),
    sections as dicts, e.g. projection="known",
    model={"centres": 100, "width": "auto"}, solver={"threads": 2}, seed=3.
    `output` also writes the model file, `reconstructed` (euclid) the
    reconstruction CSV.

    Returns a Model (predict, potential, save, hyperparameters, report, …).
    Bad input raises ValueError with the command line's message. The solve
    runs without the GIL; its report goes to the "nullspace" logger (INFO).
    """
    document = problem_document(method, options)
    shape = np.shape(X) if isinstance(X, np.ndarray) else ()
    _log.info("fit: method %s on %s samples", method,
              shape[0] if shape else "the")
    start = time.perf_counter()
    model = _nullspace.fit(document, X, U, N, traj, t, "output" in options)
    _log.info("fit: %s model (D = %d) in %.3f s", model.method, model.dim,
              time.perf_counter() - start)
    for line in model.report.splitlines():
        _log.info("%s", line)
    if not model.converged:
        _log.warning("fit: the solver stopped before converging (see the "
                     "report)")
    return model


def evaluate(model, X, A=None, N=None, phi=None):
    """The metrics that the ground truth given allows, as `nullspace
    evaluate` prints them: {"samples", "nUPE" (needs A), "nCPE" (A and N),
    "potential_error" (phi, for a potential model)}."""
    has_potential = "potential" in model.outputs
    if A is None and (phi is None or not has_potential):
        raise ValueError("data: has no ground truth to evaluate against "
                         "(needs a1…aD, or phi for a potential model)")
    result = {"samples": len(X)}
    if A is not None:
        estimate = model.predict(X)
        result["nUPE"] = _nullspace.nupe(A, estimate)
        if N is not None:
            result["nCPE"] = _nullspace.ncpe(A, estimate, N)
    if phi is not None and has_potential:
        result["potential_error"] = _nullspace.potential_error(
            phi, model.potential(X))
    return result
