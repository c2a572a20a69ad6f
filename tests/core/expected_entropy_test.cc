// F2 (calcExpectedEntropy, Eq. 16-19) against an exact enumeration, and the fast path
// against the literal reference.
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.h"
#include "nbv/core/action_space.h"
#include "nbv/core/model_belief.h"
#include "nbv/core/next_best_view_planner.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

using Mode = NextBestViewPlannerOptions::Mode;

// ---------------------------------------------------------------------------------------
// A discrete case: a one-bin view table, exact feature positions (zero noise), one
// particle per model, no motion. A simulated measurement is then only a set of detected
// feature identities, so E[H+] is a finite sum over all detection sets.

struct DiscreteFeature {
  int label;
  double p_detect;
};
struct DiscreteModel {
  double prior;
  std::vector<DiscreteFeature> features;
};

constexpr double kModelSigma = 0.01;
constexpr double kOutlier = 0.05;
constexpr double kClutter = 1.0;
constexpr double kPmin = 0.02;

Eigen::Vector3d LabelPoint(int label) {
  return Eigen::Vector3d(0.05 * label, 0.02 * (label % 3), 0.1 + 0.01 * label);
}

cv::Mat LabelDescriptor(int label) {
  std::mt19937_64 rng(1000 + label);
  std::normal_distribution<float> n;
  cv::Mat d(1, 16, CV_32F);
  for (int k = 0; k < 16; ++k) d.at<float>(0, k) = n(rng);
  return d;
}

ModelDatabase MakeDiscreteDatabase(const std::vector<DiscreteModel>& models) {
  ModelDatabase db;
  ViewTableGrid g;
  g.num_azimuth = g.num_elevation = g.num_distance = 1;
  for (size_t i = 0; i < models.size(); ++i) {
    std::string name = "m";
    name += std::to_string(i);
    const int m = db.AddModel(name, models[i].prior);
    ViewTableBuilder b(g, static_cast<int>(models[i].features.size()));
    std::vector<ViewTableBuilder::Expected> e;
    for (size_t f = 0; f < models[i].features.size(); ++f) {
      const DiscreteFeature& df = models[i].features[f];
      db.AddFeature(m, LabelPoint(df.label), LabelDescriptor(df.label), df.label);
      e.push_back({static_cast<int>(f), df.p_detect, Eigen::Vector3d::Zero()});
    }
    b.AddExpectedObservation(Eigen::Isometry3d::Identity(), e);
    db.SetViewTable(m, b.Build());
  }
  // Equal labels are one feature across models.
  std::vector<std::vector<int>> identity;
  for (const ModelEntry& m : db.models()) identity.push_back(m.labels);
  db.SetFeatureIdentities(identity);
  return db;
}

MultiModelTrackerOptions DiscreteTrackerOptions() {
  MultiModelTrackerOptions o;
  o.filter.motion_sigma_per_sqrt_s.setZero();
  o.filter.min_step_sigma.setZero();
  o.measurement.model_point_sigma_m = kModelSigma;
  o.measurement.outlier_probability = kOutlier;
  o.measurement.clutter_density_per_m3 = kClutter;
  o.measurement.min_detect_probability = kPmin;
  o.matcher.method = ModelMatcherOptions::Method::kBruteForce;
  // The enumeration below is Eq. (16)-(19) with the paper's independent points.
  o.evidence.enabled = false;
  return o;
}

// Independent computation of F2 by enumeration: returns E[H+] (bits) and the variance of
// the Monte Carlo estimator with one sample per model (sum_i p_i^2 Var_i(h)).
struct Exact {
  double expected_entropy = 0.0;
  double variance_one_sample = 0.0;
};

