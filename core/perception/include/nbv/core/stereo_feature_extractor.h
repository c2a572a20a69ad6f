#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "nbv/core/measurement.h"
#include "nbv/core/name_value.h"
#include "nbv/core/stage_times.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_frame.h"

namespace nbv {

/// How the disparity of a stereo match is refined below one pixel.
enum class SubpixelMethod {
  /// d = u_left - u_right of the two SIFT keypoints (each already interpolated in the
  /// difference-of-Gaussians scale space). The reference: nothing but SIFT.
  kKeypoint,
  /// Normalised cross-correlation of a small patch around the left keypoint against the
  /// right image along the same row, at whole-pixel shifts around the keypoint disparity,
  /// with a parabola through the peak and its two neighbours. More precise on textured
  /// surfaces; falls back to kKeypoint when the correlation peak is weak or on the border.
  kCorrelation,
};

/// How the right image is searched for the partner of a left SIFT keypoint.
enum class StereoDetector {
  /// SIFT on both images (cv::SIFT::detectAndCompute), right keypoints along the
  /// epipolar line compared by descriptor (ratio test, size check, left-right check),
  /// then the sub-pixel refinement `subpixel` says. The pipeline of the paper.
  kReference,
  /// SIFT on the left image only; the partner is the peak of the normalised
  /// cross-correlation of a (2 search_half_window_px + 1)^2 patch along the same row of
  /// the right image over the whole disparity range, kept when the peak reaches
  /// search_min_correlation, is not on the range's edge, is unique (no other peak, more
  /// than 2 px away, above search_uniqueness times it), each half of the window matches
  /// (search_min_half_correlation) and the search back from the right image lands within
  /// 1 px of the keypoint; sub-pixel by a parabola through the peak (`subpixel` is not
  /// used). About half the time of kReference at 320x240: SIFT's descriptors and its
  /// upsampled first octave are paid once instead of twice.
  kFast,
};

/// Options of the sparse stereo pipeline (paper Sec. IV-A: "SIFT features augmented with
/// 3D sparse stereo data"). Defaults suit rectified 320x240 pairs (BumbleBee2, fx ~ 256 px,
/// baseline 0.12 m: disparity 31 px at 1 m).
struct StereoFeatureOptions {
  // --- SIFT (cv::SIFT::create) ---
  int sift_max_features = 0;              ///< keep the N strongest per image; 0 = all
  int sift_octave_layers = 3;             ///< layers per octave, >= 1
  double sift_contrast_threshold = 0.04;  ///< > 0
  double sift_edge_threshold = 10.0;      ///< > 0
  double sift_sigma = 1.6;                ///< > 0
  StereoDetector detector = StereoDetector::kReference;  ///< see StereoDetector

  // --- epipolar matching ---
  double row_tolerance_px = 1.0;     ///< |v_left - v_right| allowed (px), >= 0
  double min_disparity_px = 1.0;     ///< d = u_left - u_right >= this (px), > 0 (finite depth)
  double max_disparity_px = 80.0;    ///< d <= this (px), > min_disparity_px
  double ratio = 0.8;                ///< Lowe's ratio: best < ratio * second best, in (0, 1]
  double max_descriptor_distance = 250.0;  ///< L2 on OpenCV's SIFT scale (norm ~512), > 0
  double max_scale_ratio = 1.5;      ///< keypoint sizes agree within this factor, >= 1
  bool left_right_check = true;      ///< the right keypoint's best left match must be it

  // --- sub-pixel disparity ---
  SubpixelMethod subpixel = SubpixelMethod::kCorrelation;
  int correlation_half_window_px = 4;  ///< patch (2h+1)^2 for kCorrelation, >= 1
  int correlation_search_px = 2;       ///< whole-pixel shifts either side, >= 1
  double min_correlation = 0.8;        ///< NCC peak needed to accept the refinement, in [-1, 1]

