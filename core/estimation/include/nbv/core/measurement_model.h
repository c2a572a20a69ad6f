#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/measurement.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/name_value.h"
#include "nbv/core/view_bin_locator.h"

namespace nbv {

class LogAddExpSum;

/// Parameters of p(D | X, M_i) (Eq. 2 with Gaussian xi, paper Sec. IV-A).
struct MeasurementModelOptions {
  /// Isotropic standard deviation added to every measured point's covariance cov_C: the
  /// uncertainty of the trained model point itself (m), >= 0.
  double model_point_sigma_m = 0.004;
  /// epsilon: probability that a descriptor match is wrong (the point is clutter), in [0, 1).
  double outlier_probability = 0.05;
  /// c: density of clutter points in the camera frame (1/m^3), > 0. Unmatched measured
  /// features and wrong matches are scored with it. Measured points lie on the object
  /// (the descriptors matched are the object's), so a wrong match lands within about the
  /// object's volume, not anywhere in a cubic metre: 30 / m^3 is one over the volume of
  /// the paper's 0.3 x 0.3 x 0.4 m box. With c = 1 a wrong match that happens to fall near
  /// a model point was worth log(1/ c) = 3.4 nats more against the true model.
  double clutter_density_per_m3 = 30.0;
  /// Detection probabilities from the view table are clamped into [p, 1 - p], p in (0, 0.5).
  double min_detect_probability = 0.02;
  /// Negative information: model features the view table predicts visible that were not
  /// matched count with log(1 - P_detect); matched ones with log(P_detect).
  bool negative_information = true;
  /// How a match that the pose does not explain is scored. true (default): a measured
  /// point is clutter with probability eps whether or not it found a match, and a matched
  /// model feature counts as detected only in the inlier branch:
  ///   matched:   log((1 - eps) (P_d / (1 - P_d)) N(r) + eps c),   unmatched: log(eps c),
  /// so a wrong match costs nothing relative to no match. false: matched
  /// log(P_d / (1 - P_d)) + log((1 - eps) N(r) + eps c), unmatched log(c) — there one
  /// stray descriptor match to a feature the model does not expect in view costs
  /// log(eps P_min) ~ 7 nats and, on real SIFT data, decides between models that share
  /// every face seen. Needs eps > 0.
  bool symmetric_outliers = true;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(model_point_sigma_m), Bounds{0.0, 1.0});
    a->Visit(NBV_NVP(outlier_probability), Bounds{0.0, 0.99});
    a->Visit(NBV_NVP(clutter_density_per_m3), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(min_detect_probability), Bounds{kAboveZero, 0.499});
    a->Visit(NBV_NVP(negative_information));
    a->Visit(NBV_NVP(symmetric_outliers));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists, or outlier_probability = 0 with symmetric_outliers.
  void Validate() const;
};

/// A measurement prepared for one model: the matched features with their information
/// matrices, everything that does not depend on the pose X, computed once per update.
struct PreparedMeasurement {
  struct Term {
    Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  ///< measured point (m)
    int model_feature = 0;
    int measured = -1;  ///< index of the measured feature (Measurement::features)
    Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  ///< (cov_C + s^2 I)^-1
    double log_normalizer = 0.0;  ///< -0.5 log det(2 pi (cov_C + s^2 I))
  };
  std::vector<Term> matched;
  int num_measured = 0;   ///< all measured features (matched + unmatched)
  int num_unmatched = 0;  ///< measured features without a match: scored as clutter
};

/// p(D | X_CO, M_i) for a measurement made of 3-D points with descriptor matches (Eq. 2):
///   log p = sum_matched [ log P_d(f|bin) + log((1 - eps) N(p_C; X_CO p_O,f, Sigma) + eps c) ]
///         + sum_{f in bin, unmatched} log(1 - P_d(f|bin))          (negative information)
///         + num_unmatched * log c                                    (clutter)
/// where bin is the view-table bin of X_CO. Keeps a pointer to `model`: the database must
/// outlive it.
class MeasurementModel {
 public:
  MeasurementModel(const ModelEntry& model, const MeasurementModelOptions& options);

  /// Prepares a real measurement with its matches to this model. Throws
  /// std::invalid_argument for a match index out of range.
  PreparedMeasurement Prepare(const Measurement& measurement,
                              const std::vector<FeatureMatch>& matches) const;

