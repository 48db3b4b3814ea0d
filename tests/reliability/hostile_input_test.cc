// Hostile and oversized input to the `nullspace` app: every case ends with
// exit status 1 and one "error:" line naming the file, or with a correct
// answer, within bounded memory and never by a signal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <string>

#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"
#include <nullspace/datasets/io/csv.h>

namespace nullspace {
namespace {

using test::FailsCleanly;
using test::FreshDir;
using test::RunApp;
using test::WriteSmallModel;
using test::WriteTempFile;

std::string Repeat(const std::string& piece, size_t times) {
  std::string out;
  out.reserve(piece.size() * times);
  for (size_t i = 0; i < times; ++i) out += piece;
  return out;
}

// A sparse file of `bytes` zero bytes (no disk space used).
std::string WriteSparseFile(const std::string& name, off_t bytes) {
  const std::string path = test::TempDir() + "/" + name;
  const int fd = open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(ftruncate(fd, bytes), 0);
  close(fd);
  return path;
}

std::string Predict(const std::string& model, const std::string& input,
                    const std::string& output) {
  return "predict --model '" + model + "' --input '" + input + "' --output '" +
         output + "'";
}

class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir("hostile");
    model2_ = WriteSmallModel(dir_ + "/model2.json", 2);
    out_ = dir_ + "/out.csv";
  }
  // Predicting from `input` with the 2-D model fails cleanly naming it and
  // writes nothing.
  void ExpectPredictFails(const std::string& input,
                          const std::string& names = "") {
    const test::AppResult result = RunApp(Predict(model2_, input, out_));
    EXPECT_TRUE(FailsCleanly(result, names.empty() ? input : names));
    EXPECT_FALSE(test::FileExists(out_));
  }
  std::string dir_, model2_, out_;
};

TEST_F(HostileInput, HundredThousandStateColumnsIsADimensionMismatch) {
  std::string header, row;
  for (int d = 1; d <= 100000; ++d) {
    header += (d > 1 ? ",x" : "x") + std::to_string(d);
    row += d > 1 ? ",0" : "0";
  }
  const std::string input =
      WriteTempFile("wide.csv", header + "\n" + row + "\n" + row + "\n");
  const test::AppResult result = RunApp(Predict(model2_, input, out_));
  EXPECT_TRUE(FailsCleanly(result, input));
  EXPECT_NE(result.err.find("dimension 100000"), std::string::npos)
      << result.err;
}

TEST_F(HostileInput, IndexBeyondTheLargestDimension) {
  for (const char* header :
       {"x99999999", "x1,x100001", "x1,u99999999999999", "x1,N1_99999999"}) {
    std::string row = "1";
    for (const char* c = header; *c != '\0'; ++c) row += *c == ',' ? ",1" : "";
    const std::string input = WriteTempFile(
        "huge_index.csv", std::string(header) + "\n" + row + "\n");
    const test::AppResult result = RunApp(Predict(model2_, input, out_));
    EXPECT_TRUE(FailsCleanly(result, input)) << header;
    EXPECT_NE(result.err.find("100000"), std::string::npos) << result.err;
  }
}

TEST_F(HostileInput, ProjectionColumnsForAHugeDimensionAreNotAllocated) {
  // D = 100000 would need 10¹⁰ N columns; one present must not allocate them.
  std::string header = "N1_1";
  for (int d = 1; d <= 100000; ++d) header += ",x" + std::to_string(d);
  const std::string input = WriteTempFile("wide_n.csv", header + "\n");
  ExpectPredictFails(input);
}

TEST_F(HostileInput, LineLongerThanTheLimit) {
  const std::string input = WriteTempFile(
      "long_line.csv",
      "x1,x2\n" + std::string(CsvReader::kMaxLineBytes + 10, '1') + "\n");
  ExpectPredictFails(input + ":2");
}

TEST_F(HostileInput, FileWithoutLineBreaks) {
  // 5 GB of zero bytes: no line end ever, must stop at the line limit.
  const std::string input = WriteSparseFile("zeros.csv", off_t{5} << 30);
  ExpectPredictFails(input);
}

TEST_F(HostileInput, DeviceFilesEndCleanly) {
  ExpectPredictFails("/dev/zero");
  const test::AppResult model =
      RunApp(Predict("/dev/zero", dir_ + "/points.csv", out_));
  EXPECT_TRUE(FailsCleanly(model, "/dev/zero"));
  EXPECT_TRUE(FailsCleanly(RunApp("solve /dev/zero"), "/dev/zero"));
  EXPECT_TRUE(FailsCleanly(RunApp("solve /dev/null"), "/dev/null"));
}

