#include "datasets/robot/robot_projector.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <limits>

#include "base/parallel_for.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

using internal::ParallelFor;

RobotProjector::RobotProjector(const RobotSource& source,
                               const std::vector<std::string>& constraints,
                               const std::string& problem,
                               const RobotWeighting& weighting)
    : robot_(RobotModel::FromSource(source)), weighting_(weighting) {
  try {
    constraints_ = ParseRobotConstraints(constraints, robot_);
  } catch (const InputError& e) {
    ThrowInputError(problem, std::string("constraints: ") + e.what());
  }
  if (weighting_.kind == RobotWeighting::kDiagonal &&
      static_cast<int>(weighting_.diagonal.size()) != robot_.dof()) {
    ThrowInputError(
        problem,
        "robot.weight has " + std::to_string(weighting_.diagonal.size()) +
            " diagonal entries but the robot's chain " + robot_.base() + " → " +
            robot_.tip() + " has " + std::to_string(robot_.dof()) + " joints");
  }
  if ((weighting_.kind == RobotWeighting::kRac ||
       weighting_.kind == RobotWeighting::kOperationalSpace) &&
      !robot_.has_inertia()) {
    ThrowInputError(robot_.source(),
                    "robot.weight: rac and osf need the links' inertias (the "
                    "URDF has no <inertial> elements)");
  }
}

void RobotProjector::Fill(Dataset* data, int threads) const {
  const int dim = robot_.dof();
  if (data->dim != dim) {
    ThrowInputError(data->path,
                    "the data have D = " + std::to_string(data->dim) +
                        " state columns but the robot's chain " +
                        robot_.base() + " → " + robot_.tip() + " (" +
                        robot_.source() + ") has " + std::to_string(dim) +
                        " joints");
  }
  if (!data->has_constraint()) {
    ThrowInputError(data->path,
                    "no 'constraint' column (needed for 'projection: robot')");
  }
  const int64_t count = static_cast<int64_t>(constraints_.size());
  for (int64_t n = 0; n < data->size(); ++n) {
    const int64_t c = data->constraint[static_cast<size_t>(n)];
    if (c < 0 || c >= count) {
      ThrowInputError(data->path, data->LineOf(n), 0,
                      "constraint index " + std::to_string(c) +
                          " is out of range (the problem lists " +
                          std::to_string(count) + " constraints: 0…" +
                          std::to_string(count - 1) + ")");
    }
  }
  data->projection.resize(data->size(), int64_t{dim} * dim);
  std::atomic<int64_t> first_failure{std::numeric_limits<int64_t>::max()};
  const auto work = [&](int64_t begin, int64_t end) {
    const RobotModel robot = robot_;  // KDL's solvers are per thread
    NullSpaceProjection projector;
    projector.set_factorization(factorization_);
    Eigen::MatrixXd jacobian;
    // A diagonal W⁻¹ = G Gᵀ: G = W^{-1/2}.
    Eigen::MatrixXd factor, factor_inverse;
    if (weighting_.kind == RobotWeighting::kDiagonal) {
      const Eigen::Map<const Eigen::VectorXd> w(weighting_.diagonal.data(),
                                                dim);
      factor = w.cwiseSqrt().cwiseInverse().asDiagonal();
      factor_inverse = w.cwiseSqrt().asDiagonal();
    }
    Eigen::VectorXd q(dim);
    for (int64_t n = begin; n < end; ++n) {
      q = data->x.row(n).transpose();
      const RobotConstraint& c =
          constraints_[static_cast<size_t>(data->constraint[n])];
      c.Jacobian(robot, q, &jacobian);
      switch (weighting_.kind) {
        case RobotWeighting::kIdentity:
          projector.Compute(jacobian);
          data->Projection(n) = projector.projection();
          break;
        case RobotWeighting::kDiagonal:
          projector.ComputeWithFactor(jacobian, factor, factor_inverse);
          data->Projection(n) = projector.projection();
          break;
        case RobotWeighting::kRac:
        case RobotWeighting::kOperationalSpace: {
          const Eigen::MatrixXd mass = robot.MassMatrix(q);
          if (Eigen::LLT<Eigen::MatrixXd>(mass).info() != Eigen::Success) {
            // Keep the first such sample (threads race for it).
            int64_t seen = first_failure.load();
            while (n < seen && !first_failure.compare_exchange_weak(seen, n)) {
            }
            data->Projection(n).setIdentity();
            break;
          }
          // N of seed eq. 4 for the task rows J (the torques' b plays no
          // part in N).
          data->Projection(n) =
              ComputeForceCommand(mass, Eigen::VectorXd::Zero(dim), jacobian,
                                  Eigen::VectorXd::Zero(jacobian.rows()),
                                  weighting_.kind == RobotWeighting::kRac
                                      ? ForceWeighting::kRac
                                      : ForceWeighting::kOperationalSpace)
                  .projection;
          break;
        }
      }
    }
  };
  ParallelFor(data->size(), threads, /*min_per_worker=*/2000, work);
  if (first_failure.load() != std::numeric_limits<int64_t>::max()) {
    ThrowInputError(data->path, data->LineOf(first_failure.load()), 0,
                    std::string("the mass matrix of ") + robot_.source() +
                        " is not positive definite at this state (robot."
                        "weight: rac and osf need M(q) from the URDF's "
                        "inertias)");
  }
}

}  // namespace nullspace