Exact Enumerate(const std::vector<DiscreteModel>& models) {
  const double n0 = std::pow(2 * M_PI * (kModelSigma * kModelSigma + 1e-12), -1.5);
  const double log_match = std::log((1 - kOutlier) * n0 + kOutlier * kClutter);
  auto clamp = [](double p) { return std::min(std::max(p, kPmin), 1 - kPmin); };
  Exact out;
  for (const DiscreteModel& src : models) {
    const int k = static_cast<int>(src.features.size());
    double mean = 0.0, second = 0.0;
    for (int mask = 0; mask < (1 << k); ++mask) {
      double prob = 1.0;
      std::set<int> seen;
      for (int f = 0; f < k; ++f) {
        const bool det = mask & (1 << f);
        prob *= det ? src.features[f].p_detect : 1 - src.features[f].p_detect;
        if (det) seen.insert(src.features[f].label);
      }
      if (prob == 0.0) continue;
      std::vector<double> log_post;
      for (const DiscreteModel& hyp : models) {
        double l = std::log(hyp.prior);
        std::set<int> owned;
        for (const DiscreteFeature& f : hyp.features) {
          owned.insert(f.label);
          const double p = clamp(f.p_detect);
          l += seen.count(f.label) ? std::log(p) + log_match : std::log(1 - p);
        }
        for (int label : seen) {
          if (!owned.count(label)) l += std::log(kClutter);
        }
        log_post.push_back(l);
      }
      const double h = ModelBelief::EntropyBitsFromLog(log_post);
      mean += prob * h;
      second += prob * h * h;
    }
    out.expected_entropy += src.prior * mean;
    out.variance_one_sample += src.prior * src.prior * (second - mean * mean);
  }
  return out;
}

std::vector<DiscreteModel> ThreeModels() {
  // s0 (label 0) is on every model but less visible on m2; a1 (label 1) is on m0 and m2.
  return {{0.5, {{0, 0.9}, {1, 0.6}}},
          {0.3, {{0, 0.9}, {2, 0.3}}},
          {0.2, {{0, 0.5}, {1, 0.6}, {3, 0.7}}}};
}

struct DiscretePlanner {
  ModelDatabase db;
  std::unique_ptr<MultiModelTracker> tracker;
  std::unique_ptr<NextBestViewPlanner> planner;
  CandidateAction u;
  DiscretePlanner(const std::vector<DiscreteModel>& models, Mode mode) : db(MakeDiscreteDatabase(models)) {
    NextBestViewPlannerOptions po;
    po.mode = mode;
    planner = MakeNbvPlanner(po);
    tracker = std::make_unique<MultiModelTracker>(db, DiscreteTrackerOptions());
    for (int i = 0; i < db.num_models(); ++i) {
      tracker->mutable_filter(i).SetParticles({Pose6{}}, {1.0});
    }
    u.X_WC = LookAt(Eigen::Vector3d(1.0, 0.0, 0.1), Eigen::Vector3d(0, 0, 0.1));
  }
  static std::unique_ptr<NextBestViewPlanner> MakeNbvPlanner(const NextBestViewPlannerOptions& po) {
    RingActionSpaceOptions ring;
    ring.num_positions = 1;
    return std::make_unique<NextBestViewPlanner>(std::make_unique<RingActionSpace>(ring), po);
  }
  double Estimate(int n, std::uint64_t seed, int max_sources = 16) {
    NextBestViewPlannerOptions po = planner->options();
    po.num_samples = n;
    po.fast_max_sources = max_sources;
    // A fresh planner per N (options are fixed at construction), on the same state.
    std::mt19937_64 rng(seed);
    return MakeNbvPlanner(po)->CalcExpectedEntropy(*tracker, u, rng);
  }
};

class MonteCarloConvergence : public ::testing::TestWithParam<Mode> {};

TEST_P(MonteCarloConvergence, ErrorShrinksAsOneOverSqrtN) {
  const auto models = ThreeModels();
  const Exact exact = Enumerate(models);
  ASSERT_GT(exact.variance_one_sample, 1e-4) << "the case must not be trivial";
  DiscretePlanner dp(models, GetParam());
  const int kSeeds = 24;
  std::vector<double> rms;
  for (int n : {10, 40, 160, 640}) {
    double se = 0.0;
    for (int s = 0; s < kSeeds; ++s) {
      const double e = dp.Estimate(n, 77 + s) - exact.expected_entropy;
      se += e * e;
    }
    const double r = std::sqrt(se / kSeeds);
    const double predicted = std::sqrt(exact.variance_one_sample / n);
    // The RMS error over 24 seeds is within sampling error of sigma / sqrt(N).
    EXPECT_GT(r, 0.55 * predicted) << "N = " << n;
    EXPECT_LT(r, 1.5 * predicted) << "N = " << n;
    rms.push_back(r);
  }
  EXPECT_GT(rms.front() / rms.back(), 4.0);   // sqrt(64) = 8
  EXPECT_LT(rms.front() / rms.back(), 16.0);
}