TEST_F(HostileInput, MegabyteFieldsReadCorrectlyOrFail) {
  // A 3 MB number that is a plain 0.5 written long, and one out of range.
  const std::string half = "0.5" + std::string(3000000, '0');
  const std::string input =
      WriteTempFile("long_fields.csv", "x1,x2\n" + half + ",-" + half + "\n");
  const test::AppResult ok = RunApp(Predict(model2_, input, out_));
  ASSERT_EQ(ok.status, 0) << ok.err;
  const CsvTable table = ReadCsv(out_);
  ASSERT_EQ(table.values.rows(), 1);
  EXPECT_EQ(table.values(0, 0), 0.5);
  EXPECT_EQ(table.values(0, 1), -0.5);
  std::remove(out_.c_str());
  const std::string big = WriteTempFile(
      "big_field.csv", "x1,x2\n1" + std::string(3000000, '0') + ",1\n");
  ExpectPredictFails(big + ":2:1");
}

TEST_F(HostileInput, BinaryAndMalformedFiles) {
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 37) % 256);
  ExpectPredictFails(WriteTempFile("garbage.csv", garbage));
  ExpectPredictFails(WriteTempFile("nul.csv", std::string("x1,x2\n1,\0", 9)));
  ExpectPredictFails(dir_);  // a folder
  ExpectPredictFails(dir_ + "/missing.csv");
  const std::string points = WriteTempFile("points.csv", "x1,x2\n0,0\n");
  for (const std::string& model :
       {WriteTempFile("garbage.json", garbage),
        WriteTempFile("truncated.json", "{\"format\": \"nullspace-model\""),
        WriteTempFile("overflow.json",
                      "{\"format\": \"nullspace-model\", \"version\": 1e999}"),
        WriteTempFile("bigint.json",
                      "{\"format\": \"nullspace-model\", \"version\": 1, "
                      "\"method\": \"policy\", \"dim\": 18446744073709551615}"),
        WriteTempFile(
            "tiny_width.json",
            "{\"format\": \"nullspace-model\", \"version\": 1, \"method\": "
            "\"policy\", \"dim\": 1, \"model\": {\"type\": \"rbf_policy\", "
            "\"width\": 1e-300, \"normalised\": false, \"centres\": [[0]], "
            "\"weights\": [[1]]}}")}) {
    EXPECT_TRUE(FailsCleanly(RunApp(Predict(model, points, out_)), model));
    EXPECT_FALSE(test::FileExists(out_));
  }
}

TEST_F(HostileInput, ByteOrderMarkAndOldMacLineEnds) {
  const std::string bom =
      WriteTempFile("bom.csv", "\xEF\xBB\xBFx1,x2\n0.5,0.25\n");
  const test::AppResult ok = RunApp(Predict(model2_, bom, out_));
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ReadCsv(out_).values(0, 1), 0.25);
  std::remove(out_.c_str());
  ExpectPredictFails(WriteTempFile("cr.csv", "x1,x2\r0.5,0.25\r"));
}

TEST_F(HostileInput, DeeplyNestedYaml) {
  const std::string data = WriteTempFile("d.csv", "x1,u1\n0,1\n");
  for (const std::string& text :
       {Repeat("[", 100000), Repeat("{a: ", 100000),
        "data: d.csv\nmethod: potential\nmodel: " + Repeat("[", 100000),
        Repeat("- ", 100000) + "x\n",
        "data: '" + Repeat("]", 1000) + "'\n" + Repeat("[", 100000)}) {
    const std::string problem = WriteTempFile("nested.yaml", text);
    EXPECT_TRUE(FailsCleanly(RunApp("solve '" + problem + "'"), problem));
  }
  std::string indented;
  for (int i = 0; i < 3000; ++i) indented += std::string(i, ' ') + "a:\n";
  const std::string problem = WriteTempFile("indented.yaml", indented + "\n");
  EXPECT_TRUE(FailsCleanly(RunApp("solve '" + problem + "'"), problem));
}

TEST_F(HostileInput, OversizedProblemFile) {
  const std::string problem = WriteSparseFile("big.yaml", off_t{1} << 30);
  EXPECT_TRUE(FailsCleanly(RunApp("solve '" + problem + "'"), problem));
}

