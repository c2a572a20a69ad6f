#include "nbv/core/model_matcher.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "nbv/core/action_space.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

ViewTableGrid Grid() {
  ViewTableGrid g;
  g.num_azimuth = 12;
  g.num_elevation = 3;
  g.num_distance = 1;
  return g;
}

struct Fixture {
  SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 20);
  ModelDatabase db = world.BuildDatabase(Grid(), 1);
  // Camera at ring angle -45 deg: sees the shared +x face and model 0's distinct -y face.
  Eigen::Isometry3d X_WC = RingBasePose(-M_PI / 4, 1.0) * DefaultRingCameraMount();
  Measurement Observe(int model, std::uint64_t seed, SyntheticObservationTruth* truth) const {
    std::mt19937_64 rng(seed);
    return world.Observe(model, Eigen::Isometry3d::Identity(), X_WC, 0.0, rng, truth);
  }
};

ModelMatcherOptions Options(ModelMatcherOptions::Method method) {
  ModelMatcherOptions o;
  o.method = method;
  return o;
}

TEST(ModelMatcher, MatchesAreTheTrueCorrespondencesWithL2Distances) {
  const Fixture f;
  SyntheticObservationTruth truth;
  const Measurement m = f.Observe(0, 1, &truth);
  ASSERT_GT(m.features.size(), 20u);
  for (auto method : {ModelMatcherOptions::Method::kBestBinFirst,
                      ModelMatcherOptions::Method::kBruteForce}) {
    const ModelMatcher matcher(f.db, Options(method));
    const auto matches = matcher.MatchModel(m, 0);
    int correct = 0, outliers_matched = 0;
    for (const FeatureMatch& fm : matches) {
      const int expected = truth.model_feature[fm.measured];
      if (expected < 0) ++outliers_matched;
      if (expected == fm.model_feature) ++correct;
      const double l2 = cv::norm(m.descriptors.row(fm.measured),
                                 f.db.model(0).descriptors.row(fm.model_feature), cv::NORM_L2);
      EXPECT_NEAR(fm.distance, l2, 1e-3 * l2 + 1e-4) << "distance is not the L2 distance";
    }
    int real = 0;
    for (int t : truth.model_feature) real += t >= 0 ? 1 : 0;
    EXPECT_EQ(outliers_matched, 0);
    EXPECT_EQ(correct, real) << "every detected model feature is matched to itself";
    EXPECT_EQ(static_cast<int>(matches.size()), real);
  }
}

TEST(ModelMatcher, SharedFacesMatchEveryModelDistinctFaceOnlyItsOwn) {
  const Fixture f;
  SyntheticObservationTruth truth;
  const Measurement m = f.Observe(0, 2, &truth);
  const ModelMatcher matcher(f.db, Options(ModelMatcherOptions::Method::kBestBinFirst));
  const auto all = matcher.Match(m);
  ASSERT_EQ(all.size(), 4u);
  int distinct_seen = 0, shared_seen = 0;
  for (int t : truth.model_feature) {
    if (t < 0) continue;
    (f.world.model(0).features[t].face >= 3 ? distinct_seen : shared_seen)++;
  }
  ASSERT_GT(distinct_seen, 5);
  ASSERT_GT(shared_seen, 5);
  EXPECT_EQ(static_cast<int>(all[0].size()), distinct_seen + shared_seen);
  for (int j = 1; j < 4; ++j) EXPECT_EQ(static_cast<int>(all[j].size()), shared_seen) << "model " << j;
}

TEST(ModelMatcher, BestBinFirstIsReproducibleAndAgreesWithBruteForce) {
  const Fixture f;
  const Measurement m = f.Observe(2, 3, nullptr);
  const ModelMatcher a(f.db, Options(ModelMatcherOptions::Method::kBestBinFirst));
  const ModelMatcher b(f.db, Options(ModelMatcherOptions::Method::kBestBinFirst));
  const ModelMatcher bf(f.db, Options(ModelMatcherOptions::Method::kBruteForce));
  for (int j = 0; j < 4; ++j) {
    const auto ma = a.MatchModel(m, j), mb = b.MatchModel(m, j), mbf = bf.MatchModel(m, j);
    ASSERT_EQ(ma.size(), mb.size());
    ASSERT_EQ(ma.size(), mbf.size());
    for (size_t k = 0; k < ma.size(); ++k) {
      EXPECT_EQ(ma[k].measured, mb[k].measured);
      EXPECT_EQ(ma[k].model_feature, mb[k].model_feature);
      EXPECT_EQ(ma[k].distance, mb[k].distance);
      EXPECT_EQ(ma[k].model_feature, mbf[k].model_feature);
    }
  }
}

