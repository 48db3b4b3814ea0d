// The raw-command methods as a user runs them: generate → solve → predict →
// evaluate, the pipeline with a learnt projection file, the problem-file
// keys, and one-line errors for degenerate problems.
#include <gtest/gtest.h>

#include <string>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

using test::RunApp;
using test::TempDir;
using test::WriteTempFile;

TEST(RawProblemFileTest, ReadsTheNewKeys) {
  const ProblemSpec spec = ParseProblem(
      "data: d.csv\nmethod: constraint\nconstraint: {form: task, rows: 2, "
      "starts: 3}\n",
      "/tmp/p.yaml");
  EXPECT_EQ(spec.method, Method::kConstraint);
  EXPECT_EQ(spec.constraint.form, ConstraintForm::kTask);
  EXPECT_EQ(*spec.constraint.rows, 2);
  EXPECT_EQ(spec.constraint.starts, 3);
  const ProblemSpec raw = ParseProblem(
      "data: d.csv\nmethod: policy\nobservations: raw\n", "/tmp/p.yaml");
  EXPECT_EQ(raw.observations, Observations::kRaw);
  EXPECT_FALSE(raw.constraint.rows);  // auto
  const ProblemSpec file = ParseProblem(
      "data: d.csv\nmethod: policy\nprojection: c.json\n", "/tmp/p.yaml");
  EXPECT_EQ(file.projection, ProjectionMode::kKnown);
  EXPECT_EQ(file.projection_model, "/tmp/c.json");
  EXPECT_THROW(ParseProblem("data: d.csv\nmethod: constraint\nconstraint: "
                            "{form: curved}\n",
                            "p.yaml"),
               InputError);
  EXPECT_THROW(ParseProblem("data: d.csv\nmethod: constraint\nconstraint: "
                            "{rows: 0}\n",
                            "p.yaml"),
               InputError);
}

TEST(RawAppTest, ComponentConstraintAndPipelineEndToEnd) {
  const std::string dir = TempDir();
  ASSERT_EQ(
      RunApp("generate component_toy --output " + dir + "/train.csv").status,
      0);
  ASSERT_EQ(
      RunApp("generate component_toy --seed 2 --output " + dir + "/test.csv")
          .status,
      0);
  WriteTempFile("component.yaml",
                "data: train.csv\nmethod: component\n"
                "output: component.json\n");
  auto r = RunApp("solve " + dir + "/component.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunApp("predict --model " + dir + "/component.json --input " + dir +
             "/test.csv --output " + dir + "/v.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable v = ReadCsv(dir + "/v.csv");
  EXPECT_EQ(v.columns, (std::vector<std::string>{"x1", "x2", "v1", "v2"}));
  r = RunApp("evaluate --model " + dir + "/component.json --data " + dir +
             "/test.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("nNPE"), std::string::npos);
  EXPECT_NE(r.out.find("nUPE_v"), std::string::npos);

  // A constraint from the true null-space motions (u := v columns).
  ASSERT_EQ(
      RunApp("generate parabola --output " + dir + "/parabola.csv").status, 0);
  WriteTempFile(
      "constraint.yaml",
      "data: parabola.csv\nmethod: constraint\n"
      "constraint: {form: state, rows: 1}\noutput: constraint.json\n");
  r = RunApp("solve " + dir + "/constraint.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunApp("predict --model " + dir + "/constraint.json --input " + dir +
             "/parabola.csv --output " + dir + "/n.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable n = ReadCsv(dir + "/n.csv");
  EXPECT_EQ(n.columns,
            (std::vector<std::string>{"x1", "x2", "N1_1", "N1_2", "N2_1",
                                      "N2_2", "A1_1", "A1_2"}));
  r = RunApp("evaluate --model " + dir + "/constraint.json --data " + dir +
             "/parabola.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("nPOE"), std::string::npos);
  EXPECT_NE(r.out.find("nPPE"), std::string::npos);

  // The learnt constraint as the projection of a policy fit.
  WriteTempFile("policy.yaml",
                "data: parabola.csv\nmethod: policy\n"
                "projection: constraint.json\noutput: policy.json\n");
  r = RunApp("solve " + dir + "/policy.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("constraint model"), std::string::npos) << r.out;

  // The whole pipeline from raw commands.
  WriteTempFile("raw.yaml",
                "data: train.csv\nmethod: policy\n"
                "observations: raw\noutput: raw.json\n");
  r = RunApp("solve " + dir + "/raw.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("stage 2 of 3"), std::string::npos) << r.out;
}

TEST(RawAppTest, DegenerateProblemsAreOneLineErrors) {
  const std::string dir = TempDir();
  ASSERT_EQ(RunApp("generate parabola --output " + dir + "/p.csv").status, 0);
  WriteTempFile("rows.yaml",
                "data: p.csv\nmethod: constraint\n"
                "constraint: {rows: 2}\noutput: bad.json\n");
  auto r = RunApp("solve " + dir + "/rows.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("k must be below D"), std::string::npos) << r.err;
  EXPECT_FALSE(test::FileExists(dir + "/bad.json"));
  WriteTempFile("task.yaml",
                "data: p.csv\nmethod: constraint\n"
                "constraint: {form: task}\noutput: bad.json\n");
  r = RunApp("solve " + dir + "/task.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("J1_1"), std::string::npos) << r.err;
  WriteTempFile("zero.csv", "x1,x2,u1,u2\n0,0,0,0\n1,0,0,0\n0,1,0,0\n");
  WriteTempFile("zero.yaml",
                "data: zero.csv\nmethod: constraint\n"
                "output: bad.json\n");
  r = RunApp("solve " + dir + "/zero.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_FALSE(test::FileExists(dir + "/bad.json"));
}

}  // namespace
}  // namespace nullspace
