#include "nbv/core/measurement_model.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

namespace nbv {
namespace {

// A 2-feature model with a one-bin view table: P_d = 0.8 and 0.5.
ModelDatabase TwoFeatureModel() {
  ModelDatabase db;
  const int m = db.AddModel("m", 1.0);
  db.AddFeature(m, Eigen::Vector3d(0, 0, 0.1), cv::Mat::zeros(1, 4, CV_32F));
  db.AddFeature(m, Eigen::Vector3d(0.1, 0, 0.1), cv::Mat::ones(1, 4, CV_32F));
  ViewTableGrid g;
  g.num_azimuth = g.num_elevation = g.num_distance = 1;
  ViewTableBuilder b(g, 2);
  b.AddExpectedObservation(Eigen::Isometry3d::Identity(),
                           {{0, 0.8, Eigen::Vector3d::Constant(0.01)},
                            {1, 0.5, Eigen::Vector3d::Constant(0.01)}});
  db.SetViewTable(m, b.Build());
  return db;
}

// View tables store P_d as float: 1e-6 covers that rounding in the log-likelihoods.
constexpr double kFloatTol = 1e-6;

MeasurementModelOptions Options() {
  MeasurementModelOptions o;
  o.model_point_sigma_m = 0.01;
  o.outlier_probability = 0.1;
  o.clutter_density_per_m3 = 2.0;
  o.min_detect_probability = 0.02;
  // The hand computations below are of the asymmetric outlier model; the symmetric one
  // (the default) has its own test.
  o.symmetric_outliers = false;
  return o;
}

struct Case {
  ModelDatabase db = TwoFeatureModel();
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  Measurement m;
  Case() {
    X_CO.translation() = Eigen::Vector3d(0.05, -0.02, 1.0);
    X_CO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    StereoFeature a;  // feature 0 with a known residual
    a.p_C = X_CO * db.model(0).points_O[0] + Eigen::Vector3d(0.01, 0.0, -0.02);
    a.cov_C = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
    StereoFeature b;  // clutter
    b.p_C = Eigen::Vector3d(0.3, 0.2, 2.0);
    m.features = {a, b};
    m.descriptors = cv::Mat::zeros(2, 4, CV_32F);
  }
};

TEST(MeasurementModel, LogLikelihoodMatchesHandComputation) {
  const Case c;
  const MeasurementModel mm(c.db.model(0), Options());
  const PreparedMeasurement p = mm.Prepare(c.m, {{0, 0, 0.0f}});
  // Sigma = cov_C + 0.01^2 I = diag(2e-4, 5e-4, 1e-3); Mahalanobis^2 = 0.5 + 0 + 0.4.
  const double det = 2e-4 * 5e-4 * 1e-3;
  const double gauss = std::exp(-0.45) / std::sqrt(std::pow(2 * M_PI, 3) * det);
  const double expected = std::log(0.8) + std::log(0.9 * gauss + 0.1 * 2.0)  // matched
                          + std::log(1.0 - 0.5)                              // missed f1
                          + std::log(2.0);                                   // clutter
  EXPECT_NEAR(mm.LogLikelihood(p, c.X_CO), expected, kFloatTol);
  EXPECT_EQ(p.num_unmatched, 1);
  EXPECT_EQ(mm.CountInliers(p, c.X_CO, 1.0), 1);   // 0.9 < 1
  EXPECT_EQ(mm.CountInliers(p, c.X_CO, 0.8), 0);
  EXPECT_NEAR(mm.ClutterOnlyLogLikelihood(p), 2 * std::log(2.0), 1e-12);

  MeasurementModelOptions no_negative = Options();
  no_negative.negative_information = false;
  const MeasurementModel plain(c.db.model(0), no_negative);
  EXPECT_NEAR(plain.LogLikelihood(plain.Prepare(c.m, {{0, 0, 0.0f}}), c.X_CO),
              std::log(0.9 * gauss + 0.2) + std::log(2.0), kFloatTol);
}

TEST(MeasurementModel, SymmetricOutliersMatchHandComputationAndMakeWrongMatchesFree) {
  Case c;
  MeasurementModelOptions o = Options();
  o.symmetric_outliers = true;
  const MeasurementModel mm(c.db.model(0), o);
  const double det = 2e-4 * 5e-4 * 1e-3;
  const double gauss = std::exp(-0.45) / std::sqrt(std::pow(2 * M_PI, 3) * det);
  // matched: log((1 - eps) (P/(1-P)) N + eps c) with P = 0.8; unmatched: log(eps c).
  const double expected = std::log(0.9 * (0.8 / 0.2) * gauss + 0.1 * 2.0) +
                          std::log(0.2) + std::log(0.5)  // misses of f0 and f1
                          + std::log(0.1 * 2.0);         // the clutter point
  EXPECT_NEAR(mm.LogLikelihood(mm.Prepare(c.m, {{0, 0, 0.0f}}), c.X_CO), expected, kFloatTol);
  // A wrong match (5 m off) scores what no match scores: it cannot tell models apart.
  c.m.features[0].p_C += Eigen::Vector3d(5.0, 0, 0);
  const double wrong = mm.LogLikelihood(mm.Prepare(c.m, {{0, 0, 0.0f}}), c.X_CO);
  const double none = mm.LogLikelihood(mm.Prepare(c.m, {}), c.X_CO);
  EXPECT_NEAR(wrong, none, 1e-9);
  EXPECT_NEAR(mm.ClutterOnlyLogLikelihood(mm.Prepare(c.m, {})), 2 * std::log(0.2), 1e-12);
  o.outlier_probability = 0.0;
  EXPECT_THROW(MeasurementModel(c.db.model(0), o), std::invalid_argument);
}

// A frame of 700 matches (more than one fold of LogAddExpSum's product), inliers and
// outliers, both outlier models: the likelihood equals the sum of its terms computed one by
// one, independently, in long double (the density of each mixture written out).
TEST(MeasurementModel, ManyMatchesEqualTheTermByTermSum) {
  ModelDatabase db;
  const int model = db.AddModel("m", 1.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> position(-0.1, 0.1);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 700;
  for (int k = 0; k < n; ++k) {
    db.AddFeature(model, Eigen::Vector3d(position(rng), position(rng), position(rng)),
                  cv::Mat::zeros(1, 4, CV_32F));
  }
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  X_CO.translation() = Eigen::Vector3d(0.02, 0.01, 1.2);
  Measurement m;
  std::vector<FeatureMatch> matches;
  for (int k = 0; k < n; ++k) {
    StereoFeature f;
    const double sd = k % 7 == 0 ? 0.2 : 0.003;  // every 7th an outlier
    f.p_C = X_CO * db.model(0).points_O[k] +
            sd * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    f.cov_C = Eigen::Vector3d(4e-6, 4e-6, 2.5e-5).asDiagonal();
    m.features.push_back(f);
    matches.push_back({k, k, 0.0f});
  }
  m.descriptors = cv::Mat::zeros(n, 4, CV_32F);
  for (const bool symmetric : {false, true}) {
    MeasurementModelOptions o;
    o.symmetric_outliers = symmetric;
    const MeasurementModel mm(db.model(0), o);
    const PreparedMeasurement p = mm.Prepare(m, matches);
    long double expected = 0.0L;
    const long double s2 = o.model_point_sigma_m * o.model_point_sigma_m;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d d = m.features[k].p_C - X_CO * db.model(0).points_O[k];
      long double m2 = 0.0L, det = 1.0L;
      for (int a = 0; a < 3; ++a) {
        const long double var = m.features[k].cov_C(a, a) + s2;
        m2 += d[a] * d[a] / var;
        det *= 2.0L * static_cast<long double>(M_PI) * var;
      }
      const long double gauss = std::exp(-0.5L * m2) / std::sqrt(det);
      // No view table: no detection terms, so both outlier models give the same mixture.
      expected += std::log((1.0L - o.outlier_probability) * gauss +
                           o.outlier_probability * o.clutter_density_per_m3);
    }
    EXPECT_NEAR(mm.LogLikelihood(p, X_CO), static_cast<double>(expected),
                1e-12 * std::abs(static_cast<double>(expected)))
        << "symmetric " << symmetric;
    EXPECT_EQ(mm.LogLikelihoodPair(p, X_CO).with_detection, mm.LogLikelihood(p, X_CO));
  }
}

// The one-pass pair is LogLikelihood of this model and of the same model without the
// detection terms, exactly (the tracker's pose update and evidence must not change by
// computing them together), for both outlier models and at poses in other view bins; the
// second alone (LogLikelihoodWithoutDetection) is the same value.
// The vectorised terms F2 scores with: the mixture of each term written out in long double,
// both outlier models and none, inliers and far outliers.
TEST(MeasurementModel, VectorisedMatchTermsEqualTheMixtureWrittenOut) {
  const ModelDatabase db = TwoFeatureModel();
  const int n = 41;
  Eigen::ArrayXd hit(n), m2(n), log_norm(n);
  for (int k = 0; k < n; ++k) {
    hit[k] = -1.5 + 0.08 * k;
    m2[k] = k == n - 1 ? 1e4 : 0.37 * k * k / 10.0;
    log_norm[k] = 9.0 - 0.05 * k;
  }
  for (const double eps : {0.1, 0.0}) {
    for (const bool symmetric : {true, false}) {
      if (symmetric && eps == 0.0) continue;  // rejected by the options
      MeasurementModelOptions o = Options();
      o.outlier_probability = eps;
      o.symmetric_outliers = symmetric;
      const MeasurementModel mm(db.model(0), o);
      const Eigen::ArrayXd got = mm.LogMatchTerms(hit, m2, log_norm);
      ASSERT_EQ(got.size(), n);
      for (int k = 0; k < n; ++k) {
        const long double gauss = std::exp(static_cast<long double>(log_norm[k]) - 0.5L * m2[k]);
        const long double bonus = std::exp(static_cast<long double>(hit[k]));
        const long double c = 2.0L;  // Options().clutter_density_per_m3
        const long double expected =
            symmetric ? std::log((1.0L - eps) * bonus * gauss + eps * c)
                      : hit[k] + std::log((1.0L - eps) * gauss + eps * c);
        EXPECT_NEAR(got[k], static_cast<double>(expected), 1e-12 * (1.0 + std::abs(got[k])))
            << "eps " << eps << " symmetric " << symmetric << " term " << k;
        EXPECT_NEAR(got[k], mm.LogMatchTerm(hit[k], m2[k], log_norm[k]), 1e-12 * (1.0 + std::abs(got[k])));
      }
    }
  }
}

TEST(MeasurementModel, LikelihoodPairIsBothModelsLikelihoods) {
  const Case c;
  for (const bool symmetric : {false, true}) {
    MeasurementModelOptions o = Options();
    o.symmetric_outliers = symmetric;
    MeasurementModelOptions plain_options = o;
    plain_options.negative_information = false;
    const MeasurementModel mm(c.db.model(0), o), plain(c.db.model(0), plain_options);
    const PreparedMeasurement p = mm.Prepare(c.m, {{0, 0, 0.0f}});
    for (const double yaw : {0.0, 0.7, 2.0, -2.5}) {
      Eigen::Isometry3d X_CO = c.X_CO;
      X_CO.linear() = X_CO.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const MeasurementModel::LikelihoodPair pair = mm.LogLikelihoodPair(p, X_CO);
      EXPECT_EQ(pair.with_detection, mm.LogLikelihood(p, X_CO)) << yaw;
      EXPECT_EQ(pair.without_detection, plain.LogLikelihood(p, X_CO)) << yaw;
      EXPECT_EQ(mm.LogLikelihoodWithoutDetection(p, X_CO), pair.without_detection) << yaw;
      EXPECT_NE(pair.with_detection, pair.without_detection) << "the case has detection terms";
    }
  }
}

// The common-mode marginal against an independent computation: with every match an inlier
// the residuals d = (d_1 .. d_n) are jointly Gaussian, N(0, S) with S = blockdiag(Sigma_j)
// + v (1 1^T (x) I3) when the points share a translation error of variance v, so
// marginal(v) - marginal(0) = log N(d; 0, S) - log N(d; 0, S at v = 0), here from one dense
// 3n x 3n Cholesky factorisation per side.
TEST(MeasurementModel, CommonModeMarginalIsTheJointGaussianOfTheResiduals) {
  ModelDatabase db;
  const int model = db.AddModel("m", 1.0);
  const std::vector<Eigen::Vector3d> points = {
      {0.0, 0.0, 0.1}, {0.1, 0.0, 0.1}, {0.0, 0.12, 0.05}, {-0.08, 0.03, 0.0}, {0.05, -0.1, 0.02}};
  for (const Eigen::Vector3d& p : points) db.AddFeature(model, p, cv::Mat::zeros(1, 4, CV_32F));
  MeasurementModelOptions o;
  o.model_point_sigma_m = 0.0005;
  o.outlier_probability = 1e-12;  // every match an inlier (gamma = 1 to 1e-9)
  const MeasurementModel mm(db.model(0), o);
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  X_CO.translation() = Eigen::Vector3d(0.05, -0.02, 1.0);
  X_CO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  Measurement m;
  std::vector<FeatureMatch> matches;
  const int n = static_cast<int>(points.size());
  const Eigen::Vector3d common(0.0015, -0.001, 0.002);
  for (int j = 0; j < n; ++j) {
    StereoFeature f;
    const double k = 1.0 + 0.3 * j;
    f.cov_C = Eigen::Vector3d(1e-6 * k, 2e-6, 9e-6 / k).asDiagonal();
    f.cov_C(0, 1) = f.cov_C(1, 0) = 0.4e-6;
    f.p_C = X_CO * points[j] + common + Eigen::Vector3d(0.0003 * j, -0.0002, 0.001 * (j % 2));
    m.features.push_back(f);
    matches.push_back({j, j, 0.0f});
  }
  m.descriptors = cv::Mat::zeros(n, 4, CV_32F);
  const PreparedMeasurement prepared = mm.Prepare(m, matches);
  Eigen::VectorXd d(3 * n);
  Eigen::MatrixXd S0 = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int j = 0; j < n; ++j) {
    d.segment<3>(3 * j) = m.features[j].p_C - X_CO * points[j];
    S0.block<3, 3>(3 * j, 3 * j) =
        m.features[j].cov_C + o.model_point_sigma_m * o.model_point_sigma_m * Eigen::Matrix3d::Identity();
  }
  auto log_normal = [&](const Eigen::MatrixXd& S) {
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    const Eigen::MatrixXd L = llt.matrixL();
    return -0.5 * d.dot(llt.solve(d)) - L.diagonal().array().log().sum() -
           0.5 * 3 * n * std::log(2.0 * M_PI);
  };
  const double plain = mm.CommonModeMarginalLogLikelihood(prepared, X_CO, 0.0, false);
  // The marginal sums its terms one by one (LogMatchTerm), the likelihood with one log a
  // sum (LogAddExpSum): equal to rounding.
  EXPECT_NEAR(plain, mm.LogLikelihoodWithoutDetection(prepared, X_CO), 1e-12 * std::abs(plain));
  for (const double sigma : {0.0005, 0.002, 0.01}) {
    const double v = sigma * sigma;
    Eigen::MatrixXd S = S0;
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) S.block<3, 3>(3 * a, 3 * b) += v * Eigen::Matrix3d::Identity();
    }
    const double expected = log_normal(S) - log_normal(S0);
    const double got = mm.CommonModeMarginalLogLikelihood(prepared, X_CO, v, false) - plain;
    EXPECT_NEAR(got, expected, 1e-6 * (1.0 + std::abs(expected))) << "sigma " << sigma;
  }
  // A match far off the pose is an outlier (gamma ~ 0): it adds its outlier term and
  // nothing to the common-mode correction, which stays that of the inliers.
  Measurement m2 = m;
  StereoFeature stray = m.features[0];
  stray.p_C += Eigen::Vector3d(0.05, 0.0, 0.0);
  m2.features.push_back(stray);
  m2.descriptors = cv::Mat::zeros(n + 1, 4, CV_32F);
  std::vector<FeatureMatch> matches2 = matches;
  matches2.push_back({n, 1, 0.0f});
  const PreparedMeasurement prepared2 = mm.Prepare(m2, matches2);
  const double v = 0.002 * 0.002;
  const double correction = mm.CommonModeMarginalLogLikelihood(prepared, X_CO, v, false) - plain;
  const double correction2 = mm.CommonModeMarginalLogLikelihood(prepared2, X_CO, v, false) -
                             mm.LogLikelihoodWithoutDetection(prepared2, X_CO);
  EXPECT_NEAR(correction2, correction, 1e-9 * std::abs(correction));
  EXPECT_GT(correction, 1.0) << "the common error explains most of the residuals here";
}

