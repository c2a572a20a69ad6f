#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "nbv/core/look_at.h"
#include "nbv/core/measurement.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_set.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/view_table.h"

namespace nbv {

/// One textured point of a synthetic model. Features with the same identity (on faces
/// shared between models) have the same point and the same descriptor in every model.
struct SyntheticFeature {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();       ///< point in O (m)
  Eigen::Vector3d normal_O = Eigen::Vector3d::UnitZ();  ///< outward normal of its face
  int identity = 0;  ///< global feature identity: decides the descriptor
  int face = 0;      ///< global face identity
};

struct SyntheticModel {
  std::string name;
  double prior = 0.0;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::vector<SyntheticFeature> features;
  std::optional<Eigen::Vector3d> distinguishing_normal_O;
};

struct SyntheticWorldOptions {
  StereoCalibration camera = DefaultCamera();  ///< 320x240, fx 256, baseline 0.12 m
  int descriptor_size = 128;                   ///< > 0
  /// Standard deviation of the per-observation descriptor noise, relative to the
  /// descriptor's per-component spread (1), >= 0. 0.1 keeps matches unambiguous.
  double descriptor_noise = 0.1;
  double pixel_sigma_px = 0.3;      ///< left-image (u, v) noise (px), >= 0
  double disparity_sigma_px = 0.2;  ///< disparity noise (px), >= 0
  double detect_probability = 0.9;  ///< P(detected | visible), in [0, 1]
  /// A feature is visible when its face normal is within this angle of the direction to
  /// the camera (self-occlusion), it is in front of the camera and projects into the
  /// image with `image_margin_px` to spare.
  double max_view_angle_rad = 1.22;  ///< 70 deg, in (0, pi/2]
  double image_margin_px = 2.0;
  double min_depth_m = 0.1;
  int num_outliers = 3;               ///< clutter points per measurement (random
                                      ///< descriptors, in the frustum), >= 0
  std::uint64_t seed = 7;             ///< layout and descriptors of every identity

  static StereoCalibration DefaultCamera();
  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// Which model feature produced each measured feature (-1 for outliers), for tests.
struct SyntheticObservationTruth {
  std::vector<int> model_feature;
};

/// A world of textured boxes seen by a stereo camera, without images: measurements are
/// generated geometrically (self-occlusion by face normal, frustum, detection dropout,
/// stereo noise through (u, v, disparity), outliers) as real nbv::Measurement objects
/// with descriptors, so ModelMatcher works on them exactly as on SIFT.
class SyntheticWorld {
 public:
  SyntheticWorld(std::vector<SyntheticModel> models, const SyntheticWorldOptions& options);

  /// The paper's set (Sec. IV-A): 4 boxes whose lateral faces +x, +y, -x are identical
  /// in every model; the -y face is distinct per model; top and bottom are plain.
  /// Box extents `size_m`, object frame at the centre of the bottom face.
  static SyntheticWorld PaperBoxes(const SyntheticWorldOptions& options,
                                   int features_per_face = 30,
                                   const Eigen::Vector3d& size_m = Eigen::Vector3d(0.3, 0.3, 0.3));
  /// The same construction for `num_models` models (>= 1): three shared lateral faces and
  /// one distinct face each, equal priors.
  static SyntheticWorld SharedFaceBoxes(int num_models, const SyntheticWorldOptions& options,
                                        int features_per_face = 30,
                                        const Eigen::Vector3d& size_m = Eigen::Vector3d(0.3, 0.3, 0.3));

  int num_models() const { return static_cast<int>(models_.size()); }
  const SyntheticModel& model(int i) const;
  const SyntheticWorldOptions& options() const { return options_; }

  /// The descriptor (1 x descriptor_size, CV_32F) of a feature identity, noise free.
  cv::Mat Descriptor(int identity) const;

  /// P(feature f of model m is detected | X_CO) and whether it is geometrically visible.
  bool IsVisible(int model, int feature, const Eigen::Isometry3d& X_CO) const;
  double DetectProbability(int model, int feature, const Eigen::Isometry3d& X_CO) const;
  /// Per-axis standard deviation of the triangulated point p_C (m) from the stereo noise.
  Eigen::Vector3d PointSigma(const Eigen::Vector3d& p_C) const;

  /// A noisy, partially occluded measurement of model `model` at X_WO seen from X_WC.
  Measurement Observe(int model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WC,
                      double stamp_s, std::mt19937_64& rng,
                      SyntheticObservationTruth* truth = nullptr) const;

  /// A ModelDatabase trained through ModelDatabase::AddFeature and ViewTableBuilder:
  /// for each bin, `subsamples_per_axis`^2 camera directions spread over the bin (each
  /// looking at the box centre) add an analytic observation (the generator's detection
  /// probability and stereo noise). Every model's features are stored in the same order,
  /// labelled with their identity.
  ModelDatabase BuildDatabase(const ViewTableGrid& grid, int subsamples_per_axis = 2) const;
  /// A ModelSet describing the same models (no meshes), for fingerprints.
  ModelSet ToModelSet() const;

 private:
  std::vector<SyntheticModel> models_;
  SyntheticWorldOptions options_;
};

}  // namespace nbv