INSTANTIATE_TEST_SUITE_P(BothModes, MonteCarloConvergence,
                         ::testing::Values(Mode::kReference, Mode::kFast),
                         [](const ::testing::TestParamInfo<Mode>& param_info) {
                           return param_info.param == Mode::kReference ? "Reference" : "Fast";
                         });

TEST(ExpectedInformationGain, NonNegativeOnRandomDiscreteCases) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // 2-4 models, 1-4 features each from 5 labels, random visibilities and priors.
    const int m = 2 + static_cast<int>(u(rng) * 3);
    std::vector<DiscreteModel> models(m);
    double sum = 0.0;
    for (auto& model : models) {
      model.prior = 0.05 + u(rng);
      sum += model.prior;
      std::set<int> labels;
      const int k = 1 + static_cast<int>(u(rng) * 4);
      while (static_cast<int>(labels.size()) < k) labels.insert(static_cast<int>(u(rng) * 5));
      for (int l : labels) model.features.push_back({l, 0.05 + 0.9 * u(rng)});
    }
    for (auto& model : models) model.prior /= sum;
    std::vector<double> priors;
    for (auto& model : models) priors.push_back(model.prior);
    const double h = ModelBelief::EntropyBits(priors);
    const Exact exact = Enumerate(models);
    EXPECT_GE(h - exact.expected_entropy, -1e-9) << "trial " << trial;
    // The planner's estimate (both modes, N = 200) is non-negative up to 3 standard errors.
    for (Mode mode : {Mode::kReference, Mode::kFast}) {
      DiscretePlanner dp(models, mode);
      const double gain = h - dp.Estimate(200, trial);
      EXPECT_GE(gain, -3.0 * std::sqrt(exact.variance_one_sample / 200) - 1e-9)
          << "trial " << trial << " mode " << static_cast<int>(mode);
    }
  }
}

// A7: with more source models than fast_max_sources, F2's fast path simulates that many
// drawn in proportion to their probabilities. The estimate stays unbiased (its mean over
// seeds is the enumeration's within 4 standard errors of that mean), it does sample (the
// estimates differ from the full sum's), and with the budget at or above the number of
// sources it is the full sum bit for bit.
TEST(ExpectedEntropyFast, SampledSourcesAreUnbiasedAndTheFullSumWithinTheBudget) {
  // 12 models, every pair of one of labels 0-3 and one of 4-6, all with the shared label 7:
  // no single label names a model (as in the many-box sets). Priors from 1 to 27 and label
  // a seen less the more probable its models, so the sources' expected entropies differ
  // and a wrongly weighted draw would be biased.
  std::vector<DiscreteModel> models;
  double total = 0.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 4; b < 7; ++b) {
      const double prior = std::pow(3.0, a);
      total += prior;
      models.push_back({prior, {{a, 0.9 - 0.25 * a}, {b, 0.5}, {7, 0.9}}});
    }
  }
  for (DiscreteModel& m : models) m.prior /= total;
  const Exact exact = Enumerate(models);
  DiscretePlanner dp(models, Mode::kFast);
  EXPECT_EQ(dp.Estimate(50, 3, 12), dp.Estimate(50, 3, 1000)) << "12 sources within a budget of 12";
  constexpr int kSeeds = 64;
  double sum = 0.0, sum_sq = 0.0;
  int differ = 0;
  for (int s = 0; s < kSeeds; ++s) {
    const double sampled = dp.Estimate(50, 500 + s, 3);
    sum += sampled;
    sum_sq += sampled * sampled;
    differ += sampled != dp.Estimate(50, 500 + s, 1000) ? 1 : 0;
  }
  const double mean = sum / kSeeds;
  const double sd = std::sqrt(std::max(0.0, sum_sq / kSeeds - mean * mean));
  EXPECT_GT(sd, 0.0);
  EXPECT_NEAR(mean, exact.expected_entropy, 4.0 * sd / std::sqrt(double(kSeeds)))
      << "sd " << sd;
  EXPECT_GT(differ, kSeeds / 2) << "3 of 12 sources: the estimates should be samples";
}

TEST(ExpectedEntropyFast, RefusesABudgetOfNoSources) {
  NextBestViewPlannerOptions po;
  po.fast_max_sources = 0;
  EXPECT_THAT(test::ErrorOf<std::invalid_argument>([&] { po.Validate(); }),
              ::testing::HasSubstr("fast_max_sources"));
}

}  // namespace
}  // namespace nbv