  // --- StereoDetector::kFast's correlation search (tuned on Middlebury Cones) ---
  int search_half_window_px = 3;          ///< patch (2h+1)^2, >= 1
  double search_min_correlation = 0.93;   ///< NCC the peak must reach, in [-1, 1]
  /// A second peak (> 2 px from the best) must stay below this times the best, in (0, 1].
  double search_uniqueness = 0.95;
  /// NCC each half of the window (left, right, top, bottom) must reach at the peak, in
  /// [-1, 1]: a window across a depth edge matches with one half only.
  double search_min_half_correlation = 0.8;

  // --- noise model for the covariance of p_C ---
  double pixel_sigma_px = 0.3;      ///< std. dev. of u and v (px), > 0
  double disparity_sigma_px = 0.2;  ///< std. dev. of the disparity (px), > 0

  template <typename Archive>
  void Serialize(Archive* a) {
    constexpr int kMaxInt = std::numeric_limits<int>::max();
    a->Visit(NBV_NVP(sift_max_features), Bounds{0, kMaxInt});
    a->Visit(NBV_NVP(sift_octave_layers), Bounds{1, 100});
    a->Visit(NBV_NVP(sift_contrast_threshold), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(sift_edge_threshold), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(sift_sigma), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(detector), EnumNames<StereoDetector>{{{"reference", StereoDetector::kReference},
                                                            {"fast", StereoDetector::kFast}}});
    a->Visit(NBV_NVP(row_tolerance_px), Bounds{0.0, kFiniteMax});
    a->Visit(NBV_NVP(min_disparity_px), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(max_disparity_px), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(ratio), Bounds{kAboveZero, 1.0});
    a->Visit(NBV_NVP(max_descriptor_distance), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(max_scale_ratio), Bounds{1.0, kFiniteMax});
    a->Visit(NBV_NVP(left_right_check));
    a->Visit(NBV_NVP(subpixel),
             EnumNames<SubpixelMethod>{{{"keypoint", SubpixelMethod::kKeypoint},
                                        {"correlation", SubpixelMethod::kCorrelation}}});
    a->Visit(NBV_NVP(correlation_half_window_px), Bounds{1, 1000});
    a->Visit(NBV_NVP(correlation_search_px), Bounds{1, 1000});
    a->Visit(NBV_NVP(min_correlation), Bounds{-1.0, 1.0});
    a->Visit(NBV_NVP(search_half_window_px), Bounds{1, 1000});
    a->Visit(NBV_NVP(search_min_correlation), Bounds{-1.0, 1.0});
    a->Visit(NBV_NVP(search_uniqueness), Bounds{kAboveZero, 1.0});
    a->Visit(NBV_NVP(search_min_half_correlation), Bounds{-1.0, 1.0});
    a->Visit(NBV_NVP(pixel_sigma_px), Bounds{kAboveZero, kFiniteMax});
    a->Visit(NBV_NVP(disparity_sigma_px), Bounds{kAboveZero, kFiniteMax});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists, or max_disparity_px <= min_disparity_px.
  void Validate() const;
};

/// One match between a left and a right keypoint on the same epipolar line.
struct StereoMatch {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< left-image position (px)
  double disparity_px = 0.0;                     ///< u_left - u_right after refinement (px)
  int left_index = -1;                           ///< keypoint index in the left image
  int right_index = -1;                          ///< keypoint index in the right image
  float size_px = 0.0f;                          ///< left keypoint diameter (px)
  float descriptor_distance = 0.0f;  ///< L2 between the two descriptors; 0 for kFast
};

/// All stereo matches of one pair; row i of `descriptors` (CV_32F, 128 columns) is the
/// left descriptor of matches[i]. Ordered by left keypoint position (row-major).
struct StereoMatches {
  std::vector<StereoMatch> matches;
  cv::Mat descriptors;
  int left_keypoints = 0;   ///< SIFT keypoints found in the left image
  int right_keypoints = 0;  ///< ... and in the right (0 for StereoDetector::kFast)
};

/// Where SIFT looks in each image of a pair (px, image coordinates; clipped to the image).
/// `right` is used by StereoDetector::kReference only (kFast searches the right image's
/// rows around each left keypoint, wherever it is).
///
/// SIFT runs on the rectangle grown by pad_px (its blur and its 5 px border exclusion see
/// real image there), the crop's origin rounded down to a multiple of align_px (octave o
/// then samples the whole image's pixels when 2^o divides it), masked to the rectangle, so
/// it keeps the keypoints inside it: those of the whole image up to SIFT's coarse octaves,
/// whose blobs reach past the pad. Measured (stereo_feature_extractor_test, four 120x100
/// rectangles on a textured plane): with the defaults 94% (reference) and 98% (fast) of the
/// whole image's matches inside are found identically, 4% and 2% of the region's are new;
/// alignment to 32 px instead of 4 gains 1 point and costs 12% of the time
/// (nbv_bench_perception_frame). A pad beyond the image is OpenCV's masked detection on the
/// whole image: the same keypoints exactly, 5% less time. With sift_max_features > 0 the N
/// strongest are those of the rectangle.
struct StereoRegion {
  cv::Rect left;
  cv::Rect right;
  int pad_px = kDefaultPadPx;      ///< >= 0
  int align_px = kDefaultAlignPx;  ///< >= 1
  static constexpr int kDefaultPadPx = 16;
  static constexpr int kDefaultAlignPx = 4;
};

/// The sparse stereo front end: SIFT on both rectified images, matching along epipolar
/// lines (row tolerance, disparity range, ratio test, size check, left-right consistency),
/// sub-pixel disparity, and triangulation to p_C in the left camera's optical frame with a
/// first-order covariance from the pixel and disparity noise. The output is the paper's
/// D_k (Sec. III-B): 3-D points tagged with their SIFT descriptors.
///
/// Deterministic: the same images give the same output, whatever cv::setNumThreads says
/// (OpenCV sorts SIFT keypoints after its parallel detection; tested).
class StereoFeatureExtractor {
 public:
  /// Throws std::invalid_argument (from options.Validate()) for bad options.
  explicit StereoFeatureExtractor(const StereoFeatureOptions& options = {});

