// Everything a user of nullspace needs: data sets and their files, problems,
// Solve, models and model files, metrics, simulators.
//
//   #include <nullspace/nullspace.h>
//
// Generated from NULLSPACE_PUBLIC_HEADERS (cmake/sources.cmake); add a
// public header there and here.
#ifndef NULLSPACE_NULLSPACE_H_
#define NULLSPACE_NULLSPACE_H_

#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>
#include <nullspace/base/matrix.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/column_mapping.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/generate_spec_file.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/datasets/io/shards.h>
#include <nullspace/datasets/io/velocity_estimate.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/datasets/robot/robot_replay.h>
#include <nullspace/datasets/robot/robot_simulation.h>
#include <nullspace/datasets/robot/robot_source.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/constraint_schedule.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/generate_flags.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/raw_presets.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>
#include <nullspace/datasets/simulation/task_constraint.h>
#include <nullspace/models/constraint_model.h>
#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/models/local_linear_policy.h>
#include <nullspace/models/method.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/policy_model.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/methods/integrate_streaming.h>
#include <nullspace/solvers/methods/policy_streaming.h>
#include <nullspace/solvers/selection/model_size_check.h>
#include <nullspace/solvers/solve.h>
#include <nullspace/solvers/solve_summary.h>
#include <nullspace/solvers/streamed_file.h>
#include <nullspace/solvers/streaming_solve.h>
#include <nullspace/version.h>

#endif  // NULLSPACE_NULLSPACE_H_
