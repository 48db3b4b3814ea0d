// nullspace: learn null-space policies from constrained demonstrations.
//
// Dispatches to the subcommands in app/*_command.cc. Every failure caused by
// input ends here as one line "error: ..." on stderr and exit status 1.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/error.h"
#include "nullspace/version.h"
#include "solvers/blas.h"

// Flags shared by several commands.
DEFINE_string(output, "", "Output file (solve: the model; predict: the CSV).");
DEFINE_int32(threads, -1,
             "Threads for solve (0: all cores; default: the "
             "problem file's solver.threads).");
DEFINE_string(model, "", "Model file written by solve.");
DEFINE_string(input, "", "CSV file with the x columns to predict at.");
DEFINE_string(data, "", "CSV test data with ground truth a (and N, phi).");

namespace nullspace {
namespace {

const char kMainUsage[] =
    "nullspace: learn null-space policies from constrained demonstrations\n"
    "\n"
    "usage:\n"
    "  nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]\n"
    "  nullspace predict --model MODEL.json --input POINTS.csv --output "
    "OUT.csv\n"
    "  nullspace evaluate --model MODEL.json --data TEST.csv\n"
    "  nullspace generate [PRESET] --output DATA.csv [flags]\n"
    "  nullspace simulate --model MODEL.json --output DIR [flags]\n"
    "  nullspace --help | nullspace COMMAND --help\n"
    "\n"
    "commands:\n";

std::vector<Command> Commands() {
  return {
      {"solve",
       "learn a model from a problem file",
       kSolveUsage,
       {"output", "threads"},
       {},
       RunSolve},
      {"predict",
       "evaluate a model at the states of a CSV file",
       kPredictUsage,
       {"model", "input", "output"},
       {},
       RunPredict},
      {"evaluate",
       "print nUPE, nCPE and the potential error on test data",
       kEvaluateUsage,
       {"model", "data"},
       {},
       RunEvaluate},
      {"generate",
       "simulate constrained demonstrations (arms, toy data)",
       kGenerateUsage,
       {"output"},
       {"app/generate_command.cc"},
       RunGenerate},
      {"simulate",
       "replay a learnt policy on the arm and compare it with the "
       "true one",
       kSimulateUsage,
       {"model", "output"},
       {"app/simulate_command.cc"},
       RunSimulate},
  };
}

void PrintMainUsage(std::FILE* out) {
  std::fputs(kMainUsage, out);
  for (const Command& c : Commands()) {
    std::fprintf(out, "  %-9s %s\n", c.name, c.summary);
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Checks that every --flag given is one of this command's, so a typo is an
// "error:" line rather than gflags' own message, and splits off positionals.
std::vector<std::string> CheckArguments(const Command& command, int argc,
                                        char** argv) {
  std::vector<std::string> positional;
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") {
      for (++i; i < argc; ++i) positional.push_back(argv[i]);
      break;
    }
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    std::string name = arg.substr(arg[1] == '-' ? 2 : 1);
    const bool has_value = name.find('=') != std::string::npos;
    name = name.substr(0, name.find('='));
    gflags::CommandLineFlagInfo info;
    bool known = gflags::GetCommandLineFlagInfo(name.c_str(), &info);
    if (!known && name.rfind("no", 0) == 0) {
      known = gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) &&
              info.type == "bool";
    }
    bool ours = false;
    for (const std::string& shared : command.shared_flags) {
      ours = ours || (known && info.name == shared &&
                      EndsWith(info.filename, "app/main.cc"));
    }
    for (const std::string& file : command.flag_files) {
      ours = ours || (known && EndsWith(info.filename, file));
    }
    if (!ours) {
      throw InputError(std::string("unknown flag '") + arg + "' for '" +
                       command.name + "' (see nullspace " + command.name +
                       " --help)");
    }
    if (!has_value && info.type != "bool") {
      if (i + 1 >= argc) {
        throw InputError(std::string("flag '") + arg + "' needs a value");
      }
      ++i;  // its value
    }
  }
  return positional;
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    PrintMainUsage(stderr);
    return 1;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintMainUsage(stdout);
    return 0;
  }
  if (name == "--version") {
    std::printf("nullspace %s\n", kVersion);
    return 0;
  }
  for (const Command& command : Commands()) {
    if (name != command.name) continue;
    for (int i = 2; i < argc; ++i) {
      if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
        std::fputs(command.usage, stdout);
        return 0;
      }
    }
    const std::vector<std::string> positional =
        CheckArguments(command, argc, argv);
    // gflags sees the command's flags only (argv[1] is the command).
    int flag_argc = argc - 1;
    char** flag_argv = argv + 1;
    gflags::ParseCommandLineNonHelpFlags(&flag_argc, &flag_argv, true);
    return command.run(positional);
  }
  throw InputError("unknown command '" + name + "' (see nullspace --help)");
}

}  // namespace
}  // namespace nullspace

int main(int argc, char** argv) {
  nullspace::LimitBlasIdleSpinning();
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;  // warnings and errors only, unless -v / GLOG_v
  google::InitGoogleLogging(argv[0]);
  try {
    return nullspace::Main(argc, argv);
  } catch (const nullspace::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 1;
}
