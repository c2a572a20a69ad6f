#include "nbv/sim/sim_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"

namespace nbv::sim {
namespace {

[[noreturn]] void Bad(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream os;
  os << "SimOptions: " << field << " = " << value << ", must be " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

std::string ToString(OperatorKind kind) {
  switch (kind) {
    case OperatorKind::kStatic: return "static";
    case OperatorKind::kRandomWalk: return "random_walk";
    case OperatorKind::kAdversarial: return "adversarial";
    case OperatorKind::kScripted: return "scripted";
  }
  return "unknown";
}

OperatorKind ParseOperatorKind(const std::string& text) {
  for (OperatorKind k : {OperatorKind::kStatic, OperatorKind::kRandomWalk,
                         OperatorKind::kAdversarial, OperatorKind::kScripted}) {
    if (text == ToString(k)) return k;
  }
  throw std::invalid_argument("operator policy '" + text +
                              "' is not one of static, random_walk, adversarial, scripted");
}

void OperatorOptions::Validate(double ring_radius_m, double robot_max_angular_speed_radps) const {
  ThrowUnlessInBounds(*this, "SimOptions: operator_policy.");
  if (max_offset_m >= ring_radius_m) {
    Bad("operator_policy.max_offset_m", max_offset_m,
        "below ring_radius_m (" + std::to_string(ring_radius_m) + ")");
  }
  if (kind == OperatorKind::kAdversarial && max_turn_rate_radps >= robot_max_angular_speed_radps) {
    Bad("operator_policy.max_turn_rate_radps", max_turn_rate_radps,
        "below the robot's angular speed on the ring, max_wheel_speed_mps / ring_radius_m = " +
            std::to_string(robot_max_angular_speed_radps) + " rad/s, so the robot can win");
  }
  NBV_THROW_UNLESS(kind != OperatorKind::kScripted || !waypoints_path.empty(),
                   "SimOptions: operator_policy.waypoints_path is empty; the scripted operator "
                   "needs a waypoint file");
}

void OdometryNoiseOptions::Validate() const { ThrowUnlessInBounds(*this, "SimOptions: odometry."); }

void SimOptions::Validate() const {
  if (model_set.models.empty()) {
    throw std::invalid_argument("SimOptions: model_set has no models (load one with "
                                "experiments::LoadModelSet)");
  }
  model_set.Validate();
  if (true_model_index < 0 || true_model_index >= static_cast<int>(model_set.models.size())) {
    Bad("true_model_index", true_model_index,
        "in [0, " + std::to_string(model_set.models.size() - 1) + "]");
  }
  NBV_THROW_UNLESS(X_TO.matrix().allFinite(), "SimOptions: X_TO is not finite");
  // The scene's fields, each in the range its Serialize gives (odometry and operator too).
  ThrowUnlessInBounds(*this, "SimOptions: ");
  NBV_THROW_UNLESS(base_position_W.allFinite(),
                   "SimOptions: base_position_W = (" << base_position_W.transpose()
                                                     << ") must be finite");
  NBV_THROW_UNLESS(ring_radius_m > 0 && std::isfinite(ring_radius_m),
                   "SimOptions: ring_radius_m = " << ring_radius_m << ", must be > 0 and finite");
  if (base_position_W.norm() + base_radius_m >= ring_radius_m - 0.15) {
    Bad("base_radius_m", base_radius_m,
        "such that |base_position_W| + base_radius_m stays 0.15 m inside ring_radius_m (" +
            std::to_string(ring_radius_m) + " m)");
  }
  if (calibration.size.area() > 0) calibration.Validate();
  NBV_THROW_UNLESS(camera_rate_hz > 0 && std::isfinite(camera_rate_hz),
                   "SimOptions: camera_rate_hz = " << camera_rate_hz << ", must be > 0 and finite");
  if (1.0 / camera_rate_hz < physics_step_s) {
    Bad("camera_rate_hz", camera_rate_hz, "at most 1 / physics_step_s");
  }
  if (control_period_s < physics_step_s) {
    Bad("control_period_s", control_period_s, ">= physics_step_s");
  }
  operator_policy.Validate(ring_radius_m, max_wheel_speed_mps / ring_radius_m);
  if ((operator_policy.kind == OperatorKind::kRandomWalk ||
       (operator_policy.kind == OperatorKind::kAdversarial &&
        operator_policy.adversarial_position_walk)) &&
      operator_policy.max_offset_m + base_radius_m >= ring_radius_m - 0.15) {
    Bad("operator_policy.max_offset_m", operator_policy.max_offset_m,
        "such that max_offset_m + base_radius_m stays 0.15 m inside ring_radius_m (" +
            std::to_string(ring_radius_m) + " m), clear of the robot");
  }
}

StereoCalibration SimOptions::ResolveCalibration() const {
  if (calibration.size.area() > 0) return calibration;
  return LoadStereoCalibration(calibration_path.empty() ? DefaultCalibrationPath()
                                                        : calibration_path);
}

Eigen::Isometry3d SimOptions::X_BC() const {
  // Level camera looking along +y_B: x_C = x_B, y_C = -z_B, z_C = y_B; then pitched down
  // about x_C (a positive pitch turns z_C towards -z_B).
  Eigen::Matrix3d R_BC_level;
  R_BC_level << 1, 0, 0,  //
      0, 0, 1,            //
      0, -1, 0;
  const Eigen::Matrix3d R_pitch =
      Eigen::AngleAxisd(-camera_pitch_down_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() = R_BC_level * R_pitch;
  X_BC.translation() = Eigen::Vector3d(0, 0, camera_height_m);
  return X_BC;
}

Eigen::Isometry3d SimOptions::InitialX_WO() const {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() = Eigen::AngleAxisd(base_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WT.translation() = Eigen::Vector3d(base_position_W.x(), base_position_W.y(), base_height_m);
  return X_WT * X_TO;
}

std::string DefaultCalibrationPath() {
  return std::string(NBV_SOURCE_DIR) + "/assets/calibration/bumblebee2_320x240.yaml";
}

std::string DefaultBox4ModelSetPath() {
  return std::string(NBV_SOURCE_DIR) + "/assets/models/box4/models.yaml";
}

}  // namespace nbv::sim
