#include "nbv/core/stereo_feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include "compare_matrices.h"
#include "synthetic_stereo.h"

namespace nbv {
namespace {

using test::Bumblebee320;
using test::MakeTexture;
using test::PlanePointAt;
using test::RenderPlanePair;
using test::TexturedPlane;

double Median(std::vector<double> v) {
  EXPECT_FALSE(v.empty());
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A 1.4 m square texture facing the camera at 1 m: fills the whole 320x240 view.
TexturedPlane FrontoParallelAt1m() {
  return TexturedPlane::Make(MakeTexture(700, 7), Eigen::Vector3d(0, 0, 1.0), 1.4, 0.0);
}

// Both detectors (StereoDetector): the fast one with at least as many matches, none of
// them from SIFT on the right image.
TEST(StereoFeatureExtractor, FrontoParallelPlaneGivesTheExactDisparity) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame frame = RenderPlanePair(FrontoParallelAt1m(), calib);
  size_t reference_matches = 0;
  for (const StereoDetector detector : {StereoDetector::kReference, StereoDetector::kFast}) {
    StereoFeatureOptions o;
    o.detector = detector;
    const StereoMatches m = StereoFeatureExtractor(o).Match(frame.left, frame.right);
    ASSERT_GT(m.matches.size(), 100u) << "too few stereo matches on a feature-rich plane";
    EXPECT_EQ(m.descriptors.rows, static_cast<int>(m.matches.size()));
    EXPECT_EQ(m.descriptors.cols, 128);
    if (detector == StereoDetector::kReference) {
      reference_matches = m.matches.size();
    } else {
      EXPECT_GE(m.matches.size(), reference_matches) << "fast: fewer points than the reference";
      EXPECT_EQ(m.right_keypoints, 0) << "fast: no SIFT on the right image";
    }
    const double expected = calib.fx() * calib.baseline_m / 1.0;
    std::vector<double> errors;
    for (const StereoMatch& s : m.matches) errors.push_back(std::abs(s.disparity_px - expected));
    EXPECT_LT(Median(errors), 0.05) << "median disparity error (px), expected d = " << expected;
    // Few gross errors: at most 2% of the matches off by more than a pixel (large blobs
    // localise to a few pixels only; those are the ones that remain).
    const auto gross = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 1.0; });
    EXPECT_LE(gross, static_cast<long>(errors.size() / 50)) << gross << " of " << errors.size();
  }
}

TEST(StereoFeatureExtractor, SlantedPlanePointsLieOnThePlane) {
  const StereoCalibration calib = Bumblebee320();
  const TexturedPlane plane =
      TexturedPlane::Make(MakeTexture(800, 11), Eigen::Vector3d(0, 0, 1.0), 1.6, 0.5);
  const StereoFrame frame = RenderPlanePair(plane, calib);
  const StereoFeatureExtractor extractor;
  const Measurement meas = extractor.Extract(frame, calib);
  ASSERT_GT(meas.features.size(), 80u);
  std::vector<double> errors;
  for (const StereoFeature& f : meas.features) {
    const Eigen::Vector3d truth = PlanePointAt(plane, calib, f.uv.x(), f.uv.y());
    errors.push_back((f.p_C - truth).norm());
  }
  // At ~1 m, 1 cm of depth is ~0.3 px of disparity.
  EXPECT_LT(Median(errors), 0.01) << "median 3-D error (m) on a plane turned 29 degrees";
}

