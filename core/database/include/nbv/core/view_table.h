#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/name_value.h"

namespace nbv {

/// How a ViewTable catalogues the relative camera<-object pose X_CO (paper Sec. IV-A:
/// "look up tables for each model, catalogued according to object pose relative to the
/// camera"). Bins are by the viewing direction -- azimuth and elevation of the camera
/// centre seen from the object frame O -- and by the distance from O's origin.
/// Deviation from the paper: roll about the viewing axis and the off-centre pointing of the
/// camera are not binned (the camera looks at the ring centre, so the object sits near the
/// image centre); 3 of the 6 degrees of freedom decide visibility here.
struct ViewTableGrid {
  int num_azimuth = 36;             ///< bins over [-pi, pi) of atan2(y_O, x_O) of the camera
  int num_elevation = 9;            ///< bins over [min_elevation_rad, max_elevation_rad]
  double min_elevation_rad = -1.4;  ///< lowest elevation (clamped below)
  double max_elevation_rad = 1.4;   ///< highest elevation (clamped above)
  int num_distance = 3;             ///< bins over [min_distance_m, max_distance_m]
  double min_distance_m = 0.4;      ///< clamped below (m)
  double max_distance_m = 3.0;      ///< clamped above (m)

  template <typename Archive>
  void Serialize(Archive* a) {
    constexpr double kHalfPi = 1.57079632679489661923;
    a->Visit(NBV_NVP(num_azimuth), Bounds{1, 1e7});
    a->Visit(NBV_NVP(num_elevation), Bounds{1, 1e7});
    a->Visit(NBV_NVP(min_elevation_rad), Bounds{-kHalfPi, kHalfPi});
    a->Visit(NBV_NVP(max_elevation_rad), Bounds{-kHalfPi, kHalfPi});
    a->Visit(NBV_NVP(num_distance), Bounds{1, 1e7});
    a->Visit(NBV_NVP(min_distance_m), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(max_distance_m), Bounds{kAboveZero, kFiniteMax});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists, min >= max of elevation or distance, or more than 1e7 bins.
  void Validate() const;
  int num_bins() const { return num_azimuth * num_elevation * num_distance; }
  /// Bin of the camera position p_OC (camera centre in O), nearest (clamped) when outside.
  int BinOf(const Eigen::Vector3d& p_OC) const;
  /// Bin of a relative pose X_CO (object in camera): uses the camera centre in O.
  int BinOfRelativePose(const Eigen::Isometry3d& X_CO) const;
  /// The camera centre in O at the centre of `bin`.
  Eigen::Vector3d BinCenter(int bin) const;
  /// (azimuth, elevation, distance) indices of a bin.
  Eigen::Vector3i BinIndices(int bin) const;
  int BinFromIndices(int azimuth, int elevation, int distance) const {
    return (distance * num_elevation + elevation) * num_azimuth + azimuth;
  }
  /// The distance index of a camera at `distance_m` from O (clamped), as BinOf takes it.
  int DistanceIndex(double distance_m) const {
    const double t = (distance_m - min_distance_m) / (max_distance_m - min_distance_m) * num_distance;
    return std::clamp(static_cast<int>(std::floor(t)), 0, num_distance - 1);
  }

  bool operator==(const ViewTableGrid& other) const;
};

/// One feature's statistics in one bin.
struct ViewEntry {
  int feature = 0;                                   ///< model feature index
  float detect_probability = 0.0f;                   ///< P(feature detected | bin), > 0
  Eigen::Vector3f sigma_C = Eigen::Vector3f::Zero();  ///< per-axis noise of p_C (m)
};

/// A simulated measurement drawn from a view table: which model features are seen and
/// where (in the camera frame). Used by F2 to simulate future data D~.
struct SimulatedFeature {
  int feature = 0;                                  ///< model feature index
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();    ///< noisy point in C (m)
  Eigen::Vector3d sigma_C = Eigen::Vector3d::Zero();  ///< the per-axis noise it was drawn with
};

/// The paper's lookup table for one model M_i: for each bin of the relative pose X_CO,
/// which of the model's features are detected there, with their detection probability and
/// measurement noise. Built by ViewTableBuilder from training observations.
class ViewTable {
 public:
  ViewTable() = default;

  const ViewTableGrid& grid() const { return grid_; }
  int num_features() const { return num_features_; }
  bool empty() const { return bins_.empty(); }