  /// Matches without a calibration: works on any rectified pair of equal size, 8-bit grey
  /// or BGR. Throws std::invalid_argument naming the sizes/types when the images differ in
  /// size, are empty, or are not 8-bit with 1 or 3 channels. When `times` is given, adds
  /// the time of SIFT ("perception/detection") and of the epipolar matching with sub-pixel
  /// refinement ("perception/stereo_matching") to it; the result is the same.
  /// With `region`, SIFT detects only inside it (StereoRegion); matching is unchanged.
  StereoMatches Match(const cv::Mat& left, const cv::Mat& right, StageTimes* times = nullptr,
                      const std::optional<StereoRegion>& region = std::nullopt) const;

  /// The full pipeline on a frame whose images obey `calibration` (size checked; throws
  /// std::invalid_argument naming both sizes otherwise). Measurement::stamp_s = frame.stamp_s.
  /// `times` and `region`: as for Match.
  Measurement Extract(const StereoFrame& frame, const StereoCalibration& calibration,
                      StageTimes* times = nullptr,
                      const std::optional<StereoRegion>& region = std::nullopt) const;

  /// Triangulates one match: Z = fx b / d, X = (u - cx) Z / fx, Y = (v - cy) Z / fy, and
  /// cov = J diag(s_u^2, s_v^2, s_d^2) J^T with J = d(X,Y,Z)/d(u,v,d).
  StereoFeature Triangulate(const Eigen::Vector2d& uv, double disparity_px,
                            const StereoCalibration& calibration) const;

  const StereoFeatureOptions& options() const { return options_; }

 private:
  StereoFeatureOptions options_;
};

}  // namespace nbv
