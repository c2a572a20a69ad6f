#include "nbv/experiments/frame_keeper.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "nbv/core/measurement_model.h"
#include "nbv/core/pose6.h"

namespace nbv::experiments {
namespace fs = std::filesystem;
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

// Pixel quantities to a thousandth of a pixel, far below SIFT's sub-pixel accuracy.
std::string Pixels(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

// Camera position in W and the heading of its optical axis (z) in the ground plane.
std::string CameraColumns(const Eigen::Isometry3d& X_WC) {
  const Eigen::Vector3d z = X_WC.linear().col(2);
  return Num(X_WC.translation().x()) + "," + Num(X_WC.translation().y()) + "," +
         Num(std::atan2(z.y(), z.x()));
}

std::ofstream OpenCsv(const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("run directory: cannot write '" + path.string() + "'");
  return out;
}

}  // namespace

FrameKeeper::FrameKeeper(const std::string& dir, const std::vector<std::string>& model_names,
                         const MultiModelTracker& tracker, int jpeg_quality)
    : dir_(dir), model_names_(model_names), tracker_(tracker), jpeg_quality_(jpeg_quality) {
  if (jpeg_quality < 1 || jpeg_quality > 100) {
    throw std::invalid_argument("FrameKeeper: JPEG quality " + std::to_string(jpeg_quality) +
                                " is not in [1, 100]");
  }
  if (static_cast<int>(model_names.size()) != tracker.num_models()) {
    throw std::invalid_argument("FrameKeeper: " + std::to_string(model_names.size()) +
                                " model names for a tracker of " +
                                std::to_string(tracker.num_models()) + " models");
  }
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "frames", ec);
  if (ec) {
    throw std::runtime_error("run directory '" + dir_ + "': cannot create frames/: " +
                             ec.message());
  }
  features_ = OpenCsv(fs::path(dir_) / "features.csv");
  details_ = OpenCsv(fs::path(dir_) / "frame_details.csv");
  features_ << "frame,feature,u,v,disparity_px";
  for (const std::string& m : model_names_) features_ << "," << m << "_feature," << m << "_inlier";
  features_ << "\n" << std::flush;
  details_ << "frame,t,camera_x,camera_y,camera_heading,true_camera_x,true_camera_y,"
              "true_camera_heading";
  for (const std::string& m : model_names_) {
    details_ << ",loglik_" << m << ",matches_" << m << ",inliers_" << m;
  }
  for (const char* axis : {"x", "y", "z", "alpha", "beta", "gamma"}) {
    details_ << ",motion_sigma_" << axis;
  }
  details_ << ",pose_exponent,evidence_exponent,view_novelty,correction_steps";
  for (const std::string& m : model_names_) details_ << ",detection_" << m;
  details_ << "\n" << std::flush;
}

std::string FrameKeeper::ImageName(int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "frames/%06d.jpg", frame);
  return name;
}

void FrameKeeper::Keep(const FrameRecord& record, const cv::Mat& left,
                       const Measurement& measurement,
                       const std::vector<std::vector<FeatureMatch>>& matches,
                       const Eigen::Isometry3d& X_WC) {
  if (static_cast<int>(matches.size()) != tracker_.num_models()) {
    throw std::invalid_argument("FrameKeeper::Keep: " + std::to_string(matches.size()) +
                                " match lists for " + std::to_string(tracker_.num_models()) +
                                " models");
  }
  const fs::path image = fs::path(dir_) / ImageName(record.frame);
  if (!left.empty() &&
      !cv::imwrite(image.string(), left, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_})) {
    throw std::runtime_error("run directory: cannot write '" + image.string() + "'");
  }

  // Per model and measured feature: the model feature matched (-1 none) and whether the
  // pose estimate explains it (-1 no estimate or no match, 0 no, 1 yes).
  const int num_features = static_cast<int>(measurement.features.size());
  std::vector<std::vector<int>> feature(tracker_.num_models(), std::vector<int>(num_features, -1));
  std::vector<std::vector<int>> inlier(tracker_.num_models(), std::vector<int>(num_features, -1));
  std::vector<int> inliers(tracker_.num_models(), 0);
  std::vector<ModelEstimate> estimates;
  for (int i = 0; i < tracker_.num_models(); ++i) {
    estimates.push_back(tracker_.Estimate(i));
    const ModelEstimate& estimate = estimates.back();
    const PoseFilter& filter = tracker_.filter(i);
    const MeasurementModel& model = filter.measurement_model();
    const Eigen::Isometry3d X_CO = X_WC.inverse() * estimate.mean_X_WO.ToIsometry();
    const double chi2 = filter.options().inlier_chi2;
    for (size_t j = 0; j < matches[i].size(); ++j) {
      const int measured = matches[i][j].measured;
      if (measured < 0 || measured >= num_features) {
        throw std::invalid_argument("FrameKeeper::Keep: a match of model " + std::to_string(i) +
                                    " names measured feature " + std::to_string(measured) +
                                    " of " + std::to_string(num_features));
      }
      feature[i][measured] = matches[i][j].model_feature;
      if (!estimate.initialized) continue;
      // The match's term as the estimator prepares it (its information matrix).
      const PreparedMeasurement one = model.Prepare(measurement, {matches[i][j]});
      if (one.matched.size() != 1) continue;
      const PreparedMeasurement::Term& term = one.matched.front();
      const Eigen::Vector3d d = term.p_C - X_CO * model.model().points_O[term.model_feature];
      const bool in = d.dot(term.information * d) < chi2;
      inlier[i][measured] = in ? 1 : 0;
      inliers[i] += in ? 1 : 0;
    }
  }
  for (int f = 0; f < num_features; ++f) {
    const StereoFeature& s = measurement.features[f];
    features_ << record.frame << "," << f << "," << Pixels(s.uv.x()) << "," << Pixels(s.uv.y())
              << "," << Pixels(s.disparity_px);
    for (int i = 0; i < tracker_.num_models(); ++i) {
      features_ << "," << feature[i][f] << "," << inlier[i][f];
    }
    features_ << "\n";
  }
  features_ << std::flush;

  details_ << record.frame << "," << Num(record.stamp_s) << "," << CameraColumns(X_WC) << ",";
  details_ << (record.true_X_WC ? CameraColumns(Pose6::FromVector(*record.true_X_WC).ToIsometry())
                                : std::string(",,"));
  for (int i = 0; i < tracker_.num_models(); ++i) {
    const ModelEstimate& e = estimates[i];
    details_ << "," << Num(e.log_likelihood) << "," << matches[i].size() << "," << inliers[i];
  }
  // The tracker's own scalars after this frame's update: the random walk it predicts with
  // (estimated from the tracked motion), the frame's exponents and correction steps.
  for (int k = 0; k < 6; ++k) details_ << "," << Num(tracker_.motion_sigma_per_sqrt_s()[k]);
  details_ << "," << Num(tracker_.last_common_mode_exponent()) << ","
           << Num(tracker_.last_evidence_exponent()) << "," << Num(tracker_.last_view_novelty())
           << "," << tracker_.last_correction_steps();
  // The detection terms' share of each model's evidence this frame (the view table's hits
  // and misses; MultiModelTracker::last_detection_log_likelihoods).
  for (double d : tracker_.last_detection_log_likelihoods()) details_ << "," << Num(d);
  details_ << "\n" << std::flush;
  if (!features_ || !details_) {
    throw std::runtime_error("run directory '" + dir_ +
                             "': cannot write features.csv/frame_details.csv");
  }
}

}  // namespace nbv::experiments
