#!/usr/bin/env python3
"""A plain-numpy reimplementation of the CCL library's published learners.

Written from the papers' objectives and the design notes' description of
CCL (no CCL code was copied; CCL is not installed here), as the baseline
nullspace's component and constraint learners are compared with:

- component learning (Towell, Howard and Vijayakumar 2010; CCL's
  `ccl_learnv_ncl`): v(x) = Wᵀb(x) with CCL's demo basis (16 normalised
  Gaussian RBFs on a 4×4 grid over the data, s² = the squared mean distance
  between centres), initialised by the regression of u on b, then
  Levenberg–Marquardt (at most 1000 iterations, tolerance 1e-9, as
  ccl_learnv_ncl's lsqnonlin) on the per-sample residual (uᵀv − vᵀv)/‖v‖
  with its analytic Jacobian;
- constraint learning (Lin, Howard and Vijayakumar 2015; CCL's
  `ccl_learna_alpha`): one unit row α(x) from hyperspherical angles
  θ(x) = Wᵀb(x) (D − 1 angles; for D = 2 α = [cos θ, sin θ]), residual
  α(x)ᵀu, Levenberg–Marquardt with a forward-difference Jacobian, one random
  start (k = 1 only: CCL's Givens rotations for later rows are not needed
  by the set-ups compared).

Usage:
  ccl_baseline.py component TRAIN.csv TEST.csv   → JSON {seconds, nupe_v, …}
  ccl_baseline.py constraint TRAIN.csv TEST.csv  → JSON {seconds, nppe, npoe}
"""
import json
import os
import sys
import time

# One BLAS thread, so that the CPU seconds compare with nullspace's
# single-threaded fit (set before numpy loads its BLAS).
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_table import columns, load  # noqa: E402


def dimension(table):
    return max(int(n[1:]) for n in table if n[0] == "x" and n[1:].isdigit())


def projections(table, dim):
    return np.stack([np.stack([table[f"N{r}_{c}"] for c in range(1, dim + 1)], 1)
                     for r in range(1, dim + 1)], 1)


def grid_features(x, sigma2=1.0, per_axis=10, low=-1.1, high=1.1):
    """Normalised Gaussian RBFs on a regular grid (CCL's toy settings)."""
    axes = [np.linspace(low, high, per_axis)] * x.shape[1]
    centres = np.stack(np.meshgrid(*axes), -1).reshape(-1, x.shape[1])
    d2 = ((x[:, None, :] - centres[None, :, :]) ** 2).sum(-1)
    phi = np.exp(-0.5 * d2 / sigma2)
    return phi / phi.sum(1, keepdims=True)


def levenberg_marquardt(residual_and_jacobian, w, iterations=100,
                        tolerance=1e-10):
    """MATLAB-style LM: (JᵀJ + μ diag(JᵀJ)) δ = −Jᵀr, μ adapted."""
    r, jac = residual_and_jacobian(w)
    cost = r @ r
    mu = 1e-3
    for _ in range(iterations):
        jtj = jac.T @ jac
        g = jac.T @ r
        step = np.linalg.solve(jtj + mu * np.diag(np.diag(jtj) + 1e-12), -g)
        r_new, jac_new = residual_and_jacobian(w + step)
        cost_new = r_new @ r_new
        if cost_new < cost:
            converged = cost - cost_new < tolerance * max(cost, 1e-300)
            w, r, jac, cost = w + step, r_new, jac_new, cost_new
            mu = max(mu / 10, 1e-12)
            if converged:
                break
        else:
            mu *= 10
            if mu > 1e12:
                break
    return w


def demo_features(x_fit):
    """CCL's component demo basis: 16 normalised Gaussian RBFs on a 4×4 grid
    over the training data's box, s² = (mean distance between centres)²
    (the demo's `generate_grid_centres` and `model.s2`)."""
    per_axis = int(round(16 ** (1.0 / x_fit.shape[1])))
    axes = [np.linspace(x_fit[:, d].min(), x_fit[:, d].max(), per_axis)
            for d in range(x_fit.shape[1])]
    centres = np.stack(np.meshgrid(*axes), -1).reshape(-1, x_fit.shape[1])
    distance = np.sqrt(((centres[:, None] - centres[None]) ** 2).sum(-1))
    s2 = distance.mean() ** 2

    def phi(x):
        d2 = ((x[:, None, :] - centres[None, :, :]) ** 2).sum(-1)
        b = np.exp(-0.5 * d2 / s2)
        return b / b.sum(1, keepdims=True)
    return phi


