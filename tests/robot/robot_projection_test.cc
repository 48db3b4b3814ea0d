// projection: robot and generate on a robot: the N that generate writes
// against kinematics written here from Franka's DH table, learning from
// joint data with a `constraint` column and no N columns, the streaming
// path, and the bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <fstream>

#include "tests/robot/robot_test_util.h"
#include "tests/solve_test_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

using test::TestNupe;
namespace {

using test::RunApp;
using test::ShippedRobot;
using test::TempDir;

// The Panda's joint frames from Franka's modified-DH table (independent of
// the URDF and of KDL): frame i has joint i's axis as z.
std::vector<Eigen::Matrix4d> PandaDhFrames(const Eigen::VectorXd& q) {
  const double h = M_PI / 2;
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[] = {0, -h, h, h, -h, h, h};
  std::vector<Eigen::Matrix4d> frames;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    // RotX(α) TransX(a) RotZ(θ) TransZ(d), multiplied out.
    step << ct, -st, 0, a[i], st * ca, ct * ca, -sa, -sa * d[i], st * sa,
        ct * sa, ca, ca * d[i], 0, 0, 0, 1;
    t = t * step;
    frames.push_back(t);
  }
  Eigen::Matrix4d flange = Eigen::Matrix4d::Identity();
  flange(2, 3) = 0.107;
  frames.push_back(t * flange);
  return frames;
}

// Geometric Jacobian (6×7) of the origin of DH frame `frame` (1…8).
Eigen::MatrixXd PandaDhJacobian(const Eigen::VectorXd& q, int frame) {
  const auto frames = PandaDhFrames(q);
  const Eigen::Vector3d p = frames[frame - 1].block<3, 1>(0, 3);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, 7);
  for (int i = 0; i < std::min(frame, 7); ++i) {
    const Eigen::Vector3d z = frames[i].block<3, 1>(0, 2);
    const Eigen::Vector3d o = frames[i].block<3, 1>(0, 3);
    j.block<3, 1>(0, i) = z.cross(p - o);
    j.block<3, 1>(3, i) = z;
  }
  return j;
}

// N = I − J⁺J with Eigen's complete orthogonal decomposition.
Eigen::MatrixXd ReferenceProjection(const Eigen::MatrixXd& j) {
  if (j.rows() == 0) return Eigen::MatrixXd::Identity(7, 7);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(j);
  cod.setThreshold(1e-10);
  return Eigen::MatrixXd::Identity(7, 7) - cod.pseudoInverse() * j;
}

// The pool used below, and its rows from the DH Jacobians.
const char kPool[] =
    "[hand, hand_z+hand_orientation, 'link:panda_link4', none]";
Eigen::MatrixXd PoolJacobian(int index, const Eigen::VectorXd& q) {
  const Eigen::MatrixXd hand = PandaDhJacobian(q, 8);
  switch (index) {
    case 0:
      return hand.topRows(3);
    case 1: {
      Eigen::MatrixXd j(4, 7);
      j << hand.row(2), hand.bottomRows(3);
      return j;
    }
    case 2:
      return PandaDhJacobian(q, 4).topRows(3);
    default:
      return Eigen::MatrixXd(0, 7);
  }
}

std::string WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string PandaSpec(const std::string& dir, uint64_t seed,
                      const std::string& extra = "") {
  return WriteFile(dir + "/spec" + std::to_string(seed) + ".yaml",
                   "robot: {urdf: " + ShippedRobot("panda.urdf") +
                       "}\n"
                       "seed: " +
                       std::to_string(seed) +
                       "\n"
                       "constraints: {pool: " +
                       kPool + "}\n" + extra);
}

