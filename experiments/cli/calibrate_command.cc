// nbv calibrate: chessboard stereo calibration of a raw image pair set (OpenCV), written as
// OpenCV YAML that the camera (hw::StereoRectifier), the simulator and core read.
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "nbv/hw/stereo_calibrate.h"

namespace nbv::cli {
namespace {

struct CalibrateArgs {
  std::string left_glob;
  std::string right_glob;
  std::string board = "9x6";
  double square_m = 0.0;
  std::string out_path;
};

int RunCalibrate(const CalibrateArgs& args) {
  const hw::ChessboardSpec board = hw::ChessboardSpec::Parse(args.board, args.square_m);
  const std::vector<std::string> left = hw::ExpandGlob(args.left_glob);
  const std::vector<std::string> right = hw::ExpandGlob(args.right_glob);
  if (left.size() != right.size()) {
    throw std::invalid_argument("--left '" + args.left_glob + "' matches " +
                                std::to_string(left.size()) + " files but --right '" +
                                args.right_glob + "' matches " + std::to_string(right.size()) +
                                "; they pair up in sorted order");
  }
  const hw::StereoCalibrationResult result = hw::CalibrateStereoFiles(left, right, board);
  hw::SaveStereoCalibrationResult(result, args.out_path);
  const StereoCalibration rect = result.Rectified();
  std::cout << std::setprecision(6) << "nbv calibrate: " << result.pairs_used << " of "
            << left.size() << " pairs used (" << board.cols << "x" << board.rows << " corners, "
            << board.square_m << " m squares)\n";
  for (const std::string& s : result.skipped) std::cout << "  skipped (board not found): " << s << "\n";
  std::cout << "  RMS reprojection error " << result.rms_px << " px\n"
            << "  left  fx " << result.M1.at<double>(0, 0) << " fy " << result.M1.at<double>(1, 1)
            << " cx " << result.M1.at<double>(0, 2) << " cy " << result.M1.at<double>(1, 2) << "\n"
            << "  right fx " << result.M2.at<double>(0, 0) << " fy " << result.M2.at<double>(1, 1)
            << " cx " << result.M2.at<double>(0, 2) << " cy " << result.M2.at<double>(1, 2) << "\n"
            << "  baseline " << rect.baseline_m << " m; rectified fx " << rect.fx() << " at "
            << result.image_size.width << "x" << result.image_size.height << "\n"
            << "  wrote " << args.out_path << "\n";
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, int& status) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Chessboard stereo calibration (OpenCV stereoCalibrate/stereoRectify) to OpenCV YAML");
  sub->add_option("--left", args->left_glob, "Glob of left images (quote it), sorted")->required();
  sub->add_option("--right", args->right_glob, "Glob of right images, paired in sorted order")
      ->required();
  sub->add_option("--board", args->board, "Inner corners COLSxROWS, e.g. 9x6")->required();
  sub->add_option("--square", args->square_m, "Square size (m)")->required();
  sub->add_option("--out", args->out_path, "Output calibration YAML")->required();
  sub->callback([args, &status] { status = RunCalibrate(*args); });
}

}  // namespace nbv::cli