TEST(StereoFeatureExtractor, CorrelationRefinementBeatsKeypointDifference) {
  const StereoCalibration calib = Bumblebee320();
  const TexturedPlane plane =
      TexturedPlane::Make(MakeTexture(800, 3), Eigen::Vector3d(0.05, 0, 1.2), 1.8, -0.3);
  StereoFrame frame = RenderPlanePair(plane, calib);
  test::AddPixelNoise(frame, 3.0, 42);  // what a real (or noisy rendered) image looks like
  auto median_error = [&](SubpixelMethod method) {
    StereoFeatureOptions o;
    o.subpixel = method;
    const StereoMatches m = StereoFeatureExtractor(o).Match(frame.left, frame.right);
    std::vector<double> e;
    for (const StereoMatch& s : m.matches) {
      const Eigen::Vector3d p = PlanePointAt(plane, calib, s.uv.x(), s.uv.y());
      e.push_back(std::abs(s.disparity_px - calib.fx() * calib.baseline_m / p.z()));
    }
    return Median(e);
  };
  const double keypoint = median_error(SubpixelMethod::kKeypoint);
  const double correlation = median_error(SubpixelMethod::kCorrelation);
  EXPECT_LT(keypoint, 0.2) << "SIFT keypoints alone are within a fraction of a pixel";
  EXPECT_LT(correlation, keypoint) << "keypoint " << keypoint << " px, correlation " << correlation;
}

TEST(StereoFeatureExtractor, CovarianceIsTheFirstOrderPropagationOfPixelNoise) {
  const StereoCalibration calib = Bumblebee320();
  StereoFeatureOptions o;
  o.pixel_sigma_px = 0.4;
  o.disparity_sigma_px = 0.25;
  const StereoFeatureExtractor extractor(o);
  const Eigen::Vector2d uv(40.0, 200.0);
  const double d = 20.0;
  const StereoFeature f = extractor.Triangulate(uv, d, calib);
  // Independent: Z from the stereo relation, then the Jacobian by central differences.
  EXPECT_NEAR(f.p_C.z(), calib.fx() * calib.baseline_m / d, 1e-12);
  auto point = [&](double u, double v, double disp) {
    return extractor.Triangulate(Eigen::Vector2d(u, v), disp, calib).p_C;
  };
  const double h = 1e-4;
  Eigen::Matrix3d J;
  J.col(0) = (point(uv.x() + h, uv.y(), d) - point(uv.x() - h, uv.y(), d)) / (2 * h);
  J.col(1) = (point(uv.x(), uv.y() + h, d) - point(uv.x(), uv.y() - h, d)) / (2 * h);
  J.col(2) = (point(uv.x(), uv.y(), d + h) - point(uv.x(), uv.y(), d - h)) / (2 * h);
  const Eigen::Matrix3d S = Eigen::Vector3d(0.16, 0.16, 0.0625).asDiagonal();
  EXPECT_TRUE(test::CompareMatrices(f.cov_C, J * S * J.transpose(), 1e-9));
  // The projection of p_C is the pixel itself.
  EXPECT_NEAR(calib.fx() * f.p_C.x() / f.p_C.z() + calib.cx(), uv.x(), 1e-9);
  EXPECT_NEAR(calib.fy() * f.p_C.y() / f.p_C.z() + calib.cy(), uv.y(), 1e-9);
}

TEST(StereoFeatureExtractor, RowToleranceRejectsAPairThatIsNotRectified) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame shifted = RenderPlanePair(FrontoParallelAt1m(), calib, 3.0);
  StereoFeatureOptions tight;
  tight.row_tolerance_px = 1.0;
  StereoFeatureOptions loose;
  loose.row_tolerance_px = 4.0;
  const size_t n_tight = StereoFeatureExtractor(tight).Match(shifted.left, shifted.right).matches.size();
  const size_t n_loose = StereoFeatureExtractor(loose).Match(shifted.left, shifted.right).matches.size();
  EXPECT_LT(n_tight, 5u) << "a 3-row offset must not pass a 1-row tolerance";
  EXPECT_GT(n_loose, 100u) << "a 4-row tolerance accepts the offset pair";
}

