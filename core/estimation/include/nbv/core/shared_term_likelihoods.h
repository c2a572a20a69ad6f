#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/measurement_model.h"
#include "nbv/core/model_database.h"
#include "nbv/core/pose6.h"

namespace nbv {

/// Eq. (2)'s log-likelihood of one frame at every particle of one common particle set
/// (MultiModelTracker's shared support) under every model, with each matched term that
/// several models share computed once. A measured feature matched to one feature identity
/// in several models (ModelMatcher::UseIdentities) gives those models the same term
/// whenever their features have the same model point and the same hit bonus in every
/// view-table bin (the database's UnifySharedFeatures and PoolSharedViewStatistics make
/// them so) and the models the same view grid and measurement options: the term is then
/// evaluated once per particle and added to the log-likelihood of each model that has it.
/// On box4, where three of four side faces are every model's, that is most of a frame's
/// terms. The result equals MeasurementModel::LogLikelihoodPair model by model up to the
/// order of summation (the terms of each set of sharing models are summed first).
class SharedTermLikelihoods {
 public:
  /// Which features give bitwise-equal terms for the same measured feature:
  /// classes[i][g] of model i's feature g, equal for features that share a term (owners of
  /// one identity with equal point and hit-bonus rows, models with equal grids and
  /// measurement scalars), otherwise unique. Computed once per database.
  static std::vector<std::vector<int>> TermClasses(const std::vector<const MeasurementModel*>& models,
                                                   const FeatureIdentities& identities);

  /// One frame: prepared[i] is the measurement prepared by models[i] (its terms' `measured`
  /// index groups them); `classes` from TermClasses for the same models. Keeps pointers to
  /// `models`; copies what it needs of `prepared`.
  SharedTermLikelihoods(const std::vector<const MeasurementModel*>& models,
                        const std::vector<std::vector<int>>& classes,
                        const std::vector<PreparedMeasurement>& prepared);

  /// For every model i and particle p (X_WO), the camera at X_WC: (*with_detection)[i][p]
  /// = LogLikelihood and (*without_detection)[i][p] = LogLikelihoodWithoutDetection (as
  /// LogLikelihoodPair's two values); either pointer may be null (not computed).
  void Evaluate(const std::vector<Pose6>& particles, const Eigen::Isometry3d& X_WC,
                std::vector<std::vector<double>>* with_detection,
                std::vector<std::vector<double>>* without_detection) const;

  /// Terms evaluated per particle (one per shared term) and the sum of the models' own
  /// term counts they stand for.
  int num_shared_terms() const { return static_cast<int>(terms_.size()); }
  int num_model_terms() const { return num_model_terms_; }

 private:
  struct Term {
    int model;    // the model whose point and hit bonus it uses (all owners agree)
    int feature;  // that model's feature
    int owner_set;
    Eigen::Vector3d p_C;
    Eigen::Matrix3d information;
    double log_normalizer;
  };
  std::vector<const MeasurementModel*> models_;
  std::vector<Term> terms_;
  int num_owner_sets_ = 0;                       // distinct sets of models sharing a term
  std::vector<std::vector<int>> sets_of_model_;  // [model] the sets it belongs to
  std::vector<int> num_unmatched_;               // [model]
  std::vector<char> bin_of_first_;               // [model] its grid is model 0's
  int num_model_terms_ = 0;
};

}  // namespace nbv