  /// The features detectable in `bin` (P > 0), sorted by feature index.
  const std::vector<ViewEntry>& Entries(int bin) const;
  /// Entries of the bin of the relative pose X_CO (the nearest bin).
  const std::vector<ViewEntry>& Lookup(const Eigen::Isometry3d& X_CO) const;
  /// P(feature detected | bin) (0 when never detected there).
  float DetectProbability(int bin, int feature) const;

  /// Draws a simulated measurement D~ at relative pose X_CO: each entry of X_CO's bin is
  /// detected with its probability, at X_CO * p_O plus Gaussian noise of its sigma_C.
  /// `points_O` are the model's feature points (size num_features()).
  std::vector<SimulatedFeature> Sample(const Eigen::Isometry3d& X_CO,
                                       const std::vector<Eigen::Vector3d>& points_O,
                                       std::mt19937_64& rng) const;

  /// A table from its per-bin entries (bins.size() == grid.num_bins(); each bin's entries
  /// with distinct features in [0, num_features) and P in (0, 1]; sorted here). Throws
  /// std::invalid_argument naming the bin otherwise.
  static ViewTable FromBins(const ViewTableGrid& grid, int num_features,
                            std::vector<std::vector<ViewEntry>> bins);

  /// Binary (de)serialisation used by ModelDatabase; throws std::runtime_error on a short
  /// or inconsistent stream (`what` names the source), naming the bin, feature and value
  /// of an entry whose P is outside (0, 1] or whose noise is outside (0, kMaxSigmaM]. A
  /// table of a feature count other than `num_features` (its model's), or of more bins
  /// than the stream has bytes for, fails before anything is allocated.
  void Write(std::ostream& out) const;
  static ViewTable Read(std::istream& in, const std::string& what, int num_features);
  /// The largest per-axis noise sigma_C (m) Read accepts; it must also be > 0.
  static constexpr float kMaxSigmaM = 10.0f;

  bool operator==(const ViewTable& other) const;

 private:
  friend class ViewTableBuilder;
  ViewTableGrid grid_;
  int num_features_ = 0;
  std::vector<std::vector<ViewEntry>> bins_;
  std::vector<float> dense_probability_;  // bin * num_features + feature
};

/// Accumulates training observations of one model into ViewTable bins. Each observation is
/// a relative pose X_CO plus, for the features that were detected, their 3-D residual
/// (measured p_C minus X_CO * p_O). Detection probability per feature per bin = detections
/// / views in that bin; noise = RMS residual per camera axis (default_sigma_C where a
/// feature was detected without residuals). Bins without any training view take the
/// statistics of the nearest trained bin (by viewing direction, then distance).
class ViewTableBuilder {
 public:
  ViewTableBuilder(const ViewTableGrid& grid, int num_features,
                   const Eigen::Vector3d& default_sigma_C = Eigen::Vector3d::Constant(0.005));

  struct Detection {
    int feature = 0;                                     ///< model feature index
    Eigen::Vector3d residual_C = Eigen::Vector3d::Zero();  ///< measured minus true (m)
    bool has_residual = true;
  };
  /// One real training view: the features detected and their residuals.
  void AddObservation(const Eigen::Isometry3d& X_CO, const std::vector<Detection>& detected);

  /// One analytic (expected) view: each listed feature with its detection probability and
  /// per-axis noise. Accumulates exactly like many real views would on average.
  struct Expected {
    int feature = 0;
    double detect_probability = 0.0;                   ///< in [0, 1]
    Eigen::Vector3d sigma_C = Eigen::Vector3d::Zero();  ///< per-axis noise (m)
  };
  void AddExpectedObservation(const Eigen::Isometry3d& X_CO,
                              const std::vector<Expected>& features);

  int num_views() const { return num_views_; }
  /// Builds the table. Throws std::logic_error when no observation was added.
  ViewTable Build() const;

 private:
  struct Accumulator {
    double detections = 0.0;
    Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
    double residual_weight = 0.0;
  };
  void CheckFeature(int feature) const;
  ViewTableGrid grid_;
  int num_features_;
  Eigen::Vector3d default_sigma_C_;
  int num_views_ = 0;
  std::vector<double> views_per_bin_;
  std::vector<Accumulator> acc_;  // bin * num_features + feature
};

}  // namespace nbv