TEST(StereoFeatureExtractor, DisparityRangeBoundsTheDepth) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame frame = RenderPlanePair(FrontoParallelAt1m(), calib);  // d ~ 30.7 px
  StereoFeatureOptions near_only;
  near_only.min_disparity_px = 35.0;
  near_only.max_disparity_px = 80.0;
  EXPECT_EQ(StereoFeatureExtractor(near_only).Match(frame.left, frame.right).matches.size(), 0u);
  StereoFeatureOptions far_only;
  far_only.min_disparity_px = 1.0;
  far_only.max_disparity_px = 27.0;
  EXPECT_EQ(StereoFeatureExtractor(far_only).Match(frame.left, frame.right).matches.size(), 0u);
}

TEST(StereoFeatureExtractor, LeftRightCheckMakesMatchesOneToOne) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame frame = RenderPlanePair(FrontoParallelAt1m(), calib);
  StereoFeatureOptions o;
  o.ratio = 1.0;  // no ratio test: only the left-right check keeps matches unique
  o.left_right_check = true;
  const StereoMatches m = StereoFeatureExtractor(o).Match(frame.left, frame.right);
  std::set<int> rights;
  for (const StereoMatch& s : m.matches) {
    EXPECT_TRUE(rights.insert(s.right_index).second) << "right keypoint " << s.right_index
                                                      << " used twice";
  }
  o.left_right_check = false;
  const StereoMatches unchecked = StereoFeatureExtractor(o).Match(frame.left, frame.right);
  EXPECT_GE(unchecked.matches.size(), m.matches.size());
}

TEST(StereoFeatureExtractor, SameOutputWithOneOrTwoThreads) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame frame =
      RenderPlanePair(TexturedPlane::Make(MakeTexture(800, 5), Eigen::Vector3d(0, 0, 1.1), 1.6, 0.3), calib);
  for (const StereoDetector detector : {StereoDetector::kReference, StereoDetector::kFast}) {
    StereoFeatureOptions o;
    o.detector = detector;
    const StereoFeatureExtractor extractor(o);
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    const Measurement one = extractor.Extract(frame, calib);
    cv::setNumThreads(2);
    const Measurement two = extractor.Extract(frame, calib);
    cv::setNumThreads(threads);
    ASSERT_EQ(one.features.size(), two.features.size());
    ASSERT_GT(one.features.size(), 0u);
    for (size_t i = 0; i < one.features.size(); ++i) {
      EXPECT_EQ(one.features[i].p_C, two.features[i].p_C) << "feature " << i;
      EXPECT_EQ(one.features[i].uv, two.features[i].uv) << "feature " << i;
    }
    EXPECT_EQ(cv::norm(one.descriptors, two.descriptors, cv::NORM_INF), 0.0);
  }
}

StereoFeatureOptions Fast() {
  StereoFeatureOptions o;
  o.detector = StereoDetector::kFast;
  return o;
}

TEST(StereoFeatureExtractorFast, SearchesOnlyTheRowAndTheDisparityRange) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame frame = RenderPlanePair(FrontoParallelAt1m(), calib);  // d ~ 30.7 px
  const size_t all = StereoFeatureExtractor(Fast()).Match(frame.left, frame.right).matches.size();
  // With the true disparity outside the range, no point has a disparity outside it and
  // hardly any passes the checks (a stray peak of the texture's own: 2 and 3 of ~300
  // when this was written).
  StereoFeatureOptions near_only = Fast();
  near_only.min_disparity_px = 35.0;
  StereoFeatureOptions far_only = Fast();
  far_only.max_disparity_px = 27.0;
  for (const StereoFeatureOptions& o : {near_only, far_only}) {
    const StereoMatches m = StereoFeatureExtractor(o).Match(frame.left, frame.right);
    EXPECT_LE(m.matches.size(), all / 50);
    for (const StereoMatch& s : m.matches) {
      EXPECT_GE(s.disparity_px, o.min_disparity_px);
      EXPECT_LE(s.disparity_px, o.max_disparity_px);
    }
  }
  // Three rows off: the patches along the row no longer correlate.
  const StereoFrame shifted = RenderPlanePair(FrontoParallelAt1m(), calib, 3.0);
  EXPECT_LT(StereoFeatureExtractor(Fast()).Match(shifted.left, shifted.right).matches.size(),
            all / 10);
}