TEST_F(HostileInput, DeeplyNestedJson) {
  const std::string points = WriteTempFile("points.csv", "x1,x2\n0,0\n");
  const std::string head =
      "{\"format\": \"nullspace-model\", \"version\": 1, \"method\": "
      "\"policy\", \"dim\": 1, \"hyperparameters\": ";
  const std::string tail =
      ", \"model\": {\"type\": \"rbf_policy\", \"width\": 1, \"normalised\": "
      "false, \"centres\": [[0]], \"weights\": [[1]]}}";
  for (const std::string& text :
       {Repeat("[", 100000), Repeat("[", 100000) + Repeat("]", 100000),
        head + Repeat("[", 100000) + Repeat("]", 100000) + tail,
        head + Repeat("{\"a\":", 100000) + "1" + Repeat("}", 100000) + tail}) {
    const std::string model = WriteTempFile("nested.json", text);
    EXPECT_TRUE(FailsCleanly(RunApp(Predict(model, points, out_)), model));
    EXPECT_FALSE(test::FileExists(out_));
  }
}

TEST_F(HostileInput, OversizedModelFile) {
  const std::string points = WriteTempFile("points.csv", "x1,x2\n0,0\n");
  const std::string model = WriteSparseFile("big.json", off_t{3} << 30);
  EXPECT_TRUE(FailsCleanly(RunApp(Predict(model, points, out_)), model));
}

TEST_F(HostileInput, ManyCentresGiveTheRightAnswer) {
  // 200000 centres along a line, each weight 1, width 1: φ at a point far
  // from all of them is ~0, and at the first centre is Σ exp(−k²/2) ≈ 1.2533
  // (half a Gaussian integral: √(π/2) + 1/2 ≈ 1.7533 counting k = 0 once).
  const int count = 200000;
  std::string centres, weights;
  for (int k = 0; k < count; ++k) {
    centres += (k > 0 ? ",[" : "[") + std::to_string(k) + "]";
    weights += k > 0 ? ",1" : "1";
  }
  const std::string model = WriteTempFile(
      "many.json",
      "{\"format\": \"nullspace-model\", \"version\": 1, \"method\": "
      "\"potential\", \"dim\": 1, \"model\": {\"type\": \"rbf_potential\", "
      "\"width\": 1, \"centres\": [" +
          centres + "], \"weights\": [" + weights + "]}}");
  const std::string points = WriteTempFile("points1.csv", "x1\n0\n-100\n");
  const test::AppResult result = RunApp(Predict(model, points, out_));
  ASSERT_EQ(result.status, 0) << result.err;
  const CsvTable table = ReadCsv(out_);
  ASSERT_EQ(table.values.rows(), 2);
  const int phi = table.ColumnIndex("phi");
  ASSERT_GE(phi, 0);
  double expected = 0.0;
  for (int k = 0; k < 40; ++k) expected += std::exp(-0.5 * k * k);
  EXPECT_NEAR(table.values(0, phi), expected, 1e-9);
  EXPECT_NEAR(table.values(1, phi), 0.0, 1e-300);
}

// Issue 15 item 7: a NUL escaped in a YAML path would truncate it.
TEST_F(HostileInput, PathsWithANulAreRefused) {
  const std::string sub = FreshDir("nul_paths");
  WriteTempFile("nul_paths/train.csv", "x1,u1,N1_1\n0,1,1\n1,1,1\n");
  WriteTempFile("nul_paths/victim.csv", "precious\n");
  for (const std::string& yaml :
       {std::string("data: train.csv\nmethod: potential\n"
                    "output: \"victim.csv\\0.json\"\n"),
        std::string("data: \"victim.csv\\0.csv\"\nmethod: potential\n"),
        std::string("data: train.csv\nmethod: euclid\n"
                    "reconstructed: \"victim.csv\\0.csv\"\n")}) {
    SCOPED_TRACE(yaml);
    WriteTempFile("nul_paths/p.yaml", yaml);
    const test::AppResult result = RunApp("solve '" + sub + "/p.yaml'");
    EXPECT_TRUE(FailsCleanly(result, "victim.csv\\0"));
    EXPECT_NE(result.err.find("NUL"), std::string::npos) << result.err;
    EXPECT_EQ(test::ReadFile(sub + "/victim.csv"), "precious\n");
  }
  WriteTempFile("nul_paths/spec.yaml",
                "preset: seed\noutput: \"victim.csv\\0.x\"\n");
  EXPECT_TRUE(FailsCleanly(RunApp("generate --spec '" + sub + "/spec.yaml'"),
                           "victim.csv\\0"));
  EXPECT_EQ(test::ReadFile(sub + "/victim.csv"), "precious\n");
  EXPECT_EQ(test::ListDir(sub).size(), 4u);
}

