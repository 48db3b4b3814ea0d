// nullspace: learn null-space policies from constrained demonstrations.
//
// Dispatches to the subcommands in app/*_command.cc. Every failure caused by
// input ends here as one line "error: ..." on stderr and exit status 1.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/heap.h"
#include "app/processes.h"
#include "solvers/linalg/blas.h"
#include <nullspace/base/error.h>
#include <nullspace/version.h>

// Flags shared by several commands.
DEFINE_string(output, "", "Output file (solve: the model; predict: the CSV).");
DEFINE_int32(threads, -1,
             "Threads for solve (0: all cores, at most 1024; "
             "default: the problem file's solver.threads).");
DEFINE_string(model, "", "Model file written by solve.");
DEFINE_string(input, "", "CSV file with the x columns to predict at.");
DEFINE_string(data, "", "CSV test data with ground truth a (and N, phi).");
DEFINE_string(columns, "",
              "evaluate, predict: the data's column mapping, as a problem "
              "file's columns: key, e.g. '{x: q, u: dq}'.");

namespace nullspace {
namespace {

const char kMainUsage[] =
    "nullspace: learn null-space policies from constrained demonstrations\n"
    "\n"
    "usage:\n"
    "  nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]\n"
    "  nullspace predict --model MODEL.json --input POINTS.csv --output "
    "OUT.csv [--columns M]\n"
    "  nullspace evaluate --model MODEL.json --data TEST.csv [--columns M]\n"
    "  nullspace generate [PRESET] --output DATA.csv [flags]\n"
    "  nullspace simulate --model MODEL.json --output DIR [flags]\n"
    "  nullspace --help | nullspace help COMMAND | nullspace COMMAND --help\n"
    "  nullspace --version\n"
    "\n"
    "'-' as a file name is standard input (for inputs) or standard output\n"
    "(predict's, generate's and solve's --output).\n"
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
       {"model", "input", "output", "columns"},
       {},
       RunPredict},
      {"evaluate",
       "print nUPE, nCPE and the potential error on test data",
       kEvaluateUsage,
       {"model", "data", "columns"},
       {"app/evaluate_command.cc"},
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
       {"app/simulate_command.cc", "app/simulate_robot.cc"},
       RunSimulate},
  };
}

void PrintMainUsage(std::FILE* out) {
  std::fputs(kMainUsage, out);
  for (const Command& c : Commands()) {
    std::fprintf(out, "  %-9s %s\n", c.name, c.summary);
  }
}

// The largest --threads (as solver.threads in problem files).
constexpr int64_t kMaxThreads = 1024;

// Checks a flag's value before gflags parses it, so that a bad value is one
// "error:" line (gflags would print its own "ERROR: illegal value" lines and
// exit), and applies the ranges gflags' types do not express.
void CheckFlagValue(const std::string& flag, const std::string& type,
                    const std::string& value) {
  const std::string shown = "--" + flag + ": '" + value + "'";
  if (value.find('\0') != std::string::npos) {
    throw InputError("--" + flag + ": a value cannot contain a NUL character");
  }
  if (type == "int32" || type == "int64" || type == "uint64") {
    const bool is_unsigned = type == "uint64";
    size_t start = value.size() > 0 && value[0] == '-' && !is_unsigned ? 1 : 0;
    bool digits = start < value.size();
    for (size_t i = start; i < value.size(); ++i) {
      digits = digits && value[i] >= '0' && value[i] <= '9';
    }
    if (!digits) {
      throw InputError(shown + " is not " +
                       (is_unsigned ? "an integer >= 0" : "an integer"));
    }
    errno = 0;
    bool fits = false;
    if (is_unsigned) {
      std::strtoull(value.c_str(), nullptr, 10);
      fits = errno == 0;
    } else {
      const long long v = std::strtoll(value.c_str(), nullptr, 10);
      fits =
          errno == 0 && (type == "int64" || (v >= INT32_MIN && v <= INT32_MAX));
    }
    if (!fits) throw InputError(shown + " is out of range");
    if (flag == "threads") {
      const long long v = std::strtoll(value.c_str(), nullptr, 10);
      if (v < 0 || v > kMaxThreads) {
        throw InputError(shown + " must be between 0 (all cores) and " +
                         std::to_string(kMaxThreads));
      }
    }
  } else if (type == "double") {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || errno != 0 ||
        !std::isfinite(v)) {
      throw InputError(shown + " is not a finite number");
    }
  } else if (type == "bool") {
    std::string lower;
    for (const char c : value) lower += static_cast<char>(std::tolower(c));
    for (const char* ok :
         {"true", "false", "yes", "no", "1", "0", "t", "f", "y", "n"}) {
      if (lower == ok) return;
    }
    throw InputError(shown + " is not true or false");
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
    if (has_value) {
      CheckFlagValue(info.name, info.type, arg.substr(arg.find('=') + 1));
    } else if (info.type != "bool") {
      if (i + 1 >= argc) {
        throw InputError(std::string("flag '") + arg + "' needs a value");
      }
      ++i;  // its value
      CheckFlagValue(info.name, info.type, argv[i]);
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
    if (name == "help" && argc >= 3) {
      for (const Command& command : Commands()) {
        if (argv[2] == std::string(command.name)) {
          std::fputs(command.usage, stdout);
          return 0;
        }
      }
      throw InputError(std::string("unknown command '") + argv[2] +
                       "' (see nullspace --help)");
    }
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
  nullspace::internal::LimitBlasIdleSpinning();
  nullspace::ConfigureHeap();
  FLAGS_logtostderr = true;
  // Warnings and errors only, unless GLOG_v asks for detail.
  FLAGS_minloglevel = FLAGS_v > 0 ? 0 : 1;
  google::InitGoogleLogging(argv[0]);
  // Under mpirun, one of P processes (app/processes.h).
  nullspace::Processes processes(&argc, &argv);
  try {
    return nullspace::Main(argc, argv);
  } catch (const nullspace::InputError& e) {
    if (processes.PrintsError(e)) std::fprintf(stderr, "error: %s\n", e.what());
    processes.EndJobAfter(e);
  } catch (const std::bad_alloc& e) {
    std::fprintf(stderr, "error: out of memory\n");
    processes.EndJobAfter(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    processes.EndJobAfter(e);
  }
  return 1;
}