TEST(RobotProjection, GenerateWritesTheNOfIndependentKinematics) {
  const std::string dir = TempDir();
  const std::string data = dir + "/panda.csv";
  const auto run = RunApp("generate --spec " + PandaSpec(dir, 1) +
                          " --trajectories 20 --steps 10 --output " + data);
  ASSERT_EQ(run.status, 0) << run.err;
  const Dataset d = ReadDataset(data);
  ASSERT_EQ(d.dim, 7);
  ASSERT_TRUE(d.has_constraint());
  ASSERT_TRUE(d.has_projection());
  ASSERT_EQ(d.size(), 200);
  double worst = 0;
  std::vector<int> seen(4, 0);
  for (int64_t n = 0; n < d.size(); ++n) {
    const Eigen::VectorXd q = d.x.row(n).transpose();
    const int c = static_cast<int>(d.constraint[n]);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, 4);
    ++seen[c];
    const Eigen::MatrixXd reference = ReferenceProjection(PoolJacobian(c, q));
    worst = std::max(
        worst,
        (Eigen::MatrixXd(d.Projection(n)) - reference).cwiseAbs().maxCoeff());
    // u = N a.
    EXPECT_LT((d.u.row(n).transpose() - reference * d.a.row(n).transpose())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-8);
  }
  EXPECT_LT(worst, 1e-8);
  for (int c = 0; c < 4; ++c) EXPECT_GT(seen[c], 0) << "constraint " << c;
  // Starts inside the joint limits.
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  for (int64_t n = 0; n < d.size(); n += 20) {
    for (int i = 0; i < 7; ++i) {
      EXPECT_GT(d.x(n, i), robot.joints()[i].lower);
      EXPECT_LT(d.x(n, i), robot.joints()[i].upper);
    }
  }
}

GenerateSpec PandaGenerateSpec(uint64_t seed) {
  GenerateSpec spec;
  spec.robot.urdf = ShippedRobot("panda.urdf");
  spec.link_lengths.clear();
  spec.rmrc.seed = seed;
  spec.rmrc.schedule.constraints = {"hand", "hand_z+hand_orientation",
                                    "link:panda_link4", "none"};
  return spec;
}

ProblemSpec RobotProblem(Method method) {
  ProblemSpec problem;
  problem.path = "problem.yaml";
  problem.method = method;
  problem.projection = ProjectionMode::kRobot;
  problem.robot.urdf = ShippedRobot("panda.urdf");
  problem.constraints = {"hand", "hand_z+hand_orientation", "link:panda_link4",
                         "none"};
  return problem;
}

// The accuracy target: a quadratic potential learnt with default settings
// from Panda joint data with a constraint column and no N columns.
TEST(RobotProjection, QuadraticPotentialFromConstraintColumnOnly) {
  Dataset train = GenerateFromSpec(PandaGenerateSpec(1));
  const Dataset test = GenerateFromSpec(PandaGenerateSpec(2));
  train.projection.resize(0, 0);
  const SolveResult result = Solve(RobotProblem(Method::kPotential), train);
  EXPECT_EQ(result.model.projection, nullspace::ProjectionMode::kRobot);
  const double nupe = TestNupe(result, test);
  RecordProperty("nupe", std::to_string(nupe));
  std::printf("panda quadratic, projection: robot: nUPE %.3g\n", nupe);
  EXPECT_LE(nupe, 1e-3);
}

// A general policy fit with N from the robot (smaller data: the policy's
// hyper-parameter search is slower than the potential's).
TEST(RobotProjection, PolicyMethodWithRobotProjection) {
  GenerateSpec small = PandaGenerateSpec(1);
  small.rmrc.trajectories = 20;
  small.rmrc.steps = 20;
  Dataset train = GenerateFromSpec(small);
  const Dataset test = GenerateFromSpec(PandaGenerateSpec(2));
  train.projection.resize(0, 0);
  const SolveResult result = Solve(RobotProblem(Method::kPolicy), train);
  const double nupe = TestNupe(result, test);
  std::printf("panda quadratic, policy, projection: robot: nUPE %.3g\n", nupe);
  EXPECT_LE(nupe, 0.05);
}

