// nbv features: the sparse stereo pipeline on one rectified pair a user has.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "nbv/core/stereo_calibration.h"
#include "nbv/core/stereo_feature_extractor.h"

namespace nbv::cli {
namespace {

struct FeaturesArgs {
  std::string left_path;
  std::string right_path;
  std::string calib_path;
  std::string out_path;
  StereoFeatureOptions options;
  std::string subpixel = "correlation";
};

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

cv::Mat ReadImage(const std::string& path, const char* which) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error(std::string(which) + " image '" + path + "' does not exist");
  }
  // Colour 8-bit (16-bit and grey files are converted); the extractor works on grey.
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) {
    throw std::runtime_error(std::string(which) + " image '" + path +
                             "' cannot be read as an image (PNG, JPEG, or another format "
                             "OpenCV reads)");
  }
  return image;
}

int RunFeatures(FeaturesArgs args) {
  if (args.subpixel == "keypoint") {
    args.options.subpixel = SubpixelMethod::kKeypoint;
  } else if (args.subpixel == "correlation") {
    args.options.subpixel = SubpixelMethod::kCorrelation;
  } else {
    throw std::invalid_argument("--subpixel '" + args.subpixel +
                                "' is not one of: keypoint, correlation");
  }
  const StereoFeatureExtractor extractor(args.options);
  const cv::Mat left = ReadImage(args.left_path, "left");
  const cv::Mat right = ReadImage(args.right_path, "right");
  if (left.size() != right.size()) {
    throw std::runtime_error("left image '" + args.left_path + "' is " + SizeText(left) +
                             " but right image '" + args.right_path + "' is " +
                             SizeText(right) + "; a rectified pair has one size");
  }
  std::optional<StereoCalibration> calibration;
  if (!args.calib_path.empty()) {
    calibration = LoadStereoCalibration(args.calib_path);
    if (calibration->size != left.size()) {
      throw std::runtime_error("calibration '" + args.calib_path + "' is for " +
                               std::to_string(calibration->size.width) + "x" +
                               std::to_string(calibration->size.height) + " images but '" +
                               args.left_path + "' is " + SizeText(left));
    }
  }
  StereoMatches matches;
  try {
    matches = extractor.Match(left, right);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("stereo features of '" + args.left_path + "' and '" +
                             args.right_path + "' (" + SizeText(left) + "): OpenCV failed (" +
                             e.err + " in " + e.func + ")");
  }

  std::ofstream out(args.out_path);
  if (!out) throw std::runtime_error("cannot write output file '" + args.out_path + "'");
  out << "u,v,disparity,x,y,z\n";
  out << std::setprecision(9);
  for (const StereoMatch& m : matches.matches) {
    out << m.uv.x() << "," << m.uv.y() << "," << m.disparity_px << ",";
    if (calibration) {
      const StereoFeature f = extractor.Triangulate(m.uv, m.disparity_px, *calibration);
      out << f.p_C.x() << "," << f.p_C.y() << "," << f.p_C.z() << "\n";
    } else {
      out << ",,\n";
    }
  }
  out.close();
  if (!out) throw std::runtime_error("error while writing output file '" + args.out_path + "'");
  std::cout << matches.matches.size() << " stereo features (" << matches.left_keypoints
            << " left, " << matches.right_keypoints << " right SIFT keypoints) written to "
            << args.out_path << (calibration ? "" : " (no calibration: x, y, z left empty)")
            << "\n";
  return 0;
}

}  // namespace

void AddFeaturesCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "features",
      "Sparse stereo SIFT features of a rectified image pair: one CSV row per feature, "
      "u,v,disparity (px, left image) and x,y,z (m, left camera frame; empty without "
      "--calib)");
  auto args = std::make_shared<FeaturesArgs>();
  sub->add_option("--left", args->left_path, "Left rectified image (PNG, JPEG, ...)")->required();
  sub->add_option("--right", args->right_path, "Right rectified image, same size")->required();
  sub->add_option("--calib", args->calib_path,
                  "Stereo calibration YAML (camera_matrix + baseline, or P1/P2) for x, y, z");
  sub->add_option("--out", args->out_path, "Output CSV file")->required();
  sub->add_option("--row-tolerance", args->options.row_tolerance_px,
                  "Largest row difference of a match (px)")
      ->capture_default_str();
  sub->add_option("--min-disparity", args->options.min_disparity_px, "Smallest disparity (px)")
      ->capture_default_str();
  sub->add_option("--max-disparity", args->options.max_disparity_px, "Largest disparity (px)")
      ->capture_default_str();
  sub->add_option("--ratio", args->options.ratio, "Lowe's ratio test, in (0, 1]")
      ->capture_default_str();
  sub->add_option("--subpixel", args->subpixel, "Sub-pixel disparity: keypoint or correlation")
      ->capture_default_str();
  sub->callback([args, &status] { status = RunFeatures(*args); });
}

}  // namespace nbv::cli