TEST(ModelMatcher, RatioTestRejectsAmbiguousMatches) {
  // A model whose two features have almost the same descriptor: a query near both is
  // ambiguous and rejected by the ratio test; without the test it is accepted.
  ModelDatabase db;
  const int m = db.AddModel("twin", 1.0);
  cv::Mat d1 = cv::Mat::zeros(1, 8, CV_32F), d2 = cv::Mat::zeros(1, 8, CV_32F),
          d3 = cv::Mat::zeros(1, 8, CV_32F);
  d1.at<float>(0, 0) = 1.0f;
  d2.at<float>(0, 0) = 1.05f;
  d3.at<float>(0, 5) = 10.0f;
  db.AddFeature(m, Eigen::Vector3d::Zero(), d1);
  db.AddFeature(m, Eigen::Vector3d::UnitX(), d2);
  db.AddFeature(m, Eigen::Vector3d::UnitY(), d3);
  cv::Mat q = cv::Mat::zeros(2, 8, CV_32F);
  // Between the twins: L2 ratio 0.023 / 0.027 = 0.85 > 0.8 (squared it would pass).
  q.at<float>(0, 0) = 1.023f;
  q.at<float>(1, 5) = 9.9f;    // clearly feature 2
  for (auto method : {ModelMatcherOptions::Method::kBestBinFirst,
                      ModelMatcherOptions::Method::kBruteForce}) {
    ModelMatcherOptions o = Options(method);
    const auto with_ratio = ModelMatcher(db, o).MatchDescriptors(q, 0);
    ASSERT_EQ(with_ratio.size(), 1u);
    EXPECT_EQ(with_ratio[0].measured, 1);
    EXPECT_EQ(with_ratio[0].model_feature, 2);
    o.ratio = 1.0;
    EXPECT_EQ(ModelMatcher(db, o).MatchDescriptors(q, 0).size(), 2u);
  }
}

TEST(ModelMatcher, IdentitiesJoinFeaturesThatLookAlikeOnlyAtTheSamePlace) {
  // Two models; feature 0 is one physical feature (same point, same look); feature 1 looks
  // the same in both but sits 3 cm apart (a corner patch of each model's own face); feature
  // 2 differs in look.
  ModelDatabase db;
  auto descriptor = [](int k, float v) {
    cv::Mat d = cv::Mat::zeros(1, 8, CV_32F);
    d.at<float>(0, k) = v;
    return d;
  };
  for (int m = 0; m < 2; ++m) {
    const int i = db.AddModel(m == 0 ? "a" : "b", 0.5);
    db.AddFeature(i, Eigen::Vector3d(0.1, 0.0, 0.2), descriptor(0, 10.0f));
    db.AddFeature(i, Eigen::Vector3d(0.15, -0.15 + 0.03 * m, 0.3), descriptor(3, 10.0f));
    db.AddFeature(i, Eigen::Vector3d(0.0, 0.1, 0.1), descriptor(5 + m, 10.0f));
  }
  const ModelMatcher matcher(db, Options(ModelMatcherOptions::Method::kBruteForce));
  const auto id = MatchFeatureIdentities(db, matcher);  // default gate: 1.5 cm
  ASSERT_EQ(id.size(), 2u);
  EXPECT_EQ(id[0][0], id[1][0]) << "the same feature in both models";
  EXPECT_NE(id[0][1], id[1][1]) << "alike, but 3 cm apart: two features";
  EXPECT_NE(id[0][2], id[1][2]) << "different look";
  const auto loose = MatchFeatureIdentities(db, matcher, 0.05);
  EXPECT_EQ(loose[0][1], loose[1][1]) << "within a 5 cm gate they are joined";
  EXPECT_THROW(MatchFeatureIdentities(db, matcher, 0.0), std::invalid_argument);
}

TEST(ModelMatcher, BadInputThrows) {
  const Fixture f;
  const ModelMatcher matcher(f.db, ModelMatcherOptions{});
  EXPECT_THROW(matcher.MatchDescriptors(cv::Mat::zeros(2, 64, CV_32F), 0), std::invalid_argument);
  EXPECT_THROW(matcher.MatchDescriptors(cv::Mat::zeros(2, 128, CV_8U), 0), std::invalid_argument);
  EXPECT_THROW(matcher.MatchDescriptors(cv::Mat::zeros(2, 128, CV_32F), 7), std::invalid_argument);
  Measurement m = f.Observe(0, 4, nullptr);
  m.features.pop_back();
  EXPECT_THROW(matcher.Match(m), std::invalid_argument);
  ModelMatcherOptions o;
  o.ratio = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = ModelMatcherOptions{};
  o.max_checks = 0;
  EXPECT_THROW(ModelMatcher(f.db, o), std::invalid_argument);
  EXPECT_TRUE(matcher.Match(Measurement{})[0].empty());
}

}  // namespace
}  // namespace nbv