TEST(RobotProjection, StreamingPathComputesNPerChunk) {
  const std::string dir = TempDir();
  Dataset train = GenerateFromSpec(PandaGenerateSpec(1));
  const Dataset test = GenerateFromSpec(PandaGenerateSpec(2));
  train.projection.resize(0, 0);
  train.a.resize(0, 0);
  train.phi.resize(0);
  const std::string data = dir + "/train.csv";
  WriteDataset(data, train);
  ProblemSpec problem = RobotProblem(Method::kPotential);
  problem.data = data;
  problem.path = dir + "/problem.yaml";
  StreamingOptions options;
  options.chunk_rows = 300;  // several chunks
  options.min_bytes = 0;
  ASSERT_TRUE(ShouldStream(problem, options));
  const SolveResult streamed = SolvePotentialStreaming(problem, options);
  EXPECT_EQ(streamed.model.projection, nullspace::ProjectionMode::kRobot);
  const double nupe = TestNupe(streamed, test);
  std::printf("panda quadratic, streamed, projection: robot: nUPE %.3g\n",
              nupe);
  EXPECT_LE(nupe, 1e-3);
}

TEST(RobotProjection, ProblemFileKeys) {
  const std::string dir = TempDir();
  const ProblemSpec spec = ParseProblem(
      "data: d.csv\nmethod: potential\nprojection: robot\n"
      "robot: {urdf: robots/panda.urdf, base: panda_link0, tip: panda_link8}\n"
      "constraints: [hand, 'link:panda_link4', none]\n",
      dir + "/p.yaml");
  EXPECT_EQ(spec.projection, ProjectionMode::kRobot);
  EXPECT_EQ(spec.robot.urdf, dir + "/robots/panda.urdf");
  EXPECT_EQ(spec.robot.tip, "panda_link8");
  ASSERT_EQ(spec.constraints.size(), 3u);
  EXPECT_EQ(spec.constraints[1], "link:panda_link4");
  EXPECT_THROW(ParseProblem("data: d.csv\nmethod: potential\n"
                            "projection: robot\nconstraints: [hand]\n",
                            "p.yaml"),
               InputError);
  EXPECT_THROW(ParseProblem("data: d.csv\nmethod: potential\n"
                            "projection: robot\nrobot: {urdf: r.urdf}\n",
                            "p.yaml"),
               InputError);
  EXPECT_THROW(ParseProblem("data: d.csv\nmethod: potential\n"
                            "robot: {link: r.urdf}\n",
                            "p.yaml"),
               InputError);
}

