#include "nbv/core/shared_features.h"

#include <sstream>
#include <stdexcept>

#include "nbv/core/check.h"

namespace nbv {

void SharedFeatureOptions::Validate() const {
  matcher.Validate();
  if (!(max_point_distance_m > 0.0)) {
    std::ostringstream os;
    os << "SharedFeatureOptions.max_point_distance_m = " << max_point_distance_m
       << ": must be > 0";
    throw std::invalid_argument(os.str());
  }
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
