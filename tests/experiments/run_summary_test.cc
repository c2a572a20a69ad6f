#include "nbv/experiments/run_summary.h"

#include <cmath>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {

ModelSet TwoBoxes() {
  ModelSet set;
  for (const char* name : {"a", "b"}) {
    ModelSpec m;
    m.name = name;
    m.size_m = Eigen::Vector3d(0.2, 0.2, 0.4);
    m.prior = 0.5;
    m.distinguishing_normal_O = Eigen::Vector3d::UnitX();
    set.models.push_back(m);
  }
  return set;
}

FrameRecord Frame(double t, double p_b, double camera_angle) {
  FrameRecord f;
  f.stamp_s = t;
  f.true_X_WO = PoseVector::Zero();
  PoseVector c = PoseVector::Zero();
  c[0] = std::cos(camera_angle);
  c[1] = std::sin(camera_angle);
  c[2] = 0.2;
  f.true_X_WC = c;
  f.models.resize(2);
  f.models[0].probability = 1 - p_b;
  f.models[1].probability = p_b;
  f.models[1].mean_X_WO << 0.03, 0.04, 0, 0, 0, 0.1;
  return f;
}

TEST(Summarize, FindsIdentificationTimeDecisionsAndFinalErrors) {
  // The +x face of b faces a camera at angle 0 but not one at angle pi.
  std::vector<FrameRecord> frames = {Frame(0, 0.5, M_PI), Frame(1, 0.52, M_PI),
                                     Frame(2, 0.7, 0.0), Frame(3, 0.97, 0.0),
                                     Frame(4, 0.99, 0.0)};
  std::vector<DecisionRecord> decisions(2);
  decisions[0].stamp_s = 0.0;
  decisions[1].stamp_s = 2.5;
  const RunSummary s = Summarize(TwoBoxes(), 1, frames, decisions, 0.95);
  EXPECT_EQ(s.true_model, "b");
  EXPECT_EQ(s.identified_model, "b");
  EXPECT_DOUBLE_EQ(s.p_true_final, 0.99);
  ASSERT_TRUE(s.time_to_identify_s.has_value());
  EXPECT_DOUBLE_EQ(*s.time_to_identify_s, 3.0);
  EXPECT_EQ(*s.decisions_to_identify, 2);
  ASSERT_TRUE(s.first_distinguishing_view_s.has_value());
  EXPECT_DOUBLE_EQ(*s.first_distinguishing_view_s, 2.0);
  EXPECT_NEAR(s.max_deviation_before_distinguishing_view, 0.02, 1e-12);
  EXPECT_NEAR(*s.position_error_m, 0.05, 1e-12);
  EXPECT_NEAR(*s.orientation_error_rad, 0.1, 1e-12);
}

TEST(Summarize, NeverIdentifiedGivesNull) {
  const RunSummary s = Summarize(TwoBoxes(), 0, {Frame(0, 0.5, M_PI), Frame(1, 0.6, M_PI)}, {}, 0.95);
  EXPECT_FALSE(s.time_to_identify_s.has_value());
  EXPECT_FALSE(s.first_distinguishing_view_s.has_value());
  EXPECT_EQ(s.identified_model, "b");
  EXPECT_NE(ToJson(s).find("\"time_to_identify_s\": null"), std::string::npos);
}

TEST(Summarize, ATieIdentifiesNoModel) {
  // Both models at 0.5 (up to rounding): nothing told them apart.
  const RunSummary s =
      Summarize(TwoBoxes(), 0, {Frame(0, 0.5, M_PI), Frame(1, 0.5 + 1e-12, M_PI)}, {}, 0.95);
  EXPECT_EQ(s.identified_model, "");
  EXPECT_NE(ToJson(s).find("\"identified_model\": null"), std::string::npos) << ToJson(s);
}

TEST(Summarize, PoseErrorsAreAgainstTheOdometryReferenceAndInTheWorld) {
  FrameRecord f = Frame(0, 0.99, 0.0);
  // Odometry places the object 3 cm off in x and turned 0.2 rad about z; the estimate
  // (0.03, 0.04, yaw 0.1 -- see Frame) is then 4 cm and 0.1 rad from that reference.
  PoseVector ref = PoseVector::Zero();
  ref << 0.03, 0.0, 0.0, 0.0, 0.0, 0.2;
  f.reference_X_WO = ref;
  const RunSummary s = Summarize(TwoBoxes(), 1, {f}, {}, 0.95);
  EXPECT_NEAR(*s.position_error_m, 0.04, 1e-12);
  EXPECT_NEAR(*s.orientation_error_rad, 0.1, 1e-12);
  EXPECT_NEAR(*s.world_position_error_m, 0.05, 1e-12);
  EXPECT_NEAR(*s.world_orientation_error_rad, 0.1, 1e-12);
}

TEST(OrientationError, IsTheAngleOfTheRelativeRotation) {
  PoseVector a = PoseVector::Zero(), b = PoseVector::Zero();
  a[3] = 0.3;  // roll
  b[3] = 0.3;
  b[5] = 0.2;  // plus yaw
  EXPECT_NEAR(OrientationError(a, b), 0.2, 1e-9);
  EXPECT_NEAR(OrientationError(a, a), 0.0, 1e-9);
}

}  // namespace
}  // namespace nbv::experiments
