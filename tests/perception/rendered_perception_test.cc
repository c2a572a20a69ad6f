// Recognition on rendered scenes: the box4 models rendered off-screen (OSMesa), seen
// through the real SIFT stereo pipeline, matched (Best-Bin-First) against a database
// trained on the simulator's training stage; RANSAC poses against the true poses.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/core/measurement_model.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/pose_filter.h"
#include "nbv/core/stereo_feature_extractor.h"
#include "nbv/core/training.h"
#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"
#include "nbv/sim/stereo_renderer.h"
#include "rendered_scene.h"
#include "synthetic_stereo.h"

namespace nbv {
namespace {

using test::CameraAround;
using test::Scene;
using test::Yaw;

// Face labels of BoxFaceLabel: 0 +x (box4's distinguishing face), 1 -x, 2 +y, 3 -y.
constexpr int kPlusX = 0, kMinusX = 1, kPlusY = 2, kMinusY = 3;

class RenderedPerception : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ModelSet box4 = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
    // Two of the four models are enough to check shared and distinguishing faces.
    set_ = new ModelSet(box4);
    set_->models.resize(2);
    set_->models[0].prior = set_->models[1].prior = 0.5;
    sim::SimOptions sim;
    sim.model_set = *set_;
    sim.pixel_noise_sigma = 2.0;
    const std::unique_ptr<TrainingStage> stage = sim::MakeSimTrainingStage(sim);
    TrainingOptions training;
    training.distances_m = {1.0};
    training.num_azimuths = 36;
    database_ = new ModelDatabase(TrainModelDatabase(*set_, *stage, training));
    matcher_ = new ModelMatcher(*database_, ModelMatcherOptions{});
  }
  static void TearDownTestSuite() {
    delete matcher_;
    delete database_;
    delete set_;
  }

  Scene Render(int model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WC) const {
    return test::Render(calib_, set_->models[model].mesh_path, X_WO, X_WC);
  }

  std::vector<FeatureMatch> Matches(const Measurement& m, int model) const {
    return matcher_->MatchModel(m, model);
  }

  // The pose filter's RANSAC hypothesis X_WO (InitializeFromMeasurement keeps it as
  // particle 0), nullopt when it finds none.
  std::optional<Eigen::Isometry3d> RansacPose(const Measurement& m,
                                              const std::vector<FeatureMatch>& matches,
                                              const Eigen::Isometry3d& X_WC,
                                              std::uint64_t seed) const {
    PoseFilter f(database_->model(0), PoseFilterOptions{}, MeasurementModelOptions{}, seed);
    if (!f.InitializeFromMeasurement(m, matches, X_WC)) return std::nullopt;
    return f.particles()[0].ToIsometry();
  }

  static ModelSet* set_;
  static ModelDatabase* database_;
  static ModelMatcher* matcher_;
  const StereoCalibration calib_ = test::Bumblebee320();
  const StereoFeatureExtractor extractor_;
};

ModelSet* RenderedPerception::set_ = nullptr;
ModelDatabase* RenderedPerception::database_ = nullptr;
ModelMatcher* RenderedPerception::matcher_ = nullptr;

TEST_F(RenderedPerception, RansacPoseFromARenderedFrameIsWithinOneCentimetreAndTwoDegrees) {
  // A pose and viewpoint that are not training views: object moved and turned, camera
  // between two training azimuths and nearer than the training ring.
  const Eigen::Isometry3d X_WO = Yaw(0.3, {0.05, -0.03, 0.0});
  const Eigen::Isometry3d X_WC = CameraAround(X_WO, 2.0, 0.95);
  const Scene s = Render(0, X_WO, X_WC);
  const Measurement m = extractor_.Extract(s.frame, calib_);
  const std::vector<FeatureMatch> matches = Matches(m, 0);
  ASSERT_GE(matches.size(), 10u);
  const std::optional<Eigen::Isometry3d> X = RansacPose(m, matches, X_WC, 1);
  ASSERT_TRUE(X.has_value());
  const double dt = (X->translation() - X_WO.translation()).norm();
  const double dr = Eigen::AngleAxisd(X->linear().transpose() * X_WO.linear()).angle();
  std::cout << "RANSAC pose: " << matches.size() << " matches, translation error " << dt
            << " m, rotation error " << dr * 180.0 / M_PI << " deg\n";
  EXPECT_LT(dt, 0.01) << "translation error (m); " << matches.size() << " matches";
  EXPECT_LT(dr, 2.0 * M_PI / 180.0) << "rotation error (rad)";
}

// The face the inliers of the RANSAC pose X_WO lie on, by majority (the inlier test of the
// measurement model, PoseFilterOptions::inlier_chi2).
int DominantFace(const Measurement& m, const std::vector<FeatureMatch>& matches,
                 const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_WO,
                 const ModelEntry& model) {
  const MeasurementModel mm(model, MeasurementModelOptions{});
  const PreparedMeasurement prepared = mm.Prepare(m, matches);
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  std::map<int, int> votes;
  for (const PreparedMeasurement::Term& t : prepared.matched) {
    const Eigen::Vector3d r = t.p_C - X_CO * model.points_O[t.model_feature];
    if (r.dot(t.information * r) < PoseFilterOptions{}.inlier_chi2) ++votes[model.labels[t.model_feature]];
  }
  int best = -1, count = 0;
  for (const auto& [face, n] : votes) {
    if (n > count) {
      best = face;
      count = n;
    }
  }
  return best;
}

