#include "nbv/core/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/log_add_exp_sum.h"

namespace nbv {
namespace {

double LogAddExp(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

}  // namespace

void MeasurementModelOptions::Validate() const {
  ThrowUnlessInBounds(*this, "MeasurementModelOptions.");
  NBV_THROW_UNLESS(!symmetric_outliers || outlier_probability > 0.0,
                   "MeasurementModelOptions.outlier_probability = "
                       << outlier_probability << ": must be > 0 with symmetric_outliers");
}

MeasurementModel::MeasurementModel(const ModelEntry& model, const MeasurementModelOptions& options)
    : model_(&model),
      options_(options),
      num_features_(model.num_features()),
      bin_locator_(model.view_table.grid()) {
  options_.Validate();
  log_clutter_ = std::log(options_.clutter_density_per_m3);
  log_inlier_ = std::log1p(-options_.outlier_probability);
  log_outlier_ = options_.outlier_probability > 0.0
                     ? std::log(options_.outlier_probability) + log_clutter_
                     : -std::numeric_limits<double>::infinity();
  log_unmatched_ = options_.symmetric_outliers ? log_outlier_ : log_clutter_;
  const ViewTable& table = model.view_table;
  const int num_bins = table.empty() ? 1 : table.grid().num_bins();
  log_miss_sum_.assign(num_bins, 0.0);
  hit_bonus_.assign(static_cast<size_t>(num_bins) * num_features_, 0.0f);
  if (!options_.negative_information || table.empty()) return;
  const double pmin = options_.min_detect_probability;
  const float log_pmin = static_cast<float>(std::log(pmin));
  std::fill(hit_bonus_.begin(), hit_bonus_.end(), log_pmin);
  for (int b = 0; b < num_bins; ++b) {
    double miss = 0.0;
    for (const ViewEntry& e : table.Entries(b)) {
      const double p = std::clamp(static_cast<double>(e.detect_probability), pmin, 1.0 - pmin);
      miss += std::log1p(-p);
      hit_bonus_[static_cast<size_t>(b) * num_features_ + e.feature] =
          static_cast<float>(std::log(p) - std::log1p(-p));
    }
    log_miss_sum_[b] = miss;
  }
}

PreparedMeasurement MeasurementModel::Prepare(const Measurement& measurement,
                                              const std::vector<FeatureMatch>& matches) const {
  PreparedMeasurement out;
  out.num_measured = static_cast<int>(measurement.features.size());
  std::vector<char> used(measurement.features.size(), 0);
  const double s2 = options_.model_point_sigma_m * options_.model_point_sigma_m;
  out.matched.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    if (m.measured < 0 || m.measured >= out.num_measured || m.model_feature < 0 ||
        m.model_feature >= num_features_) {
      throw std::invalid_argument("MeasurementModel::Prepare: match (" +
                                  std::to_string(m.measured) + " -> " +
                                  std::to_string(m.model_feature) + ") out of range for " +
                                  std::to_string(out.num_measured) + " measured and " +
                                  std::to_string(num_features_) + " model features of '" +
                                  model_->name + "'");
    }
    if (used[m.measured]) continue;  // one model feature per measured feature
    const StereoFeature& f = measurement.features[m.measured];
    if (!f.p_C.allFinite() || !f.cov_C.allFinite()) {
      throw std::invalid_argument("MeasurementModel::Prepare: measured feature " +
                                  std::to_string(m.measured) + " has a non-finite p_C or cov_C");
    }
    const Eigen::Matrix3d sigma = 0.5 * (f.cov_C + f.cov_C.transpose()) +
                                  s2 * Eigen::Matrix3d::Identity();
    Eigen::LLT<Eigen::Matrix3d> llt(sigma);
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument("MeasurementModel::Prepare: measured feature " +
                                  std::to_string(m.measured) +
                                  " has a covariance that is not positive definite");
    }
    used[m.measured] = 1;
    PreparedMeasurement::Term t;
    t.p_C = f.p_C;
    t.model_feature = m.model_feature;
    t.measured = m.measured;
    t.information = llt.solve(Eigen::Matrix3d::Identity());
    const Eigen::Matrix3d L = llt.matrixL();
    const double log_det = 2.0 * (std::log(L(0, 0)) + std::log(L(1, 1)) + std::log(L(2, 2)));
    t.log_normalizer = -0.5 * (3.0 * std::log(2.0 * M_PI) + log_det);
    out.matched.push_back(t);
  }
  out.num_unmatched = out.num_measured - static_cast<int>(out.matched.size());
  return out;
}

double MeasurementModel::LogMatchDensity(double mahalanobis_sq, double log_normalizer) const {
  return LogAddExp(log_inlier_ + log_normalizer - 0.5 * mahalanobis_sq, log_outlier_);
}

double MeasurementModel::LogMatchTerm(double hit_bonus, double mahalanobis_sq,
                                      double log_normalizer) const {
  if (!options_.symmetric_outliers) {
    return hit_bonus + LogMatchDensity(mahalanobis_sq, log_normalizer);
  }
  return LogAddExp(log_inlier_ + hit_bonus + log_normalizer - 0.5 * mahalanobis_sq,
                   log_outlier_);
}