  /// log p(D | X_CO, M_i). Finite for any finite X_CO.
  double LogLikelihood(const PreparedMeasurement& prepared,
                       const Eigen::Isometry3d& X_CO) const;
  /// LogLikelihood, and in the same pass over the matched terms (their residuals are the
  /// cost) what it is without the view table's detection terms (the value a model with
  /// negative_information = false gives): MultiModelTrackerOptions::pose_negative_information
  /// weighs the particles with the second and the evidence with the first.
  struct LikelihoodPair {
    double with_detection = 0.0;
    double without_detection = 0.0;
  };
  LikelihoodPair LogLikelihoodPair(const PreparedMeasurement& prepared,
                                   const Eigen::Isometry3d& X_CO) const;
  /// LikelihoodPair's without_detection alone (the same value, bit for bit).
  double LogLikelihoodWithoutDetection(const PreparedMeasurement& prepared,
                                       const Eigen::Isometry3d& X_CO) const;
  /// log p(D | X_CO, M_i) with the frame's points sharing a common translation error
  /// c ~ N(0, common_variance_m2 1) marginalised out (EvidenceWeightOptions; the pose
  /// update's likelihood, Eq. 12), by Laplace's method about the shift's mode c0: with the
  /// terms f taken at the residuals less c0, each match's inlier responsibility gamma_j (its
  /// inlier branch's share of its term), b = sum_j gamma_j W_j (r_j - c0) and
  /// J = sum_j gamma_j W_j (W_j the information, r_j the residual), g = b - c0 / v,
  ///   log p = f(c0) - |c0|^2 / (2 v) + 1/2 g^T (J + 1 / v)^-1 g - 1/2 log det(1 + v J),
  /// exact for inliers whatever c0 (residuals linear in c); c0 is reached from 0 by up to
  /// three Newton steps that re-weigh the shifted residuals, so a shift of many point sigmas
  /// does not make the precise points outliers. v = 0: the likelihood itself.
  /// with_detection: also the view table's detection terms (as LogLikelihood), else
  /// without them (as LogLikelihoodWithoutDetection).
  double CommonModeMarginalLogLikelihood(const PreparedMeasurement& prepared,
                                         const Eigen::Isometry3d& X_CO,
                                         double common_variance_m2, bool with_detection) const;
  /// Number of matched features whose Mahalanobis residual at X_CO is below
  /// sqrt(chi2_threshold).
  /// With common_variance_m2 > 0 each residual is tested against its covariance plus
  /// common_variance_m2 times identity (the frame's common translation error,
  /// EvidenceWeightOptions): a pose off by that error alone still explains its points.
  int CountInliers(const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_CO,
                   double chi2_threshold, double common_variance_m2 = 0.0) const;
  /// The log-likelihood when every measured feature is clutter (no pose information).
  double ClutterOnlyLogLikelihood(const PreparedMeasurement& prepared) const;

  /// Per-bin terms: sum over the bin's features of log(1 - P_d) and, per feature,
  /// log P_d - log(1 - P_d) (clamped; both zero without negative information).
  double LogMissSum(int bin) const { return log_miss_sum_[bin]; }
  double HitBonus(int bin, int feature) const {
    return hit_bonus_[static_cast<size_t>(bin) * num_features_ + feature];
  }
  /// log((1 - eps) N(r; 0, Sigma) + eps c) given the Mahalanobis square and log-normalizer.
  double LogMatchDensity(double mahalanobis_sq, double log_normalizer) const;
  /// The whole term of one match to a feature with hit bonus `hit_bonus` (see
  /// symmetric_outliers), and the term of one unmatched measured feature.
  double LogMatchTerm(double hit_bonus, double mahalanobis_sq, double log_normalizer) const;
  /// LogMatchTerm of many terms at once, with Eigen's vectorised exp and log (log(1 + x)
  /// for log1p: at most 2.2e-16 off in absolute terms); LogMatchTerm is the reference.
  /// F2's fast path scores its simulated matches with it.
  Eigen::ArrayXd LogMatchTerms(const Eigen::ArrayXd& hit_bonus,
                               const Eigen::ArrayXd& mahalanobis_sq,
                               const Eigen::ArrayXd& log_normalizer) const;
  double log_unmatched() const { return log_unmatched_; }

  const ModelEntry& model() const { return *model_; }
  /// The view table's grid with ViewTableGrid::BinOf's bins, found without atan2.
  const ViewBinLocator& view_bins() const { return bin_locator_; }
  const MeasurementModelOptions& options() const { return options_; }
  double log_clutter() const { return log_clutter_; }

  /// Adds LogMatchTerm(hit_bonus, mahalanobis_sq, log_normalizer) to `sum`: the likelihoods
  /// sum their terms this way (one exp a term, LogAddExpSum), LogMatchTerm is the reference.
  void AddMatchTerm(LogAddExpSum* sum, double hit_bonus, double mahalanobis_sq,
                    double log_normalizer) const;
  /// AddMatchTerm that also returns the inlier branch's share of the term (its
  /// responsibility, in [0, 1]; a division more a term, so not for the likelihoods).
  double AddMatchTermWithInlierShare(LogAddExpSum* sum, double hit_bonus, double mahalanobis_sq,
                                     double log_normalizer) const;
  /// The view bin of X_CO (0 without a view table).
  int ViewBin(const Eigen::Isometry3d& X_CO) const;

 private:
  // Calls visit(hit bonus of `bin`, squared Mahalanobis residual, log normaliser) for every
  // matched term at X_CO, in order.
  template <typename Visit>
  void ForEachMatchedResidual(const PreparedMeasurement& prepared, const Eigen::Isometry3d& X_CO,
                              int bin, Visit&& visit) const;

  const ModelEntry* model_;
  MeasurementModelOptions options_;
  int num_features_;
  ViewBinLocator bin_locator_;  // the view table's grid, binned without atan2
  double log_clutter_;
  double log_inlier_;   // log(1 - eps)
  double log_outlier_;  // log(eps * c), -inf when eps = 0
  double log_unmatched_;  // log(eps * c) (symmetric outliers) or log(c)
  std::vector<double> log_miss_sum_;
  std::vector<float> hit_bonus_;
};

}  // namespace nbv