// Issue 15 item 14: bad flag values are one "error:" line (not gflags'
// "ERROR: illegal value"), with the same thread limit as problem files.
TEST_F(HostileInput, BadFlagValuesAreOneErrorLine) {
  const std::string problem =
      WriteTempFile("flags.yaml", "data: d.csv\nmethod: potential\n");
  for (const std::string& arguments :
       {"solve '" + problem + "' --threads abc",
        "solve '" + problem + "' --threads=abc",
        "solve '" + problem + "' --threads 100000",
        "solve '" + problem + "' --threads -5",
        "solve '" + problem + "' --threads 1e3",
        "solve '" + problem + "' --threads=",
        std::string("generate seed --seed -1 --output '") + out_ + "'",
        std::string("generate seed --trajectories 1e12 --output '") + out_ +
            "'",
        std::string("generate seed --trajectories 99999999999 --output '") +
            out_ + "'",
        std::string("generate seed --dt fast --output '") + out_ + "'",
        std::string("generate seed --tracking=maybe --output '") + out_ +
            "'"}) {
    SCOPED_TRACE(arguments);
    const size_t flag = arguments.find("--", arguments.find(' '));
    const std::string name =
        arguments.substr(flag, arguments.find_first_of(" =", flag) - flag);
    EXPECT_TRUE(FailsCleanly(RunApp(arguments), name));
    EXPECT_FALSE(test::FileExists(out_));
  }
  // Good values still work (the problem's data is missing: that error).
  EXPECT_TRUE(
      FailsCleanly(RunApp("solve '" + problem + "' --threads 1024"), "d.csv"));
  EXPECT_TRUE(
      FailsCleanly(RunApp("solve '" + problem + "' --threads=0"), "d.csv"));
  const test::AppResult help = RunApp("help solve");
  EXPECT_EQ(help.status, 0);
  EXPECT_EQ(help.out.rfind("usage: nullspace solve", 0), 0u) << help.out;
  const test::AppResult main_help = RunApp("--help");
  EXPECT_NE(main_help.out.find("--version"), std::string::npos);
  EXPECT_TRUE(FailsCleanly(RunApp("help nosuch"), "nosuch"));
}

