#include "operator_policy.h"

#include "nbv/core/pose6.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nbv::sim::internal {

std::vector<Waypoint> LoadWaypoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("waypoint file '" + path + "' cannot be read");
  std::vector<Waypoint> waypoints;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;  // blank
    fields.clear();
    fields.str(line);
    Waypoint w;
    std::string extra;
    if (!(fields >> w.t_s >> w.pose.x >> w.pose.y >> w.pose.yaw) || (fields >> extra) ||
        !std::isfinite(w.t_s) || !std::isfinite(w.pose.x) || !std::isfinite(w.pose.y) ||
        !std::isfinite(w.pose.yaw)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + line +
                               "' is not a waypoint: expected four finite numbers "
                               "`t x y yaw` (s, m, m, rad)");
    }
    if (!waypoints.empty() && !(w.t_s > waypoints.back().t_s)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": time " +
                               std::to_string(w.t_s) + " s does not increase (previous " +
                               std::to_string(waypoints.back().t_s) + " s)");
    }
    waypoints.push_back(w);
  }
  if (waypoints.empty()) throw std::runtime_error("waypoint file '" + path + "' has no waypoint");
  return waypoints;
}

OperatorPolicy::OperatorPolicy(const OperatorOptions& options, const PlanarPose& start,
                               const Eigen::Vector3d& distinguishing_normal_O, double yaw_TO,
                               std::uint64_t seed)
    : options_(options), pose_(start), engine_(seed) {
  // The normal in the turntable frame T (the object is yawed by yaw_TO on it).
  const Eigen::Vector2d n(distinguishing_normal_O.x(), distinguishing_normal_O.y());
  const double c = std::cos(yaw_TO), s = std::sin(yaw_TO);
  n_T_ = Eigen::Vector2d(c * n.x() - s * n.y(), s * n.x() + c * n.y());
  if (options_.kind == OperatorKind::kScripted) {
    waypoints_ = LoadWaypoints(options_.waypoints_path);
    pose_ = waypoints_.front().pose;
  }
}

void OperatorPolicy::Walk(double t_s, double dt_s, bool turn) {
  if (t_s >= next_change_s_) {
    std::normal_distribution<double> speed(0.0, options_.walk_speed_sigma_mps);
    std::normal_distribution<double> yaw_rate(0.0, options_.walk_yaw_rate_sigma_radps);
    vx_ = speed(engine_);
    vy_ = speed(engine_);
    yaw_rate_ = yaw_rate(engine_);
    next_change_s_ = t_s + options_.change_period_s;
  }
  const Eigen::Vector2d next(pose_.x + vx_ * dt_s, pose_.y + vy_ * dt_s);
  if (next.norm() > options_.max_offset_m) {
    // Turn back towards the centre: the walk stays inside the allowed disc.
    const Eigen::Vector2d inward = -next.normalized();
    const double speed = std::hypot(vx_, vy_);
    vx_ = speed * inward.x();
    vy_ = speed * inward.y();
  } else {
    pose_.x = next.x();
    pose_.y = next.y();
  }
  if (turn) pose_.yaw += yaw_rate_ * dt_s;
}

void OperatorPolicy::Step(double t_s, double dt_s, const Eigen::Vector2d& robot_position_W) {
  switch (options_.kind) {
    case OperatorKind::kStatic:
      return;
    case OperatorKind::kRandomWalk:
      Walk(t_s, dt_s, /*turn=*/true);
      return;
    case OperatorKind::kAdversarial: {
      if (options_.adversarial_position_walk) Walk(t_s, dt_s, /*turn=*/false);
      if (n_T_.norm() < 1e-9) return;
      // Aim the distinguishing face's normal straight away from the robot.
      const Eigen::Vector2d away = Eigen::Vector2d(pose_.x, pose_.y) - robot_position_W;
      if (away.norm() < 1e-9) return;
      const double aim = std::atan2(away.y(), away.x());
      const double face = pose_.yaw + std::atan2(n_T_.y(), n_T_.x());
      const double error = WrapAngle(aim - face);
      if (std::abs(error) <= options_.dead_band_rad) return;
      const double max_step = options_.max_turn_rate_radps * dt_s;
      pose_.yaw += std::clamp(error, -max_step, max_step);
      return;
    }
    case OperatorKind::kScripted: {
      const double t = t_s + dt_s;
      if (t <= waypoints_.front().t_s) {
        pose_ = waypoints_.front().pose;
      } else if (t >= waypoints_.back().t_s) {
        pose_ = waypoints_.back().pose;
      } else {
        const auto next = std::upper_bound(
            waypoints_.begin(), waypoints_.end(), t,
            [](double value, const Waypoint& w) { return value < w.t_s; });
        const Waypoint& b = *next;
        const Waypoint& a = *(next - 1);
        const double f = (t - a.t_s) / (b.t_s - a.t_s);
        pose_.x = a.pose.x + f * (b.pose.x - a.pose.x);
        pose_.y = a.pose.y + f * (b.pose.y - a.pose.y);
        pose_.yaw = a.pose.yaw + f * (b.pose.yaw - a.pose.yaw);
      }
      return;
    }
  }
}

}  // namespace nbv::sim::internal
