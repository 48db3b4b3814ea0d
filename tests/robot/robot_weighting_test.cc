// projection: robot with a weight (robot.weight): a constant diagonal W
// against the closed form W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹, force control's RAC and
// operational-space N against what `generate` with control: force wrote,
// learning from force-control data, and the bad inputs.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <fstream>

#include "tests/robot/robot_test_util.h"
#include "tests/solve_test_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

using test::TestNupe;
namespace {

using test::ShippedRobot;

const std::vector<std::string> kPool = {"hand", "hand_z+hand_orientation",
                                        "link:panda_link4", "none"};

GenerateSpec PandaForceSpec(uint64_t seed, ForceWeighting weighting) {
  GenerateSpec spec;
  spec.robot.urdf = ShippedRobot("panda.urdf");
  spec.link_lengths.clear();
  spec.control = ControlKind::kForce;
  spec.force.weighting = weighting;
  spec.rmrc.seed = seed;
  spec.rmrc.trajectories = 20;
  spec.rmrc.steps = 20;
  spec.rmrc.schedule.constraints = kPool;
  return spec;
}

RobotWeighting Weighting(RobotWeighting::Kind kind) {
  RobotWeighting w;
  w.kind = kind;
  return w;
}

double MaxDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(RobotWeighting, DiagonalWeightIsTheClosedForm) {
  const RobotModel robot =
      RobotModel::FromUrdfFile(ShippedRobot("iiwa14.urdf"));
  RobotWeighting weighting = Weighting(RobotWeighting::kDiagonal);
  weighting.diagonal = {1, 2, 3, 0.5, 4, 0.25, 1.5};
  const std::vector<std::string> pool = {"hand", "hand_pose", "none"};
  const RobotProjector projector({ShippedRobot("iiwa14.urdf"), "", ""}, pool,
                                 "problem.yaml", weighting);
  Random rng(3);
  Dataset data;
  data.path = "data.csv";
  data.dim = 7;
  data.x.resize(30, 7);
  for (int n = 0; n < 30; ++n) {
    data.x.row(n) = test::RandomConfiguration(robot, &rng).transpose();
    data.constraint.push_back(n % 3);
  }
  projector.Fill(&data, 2);
  const Eigen::Map<const Eigen::VectorXd> w(weighting.diagonal.data(), 7);
  const Eigen::MatrixXd w_inverse = w.cwiseInverse().asDiagonal();
  double worst = 0, asymmetry = 0;
  for (int n = 0; n < 30; ++n) {
    const Eigen::VectorXd q = data.x.row(n).transpose();
    Eigen::MatrixXd j;
    RobotConstraint::Parse(pool[n % 3], robot).Jacobian(robot, q, &j);
    Eigen::MatrixXd expected = Eigen::MatrixXd::Identity(7, 7);
    if (j.rows() > 0) {
      expected -= w_inverse * j.transpose() *
                  (j * w_inverse * j.transpose()).inverse() * j;
    }
    const Eigen::MatrixXd got = data.Projection(n);
    worst = std::max(worst, MaxDifference(got, expected));
    asymmetry = std::max(asymmetry, MaxDifference(got, got.transpose()));
    if (j.rows() > 0) {
      EXPECT_LT((j * got).cwiseAbs().maxCoeff(), 1e-10);
    }
    EXPECT_LT(MaxDifference(got * got, got), 1e-10);
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(asymmetry, 1e-3);  // oblique, as W ≠ I makes it
}

// The N that force control used (written by generate) is what projection:
// robot recomputes from q, the constraint index and the URDF's M(q).
TEST(RobotWeighting, RacAndOsfRecomputeForceControlsN) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  for (const auto& [weighting, kind] :
       {std::pair{ForceWeighting::kRac, RobotWeighting::kRac},
        std::pair{ForceWeighting::kOperationalSpace,
                  RobotWeighting::kOperationalSpace}}) {
    GenerateSpec spec = PandaForceSpec(1, weighting);
    spec.rmrc.trajectories = 8;
    spec.rmrc.steps = 5;
    const Dataset generated = GenerateFromSpec(spec);
    ASSERT_TRUE(generated.has_projection());
    Dataset data = generated;
    data.projection.resize(0, 0);
    RobotProjector({ShippedRobot("panda.urdf"), "", ""}, kPool, "problem.yaml",
                   Weighting(kind))
        .Fill(&data);
    Dataset orthogonal = generated;
    RobotProjector({ShippedRobot("panda.urdf"), "", ""}, kPool, "problem.yaml")
        .Fill(&orthogonal);
    double worst = 0, identity_differs = 0;
    for (int64_t n = 0; n < data.size(); ++n) {
      const Eigen::MatrixXd expected = generated.Projection(n);
      const Eigen::MatrixXd got = data.Projection(n);
      worst = std::max(worst, MaxDifference(got, expected));
      identity_differs = std::max(
          identity_differs,
          MaxDifference(Eigen::MatrixXd(orthogonal.Projection(n)), expected));
      // The task rows in the acceleration domain, J M⁻¹, annihilate N.
      Eigen::MatrixXd j;
      const Eigen::VectorXd q = data.x.row(n).transpose();
      RobotConstraint::Parse(kPool[data.constraint[n]], robot)
          .Jacobian(robot, q, &j);
      if (j.rows() > 0) {
        const Eigen::MatrixXd ajm = j * robot.MassMatrix(q).inverse();
        EXPECT_LT((ajm * got).cwiseAbs().maxCoeff(), 1e-9 * ajm.norm());
      }
    }
    EXPECT_LT(worst, 1e-9) << ForceWeightingName(weighting);
    EXPECT_GT(identity_differs, 1e-2) << ForceWeightingName(weighting);
  }
}

// Learning a quadratic potential from RAC force-control data without N
// columns: with robot.weight: rac it is recovered; the orthogonal N does
// not explain the data as well.
TEST(RobotWeighting, PotentialFromForceControlDataWithRac) {
  Dataset train = GenerateFromSpec(PandaForceSpec(1, ForceWeighting::kRac));
  const Dataset test =
      GenerateFromSpec(PandaForceSpec(2, ForceWeighting::kRac));
  train.projection.resize(0, 0);
  ProblemSpec problem;
  problem.path = "problem.yaml";
  problem.method = Method::kPotential;
  problem.projection = ProjectionMode::kRobot;
  problem.robot.urdf = ShippedRobot("panda.urdf");
  problem.constraints = kPool;
  problem.robot_weight = Weighting(RobotWeighting::kRac);
  const SolveResult rac = Solve(problem, train);
  EXPECT_EQ(rac.model.training["robot"]["weight"], "rac");
  const double nupe = TestNupe(rac, test);
  problem.robot_weight = {};
  const double nupe_identity = TestNupe(Solve(problem, train), test);
  std::printf("panda RAC data: nUPE %.3g with weight rac, %.3g with identity\n",
              nupe, nupe_identity);
  EXPECT_LE(nupe, 1e-3);
  EXPECT_GT(nupe_identity, 10 * nupe);
}

TEST(RobotWeighting, BadWeightsAreOneErrorNamingTheFile) {
  const std::string dir = test::TempDir();
  const auto parse = [&](const std::string& weight,
                         const std::string& method = "potential") {
    const std::string path = dir + "/problem.yaml";
    std::ofstream(path) << "data: d.csv\nmethod: " << method
                        << "\nprojection: robot\nrobot: {urdf: "
                        << ShippedRobot("panda.urdf") << ", weight: " << weight
                        << "}\nconstraints: [hand]\n";
    return path;
  };
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(ReadProblemFile(parse("rac")).robot_weight.kind,
            RobotWeighting::kRac);
  EXPECT_EQ(ReadProblemFile(parse("osf")).robot_weight.kind,
            RobotWeighting::kOperationalSpace);
  EXPECT_EQ(ReadProblemFile(parse("[1, 2, 3, 4, 5, 6, 7]"))
                .robot_weight.diagonal.size(),
            7u);
  const std::string unknown = message([&] { ReadProblemFile(parse("mass")); });
  EXPECT_NE(unknown.find("problem.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("robot.weight"), std::string::npos) << unknown;
  EXPECT_NE(message([&] { ReadProblemFile(parse("[1, -2]")); }).find("> 0"),
            std::string::npos);
  EXPECT_NE(message([&] { ReadProblemFile(parse("[]")); }).find("empty"),
            std::string::npos);
  EXPECT_NE(message([&] {
              ReadProblemFile(parse("rac", "euclid"));
            }).find("orthogonal"),
            std::string::npos);
  // The wrong number of diagonal entries: named at the projector.
  const ProblemSpec short_weight = ReadProblemFile(parse("[1, 2, 3]"));
  const std::string size = message([&] {
    RobotProjector(short_weight.robot, short_weight.constraints,
                   short_weight.path, short_weight.robot_weight);
  });
  EXPECT_NE(size.find("problem.yaml"), std::string::npos) << size;
  EXPECT_NE(size.find("3 diagonal entries"), std::string::npos) << size;
  // rac on a URDF without inertias names the URDF.
  const std::string urdf = dir + "/massless.urdf";
  std::ofstream(urdf) << R"(<robot name="two">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>)";
  const std::string massless = message([&] {
    RobotProjector({urdf, "", ""}, {"hand_x"}, "problem.yaml",
                   Weighting(RobotWeighting::kRac));
  });
  EXPECT_NE(massless.find("massless.urdf"), std::string::npos) << massless;
  EXPECT_NE(massless.find("inertias"), std::string::npos) << massless;
}

}  // namespace
}  // namespace nullspace
