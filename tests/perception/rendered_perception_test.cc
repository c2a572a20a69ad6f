// Recognition on rendered scenes: the box4 models rendered off-screen (OSMesa), seen
// through the real SIFT stereo pipeline, matched (Best-Bin-First) against a database
// trained on the simulator's training stage; RANSAC poses against the true poses.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/core/model_matcher.h"
#include "nbv/core/pose_hypothesis.h"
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

  std::vector<PointCorrespondence> Correspondences(const Measurement& m, int model,
                                                   std::vector<FeatureMatch>* matches_out = nullptr) {
    const std::vector<FeatureMatch> matches = matcher_->MatchModel(m, model);
    std::vector<PointCorrespondence> c;
    for (const FeatureMatch& f : matches) {
      c.push_back({database_->model(model).points_O[f.model_feature], m.features[f.measured].p_C});
    }
    if (matches_out != nullptr) *matches_out = matches;
    return c;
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
  const std::vector<PointCorrespondence> c = Correspondences(m, 0);
  ASSERT_GE(c.size(), 10u);
  std::mt19937_64 rng(1);
  const std::vector<PoseHypothesis> h = EstimatePoseHypotheses(c, PoseRansacOptions{}, rng);
  ASSERT_FALSE(h.empty());
  const Eigen::Isometry3d truth = X_WC.inverse() * X_WO;
  const double dt = (h[0].X_CO.translation() - truth.translation()).norm();
  const double dr = Eigen::AngleAxisd(h[0].X_CO.linear().transpose() * truth.linear()).angle();
  EXPECT_LT(dt, 0.01) << "translation error (m); " << h[0].inliers.size() << " inliers of " << c.size();
  EXPECT_LT(dr, 2.0 * M_PI / 180.0) << "rotation error (rad)";
}

// The face the matches' RANSAC inliers lie on, by majority.
int DominantFace(const std::vector<FeatureMatch>& matches, const PoseHypothesis& h,
                 const ModelEntry& model) {
  std::map<int, int> votes;
  for (int i : h.inliers) ++votes[model.labels[matches[i].model_feature]];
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
    const Scene s = Render(0, X_WO, CameraAround(X_WO, azimuth, 1.0));
    const Measurement m = extractor_.Extract(s.frame, calib_);
    std::vector<FeatureMatch> matches;
    const std::vector<PointCorrespondence> c = Correspondences(m, 0, &matches);
    std::mt19937_64 rng(2);
    const std::vector<PoseHypothesis> h = EstimatePoseHypotheses(c, PoseRansacOptions{}, rng);
    ASSERT_FALSE(h.empty()) << "azimuth " << azimuth;
    EXPECT_EQ(DominantFace(matches, h[0], database_->model(0)), face) << "azimuth " << azimuth;
  }
}

TEST_F(RenderedPerception, SharedFacesMatchAcrossModelsAndTheDistinguishingFaceDoesNot) {
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  // A shared face (-x) of box1 in view: box2's database explains it just as well, with the
  // same object-frame points.
  {
    const Scene s = Render(0, X_WO, CameraAround(X_WO, M_PI, 1.0));
    const Measurement m = extractor_.Extract(s.frame, calib_);
    std::vector<FeatureMatch> to1, to2;
    const auto c1 = Correspondences(m, 0, &to1);
    const auto c2 = Correspondences(m, 1, &to2);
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
    ASSERT_GT(both, 15);
    EXPECT_GT(same_place, both * 9 / 10) << "a measured feature matches the same place on both models";
  }
  // The distinguishing face (+x) of box1 in view: box1 matches it, box2 hardly.
  {
    const Scene s = Render(0, X_WO, CameraAround(X_WO, 0.0, 1.0));
    const Measurement m = extractor_.Extract(s.frame, calib_);
    std::vector<FeatureMatch> to1, to2;
    const auto c1 = Correspondences(m, 0, &to1);
    const auto c2 = Correspondences(m, 1, &to2);
    ASSERT_GT(to1.size(), 20u);
    EXPECT_LT(to2.size(), to1.size() / 4) << "box2's +x face differs; matches " << to2.size()
                                          << " vs " << to1.size();
  }
}

}  // namespace
}  // namespace nbv