// A region's matches against the full frame's inside it: `same` of the full frame's
// matches in the left rectangle are in the region's output with the same position and
// disparity (1e-3 px), `extra` region matches are not among the full frame's.
struct RegionAgreement {
  int full_inside = 0, same = 0, extra = 0;
};
RegionAgreement CompareRegion(const StereoMatches& full, const StereoMatches& region, const cv::Rect& rect) {
  RegionAgreement a;
  const auto same = [](const StereoMatch& x, const StereoMatch& y) {
    return (x.uv - y.uv).norm() < 1e-3 && std::abs(x.disparity_px - y.disparity_px) < 1e-3;
  };
  for (const StereoMatch& f : full.matches) {
    if (!rect.contains(cv::Point(static_cast<int>(std::lround(f.uv.x())), static_cast<int>(std::lround(f.uv.y()))))) continue;
    ++a.full_inside;
    a.same += std::any_of(region.matches.begin(), region.matches.end(), [&](const StereoMatch& r) { return same(f, r); });
  }
  for (const StereoMatch& r : region.matches) {
    a.extra += std::none_of(full.matches.begin(), full.matches.end(), [&](const StereoMatch& f) { return same(f, r); });
  }
  return a;
}

// StereoRegion: SIFT on a padded crop finds, inside the rectangle, the features of the
// whole image. Measured on this plane (2 grey levels of noise) over four 120x100
// rectangles: of the full frame's matches inside them, the default region (16 px pad,
// 4 px alignment) found 268 of 284 (94%, reference) and 300 of 305 (98%, fast)
// identically, with 12 of 280 (4.3%) and 7 of 307 (2.3%) of the region's matches new
// (coarse-octave blobs that reach past the pad; 8 px pad: 80% and 90% the same, 32 px:
// 96% and 99%); a pad beyond the image (OpenCV's masked detection) agrees exactly.
TEST(StereoFeatureExtractor, RegionFindsTheFullFramesFeaturesInsideIt) {
  const StereoCalibration calib = Bumblebee320();
  StereoFrame frame = RenderPlanePair(
      TexturedPlane::Make(MakeTexture(800, 5), Eigen::Vector3d(0.02, 0, 1.1), 1.8, 0.25), calib);
  test::AddPixelNoise(frame, 2.0, 3);
  const cv::Rect rects[] = {{100, 70, 120, 100}, {10, 10, 120, 100}, {190, 130, 120, 100}, {60, 120, 120, 100}};
  for (const StereoDetector detector : {StereoDetector::kReference, StereoDetector::kFast}) {
    StereoFeatureOptions o;
    o.detector = detector;
    const StereoFeatureExtractor extractor(o);
    const StereoMatches full = extractor.Match(frame.left, frame.right);
    for (const int pad : {8, StereoRegion::kDefaultPadPx, 32, 10000}) {
      RegionAgreement sum;
      int region_matches = 0;
      for (const cv::Rect& rect : rects) {
        StereoRegion region;
        region.pad_px = pad;
        region.left = rect;
        // Every right partner of a left keypoint in the rectangle (disparities up to 80 px).
        region.right = cv::Rect(rect.x - 81, rect.y - 1, rect.width + 81, rect.height + 2);
        const StereoMatches in_region = extractor.Match(frame.left, frame.right, nullptr, region);
        const RegionAgreement a = CompareRegion(full, in_region, rect);
        sum.full_inside += a.full_inside;
        sum.same += a.same;
        sum.extra += a.extra;
        region_matches += static_cast<int>(in_region.matches.size());
        for (const StereoMatch& m : in_region.matches) {
          EXPECT_TRUE(rect.contains(cv::Point(static_cast<int>(std::lround(m.uv.x())),
                                              static_cast<int>(std::lround(m.uv.y())))))
              << "a match outside the region " << rect << " at " << m.uv.transpose();
        }
      }
      SCOPED_TRACE("detector " + std::to_string(static_cast<int>(detector)) + ", pad " +
                   std::to_string(pad) + ": " + std::to_string(sum.same) + " of " +
                   std::to_string(sum.full_inside) + " the same, " + std::to_string(sum.extra) +
                   " new of " + std::to_string(region_matches));
      ASSERT_GT(sum.full_inside, 150) << "too few features in the rectangles to compare";
      if (pad >= 10000) {
        EXPECT_EQ(sum.same, sum.full_inside);
        EXPECT_EQ(sum.extra, 0);
      } else if (pad >= StereoRegion::kDefaultPadPx) {
        EXPECT_GE(sum.same, 0.92 * sum.full_inside);
        EXPECT_LE(sum.extra, 0.06 * region_matches);
      }
      ::testing::Test::RecordProperty(
          "detector" + std::to_string(static_cast<int>(detector)) + "_pad" + std::to_string(pad),
          std::to_string(sum.same) + "/" + std::to_string(sum.full_inside) + " same, " +
              std::to_string(sum.extra) + "/" + std::to_string(region_matches) + " new");
    }
  }
}

