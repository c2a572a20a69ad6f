// The sweep configs of the test model sets (experiments/configs/varied4_sweep.yaml,
// pairs4_sweep.yaml, prisms4_sweep.yaml) load, point at their sets and databases, compare
// the four planners under the adversarial operator with the default motion noise, take the
// other operators by --set as their comments say, and start with the identifying faces
// turned away.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "nbv/experiments/experiment_config.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

std::string Config(const std::string& set) {
  return (fs::path(NBV_SOURCE_DIR) / "experiments/configs" / (set + "_sweep.yaml")).string();
}

// Whether a face of outward normal n_O (object frame) faces the robot at its start.
bool FacesRobotAtStart(const ExperimentConfig& c, const Eigen::Vector3d& n_O) {
  const double yaw = c.sim.base_yaw_rad, a = c.sim.robot_start_angle_rad;
  const Eigen::Vector2d n_W(std::cos(yaw) * n_O.x() - std::sin(yaw) * n_O.y(),
                            std::sin(yaw) * n_O.x() + std::cos(yaw) * n_O.y());
  const Eigen::Vector2d to_robot =
      c.ring_radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)) - c.sim.base_position_W;
  return n_W.dot(to_robot) > 1e-6;
}

class ModelSetSweepConfig : public testing::TestWithParam<const char*> {};

TEST_P(ModelSetSweepConfig, LoadsWithItsSetDatabaseAndTheDefaultMotionNoise) {
  const std::string set = GetParam();
  const ExperimentConfig c = LoadExperimentConfig(Config(set));
  EXPECT_EQ(fs::path(c.database_path).lexically_normal(),
            (fs::path(NBV_SOURCE_DIR) / "build/databases" / (set + ".nbvdb")).lexically_normal());
  ASSERT_EQ(c.model_set.models.size(), 4u);
  EXPECT_NE(c.model_set.models[0].mesh_path.find("assets/models/" + set + "/"), std::string::npos)
      << c.model_set.models[0].mesh_path;
  EXPECT_EQ(c.planner.compare,
            (std::vector<std::string>{"information_gain", "random", "fixed_sweep", "greedy"}));
  EXPECT_EQ(c.sim.operator_policy.kind, sim::OperatorKind::kAdversarial);
  // The point of these sets: the defaults, not a noise tuned to the operator.
  const YAML::Node yaml = YAML::LoadFile(Config(set));
  EXPECT_FALSE(yaml["planner"]["motion_sigma_per_sqrt_s"]) << set << " sets its own motion noise";
}

TEST_P(ModelSetSweepConfig, TakesTheOtherOperatorsBySet) {
  for (const auto& [name, kind] : {std::pair{"static", sim::OperatorKind::kStatic},
                                   std::pair{"random_walk", sim::OperatorKind::kRandomWalk}}) {
    const ExperimentConfig c =
        LoadExperimentConfig(Config(GetParam()), {std::string("sim.operator.policy=") + name});
    EXPECT_EQ(c.sim.operator_policy.kind, kind) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, ModelSetSweepConfig, testing::Values("varied4", "pairs4", "prisms4"));

TEST(ModelSetSweepConfig, Varied4StartsWithItsDistinguishingFaceAway) {
  const ExperimentConfig c = LoadExperimentConfig(Config("varied4"));
  const Eigen::Vector3d n = *c.model_set.models[0].distinguishing_normal_O;
  EXPECT_EQ(n, Eigen::Vector3d(0, -1, 0));
  EXPECT_FALSE(FacesRobotAtStart(c, n));
  EXPECT_TRUE(FacesRobotAtStart(c, -n));
}

TEST(ModelSetSweepConfig, Prisms4StartsWithItsDistinguishingSideAway) {
  const ExperimentConfig c = LoadExperimentConfig(Config("prisms4"));
  EXPECT_EQ(*c.model_set.models[0].distinguishing_normal_O, Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(FacesRobotAtStart(c, Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(FacesRobotAtStart(c, Eigen::Vector3d(-1, 0, 0)));
}

TEST(ModelSetSweepConfig, Pairs4StartsWithBothIdentifyingFacesAway) {
  const ExperimentConfig c = LoadExperimentConfig(Config("pairs4"));
  EXPECT_FALSE(FacesRobotAtStart(c, Eigen::Vector3d(1, 0, 0)));
  EXPECT_FALSE(FacesRobotAtStart(c, Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(FacesRobotAtStart(c, Eigen::Vector3d(-1, 0, 0)));
  EXPECT_TRUE(FacesRobotAtStart(c, Eigen::Vector3d(0, -1, 0)));
}

// experiments/configs/many_64.yaml (issue 16): the 64-box set of make_many_assets, the
// four planners, the stopping rule, and only the shared -y face towards the robot at the
// start (+x, +y and -x, which name a model together, are edge-on or away).
TEST(ModelSetSweepConfig, Many64LoadsItsSixtyFourModelsWithTheSharedFaceTowardsTheRobot) {
  const std::string path = (fs::path(NBV_SOURCE_DIR) / "experiments/configs/many_64.yaml").string();
  const ExperimentConfig c = LoadExperimentConfig(path);
  ASSERT_EQ(c.model_set.models.size(), 64u);
  EXPECT_EQ(fs::path(c.database_path).lexically_normal(),
            (fs::path(NBV_SOURCE_DIR) / "build/databases/many64.nbvdb").lexically_normal());
  EXPECT_NE(c.model_set.models[0].mesh_path.find("assets/models/many64/"), std::string::npos);
  EXPECT_EQ(c.planner.compare,
            (std::vector<std::string>{"information_gain", "random", "fixed_sweep", "greedy"}));
  EXPECT_FALSE(YAML::LoadFile(path)["planner"]["motion_sigma_per_sqrt_s"]);
  EXPECT_TRUE(FacesRobotAtStart(c, Eigen::Vector3d(0, -1, 0)));
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0)}) {
    EXPECT_FALSE(FacesRobotAtStart(c, n)) << n.transpose();
  }
  // The other sets of the generator by --set, as the config's comment says.
  const ExperimentConfig c16 = LoadExperimentConfig(
      path, {"models=../../assets/models/many16/models.yaml", "true_model=m00"});
  EXPECT_EQ(c16.model_set.models.size(), 16u);
}

}  // namespace
}  // namespace nbv::experiments
