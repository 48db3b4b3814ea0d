#!/usr/bin/env python3
"""The baseline for bench/scale: a plain numpy least-squares fit.

Fits the same Gaussian RBF potential as nullspace (the centres and width
taken from a nullspace model file, so both fit the same model) through the
known-projection residual N_n ∇φ(x_n) − u_n, or the unknown-projection
residual c_n(û_nᵀ∇φ(x_n) − ‖u_n‖) (c_n = min(1, ‖u_n‖/RMS ‖u‖), as nullspace
weighs it), by building the dense design matrix and
solving the ridge normal equations with numpy.linalg.solve. The data is
loaded first and not timed: the timed part works on in-memory arrays.

Ridge convention, checked against solvers/linalg/linear_least_squares.h: both
solve (BᵀB + λ·R·P) w = Bᵀy, P = I or, when the model file's "penalty" is
"rkhs", the kernel matrix Ψ_jk = ψ_j(c_k) (solvers/selection/rkhs_penalty.h), with
R the number of residual rows (N·D with the projection known, the samples
with u ≠ 0 without), λ the model file's "regularization". nullspace truncates its Gaussians at ψ < 1e-8 (see
docs/performance.md); the difference is far below the nUPE reported.

With --method policy it fits a general policy a(x) = Wᵀφ(x) instead
(normalised Gaussian features φ_k = ψ_k/Σ_j ψ_j, centres and width from the
model file) the way a user writes CCL's ccl_learnp_pi objective: the dense
Kronecker design matrix (rows kron(φ_n, N_n,i) with the projection known,
one row kron(φ_n, c_n û_n) without, c_n = ‖u_n‖/max ‖u‖ as nullspace weighs
the inconsistency residual), then numpy.linalg.solve on the ridge normal
equations (BᵀB + λ·R·I) w = Bᵀy.

Prints one JSON line: {"seconds": ..., "cpu_seconds": ..., "nupe": ...,
"peak_mb": ...} (cpu_seconds: of the fit, all threads).
"""
import argparse
import json
import os
import resource
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_table import columns, load  # noqa: E402


def basis_gradients(x, centres, width):
    """G[n, k, d] = ∂ψ_k/∂x_d at x_n."""
    diff = x[:, None, :] - centres[None, :, :]
    psi = np.exp(-0.5 * np.sum(diff * diff, axis=2) / width**2)
    return -psi[:, :, None] * diff / width**2


def features(x, centres, width):
    """φ[n, k]: normalised Gaussians at x_n."""
    diff = x[:, None, :] - centres[None, :, :]
    psi = np.exp(-0.5 * np.sum(diff * diff, axis=2) / width**2)
    return psi / psi.sum(axis=1, keepdims=True)


class Problem:
    """The model file's centres, width and ridge and the in-memory data."""

    def __init__(self, args):
        model = json.load(open(args.model))
        self.centres = np.array(model["model"]["centres"])
        self.width = float(model["model"]["width"])
        hyper = model["hyperparameters"]
        self.ridge = float(hyper.get("regularization", 1e-8))
        self.penalty = hyper.get("penalty", "ridge")
        self.dim = dim = self.centres.shape[1]
        train = load(args.train)
        test = load(args.test)
        self.x = columns(train, "x", dim)
        self.u = columns(train, "u", dim)
        self.n = self.x.shape[0]
        self.known = args.projection == "known"
        if self.known:
            self.projection = np.stack(
                [train[f"N{r + 1}_{c + 1}"]
                 for r in range(dim) for c in range(dim)],
                axis=1).reshape(self.n, dim, dim)
        self.x_test = columns(test, "x", dim)
        self.a_test = columns(test, "a", dim)

    def report(self, seconds, cpu_seconds, predicted):
        """Prints the JSON line of the module docstring."""
        variance = np.sum(np.var(self.a_test, axis=0))
        nupe = float(np.mean(np.sum((self.a_test - predicted) ** 2, axis=1))
                     / variance)
        peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        print(json.dumps({"seconds": seconds, "cpu_seconds": cpu_seconds,
                          "nupe": nupe, "peak_mb": peak_mb}))


def fit_policy(p):
    """The ccl_learnp_pi objective: dense Kronecker design, normal equations."""
    k, dim, n = p.centres.shape[0], p.dim, p.n
    phi = features(p.x, p.centres, p.width)  # n × K
    if p.known:
        # Row (n, i), column (k, d): φ_k(x_n) N_n[i, d].
        design = np.einsum("nk,nid->nikd", phi, p.projection).reshape(
            n * dim, k * dim)
        target = p.u.reshape(-1)
    else:
        norms = np.linalg.norm(p.u, axis=1)
        keep = norms > 1e-12 * norms.max()
        weight = norms[keep] / norms.max()
        directions = weight[:, None] * p.u[keep] / norms[keep, None]
        design = np.einsum("nk,nd->nkd", phi[keep], directions).reshape(
            -1, k * dim)
        target = weight * norms[keep]
    normal = design.T @ design + p.ridge * design.shape[0] * np.eye(k * dim)
    weights = np.linalg.solve(normal, design.T @ target).reshape(k, dim)
    return lambda x: features(x, p.centres, p.width) @ weights


def fit_potential(p):
    """The RBF potential through the projected-gradient residual."""
    gradients = basis_gradients(p.x, p.centres, p.width)  # n × K × D
    if p.known:
        design = np.einsum("nrd,nkd->nrk", p.projection, gradients)
        design = design.reshape(p.n * p.dim, -1)
        target = p.u.reshape(-1)
    else:
        # As problems/rows/potential_rows.h: samples with u ≠ 0, each row weighted
        # by c = min(1, ‖u‖/s), s the RMS of ‖u‖ over all samples.
        norms = np.linalg.norm(p.u, axis=1)
        keep = norms > 1e-12 * norms.max()
        scale = np.sqrt(np.sum(norms**2) / p.n)
        weight = np.minimum(1.0, norms[keep] / scale)
        directions = weight[:, None] * p.u[keep] / norms[keep, None]
        design = np.einsum("nd,nkd->nk", directions, gradients[keep])
        target = weight * norms[keep]
    if p.penalty == "rkhs":
        # λ‖φ‖²_H = λ wᵀΨw, Ψ the Gaussian kernel at the centres.
        diff = p.centres[:, None, :] - p.centres[None, :, :]
        penalty_matrix = np.exp(-0.5 * np.sum(diff * diff, axis=2)
                                / p.width**2)
    else:
        penalty_matrix = np.eye(design.shape[1])
    normal = design.T @ design + p.ridge * design.shape[0] * penalty_matrix
    weights = np.linalg.solve(normal, design.T @ target)
    return lambda x: np.einsum("nkd,k->nd",
                               basis_gradients(x, p.centres, p.width), weights)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--train", required=True)
    parser.add_argument("--test", required=True)
    parser.add_argument("--model", required=True, help="nullspace model file")
    parser.add_argument("--projection", choices=["known", "unknown"],
                        default="known")
    parser.add_argument("--method", choices=["potential", "policy"],
                        default="potential")
    args = parser.parse_args()
    problem = Problem(args)  # loading is not timed
    fit = fit_policy if args.method == "policy" else fit_potential
    start = time.perf_counter()
    cpu_start = time.process_time()
    predict = fit(problem)
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu_start
    problem.report(seconds, cpu_seconds, predict(problem.x_test))
    return 0


if __name__ == "__main__":
    sys.exit(main())
