#include "nbv/experiments/run_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Geometry>

namespace nbv::experiments {
namespace {

Eigen::Matrix3d Rotation(const PoseVector& x) {
  return (Eigen::AngleAxisd(x[5], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(x[4], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

template <typename T>
std::string Optional(const std::optional<T>& v) {
  if (!v) return "null";
  if constexpr (std::is_integral_v<T>) return std::to_string(*v);
  else return Number(*v);
}

}  // namespace

double OrientationError(const PoseVector& a, const PoseVector& b) {
  const Eigen::AngleAxisd d(Rotation(a).transpose() * Rotation(b));
  return std::abs(d.angle());
}

bool FaceFacesCamera(const ModelSpec& model, const Eigen::Vector3d& normal_O,
                     const PoseVector& X_WO, const Eigen::Vector3d& p_WC) {
  const Eigen::Matrix3d R_WO = Rotation(X_WO);
  const Eigen::Vector3d n = normal_O.normalized();
  // Centre of the face: the box spans [-sx/2, sx/2] x [-sy/2, sy/2] x [0, sz] in O.
  const Eigen::Vector3d half = model.size_m / 2.0;
  Eigen::Vector3d c_O(n.x() * half.x(), n.y() * half.y(), half.z() + n.z() * half.z());
  const Eigen::Vector3d c_W = R_WO * c_O + X_WO.head<3>();
  const Eigen::Vector3d to_camera = (p_WC - c_W).normalized();
  return (R_WO * n).dot(to_camera) > std::cos(kFaceInViewDeg * M_PI / 180.0);
}

RunSummary Summarize(const ModelSet& models, int true_model,
                     const std::vector<FrameRecord>& frames,
                     const std::vector<DecisionRecord>& decisions, double identify_threshold) {
  std::vector<std::string> model_names;
  for (const ModelSpec& m : models.models) model_names.push_back(m.name);
  RunSummary s;
  s.identify_threshold = identify_threshold;
  s.frames = static_cast<int>(frames.size());
  s.decisions = static_cast<int>(decisions.size());
  if (true_model >= 0 && true_model < static_cast<int>(model_names.size())) {
    s.true_model = model_names[true_model];
  }
  if (frames.empty()) return s;
  const FrameRecord& last = frames.back();
  s.simulated_duration_s = last.stamp_s - frames.front().stamp_s;
  int best = 0;
  for (size_t i = 0; i < last.models.size(); ++i) {
    if (last.models[i].probability > last.models[best].probability) best = static_cast<int>(i);
  }
  // A model is named only if it is ahead of every other (not at a tie up to rounding, as
  // when nothing but shared faces was ever seen and every model is at its prior).
  bool ahead = true;
  for (size_t i = 0; i < last.models.size(); ++i) {
    if (static_cast<int>(i) != best &&
        last.models[best].probability - last.models[i].probability < kTieProbability) {
      ahead = false;
    }
  }
  if (ahead && best < static_cast<int>(model_names.size())) s.identified_model = model_names[best];
  if (s.true_model.empty()) return s;

  const ModelSpec& truth = models.models[true_model];
  s.p_true_final = last.models[true_model].probability;
  for (const FrameRecord& f : frames) {
    const double p = f.models[true_model].probability;
    if (!s.first_distinguishing_view_s && truth.distinguishing_normal_O && f.true_X_WO &&
        f.true_X_WC &&
        FaceFacesCamera(truth, *truth.distinguishing_normal_O, *f.true_X_WO,
                        f.true_X_WC->head<3>())) {
      s.first_distinguishing_view_s = f.stamp_s;
    }
    if (!s.first_distinguishing_view_s) {
      for (size_t i = 0; i < f.models.size(); ++i) {
        s.max_deviation_before_distinguishing_view =
            std::max(s.max_deviation_before_distinguishing_view,
                     std::abs(f.models[i].probability - models.models[i].prior));
      }
    }
    if (!s.time_to_identify_s && p >= identify_threshold) {
      s.time_to_identify_s = f.stamp_s - frames.front().stamp_s;
      int count = 0;
      for (const DecisionRecord& d : decisions) count += d.stamp_s <= f.stamp_s ? 1 : 0;
      s.decisions_to_identify = count;
    }
  }
  const PoseVector& est = last.models[true_model].mean_X_WO;
  if (last.true_X_WO) {
    s.world_position_error_m = (est.head<3>() - last.true_X_WO->head<3>()).norm();
    s.world_orientation_error_rad = OrientationError(est, *last.true_X_WO);
  }
  if (const auto& ref = last.reference_X_WO ? last.reference_X_WO : last.true_X_WO) {
    s.position_error_m = (est.head<3>() - ref->head<3>()).norm();
    s.orientation_error_rad = OrientationError(est, *ref);
  }
  return s;
}

std::string ToJson(const RunSummary& s) {
  std::ostringstream os;
  os << "{\n"
     << "  \"true_model\": " << (s.true_model.empty() ? "null" : Quote(s.true_model)) << ",\n"
     << "  \"identified_model\": "
     << (s.identified_model.empty() ? "null" : Quote(s.identified_model)) << ",\n"
     << "  \"planner\": " << Quote(s.planner) << ",\n"
     << "  \"seed\": " << s.seed << ",\n"
     << "  \"p_true_final\": " << (s.true_model.empty() ? "null" : Number(s.p_true_final)) << ",\n"
     << "  \"identify_threshold\": " << Number(s.identify_threshold) << ",\n"
     << "  \"time_to_identify_s\": " << Optional(s.time_to_identify_s) << ",\n"
     << "  \"decisions_to_identify\": " << Optional(s.decisions_to_identify) << ",\n"
     << "  \"first_distinguishing_view_s\": " << Optional(s.first_distinguishing_view_s) << ",\n"
     << "  \"max_deviation_before_distinguishing_view\": "
     << Number(s.max_deviation_before_distinguishing_view) << ",\n"
     << "  \"position_error_m\": " << Optional(s.position_error_m) << ",\n"
     << "  \"orientation_error_rad\": " << Optional(s.orientation_error_rad) << ",\n"
     << "  \"world_position_error_m\": " << Optional(s.world_position_error_m) << ",\n"
     << "  \"world_orientation_error_rad\": " << Optional(s.world_orientation_error_rad)
     << ",\n"
     << "  \"simulated_duration_s\": " << Number(s.simulated_duration_s) << ",\n"
     << "  \"wall_time_s\": " << Number(s.wall_time_s) << ",\n"
     << "  \"real_time_factor\": "
     << (s.wall_time_s > 0 ? Number(s.simulated_duration_s / s.wall_time_s) : "null") << ",\n"
     << "  \"frames\": " << s.frames << ",\n"
     << "  \"decisions\": " << s.decisions << ",\n"
     << "  \"interrupted\": " << (s.interrupted ? "true" : "false") << "\n"
     << "}\n";
  return os.str();
}

}  // namespace nbv::experiments