// Issue 15 item 15: a second YAML document, duplicate JSON keys.
TEST_F(HostileInput, SecondYamlDocumentAndDuplicateJsonKeys) {
  WriteTempFile("docs.csv", "x1,u1,N1_1\n0,1,1\n1,1,1\n");
  for (const std::string& text :
       {std::string("data: docs.csv\nmethod: potential\n---\n"
                    "data: other.csv\nmethod: policy\n"),
        std::string("data: docs.csv\nmethod: potential\n---\nx: 1\n")}) {
    const std::string problem = WriteTempFile("two_docs.yaml", text);
    const test::AppResult result = RunApp("solve '" + problem + "'");
    EXPECT_TRUE(FailsCleanly(result, problem + ":4"));  // the second's start
    EXPECT_NE(result.err.find("second YAML document"), std::string::npos)
        << result.err;
  }
  // A leading "---", a closing "..." or a trailing empty document are one.
  const std::string one = WriteTempFile(
      "one_doc.yaml", "---\ndata: missing.csv\nmethod: potential\n...\n---\n");
  EXPECT_TRUE(FailsCleanly(RunApp("solve '" + one + "'"), "missing.csv"));
  const std::string spec =
      WriteTempFile("two_docs_spec.yaml", "preset: seed\n---\npreset: arm\n");
  EXPECT_TRUE(FailsCleanly(
      RunApp("generate --spec '" + spec + "' --output '" + out_ + "'"), spec));
  EXPECT_FALSE(test::FileExists(out_));

  // A stray flow indicator at the top level: yaml-cpp 0.7's LoadAll reads
  // empty documents from it forever (found by the problem fuzzer).
  for (const std::string& text :
       {std::string(",[ {c: d}]}]]]"), std::string(",\n"),
        std::string("data: a.csv\n---\n]\n")}) {
    const std::string stray = WriteTempFile("stray.yaml", text);
    const test::AppResult result = RunApp("solve '" + stray + "'");
    EXPECT_TRUE(FailsCleanly(result, stray)) << text;
    EXPECT_NE(result.err.find("not valid YAML"), std::string::npos)
        << result.err;
  }

  const std::string points = WriteTempFile("dup_points.csv", "x1\n0\n");
  const std::string model_text =
      "{\"format\": \"nullspace-model\", \"version\": 1, \"method\": "
      "\"potential\", \"dim\": 1, \"model\": {\"type\": \"rbf_potential\", "
      "\"width\": 1, \"centres\": [[0]], \"weights\": [1]WEIGHTS}}";
  const std::string good_text =
      model_text.substr(0, model_text.find("WEIGHTS")) + "}}";
  const std::string good = WriteTempFile("unique.json", good_text);
  ASSERT_EQ(RunApp(Predict(good, points, out_)).status, 0);
  std::remove(out_.c_str());
  for (const std::string& duplicate :
       {std::string(", \"weights\": [2]"), std::string(", \"width\": 3")}) {
    std::string text = model_text;
    text.replace(text.find("WEIGHTS"), 7, duplicate);
    const std::string model = WriteTempFile("duplicate.json", text);
    const test::AppResult result = RunApp(Predict(model, points, out_));
    EXPECT_TRUE(FailsCleanly(result, model));
    EXPECT_NE(result.err.find("appears twice"), std::string::npos)
        << result.err;
    EXPECT_FALSE(test::FileExists(out_));
  }
  // A duplicate at the top level ("dim" twice, the first one wrong).
  const std::string top = WriteTempFile("duplicate_top.json",
                                        "{\"dim\": 2, " + good_text.substr(1));
  EXPECT_TRUE(FailsCleanly(RunApp(Predict(top, points, out_)), top));
}

// Issue 15 item 16: predict streams, so its memory does not grow with the
// input: 4 million rows (8 MB of text; 32 MB as doubles, 96 MB as the output
// table when held whole) through a pipe, peak resident memory under 60 MB.
// GCC says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define NULLSPACE_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NULLSPACE_TEST_UNDER_ASAN 1
#endif
#endif

TEST_F(HostileInput, PredictMemoryDoesNotGrowWithTheInput) {
#ifdef NULLSPACE_TEST_UNDER_ASAN
  // AddressSanitizer's shadow memory and quarantine inflate the peak RSS
  // that this bound is about; the Release build measures it.
  GTEST_SKIP() << "peak memory is not meaningful under AddressSanitizer";
#endif
  const std::string model = WriteSmallModel(dir_ + "/model1.json", 1);
  int to_child[2];
  ASSERT_EQ(pipe(to_child), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(to_child[0], STDIN_FILENO);
    close(to_child[0]);
    close(to_child[1]);
    freopen("/dev/null", "w", stdout);
    execl(NULLSPACE_APP, NULLSPACE_APP, "predict", "--model", model.c_str(),
          "--input", "-", "--output", "-", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(to_child[0]);
  signal(SIGPIPE, SIG_IGN);
  const int64_t rows = 4000000;
  std::string block = "x1\n";
  bool ok = write(to_child[1], block.data(), block.size()) == 3;
  block.clear();
  for (int64_t n = 0; n < rows && ok; ++n) {
    block += static_cast<char>('0' + n % 10);
    block += '\n';
    if (block.size() >= (1 << 16) || n + 1 == rows) {
      ok = write(to_child[1], block.data(), block.size()) ==
           static_cast<ssize_t>(block.size());
      block.clear();
    }
  }
  close(to_child[1]);
  signal(SIGPIPE, SIG_DFL);
  int status = 0;
  struct rusage usage;
  ASSERT_EQ(wait4(child, &status, 0, &usage), child);
  ASSERT_TRUE(ok) << "predict stopped reading";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "status " << status;
  const double peak_mb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB
  RecordProperty("peak_rss_mb", std::to_string(peak_mb));
  std::printf("[ predict streaming ] %lld rows from a pipe: peak RSS %.1f MB\n",
              static_cast<long long>(rows), peak_mb);
  EXPECT_LT(peak_mb, 60.0);
}

}  // namespace
}  // namespace nullspace
