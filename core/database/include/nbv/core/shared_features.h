#pragma once

#include "nbv/core/model_database.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/name_value.h"

namespace nbv {

/// How the training phase finds the features several models share (the last step of
/// TrainModelDatabase).
struct SharedFeatureOptions {
  /// Compares every model's descriptors with every other model's (MatchFeatureIdentities).
  ModelMatcherOptions matcher;
  /// Matched features are one feature only when their points in O are at most this far
  /// apart (m), in [1e-6, 1].
  double max_point_distance_m = 0.015;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(matcher));
    a->Visit(NBV_NVP(max_point_distance_m), Bounds{1e-6, 1.0});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds Serialize
  /// lists (the matcher's included).
  void Validate() const;
};

/// Decides, once, which features of `database` are one physical feature across models, and
/// makes the database consistent with it; the identities are stored in the database
/// (ModelDatabase::feature_identities), which everything downstream reads. Steps:
///   1. identities by descriptor matching and the point gate (MatchFeatureIdentities);
///   2. features whose owner set differs from their face's are removed
///      (DropInconsistentlySharedFeatures) and the identities matched again;
///   3. the owners of one identity get one point and descriptor (UnifySharedFeatures) and
///      identical view-table statistics (PoolSharedViewStatistics);
///   4. the identities matched on the unified descriptors are the database's.
/// Returns the number of features removed in step 2. Throws std::invalid_argument for bad
/// options or a database without view tables.
int ShareFeaturesAcrossModels(const SharedFeatureOptions& options, ModelDatabase* database);

}  // namespace nbv
