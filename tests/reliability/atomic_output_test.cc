// No lost data: `solve` never replaces an existing model with a partial one,
// even when killed (SIGKILL) part way, and `predict` / `generate` leave an
// existing output untouched when they fail. Outputs that are special files
// or inputs are refused before any work, several outputs are replaced all or
// nothing, modes are kept and SIGINT / SIGTERM leave no temporary file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "base/output_set.h"
#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>

namespace nullspace {

using internal::OutputSet;

namespace {

using test::FailsCleanly;
using test::FileExists;
using test::FreshDir;
using test::ListDir;
using test::ReadFile;
using test::RunApp;
using test::WriteSmallModel;

// Every file in `dir` is one of `allowed` or a hidden temporary file of
// AtomicFile (".NAME.tmp.*"), which a kill may leave behind.
::testing::AssertionResult OnlyExpectedFiles(
    const std::string& dir, const std::vector<std::string>& allowed) {
  for (const std::string& name : ListDir(dir)) {
    bool ok =
        name.rfind(".", 0) == 0 && name.find(".tmp.") != std::string::npos;
    for (const std::string& a : allowed) ok = ok || name == a;
    if (!ok) return ::testing::AssertionFailure() << "unexpected file " << name;
  }
  return ::testing::AssertionSuccess();
}

// Noise-free 2-D training data u = N ∇φ with random 1-D constraints, large
// enough that solving it takes a while.
void WriteTrainingData(const std::string& path, int samples) {
  Random random(3);
  RowMatrix values(samples, 8);
  for (int n = 0; n < samples; ++n) {
    const double x1 = random.Uniform(-1.0, 1.0), x2 = random.Uniform(-1.0, 1.0);
    const double a1 = -x1 + 0.5 * x2, a2 = -x2;  // some smooth field
    const double angle = 3.14159 * random.Uniform(-1.0, 1.0);
    const double c = std::cos(angle), s = std::sin(angle);
    // N = I − ĉĉᵀ for the constraint direction ĉ = (c, s).
    const double n11 = 1 - c * c, n12 = -c * s, n22 = 1 - s * s;
    values.row(n) << x1, x2, n11 * a1 + n12 * a2, n12 * a1 + n22 * a2, n11, n12,
        n12, n22;
  }
  WriteCsv(path, {"x1", "x2", "u1", "u2", "N1_1", "N1_2", "N2_1", "N2_2"},
           values);
}

TEST(AtomicOutput, KilledSolveLeavesTheOldModel) {
  const std::string dir = FreshDir("killed_solve");
  WriteTrainingData(dir + "/train.csv", 5000);
  test::WriteTempFile(
      "killed_solve/problem.yaml",
      "data: train.csv\nmethod: potential\nprojection: known\n"
      "model:\n  centres: 50\n  width: 0.3\n  regularization: 1e-6\n"
      "output: model.json\n");
  const std::string model = dir + "/model.json";
  WriteSmallModel(model, 2);
  const std::string old_model = ReadFile(model);
  const std::vector<std::string> inputs = {"train.csv", "problem.yaml",
                                           "model.json"};

  // Kill at growing delays until one run finishes by itself.
  int kills = 0;
  bool finished = false;
  for (double delay = 0.005; delay < 60.0 && !finished; delay *= 1.5) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const std::string problem = dir + "/problem.yaml";
      freopen("/dev/null", "w", stdout);
      freopen((dir + "/../killed_solve.err").c_str(), "w", stderr);
      execl(NULLSPACE_APP, NULLSPACE_APP, "solve", problem.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    const auto start = std::chrono::steady_clock::now();
    pid_t done = 0;
    while ((done = waitpid(child, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - start <
               std::chrono::duration<double>(delay)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (done == 0) {
      kill(child, SIGKILL);
      ASSERT_EQ(waitpid(child, &status, 0), child);
      EXPECT_TRUE(OnlyExpectedFiles(dir, inputs)) << "after " << delay << " s";
      if (ReadFile(model) != old_model) {
        // Killed after the atomic rename, before exiting: the new model must
        // then be whole.
        EXPECT_EQ(ReadModelFile(model).dim(), 2)
            << "after a kill at " << delay << " s";
        finished = true;
        break;
      }
      ++kills;
      continue;
    }
    // It finished: either it solved (a new, valid model) or the method is
    // not available in this build.
    ASSERT_TRUE(WIFEXITED(status));
    const std::string err = ReadFile(dir + "/../killed_solve.err");
    if (WEXITSTATUS(status) != 0 &&
        err.find("not available yet") != std::string::npos) {
      GTEST_SKIP() << "method 'potential' not in this build: " << err;
    }
    ASSERT_EQ(WEXITSTATUS(status), 0) << err;
    EXPECT_NE(ReadFile(model), old_model);
    EXPECT_EQ(ReadModelFile(model).dim(), 2);
    finished = true;
  }
  RecordProperty("kills", kills);
  EXPECT_TRUE(finished);
  EXPECT_GE(kills, 1) << "the solve finished before the first kill";
}

TEST(AtomicOutput, FailedPredictKeepsTheOldOutput) {
  const std::string dir = FreshDir("failed_predict");
  // Weights of 1e308 make the prediction overflow: an error after reading.
  const std::string model = WriteSmallModel(dir + "/model.json", 2, 1e308);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(3, 2, 0.2));
  const std::string out = dir + "/out.csv";
  test::WriteTempFile("failed_predict/out.csv", "precious\n");
  const test::AppResult result =
      RunApp("predict --model '" + model + "' --input '" + points +
             "' --output '" + out + "'");
  EXPECT_TRUE(FailsCleanly(result, points));
  EXPECT_EQ(ReadFile(out), "precious\n");
  EXPECT_TRUE(OnlyExpectedFiles(dir, {"model.json", "points.csv", "out.csv"}));
  EXPECT_EQ(ListDir(dir).size(), 3u) << "a temporary file was left behind";
}

TEST(AtomicOutput, UnwritableOutputIsAnError) {
  const std::string dir = FreshDir("unwritable");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(1, 2, 0.2));
  for (const std::string& out :
       {dir + "/no/such/folder/out.csv", dir, std::string("/proc/out.csv")}) {
    const test::AppResult result =
        RunApp("predict --model '" + model + "' --input '" + points +
               "' --output '" + out + "'");
    EXPECT_TRUE(FailsCleanly(result, out));
  }
  EXPECT_EQ(ListDir(dir).size(), 2u);
}

TEST(AtomicOutput, FailedGenerateKeepsTheOldOutput) {
  const std::string dir = FreshDir("failed_generate");
  const std::string out = dir + "/data.csv";
  test::WriteTempFile("failed_generate/data.csv", "precious\n");
  for (const std::string& arguments :
       {"generate no-such-preset --output '" + out + "'",
        "generate --output '" + out + "' --no-such-flag=1"}) {
    const test::AppResult result = RunApp(arguments);
    EXPECT_EQ(result.status, 1) << result.err;
    EXPECT_EQ(result.signal, 0);
    EXPECT_EQ(result.err.rfind("error: ", 0), 0u) << result.err;
    EXPECT_EQ(ReadFile(out), "precious\n");
  }
  EXPECT_EQ(ListDir(dir).size(), 1u);
  // Noise so large that u overflows: nothing is written (the CSV format has
  // no inf, the file would not read back).
  const test::AppResult result =
      RunApp("generate toy --noise 1e308 --output '" + out + "'");
  EXPECT_TRUE(FailsCleanly(result, out));
  EXPECT_NE(result.err.find("not finite"), std::string::npos) << result.err;
  EXPECT_EQ(ReadFile(out), "precious\n");
  EXPECT_EQ(ListDir(dir).size(), 1u);
}

TEST(AtomicOutput, FailedSolveKeepsTheOldModel) {
  const std::string dir = FreshDir("failed_solve");
  test::WriteTempFile("failed_solve/train.csv", "x1,u1\n0,0\n1,0\n");
  test::WriteTempFile("failed_solve/problem.yaml",
                      "data: train.csv\nmethod: potential\n"
                      "projection: known\noutput: model.json\n");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string old_model = ReadFile(model);
  const test::AppResult result = RunApp("solve '" + dir + "/problem.yaml'");
  EXPECT_TRUE(FailsCleanly(result, "train.csv"));  // no N columns
  EXPECT_EQ(ReadFile(model), old_model);
  EXPECT_EQ(ListDir(dir).size(), 3u);
}

// The type bits of `path` itself (not of what a symlink points to); 0 when
// it does not exist.
mode_t TypeOf(const std::string& path) {
  struct stat info;
  if (lstat(path.c_str(), &info) != 0) return 0;
  return info.st_mode & S_IFMT;
}

std::string PredictCommand(const std::string& model, const std::string& input,
                           const std::string& output) {
  return "predict --model '" + model + "' --input '" + input + "' --output '" +
         output + "'";
}

// Special files in a fresh folder of the test's own temporary folder (never
// the machine's /dev): a FIFO, a symlink to a file, a folder and, as root, a
// character device with the numbers of /dev/null and a block device.
struct SpecialFiles {
  explicit SpecialFiles(const std::string& name) : dir(FreshDir(name)) {
    EXPECT_EQ(mkfifo((dir + "/fifo").c_str(), 0644), 0);
    paths.push_back(dir + "/fifo");
    test::WriteTempFile(name + "/target.csv", "precious\n");
    EXPECT_EQ(symlink("target.csv", (dir + "/link.csv").c_str()), 0);
    paths.push_back(dir + "/link.csv");
    mkdir((dir + "/folder").c_str(), 0755);
    paths.push_back(dir + "/folder");
    if (mknod((dir + "/null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
      paths.push_back(dir + "/null");
    }
    if (mknod((dir + "/block").c_str(), S_IFBLK | 0600, makedev(7, 200)) == 0) {
      paths.push_back(dir + "/block");
    }
    for (const std::string& path : paths) types.push_back(TypeOf(path));
  }
  // Every special file is still what it was and the link's target intact.
  ::testing::AssertionResult Unchanged() const {
    for (size_t i = 0; i < paths.size(); ++i) {
      if (TypeOf(paths[i]) != types[i]) {
        return ::testing::AssertionFailure() << paths[i] << " was replaced";
      }
    }
    if (ReadFile(dir + "/target.csv") != "precious\n") {
      return ::testing::AssertionFailure() << "the symlink's target changed";
    }
    return ::testing::AssertionSuccess();
  }
  std::string dir;
  std::vector<std::string> paths;
  std::vector<mode_t> types;
};

// Issue 15 item 1.
TEST(OutputSafety, SpecialFilesAreNotReplaced) {
  SpecialFiles special("special_outputs");
  const std::string& dir = special.dir;
  if (geteuid() == 0) {
    EXPECT_EQ(special.paths.size(), 5u) << "mknod failed as root";
  }
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(2, 2, 0.2));
  test::WriteTempFile("special_outputs/problem.yaml",
                      "data: points.csv\nmethod: potential\n");
  for (const std::string& out : special.paths) {
    SCOPED_TRACE(out);
    EXPECT_TRUE(FailsCleanly(RunApp(PredictCommand(model, points, out)), out));
    EXPECT_TRUE(
        FailsCleanly(RunApp("generate seed --output '" + out + "'"), out));
    // Refused before solving: the data (no u columns) is never read.
    EXPECT_TRUE(FailsCleanly(
        RunApp("solve '" + dir + "/problem.yaml' --output '" + out + "'"),
        out));
    EXPECT_TRUE(special.Unchanged());
  }
  // No temporary file is left beside them.
  for (const std::string& name : ListDir(dir)) {
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
  }
}

// Issue 15 item 1: '-' is standard output, and standard input for an input.
TEST(OutputSafety, DashIsStandardOutputAndInput) {
  const std::string dir = FreshDir("dash");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(2, 2, 0.25));
  const std::string file = dir + "/out.csv";
  ASSERT_EQ(RunApp(PredictCommand(model, points, file)).status, 0);
  const test::AppResult to_stdout =
      RunApp("predict --model '" + model + "' --input - --output - < '" +
             points + "'");
  ASSERT_EQ(to_stdout.status, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out, ReadFile(file));
  EXPECT_EQ(ListDir(dir),
            (std::vector<std::string>{"model.json", "out.csv", "points.csv"}));
  const test::AppResult generated =
      RunApp("generate toy --samples 5 --output -");
  ASSERT_EQ(generated.status, 0) << generated.err;
  EXPECT_EQ(generated.out.rfind("x1,x2,", 0), 0u) << generated.out;
  EXPECT_NE(generated.err.find("standard output"), std::string::npos);
  EXPECT_FALSE(FileExists("-"));
}

// Issue 15 item 2: an output that is an input, however it is spelt.
TEST(OutputSafety, OutputThatIsAnInputIsRefused) {
  const std::string dir = FreshDir("output_is_input");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(2, 2, 0.2));
  const std::string old_points = ReadFile(points);
  const std::string old_model = ReadFile(model);
  // Another spelling of the same folder.
  ASSERT_EQ(symlink(".", (dir + "/same").c_str()), 0);
  for (const std::string& out :
       {points, dir + "/same/points.csv",
        dir + "/./same/../output_is_input/points.csv"}) {
    EXPECT_TRUE(FailsCleanly(RunApp(PredictCommand(model, points, out)), out));
  }
  EXPECT_TRUE(FailsCleanly(
      RunApp(PredictCommand(model, points, dir + "/same/model.json")),
      "model.json"));
  // Standard input redirected from the output.
  EXPECT_TRUE(FailsCleanly(
      RunApp("predict --model '" + model + "' --input - --output '" + points +
             "' < '" + points + "'"),
      "standard input"));
  EXPECT_EQ(ReadFile(points), old_points);
  EXPECT_EQ(ReadFile(model), old_model);

  // solve: `output:` naming the data or the problem file, euclid's
  // `reconstructed:` naming the data.
  test::WriteTempFile("output_is_input/train.csv",
                      "x1,u1,N1_1\n0,1,1\n1,1,1\n");
  const std::string train = dir + "/train.csv";
  const std::string old_train = ReadFile(train);
  struct Case {
    std::string yaml, names;
  };
  for (const Case& c : std::vector<Case>{
           {"data: train.csv\nmethod: potential\noutput: train.csv\n",
            "train.csv"},
           {"data: train.csv\nmethod: potential\noutput: same/p.yaml\n",
            "p.yaml"},
           {"data: train.csv\nmethod: euclid\nreconstructed: ./train.csv\n",
            "train.csv"},
           {"data: train.csv\nmethod: euclid\nreconstructed: r.csv\n"
            "output: same/r.csv\n",
            "r.csv"}}) {
    SCOPED_TRACE(c.yaml);
    test::WriteTempFile("output_is_input/p.yaml", c.yaml);
    const std::string old_problem = ReadFile(dir + "/p.yaml");
    EXPECT_TRUE(FailsCleanly(RunApp("solve '" + dir + "/p.yaml'"), c.names));
    EXPECT_EQ(ReadFile(train), old_train);
    EXPECT_EQ(ReadFile(dir + "/p.yaml"), old_problem);
    EXPECT_FALSE(FileExists(dir + "/r.csv"));
  }
  // generate: the spec file as the output.
  test::WriteTempFile("output_is_input/spec.yaml", "preset: seed\n");
  const std::string spec = dir + "/spec.yaml";
  EXPECT_TRUE(FailsCleanly(
      RunApp("generate --spec '" + spec + "' --output '" + spec + "'"),
      "spec.yaml"));
  EXPECT_EQ(ReadFile(spec), "preset: seed\n");
  // simulate: the model inside the output folder.
  const std::string sim_model = WriteSmallModel(dir + "/rmrc.csv", 3);
  const std::string old_sim_model = ReadFile(sim_model);
  EXPECT_TRUE(FailsCleanly(
      RunApp("simulate --model '" + sim_model + "' --output '" + dir + "'"),
      "rmrc.csv"));
  EXPECT_EQ(ReadFile(sim_model), old_sim_model);
}

// Issue 15 item 3: the files of one command are replaced together.
TEST(OutputSafety, SeveralOutputsAreAllOrNothing) {
  const std::string dir = FreshDir("all_or_nothing");
  {
    OutputSet outputs;
    outputs.Add(dir + "/a.csv").stream() << "a\n";
    AtomicFile& b = outputs.Add(dir + "/b.csv");
    b.stream() << "b\n";
    // An error before Commit: neither file appears.
  }
  EXPECT_TRUE(ListDir(dir).empty());
  test::WriteTempFile("all_or_nothing/a.csv", "old a\n");
  {
    OutputSet outputs;
    outputs.Add(dir + "/a.csv").stream() << "new a\n";
    EXPECT_THROW(outputs.Add(dir + "/./a.csv"), InputError);  // named twice
    EXPECT_THROW(outputs.Add(dir + "/missing/b.csv"), InputError);
    EXPECT_EQ(ReadFile(dir + "/a.csv"), "old a\n");
    outputs.Add(dir + "/b.csv").stream() << "new b\n";
    outputs.Commit();
  }
  EXPECT_EQ(ReadFile(dir + "/a.csv"), "new a\n");
  EXPECT_EQ(ReadFile(dir + "/b.csv"), "new b\n");
  EXPECT_EQ(ListDir(dir), (std::vector<std::string>{"a.csv", "b.csv"}));

  // simulate: force.csv cannot be written (a folder); rmrc.csv and grid.csv
  // keep their old contents.
  const std::string sim = FreshDir("all_or_nothing_simulate");
  const std::string model = WriteSmallModel(sim + "/../sim_model.json", 3);
  test::WriteTempFile("all_or_nothing_simulate/rmrc.csv", "old\n");
  test::WriteTempFile("all_or_nothing_simulate/grid.csv", "old\n");
  mkdir((sim + "/force.csv").c_str(), 0755);
  EXPECT_TRUE(FailsCleanly(RunApp("simulate --model '" + model +
                                  "' --output '" + sim + "' --grid_points 3"),
                           "force.csv"));
  EXPECT_EQ(ReadFile(sim + "/rmrc.csv"), "old\n");
  EXPECT_EQ(ReadFile(sim + "/grid.csv"), "old\n");
  EXPECT_EQ(ListDir(sim).size(), 3u) << "a temporary file was left behind";
  // A folder simulate created for a failed run is removed again.
  EXPECT_TRUE(
      FailsCleanly(RunApp("simulate --model '" + model + "' --output '" + sim +
                          "/new' --tasks rmrc,rmrc"),
                   "rmrc.csv"));
  EXPECT_FALSE(FileExists(sim + "/new"));
}

// Issue 15 item 4: the mode of a replaced file is kept; hard-linked outputs
// are refused (replacing one name would leave the others stale).
TEST(OutputSafety, ModeIsKeptAndHardLinksAreRefused) {
  const std::string dir = FreshDir("modes");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(2, 2, 0.2));
  const std::string out = dir + "/out.csv";
  for (const mode_t mode : {0600, 0640, 0664, 0755}) {
    test::WriteTempFile("modes/out.csv", "old\n");
    ASSERT_EQ(chmod(out.c_str(), mode), 0);
    ASSERT_EQ(RunApp(PredictCommand(model, points, out)).status, 0);
    struct stat info;
    ASSERT_EQ(stat(out.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 07777, mode);
    EXPECT_NE(ReadFile(out), "old\n");
  }
  if (geteuid() == 0) {
    // As root the owner and group are kept too (a user's file replaced by
    // a root run stays the user's).
    ASSERT_EQ(chown(out.c_str(), 4321, 4322), 0);
    ASSERT_EQ(RunApp(PredictCommand(model, points, out)).status, 0);
    struct stat info;
    ASSERT_EQ(stat(out.c_str(), &info), 0);
    EXPECT_EQ(info.st_uid, 4321u);
    EXPECT_EQ(info.st_gid, 4322u);
  }
  test::WriteTempFile("modes/linked.csv", "old\n");
  ASSERT_EQ(link((dir + "/linked.csv").c_str(), (dir + "/other.csv").c_str()),
            0);
  const test::AppResult linked =
      RunApp(PredictCommand(model, points, dir + "/linked.csv"));
  EXPECT_TRUE(FailsCleanly(linked, "linked.csv"));
  EXPECT_NE(linked.err.find("hard links"), std::string::npos) << linked.err;
  EXPECT_EQ(ReadFile(dir + "/linked.csv"), "old\n");
  EXPECT_EQ(ReadFile(dir + "/other.csv"), "old\n");
}

// Starts `predict` on the input FIFO dir/input.fifo (made here), writing
// dir/out.csv; its standard error is discarded. -1 when it cannot start.
pid_t StartPredictOnFifo(const std::string& dir, const std::string& model) {
  const std::string fifo = dir + "/input.fifo";
  if (mkfifo(fifo.c_str(), 0600) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    freopen("/dev/null", "w", stderr);
    // A shell's background job ignores SIGINT; the app must still react.
    signal(SIGINT, SIG_DFL);
    execl(NULLSPACE_APP, NULLSPACE_APP, "predict", "--model", model.c_str(),
          "--input", fifo.c_str(), "--output", (dir + "/out.csv").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return child;
}

// Opens dir/input.fifo for writing (once predict has it open) and writes
// two points; returns the descriptor, or -1 when the open or the write
// fails (a reader that closes early fails the test instead of killing it).
int WritePointsToFifo(const std::string& dir) {
  const sighandler_t previous = signal(SIGPIPE, SIG_IGN);
  const int fd = open((dir + "/input.fifo").c_str(), O_WRONLY);
  const std::string rows = "x1,x2\n0.1,0.2\n0.3,0.4\n";
  const bool written = fd >= 0 && write(fd, rows.data(), rows.size()) ==
                                      static_cast<ssize_t>(rows.size());
  signal(SIGPIPE, previous);
  if (!written && fd >= 0) close(fd);
  return written ? fd : -1;
}

// Issue 15 item 5: SIGINT and SIGTERM while predict writes leave no
// temporary file, and the process still ends by that signal.
TEST(OutputSafety, SignalsRemoveTheTemporaryFile) {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal_number);
    const std::string dir = FreshDir("signalled");
    const std::string model = WriteSmallModel(dir + "/model.json", 2);
    const pid_t child = StartPredictOnFifo(dir, model);
    ASSERT_GE(child, 0);
    const int fd = WritePointsToFifo(dir);
    EXPECT_GE(fd, 0);
    // Wait (at most 10 s) for the temporary output to exist: predict is
    // then writing and blocked on the rest of the input.
    bool temporary = false;
    for (int i = 0; i < 1000 && !temporary; ++i) {
      for (const std::string& name : ListDir(dir)) {
        temporary = temporary || name.find(".tmp.") != std::string::npos;
      }
      if (!temporary) usleep(10000);
    }
    EXPECT_TRUE(temporary) << "no temporary output while predict runs";
    kill(child, signal_number);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    if (fd >= 0) close(fd);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number)
        << "status " << status;
    EXPECT_EQ(ListDir(dir),
              (std::vector<std::string>{"input.fifo", "model.json"}));
  }
}

// A FIFO input (a shell's `--input <(zcat data.csv.gz)`) is read whole:
// predict used to open it first to look for the HDF5 signature, which could
// take the writer's data and leave the CSV reader waiting for ever
// (Hdf5Reader.DoesNotOpenAFifoToLookForTheSignature tests the cause).
TEST(OutputSafety, PredictReadsAFifoInput) {
  const std::string dir = FreshDir("fifo_input");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const pid_t child = StartPredictOnFifo(dir, model);
  ASSERT_GE(child, 0);
  const int fd = WritePointsToFifo(dir);
  EXPECT_GE(fd, 0);
  if (fd >= 0) close(fd);
  // At most 20 s for predict to finish; one still waiting is killed.
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 2000 && done == 0; ++i) {
    done = waitpid(child, &status, WNOHANG);
    if (done == 0) usleep(10000);
  }
  if (done == 0) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    FAIL() << "predict still waits for input after its writer closed";
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "status " << status;
  const std::string out = ReadFile(dir + "/out.csv");
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3) << out;
}

