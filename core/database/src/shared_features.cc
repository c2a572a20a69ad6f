#include "nbv/core/shared_features.h"

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"

namespace nbv {

void SharedFeatureOptions::Validate() const {
  ThrowUnlessInBounds(*this, "SharedFeatureOptions.");
}

namespace {

void MatchIdentities(const SharedFeatureOptions& options, ModelDatabase* db) {
  db->SetFeatureIdentities(
      MatchFeatureIdentities(*db, ModelMatcher(*db, options.matcher), options.max_point_distance_m));
}

}  // namespace

int ShareFeaturesAcrossModels(const SharedFeatureOptions& options, ModelDatabase* database) {
  NBV_DEMAND(database != nullptr, "ShareFeaturesAcrossModels: database is null");
  options.Validate();
  MatchIdentities(options, database);                                  // 1
  const int dropped = database->DropInconsistentlySharedFeatures();   // 2
  MatchIdentities(options, database);
  database->UnifySharedFeatures();                                     // 3
  database->PoolSharedViewStatistics();
  MatchIdentities(options, database);                                  // 4
  return dropped;
}

}  // namespace nbv
