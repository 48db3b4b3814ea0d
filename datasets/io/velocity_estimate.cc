#include "datasets/io/velocity_estimate.h"

#include <glog/logging.h>

#include <set>
#include <sstream>

#include <nullspace/base/error.h>

namespace nullspace {
namespace {

// The weights w of d/dt at `s` of the quadratic through (t0, t1, t2):
// p'(s) = w0 f0 + w1 f1 + w2 f2 (the derivatives of the Lagrange basis).
Eigen::Vector3d QuadraticDerivativeWeights(double t0, double t1, double t2,
                                           double s) {
  return {((s - t1) + (s - t2)) / ((t0 - t1) * (t0 - t2)),
          ((s - t0) + (s - t2)) / ((t1 - t0) * (t1 - t2)),
          ((s - t0) + (s - t1)) / ((t2 - t0) * (t2 - t1))};
}

std::string Number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace

RowMatrix EstimateVelocities(const Dataset& data, int window) {
  CHECK(data.has_t());
  CHECK_GE(window, 1);
  const int64_t n = data.size();
  RowMatrix v(n, data.dim);
  RowMatrix smoothed;
  if (window > 1) smoothed.resize(n, data.dim);
  std::set<int64_t> seen;
  for (int64_t begin = 0; begin < n;) {
    int64_t end = begin + 1;
    if (data.has_traj()) {
      const int64_t id = data.traj[static_cast<size_t>(begin)];
      if (!seen.insert(id).second) {
        ThrowInputError(data.path, data.LineOf(begin), 0,
                        "trajectory " + std::to_string(id) +
                            " continues after another trajectory: 'u: "
                            "derivative' needs the rows of one trajectory "
                            "consecutive");
      }
      while (end < n && data.traj[static_cast<size_t>(end)] == id) ++end;
    } else {
      end = n;
    }
    const int64_t size = end - begin;
    if (size < 2) {
      ThrowInputError(
          data.path, data.LineOf(begin), 0,
          "'u: derivative' needs at least 2 samples per "
          "trajectory; trajectory " +
              (data.has_traj()
                   ? std::to_string(data.traj[static_cast<size_t>(begin)])
                   : std::string("(the whole file)")) +
              " has 1");
    }
    for (int64_t i = begin + 1; i < end; ++i) {
      if (!(data.t(i) > data.t(i - 1))) {
        ThrowInputError(data.path, data.LineOf(i), 0,
                        "'u: derivative' needs increasing times within a "
                        "trajectory: t = " +
                            Number(data.t(i)) +
                            " follows t = " + Number(data.t(i - 1)));
      }
    }
    if (size == 2) {
      const Eigen::RowVectorXd slope =
          (data.x.row(begin + 1) - data.x.row(begin)) /
          (data.t(begin + 1) - data.t(begin));
      v.row(begin) = slope;
      v.row(begin + 1) = slope;
    } else {
      for (int64_t i = begin; i < end; ++i) {
        // The three samples around i, shifted inwards at the ends.
        const int64_t first = std::clamp<int64_t>(i - 1, begin, end - 3);
        const Eigen::Vector3d w = QuadraticDerivativeWeights(
            data.t(first), data.t(first + 1), data.t(first + 2), data.t(i));
        v.row(i) = w(0) * data.x.row(first) + w(1) * data.x.row(first + 1) +
                   w(2) * data.x.row(first + 2);
      }
    }
    if (window > 1) {
      const int64_t half = window / 2;
      for (int64_t i = begin; i < end; ++i) {
        const int64_t from = std::max(begin, i - half);
        const int64_t to = std::min(end, i + half + 1);
        smoothed.row(i) = v.middleRows(from, to - from).colwise().mean();
      }
    }
    begin = end;
  }
  return window > 1 ? smoothed : v;
}

}  // namespace nullspace