// Bad input through the app: one error line naming the file, exit 1, no
// model written.
void ExpectSolveError(const std::string& dir, const std::string& problem_text,
                      const std::string& fragment) {
  const std::string problem = WriteFile(dir + "/bad.yaml", problem_text);
  const std::string model = dir + "/bad_model.json";
  const auto run = RunApp("solve " + problem + " --output " + model);
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_EQ(run.err.rfind("error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(fragment), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(test::FileExists(model));
}

TEST(RobotProjection, BadInputThroughTheApp) {
  const std::string dir = TempDir();
  const std::string data = dir + "/panda.csv";
  ASSERT_EQ(RunApp("generate --spec " + PandaSpec(dir, 3) +
                   " --trajectories 4 --steps 10 --output " + data)
                .status,
            0);
  const std::string urdf = ShippedRobot("panda.urdf");
  const std::string head = "data: " + data +
                           "\nmethod: potential\nprojection: robot\n"
                           "robot: {urdf: " +
                           urdf + "}\n";
  // A constraint name the robot lacks.
  ExpectSolveError(dir, head + "constraints: [hand, 'link:wam4', none, none]\n",
                   "bad.yaml: constraints: " + urdf +
                       ": constraint 'link:wam4': the chain panda_link0 → "
                       "panda_link8 has no link 'wam4'");
  ExpectSolveError(dir, head + "constraints: [hand, elbow, none, none]\n",
                   "unknown robot constraint 'elbow'");
  // Constraint index out of range (the data use 0…3).
  ExpectSolveError(dir, head + "constraints: [hand, none]\n",
                   "is out of range (the problem lists 2 constraints: 0…1)");
  // Dimension ≠ the chain's joints: the planar URDF has 3.
  ExpectSolveError(dir,
                   "data: " + data +
                       "\nmethod: potential\nprojection: robot\n"
                       "robot: {urdf: " +
                       ShippedRobot("planar3.urdf") +
                       "}\nconstraints: [hand, none, none, none]\n",
                   "the data have D = 7 state columns but the robot's chain "
                   "base → hand");
  // A missing URDF, and a tip not below the base.
  ExpectSolveError(dir,
                   "data: " + data +
                       "\nmethod: potential\nprojection: robot\n"
                       "robot: {urdf: nothere.urdf}\nconstraints: [hand]\n",
                   "nothere.urdf: cannot open the URDF file");
  ExpectSolveError(dir,
                   head.substr(0, head.size() - 2) +
                       ", base: panda_link4, tip: panda_link2}\n"
                       "constraints: [hand]\n",
                   "the tip link 'panda_link2' is not below the base link "
                   "'panda_link4'");
  // No constraint column.
  Dataset d = ReadDataset(data);
  d.constraint.clear();
  WriteDataset(dir + "/plain.csv", d);
  ExpectSolveError(dir,
                   "data: " + dir + "/plain.csv" +
                       head.substr(head.find('\n')) + "constraints: [hand]\n",
                   "no 'constraint' column");
}

TEST(RobotProjection, GenerateSpecBadRobotInput) {
  const std::string dir = TempDir();
  const std::string out = dir + "/out.csv";
  auto expect = [&](const std::string& spec, const std::string& fragment) {
    const std::string path = WriteFile(dir + "/g.yaml", spec);
    const auto run = RunApp("generate --spec " + path + " --output " + out);
    EXPECT_EQ(run.status, 1);
    EXPECT_NE(run.err.find(fragment), std::string::npos) << run.err;
    EXPECT_FALSE(test::FileExists(out));
  };
  expect("robot: {urdf: " + ShippedRobot("panda.urdf") +
             "}\nconstraints: {pool: [wrist]}\n",
         "unknown robot constraint 'wrist'");
  expect("robot: {urdf: missing.urdf}\n", "missing.urdf: cannot open");
  expect("robot: {urdf: " + ShippedRobot("panda.urdf") +
             "}\npolicy: {type: quadratic, centre: [0, 0, 0]}\n",
         "centre has 3 entries but the state has 7");
  expect("robot: {urdf: " + ShippedRobot("panda.urdf") +
             "}\nstart: {low: -3, high: 3}\n",
         "leaves its limits");
}

TEST(RobotProjection, ForceControlOnTheIiwa) {
  GenerateSpec spec;
  spec.robot.urdf = ShippedRobot("iiwa14.urdf");
  spec.link_lengths.clear();
  spec.control = ControlKind::kForce;
  spec.rmrc.trajectories = 3;
  spec.rmrc.steps = 20;
  const Dataset d = GenerateFromSpec(spec);
  ASSERT_EQ(d.dim, 7);
  ASSERT_TRUE(d.has_constraint());
  // RAC: N = M(I − A⁺A)M⁻¹ with A = J M⁻¹... so J M⁻¹ N = 0 for the
  // active constraint.
  const RobotModel robot = RobotModel::FromUrdfFile(spec.robot.urdf);
  const auto pool =
      ParseRobotConstraints({"hand", "hand_orientation", "none"}, robot);
  for (int64_t n = 0; n < d.size(); ++n) {
    const Eigen::VectorXd q = d.x.row(n).transpose();
    Eigen::MatrixXd j;
    pool[d.constraint[n]].Jacobian(robot, q, &j);
    const Eigen::MatrixXd n_matrix = d.Projection(n);
    const Eigen::MatrixXd m_inverse = robot.MassMatrix(q).inverse();
    if (j.rows() > 0) {
      EXPECT_LT((j * m_inverse * n_matrix).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

}  // namespace
}  // namespace nullspace
