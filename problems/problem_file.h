// Problem files: one YAML file describes one learning problem
// (docs/interface.md). `ReadProblemFile` validates every key: unknown keys,
// wrong types and bad values are InputErrors that name the file, line, column
// and key. Paths inside a problem file are relative to its folder and are
// returned resolved.
#ifndef NULLSPACE_PROBLEMS_PROBLEM_FILE_H_
#define NULLSPACE_PROBLEMS_PROBLEM_FILE_H_

#include <optional>
#include <string>
#include <vector>

#include <nullspace/datasets/io/column_mapping.h>
#include <nullspace/datasets/robot/robot_source.h>
#include <nullspace/models/method.h>

namespace nullspace {

// method: constraint — how the rows A(x) depend on the state.
enum class ConstraintForm {
  kConstant,  // A constant (closed form)
  kState,     // A(x) from an RBF model of the rows
  kTask,      // A(x) = Λ(x) J(x), J from the data's J columns
};
// What the `u` columns hold: the null-space part (the default) or the raw
// command u_task + N a (policy and potential then run component →
// constraint → the method with the learnt N).
enum class Observations { kNullSpace, kRaw };
enum class IntegrationRule { kEuler, kTrapezoid };
enum class LossKind { kNone, kHuber, kCauchy };
enum class ModelType { kRbf, kLocalLinear };
// The penalty λ weighs (docs/potential.md): kAuto = RKHS norm of the
// potential when the problem is small enough to whiten, else the ridge.
enum class PenaltyKind { kAuto, kRkhs, kRidge };
// How the linear least-squares system is solved; kAuto picks by problem
// shape and the choice is reported.
enum class LinearSolverKind {
  kAuto,
  kDenseQr,               // Ceres DENSE_QR
  kDenseNormalCholesky,   // Ceres DENSE_NORMAL_CHOLESKY
  kSparseNormalCholesky,  // Ceres SPARSE_NORMAL_CHOLESKY (SuiteSparse)
  kNormalEquations,       // accumulated normal equations, no Jacobian
};

const char* ToString(IntegrationRule rule);
const char* ToString(LossKind loss);
const char* ToString(ModelType type);
const char* ToString(PenaltyKind penalty);
const char* ToString(LinearSolverKind kind);
const char* ToString(ConstraintForm form);
const char* ToString(Observations observations);
// Each returns false for an unknown name.
bool FromString(const std::string& name, IntegrationRule* rule);
bool FromString(const std::string& name, LossKind* loss);
bool FromString(const std::string& name, ModelType* type);
bool FromString(const std::string& name, PenaltyKind* penalty);
bool FromString(const std::string& name, LinearSolverKind* kind);
bool FromString(const std::string& name, ConstraintForm* form);
bool FromString(const std::string& name, Observations* observations);

// The `model:` section. An empty optional means `auto`.
struct ModelSpec {
  ModelType type = ModelType::kRbf;
  std::optional<int> centres;                // number of basis functions
  std::optional<double> width;               // Gaussian σ, > 0
  std::optional<double> regularization;      // penalty weight λ, >= 0
  PenaltyKind penalty = PenaltyKind::kAuto;  // potential and integrate
};

// The `solver:` section.
struct SolverSpec {
  LossKind loss = LossKind::kNone;
  double loss_scale = 1.0;  // > 0, in units of the residual
  int max_iterations = 100;
  int threads = 0;  // 0: all cores
  LinearSolverKind linear_solver = LinearSolverKind::kAuto;
};

// The `constraint:` section (method: constraint).
struct ConstraintSpec {
  ConstraintForm form = ConstraintForm::kConstant;
  std::optional<int> rows;  // k; empty: auto (held-out choice)
  int starts = 4;           // form state/task: initial guesses tried
};

struct ProblemSpec {
  std::string path;  // the problem file itself
  std::string data;  // resolved data path (the first shard's when several)
  // Every data file, resolved and globs expanded (datasets/io/shards.h); empty
  // in a spec built by hand: then `data` alone.
  std::vector<std::string> data_shards;
  // `columns:`: which columns or datasets hold x, u, … (default: the
  // interface's names).
  ColumnMapping columns;
  Method method = Method::kPotential;
  ProjectionMode projection = ProjectionMode::kAuto;
  IntegrationRule integration = IntegrationRule::kTrapezoid;
  double tolerance = 0.0;     // euclid: states this close are one point
  std::string reconstructed;  // euclid: resolved path, empty for none
  ModelSpec model;
  SolverSpec solver;
  ConstraintSpec constraint;
  Observations observations = Observations::kNullSpace;
  // `projection: FILE.json`: a constraint model whose N(x) is the known
  // projection (resolved path; projection is then kKnown).
  std::string projection_model;
  std::string output;                    // resolved path of the model file
  unsigned seed = 1;                     // k-means and validation splits
  RobotSource robot;                     // projection: robot (urdf resolved)
  RobotWeighting robot_weight;           // robot.weight: W of J⁺ (default I)
  std::vector<std::string> constraints;  // what `constraint` indexes
};

// The data files of `spec`: data_shards, or `data` when that is empty.
std::vector<std::string> DataFiles(const ProblemSpec& spec);

// Reads and validates a problem file. Throws InputError.
ProblemSpec ReadProblemFile(const std::string& path);

// Parses problem-file text; `path` is used for messages and to resolve
// relative paths. Throws InputError.
ProblemSpec ParseProblem(const std::string& text, const std::string& path);

}  // namespace nullspace

#endif  // NULLSPACE_PROBLEMS_PROBLEM_FILE_H_
