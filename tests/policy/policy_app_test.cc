// End to end through the `nullspace` app: `solve` with methods policy and
// euclid (reconstruction file, model file, hyper-parameters), `predict` and
// `evaluate` on the models, and the degenerate inputs that must end in one
// `error:` line with no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/policy/policy_test_data.h"
#include "tests/test_util.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>

namespace nullspace {
namespace {

using test::FileExists;
using test::RandomProjection;
using test::RunApp;
using test::TempDir;
using test::WriteTempFile;

// A rotational 3-D policy seen at `points` states, `per` times each under
// random rank-1 constraints (so Theorem 3.1 applies), as a data set.
Dataset RepeatedStates(int points, int per, double noise, unsigned seed) {
  Random rng(seed);
  Dataset data;
  data.dim = 3;
  data.x.resize(points * per, 3);
  data.u.resize(points * per, 3);
  data.a.resize(points * per, 3);
  for (int p = 0; p < points; ++p) {
    const Eigen::Vector3d x(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0),
                            rng.Uniform(-1.0, 1.0));
    const Eigen::Vector3d a(-x(1), x(0), 0.5 - 0.5 * x(2));
    for (int i = 0; i < per; ++i) {
      Eigen::Vector3d u = RandomProjection(3, 1, rng) * a;
      for (int d = 0; d < 3; ++d) u(d) += noise * rng.Normal();
      data.x.row(p * per + i) = x.transpose();
      data.u.row(p * per + i) = u.transpose();
      data.a.row(p * per + i) = a.transpose();
    }
  }
  return data;
}

TEST(PolicyApp, EuclidWritesTheReconstructionAndAModel) {
  const std::string dir = TempDir();
  WriteDataset(dir + "/train.csv", RepeatedStates(150, 4, 0.0, 1));
  Dataset test = RepeatedStates(100, 1, 0.0, 2);
  WriteDataset(dir + "/test.csv", test);
  WriteTempFile("euclid.yaml",
                "data: train.csv\nmethod: euclid\ntolerance: 0\n"
                "reconstructed: recon.csv\noutput: euclid.json\n");
  const auto solve = RunApp("solve " + dir + "/euclid.yaml");
  ASSERT_EQ(solve.status, 0) << solve.err;
  EXPECT_NE(solve.out.find("full rank (rank 3): 150"), std::string::npos)
      << solve.out;
  const CsvTable recon = ReadCsv(dir + "/recon.csv");
  ASSERT_EQ(recon.columns.size(), 10u);
  EXPECT_EQ(recon.columns[0], "x1");
  EXPECT_EQ(recon.columns[3], "a1");
  EXPECT_EQ(recon.columns[6], "rank");
  EXPECT_EQ(recon.columns[7], "count");
  ASSERT_EQ(recon.values.rows(), 150);
  // Exact reconstruction at every point: a = (−x2, x1, 0.5 − 0.5 x3).
  for (Eigen::Index i = 0; i < recon.values.rows(); ++i) {
    const auto r = recon.values.row(i);
    EXPECT_NEAR(r(3), -r(1), 1e-12);
    EXPECT_NEAR(r(4), r(0), 1e-12);
    EXPECT_NEAR(r(5), 0.5 - 0.5 * r(2), 1e-12);
    EXPECT_EQ(r(6), 3.0);
    EXPECT_EQ(r(7), 4.0);
  }
  const ModelFile model = ReadModelFile(dir + "/euclid.json");
  EXPECT_EQ(model.method, nullspace::Method::kEuclid);
  EXPECT_EQ(model.model->type(), "rbf_policy");
  EXPECT_TRUE(model.hyperparameters.contains("width"));
  EXPECT_EQ(model.training["full_rank_points"], 150);
  const auto evaluate = RunApp("evaluate --model " + dir +
                               "/euclid.json --data " + dir + "/test.csv");
  ASSERT_EQ(evaluate.status, 0) << evaluate.err;
  // nUPE of the model fitted to the reconstructed points.
  const size_t at = evaluate.out.find("nUPE");
  ASSERT_NE(at, std::string::npos) << evaluate.out;
  std::istringstream in(
      evaluate.out.substr(evaluate.out.find_first_of("0123456789", at + 4)));
  double nupe = 1.0;
  in >> nupe;
  std::printf(
      "[ euclid app ] 150 points × 4 rank-1 constraints, D = 3: test "
      "nUPE %.3e\n",
      nupe);
  EXPECT_LT(nupe, 1e-3);
}

TEST(PolicyApp, PolicyLocalLinearModelRoundTripsThroughPredict) {
  const std::string dir = TempDir();
  WriteDataset(dir + "/train.csv", RepeatedStates(300, 1, 0.001, 3));
  WriteTempFile("local.yaml",
                "data: train.csv\nmethod: policy\nprojection: unknown\n"
                "model:\n  type: local_linear\noutput: local.json\n");
  const auto solve = RunApp("solve " + dir + "/local.yaml");
  ASSERT_EQ(solve.status, 0) << solve.err;
  EXPECT_NE(solve.out.find("local_linear_policy"), std::string::npos);
  const ModelFile model = ReadModelFile(dir + "/local.json");
  EXPECT_EQ(model.model->type(), "local_linear_policy");
  EXPECT_EQ(model.hyperparameters["type"], "local_linear");
  // Write → read is exact.
  const ModelFile again = ParseModelFile(ModelFileToJson(model).dump(), "m");
  const double x[3] = {0.3, -0.2, 0.9};
  double a[3], b[3];
  model.model->Evaluate(x, a);
  again.model->Evaluate(x, b);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(a[d], b[d]);
  WriteTempFile("points.csv", "x1,x2,x3\n0.3,-0.2,0.9\n1e6,1e6,-1e6\n");
  const auto predict =
      RunApp("predict --model " + dir + "/local.json --input " + dir +
             "/points.csv --output " + dir + "/out.csv");
  ASSERT_EQ(predict.status, 0) << predict.err;
  const CsvTable out = ReadCsv(dir + "/out.csv");  // finite far away too
  ASSERT_EQ(out.values.rows(), 2);
  EXPECT_NEAR(out.values(0, 3), a[0], 1e-12);
}

TEST(PolicyApp, DegenerateDataEndsInOneErrorLine) {
  const std::string dir = TempDir();
  WriteTempFile("zeros.csv", "x1,x2,u1,u2\n0,0,0,0\n1,1,0,0\n");
  for (const char* method : {"policy", "euclid"}) {
    WriteTempFile(std::string(method) + ".yaml",
                  std::string("data: zeros.csv\nmethod: ") + method +
                      "\nprojection: unknown\noutput: zeros_" + method +
                      ".json\n");
    const auto r = RunApp("solve " + dir + "/" + method + ".yaml");
    EXPECT_EQ(r.status, 1) << method;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("zeros.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("zero"), std::string::npos) << r.err;
    EXPECT_FALSE(FileExists(dir + "/zeros_" + method + ".json"));
  }
  // A bad local linear model file is an InputError, not a crash.
  WriteTempFile("bad.json",
                R"({"format": "nullspace-model", "version": 1,
                    "method": "policy", "dim": 1,
                    "model": {"type": "local_linear_policy", "width": 1,
                              "centres": [[0]], "weights": [[1]]}})");
  const auto r = RunApp("predict --model " + dir + "/bad.json --input " + dir +
                        "/zeros.csv --output " + dir + "/o.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("weights"), std::string::npos) << r.err;
}

TEST(PolicyApp, ZeroActionsAreLeftOutAndCounted) {
  const std::string dir = TempDir();
  Dataset data = RepeatedStates(200, 1, 0.0, 4);
  data.u.row(5).setZero();
  data.u.row(17).setZero();
  WriteDataset(dir + "/train.csv", data);
  WriteTempFile("p.yaml",
                "data: train.csv\nmethod: policy\nprojection: unknown\n"
                "output: p.json\n");
  const auto r = RunApp("solve " + dir + "/p.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 samples have u = 0"), std::string::npos) << r.out;
  EXPECT_EQ(ReadModelFile(dir + "/p.json").training["zero_actions_left_out"],
            2);
}

// Rows that repeat another exactly (x and u) are counted; a state seen
// again with another action is not a duplicate, and −0 equals +0.
TEST(PolicyApp, ExactlyRepeatedSamplesAreCounted) {
  const std::string dir = TempDir();
  const Dataset seen = RepeatedStates(100, 2, 0.0, 5);  // each x twice
  Dataset data = seen;
  // Rows 3 (twice), 50 and 199 copied, and row 10 with −0 where it has +0.
  const std::vector<int> copied = {3, 3, 50, 199, 10};
  data.x.resize(seen.size() + static_cast<int64_t>(copied.size()), 3);
  data.u.resize(data.x.rows(), 3);
  data.a.resize(data.x.rows(), 3);
  data.x.topRows(seen.size()) = seen.x;
  data.u.topRows(seen.size()) = seen.u;
  data.a.topRows(seen.size()) = seen.a;
  data.x(10, 0) = 0.0;
  for (size_t i = 0; i < copied.size(); ++i) {
    const int64_t row = seen.size() + static_cast<int64_t>(i);
    data.x.row(row) = data.x.row(copied[i]);
    data.u.row(row) = data.u.row(copied[i]);
    data.a.row(row) = data.a.row(copied[i]);
  }
  data.x(data.x.rows() - 1, 0) = -0.0;
  WriteDataset(dir + "/train.csv", data);
  WriteTempFile("d.yaml",
                "data: train.csv\nmethod: policy\nprojection: unknown\n"
                "output: d.json\n");
  const auto r = RunApp("solve " + dir + "/d.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadModelFile(dir + "/d.json").training["duplicate_samples"], 5);
}

}  // namespace
}  // namespace nullspace