Eigen::ArrayXd MeasurementModel::LogMatchTerms(const Eigen::ArrayXd& hit_bonus,
                                              const Eigen::ArrayXd& mahalanobis_sq,
                                              const Eigen::ArrayXd& log_normalizer) const {
  NBV_DEMAND(hit_bonus.size() == mahalanobis_sq.size() &&
                 hit_bonus.size() == log_normalizer.size(),
             "MeasurementModel::LogMatchTerms: arrays of different sizes");
  // LogAddExp(a, log_outlier_) = max + log(1 + exp(-|a - log_outlier_|)); with no
  // outliers (log_outlier_ = -inf) the exp is 0 and the term is a.
  Eigen::ArrayXd a = log_inlier_ + log_normalizer - 0.5 * mahalanobis_sq;
  if (options_.symmetric_outliers) a += hit_bonus;
  const Eigen::ArrayXd gap = (a - log_outlier_).abs();
  Eigen::ArrayXd out = a.max(log_outlier_) + (1.0 + (-gap).exp()).log();
  if (!options_.symmetric_outliers) out += hit_bonus;
  return out;
}

void MeasurementModel::AddMatchTerm(LogAddExpSum* sum, double hit_bonus, double mahalanobis_sq,
                                    double log_normalizer) const {
  // LogMatchTerm's two branches, summed without a log per term.
  const double inlier = log_inlier_ + log_normalizer - 0.5 * mahalanobis_sq;
  if (options_.symmetric_outliers) {
    sum->Add(inlier + hit_bonus, log_outlier_);
  } else {
    sum->AddConstant(hit_bonus);
    sum->Add(inlier, log_outlier_);
  }
}

double MeasurementModel::AddMatchTermWithInlierShare(LogAddExpSum* sum, double hit_bonus,
                                                     double mahalanobis_sq,
                                                     double log_normalizer) const {
  const double inlier = log_inlier_ + log_normalizer - 0.5 * mahalanobis_sq;
  if (options_.symmetric_outliers) return sum->AddWithShare(inlier + hit_bonus, log_outlier_);
  sum->AddConstant(hit_bonus);
  return sum->AddWithShare(inlier, log_outlier_);
}

int MeasurementModel::ViewBin(const Eigen::Isometry3d& X_CO) const {
  const ViewTable& table = model_->view_table;
  return table.empty() ? 0 : bin_locator_.BinOfRelativePose(X_CO);
}

template <typename Visit>
void MeasurementModel::ForEachMatchedResidual(const PreparedMeasurement& prepared,
                                              const Eigen::Isometry3d& X_CO, int bin,
                                              Visit&& visit) const {
  const float* bonus = hit_bonus_.data() + static_cast<size_t>(bin) * num_features_;
  const Eigen::Matrix3d R = X_CO.linear();
  const Eigen::Vector3d t = X_CO.translation();
  for (const PreparedMeasurement::Term& term : prepared.matched) {
    const Eigen::Vector3d d = term.p_C - (R * model_->points_O[term.model_feature] + t);
    visit(static_cast<double>(bonus[term.model_feature]), d.dot(term.information * d),
          term.log_normalizer);
  }
}

double MeasurementModel::LogLikelihood(const PreparedMeasurement& prepared,
                                       const Eigen::Isometry3d& X_CO) const {
  const int bin = ViewBin(X_CO);
  LogAddExpSum matched;
  ForEachMatchedResidual(prepared, X_CO, bin, [&](double bonus, double m2, double norm) {
    AddMatchTerm(&matched, bonus, m2, norm);
  });
  return log_miss_sum_[bin] + prepared.num_unmatched * log_unmatched_ + matched.value();
}

MeasurementModel::LikelihoodPair MeasurementModel::LogLikelihoodPair(
    const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_CO) const {
  const int bin = ViewBin(X_CO);
  const double unmatched = prepared.num_unmatched * log_unmatched_;
  LogAddExpSum with_detection, without_detection;
  ForEachMatchedResidual(prepared, X_CO, bin, [&](double bonus, double m2, double norm) {
    AddMatchTerm(&with_detection, bonus, m2, norm);
    AddMatchTerm(&without_detection, 0.0, m2, norm);
  });
  return {log_miss_sum_[bin] + unmatched + with_detection.value(),
          unmatched + without_detection.value()};
}

double MeasurementModel::LogLikelihoodWithoutDetection(const PreparedMeasurement& prepared,
                                                       const Eigen::Isometry3d& X_CO) const {
  // The bin only selects hit bonuses, which are not used here.
  LogAddExpSum matched;
  ForEachMatchedResidual(prepared, X_CO, 0, [&](double /*bonus*/, double m2, double norm) {
    AddMatchTerm(&matched, 0.0, m2, norm);
  });
  return prepared.num_unmatched * log_unmatched_ + matched.value();
}

