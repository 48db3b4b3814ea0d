// Accuracy metrics, one definition used everywhere (docs/metrics.md).
//
// With n = 1…N test samples and population variances:
//   nUPE = Σ‖a_n − â_n‖² / (N · Σ_d var_d(a))
//   nCPE = Σ‖N_n (a_n − â_n)‖² / (N · Σ_d var_d(N a))
//   potential error = RMS of φ − φ̂ after removing the best constant offset
//   nOCE = Σ‖u_n − N_n â_n‖² / (N · Σ_d var_d(u))  (no ground truth needed)
// For learnt constraints and null-space components (raw data, no ground
// truth needed for the first and third):
//   nPOE = Σ‖u_n − N̂_n u_n‖² / (N · Σ_d var_d(u))
//   nPPE = Σ‖N_n a_n − N̂_n a_n‖² / (N · Σ_d var_d(N a))
//   nNPE = Σ‖P_v̂ u_n − v̂_n‖² / (N · Σ_d var_d(u)),  P_v = v vᵀ/‖v‖²
// and nUPE of v (Nupe(v, v̂)) when the data has v columns.
// A zero normaliser (constant ground truth or observed actions) or a value
// beyond double range is reported as an InputError, never as NaN or
// infinity; nUPE, nCPE and the potential error are computed on scaled
// values, so any finite data (|a| up to 1e308) give the ratio. Arrays of
// different sizes throw std::invalid_argument.
#ifndef NULLSPACE_DATASETS_METRICS_H_
#define NULLSPACE_DATASETS_METRICS_H_

#include <string>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>

namespace nullspace {

// Normalised unconstrained policy error. `truth` and `estimate` are N×D.
double Nupe(const ConstRowMatrixRef& truth, const ConstRowMatrixRef& estimate);

// Normalised constrained policy error; `projection` is N×D² as in Dataset.
double Ncpe(const ConstRowMatrixRef& truth, const ConstRowMatrixRef& estimate,
            const ConstRowMatrixRef& projection);

// Normalised observed constrained error: the prediction, projected by each
// sample's N, against the observed action u itself. Needs no ground truth,
// so held-out real recordings can be scored; equals nCPE when u = N a
// exactly. `observed` and `estimate` are N×D, `projection` N×D².
double Noce(const ConstRowMatrixRef& observed,
            const ConstRowMatrixRef& estimate,
            const ConstRowMatrixRef& projection);
// Normalised projected observation error of an estimated projection N̂
// (N×D², as Dataset's N columns) on observations u.
double Npoe(const ConstRowMatrixRef& u,
            const ConstRowMatrixRef& estimated_projection);

// Normalised projected policy error: true policy a, true and estimated
// projections.
double Nppe(const ConstRowMatrixRef& a, const ConstRowMatrixRef& projection,
            const ConstRowMatrixRef& estimated_projection);

// Normalised null-space projection error of an estimated component v̂ on raw
// commands u (v̂_n = 0 contributes ‖v̂_n‖² = 0, P_0 = 0).
double Nnpe(const ConstRowMatrixRef& u,
            const ConstRowMatrixRef& estimated_component);

// RMS difference of two potentials after removing the best constant offset
// (their mean difference).
double PotentialError(const VectorXd& truth, const VectorXd& estimate);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_METRICS_H_