TEST(MeasurementModel, NegativeInformationPenalisesPredictedButUnseenFeatures) {
  const Case c;
  const MeasurementModel mm(c.db.model(0), Options());
  Measurement empty;
  const PreparedMeasurement p = mm.Prepare(empty, {});
  EXPECT_NEAR(mm.LogLikelihood(p, c.X_CO), std::log(0.2) + std::log(0.5), kFloatTol);
}

TEST(MeasurementModel, WrongMatchesAreBoundedByTheOutlierTerm) {
  Case c;
  c.m.features[0].p_C += Eigen::Vector3d(5.0, 0, 0);  // a wrong match, 5 m off
  const MeasurementModel mm(c.db.model(0), Options());
  const double ll = mm.LogLikelihood(mm.Prepare(c.m, {{0, 0, 0.0f}}), c.X_CO);
  EXPECT_TRUE(std::isfinite(ll));
  EXPECT_NEAR(ll, std::log(0.8) + std::log(0.1 * 2.0) + std::log(0.5) + std::log(2.0), kFloatTol);
  MeasurementModelOptions no_outliers = Options();
  no_outliers.outlier_probability = 0.0;
  const MeasurementModel strict(c.db.model(0), no_outliers);
  const double ll_strict = strict.LogLikelihood(strict.Prepare(c.m, {{0, 0, 0.0f}}), c.X_CO);
  EXPECT_TRUE(std::isfinite(ll_strict));
  EXPECT_LT(ll_strict, -1e4);
}

TEST(MeasurementModel, BadInputThrows) {
  const Case c;
  const MeasurementModel mm(c.db.model(0), Options());
  EXPECT_THROW(mm.Prepare(c.m, {{2, 0, 0.0f}}), std::invalid_argument);
  EXPECT_THROW(mm.Prepare(c.m, {{0, 2, 0.0f}}), std::invalid_argument);
  Measurement bad = c.m;
  bad.features[0].cov_C = -Eigen::Matrix3d::Identity();
  EXPECT_THROW(mm.Prepare(bad, {{0, 0, 0.0f}}), std::invalid_argument);
  MeasurementModelOptions o = Options();
  o.outlier_probability = 1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = Options();
  o.clutter_density_per_m3 = 0.0;
  EXPECT_THROW(MeasurementModel(c.db.model(0), o), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
