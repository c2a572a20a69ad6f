#include "nbv/experiments/run_summary.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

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
  ASSERT_TRUE(s.max_deviation_before_distinguishing_view.has_value());
  EXPECT_NEAR(*s.max_deviation_before_distinguishing_view, 0.02, 1e-12);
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

TEST(Summarize, WithoutADistinguishingFaceThereIsNoDeviationBeforeIt) {
  // As on pairs4: no model names a distinguishing face. The deviation before a view of it
  // is undefined (it was the whole trial's, 0.49 here), not a number.
  ModelSet set = TwoBoxes();
  for (ModelSpec& m : set.models) m.distinguishing_normal_O.reset();
  const RunSummary s = Summarize(set, 1, {Frame(0, 0.5, 0.0), Frame(1, 0.99, 0.0)}, {}, 0.95);
  EXPECT_FALSE(s.first_distinguishing_view_s.has_value());
  EXPECT_FALSE(s.max_deviation_before_distinguishing_view.has_value());
  EXPECT_NE(ToJson(s).find("\"max_deviation_before_distinguishing_view\": null"),
            std::string::npos)
      << ToJson(s);
  ASSERT_TRUE(s.time_to_identify_s.has_value());
  EXPECT_DOUBLE_EQ(*s.time_to_identify_s, 1.0);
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

ModelSet ThreeBoxes() {
  ModelSet set;
  for (const char* name : {"a", "b", "c"}) {
    ModelSpec m;
    m.name = name;
    m.size_m = Eigen::Vector3d(0.2, 0.2, 0.4);
    m.prior = 1.0 / 3.0;
    set.models.push_back(m);
  }
  return set;
}

// A frame of three models with the given probabilities; no filter is initialised.
FrameRecord Probabilities(double t, double pa, double pb, double pc) {
  FrameRecord f;
  f.stamp_s = t;
  f.models.resize(3);
  f.models[0].probability = pa;
  f.models[1].probability = pb;
  f.models[2].probability = pc;
  for (ModelEstimateRecord& m : f.models) {
    m.mean_X_WO.setConstant(std::nan(""));
    m.covariance_X_WO.setConstant(std::nan(""));
    m.effective_sample_size = std::nan("");
  }
  return f;
}

// b is true; c, a wrong model, reaches 0.95 first, holds it over two episodes, then b wins.
// Frame intervals are uneven so that which interval counts matters.
std::vector<FrameRecord> WrongModelFirst() {
  return {Probabilities(10.0, 0.34, 0.33, 0.33), Probabilities(10.2, 0.1, 0.3, 0.6),
          Probabilities(10.5, 0.01, 0.03, 0.96), Probabilities(10.9, 0.0, 0.01, 0.99),
          Probabilities(11.0, 0.1, 0.5, 0.4),   Probabilities(11.6, 0.0, 0.04, 0.96),
          Probabilities(12.0, 0.01, 0.97, 0.02), Probabilities(12.3, 0.0, 0.99, 0.01)};
}

TEST(Summarize, AWrongModelCrossingFirstIsTheFirstIdentification) {
  const RunSummary s = Summarize(ThreeBoxes(), 1, WrongModelFirst(), {}, 0.95);
  EXPECT_EQ(s.first_identified_model, "c");
  ASSERT_TRUE(s.first_identified_s.has_value());
  EXPECT_NEAR(*s.first_identified_s, 0.5, 1e-12);  // from the first frame, at 10.0 s
  ASSERT_TRUE(s.first_identification_correct.has_value());
  EXPECT_FALSE(*s.first_identification_correct);
  ASSERT_TRUE(s.time_to_identify_s.has_value());
  EXPECT_NEAR(*s.time_to_identify_s, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(*s.max_wrong_probability, 0.99);
  // c >= 0.95 at 10.5, 10.9 and 11.6 s; each holds until the next frame:
  // (10.9 - 10.5) + (11.0 - 10.9) + (12.0 - 11.6) = 0.9 s.
  EXPECT_NEAR(*s.wrong_confident_s, 0.9, 1e-12);
  const std::string json = ToJson(s);
  EXPECT_NE(json.find("\"first_identified_model\": \"c\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"first_identification_correct\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"wrong_confident_s\": 0.9,"), std::string::npos) << json;
}

TEST(Summarize, TheTrueModelCrossingFirstIsACorrectFirstIdentification) {
  std::vector<FrameRecord> frames = {Probabilities(0.0, 0.3, 0.4, 0.3),
                                     Probabilities(0.2, 0.02, 0.96, 0.02),
                                     Probabilities(0.4, 0.9, 0.05, 0.05)};
  const RunSummary s = Summarize(ThreeBoxes(), 1, frames, {}, 0.95);
  EXPECT_EQ(s.first_identified_model, "b");
  EXPECT_TRUE(*s.first_identification_correct);
  EXPECT_DOUBLE_EQ(*s.max_wrong_probability, 0.9);
  EXPECT_EQ(*s.wrong_confident_s, 0.0);  // a wrong model near, never at, the threshold
}

TEST(Summarize, NoIdentificationLeavesTheFirstIdentificationNull) {
  const RunSummary s = Summarize(
      ThreeBoxes(), 0, {Probabilities(0, 0.4, 0.3, 0.3), Probabilities(1, 0.5, 0.4, 0.1)}, {}, 0.95);
  EXPECT_EQ(s.first_identified_model, "");
  EXPECT_FALSE(s.first_identified_s.has_value());
  EXPECT_FALSE(s.first_identification_correct.has_value());
  const std::string json = ToJson(s);
  EXPECT_NE(json.find("\"first_identified_model\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"first_identification_correct\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"pose_nees_mean\": null"), std::string::npos) << json;
}

// Frames where b (true) is tracked with known errors and covariances.
//   0: b uninitialised.
//   1: b initialised, no matches yet (before its first match: left out), a 1 m error.
//   2: first match. Error (1 cm, 0, 0, 0, 0, -0.02 rad across +-pi), Sigma = diag(1e-4, 1,
//      1, 1, 1, 4e-4): NEES = 1 + 1 = 2.
//   3: no matches, still tracked. x-y error (0.02, -0.01) with the block [[4e-4, 1e-4],
//      [1e-4, 1e-4]]: NEES = (1e-4 0.02^2 + 2 1e-4 0.02 0.01 + 4e-4 0.01^2) / 3e-8 = 4.
//   4: b lost (uninitialised): left out.
// Mean NEES (2 + 4) / 2 = 3 over 2 frames. The truth is 5 cm off the reference in every
// frame: using it instead of the reference would change every NEES.
std::vector<FrameRecord> TrackedTrueModel() {
  std::vector<FrameRecord> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(Probabilities(0.2 * k, 0.3, 0.4, 0.3));
  PoseVector ref = PoseVector::Zero();
  ref << 1.0, 2.0, 0.0, 0.0, 0.0, -M_PI + 0.01;
  for (FrameRecord& f : frames) {
    f.reference_X_WO = ref;
    f.true_X_WO = ref;
    (*f.true_X_WO)[0] += 0.05;
  }
  auto track = [&](FrameRecord& f, const PoseVector& mean, const PoseCovariance& cov, int matches,
                   double ess, int distinct) {
    ModelEstimateRecord& m = f.models[1];
    m.mean_X_WO = mean;
    m.covariance_X_WO = cov;
    m.matches = matches;
    m.effective_sample_size = ess;
    m.particles = 500;
    m.distinct_particles = distinct;
  };
  PoseVector far = ref;
  far[0] += 1.0;
  track(frames[1], far, PoseCovariance::Identity() * 1e-6, 0, 3.0, 1);
  PoseVector e2 = ref;
  e2[0] += 0.01;
  e2[5] = M_PI - 0.01;  // -0.02 rad from the reference, wrapped
  PoseCovariance c2 = PoseCovariance::Identity();
  c2(0, 0) = 1e-4;
  c2(5, 5) = 4e-4;
  track(frames[2], e2, c2, 12, 300.0, 400);
  PoseVector e3 = ref;
  e3[0] += 0.02;
  e3[1] -= 0.01;
  PoseCovariance c3 = PoseCovariance::Identity();
  c3(0, 0) = 4e-4;
  c3(1, 1) = 1e-4;
  c3(0, 1) = c3(1, 0) = 1e-4;
  track(frames[3], e3, c3, 0, 120.0, 7);
  // A wrong model with a degenerate set does not count.
  frames[3].models[2].mean_X_WO = ref;
  frames[3].models[2].covariance_X_WO = PoseCovariance::Zero();
  frames[3].models[2].matches = 5;
  frames[3].models[2].effective_sample_size = 1.0;
  frames[3].models[2].particles = 500;
  frames[3].models[2].distinct_particles = 1;
  return frames;
}

TEST(Summarize, PoseNeesIsTheMeanOverTheTrackedFramesAgainstTheReference) {
  const RunSummary s = Summarize(ThreeBoxes(), 1, TrackedTrueModel(), {}, 0.95);
  EXPECT_EQ(s.pose_nees_frames, 2);
  ASSERT_TRUE(s.pose_nees_mean.has_value());
  EXPECT_NEAR(*s.pose_nees_mean, 3.0, 1e-9);
  // /usr/bin/python3 -c "from scipy.stats import chi2;
  //   print(repr(chi2.ppf(0.025, 12) / 2), repr(chi2.ppf(0.975, 12) / 2))"  (SciPy 1.10.1)
  EXPECT_NEAR(*s.pose_nees_band_low, 2.2018942534908508, 1e-9);
  EXPECT_NEAR(*s.pose_nees_band_high, 11.66833207932267, 1e-9);
}

TEST(Summarize, PoseNeesFallsBackToTheTruthWithoutAReference) {
  std::vector<FrameRecord> frames = TrackedTrueModel();
  for (FrameRecord& f : frames) {
    f.true_X_WO = f.reference_X_WO;
    f.reference_X_WO.reset();
  }
  EXPECT_NEAR(*Summarize(ThreeBoxes(), 1, frames, {}, 0.95).pose_nees_mean, 3.0, 1e-9);
}

TEST(Summarize, ACollapsedTrueModelGivesAHugeFiniteNees) {
  std::vector<FrameRecord> frames = TrackedTrueModel();
  frames[3].models[1].covariance_X_WO.setZero();  // all particles one; error (2, -1) cm
  const RunSummary s = Summarize(ThreeBoxes(), 1, frames, {}, 0.95);
  // (2 + (0.02^2 + 0.01^2) / 1e-12) / 2 = (2 + 5e8) / 2.
  EXPECT_NEAR(*s.pose_nees_mean, (2.0 + 5e8) / 2.0, 1e-3);
  EXPECT_NE(ToJson(s).find("\"pose_nees_mean\": 250000001,"), std::string::npos) << ToJson(s);
}

TEST(Summarize, MinimumEssIsTheTrueModelsOverItsTrackedFrames) {
  const RunSummary s = Summarize(ThreeBoxes(), 1, TrackedTrueModel(), {}, 0.95);
  ASSERT_TRUE(s.min_true_ess.has_value());
  EXPECT_DOUBLE_EQ(*s.min_true_ess, 120.0);  // not frame 1's 3 (before the first match)
  EXPECT_DOUBLE_EQ(*s.min_true_ess_fraction, 120.0 / 500.0);
  EXPECT_EQ(*s.min_true_distinct_particles, 7);
}

TEST(Summarize, TooFewModelRecordsIsAnError) {
  std::vector<FrameRecord> frames = WrongModelFirst();
  frames[3].models.pop_back();
  EXPECT_THROW(Summarize(ThreeBoxes(), 1, frames, {}, 0.95), std::invalid_argument);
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