double MeasurementModel::CommonModeMarginalLogLikelihood(const PreparedMeasurement& prepared,
                                                         const Eigen::Isometry3d& X_CO,
                                                         double common_variance_m2,
                                                         bool with_detection) const {
  const int bin = with_detection ? ViewBin(X_CO) : 0;
  const double base =
      (with_detection ? log_miss_sum_[bin] : 0.0) + prepared.num_unmatched * log_unmatched_;
  const float* bonus = hit_bonus_.data() + static_cast<size_t>(bin) * num_features_;
  const Eigen::Matrix3d R = X_CO.linear();
  const Eigen::Vector3d t = X_CO.translation();
  // f(c) = the terms with every residual taken less the common shift c; its gradient b and
  // (Gauss-Newton) Hessian J at c, the responsibilities gamma_j those of the shifted
  // residuals.
  // The terms are summed as the likelihoods sum them (AddMatchTerm's one exp a term, which
  // also gives gamma; term by term with LogMatchTerm and gamma = exp(inlier branch - term)
  // the same to rounding, at three times the cost).
  auto terms_at = [&](const Eigen::Vector3d& c, Eigen::Vector3d* b, Eigen::Matrix3d* J) {
    LogAddExpSum sum;
    b->setZero();
    J->setZero();
    for (const PreparedMeasurement::Term& term : prepared.matched) {
      const Eigen::Vector3d d = term.p_C - (R * model_->points_O[term.model_feature] + t) - c;
      const Eigen::Vector3d Wd = term.information * d;
      const double hit = with_detection ? static_cast<double>(bonus[term.model_feature]) : 0.0;
      // gamma: the inlier branch's share of the term.
      const double gamma = AddMatchTermWithInlierShare(&sum, hit, d.dot(Wd), term.log_normalizer);
      *b += gamma * Wd;
      *J += gamma * term.information;
    }
    return sum.value();
  };
  Eigen::Vector3d b;
  Eigen::Matrix3d J;
  double f = terms_at(Eigen::Vector3d::Zero(), &b, &J);
  if (!(common_variance_m2 > 0.0)) return base + f;
  const double v = common_variance_m2;
  // Laplace's approximation of log of the integral of exp(f(c)) N(c; 0, v 1) dc about a
  // centre c0: with g = b - c0 / v and A = J + 1 / v (b, J at c0),
  //   f(c0) - |c0|^2 / (2 v) + 1/2 g^T A^-1 g - 1/2 log det(1 + v J),
  // exact for any c0 when every term is Gaussian. About c0 = 0 (as before 2026-12-21) the
  // responsibilities are those of the unshifted residuals: a common shift of a few point
  // sigmas makes every precise point an outlier there, and the likelihood then follows the
  // points as if the shift were the pose's (the synthetic world's moving object: z's
  // posterior variance half the Gaussian answer). So the centre is the shift's mode,
  // reached from 0 by up to three Newton steps on f's quadratic model times the prior,
  // each re-weighing the residuals less the current shift (EM on the responsibilities).
  // A step the quadratic model values at under kStepGain nats is not taken: the formula
  // already adds that gain (1/2 g^T A^-1 g) about c0, and is exact there for Gaussian
  // terms, so what the step would change is the non-Gaussian remainder of a smaller
  // gain. (Always taking three steps cost a pass over the residuals each, 2026-12-21.)
  constexpr double kStepGain = 1e-4;
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  for (int step = 0; step < 3; ++step) {
    // The mode of f's quadratic model at c0 times the prior: A (c - c0) = g.
    const Eigen::Matrix3d A = J + Eigen::Matrix3d::Identity() / v;
    const Eigen::Vector3d g = b - c0 / v;
    const Eigen::Vector3d delta = A.ldlt().solve(g);
    if (0.5 * g.dot(delta) < kStepGain) break;
    c0 += delta;
    f = terms_at(c0, &b, &J);
  }
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + v * J;  // v (J + 1 / v)
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  const Eigen::Vector3d g = b - c0 / v;
  return base + f - 0.5 * c0.squaredNorm() / v + 0.5 * v * g.dot(ldlt.solve(g)) -
         0.5 * ldlt.vectorD().array().log().sum();
}

int MeasurementModel::CountInliers(const PreparedMeasurement& prepared,
                                   const Eigen::Isometry3d& X_CO, double chi2_threshold,
                                   double common_variance_m2) const {
  int n = 0;
  for (const PreparedMeasurement::Term& term : prepared.matched) {
    const Eigen::Vector3d d = term.p_C - X_CO * model_->points_O[term.model_feature];
    if (common_variance_m2 > 0.0) {
      // (Sigma + v 1)^-1 = I (1 + v I)^-1 with I = Sigma^-1 (I and 1 + v I commute, both
      // symmetric), no inverse of Sigma needed.
      const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + common_variance_m2 * term.information;
      if (d.dot(term.information * A.ldlt().solve(d)) < chi2_threshold) ++n;
    } else if (d.dot(term.information * d) < chi2_threshold) {
      ++n;
    }
  }
  return n;
}

double MeasurementModel::ClutterOnlyLogLikelihood(const PreparedMeasurement& prepared) const {
  return prepared.num_measured * log_unmatched_;
}

}  // namespace nbv