def component(train, test):
    dim = dimension(train)
    x, u = columns(train, "x", dim), columns(train, "u", dim)
    start, cpu = time.perf_counter(), time.process_time()
    phi = demo_features(x)
    b = phi(x)
    k = b.shape[1]
    # CCL's learn_model_dir: regression of u on b through the eigenvalues
    # of BᵀB + 1e-8 I above 1e-8.
    values, vectors = np.linalg.eigh(b.T @ b + 1e-8 * np.eye(k))
    keep = values > 1e-8
    w0 = (vectors[:, keep] / values[keep]) @ vectors[:, keep].T @ (b.T @ u)

    def rj(flat):
        w = flat.reshape(k, dim)
        v = b @ w
        norm = np.sqrt((v * v).sum(1)) + 1e-300
        r = ((u * v).sum(1) - (v * v).sum(1)) / norm
        g = (u - 2 * v) / norm[:, None] - (r / norm ** 2)[:, None] * v
        jac = (b[:, :, None] * g[:, None, :]).reshape(len(u), k * dim)
        return r, jac
    # lsqnonlin's settings in ccl_learnv_ncl: MaxIter 1000, TolFun 1e-9.
    w = levenberg_marquardt(rj, w0.ravel(), iterations=1000,
                            tolerance=1e-9).reshape(k, dim)
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu
    xt, vt = columns(test, "x", dim), columns(test, "v", dim)
    vhat = phi(xt) @ w
    var = ((vt - vt.mean(0)) ** 2).mean(0).sum()
    nupe = ((vt - vhat) ** 2).sum() / (len(vt) * var)
    return {"seconds": seconds, "cpu_seconds": cpu_seconds, "nupe_v": nupe}


def hyperspherical(theta):
    """Unit vectors from D − 1 angles per sample (n×(D−1) → n×D)."""
    n, m = theta.shape
    alpha = np.ones((n, m + 1))
    for i in range(m):
        alpha[:, i] *= np.cos(theta[:, i])
        alpha[:, i + 1:] *= np.sin(theta[:, i])[:, None]
    return alpha


def constraint(train, test, seed=1):
    dim = dimension(train)
    x, u = columns(train, "x", dim), columns(train, "u", dim)
    start, cpu = time.perf_counter(), time.process_time()
    scale = np.abs(x).max() * 1.1
    b = grid_features(x / scale)
    k = b.shape[1]
    rng = np.random.default_rng(seed)
    w0 = rng.uniform(0, np.pi, (k, dim - 1)).ravel()  # one random start

    def residual(flat):
        alpha = hyperspherical(b @ flat.reshape(k, dim - 1))
        return (alpha * u).sum(1)

    def rj(flat):  # forward differences, as CCL
        r = residual(flat)
        h = 1e-6
        jac = np.empty((len(r), flat.size))
        for i in range(flat.size):
            step = flat.copy()
            step[i] += h
            jac[:, i] = (residual(step) - r) / h
        return r, jac

    w = levenberg_marquardt(rj, w0)
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu
    xt, ut = columns(test, "x", dim), columns(test, "u", dim)
    alpha = hyperspherical(grid_features(xt / scale) @ w.reshape(k, dim - 1))
    nhat = np.eye(dim)[None] - alpha[:, :, None] * alpha[:, None, :]
    out = {"seconds": seconds, "cpu_seconds": cpu_seconds}
    du = ut - np.einsum("nij,nj->ni", nhat, ut)
    out["npoe"] = (du ** 2).sum() / (len(ut) * ((ut - ut.mean(0)) ** 2).mean(0).sum())
    if "a1" in test and "N1_1" in test:
        a, n = columns(test, "a", dim), projections(test, dim)
        na = np.einsum("nij,nj->ni", n, a)
        diff = na - np.einsum("nij,nj->ni", nhat, a)
        out["nppe"] = (diff ** 2).sum() / (len(a) * ((na - na.mean(0)) ** 2).mean(0).sum())
    return out


def main():
    kind, train, test = sys.argv[1], load(sys.argv[2]), load(sys.argv[3])
    result = component(train, test) if kind == "component" else constraint(train, test)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
