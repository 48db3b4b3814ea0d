// Raw-command data sets with ground truth, for component and constraint
// learning (Towell et al. 2010; Lin et al. 2015) and their tests: the CCL
// library's toy set-ups, and raw recording of any RMRC simulation.
//
// Every set records x, u, the true N (N columns), a and v = N a (v
// columns); the task Jacobian J where the constraint is a task selection.
//
//   component toy  `samples` points x ~ U[−1, 1]², one fixed random
//                  constraint A ~ U[0, 1]^{1×2} (drawn from
//                  `constraint_seed`, so that sets of other seeds share it
//                  and can test a model of v = N a),
//                  raw command u = A⁺b_n + N a(x) + noise·ε with task
//                  values b_n ~ U[−1, 1]; policies of policy.h (linear
//                  attractor, limit cycle, sinusoid). CCL: 500 points,
//                  noise 0.01.
//   parabola       trajectories on the parabola x₂ = 2x₁², constraint
//                  A(x) ∝ [4x₁, −1] (the curve's normal), null-space motion
//                  u = N(x) a(x) (+ noise) with the linear attractor
//                  a = −x, x_{t+1} = x_t + dt·u_t; starts x₁ ~ U[−1, 1].
//   two-link task  a planar arm with two unit links, q ∈ R², hand Jacobian
//                  J(q) (2×2, J columns), constraint A = Λ J with Λ = e_rᵀ
//                  selecting task row r (the hand's x or y), motions
//                  u = N(q) a(q), a = −(q − c), along trajectories.
//   RecordRawCommands  u := u_task + u for a simulation's trace (the
//                  generate command's `--record raw`), v := N a.
#ifndef NULLSPACE_DATASETS_SIMULATION_RAW_PRESETS_H_
#define NULLSPACE_DATASETS_SIMULATION_RAW_PRESETS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/generate_flags.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/presets.h>

namespace nullspace {

struct ComponentToyOptions {
  ToyPolicy policy = ToyPolicy::kLinear;
  uint64_t seed = 1;             // points, task values, noise
  uint64_t constraint_seed = 1;  // the fixed constraint A
  int samples = 500;
  double noise = 0.01;
};
Dataset GenerateComponentToy(const ComponentToyOptions& options);

struct ParabolaOptions : TrajectoryPresetOptions {
  ParabolaOptions() { steps = 25; }
};
Dataset GenerateParabola(const ParabolaOptions& options);

struct TwoLinkTaskOptions : TrajectoryPresetOptions {
  int task_row = 0;  // r: 0 the hand's x, 1 its y
};
Dataset GenerateTwoLinkTask(const TwoLinkTaskOptions& options);

// Turns a recorded data set (u = N a + noise, N and a columns) into raw
// commands: v = N a, u = u_task + u. `u_task` is N×D (RmrcTrace::u_task).
// Throws InputError when the data lack N or a columns or sizes differ.
void RecordRawCommands(const RowMatrix& u_task, Dataset* data);

// The presets above by name (component_toy, parabola, two_link_task).
bool IsRawPreset(const std::string& preset);
// `generate PRESET` for them: the flags each takes (others are refused),
// `summary` as GenerateFromPreset's. Throws InputError.
Dataset GenerateRawPreset(const std::string& preset, const GenerateFlags& flags,
                          std::string* summary);

// GenerateFromSpec, and with `record` "raw" the raw commands
// (RecordRawCommands of the simulation's task commands). Throws InputError
// for another `record` value or force control.
Dataset GenerateRecording(const GenerateSpec& spec,
                          const std::optional<std::string>& record);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_RAW_PRESETS_H_
