#include "datasets/robot/robot_projector.h"

#include <algorithm>
#include <thread>

#include "base/error.h"
#include "datasets/null_space_projection.h"

namespace nullspace {

RobotProjector::RobotProjector(const RobotSource& source,
                               const std::vector<std::string>& constraints,
                               const std::string& problem)
    : robot_(RobotModel::FromSource(source)) {
  try {
    constraints_ = ParseRobotConstraints(constraints, robot_);
  } catch (const InputError& e) {
    ThrowInputError(problem, std::string("constraints: ") + e.what());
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
  const auto work = [&](int64_t begin, int64_t end) {
    const RobotModel robot = robot_;  // KDL's solvers are per thread
    NullSpaceProjection projector;
    Eigen::MatrixXd jacobian;
    for (int64_t n = begin; n < end; ++n) {
      const Eigen::VectorXd q = data->x.row(n).transpose();
      const RobotConstraint& c =
          constraints_[static_cast<size_t>(data->constraint[n])];
      c.Jacobian(robot, q, &jacobian);
      projector.Compute(jacobian);
      data->Projection(n) = projector.projection();
    }
  };
  const int64_t size = data->size();
  int workers =
      threads > 0
          ? threads
          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers = static_cast<int>(std::clamp<int64_t>(size / 2000, 1, workers));
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) {
    pool.emplace_back(work, size * t / workers, size * (t + 1) / workers);
  }
  work(0, size / workers);
  for (std::thread& t : pool) t.join();
}

}  // namespace nullspace
