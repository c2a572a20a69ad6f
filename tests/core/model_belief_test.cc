#include "nbv/core/model_belief.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace nbv {
namespace {

using ::testing::HasSubstr;

TEST(ModelBelief, StartsAtThePriors) {  // Eq. (15)
  const ModelBelief b({0.5, 0.3, 0.2}, 0.0);
  EXPECT_NEAR(b.probability(0), 0.5, 1e-15);
  EXPECT_NEAR(b.probability(1), 0.3, 1e-15);
  EXPECT_NEAR(b.probability(2), 0.2, 1e-15);
}

TEST(ModelBelief, BayesUpdateMatchesHandComputation) {  // Eq. (7)
  ModelBelief b({0.5, 0.3, 0.2}, 0.0);
  b.Update({std::log(0.1), std::log(0.5), std::log(0.2)});
  // Numerators 0.05, 0.15, 0.04; denominator 0.24.
  EXPECT_NEAR(b.probability(0), 0.05 / 0.24, 1e-12);
  EXPECT_NEAR(b.probability(1), 0.15 / 0.24, 1e-12);
  EXPECT_NEAR(b.probability(2), 0.04 / 0.24, 1e-12);
  const double p0 = 0.05 / 0.24, p1 = 0.15 / 0.24, p2 = 0.04 / 0.24;
  const double h = -(p0 * std::log2(p0) + p1 * std::log2(p1) + p2 * std::log2(p2));
  EXPECT_NEAR(b.EntropyBits(), h, 1e-12);
  EXPECT_EQ(b.MostLikely(), 1);
}

TEST(ModelBelief, EntropyInBitsOfKnownDistributions) {  // Eq. (4)
  EXPECT_NEAR(ModelBelief::EntropyBits({0.25, 0.25, 0.25, 0.25}), 2.0, 1e-15);
  EXPECT_NEAR(ModelBelief::EntropyBits({0.5, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(ModelBelief::EntropyBits({1.0, 0.0}), 0.0, 0.0);
  EXPECT_NEAR(ModelBelief::EntropyBitsFromLog({std::log(3.0), std::log(1.0)}),
              -(0.75 * std::log2(0.75) + 0.25 * std::log2(0.25)), 1e-12);
  EXPECT_NEAR(ModelBelief::EntropyBitsFromLog({-1e6, -1e6, -1e6, -1e6}), 2.0, 1e-12);
}

TEST(ModelBelief, ExtremeLikelihoodsStayFinite) {
  ModelBelief b({0.25, 0.25, 0.25, 0.25}, 1e-9);
  // Likelihoods of exp(-800) (far below 1e-300) and 0 (-inf).
  b.Update({-800.0, -805.0, -std::numeric_limits<double>::infinity(), -1e6});
  for (double p : b.Probabilities()) EXPECT_TRUE(std::isfinite(p));
  EXPECT_NEAR(b.probability(0), 1.0 / (1.0 + std::exp(-5.0)), 1e-8);
  EXPECT_NEAR(b.probability(2), 1e-9, 1e-12) << "ruled-out model is held at the floor";
  EXPECT_TRUE(std::isfinite(b.EntropyBits()));
}

TEST(ModelBelief, AllImpossibleLeavesBeliefUnchanged) {
  ModelBelief b({0.7, 0.3}, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  b.Update({-inf, -inf});
  EXPECT_NEAR(b.probability(0), 0.7, 1e-15);
}

TEST(ModelBelief, FloorLetsAWronglyRuledOutModelRecover) {
  ModelBelief with_floor({0.5, 0.5}, 1e-6);
  ModelBelief without_floor({0.5, 0.5}, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (ModelBelief* b : {&with_floor, &without_floor}) {
    b->Update({0.0, -inf});  // a bad frame says model 1 is impossible
    for (int k = 0; k < 5; ++k) b->Update({0.0, 10.0});  // then strong evidence for it
  }
  EXPECT_GT(with_floor.probability(1), 0.99);
  EXPECT_EQ(without_floor.probability(1), 0.0) << "without a floor the zero is stuck";
}

TEST(ModelBelief, BadInputThrowsNamingTheValue) {
  EXPECT_THAT([] { ModelBelief b({}); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no models")));
  EXPECT_THAT([] { ModelBelief b({0.5, -0.1, 0.6}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("-0.1")));
  EXPECT_THAT([] { ModelBelief b({0.5, 0.4}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("sum to 0.9")));
  EXPECT_NO_THROW(ModelBelief({0.5, 0.5 + 5e-7}));
  EXPECT_THAT([] { ModelBelief b({0.5, 0.5}, 0.5); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("floor")));
  ModelBelief b({0.5, 0.5});
  EXPECT_THAT([&] { b.Update({0.0, std::nan("")}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("model 1")));
  EXPECT_THROW(b.Update({0.0}), std::invalid_argument);
  EXPECT_THROW(b.Update({0.0, std::numeric_limits<double>::infinity()}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
