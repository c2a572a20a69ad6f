#include "nbv/experiments/run_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "nbv/core/pose6.h"
#include "nbv/core/pose_algebra.h"
#include "nbv/experiments/nees.h"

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
    if (static_cast<unsigned char>(c) < 0x20) {  // JSON allows no raw control characters
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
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
  if constexpr (std::is_same_v<T, bool>) return *v ? "true" : "false";
  else if constexpr (std::is_integral_v<T>) return std::to_string(*v);
  else return Number(*v);
}

std::string Name(const std::string& s) { return s.empty() ? "null" : Quote(s); }

// The first frame, right model or wrong, at which one reached the threshold.
void FirstIdentification(const std::vector<std::string>& names,
                         const std::vector<FrameRecord>& frames, double threshold,
                         RunSummary* s) {
  for (const FrameRecord& f : frames) {
    int best = -1;
    for (size_t i = 0; i < f.models.size() && i < names.size(); ++i) {
      if (f.models[i].probability >= threshold &&
          (best < 0 || f.models[i].probability > f.models[best].probability)) {
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) {
      s->first_identified_model = names[best];
      s->first_identified_s = f.stamp_s - frames.front().stamp_s;
      return;
    }
  }
}

// max_wrong_probability and wrong_confident_s.
void WrongConfidence(const std::vector<FrameRecord>& frames, int true_model, double threshold,
                     RunSummary* s) {
  double max_wrong = 0.0, confident = 0.0;
  for (size_t k = 0; k < frames.size(); ++k) {
    double frame_max = 0.0;
    for (size_t i = 0; i < frames[k].models.size(); ++i) {
      if (static_cast<int>(i) != true_model) {
        frame_max = std::max(frame_max, frames[k].models[i].probability);
      }
    }
    max_wrong = std::max(max_wrong, frame_max);
    if (frame_max >= threshold && k + 1 < frames.size()) {
      confident += frames[k + 1].stamp_s - frames[k].stamp_s;
    }
  }
  s->max_wrong_probability = max_wrong;
  s->wrong_confident_s = confident;
}

// NEES and particle-set size of the true model over its tracked frames (run_summary.h).
void Consistency(const std::vector<FrameRecord>& frames, int true_model, RunSummary* s) {
  bool tracking = false;
  double nees_sum = 0.0, min_ess = std::numeric_limits<double>::infinity();
  double min_fraction = std::numeric_limits<double>::infinity();
  int min_distinct = std::numeric_limits<int>::max();
  for (const FrameRecord& f : frames) {
    const ModelEstimateRecord& m = f.models[true_model];
    const bool initialised = m.mean_X_WO.allFinite() && m.covariance_X_WO.allFinite();
    if (!initialised) continue;
    if (!tracking && m.matches <= 0) continue;
    tracking = true;
    if (std::isfinite(m.effective_sample_size)) {
      min_ess = std::min(min_ess, m.effective_sample_size);
      if (m.particles > 0) min_fraction = std::min(min_fraction, m.effective_sample_size / m.particles);
    }
    if (m.particles > 0) min_distinct = std::min(min_distinct, m.distinct_particles);
    const auto& ref = f.reference_X_WO ? f.reference_X_WO : f.true_X_WO;
    if (!ref) continue;
    // In the covariance's tangent coordinates (PoseFilter::Covariance).
    const PoseVector e = PoseMinus(Pose6::FromVector(m.mean_X_WO), Pose6::FromVector(*ref));
    nees_sum += Nees(e, m.covariance_X_WO);
    ++s->pose_nees_frames;
  }
  if (s->pose_nees_frames > 0) {
    s->pose_nees_mean = nees_sum / s->pose_nees_frames;
    const NeesBand band = MeanNeesBand(s->pose_nees_frames);
    s->pose_nees_band_low = band.low;
    s->pose_nees_band_high = band.high;
  }
  if (std::isfinite(min_ess)) s->min_true_ess = min_ess;
  if (std::isfinite(min_fraction)) s->min_true_ess_fraction = min_fraction;
  if (min_distinct != std::numeric_limits<int>::max()) s->min_true_distinct_particles = min_distinct;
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
  for (const FrameRecord& f : frames) {
    if (f.models.size() < model_names.size()) {
      throw std::invalid_argument("Summarize: frame " + std::to_string(f.frame) + " has " +
                                  std::to_string(f.models.size()) + " model records for " +
                                  std::to_string(model_names.size()) + " models");
    }
  }
  FirstIdentification(model_names, frames, identify_threshold, &s);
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
  if (s.first_identified_s) s.first_identification_correct = s.first_identified_model == s.true_model;
  WrongConfidence(frames, true_model, identify_threshold, &s);
  Consistency(frames, true_model, &s);
  if (truth.distinguishing_normal_O) s.max_deviation_before_distinguishing_view = 0.0;
  for (const FrameRecord& f : frames) {
    const double p = f.models[true_model].probability;
    if (!s.first_distinguishing_view_s && truth.distinguishing_normal_O && f.true_X_WO &&
        f.true_X_WC &&
        FaceFacesCamera(truth, *truth.distinguishing_normal_O, *f.true_X_WO,
                        f.true_X_WC->head<3>())) {
      s.first_distinguishing_view_s = f.stamp_s;
    }
    if (s.max_deviation_before_distinguishing_view && !s.first_distinguishing_view_s) {
      for (size_t i = 0; i < f.models.size(); ++i) {
        s.max_deviation_before_distinguishing_view =
            std::max(*s.max_deviation_before_distinguishing_view,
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
     << "  \"true_model\": " << Name(s.true_model) << ",\n"
     << "  \"identified_model\": " << Name(s.identified_model) << ",\n"
     << "  \"planner\": " << Quote(s.planner) << ",\n"
     << "  \"seed\": " << s.seed << ",\n"
     << "  \"p_true_final\": " << (s.true_model.empty() ? "null" : Number(s.p_true_final)) << ",\n"
     << "  \"identify_threshold\": " << Number(s.identify_threshold) << ",\n"
     << "  \"time_to_identify_s\": " << Optional(s.time_to_identify_s) << ",\n"
     << "  \"decisions_to_identify\": " << Optional(s.decisions_to_identify) << ",\n"
     << "  \"first_identified_model\": " << Name(s.first_identified_model) << ",\n"
     << "  \"first_identified_s\": " << Optional(s.first_identified_s) << ",\n"
     << "  \"first_identification_correct\": " << Optional(s.first_identification_correct)
     << ",\n"
     << "  \"max_wrong_probability\": " << Optional(s.max_wrong_probability) << ",\n"
     << "  \"wrong_confident_s\": " << Optional(s.wrong_confident_s) << ",\n"
     << "  \"first_distinguishing_view_s\": " << Optional(s.first_distinguishing_view_s) << ",\n"
     << "  \"max_deviation_before_distinguishing_view\": "
     << Optional(s.max_deviation_before_distinguishing_view) << ",\n"
     << "  \"position_error_m\": " << Optional(s.position_error_m) << ",\n"
     << "  \"orientation_error_rad\": " << Optional(s.orientation_error_rad) << ",\n"
     << "  \"world_position_error_m\": " << Optional(s.world_position_error_m) << ",\n"
     << "  \"world_orientation_error_rad\": " << Optional(s.world_orientation_error_rad)
     << ",\n"
     << "  \"pose_nees_mean\": " << Optional(s.pose_nees_mean) << ",\n"
     << "  \"pose_nees_frames\": " << s.pose_nees_frames << ",\n"
     << "  \"pose_nees_band_low\": " << Optional(s.pose_nees_band_low) << ",\n"
     << "  \"pose_nees_band_high\": " << Optional(s.pose_nees_band_high) << ",\n"
     << "  \"min_true_ess\": " << Optional(s.min_true_ess) << ",\n"
     << "  \"min_true_ess_fraction\": " << Optional(s.min_true_ess_fraction) << ",\n"
     << "  \"min_true_distinct_particles\": " << Optional(s.min_true_distinct_particles)
     << ",\n"
     << "  \"reinitializations\": " << s.reinitializations << ",\n"
     << "  \"simulated_duration_s\": " << Number(s.simulated_duration_s) << ",\n"
     << "  \"wall_time_s\": " << Number(s.wall_time_s) << ",\n"
     << "  \"real_time_factor\": "
     << (s.wall_time_s > 0 ? Number(s.simulated_duration_s / s.wall_time_s) : "null") << ",\n"
     << "  \"frames\": " << s.frames << ",\n"
     << "  \"decisions\": " << s.decisions << ",\n"
     << "  \"interrupted\": " << (s.interrupted ? "true" : "false") << ",\n"
     << "  \"ended_by\": " << Quote(s.ended_by) << ",\n"
     << "  \"held_model\": " << Name(s.held_model) << ",\n"
     << "  \"fault\": " << Name(s.fault) << ",\n"
     << "  \"profile\": ";
  if (s.profile) {
    os << "{\n" << ProfileJson(*s.profile, 4) << "  }\n";
  } else {
    os << "null\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace nbv::experiments
