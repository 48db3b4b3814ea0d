// The subcommands of the `nullspace` app. Each returns the process exit
// status and throws InputError for bad input (printed by main as
// "error: ..."). Flags are gflags, defined in the command's own file (or in
// main.cc when shared).
#ifndef NULLSPACE_APP_COMMANDS_H_
#define NULLSPACE_APP_COMMANDS_H_

#include <string>
#include <vector>

#include <nullspace/datasets/robot/robot_source.h>
#include <nullspace/models/model_file.h>

namespace nullspace {

struct Command {
  const char* name;
  const char* summary;
  const char* usage;  // full --help text
  // Shared flags (defined in main.cc) that this command takes.
  std::vector<std::string> shared_flags;
  // Source files all of whose gflags belong to this command.
  std::vector<std::string> flag_files;
  int (*run)(const std::vector<std::string>& positional);
};

int RunSolve(const std::vector<std::string>& positional);
int RunPredict(const std::vector<std::string>& positional);
int RunEvaluate(const std::vector<std::string>& positional);
int RunGenerate(const std::vector<std::string>& positional);
int RunSimulate(const std::vector<std::string>& positional);
// simulate on a URDF robot (simulate_robot.cc): the robot of --robot or of
// the model file, empty when neither names one.
RobotSource RobotOfSimulation();
// The comma-separated numbers of flag --`flag` (simulate's --start, …);
// InputError naming the flag for one that is not a number.
std::vector<double> FlagNumbers(const std::string& flag,
                                const std::string& text);
// simulate replays a policy: component and constraint models are refused.
void RequirePolicyModel(const ModelFile& model);
int RunSimulateRobot(const RobotSource& robot,
                     const std::vector<std::string>& tasks);

extern const char kSolveUsage[];
extern const char kPredictUsage[];
extern const char kEvaluateUsage[];
extern const char kGenerateUsage[];
extern const char kSimulateUsage[];

}  // namespace nullspace

#endif  // NULLSPACE_APP_COMMANDS_H_
