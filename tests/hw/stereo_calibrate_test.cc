// Chessboard stereo calibration on views rendered from known poses through a known rig.
#include "nbv/hw/stereo_calibrate.h"

#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "chessboard_views.h"
#include "nbv/hw/bumblebee2_frame.h"

namespace nbv::hw {
namespace {

constexpr int kCols = 8, kRows = 6;
constexpr double kSquare = 0.03;

const test::ChessboardViews& Views() {
  static const test::ChessboardViews views =
      test::MakeChessboardViews(test::StereoRig{}, kCols, kRows, kSquare, 14, 7);
  return views;
}

const StereoCalibrationResult& Calibrated() {
  static const StereoCalibrationResult result =
      CalibrateStereo(Views().left, Views().right, ChessboardSpec{kCols, kRows, kSquare});
  return result;
}

TEST(ChessboardSpec, ParsesColsByRowsAndRejectsOtherText) {
  const ChessboardSpec s = ChessboardSpec::Parse("9x6", 0.025);
  EXPECT_EQ(s.cols, 9);
  EXPECT_EQ(s.rows, 6);
  EXPECT_THROW(ChessboardSpec::Parse("9by6", 0.025), std::invalid_argument);
  EXPECT_THROW(ChessboardSpec::Parse("9x6x2", 0.025), std::invalid_argument);
  EXPECT_THROW(ChessboardSpec::Parse("9x6", 0.0), std::invalid_argument);
}

TEST(StereoCalibrate, RecoversTheKnownIntrinsicsAndBaseline) {
  const test::StereoRig rig;
  const StereoCalibrationResult& r = Calibrated();
  // At 320x240 the detector misses the odd steeply tilted board; those views are skipped.
  EXPECT_GE(r.pairs_used, 11);
  EXPECT_EQ(r.pairs_used + static_cast<int>(r.skipped.size()), 14);
  EXPECT_EQ(r.image_size, rig.size);
  const double fx_err = std::abs(r.M1.at<double>(0, 0) - rig.K(0, 0)) / rig.K(0, 0);
  const double fy_err = std::abs(r.M1.at<double>(1, 1) - rig.K(1, 1)) / rig.K(1, 1);
  const double baseline = cv::norm(r.T);
  std::cout << "[ calib ] rms " << r.rms_px << " px; fx " << r.M1.at<double>(0, 0) << " fy "
            << r.M1.at<double>(1, 1) << " cx " << r.M1.at<double>(0, 2) << " cy "
            << r.M1.at<double>(1, 2) << " (true 256 256 160 120); right fx "
            << r.M2.at<double>(0, 0) << "; baseline " << baseline << " m (true 0.12)\n";
  EXPECT_LT(r.rms_px, 0.3);
  EXPECT_LT(fx_err, 0.01);
  EXPECT_LT(fy_err, 0.01);
  EXPECT_NEAR(r.M1.at<double>(0, 2), rig.K(0, 2), 2.0);
  EXPECT_NEAR(r.M1.at<double>(1, 2), rig.K(1, 2), 2.0);
  EXPECT_LT(std::abs(r.M2.at<double>(0, 0) - rig.K(0, 0)) / rig.K(0, 0), 0.01);
  EXPECT_NEAR(baseline, rig.baseline_m, 0.01 * rig.baseline_m);
  // p_R = R p_L + T with the right camera at +baseline along the left x axis: T ~ (-b, 0, 0).
  EXPECT_LT(r.T.at<double>(0), 0.0);
  // The relative rotation (about 0.014 rad) is recovered: p_R = R p_L + T, so the true R is
  // R_LR^T. Small rotations trade off against the difference of the two principal points
  // (0.01 rad ~ 2.6 px), hence the loose bound.
  Eigen::Matrix3d R_est;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_est(i, j) = r.R.at<double>(i, j);
  const double rotation_error = Eigen::AngleAxisd(R_est * rig.R_LR).angle();
  std::cout << "[ calib ] rotation error " << rotation_error << " rad of "
            << Eigen::AngleAxisd(rig.R_LR).angle() << "\n";
  EXPECT_LT(rotation_error, 0.006);
  // The rectified model core reads.
  const StereoCalibration rect = r.Rectified();
  EXPECT_NEAR(rect.baseline_m, rig.baseline_m, 0.01 * rig.baseline_m);
  EXPECT_NEAR(rect.fx(), rig.K(0, 0), 0.05 * rig.K(0, 0));
}

TEST(StereoCalibrate, SavedFileLoadsInCoreAndRectifiesRowsIntoLine) {
  const std::string path = testing::TempDir() + "/nbv_stereo_calib_test.yaml";
  SaveStereoCalibrationResult(Calibrated(), path);
  const StereoCalibration loaded = LoadStereoCalibration(path);
  EXPECT_NEAR(loaded.baseline_m, Calibrated().Rectified().baseline_m, 1e-9);
  EXPECT_NEAR(loaded.fx(), Calibrated().P1.at<double>(0, 0), 1e-9);

  // After rectification corresponding corners lie on the same row (the rig's 0.01 rad
  // toe-in, pitch and roll put them px apart before).
  const StereoRectifier rectifier(path);
  ASSERT_TRUE(rectifier.remaps());
  double raw_dy = 0, rect_dy = 0;
  int n = 0;
  int pairs = 0;
  for (std::size_t i = 0; i < Views().left.size(); ++i) {
    const StereoImagePair rect = rectifier.Rectify({Views().left[i], Views().right[i]});
    std::vector<cv::Point2f> rl, rr, ul, ur;
    cv::Mat g;
    auto find = [&](const cv::Mat& img, std::vector<cv::Point2f>* c) {
      cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
      if (!cv::findChessboardCorners(g, {kCols, kRows}, *c)) return false;
      cv::cornerSubPix(g, *c, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3});
      return true;
    };
    // Rectification (alpha 0: valid pixels only) zooms in and may push a board out of view.
    if (!find(Views().left[i], &ul) || !find(Views().right[i], &ur) || !find(rect.left, &rl) ||
        !find(rect.right, &rr)) {
      continue;
    }
    ++pairs;
    for (std::size_t k = 0; k < rl.size(); ++k, ++n) {
      rect_dy += std::abs(rl[k].y - rr[k].y);
      raw_dy += std::abs(ul[k].y - ur[k].y);
    }
  }
  EXPECT_GE(pairs, 4);
  std::cout << "[ calib ] " << pairs << " rectified pairs: mean |dy| raw " << raw_dy / n << " px, rectified " << rect_dy / n << " px\n";
  EXPECT_LT(rect_dy / n, 0.2);
  EXPECT_LT(rect_dy / n, raw_dy / n);
}

TEST(StereoCalibrate, TooFewBoardsOrMismatchedListsAreClearErrors) {
  std::vector<cv::Mat> blank(3, cv::Mat(240, 320, CV_8UC3, cv::Scalar(128, 128, 128)));
  try {
    CalibrateStereo(blank, blank, ChessboardSpec{kCols, kRows, kSquare});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 of 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CalibrateStereo(blank, {blank[0]}, ChessboardSpec{kCols, kRows, kSquare}),
               std::invalid_argument);
  EXPECT_THROW(ExpandGlob("/tmp/nbv_no_such_dir_*/x*.png"), std::invalid_argument);
}

// A right image of another size was reported as "is 320x240, the first view is 320x240".
TEST(StereoCalibrate, ImagesOfAnotherSizeNameBothSizes) {
  std::vector<cv::Mat> left(3, cv::Mat(240, 320, CV_8UC3, cv::Scalar(128, 128, 128)));
  std::vector<cv::Mat> right = left;
  right[1] = cv::Mat(240, 400, CV_8UC3, cv::Scalar(128, 128, 128));
  try {
    CalibrateStereo(left, right, ChessboardSpec{kCols, kRows, kSquare});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("view 1 is 320x240 (left) and 400x240 (right)"),
              std::string::npos)
        << e.what();
  }
}

TEST(ChessboardSpec, BoardsOverTheLimitAreRejected) {
  EXPECT_NO_THROW(ChessboardSpec::Parse("100x100", 0.02));
  EXPECT_THROW(ChessboardSpec::Parse("101x6", 0.02), std::invalid_argument);
  EXPECT_THROW(ChessboardSpec::Parse("9x100000", 0.02), std::invalid_argument);
  EXPECT_THROW(ChessboardSpec::Parse("9x6", 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::hw