TEST(StereoFeatureExtractor, AcceptsBgrImages) {
  const StereoCalibration calib = Bumblebee320();
  const StereoFrame grey = RenderPlanePair(FrontoParallelAt1m(), calib);
  StereoFrame bgr;
  cv::cvtColor(grey.left, bgr.left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(grey.right, bgr.right, cv::COLOR_GRAY2BGR);
  const StereoFeatureExtractor extractor;
  EXPECT_EQ(extractor.Extract(bgr, calib).features.size(), extractor.Extract(grey, calib).features.size());
}

TEST(StereoFeatureExtractor, BlankImagesGiveAnEmptyMeasurement) {
  const StereoCalibration calib = Bumblebee320();
  StereoFrame blank{cv::Mat(calib.size, CV_8UC1, cv::Scalar(90)), cv::Mat(calib.size, CV_8UC1, cv::Scalar(90)), 2.5};
  const Measurement m = StereoFeatureExtractor().Extract(blank, calib);
  EXPECT_TRUE(m.features.empty());
  EXPECT_EQ(m.descriptors.rows, 0);
  EXPECT_EQ(m.stamp_s, 2.5);
}

TEST(StereoFeatureExtractor, ImagesOfDifferentSizesAreRejectedNamingTheSizes) {
  const StereoFeatureExtractor extractor;
  const cv::Mat a(240, 320, CV_8UC1, cv::Scalar(0)), b(480, 640, CV_8UC1, cv::Scalar(0));
  try {
    extractor.Match(a, b);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  const StereoCalibration calib = Bumblebee320();
  StereoFrame wrong{b, b, 0.0};
  try {
    extractor.Extract(wrong, calib);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("calibration"), std::string::npos) << e.what();
  }
  EXPECT_THROW(extractor.Match(cv::Mat(), cv::Mat()), std::invalid_argument);
  EXPECT_THROW(extractor.Match(cv::Mat(240, 320, CV_32FC1), cv::Mat(240, 320, CV_32FC1)),
               std::invalid_argument);
}

TEST(StereoFeatureOptions, ValidateNamesTheField) {
  StereoFeatureOptions o;
  o.max_disparity_px = 0.5;
  try {
    o.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_disparity_px"), std::string::npos) << e.what();
  }
  StereoFeatureOptions r;
  r.ratio = 1.5;
  EXPECT_THROW(StereoFeatureExtractor{r}, std::invalid_argument);
  StereoFeatureOptions s;
  s.disparity_sigma_px = 0.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  StereoFeatureOptions f;
  f.search_uniqueness = 0.0;
  try {
    f.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("search_uniqueness"), std::string::npos) << e.what();
  }
  f = StereoFeatureOptions{};
  f.search_half_window_px = 0;
  EXPECT_THROW(f.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
