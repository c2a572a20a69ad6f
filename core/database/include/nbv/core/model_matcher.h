#pragma once

#include <limits>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "nbv/core/measurement.h"
#include "nbv/core/model_database.h"
#include "nbv/core/name_value.h"

namespace nbv {

/// A correspondence between a measured feature and a model feature.
struct FeatureMatch {
  int measured = 0;       ///< index into Measurement::features
  int model_feature = 0;  ///< index into ModelEntry::points_O
  float distance = 0.0f;  ///< descriptor distance (L2)
};

struct ModelMatcherOptions {
  enum class Method {
    kBestBinFirst,  ///< Lowe's BBF: cv::FlannBasedMatcher, one kd-tree, bounded checks
    kBruteForce,    ///< cv::BFMatcher, exact L2
  };
  Method method = Method::kBestBinFirst;
  int max_checks = 64;        ///< BBF leaves examined per query, in [1, 1e6]
  double ratio = 0.8;         ///< Lowe ratio test: best < ratio * second best, in (0, 1]
  double max_distance = 1e30;  ///< matches farther than this are rejected, > 0
  unsigned int seed = 42;     ///< seeds FLANN's tree construction (reproducible trees)
  /// A model feature may be matched by at most one measured feature (the closest).
  bool unique_model_features = true;

  /// The config names of `method` (the flat planner keys use them too).
  static EnumNames<Method> MethodNames() {
    return {{{"best_bin_first", Method::kBestBinFirst}, {"brute_force", Method::kBruteForce}}};
  }

  template <typename Archive>
  void Serialize(Archive* a) {
    // Bounds: max_checks in [1, 1e6], ratio in (0, 1], max_distance > 0 (the smallest positive
    // double stands for "> 0").
    a->Visit(NBV_NVP(method), MethodNames());
    a->Visit(NBV_NVP(max_checks), Bounds{1, 1e6});
    a->Visit(NBV_NVP(ratio), Bounds{kAboveZero, 1.0});
    a->Visit(NBV_NVP(max_distance), Bounds{kAboveZero, std::numeric_limits<double>::infinity()});
    a->Visit(NBV_NVP(seed));
    a->Visit(NBV_NVP(unique_model_features));
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds Serialize
  /// lists.
  void Validate() const;
};

/// Matches a Measurement's descriptors to each model's trained descriptors (the paper's
/// Best-Bin-First matching, Sec. IV-A). Deterministic: the kd-trees are built once, with a
/// fixed seed, and searched with a bounded number of checks.
class ModelMatcher {
 public:
  ModelMatcher(const ModelDatabase& database, const ModelMatcherOptions& options);
  ~ModelMatcher();
  ModelMatcher(ModelMatcher&&) noexcept;
  ModelMatcher& operator=(ModelMatcher&&) noexcept;

  /// Matches against every model: result[i] are the matches to model M_i. Throws
  /// std::invalid_argument if the descriptors are not CV_32F with the database's length or
  /// their row count differs from the number of features.
  std::vector<std::vector<FeatureMatch>> Match(const Measurement& measurement) const;
  /// Matches against model `model` only.
  std::vector<FeatureMatch> MatchModel(const Measurement& measurement, int model) const;
  /// Matches raw descriptors (rows) against model `model`.
  std::vector<FeatureMatch> MatchDescriptors(const cv::Mat& descriptors, int model) const;

  /// Identity-consistent matching: from now on Match() compares each measured descriptor
  /// once with one representative descriptor per feature identity (the database's
  /// feature_identities(), as at construction), the ratio test between the two nearest identities, and gives
  /// the winning identity to every model that owns it. A feature on a face that several
  /// models share then counts for all of them or for none, instead of passing the ratio
  /// test against one model's features and failing it against another's — with ~100
  /// matches a frame such per-model differences alone would drive the probabilities.
  void UseIdentities();
  bool uses_identities() const;

  int num_models() const;
  const ModelMatcherOptions& options() const { return options_; }

 private:
  struct Impl;
  ModelMatcherOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Global feature identities across models: identity[i][f] is equal for features of
/// different models that are one physical feature (a face shared between models), found by
/// matching every model's descriptors against every other model's with `matcher` and
/// joining the matches (union-find) whose object-frame points are at most
/// `max_point_distance_m` apart; O(models^2) matchings. The distance gate matters: two
/// features that look alike at different places -- a corner patch of one model's
/// distinguishing face and a shared face's feature next to it -- are different features,
/// and joined they would hand one measured point to each model at a different place, so
/// that a shared view favours one model. Identities are 0, 1, ... in order of first
/// appearance (model 0's features first). Training stores the result in the database
/// (ShareFeaturesAcrossModels); nothing downstream calls this. Throws
/// std::invalid_argument for a distance <= 0.
std::vector<std::vector<int>> MatchFeatureIdentities(const ModelDatabase& database,
                                                     const ModelMatcher& matcher,
                                                     double max_point_distance_m = 0.015);

}  // namespace nbv
