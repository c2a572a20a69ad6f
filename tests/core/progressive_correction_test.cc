// The pieces of progressive correction (progressive_correction.h), each against a direct
// computation: tempered weights by plain exponentials, the step by evaluating the
// effective sample size on both sides of it, the mixture by hand.
#include "nbv/core/progressive_correction.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace nbv {
namespace {

TEST(ProgressiveCorrection, TemperedWeightsAreTheNormalisedTemperedProducts) {
  const std::vector<double> prior{0.5, 0.3, 0.2}, ll{-1.0, -3.0, -2.0};
  const std::vector<double> log_prior{std::log(0.5), std::log(0.3), std::log(0.2)};
  const double phi = 0.5;
  const std::vector<double> w = TemperedWeights(log_prior, ll, phi);
  double sum = 0.0;
  for (int p = 0; p < 3; ++p) sum += prior[p] * std::exp(phi * ll[p]);
  ASSERT_EQ(w.size(), 3u);
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(w[p], prior[p] * std::exp(phi * ll[p]) / sum, 1e-15);
  // Log-likelihoods of -1e4 (a few hundred points) do not underflow to nothing.
  const std::vector<double> far = TemperedWeights(log_prior, {-1e4, -1e4 - 1.0, -2e4}, 1.0);
  EXPECT_NEAR(far[0] + far[1], 1.0, 1e-12);
  EXPECT_NEAR(far[0] / far[1], 0.5 / 0.3 * std::exp(1.0), 1e-9);
}

TEST(ProgressiveCorrection, EffectiveSampleSizeAndMixtureByHand) {
  EXPECT_NEAR(EffectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0, 1e-12);
  EXPECT_NEAR(EffectiveSampleSize({0.5, 0.5, 0.0}), 2.0, 1e-12);
  EXPECT_EQ(EffectiveSampleSize({}), 0.0);
  const std::vector<double> q = MixtureWeights({{1.0, 0.0}, {0.2, 0.8}}, {0.75, 0.25});
  EXPECT_NEAR(q[0], 0.75 + 0.05, 1e-15);
  EXPECT_NEAR(q[1], 0.2, 1e-15);
}

// 2000 particles of a N(0, 1) prior and the likelihood of one observation 0.3 with
// standard deviation 0.01: one step keeps ~40 of the 2000.
struct NarrowLikelihood {
  std::vector<double> log_prior, ll;
  NarrowLikelihood() {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int p = 0; p < 2000; ++p) {
      const double x = n(rng);
      log_prior.push_back(-std::log(2000.0));
      ll.push_back(-0.5 * std::pow((x - 0.3) / 0.01, 2));
    }
  }
  double Ess(double phi) const { return EffectiveSampleSize(TemperedWeights(log_prior, ll, phi)); }
};

TEST(ProgressiveCorrection, StepIsTheLargestThatKeepsTheFraction) {
  const NarrowLikelihood s;
  ASSERT_LT(s.Ess(1.0), 0.1 * 2000) << "the case needs a likelihood one step cannot take";
  const double phi = ProgressiveCorrectionStep({s.log_prior}, {s.ll}, {1.0}, 1.0, 0.1);
  EXPECT_GT(phi, 0.0);
  EXPECT_LT(phi, 1.0);
  EXPECT_GE(s.Ess(phi), 0.1 * 2000);                // keeps the fraction
  EXPECT_LT(s.Ess(phi * (1.0 + 1e-4)), 0.1 * 2000);  // and no larger step would
}

TEST(ProgressiveCorrection, StepIsTheWholeRemainderWhenTheSampleSurvivesIt) {
  const NarrowLikelihood s;
  // A tiny remainder of the exponent barely changes the weights.
  EXPECT_EQ(ProgressiveCorrectionStep({s.log_prior}, {s.ll}, {1.0}, 1e-6, 0.1), 1e-6);
}

TEST(ProgressiveCorrection, StepOfSeveralModelsKeepsTheMixtureSample) {
  // Model 0's likelihood is narrow, model 1's flat: with c = (1/2, 1/2) the flat half of
  // the mixture lets model 0's own sample fall to about a tenth before the mixture's falls
  // to 0.3, so the step is larger than model 0 alone would take.
  const NarrowLikelihood s;
  const std::vector<double> flat(s.ll.size(), 0.0);
  const double alone = ProgressiveCorrectionStep({s.log_prior}, {s.ll}, {1.0}, 1.0, 0.3);
  const double mixed =
      ProgressiveCorrectionStep({s.log_prior, s.log_prior}, {s.ll, flat}, {0.5, 0.5}, 1.0, 0.3);
  EXPECT_GT(mixed, alone);
  const std::vector<double> w0 = TemperedWeights(s.log_prior, s.ll, mixed);
  const std::vector<double> w1 = TemperedWeights(s.log_prior, flat, mixed);
  EXPECT_GE(EffectiveSampleSize(MixtureWeights({w0, w1}, {0.5, 0.5})), 0.3 * 2000 - 1e-9);
}

// The driver on the narrow case with a "resample" that keeps the particles (so each step's
// prior is the previous step's posterior, a known target): the steps it takes are the
// ones ProgressiveCorrectionStep gives, they sum to kappa, it resamples between steps only,
// and the last of max_steps takes what is left.
TEST(ProgressiveCorrection, TheDriverTakesTheStepsUntilTheExponentIsSpent) {
  NarrowLikelihood s;
  std::vector<std::vector<double>> log_prior = {s.log_prior}, ll = {s.ll};
  std::vector<double> phis;
  int resamples = 0;
  const int steps = RunProgressiveCorrection(
      &log_prior, &ll, {1.0}, 1.0, 100, 0.1, [&](double phi) { phis.push_back(phi); },
      [&] {
        ++resamples;
        // The tempered posterior becomes the next prior (no particles move).
        const std::vector<double> w = TemperedWeights(log_prior[0], ll[0], phis.back());
        for (size_t p = 0; p < w.size(); ++p) log_prior[0][p] = std::log(w[p]);
      });
  ASSERT_GE(steps, 2) << "the case needs more than one step";
  EXPECT_EQ(static_cast<int>(phis.size()), steps);
  EXPECT_EQ(resamples, steps - 1);
  double sum = 0.0;
  for (double phi : phis) sum += phi;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(phis.front(), ProgressiveCorrectionStep({s.log_prior}, {s.ll}, {1.0}, 1.0, 0.1));

  // At most 2 steps: the second takes the remainder, however narrow.
  std::vector<std::vector<double>> log_prior2 = {s.log_prior}, ll2 = {s.ll};
  std::vector<double> phis2;
  EXPECT_EQ(RunProgressiveCorrection(&log_prior2, &ll2, {1.0}, 1.0, 2, 0.1,
                                     [&](double phi) { phis2.push_back(phi); }, [] {}),
            2);
  ASSERT_EQ(phis2.size(), 2u);
  EXPECT_NEAR(phis2[0] + phis2[1], 1.0, 1e-12);

  // A likelihood one step can take: no step beyond the one already weighed, nothing set.
  std::vector<std::vector<double>> flat_prior = {s.log_prior};
  std::vector<std::vector<double>> flat_ll = {std::vector<double>(s.ll.size(), -1.0)};
  int calls = 0;
  EXPECT_EQ(RunProgressiveCorrection(&flat_prior, &flat_ll, {1.0}, 1.0, 6, 0.1,
                                     [&](double) { ++calls; }, [&] { ++calls; }),
            1);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace nbv