TEST_F(RenderedPerception, TheFaceInViewIsRecognisedFromTheMatches) {
  const Eigen::Isometry3d X_WO = Yaw(-0.4, {0.0, 0.02, 0.0});
  const std::vector<std::pair<double, int>> views = {
      {0.05, kPlusX}, {M_PI + 0.05, kMinusX}, {M_PI / 2 - 0.05, kPlusY}, {-M_PI / 2 + 0.1, kMinusY}};
  for (const auto& [azimuth, face] : views) {
    const Eigen::Isometry3d X_WC = CameraAround(X_WO, azimuth, 1.0);
    const Scene s = Render(0, X_WO, X_WC);
    const Measurement m = extractor_.Extract(s.frame, calib_);
    const std::vector<FeatureMatch> matches = Matches(m, 0);
    const std::optional<Eigen::Isometry3d> X = RansacPose(m, matches, X_WC, 2);
    ASSERT_TRUE(X.has_value()) << "azimuth " << azimuth;
    const int dominant = DominantFace(m, matches, X_WC, *X, database_->model(0));
    std::cout << "azimuth " << azimuth << ": " << matches.size() << " matches, face " << dominant
              << " (expected " << face << ")\n";
    EXPECT_EQ(dominant, face) << "azimuth " << azimuth;
  }
}

TEST_F(RenderedPerception, SharedFacesMatchAcrossModelsAndTheDistinguishingFaceDoesNot) {
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  // A shared face (-x) of box1 in view: box2's database explains it just as well, with the
  // same object-frame points.
  {
    const Scene s = Render(0, X_WO, CameraAround(X_WO, M_PI, 1.0));
    const Measurement m = extractor_.Extract(s.frame, calib_);
    const std::vector<FeatureMatch> to1 = Matches(m, 0), to2 = Matches(m, 1);
    ASSERT_GT(to1.size(), 20u);
    EXPECT_GT(to2.size(), to1.size() * 7 / 10) << "box2 shares the face: it should match as well";
    std::map<int, Eigen::Vector3d> p1;
    for (const FeatureMatch& f : to1) p1[f.measured] = database_->model(0).points_O[f.model_feature];
    int both = 0, same_place = 0;
    for (const FeatureMatch& f : to2) {
      const auto it = p1.find(f.measured);
      if (it == p1.end()) continue;
      ++both;
      if ((it->second - database_->model(1).points_O[f.model_feature]).norm() < 0.01) ++same_place;
    }
    std::cout << "shared face: " << to1.size() << " matches to box1, " << to2.size()
              << " to box2; " << same_place << " of " << both << " common at the same place\n";
    ASSERT_GT(both, 15);
    EXPECT_GT(same_place, both * 9 / 10) << "a measured feature matches the same place on both models";
  }
  // The distinguishing face (+x) of box1 in view: box1 matches it, box2 hardly.
  {
    const Scene s = Render(0, X_WO, CameraAround(X_WO, 0.0, 1.0));
    const Measurement m = extractor_.Extract(s.frame, calib_);
    const std::vector<FeatureMatch> to1 = Matches(m, 0), to2 = Matches(m, 1);
    std::cout << "distinguishing face: " << to1.size() << " matches to box1, " << to2.size()
              << " to box2\n";
    ASSERT_GT(to1.size(), 20u);
    EXPECT_LT(to2.size(), to1.size() / 4) << "box2's +x face differs; matches " << to2.size()
                                          << " vs " << to1.size();
  }
}

// The core's measurement model p(D | X, M_i) (Eq. 2) fed with real features: at the true
// pose, a view of a shared face explains box1 and box2 alike, a view of box1's own face
// explains box1 far better -- what makes the model probabilities of Fig. 2 move.
TEST_F(RenderedPerception, RealFeaturesDriveTheMeasurementModel) {
  const Eigen::Isometry3d X_WO = Yaw(0.2, {0.02, 0.0, 0.0});
  auto log_likelihoods = [&](double azimuth) {
    const Eigen::Isometry3d X_WC = CameraAround(X_WO, azimuth, 1.0);
    const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
    const Measurement m = extractor_.Extract(Render(0, X_WO, X_WC).frame, calib_);
    std::vector<double> ll;
    for (int i = 0; i < 2; ++i) {
      const MeasurementModel model(database_->model(i), MeasurementModelOptions{});
      const std::vector<FeatureMatch> matches = matcher_->MatchModel(m, i);
      const PreparedMeasurement prepared = model.Prepare(m, matches);
      ll.push_back(model.LogLikelihood(prepared, X_CO));
      if (matches.size() < 20) continue;  // nothing of this model in view: no pose information
      // The true pose explains the data better than the object 5 cm off.
      Eigen::Isometry3d off = X_CO;
      off.translation() += Eigen::Vector3d(0.05, 0, 0);
      EXPECT_GT(ll.back(), model.LogLikelihood(prepared, off)) << "model " << i;
    }
    std::cout << "azimuth " << azimuth << ": log p(D | X, box1) = " << ll[0]
              << ", log p(D | X, box2) = " << ll[1] << "\n";
    return ll;
  };
  // The -x face (shared): within 3 % of each other (measured 1.9 %, 42 nats of 2200).
  // Not equal, although the shared features are identical in both databases: a few
  // measured features match one model and not the other (shared-face features too rare
  // in one model's training to be learned jointly; ratio tests that see the model's other
  // features), and each match is worth ~12 nats. A belief that multiplies these per frame
  // drifts; see the report to the integrator.
  const std::vector<double> shared = log_likelihoods(M_PI + 0.1);
  EXPECT_LT(std::abs(shared[0] - shared[1]), 0.03 * std::abs(shared[0]));
  // The +x face (box1's own): box1 ahead by a wide margin (> 50 nats, i.e. odds > e^50).
  const std::vector<double> own = log_likelihoods(0.1);
  EXPECT_GT(own[0] - own[1], 50.0);
}

}  // namespace
}  // namespace nbv
