#include "nbv/experiments/run_directory.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "nbv_version.h"

namespace nbv::experiments {
namespace fs = std::filesystem;
namespace {

const char* kPoseNames[6] = {"x", "y", "z", "alpha", "beta", "gamma"};

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("run directory: cannot write '" + path.string() + "'");
}

}  // namespace

RunDirectory::RunDirectory(const std::string& dir, const std::vector<std::string>& model_names)
    : dir_(dir), model_names_(model_names) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("run directory '" + dir_ + "': cannot create: " + ec.message());
  if (fs::exists(fs::path(dir_) / "summary.json")) {
    throw std::runtime_error("run directory '" + dir_ +
                             "' already holds a finished run (summary.json); choose another --out");
  }
  WriteText(fs::path(dir_) / "version.txt", std::string(NBV_CODE_VERSION) + "\n");
  frames_.open(fs::path(dir_) / "frames.csv");
  decisions_.open(fs::path(dir_) / "decisions.csv");
  if (!frames_ || !decisions_) {
    throw std::runtime_error("run directory '" + dir_ + "': cannot open frames.csv/decisions.csv");
  }
  frames_ << "frame,t";
  for (const char* p : kPoseNames) frames_ << ",true_" << p;
  for (const char* p : kPoseNames) frames_ << ",ref_" << p;
  frames_ << ",ring_angle,true_ring_angle,features,entropy_bits,robot_idle";
  for (const std::string& m : model_names_) {
    frames_ << ",p_" << m << ",matches_" << m;
    for (const char* p : kPoseNames) frames_ << "," << m << "_" << p;
    for (const char* p : kPoseNames) frames_ << "," << m << "_sd_" << p;
    frames_ << "," << m << "_ess," << m << "_particles," << m << "_distinct_particles";
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) frames_ << "," << m << "_cov_" << kPoseNames[i] << "_" << kPoseNames[j];
    }
  }
  frames_ << "\n" << std::flush;
  decisions_ << "decision,frame,t,planner,ring_angle,entropy_bits,candidate,target_angle,"
                "camera_x,camera_y,camera_z,gain_bits,chosen\n"
             << std::flush;
}

void RunDirectory::WriteConfig(const std::string& resolved_yaml) {
  WriteText(fs::path(dir_) / "config.yaml", resolved_yaml);
}

void RunDirectory::WriteFrame(const FrameRecord& f) {
  frames_ << f.frame << "," << Num(f.stamp_s);
  for (int i = 0; i < 6; ++i) frames_ << "," << (f.true_X_WO ? Num((*f.true_X_WO)[i]) : "");
  for (int i = 0; i < 6; ++i) {
    frames_ << "," << (f.reference_X_WO ? Num((*f.reference_X_WO)[i]) : "");
  }
  frames_ << "," << Num(f.ring_angle_rad) << ","
          << (f.true_ring_angle_rad ? Num(*f.true_ring_angle_rad) : "") << "," << f.features
          << "," << Num(f.entropy_bits) << "," << (f.robot_idle ? 1 : 0);
  for (size_t m = 0; m < model_names_.size(); ++m) {
    const ModelEstimateRecord& e = m < f.models.size() ? f.models[m] : ModelEstimateRecord{};
    frames_ << "," << Num(e.probability) << "," << e.matches;
    for (int i = 0; i < 6; ++i) frames_ << "," << Num(e.mean_X_WO[i]);
    for (int i = 0; i < 6; ++i) frames_ << "," << Num(e.stddev_X_WO[i]);
    frames_ << "," << Num(e.effective_sample_size) << "," << e.particles << ","
            << e.distinct_particles;
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) frames_ << "," << Num(e.covariance_X_WO(i, j));
    }
  }
  frames_ << "\n" << std::flush;
}

void RunDirectory::WriteDecision(const DecisionRecord& d) {
  for (size_t c = 0; c < d.candidate_angles_rad.size(); ++c) {
    const Eigen::Vector3d p = c < d.candidate_p_WC.size() ? d.candidate_p_WC[c] : Eigen::Vector3d::Zero();
    decisions_ << d.decision << "," << d.frame << "," << Num(d.stamp_s) << "," << d.planner << ","
               << Num(d.ring_angle_rad) << "," << Num(d.entropy_bits) << "," << c << ","
               << Num(d.candidate_angles_rad[c]) << "," << Num(p.x()) << "," << Num(p.y()) << ","
               << Num(p.z()) << ","
               << (c < d.information_gain_bits.size() ? Num(d.information_gain_bits[c]) : "")
               << "," << (static_cast<int>(c) == d.chosen ? 1 : 0) << "\n";
  }
  decisions_ << std::flush;
}

void RunDirectory::WriteDecisionImage(int decision, const cv::Mat& left_bgr) {
  char name[64];
  std::snprintf(name, sizeof(name), "decision_%03d.png", decision);
  const fs::path path = fs::path(dir_) / name;
  if (!cv::imwrite(path.string(), left_bgr)) {
    throw std::runtime_error("run directory: cannot write '" + path.string() + "'");
  }
}

void RunDirectory::WriteSummary(const RunSummary& summary) {
  const fs::path tmp = fs::path(dir_) / "summary.json.tmp";
  WriteText(tmp, ToJson(summary));
  fs::rename(tmp, fs::path(dir_) / "summary.json");
}

}  // namespace nbv::experiments
