// BumbleBee2 frame conversion on synthetic RAW16 frames built from known left/right images.
#include "nbv/hw/bumblebee2_frame.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/hw/bumblebee2_camera.h"

namespace nbv::hw {
namespace {

// A smooth, colourful, seeded 640x480 scene (what a 320x240 downsample should preserve).
cv::Mat SmoothScene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> u(0, 255);
  cv::Mat small(12, 16, CV_8UC3);
  for (int r = 0; r < small.rows; ++r)
    for (int c = 0; c < small.cols; ++c)
      small.at<cv::Vec3b>(r, c) = cv::Vec3b(u(rng), u(rng), u(rng));
  cv::Mat big;
  cv::resize(small, big, cv::Size(640, 480), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(big, big, cv::Size(0, 0), 6.0);
  return big;
}

cv::Mat AreaDownsample(const cv::Mat& img) {
  cv::Mat out;
  cv::resize(img, out, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
  return out;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / a.channels();
}

TEST(BayerTile, RegisterValuesAreTheAsciiNames) {
  EXPECT_EQ(BayerTileFromRegister(0x52474742), BayerTile::kRGGB);
  EXPECT_EQ(BayerTileFromRegister(0x47425247), BayerTile::kGBRG);
  EXPECT_EQ(BayerTileFromRegister(0x47524247), BayerTile::kGRBG);
  EXPECT_EQ(BayerTileFromRegister(0x42474752), BayerTile::kBGGR);
  EXPECT_EQ(BayerTileFromRegister(0x59595959), BayerTile::kMono);
  try {
    BayerTileFromRegister(0x12345678);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0x12345678"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ParseBayerTile("grbg"), BayerTile::kGRBG);
  EXPECT_THROW(ParseBayerTile("RGBG"), std::invalid_argument);
}

TEST(Bumblebee2Frame, DeinterlacePutsEvenBytesOnTopAndOddBytesBelow) {
  const int w = 4, h = 2;
  std::vector<std::uint8_t> raw(w * h * 2);
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<std::uint8_t>(i);
  const cv::Mat out = DeinterlaceStereo(raw, w, h);
  ASSERT_EQ(out.size(), cv::Size(w, 2 * h));
  for (int p = 0; p < w * h; ++p) {
    EXPECT_EQ(out.at<std::uint8_t>(p / w, p % w), raw[2 * p]) << p;
    EXPECT_EQ(out.at<std::uint8_t>(h + p / w, p % w), raw[2 * p + 1]) << p;
  }
  EXPECT_THROW(DeinterlaceStereo(raw, 4, 4), std::invalid_argument);  // size mismatch
}

struct RoundTripCase {
  BayerTile tile;
  bool first_half_is_left;
};

class Bumblebee2RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

// Known left/right images -> RAW16 -> conversion gives back each image at 320x240 within
// debayering error, and on the right side.
TEST_P(Bumblebee2RoundTrip, RecoversLeftAndRightWithinDebayeringError) {
  const cv::Mat left = SmoothScene(1), right = SmoothScene(2);
  Bumblebee2FrameOptions options;
  options.tile = GetParam().tile;
  options.first_half_is_left = GetParam().first_half_is_left;
  const std::vector<std::uint8_t> raw = MakeBumblebee2Raw16(left, right, options);
  const StereoImagePair pair = ConvertBumblebee2Frame(raw, 640, 480, options);
  ASSERT_EQ(pair.left.size(), cv::Size(320, 240));
  ASSERT_EQ(pair.right.size(), cv::Size(320, 240));
  cv::Mat ref_left = AreaDownsample(left), ref_right = AreaDownsample(right);
  if (options.tile == BayerTile::kMono) {
    ASSERT_EQ(pair.left.type(), CV_8UC1);
    cv::Mat gl, gr;
    cv::cvtColor(left, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, gr, cv::COLOR_BGR2GRAY);
    ref_left = AreaDownsample(gl);
    ref_right = AreaDownsample(gr);
  } else {
    ASSERT_EQ(pair.left.type(), CV_8UC3);
  }
  const double err_left = MeanAbsDiff(pair.left, ref_left);
  const double err_right = MeanAbsDiff(pair.right, ref_right);
  const double swapped = MeanAbsDiff(pair.left, ref_right);
  // Downsampling debayering samples R and B half a pixel off the 2x2 centre: on this smooth
  // scene that is well under 2 grey levels; a wrong tile or swapped halves gives tens.
  EXPECT_LT(err_left, 2.0) << ToString(options.tile);
  EXPECT_LT(err_right, 2.0) << ToString(options.tile);
  EXPECT_GT(swapped, 10.0);
  RecordProperty("mean_abs_error", std::to_string(err_left));
}

INSTANTIATE_TEST_SUITE_P(
    Tiles, Bumblebee2RoundTrip,
    ::testing::Values(RoundTripCase{BayerTile::kRGGB, true}, RoundTripCase{BayerTile::kGBRG, false},
                      RoundTripCase{BayerTile::kGRBG, true}, RoundTripCase{BayerTile::kBGGR, false},
                      RoundTripCase{BayerTile::kBGGR, true}, RoundTripCase{BayerTile::kMono, false}));

TEST(Bumblebee2Frame, WrongTileShowsAsColourError) {
  // The tile read from register 0x1040 matters: decoding RGGB data as BGGR swaps R and B.
  const cv::Mat left = SmoothScene(3), right = SmoothScene(4);
  Bumblebee2FrameOptions options;
  options.tile = BayerTile::kRGGB;
  const std::vector<std::uint8_t> raw = MakeBumblebee2Raw16(left, right, options);
  options.tile = BayerTile::kBGGR;
  const StereoImagePair pair = ConvertBumblebee2Frame(raw, 640, 480, options);
  EXPECT_GT(MeanAbsDiff(pair.left, AreaDownsample(left)), 10.0);
}

TEST(StereoRectifier, AlreadyRectifiedCalibrationPassesImagesThrough) {
  const StereoRectifier rectifier(std::string(NBV_SOURCE_DIR) +
                                  "/assets/calibration/bumblebee2_320x240.yaml");
  EXPECT_FALSE(rectifier.remaps());
  EXPECT_NEAR(rectifier.calibration().fx(), 256.07904, 1e-9);
  EXPECT_NEAR(rectifier.calibration().baseline_m, 0.120022, 1e-12);
  const cv::Mat img = SmoothScene(5);
  cv::Mat small = AreaDownsample(img);
  const StereoImagePair out = rectifier.Rectify({small, small});
  EXPECT_EQ(cv::norm(out.left, small, cv::NORM_INF), 0.0);
  EXPECT_THROW(rectifier.Rectify({img, img}), std::invalid_argument);  // 640x480 != 320x240
}

TEST(StereoRectifier, IncompleteRawCalibrationIsAClearError) {
  const std::string path = testing::TempDir() + "/incomplete_calib.yaml";
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 320 << "image_height" << 240;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(250, 0, 160, 0, 250, 120, 0, 0, 1));
    fs << "baseline" << 0.12;
    fs << "M1" << cv::Mat(cv::Matx33d(250, 0, 160, 0, 250, 120, 0, 0, 1));
  }
  try {
    StereoRectifier rectifier(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("D1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(StereoRectifier, RawMatrixOfAbsurdSizeIsAClearErrorBeforeOpenCvAllocatesIt) {
  // "cols:(4" reads as 2147483647 columns: OpenCV would ask for gigabytes.
  const std::string path = testing::TempDir() + "/absurd_raw_calib.yaml";
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\n"
                      << "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                      << "   data: [ 250., 0., 160., 0., 250., 120., 0., 0., 1. ]\n"
                      << "baseline: 0.12\n"
                      << "M1: !!opencv-matrix\n   rows: 3\n   cols:(4\n   dt: d\n"
                      << "   data: [ 1., 2., 3. ]\n";
  try {
    StereoRectifier rectifier(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("key 'M1' must be an !!opencv-matrix with integer rows "
                                         "and cols in [1, 14]"),
              std::string::npos)
        << e.what();
  }
}

TEST(Bumblebee2Camera, OptionsValidateNamesTheBadField) {
  Bumblebee2Options o;
  o.calibration_path = "x.yaml";
  EXPECT_NO_THROW(o.Validate());
  o.bayer_tile = "XYZW";
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bayer_tile"), std::string::npos);
  }
  o = Bumblebee2Options{};
  EXPECT_THROW(o.Validate(), std::invalid_argument);  // no calibration
}

TEST(Bumblebee2Camera, MissingCameraIsAClearErrorNotACrash) {
  // Only where there is no FireWire bus: tests must not touch real devices.
  for (const auto& entry : std::filesystem::directory_iterator("/dev")) {
    if (entry.path().filename().string().rfind("fw", 0) == 0) {
      GTEST_SKIP() << "an IEEE-1394 device node exists (" << entry.path() << ")";
    }
  }
  Bumblebee2Options o;
  o.calibration_path = std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";
  try {
    MakeBumblebee2Camera(o);
    FAIL() << "opened a camera that is not there";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("BumbleBee2 camera"), std::string::npos) << what;
    std::cout << "missing camera: " << what << "\n";
  }
}

}  // namespace
}  // namespace nbv::hw