// Issue 15 item 6: every output of solve is checked before the work. The
// data's last line is bad, so an error about the data would mean the work
// had started.
TEST(OutputSafety, SolveChecksItsOutputsFirst) {
  const std::string dir = FreshDir("solve_outputs_first");
  test::WriteTempFile("solve_outputs_first/train.csv",
                      "x1,u1,N1_1\n0,1,1\n1,1,1\nbad,1,1\n");
  test::WriteTempFile("solve_outputs_first/recon.csv", "old\n");
  mkdir((dir + "/folder.json").c_str(), 0755);
  for (const std::string& yaml :
       {std::string("data: train.csv\nmethod: potential\n"
                    "output: no/such/folder/model.json\n"),
        std::string("data: train.csv\nmethod: potential\n"
                    "output: folder.json\n"),
        std::string("data: train.csv\nmethod: euclid\n"
                    "reconstructed: no/such/folder/r.csv\n"),
        // euclid writes the reconstruction and the model together.
        std::string("data: train.csv\nmethod: euclid\n"
                    "reconstructed: recon.csv\noutput: folder.json\n")}) {
    SCOPED_TRACE(yaml);
    test::WriteTempFile("solve_outputs_first/p.yaml", yaml);
    const test::AppResult result = RunApp("solve '" + dir + "/p.yaml'");
    EXPECT_TRUE(FailsCleanly(result, dir));
    EXPECT_EQ(result.err.find("train.csv"), std::string::npos) << result.err;
    EXPECT_EQ(ReadFile(dir + "/recon.csv"), "old\n");
  }
  EXPECT_EQ(ListDir(dir), (std::vector<std::string>{"folder.json", "p.yaml",
                                                    "recon.csv", "train.csv"}));
}

}  // namespace
}  // namespace nullspace
