#include "nbv/core/name_value.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/multi_model_tracker.h"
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

// BoundsOf finds the range a struct's Serialize lists a field with, also in a nested struct,
// and refuses a field listed without one.
TEST(BoundsOf, FindsTheRangeTheStructListsAFieldWith) {
  MultiModelTrackerOptions o;
  const Bounds particles = BoundsOf(o, o.filter.num_particles);
  EXPECT_EQ(particles.min, 1);
  EXPECT_EQ(particles.max, 1e7);
  const Bounds floor = BoundsOf(o, o.probability_floor);
  EXPECT_EQ(floor.min, 0.0);
  EXPECT_EQ(floor.max, 0.1);
  const Bounds checks = BoundsOf(o.matcher, o.matcher.max_checks);
  EXPECT_EQ(checks.max, BoundsOf(o, o.matcher.max_checks).max);
  EXPECT_THROW(BoundsOf(o, o.adapt_motion_noise), std::logic_error);  // listed, no Bounds
  double elsewhere = 0.0;
  EXPECT_THROW(BoundsOf(o, elsewhere), std::logic_error);  // not a field of o
}

// A Validate built on ThrowUnlessInBounds rejects what its Serialize's Bounds exclude,
// names the struct, the path of the field and the range; integers print as integers, and
// "> 0" (the smallest positive double) reads "(0".
TEST(ThrowUnlessInBounds, NamesTheFieldItsValueAndTheRange) {
  auto message = [](const MultiModelTrackerOptions& o) -> std::string {
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  MultiModelTrackerOptions o;
  EXPECT_EQ(message(o), "no throw");
  o.filter.num_particles = 0;
  EXPECT_EQ(message(o),
            "MultiModelTrackerOptions.filter.num_particles = 0 is out of range [1, 10000000]");
  o = MultiModelTrackerOptions();
  o.filter.resample_ess_fraction = 0.0;
  EXPECT_EQ(message(o),
            "MultiModelTrackerOptions.filter.resample_ess_fraction = 0 is out of range (0, 1]");
  o = MultiModelTrackerOptions();
  o.measurement.clutter_density_per_m3 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(o), "MultiModelTrackerOptions.measurement.clutter_density_per_m3 = inf is "
                        "out of range (0, inf)");
  o = MultiModelTrackerOptions();
  o.filter.motion_sigma_per_sqrt_s[3] = std::nan("");
  EXPECT_NE(message(o).find("filter.motion_sigma_per_sqrt_s[3] = nan is out of range [0, 10]"),
            std::string::npos)
      << message(o);
  // A check across fields stays in the struct's Validate.
  o = MultiModelTrackerOptions();
  o.measurement.outlier_probability = 0.0;
  EXPECT_NE(message(o).find("must be > 0 with symmetric_outliers"), std::string::npos)
      << message(o);
  EXPECT_EQ(RangeText(-1.5, 2.0), "[-1.5, 2]");
}

}  // namespace
}  // namespace nbv
