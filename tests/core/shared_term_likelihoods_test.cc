#include "nbv/core/shared_term_likelihoods.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "paper_box_world.h"

#include "nbv/core/action_space.h"
#include "nbv/core/multi_model_tracker.h"

namespace nbv {
namespace {

std::vector<const MeasurementModel*> ModelsOf(const MultiModelTracker& t) {
  std::vector<const MeasurementModel*> models;
  for (int i = 0; i < t.num_models(); ++i) models.push_back(&t.filter(i).measurement_model());
  return models;
}

// Box 1 seen from where its distinguishing face and a shared face are both in view, the
// matches identity-consistent (as the tracker makes them), 60 poses around the truth.
struct Frame {
  Eigen::Isometry3d X_WC;
  std::vector<PreparedMeasurement> prepared;
  std::vector<Pose6> particles;
};

Frame MakeFrame(const MultiModelTracker& t, const test::PaperBoxWorld& w) {
  Frame f;
  const Pose6 truth{0.03, -0.02, 0.0, 0.0, 0.0, -0.4};
  f.X_WC = RingBasePose(-M_PI / 2 - 0.4 + 0.75, 1.0) * DefaultRingCameraMount();
  std::mt19937_64 rng(8);
  const Measurement m = w.world.Observe(1, truth.ToIsometry(), f.X_WC, 0.0, rng);
  const auto matches = t.matcher().Match(m);
  for (int i = 0; i < t.num_models(); ++i) {
    f.prepared.push_back(t.filter(i).measurement_model().Prepare(m, matches[i]));
  }
  std::normal_distribution<double> n(0.0, 1.0);
  for (int p = 0; p < 60; ++p) {
    f.particles.push_back(Pose6{truth.x + 0.004 * n(rng), truth.y + 0.004 * n(rng),
                                truth.z + 0.002 * n(rng), 0.01 * n(rng), 0.01 * n(rng),
                                truth.gamma + 0.02 * n(rng)});
  }
  return f;
}

// Every model's value at every particle is its own MeasurementModel::LogLikelihoodPair,
// summed in another order, while the terms of the shared faces are evaluated once.
TEST(SharedTermLikelihoods, EqualEachModelsOwnLikelihoodWithSharedTermsEvaluatedOnce) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  MultiModelTracker t(w.db, MultiModelTrackerOptions{});
  const Frame f = MakeFrame(t, w);
  const auto models = ModelsOf(t);
  const SharedTermLikelihoods s(models, SharedTermLikelihoods::TermClasses(models, w.db.feature_identities()),
                                f.prepared);
  int own = 0;
  for (const PreparedMeasurement& p : f.prepared) own += static_cast<int>(p.matched.size());
  EXPECT_EQ(s.num_model_terms(), own);
  // The shared face's terms are every model's: far fewer evaluated than the models hold.
  EXPECT_LT(s.num_shared_terms(), own / 2) << s.num_shared_terms() << " of " << own;
  std::vector<std::vector<double>> with, without, with_only, without_only;
  s.Evaluate(f.particles, f.X_WC, &with, &without);
  s.Evaluate(f.particles, f.X_WC, &with_only, nullptr);
  s.Evaluate(f.particles, f.X_WC, nullptr, &without_only);
  ASSERT_EQ(with.size(), models.size());
  const Eigen::Isometry3d X_CW = f.X_WC.inverse();
  for (size_t i = 0; i < models.size(); ++i) {
    ASSERT_EQ(with[i].size(), f.particles.size());
    for (size_t p = 0; p < f.particles.size(); ++p) {
      const auto ref =
          models[i]->LogLikelihoodPair(f.prepared[i], X_CW * f.particles[p].ToIsometry());
      EXPECT_NEAR(with[i][p], ref.with_detection, 1e-12 * (1.0 + std::abs(ref.with_detection)))
          << "model " << i << " particle " << p;
      EXPECT_NEAR(without[i][p], ref.without_detection,
                  1e-12 * (1.0 + std::abs(ref.without_detection)))
          << "model " << i << " particle " << p;
      EXPECT_EQ(with_only[i][p], with[i][p]);
      EXPECT_EQ(without_only[i][p], without[i][p]);
    }
  }
}

// Features of one identity whose models score terms differently (another model point
// sigma here) are kept apart: nothing is shared, and the values are still each model's.
TEST(SharedTermLikelihoods, ModelsThatScoreDifferentlyShareNothing) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  MultiModelTracker t(w.db, MultiModelTrackerOptions{});
  const auto same = ModelsOf(t);
  MeasurementModelOptions other = t.options().measurement;
  other.model_point_sigma_m *= 2.0;
  const MeasurementModel model0(w.db.model(0), other);
  std::vector<const MeasurementModel*> mixed = same;
  mixed[0] = &model0;
  const FeatureIdentities& ids = w.db.feature_identities();
  const auto classes_same = SharedTermLikelihoods::TermClasses(same, ids);
  const auto classes_mixed = SharedTermLikelihoods::TermClasses(mixed, ids);
  int merged_same = 0, merged_mixed_with_0 = 0;
  for (const auto& owners : ids.owners) {
    for (const auto& [j, g] : owners) {
      if (j == 0) continue;
      for (const auto& [i, f] : owners) {
        if (i != 0) continue;
        merged_same += classes_same[j][g] == classes_same[0][f] ? 1 : 0;
        merged_mixed_with_0 += classes_mixed[j][g] == classes_mixed[0][f] ? 1 : 0;
      }
    }
  }
  EXPECT_GT(merged_same, 10);
  EXPECT_EQ(merged_mixed_with_0, 0);
}

// The tracker with and without the shared terms: the same beliefs, frame by frame.
TEST(SharedTermLikelihoods, TrackerBeliefIsTheReferences) {
  const test::PaperBoxWorld& w = test::SharedPaperBoxWorld();
  MultiModelTrackerOptions o;
  o.filter.num_particles = 200;
  MultiModelTrackerOptions reference = o;
  reference.share_identical_terms = false;
  MultiModelTracker a(w.db, o), b(w.db, reference);
  const Pose6 truth{0.03, -0.02, 0.0, 0.0, 0.0, -0.4};
  std::mt19937_64 rng(6);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Isometry3d X_WC = RingBasePose(-0.6 - 0.08 * k, 1.0) * DefaultRingCameraMount();
    const Measurement m = w.world.Observe(1, truth.ToIsometry(), X_WC, 0.2 * k, rng);
    a.Update(m, X_WC);
    b.Update(m, X_WC);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(a.belief().log_probabilities()[i], b.belief().log_probabilities()[i],
                  1e-9 * (1.0 + std::abs(b.belief().log_probabilities()[i])))
          << "frame " << k << " model " << i;
      EXPECT_LT(PoseMinus(a.Estimate(i).mean_X_WO, b.Estimate(i).mean_X_WO).norm(), 1e-9)
          << "frame " << k << " model " << i;
    }
  }
  EXPECT_GT(a.belief().probability(1), 0.99) << "the distinguishing face was seen";
}

}  // namespace
}  // namespace nbv
