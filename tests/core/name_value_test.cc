#include "nbv/core/name_value.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/core/check.h"
#include "nbv/core/training.h"

namespace nbv {
namespace {

// An archive that records the names it is shown, to see what a Serialize lists.
struct NameRecorder {
  std::vector<std::string> names;
  template <typename T>
  void Visit(const NameValue<T>& nv) {
    names.push_back(nv.name());
  }
  template <typename T, typename Constraint>
  void Visit(const NameValue<T>& nv, const Constraint&) {
    Visit(nv);
  }
};

TEST(NameValue, NamesTheFieldAndPointsAtIt) {
  struct {
    double radius_m = 1.0;
  } s;
  const auto nv = NBV_NVP(s.radius_m);
  EXPECT_STREQ(nv.name(), "s.radius_m");
  nv.set_value(2.5);
  EXPECT_DOUBLE_EQ(s.radius_m, 2.5);
}

TEST(NameValue, TrainingOptionsListEveryFieldOnce) {
  TrainingOptions o;
  NameRecorder r;
  o.Serialize(&r);
  EXPECT_EQ(r.names, (std::vector<std::string>{
                         "distances_m", "heights_m", "views", "first_azimuth_rad",
                         "pitch_down_rad", "X_WO", "features", "bounding_box_margin_m",
                         "merge_distance_m", "merge_descriptor_distance",
                         "min_views_per_feature", "share_features_across_models",
                         "shared_features", "view_table_grid", "default_sigma_C"}));
}

// The fingerprint comes from Serialize: a change to any field, nested ones included,
// changes it; equal options give equal fingerprints. Were a field left out of the archive,
// a database trained with other values of it would be taken as current.
TEST(TrainingFingerprint, ChangesWithEveryKindOfField) {
  const TrainingOptions base;
  const std::string fp = TrainingFingerprint(base);
  EXPECT_EQ(fp.size(), 16u);
  EXPECT_EQ(fp, TrainingFingerprint(TrainingOptions{}));
  auto differs = [&](auto change) {
    TrainingOptions o;
    change(o);
    return TrainingFingerprint(o) != fp;
  };
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.distances_m.push_back(1.3); }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.num_azimuths = 12; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.X_WO.translation().z() = 0.1; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.features.min_correlation = 0.7; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.features.subpixel = SubpixelMethod::kKeypoint; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.features.left_right_check = false; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.bounding_box_margin_m = 0.02; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.share_features_across_models = false; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.view_table_grid.max_distance_m = 1.4; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.default_sigma_C.z() = 0.006; }));
  // How training decides the cross-model identities it stores is part of the database.
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.shared_features.max_point_distance_m = 0.02; }));
  EXPECT_TRUE(differs([](TrainingOptions& o) { o.shared_features.matcher.seed = 7; }));
}

TEST(NbvThrowUnless, ThrowsInvalidArgumentWithTheStreamedMessage) {
  const double x = -2.5;
  try {
    NBV_THROW_UNLESS(x > 0, "x must be > 0, got " << x);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "x must be > 0, got -2.5");
  }
  EXPECT_NO_THROW(NBV_THROW_UNLESS(x < 0, "unused"));
}

}  // namespace
}  // namespace nbv
